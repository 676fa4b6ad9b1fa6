#!/usr/bin/env bash
# libFuzzer runs of the input readers (docs/reliability.md): builds the fuzz targets in the
# sanitizer build ${MOTOMU_SANITIZE_BUILD_DIR:-build-asan} (scripts/sanitize_build.sh: clang,
# -DMOTOMU_FUZZ=ON) and runs each for SECONDS (default 30) or, with --runs N, for N executions.
# `--runs ci` gives each target its own fixed count (below: about 20-25 s each on CI's 2-core
# machine; how they were chosen: docs/reliability.md), so that a slower machine runs as far as
# a faster one (a time limit stopped it at other inputs). Seeds: the shipped and the broken
# test files and the small hand-made ones of fuzz/corpus/; the growing corpus and any crash
# input stay in the build directory (corpus/, artifacts/).
#   bash scripts/fuzz.sh [SECONDS] [--runs N|ci] [TARGET...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_SANITIZE_BUILD_DIR:-$root/build-asan}"
seconds=30
runs=""
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    fuzz_*) targets+=("$1"); shift ;;
    *) seconds="$1"; shift ;;
  esac
done
[ ${#targets[@]} -eq 0 ] && targets=(fuzz_tir fuzz_mf fuzz_yaml_config fuzz_log_csv fuzz_signal
  fuzz_log_import fuzz_fit_data fuzz_wetness_model)

MOTOMU_SANITIZE_BUILD_DIR="$build_dir" bash "$root/scripts/sanitize_build.sh" "${targets[@]}"

ci_runs_for() {
  case "$1" in
    fuzz_tir|fuzz_mf) echo 150000 ;;
    fuzz_yaml_config) echo 4000 ;;
    fuzz_log_csv) echo 120000 ;;
    fuzz_signal) echo 80000 ;;
    fuzz_log_import) echo 22000 ;;
    fuzz_fit_data) echo 80000 ;;
    fuzz_wetness_model) echo 18000 ;;
  esac
}

seeds_for() {
  case "$1" in
    fuzz_tir|fuzz_mf) echo "$root/data/tyres $root/tests/data/tyres $root/tests/data/tir_broken" ;;
    fuzz_yaml_config)
      echo "$root/benchmarks/scenarios $root/benchmarks/estimators $root/benchmarks/suites" \
           "$root/data/bikes $root/tests/data/scenarios_broken $root/tests/data/suites_broken" ;;
    fuzz_log_csv) echo "$root/fuzz/corpus/log $root/tests/data/scenarios_broken" ;;
    # the first byte chooses the reader: the seeds carry it (fuzz/corpus/fuzz_signal)
    fuzz_signal) echo "$root/fuzz/corpus/fuzz_signal" ;;
    # description NUL CSV
    fuzz_log_import) echo "$root/fuzz/corpus/fuzz_log_import" ;;
    fuzz_fit_data) echo "$root/fuzz/corpus/fuzz_fit_data $root/data/road_tests" ;;
    fuzz_wetness_model) echo "$root/fuzz/corpus/fuzz_wetness_model $root/data/wetness" ;;
  esac
}

# Leaks of the third-party solvers are not findings of the readers; ASan/UBSan reports are.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Most targets write each input to a scratch file (fuzz/src/fuzz_support.hpp): on a memory file
# system when there is one (2,000 executions of a file-writing target on the loaded machine:
# 203 s wall in /tmp on ext4, 56 s in /dev/shm).
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
status=0
for t in "${targets[@]}"; do
  corpus="$build_dir/corpus/$t"
  artifacts="$build_dir/artifacts/$t/"
  mkdir -p "$corpus" "$artifacts"
  limit=(-max_total_time="$seconds")
  [ -n "$runs" ] && limit=(-runs="$runs")
  [ "$runs" = "ci" ] && limit=(-runs="$(ci_runs_for "$t")")
  # shellcheck disable=SC2046
  # A fixed seed (MOTOMU_FUZZ_SEED, default 1): the same mutations on every machine.
  if ! "$build_dir/fuzz/$t" "${limit[@]}" -seed="${MOTOMU_FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 \
      -artifact_prefix="$artifacts" "$corpus" $(seeds_for "$t") 2>"$build_dir/$t.log"; then
    echo "fuzz: $t FOUND A PROBLEM (inputs in $artifacts, log $build_dir/$t.log)" >&2
    tail -40 "$build_dir/$t.log" >&2
    status=1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build_dir/$t.log" | grep -o '[0-9]*$' || echo "?")
  secs=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$build_dir/$t.log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $t: $execs executions ($secs/s), corpus $(ls "$corpus" | wc -l) files"
done
exit $status
