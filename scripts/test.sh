#!/usr/bin/env bash
# The README's test command: set up, build, and run every test (GoogleTest suites and the
# browser end-to-end tests) through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
