#!/usr/bin/env bash
# The test suite under sanitizers, each in its own build folder (GCC's runtimes; -O1 keeps the
# builds and runs short). Any report fails the run (-fno-sanitize-recover, halt_on_error).
#   scripts/sanitize.sh [parsers|full]
# parsers (the default; scripts/test.sh, and so CI, runs it after the suite): build-asan/ with
#   AddressSanitizer + UndefinedBehaviorSanitizer, the core suite (admission limits, the strict
#   number grammar, parameters) and the fuzz corpus replay (every kept input of the PCD, PLY,
#   XYZ, LAS, OctoMap, .mpmap and number targets, the issue's reproductions among them): the map
#   area alone, no planner, so it is the cheap one.
# full: build-asan/ for every target and every GoogleTest suite (the CLI and server suites run
#   the instrumented mpbench), then build-tsan/ with ThreadSanitizer over the concurrency tests:
#   the runner's thread pool, the job queue and its workers, the event hub, the response caches.
# Costs (cold and warm ccache) are in docs/benchmarks.md, "Sanitizers".
set -euo pipefail
cd "$(dirname "$0")/.."
scope=${1:-parsers}
jobs=${JOBS:-2}
common=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1" -DMPBENCH_BUILD_BENCH=OFF)
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1

asan_suites() {  # the GoogleTest executables of these areas, then their tests
  local targets=() pattern
  for area in "$@"; do targets+=("mpbench_${area}_tests"); done
  pattern="^($(IFS='|'; echo "$*"))\\."
  cmake --build build-asan -j"$jobs" --target "${targets[@]}"
  ctest --test-dir build-asan --output-on-failure -j"$jobs" -R "$pattern"
}

cmake -S . -B build-asan "${common[@]}" -DMPBENCH_SANITIZE=address,undefined >/dev/null
case "$scope" in
  parsers)
    echo "sanitize: ASan + UBSan, core suite and fuzz corpus replay (build-asan/)"
    asan_suites core fuzz
    ;;
  full)
    echo "sanitize: ASan + UBSan, every GoogleTest suite (build-asan/)"
    cmake --build build-asan -j"$jobs"
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -E '^(web|scripts)\.'
    echo "sanitize: TSan, the concurrency tests (build-tsan/)"
    cmake -S . -B build-tsan "${common[@]}" -DMPBENCH_SANITIZE=thread >/dev/null
    cmake --build build-tsan -j"$jobs" --target mpbench mpbench_experiment_tests mpbench_server_tests
    ctest --test-dir build-tsan --output-on-failure -j"$jobs" -R '^(experiment\.RunnerTest|server\.)'
    ;;
  *)
    echo "usage: scripts/sanitize.sh [parsers|full]" >&2
    exit 2
    ;;
esac
