#!/usr/bin/env bash
# Installs missing packages, configures and builds motomu (Release) into ${MOTOMU_BUILD_DIR:-build}.
# Ninja when it is installed (a new build directory only: an existing one keeps its generator),
# ccache as the compiler launcher when it is installed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_BUILD_DIR:-$root/build}"
bash "$root/scripts/setup.sh"
args=()
if [ ! -f "$build_dir/CMakeCache.txt" ] && command -v ninja >/dev/null; then
  args+=(-G Ninja)
fi
command -v ccache >/dev/null && args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release "${args[@]}" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
