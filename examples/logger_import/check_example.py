#!/usr/bin/env python3
"""Checks the logger-import example (ctest logger_import_example): the shipped ride.csv is what
make_ride_csv.py writes from the simulated scenario, and its import reproduces the simulated
log's signals within the logger's resolution.

    python3 check_example.py SIM.csv REGENERATED_RIDE.csv SHIPPED_RIDE.csv IMPORTED_LOG.csv

Exits 1 naming the first mismatch.
"""
import csv
import math
import sys


def rows(path):
    with open(path) as f:
        return list(csv.reader(line for line in f if not line.startswith("#")))


def main(sim_path, regen_path, shipped_path, log_path):
    # 1. The shipped file is the generator's output: every field equal, or for numbers one
    #    unit in the last written digit (a rounding tie on another machine's floating point).
    regen, shipped = rows(regen_path), rows(shipped_path)
    if len(regen) != len(shipped) or regen[0] != shipped[0]:
        sys.exit(f"{shipped_path}: {len(shipped)} rows / header differ from the regenerated "
                 f"{len(regen)} rows")
    for i, (a, b) in enumerate(zip(regen, shipped)):
        for x, y in zip(a, b):
            if x == y:
                continue
            digits = len(y.split(".")[1]) if "." in y else 0
            if not x or not y or abs(float(x) - float(y)) > 1.01 * 10**-digits:
                sys.exit(f"{shipped_path}: row {i + 1}: '{y}', regenerated '{x}'")
    # 2. The import reproduces the simulation within the logger's resolution (0.01 km/h,
    #    0.1 Hz of 48 teeth, 0.0001 g, 0.01 bar of 38.7 N m/bar). T2 within 0.1 N m of engine
    #    torque times the ratio on the engine rows (every 10 ms) away from the clutch and the
    #    gear channel's lag after a shift; the clutch windows missing.
    sim = list(csv.DictReader(open(sim_path)))
    log = list(csv.DictReader(open(log_path)))
    if len(sim) != len(log):
        sys.exit(f"{log_path}: {len(log)} samples, the simulation {len(sim)}")
    tol = {"omega1": 0.01 / 3.6 / 0.294, "omega2": 0.05 * 2 * math.pi / 48, "ax": 0.0005 * 9.81,
           "T1": 0.005 * 38.72 * 1.001}
    t2_checked = t2_missing = 0
    for k, (s, m) in enumerate(zip(sim, log)):
        ms = round(float(s["t"]) * 1000)
        if ms % 2:  # between two 500 Hz rows: the held value of 1 ms before
            continue
        for c, e in tol.items():
            if not abs(float(m[c]) - float(s[c])) <= e:
                sys.exit(f"{log_path}: sample {k} (t = {s['t']} s): {c} {m[c]}, simulated {s[c]}")
        if ms % 10 == 0:
            t2 = float(m["T2"])
            if math.isnan(t2):
                t2_missing += 1
            elif abs(t2 - float(s["T2"])) <= 0.05 * 12.6:
                t2_checked += 1
    engine_rows = len(sim) // 10
    if t2_missing != 40 or t2_checked < engine_rows - t2_missing - 6:
        sys.exit(f"{log_path}: T2 on {t2_checked} of {engine_rows} engine rows, {t2_missing} "
                 "missing (expected 40 in the clutch window and at most 5 after the upshift)")
    print(f"example ok: {len(shipped) - 1} logger rows, T2 on {t2_checked} engine rows, "
          f"{t2_missing} flagged")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    main(*sys.argv[1:])
