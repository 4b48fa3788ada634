#!/usr/bin/env bash
# The README's main command: set up, build, start the server on an embedded SQLite file
# (demo/mpbench.db) and submit the built-in demo experiment through the REST API, so the
# dashboard at http://127.0.0.1:8080 fills in live: progress, tables, ECS scatter, 3-D viewer.
# Ctrl-C stops the server; running it again reuses the database.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p demo
port="${PORT:-8080}"
url="http://127.0.0.1:$port"
./build/mpbench serve --db demo/mpbench.db --port "$port" --web web &
server=$!
trap 'kill "$server" 2>/dev/null; wait "$server" 2>/dev/null' INT TERM EXIT
for _ in $(seq 1 50); do
  curl -sf "$url/api/health" >/dev/null && break
  sleep 0.2
done
if ! curl -sf "$url/api/experiments" | grep -q '"name":"demo"'; then
  ./build/mpbench demo --print-spec |
    curl -sf -X POST -H 'Content-Type: application/json' --data-binary @- "$url/api/experiments"
  echo
fi
echo "mpbench: dashboard at $url/ (the demo experiment runs in the background; Ctrl-C stops)"
wait "$server"
