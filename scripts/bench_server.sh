#!/usr/bin/env bash
# Server load benchmark (issues 6 and 14), over loopback against a real `mpbench serve` on a
# database with 2,000 maps and 20,000 trials (the fixture):
#   - wrk, C connections for D seconds, cycling GET summary, /api/ecs and a trials page,
#   - while a job runs (an experiment on the server's one worker, started first),
#   - 32 clients listening on GET /api/events,
#   - 50 clients dribbling request headers (one line every 3 s, reconnecting when cut off),
#   - and /api/health probed 10 times a second; its p99 is the stall measure.
#   scripts/bench_server.sh [DURATION_S=60] [CONNECTIONS=64] [STREAMS=32] [DRIBBLERS=50]
# Pass: wrk reports no socket error and no non-2xx answer, every probe answers 200, health
# p99 <= 100 ms. Prints req/s and latency percentiles, the server's CPU seconds and the load.
set -euo pipefail
cd "$(dirname "$0")/.."
duration=${1:-60}
connections=${2:-64}
streams=${3:-32}
dribblers=${4:-50}
bin=${MPBENCH:-}
for candidate in build/mpbench build-server/mpbench; do
  if [ -z "$bin" ] && [ -x "$candidate" ] && "$candidate" help | grep -q fixture; then
    bin=$candidate
  fi
done
[ -n "$bin" ] || { echo "bench_server: build mpbench first" >&2; exit 1; }
command -v wrk >/dev/null || { echo "bench_server: needs wrk (scripts/setup.sh installs it)" >&2; exit 1; }

work=$(mktemp -d)
pids=()
server_pid=""
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

db=$work/bench.db
MPBENCH=$bin scripts/make_fixture_db.sh "$db" 2000 20000 >/dev/null
# Its own session, as a service runs (with autogroup scheduling the load generators below then
# do not share its CPU share).
setsid "$bin" serve --db "$db" --port 0 --workers 1 --web "$work" >"$work/serve.log" 2>&1 &
server_pid=$!
for _ in $(seq 100); do
  grep -q "serving http" "$work/serve.log" 2>/dev/null && break
  sleep 0.1
done
port=$(sed -n 's|.*http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/serve.log")
[ -n "$port" ] || { cat "$work/serve.log"; exit 1; }
base=http://127.0.0.1:$port

# A job that outlasts the measurement: 200 tasks of 0.2 s front-end budgets and both back-ends.
job=$(curl -sf -X POST "$base/api/experiments" -H 'Content-Type: application/json' -d '{
  "name":"bench-load","seed":3,"maps":[{"kind":"maze","count":20}],"problems_per_map":5,
  "frontends":["jps","rrtstar"],"backends":["gcopter","altro"],"budget_ms":200}' |
  sed 's/[^0-9]//g')
for _ in $(seq 600); do
  status=$(curl -sf "$base/api/experiments/$job" | sed 's/.*"status":"\([a-z]*\)".*/\1/')
  [ "$status" = running ] && break
  sleep 0.1
done

for _ in $(seq "$streams"); do
  curl -sN "$base/api/events" >/dev/null 2>&1 &
  pids+=($!)
done
dribble() {
  trap '' PIPE  # a write to a connection the server cut off fails; the loop reconnects
  while :; do
    exec 3<>"/dev/tcp/127.0.0.1/$port" || { sleep 1; continue; }
    printf 'GET /api/health HTTP/1.1\r\nHost: bench\r\n' >&3 || true
    while printf 'X-Dribble: %s\r\n' "$RANDOM" >&3 2>/dev/null; do sleep 3; done
    exec 3>&-
  done
}
for _ in $(seq "$dribblers"); do
  dribble &
  pids+=($!)
done
sleep 1

# BENCH_PATHS="/api/ecs /api/health" measures other mixes (one endpoint at a time, say).
paths=${BENCH_PATHS:-/api/experiments/1/summary /api/ecs /api/experiments/1/trials?limit=100}
{
  printf 'local paths = {'
  for p in $paths; do printf '"%s", ' "$p"; done
  printf '}\n'
} >"$work/mix.lua"
cat >>"$work/mix.lua" <<'EOF'
local n = 0
request = function()
  n = n + 1
  return wrk.format("GET", paths[(n % #paths) + 1])
end
EOF
for path in $paths; do
  curl -sf -o /dev/null "$base$path"  # warm the caches: the steady state is measured
done

# The probe runs in a session of its own too, so its own latency is not that of waiting for CPU
# behind wrk's threads (autogroup scheduling shares CPU per session).
cat >"$work/probe.sh" <<'EOF'
end=$((SECONDS + $2))
while [ $SECONDS -lt $end ]; do
  curl -s -o /dev/null -w '%{http_code} %{time_total}\n' --max-time 10 "$1/api/health" || echo "000 10"
  sleep 0.1
done
EOF
cpu_before=$(awk '{print $14 + $15}' "/proc/$server_pid/stat")
setsid bash "$work/probe.sh" "$base" "$duration" >"$work/health.txt" &
probe_pid=$!
echo "== wrk -t2 -c$connections -d${duration}s --latency ($paths, in turn)" \
  "while job $job runs, $streams event streams, $dribblers header dribblers; load $(cut -d' ' -f1-3 /proc/loadavg)"
wrk -t2 -c"$connections" -d"${duration}s" --timeout 10s --latency -s "$work/mix.lua" "$base" |
  tee "$work/wrk.txt" | grep -E "Requests/sec|Latency|50%|90%|99%|requests in|Socket errors|Non-2xx" || true
wait "$probe_pid"
cpu_after=$(awk '{print $14 + $15}' "/proc/$server_pid/stat")
ticks=$(getconf CLK_TCK)
health=$(curl -sf "$base/api/health")
job_state=$(curl -sf "$base/api/experiments/$job" | sed 's/.*"progress":\({[^}]*}\).*/\1/')

sort -k2 -g "$work/health.txt" | awk -v ok=0 '
  { n++; t[n] = $2; if ($1 == "200") ok++ }
  END {
    p = int(0.99 * n + 0.5); if (p < 1) p = 1;
    printf "== /api/health probes: %d, %d answered 200, p50 %.1f ms, p99 %.1f ms, max %.1f ms\n",
      n, ok, 1000 * t[int(0.5 * n + 0.5)], 1000 * t[p], 1000 * t[n]
  }' | tee "$work/health_summary.txt"
peak=$(awk '/VmHWM/ {print int($2 / 1024)}' "/proc/$server_pid/status")
echo "== server CPU $(((cpu_after - cpu_before) / ticks)) s in ${duration} s, peak RSS $peak MB;" \
  "job progress $job_state; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== health at the end: $health"

errors=0
grep -q "Socket errors" "$work/wrk.txt" && errors=1
grep -q "Non-2xx" "$work/wrk.txt" && errors=1
p99=$(sed -n 's/.*p99 \([0-9.]*\) ms.*/\1/p' "$work/health_summary.txt")
answered=$(awk '{print ($1 == "200")}' "$work/health.txt" | grep -c 1 || true)
probes=$(wc -l <"$work/health.txt")
if [ "$errors" = 0 ] && [ "$answered" = "$probes" ] && awk -v p="$p99" 'BEGIN { exit !(p <= 100) }'; then
  echo "== PASS: 0 errors, every probe answered, health p99 $p99 ms <= 100 ms"
else
  echo "== FAIL: wrk errors=$errors, probes answered $answered of $probes, health p99 $p99 ms"
  exit 1
fi
