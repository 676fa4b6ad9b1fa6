#!/usr/bin/env bash
# The README's test command: install what is missing, build, build the API reference (Doxygen,
# warnings are errors), run every test (ctest); then the same tests under AddressSanitizer +
# UndefinedBehaviorSanitizer (scripts/test_sanitize.sh, a clang build in build-asan) and a
# libFuzzer run of each reader with a fixed number of executions (scripts/fuzz.sh --runs ci,
# same build). docs/reliability.md has the stages, what each covers and their measured times.
# MOTOMU_TEST_FAST=1 runs the plain build and tests only. Extra arguments go to the plain ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh"
# The API reference: any Doxygen warning in a public header fails (docs/architecture.md,
# "API reference"); no doxygen is an error here, not a skip.
if ! command -v doxygen >/dev/null; then
  echo "test.sh: doxygen not found (scripts/setup.sh installs it)" >&2
  exit 1
fi
cmake --build "$build_dir" --target docs
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" "$@"
# The Slurm test is reported SKIPPED (not passed) where no cluster can run: repeat its banner.
if grep -q "SLURM TEST SKIPPED" "$build_dir/Testing/Temporary/LastTest.log" 2>/dev/null; then
  grep -h -B1 -A3 "SLURM TEST SKIPPED" "$build_dir/Testing/Temporary/LastTest.log" >&2
fi
if [ "${MOTOMU_TEST_FAST:-0}" != "1" ]; then
  bash "$root/scripts/test_sanitize.sh"
  # A fixed number of executions per reader (as far on a slow machine as on a fast one);
  # MOTOMU_FUZZ_SECONDS=S runs each for S seconds instead.
  if [ -n "${MOTOMU_FUZZ_SECONDS:-}" ]; then
    bash "$root/scripts/fuzz.sh" "$MOTOMU_FUZZ_SECONDS"
  else
    bash "$root/scripts/fuzz.sh" --runs ci
  fi
fi
