#!/usr/bin/env bash
# The README's test command (and CI's): set up, build, and run every test (GoogleTest suites and
# the browser end-to-end tests) through ctest, then the sanitizer pass (scripts/sanitize.sh):
#   MPBENCH_SANITIZERS=parsers (the default): the core suite and the fuzz corpus replay again,
#     built with ASan + UBSan in build-asan/ (the map area only: minutes, not a second build);
#   MPBENCH_SANITIZERS=full: every suite under ASan + UBSan, the concurrency tests under TSan;
#   MPBENCH_SANITIZERS=0, or --no-sanitizers as the first argument: none.
# Other arguments go to ctest (e.g. -R '^map\.'). Costs: docs/benchmarks.md, "Sanitizers".
set -euo pipefail
cd "$(dirname "$0")/.."
sanitizers=${MPBENCH_SANITIZERS:-parsers}
if [ "${1:-}" = --no-sanitizers ]; then
  sanitizers=0
  shift
fi
case "$sanitizers" in
  0 | parsers | full) ;;
  *) echo "MPBENCH_SANITIZERS must be parsers, full or 0" >&2; exit 2 ;;
esac
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
[ "$sanitizers" = 0 ] || bash scripts/sanitize.sh "$sanitizers"
