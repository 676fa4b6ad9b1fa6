#!/usr/bin/env bash
# Wetness sensor benchmark: held-out evaluation of the shipped models (fender and engine plate),
# the figures (Fig. 3 analogue, band power over the track, confusion matrices) and, with
# --retrain, the models themselves (data/wetness/*.yaml from benchmarks/wetness/train.yaml).
# Outputs: ${MOTOMU_RESULTS:-results/wetness}. See docs/wetness.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${MOTOMU_BUILD_DIR:-$root/build}"
out="${MOTOMU_RESULTS:-$root/results/wetness}"
motomu="$build_dir/benchmarks/motomu"
suites="$root/benchmarks/wetness"
models="$root/data/wetness"
mkdir -p "$out"
if [ "${1:-}" = "--retrain" ]; then
  "$motomu" wetness train --suite "$suites/train.yaml" --mount fender --out "$models/fender.yaml"
  "$motomu" wetness train --suite "$suites/train.yaml" --mount engine \
    --out "$models/engine_plate.yaml"
fi
for mount in fender engine_plate; do
  "$motomu" wetness evaluate "$suites/heldout.yaml" --mount "$mount" \
    --model "$models/$mount.yaml" --out "$out/heldout_$mount" | tee "$out/heldout_$mount.md"
  # confusion.csv -> "pred true share count" for gnuplot's image style
  awk -F, 'NR > 1 { s = 0; for (c = 2; c <= 6; ++c) s += $c;
                    for (c = 2; c <= 6; ++c) printf "%d %d %.6f %d\n", c - 2, NR - 2,
                                               (s > 0 ? $c / s : 0), $c }' \
    "$out/heldout_$mount/confusion.csv" > "$out/heldout_$mount/confusion.dat"
  gnuplot -e "datafile='$out/heldout_$mount/confusion.dat'; \
              outfile='$out/confusion_$mount.png'; \
              title_text='Held-out confusion ($mount, steady windows)'" \
    "$root/scripts/plot_wetness_confusion.gp"
done
# The track at 80 km/h in 4th gear, both mounts: spectra per water height and band power.
for mount in fender engine_plate; do
  m="${mount%_plate}"
  "$motomu" wetness simulate "$suites/track_80kmh.yaml" --mount "$m" --seed 7 \
    --out "$out/track_$mount.wav" --truth "$out/track_$mount.truth.csv"
  files="" labels=""
  # segments of 5 s: dry, 0.1, dry, 0.3, dry, 1.0, dry, 3.0, dry; from 0.5 s into each one (the
  # spray rises within milliseconds; the first segment is dry from the start)
  for seg_h in "0 0" "1 0.1" "3 0.3" "5 1.0" "7 3.0"; do
    set -- $seg_h
    f="$out/psd_${mount}_$2.csv"
    "$motomu" wetness psd "$out/track_$mount.wav" --out "$f" --segment 1024 \
      --from "$(($1 * 5)).5" --to "$(($1 * 5 + 5))" 2> /dev/null
    files="$files $f" labels="$labels $2"
  done
  band=$(grep '^band_hz' "$models/$mount.yaml" | tr -d '[],' | awk '{print $2, $3}')
  fref=$(awk '/resonance_hz/ {print $2}' "$models/sensor.yaml")
  gnuplot -e "files='$files'; labels='$labels'; outfile='$out/psd_$mount.png'; \
              band_lo=$(echo $band | cut -d' ' -f1); band_hi=$(echo $band | cut -d' ' -f2); \
              f_ref=$fref; mount='$mount'" "$root/scripts/plot_wetness_psd.gp"
  "$motomu" wetness classify "$out/track_$mount.wav" --model "$models/$mount.yaml" \
    --out "$out/wet_$mount.csv" --speed-log "$out/track_$mount.truth.csv"
  gnuplot -e "wetfile='$out/wet_$mount.csv'; truthfile='$out/track_$mount.truth.csv'; \
              outfile='$out/track_$mount.png'; \
              title_text='Band power and water height over track_80kmh ($mount)'" \
    "$root/scripts/plot_wetness_track.gp"
  rm -f "$out/track_$mount.wav"
done
echo "wetness: results in $out"
