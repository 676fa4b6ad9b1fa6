#!/usr/bin/env python3
"""Slip stiffness table of a `motomu run` result directory (benchmarks/suites/tyre_mismatch.yaml).

Reads RESULTS/cases/*.jsonl (the per-case results) and prints, per excitation, estimator and
scenario: converged fraction of the friction steps, median adaption delay, its ratio to the
same estimator on the first scenario (the matched tyres), and for an estimator that estimates
the stiffness the final k against the plant's LKX (median and max |k/LKX - 1| over seeds) and
the fraction of runs whose k counts as learned. Standard library only.

usage: scripts/stiffness_table.py RESULTS [--excitation E ...]
"""
import glob
import json
import os
import statistics
import sys


def load(results):
    run, cases = None, {}
    for path in sorted(glob.glob(os.path.join(results, "cases", "*.jsonl"))):
        with open(path) as f:
            for i, line in enumerate(f):
                d = json.loads(line)
                if i == 0:
                    run = d["run"]
                    continue
                cases[d["id"]] = d
    if run is None:
        sys.exit(f"{results}: no cases/*.jsonl")
    return run, cases


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    results = argv[1]
    wanted = [float(x) for x in argv[argv.index("--excitation") + 1:]] if "--excitation" in argv else None
    run, cases = load(results)
    names = run["estimator_names"]
    scen = [s["name"] for s in run["scenarios"]]
    exc = run["excitations"]
    seeds, m = run["seeds"], len(names)

    def cid(s, e, k, est):
        return ((s * len(exc) + e) * seeds + k) * m + est

    for e, ev in enumerate(exc):
        if wanted is not None and not any(abs(ev - w) < 1e-9 for w in wanted):
            continue
        print(f"\n### e = {ev:.2f}\n")
        print("| estimator | scenario | converged | delay median [s] | delay / matched | "
              "k / LKX median (max) error | k learned |")
        print("|---|---|---:|---:|---:|---:|---:|")
        for est, name in enumerate(names):
            base = None
            for s, sname in enumerate(scen):
                conv, steps, delays, kerr, learned, kcount = 0, 0, [], [], 0, 0
                for k in range(seeds):
                    c = cases.get(cid(s, e, k, est))
                    if c is None:
                        continue
                    for w in c["windows"]:
                        steps += 1
                        if w["converged"]:
                            conv += 1
                            delays.append(w["delay_s"])
                    st = c.get("stiffness")
                    if st and st["count"] > 0:
                        kcount += 1
                        learned += bool(st["learned"])
                        for i in range(st["count"] if st["count"] == 2 else 1):
                            truth = st["plant_lkx"][i]
                            if st["k"][i] is not None and truth:
                                kerr.append(st["k"][i] / truth - 1.0)
                med = statistics.median(delays) if delays else None
                if s == 0:
                    base = med
                ratio = f"{med / base:.2f}" if med is not None and base else "-"
                kcol = (f"{100 * statistics.median([abs(x) for x in kerr]):.1f} % "
                        f"({100 * max(abs(x) for x in kerr):.1f} %)") if kerr else "-"
                lcol = f"{learned}/{kcount}" if kcount else "-"
                frac = f"{100 * conv / steps:.0f} %" if steps else "-"
                mcol = f"{med:.2f}" if med is not None else "n/c"
                print(f"| {name} | {sname} | {frac} | {mcol} | {ratio} | {kcol} | {lcol} |")


if __name__ == "__main__":
    main(sys.argv)
