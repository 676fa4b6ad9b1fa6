#!/usr/bin/env bash
# The README's test command: install what is missing, build, run every test (ctest); then the
# same tests under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test_sanitize.sh, a
# clang build in build-asan) and a 30 s libFuzzer run of each reader (scripts/fuzz.sh, same
# build). docs/reliability.md has the stages, what each covers and their measured times.
# MOTOMU_TEST_FAST=1 runs the plain build and tests only. Extra arguments go to the plain ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" "$@"
if [ "${MOTOMU_TEST_FAST:-0}" != "1" ]; then
  bash "$root/scripts/test_sanitize.sh"
  bash "$root/scripts/fuzz.sh" "${MOTOMU_FUZZ_SECONDS:-30}"
fi
