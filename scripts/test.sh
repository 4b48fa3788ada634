#!/usr/bin/env bash
# The README's test command (and CI's): set up, build, and run every test (GoogleTest suites and
# the browser end-to-end tests) through ctest, then the sanitizer pass (scripts/sanitize.sh) of
# the scopes in MPBENCH_SANITIZERS (space-separated; docs/benchmarks.md "Sanitizers in CI" says
# what each costs and why this default):
#   parsers: the core suite and the fuzz corpus replay again, built with ASan + UBSan in
#     build-asan/ (the map area only: minutes, not a second build);
#   tsan: the concurrency tests under TSan in build-tsan/ (about 10 more minutes cold);
#   the default is "parsers tsan"; asan: every suite under ASan + UBSan; full: asan and tsan;
#   0, or --no-sanitizers as the first argument: none.
# Other arguments go to ctest (e.g. -R '^map\.').
set -euo pipefail
cd "$(dirname "$0")/.."
sanitizers=${MPBENCH_SANITIZERS:-parsers tsan}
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
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j2 "$@"
# shellcheck disable=SC2086 # the scopes are words
[ "$sanitizers" = 0 ] || bash scripts/sanitize.sh $sanitizers
