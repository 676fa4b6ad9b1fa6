#!/usr/bin/env python3
"""Per-scenario table of a `motomu run` output directory (DIR/cases/*.jsonl).

The harness summary pools all scenarios of a suite; a suite of error variants
(benchmarks/suites/production.yaml) needs one row per scenario. For each scenario and
estimator, at the reference excitation over all seeds: converged fraction of the friction
steps (initial window excluded, failed cases count as not converged), median adaption delay of
the converged steps, median per-run RMSE; and the excitation threshold on the suite's grid
(docs/harness.md rule: lowest grid value from which on every grid value reaches the required
fraction, compared in integers). Prints Markdown; standard library only.

usage: production_table.py RESULTS_DIR [--baseline SCENARIO_NAME]
"""
import statistics
import sys

from case_files import load


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    directory = args[0]
    baseline = args[args.index("--baseline") + 1] if "--baseline" in args else None
    run, cases = load(directory)
    names = run["estimator_names"]
    m, seeds = len(names), run["seeds"]
    excitations = run["excitations"]
    sweep = excitations[: run["sweep_size"]]
    ref = run["reference_index"]
    need = run["required_fraction"]
    # counts[(scenario, excitation index, estimator)] = [converged, total, delays, rmses]
    stats = {}
    for cid, c in cases.items():
        est = cid % m
        rest = cid // m
        rest //= seeds
        e = rest % len(excitations)
        s = rest // len(excitations)
        st = stats.setdefault((s, e, est), [0, 0, [], []])
        n_steps = len(run["scenarios"][s]["step_times"])
        st[1] += n_steps
        if not c.get("ok"):
            continue
        for w in c["windows"]:
            if w["index"] == 0:
                continue
            if w["converged"]:
                st[0] += 1
                st[2].append(w["delay_s"])
        if c.get("rmse") is not None:
            st[3].append(c["rmse"])

    def threshold(s, est):
        best = None
        for i in reversed(range(len(sweep))):
            conv, total = stats.get((s, i, est), [0, 0])[:2]
            if total == 0 or 100 * conv < round(100 * need) * total:
                break
            best = sweep[i]
        return best

    def fmt(v, spec):
        return "-" if v is None else format(v, spec)

    rows = []
    for s, sc in enumerate(run["scenarios"]):
        row = {"name": sc["name"]}
        for est in range(m):
            conv, total, delays, rmses = stats.get((s, ref, est), [0, 0, [], []])
            row[est] = (
                conv / total if total else None,
                statistics.median(delays) if delays else None,
                statistics.median(rmses) if rmses else None,
                threshold(s, est),
            )
        rows.append(row)
    base = next((r for r in rows if r["name"] == baseline), None)
    print(
        "Reference excitation %.2f, %d seed(s), grid %s: converged steps / delay median [s] / "
        "RMSE / threshold%s."
        % (
            excitations[ref],
            seeds,
            ", ".join("%g" % e for e in sweep),
            " (delay and RMSE change vs %s in brackets)" % baseline if base else "",
        )
    )
    print()
    print("| scenario | " + " | ".join(names) + " |")
    print("|---|" + "---:|" * m)
    for r in rows:
        cells = []
        for est in range(m):
            f, d, e, t = r[est]
            cell = "%s / %s / %s / %s" % (
                "-" if f is None else "%.0f %%" % (100 * f),
                fmt(d, ".2f"),
                fmt(e, ".3f"),
                fmt(t, ".2f"),
            )
            if base is not None and r is not base:
                bd, be = base[est][1], base[est][2]
                if d is not None and bd is not None and e is not None and be is not None:
                    cell += " (%+.2f, %+.3f)" % (d - bd, e - be)
            cells.append(cell)
        print("| %s | %s |" % (r["name"], " | ".join(cells)))


if __name__ == "__main__":
    main()
