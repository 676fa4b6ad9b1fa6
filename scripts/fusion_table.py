#!/usr/bin/env python3
"""Per-step fusion results from a `motomu run benchmarks/suites/fusion.yaml` output directory:
for every scenario step, estimator and excitation the median (over seeds) adaption delay
(s, "-" = not converged in some run) and the max over-estimation time (s); markdown on stdout.
Usage: scripts/fusion_table.py RUN_DIR"""
import glob
import json
import statistics
import sys
from collections import defaultdict


def main(run_dir):
    summary = json.load(open(f"{run_dir}/summary.json"))
    scenarios = summary["settings"]["scenarios"]
    # Case ids enumerate scenario, excitation, seed, estimator (estimator fastest; the
    # reference excitation is a sweep value in fusion.yaml).
    excs = summary["settings"]["sweep"]
    seeds = summary["settings"]["seeds"]
    n_est = len(summary["estimators"])
    rows = defaultdict(list)  # (scenario, step, estimator, e) -> [(delay, over, mu0, mu1)]
    for path in glob.glob(f"{run_dir}/cases/*.jsonl"):
        for line in open(path):
            c = json.loads(line)
            if not c.get("ok"):
                continue
            for w in c["windows"]:
                if w["index"] == 0:
                    continue
                group = c["id"] // n_est
                scenario = group // (len(excs) * seeds)
                e = excs[(group // seeds) % len(excs)]
                key = (scenario, w["index"], c["estimator"], e)
                rows[key].append((w.get("delay_s"), w["overestimate_s"], w["mu_before"],
                                  w["mu_after"]))
    estimators = list(summary["estimators"].keys())
    excitations = sorted({k[3] for k in rows})
    for si, sc in enumerate(scenarios):
        print(f"\n### {sc['name']}\n")
        print("| step | t (s) | mu | e | " + " | ".join(estimators) + " |")
        print("|---|---|---|---|" + "---|" * len(estimators))
        for step, t in enumerate(sc["step_times"], start=1):
            for e in excitations:
                cells, mu = [], ""
                for est in estimators:
                    runs = rows.get((si, step, est, e), [])
                    if not runs:
                        cells.append("n/a")
                        continue
                    mu = f"{runs[0][2]:.2f} -> {runs[0][3]:.2f}"
                    delays = [d for d, _, _, _ in runs]
                    d = ("%.2f" % statistics.median(delays)) if all(
                        x is not None for x in delays) else "-"
                    over = max(o for _, o, _, _ in runs)
                    cells.append(f"{d} / {over:.2f}")
                print(f"| {step} | {t:g} | {mu} | {e:g} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
