#!/usr/bin/env bash
# The README's test command: set up, build, and run every test (GoogleTest suites and the
# browser end-to-end tests) through ctest. With MPBENCH_SANITIZERS=1 it then runs the suites
# again under sanitizers (scripts/sanitize.sh: ASan + UBSan over every GoogleTest suite, TSan
# over the concurrency tests), each in its own build folder.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
if [ "${MPBENCH_SANITIZERS:-0}" = 1 ]; then
  bash scripts/sanitize.sh
fi
