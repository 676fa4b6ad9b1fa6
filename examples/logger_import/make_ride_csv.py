#!/usr/bin/env python3
"""Writes ride.csv, a logger-style recording, from a simulated motomu log (docs/log_import.md,
"Worked example").

    motomu simulate scenario.yaml -o sim.csv
    python3 make_ride_csv.py sim.csv ride.csv        # bike.yaml beside this script

What a logger records instead of the canonical t,T1,T2,ax,omega1,omega2 (SI):
  "Time [ms]"          integer ms since the logger started (starts at 734 512 ms)
  "WheelSpdF [km/h]"   front wheel speed omega1 * radius_front * 3.6, 0.01 km/h, 500 Hz
  "WheelPulseR [Hz]"   rear ABS pulse frequency omega2 * 48 / (2 pi), 0.1 Hz, 500 Hz
  "AccX [g]"           a_x / 9.80665, 0.0001 g, 500 Hz
  "BrkPressF [bar]"    front line pressure -T1 / (front caliper gain), 0.01 bar, 500 Hz
  "BrkPressR [bar]"    rear line pressure (T2 < 0) / (assumed rear caliper gain), 500 Hz
  "EngTorque [Nm]"     engine torque T2 / (efficiency * overall ratio), 0.1 N m, 100 Hz
  "EngSpd [rpm]"       omega2 * overall ratio (rpm), 100 Hz; while the clutch is pulled the
                       engine speed is not the wheel's times the ratio (a throttle blip)
  "Gear"               engaged gear, 20 Hz: up above 6500 rpm, down below 4000 rpm
  "Clutch"             1 while the clutch lever is pulled (0.15 s before to 0.25 s after a
                       downshift), 0 else, 20 Hz
  "Lap"                an extra column the import ignores
A channel's field is empty in the rows between its samples (a 500 Hz time base). Only the
standard library and PyYAML (for bike.yaml) are needed.
"""
import csv
import math
import os
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
TEETH = 48
G = 9.80665
# The import's assumed rear caliper (no `brakes: {rear: ...}` in bike.yaml): one 34 mm
# piston, pad friction 0.40, effective radius 0.105 m, one disc (BrakeCaliper::assumedRear).
REAR_GAIN = math.pi * 0.017**2 * 0.40 * 0.105 * 2 * 1 * 1e5  # N m per bar
START_MS = 734512


def main(sim_path, out_path):
    with open(os.path.join(HERE, "bike.yaml")) as f:
        bike = yaml.safe_load(f)
    d = bike["drivetrain"]
    ratios = [d["primary_ratio"] * g * d["final_ratio"] for g in d["gear_ratios"]]
    eff = d.get("efficiency", 1.0)
    c = bike["brakes"]["front"]
    front_gain = (c["piston_area"] * c["pad_friction"] * c["effective_radius"] * 2
                  * c.get("discs", 1) * 1e5)
    with open(sim_path) as f:
        rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    rpm = lambda w, g: w * ratios[g - 1] * 60 / (2 * math.pi)
    # Gears first (shift schedule on the wheel speed), then the clutch windows around the
    # downshifts.
    gear, gears = 3, []
    for r in rows:
        if rpm(r["omega2"], gear) > 6500 and gear < len(ratios):
            gear += 1
        elif rpm(r["omega2"], gear) < 4000 and gear > 1:
            gear -= 1
        gears.append(gear)
    downshifts = [rows[k]["t"] for k in range(1, len(rows)) if gears[k] < gears[k - 1]]
    pulled = lambda t: any(s - 0.15 <= t < s + 0.25 for s in downshifts)
    header = ["Time [ms]", "WheelSpdF [km/h]", "WheelPulseR [Hz]", "AccX [g]",
              "BrkPressF [bar]", "BrkPressR [bar]", "EngTorque [Nm]", "EngSpd [rpm]", "Gear",
              "Clutch", "Lap"]
    with open(out_path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        f.write("# logger export, bike: example sport tourer, channel rates 500/100/20 Hz\n")
        w.writerow(header)
        for k, r in enumerate(rows):
            ms = round(r["t"] * 1000)
            if ms % 2:
                continue  # 500 Hz time base
            t2, g = r["T2"], gears[k]
            clutch = pulled(r["t"])
            fields = [START_MS + ms,
                      f"{r['omega1'] * bike['radius_front'] * 3.6:.2f}",
                      f"{r['omega2'] * TEETH / (2 * math.pi):.1f}",
                      f"{r['ax'] / G:.4f}",
                      f"{max(-r['T1'], 0.0) / front_gain + 0.0:.2f}",
                      f"{max(-t2, 0.0) / REAR_GAIN + 0.0:.2f}", "", "", "", "", ""]
            if ms % 10 == 0:  # 100 Hz engine channels
                fields[6] = f"{max(t2, 0.0) / (eff * ratios[g - 1]):.1f}"
                blip = 1.0 + 0.25 * clutch
                fields[7] = f"{rpm(r['omega2'], g) * blip:.0f}"
            if ms % 50 == 0:  # 20 Hz gear and clutch
                fields[8], fields[9] = str(g), "1" if clutch else "0"
                fields[10] = "1"
            w.writerow(fields)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: make_ride_csv.py SIM.csv RIDE.csv")
    main(sys.argv[1], sys.argv[2])
