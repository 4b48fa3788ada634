#!/usr/bin/env bash
# The test suite under sanitizers, each in its own build folder (GCC's runtimes; -O1 keeps the
# builds and runs short). Any report fails the run (-fno-sanitize-recover, halt_on_error).
#   scripts/sanitize.sh [scope ...]        (default: parsers)
# parsers: build-asan/ with AddressSanitizer + UndefinedBehaviorSanitizer, the core suite
#   (admission limits, the strict number grammar, parameters) and the fuzz corpus replay (every
#   kept input of the PCD, PLY, XYZ, LAS, OctoMap, .mpmap and number targets, the issue's
#   reproductions among them): the map area alone, no planner, so it is the cheap one.
# asan: build-asan/ for every target, every GoogleTest suite (the CLI and server suites run the
#   instrumented mpbench) and the browser end-to-end test against the instrumented server; not
#   the JavaScript and Python unit tests (web.unit, scripts.*), which run none of our C++.
# tsan: build-tsan/ with ThreadSanitizer over the concurrency tests (TSAN_PATTERN): the runner's
#   thread pool, the job queue (the server's and the database's task leases) and its workers,
#   the event hub, the response caches and the lattice cache, child processes killed from
#   another thread, the planners run from two threads at once, trial pages read while written.
# full: asan then tsan.
# Costs (cold and warm ccache) and what CI runs are in docs/benchmarks.md, "Sanitizers in CI".
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -gt 0 ] || set -- parsers
jobs=${JOBS:-2}
# Unity builds (batches of 8 sources per translation unit): the instrumented builds are made from
# scratch in CI, and merging sources halves their compile time (each batch parses the headers and
# instantiates the json, Eigen and GoogleTest templates once); docs/benchmarks.md has the numbers.
common=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -g1" -DMPBENCH_BUILD_BENCH=OFF
  -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=8)
export ASAN_OPTIONS=abort_on_error=1:detect_leaks=0:strict_string_checks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp"
# A report ends the test process at once (_exit), so a server it started is left running with
# the test's output pipe open, and ctest would wait for that pipe for ever: a per-test timeout
# ends the wait (the test fails, with the report in its output).
timeout=(--timeout 1800)
TSAN_PATTERN='^(experiment\.RunnerTest|server\.|db\.(TaskQueue|TrialPages)|core\.ChildProcess'
TSAN_PATTERN+='|frontend\..*(TwoThreads|AcrossThreads))'
TSAN_TARGETS=(mpbench mpbench_experiment_tests mpbench_server_tests mpbench_db_tests
  mpbench_core_tests mpbench_frontend_tests)

asan_configure() {
  cmake -S . -B build-asan "${common[@]}" -DMPBENCH_SANITIZE=address,undefined >/dev/null
}

# TSan's runtime (GCC 12, LLVM < 18) maps its shadow at fixed addresses and aborts with
# "unexpected memory mapping" when the kernel randomises mmap with more than 28 bits (some newer
# kernels use 32); without address randomisation it runs anywhere. The build runs the test
# executables too (GoogleTest discovery), so it goes through here as well.
tsan_run() {
  local bits
  bits=$(cat /proc/sys/vm/mmap_rnd_bits 2>/dev/null || echo 28)
  if [ "$bits" -gt 28 ]; then setarch "$(uname -m)" -R "$@"; else "$@"; fi
}

# Each step's start in the log (as in scripts/test.sh).
step() { echo "== sanitize.sh: $1 at $(date -u +%H:%M:%S) UTC, ${SECONDS} s in"; }

for scope in "$@"; do
  case "$scope" in
    parsers)
      echo "sanitize: ASan + UBSan, core suite and fuzz corpus replay (build-asan/)"
      asan_configure
      step "parsers build"
      cmake --build build-asan -j"$jobs" --target mpbench_core_tests mpbench_fuzz_tests
      step "parsers tests"
      ctest --test-dir build-asan --output-on-failure -j"$jobs" -R '^(core|fuzz)\.'
      ;;
    asan)
      echo "sanitize: ASan + UBSan, every GoogleTest suite (build-asan/)"
      asan_configure
      step "asan build"
      cmake --build build-asan -j"$jobs"
      step "asan tests"
      ctest --test-dir build-asan --output-on-failure -j"$jobs" "${timeout[@]}" -E '^(web\.unit|scripts\..*)$'
      ;;
    tsan)
      echo "sanitize: TSan, the concurrency tests (build-tsan/)"
      cmake -S . -B build-tsan "${common[@]}" -DMPBENCH_SANITIZE=thread >/dev/null
      step "tsan build"
      tsan_run cmake --build build-tsan -j"$jobs" --target "${TSAN_TARGETS[@]}"  # test discovery runs them
      step "tsan tests"
      tsan_run ctest --test-dir build-tsan --output-on-failure -j"$jobs" "${timeout[@]}" -R "$TSAN_PATTERN"
      ;;
    full) bash "$0" asan tsan ;;
    *)
      echo "usage: scripts/sanitize.sh [parsers|asan|tsan|full ...]" >&2
      exit 2
      ;;
  esac
done
