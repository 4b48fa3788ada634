#!/usr/bin/env bash
# The README's main command: set up, build, run the built-in demo experiment end to end, then
# serve the results and the dashboard on http://127.0.0.1:8080 from an embedded SQLite file.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
mkdir -p demo
./build/mpbench demo --out demo/demo-results.jsonl
./build/mpbench import demo/demo-results.jsonl --db demo/mpbench.db
exec ./build/mpbench serve --db demo/mpbench.db --port "${PORT:-8080}" --web web
