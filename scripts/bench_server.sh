#!/usr/bin/env bash
# Server benchmark (issue 6): a database with 2,000 maps and 20,000 trials, then wrk over
# loopback on GET /api/experiments/{id}/summary and GET /api/ecs.
#   scripts/bench_server.sh [DURATION_S] [CONNECTIONS]
# Target: >= 500 req/s with p99 <= 20 ms on the 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
duration=${1:-10}
connections=${2:-8}
bin=${MPBENCH:-}
# The first build that has the fixture command (build trees may lag behind the sources).
for candidate in build/mpbench build-server/mpbench; do
  if [ -z "$bin" ] && [ -x "$candidate" ] && "$candidate" help | grep -q fixture; then
    bin=$candidate
  fi
done
[ -n "$bin" ] || { echo "bench_server: build mpbench first" >&2; exit 1; }
command -v wrk >/dev/null || { echo "bench_server: needs wrk (scripts/setup.sh installs it)" >&2; exit 1; }

work=$(mktemp -d)
server_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

db=$work/bench.db
MPBENCH=$bin scripts/make_fixture_db.sh "$db" 2000 20000
"$bin" serve --db "$db" --port 0 --workers 1 --web "$work" >"$work/serve.log" 2>&1 &
server_pid=$!
for _ in $(seq 100); do
  grep -q "serving http" "$work/serve.log" 2>/dev/null && break
  sleep 0.1
done
port=$(sed -n 's|.*http://127.0.0.1:\([0-9]*\)/.*|\1|p' "$work/serve.log")
[ -n "$port" ] || { cat "$work/serve.log"; exit 1; }
base=http://127.0.0.1:$port

for path in /api/experiments/1/summary /api/ecs; do
  # One request first so the measurement is of the steady state (cached summary).
  curl -sf -o /dev/null "$base$path"
  echo "== wrk -t2 -c$connections -d${duration}s --latency $base$path"
  wrk -t2 -c"$connections" -d"${duration}s" --latency "$base$path" |
    grep -E "Requests/sec|Latency|99%|Socket errors|Non-2xx" || true
done
