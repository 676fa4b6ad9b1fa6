#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (docs/reliability.md):
# builds ${MOTOMU_SANITIZE_BUILD_DIR:-build-asan} (scripts/sanitize_build.sh: clang, tests and
# fuzz targets) and runs the ctest suite there. Any sanitizer report aborts the process under
# test, so the test fails. MOTOMU_SANITIZE_ALL=1 runs every test; by default the tests listed in
# scripts/sanitize_skip.txt (long Ipopt-bound loops whose code the other tests cover, see
# docs/reliability.md) are left out to keep CI within its time. Extra arguments go to ctest.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_SANITIZE_BUILD_DIR:-$root/build-asan}"
bash "$root/scripts/sanitize_build.sh"
# Leak checking is off by default: the third-party solvers (Ipopt, MUMPS) are not built with
# the sanitizers; ASAN_OPTIONS=detect_leaks=1 turns it on.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
exclude=()
if [ "${MOTOMU_SANITIZE_ALL:-0}" != "1" ]; then
  pattern=$(grep -v '^#' "$root/scripts/sanitize_skip.txt" | grep -v '^$' | paste -sd'|' -)
  [ -n "$pattern" ] && exclude=(-E "$pattern")
fi
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" "${exclude[@]}" "$@"
