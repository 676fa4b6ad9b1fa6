#!/usr/bin/env bash
# The README's main job: install what is missing, build, run the default benchmark suite
# (benchmarks/suites/paper.yaml) and print the comparison table. Extra arguments go to
# `motomu run` (e.g. --quick, --seeds 5). Outputs: ${MOTOMU_RESULTS:-results/paper}.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_BUILD_DIR:-$root/build}"
out="${MOTOMU_RESULTS:-$root/results/paper}"
bash "$root/scripts/build.sh"
"$build_dir/benchmarks/motomu" run "$root/benchmarks/suites/paper.yaml" --out "$out" \
  --jobs "$(nproc)" "$@"
