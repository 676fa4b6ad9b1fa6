#!/usr/bin/env bash
# The README's test command: install what is missing, build, run every test (ctest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_BUILD_DIR:-$root/build}"
bash "$root/scripts/build.sh"
ctest --test-dir "$build_dir" --output-on-failure -j"$(nproc)" "$@"
