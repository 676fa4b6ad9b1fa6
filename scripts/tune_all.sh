#!/usr/bin/env bash
# Tunes ekf-paper, ekf, ekf-fitted and mhe on benchmarks/suites/tuning.yaml (the same training data and the
# same evaluation budget for each, docs/tuning.md) and writes
# benchmarks/estimators/NAME-tuned.yaml and results/tuning/NAME.json. Extra arguments go to every
# `motomu tune` call (e.g. --jobs 2).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_BUILD_DIR:-$root/build}"
mkdir -p "$root/results/tuning"
for name in ekf-paper ekf ekf-fitted mhe; do
  /usr/bin/time -f "$name: %e s wall, %M kB peak" \
    "$build_dir/benchmarks/motomu" tune "$root/benchmarks/suites/tuning.yaml" --estimator "$name" \
    --out "$root/benchmarks/estimators/$name-tuned.yaml" \
    --report "$root/results/tuning/$name.json" "$@"
done
