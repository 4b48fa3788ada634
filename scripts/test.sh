#!/usr/bin/env bash
# The README's test command (and CI's): set up, build, and run every test (GoogleTest suites and
# the browser end-to-end tests) through ctest, then the sanitizer pass (scripts/sanitize.sh) of
# the scopes in MPBENCH_SANITIZERS (space-separated; docs/benchmarks.md "Sanitizers in CI" says
# what each costs and why this default):
#   asan: every GoogleTest suite and the browser end-to-end test again, built with ASan + UBSan
#     in build-asan/;
#   tsan: the concurrency tests under TSan in build-tsan/;
#   the default is "asan tsan" (both unity builds from scratch: about 21 more minutes on two
#   cores); parsers: only the core suite and the fuzz corpus replay under ASan + UBSan (minutes);
#   full: asan and tsan; 0, or --no-sanitizers as the first argument: none.
# Other arguments go to ctest (e.g. -R '^map\.').
set -euo pipefail
cd "$(dirname "$0")/.."
sanitizers=${MPBENCH_SANITIZERS:-asan tsan}
if [ "${1:-}" = --no-sanitizers ]; then
  sanitizers=0
  shift
fi
for scope in $sanitizers; do
  case "$scope" in
    0 | parsers | asan | tsan | full) ;;
    *) echo "MPBENCH_SANITIZERS: '$scope' is not parsers, asan, tsan, full or 0" >&2; exit 2 ;;
  esac
done
# Each phase's start in the log, so a slow CI run shows where its time went.
phase() { echo "== test.sh: $1 at $(date -u +%H:%M:%S) UTC, ${SECONDS} s in"; }
phase setup
bash scripts/setup.sh
phase build
bash scripts/build.sh
phase tests
ctest --test-dir build --output-on-failure -j2 "$@"
phase "sanitizers ($sanitizers)"
# shellcheck disable=SC2086 # the scopes are words
[ "$sanitizers" = 0 ] || bash scripts/sanitize.sh $sanitizers
phase done
