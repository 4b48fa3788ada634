#!/usr/bin/env bash
# Fuzzes the parsers the server and CLI expose (fuzz/*_fuzzer.cpp) with libFuzzer under
# AddressSanitizer and UndefinedBehaviorSanitizer: builds build-fuzz/ with clang, runs each
# target for --runs executions from its corpus fuzz/corpus/<target>/ (seeds: real files from
# PCL's writers, our exports, the issue's reproductions), and reports executions, corpus size,
# peak RSS and the slowest input. Any crash, sanitizer report, broken property or input slower
# than --timeout seconds fails the run and is kept under build-fuzz/artifacts/: fix it, then add
# the input to fuzz/corpus/<target>/ so tests/fuzz replays it from then on.
#   scripts/fuzz.sh [--runs N] [--timeout S] [--merge] [target ...]
# --merge adds the inputs that found new coverage to fuzz/corpus/ (minimised, -merge=1).
set -euo pipefail
cd "$(dirname "$0")/.."
runs=100000
timeout=1
merge=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --merge) merge=1; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(pcd ply xyz las octomap mpmap spec numbers)

bash scripts/setup.sh --fuzz >/dev/null  # clang 14 and libFuzzer, if missing
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS_RELEASE="-O1 -g" -DMPBENCH_FUZZ=ON -DMPBENCH_SANITIZE=address,undefined \
  -DMPBENCH_BUILD_TESTS=OFF -DMPBENCH_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"${JOBS:-2}" --target $(printf '%s_fuzzer ' "${targets[@]}")

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
mkdir -p build-fuzz/artifacts
status=0
printf '%-8s %12s %8s %10s %8s\n' target executions corpus peak_MB result
for t in "${targets[@]}"; do
  work=build-fuzz/corpus/$t
  mkdir -p "$work"
  log=build-fuzz/$t.log
  set +e
  "build-fuzz/fuzz/${t}_fuzzer" -runs="$runs" -timeout="$timeout" -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$t-" \
    "$work" "fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  corpus=$(( $(find "$work" -type f | wc -l) + $(find "fuzz/corpus/$t" -type f | wc -l) ))
  result=ok
  if [ $rc -ne 0 ]; then result="FAILED (see $log)"; status=1; fi
  printf '%-8s %12s %8s %10s %8s\n' "$t" "${execs:-?}" "$corpus" "${rss:-?}" "$result"
  if [ $merge -eq 1 ] && [ $rc -eq 0 ]; then
    "build-fuzz/fuzz/${t}_fuzzer" -merge=1 -timeout="$timeout" "fuzz/corpus/$t" "$work" \
      >"build-fuzz/$t.merge.log" 2>&1
  fi
done
exit $status
