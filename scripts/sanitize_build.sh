#!/usr/bin/env bash
# Configures and builds the sanitizer build ${MOTOMU_SANITIZE_BUILD_DIR:-build-asan}
# (docs/reliability.md): clang with -DMOTOMU_FUZZ=ON, i.e. AddressSanitizer + UndefinedBehavior-
# Sanitizer (-fno-sanitize-recover=all) on everything, libFuzzer coverage on the libraries and
# the fuzz targets only, -O1 with line tables; the unit tests and the fuzz targets of fuzz/ in
# one build (no micro benchmarks, no Python module: an instrumented extension cannot be loaded
# into an uninstrumented interpreter).
# Used by scripts/test_sanitize.sh and scripts/fuzz.sh. Extra arguments are build targets.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_SANITIZE_BUILD_DIR:-$root/build-asan}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# Ninja for a new build directory (an existing one keeps its generator).
if [ ! -f "$build_dir/CMakeCache.txt" ] && command -v ninja >/dev/null; then
  launcher+=(-G Ninja)
fi
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" \
  -DMOTOMU_FUZZ=ON -DMOTOMU_BUILD_TESTS=ON -DMOTOMU_BUILD_BENCHMARKS=OFF \
  -DMOTOMU_BUILD_PYTHON=OFF "${launcher[@]}" >/dev/null
if [ $# -gt 0 ]; then
  cmake --build "$build_dir" -j"$(nproc)" --target "$@"
else
  cmake --build "$build_dir" -j"$(nproc)"
fi
