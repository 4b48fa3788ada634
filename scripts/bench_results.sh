#!/usr/bin/env bash
# Results at lab scale (issue 13): a database of 1,000,000 trials and 20,000 maps, made with the
# fixture, served by `mpbench serve`, and timed:
#   - first (cold) and warm GET /api/experiments/1/summary, wall time and the server's CPU time;
#   - warm summary under wrk (req/s, p99) while a job is writing trials into the same database;
#   - trials pages: the first, a keyset page near the end (after=), a deep offset page;
#   - the ECS scatter of the experiment and of all maps, a recommendation;
#   - the server's RSS after all of it;
#   - import of 1,000,000 result lines (`mpbench fixture --jsonl`, then `mpbench import`).
# Wall times on a shared machine are inflated by the others' load: the CPU columns (from
# /proc/PID/stat) are the fairer numbers; the load average is printed with them.
#
#   MPBENCH=build/mpbench bash scripts/bench_results.sh [WORK_DIR] [TRIALS] [MAPS]
#
# WORK_DIR keeps the fixture between runs (default /tmp/mpbench-bench-results).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${MPBENCH:-build/mpbench}")
work=${1:-/tmp/mpbench-bench-results}
trials=${2:-1000000}
maps=${3:-20000}
mkdir -p "$work"
db="$work/fixture-$trials.db"
port=$((20000 + RANDOM % 20000))
ticks=$(getconf CLK_TCK)

cpu_of() { awk -v t="$ticks" '{printf "%.3f", ($14 + $15) / t}' "/proc/$1/stat"; }
rss_of() { awk '/VmRSS/ {printf "%.0f MB", $2 / 1024}' "/proc/$1/status"; }
load() { cut -d' ' -f1 /proc/loadavg; }

echo "== load average $(load); $(nproc) cores"
if [ ! -f "$db" ]; then
  echo "== fixture: $maps maps, $trials trials -> $db"
  /usr/bin/time -f "   fixture: %e s wall, %U s user, %S s sys, %M KB max RSS" \
    "$bin" fixture --db "$db" --maps "$maps" --trials "$trials"
fi

"$bin" serve --db "$db" --port "$port" --workers 1 > "$work/serve.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do curl -sf "http://127.0.0.1:$port/api/health" > /dev/null && break; sleep 0.2; done

# GET with the server's CPU time spent on it: "name  wall s  server-cpu s".
timed() {
  local before after wall
  before=$(cpu_of $server)
  wall=$(curl -s -o /dev/null -w '%{time_total}' "http://127.0.0.1:$port$2")
  after=$(cpu_of $server)
  printf '   %-44s wall %7.3f s   server CPU %6.3f s   (load %s)\n' "$1" "$wall" \
    "$(awk -v a="$after" -v b="$before" 'BEGIN {printf "%.3f", a - b}')" "$(load)"
}

echo "== requests (cold first, then warm)"
timed "summary, first" "/api/experiments/1/summary"
timed "summary, warm" "/api/experiments/1/summary"
timed "summary map_kind=maze, first" "/api/experiments/1/summary?map_kind=maze"
timed "experiment" "/api/experiments/1"
timed "experiments list" "/api/experiments"
timed "trials, first page" "/api/experiments/1/trials?limit=50"
last=$(sqlite3 "$db" "SELECT MAX(id) FROM trials")
timed "trials, keyset page near the end" "/api/experiments/1/trials?limit=50&after=$((last - 100))"
timed "trials, frontend=jps keyset page" "/api/experiments/1/trials?limit=50&frontend=jps&after=$((last / 2))"
timed "trials, offset=$((trials - 1000))" "/api/experiments/1/trials?limit=50&offset=$((trials - 1000))"
timed "ECS scatter of the experiment, first" "/api/ecs?experiment_id=1"
timed "ECS scatter of the experiment, warm" "/api/ecs?experiment_id=1"
timed "ECS scatter of all maps, first" "/api/ecs"
timed "recommend map 5, first" "/api/recommend?map_id=5"
timed "recommend map 6" "/api/recommend?map_id=6"

echo "== warm summary under load while a job writes trials into the same database"
cat > "$work/job.json" <<'EOF'
{"name": "writer", "seed": 2, "maps": [{"kind": "maze", "count": 400,
  "params": {"size_x": 8, "size_y": 6, "size_z": 2}}], "min_problem_distance": 3,
 "frontends": ["jps"], "backends": ["gcopter"], "budget_iters": 20000}
EOF
curl -s -X POST -H 'content-type: application/json' --data @"$work/job.json" \
  "http://127.0.0.1:$port/api/experiments" > /dev/null
for _ in $(seq 1 100); do
  done_trials=$(curl -s "http://127.0.0.1:$port/api/experiments" | grep -o '"done":[0-9]*' | head -1 | cut -d: -f2)
  [ "${done_trials:-0}" -gt 0 ] && break
  sleep 0.2
done
before=$(curl -s "http://127.0.0.1:$port/api/experiments" | grep -o '"done":[0-9]*' | head -1)
wrk -t2 -c8 -d10s --latency "http://127.0.0.1:$port/api/experiments/1/summary" |
  grep -E "Latency|99%|Requests/sec" | sed 's/^/   /'
after=$(curl -s "http://127.0.0.1:$port/api/experiments" | grep -o '"done":[0-9]*' | head -1)
echo "   the job's trials meanwhile: $before -> $after (load $(load))"
echo "== server RSS after all of it: $(rss_of $server)"
kill $server
wait $server 2>/dev/null || true
trap - EXIT

lines="$work/lines-$trials.jsonl"
if [ ! -f "$lines" ]; then "$bin" fixture --jsonl "$lines" --maps "$maps" --trials "$trials" > /dev/null; fi
echo "== import of $(wc -l < "$lines") result lines ($(du -h "$lines" | cut -f1)) into a new database"
rm -f "$work/imported.db"*
/usr/bin/time -f "   import: %e s wall, %U s user, %S s sys, %M KB max RSS (load $(load))" \
  "$bin" import "$lines" --db "$work/imported.db" | sed 's/^/   /'
