#!/usr/bin/env bash
# The test suite under sanitizers (scripts/test.sh runs it after the Release tests):
#   build-asan/  every target with AddressSanitizer + UndefinedBehaviorSanitizer; every GoogleTest
#                suite (the CLI and server tests run the instrumented mpbench binary too);
#   build-tsan/  ThreadSanitizer over the concurrency tests: the runner's thread pool, the job
#                queue and its workers, the event hub, the response caches, the server.
# Any report fails the run (-fno-sanitize-recover, halt_on_error). -O1 keeps the builds and the
# runs short enough for CI (docs/benchmarks.md, "Sanitizers").
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}
common=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1" -DMPBENCH_BUILD_BENCH=OFF)

if [ "${MPBENCH_ASAN:-1}" != 0 ]; then
  echo "sanitize: ASan + UBSan build (build-asan/)"
  cmake -S . -B build-asan "${common[@]}" -DMPBENCH_SANITIZE=address,undefined >/dev/null
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:strict_string_checks=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" -E '^web\.'
fi

if [ "${MPBENCH_TSAN:-1}" != 0 ]; then
  echo "sanitize: TSan build of the concurrency tests (build-tsan/)"
  cmake -S . -B build-tsan "${common[@]}" -DMPBENCH_SANITIZE=thread >/dev/null
  cmake --build build-tsan -j"$jobs" --target mpbench mpbench_experiment_tests mpbench_server_tests
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
    ctest --test-dir build-tsan --output-on-failure -j"$jobs" -R '^(experiment\.RunnerTest|server\.)'
fi
