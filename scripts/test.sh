#!/usr/bin/env bash
# The README's test command (and CI's): set up, build, and run every test (GoogleTest suites and
# the browser end-to-end tests) through ctest. MPBENCH_SANITIZERS=parsers then runs the core suite
# and the fuzz corpus replay again under ASan + UBSan, MPBENCH_SANITIZERS=full every suite under
# ASan + UBSan and the concurrency tests under TSan (scripts/sanitize.sh; docs/benchmarks.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
case "${MPBENCH_SANITIZERS:-0}" in
  0) ;;
  parsers | full) bash scripts/sanitize.sh "$MPBENCH_SANITIZERS" ;;
  *) echo "MPBENCH_SANITIZERS must be 0, parsers or full" >&2; exit 2 ;;
esac
