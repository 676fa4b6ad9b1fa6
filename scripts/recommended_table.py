#!/usr/bin/env python3
"""Per-condition table of `motomu run` output directories (DIR/cases/*.jsonl) of the
recommended suites (benchmarks/suites/recommended.yaml, recommended_production.yaml).

A scenario's condition is its name up to the first '.' (matched.paper_sawtooth -> matched);
names without a dot form the condition "all". For each condition and estimator, over the
condition's scenarios and the run's seeds (failed cases count as not converged, the initial
window is excluded, docs/harness.md):
  - converged fraction of the friction steps at e = 0.7 and e = 0.8,
  - the excitation threshold on the run's grid (the excitationThreshold rule: the lowest grid
    value from which on every grid value reaches the required fraction, in integers),
  - the median adaption delay of the converged steps at e = 0.8,
  - the maximum over-estimation time after a downward step at e = 0.8 (over steps and seeds),
  - delay / information delay with the tyre unknown: the median delay at e = 0.8 over the
    median info_delay_unknown_tyre_s of the steps at e = 0.8 (docs/information.md).
A last row per condition gives the information bound itself: the fraction of steps with an
information delay (tyre unknown) at 0.7 / 0.8, its threshold and median at 0.8, and the
known-tyre median at 0.8 in brackets. Prints Markdown; standard library only.

usage: recommended_table.py RESULTS_DIR [RESULTS_DIR ...]
"""
import statistics
import sys

from case_files import load


def condition(name):
    return name.split(".", 1)[0] if "." in name else "all"


def median(values):
    return statistics.median(values) if values else None


def fmt(v, spec, none="-"):
    return none if v is None else format(v, spec)


def pct(num, den):
    return "-" if not den else "%.0f %%" % (100.0 * num / den)


class Acc:
    """Counts of one (condition, estimator) or of the bound of one condition."""

    def __init__(self, n_exc):
        self.conv = [0] * n_exc
        self.total = [0] * n_exc
        self.delays = [[] for _ in range(n_exc)]
        self.over = [[] for _ in range(n_exc)]
        self.info = [[] for _ in range(n_exc)]
        self.info_known = [[] for _ in range(n_exc)]


def threshold(acc, sweep_size, excitations, need):
    best = None
    for i in reversed(range(sweep_size)):
        if acc.total[i] == 0 or 100 * acc.conv[i] < round(100 * need) * acc.total[i]:
            break
        best = excitations[i]
    return best


def table(directory):
    run, cases = load(directory)
    names = run["estimator_names"]
    m, seeds = len(names), run["seeds"]
    exc = run["excitations"]
    n_exc, sweep_size = len(exc), run["sweep_size"]
    need = run["required_fraction"]

    def index_of(e):
        return next((i for i, x in enumerate(exc) if abs(x - e) < 1e-9), None)

    i07, i08 = index_of(0.7), index_of(0.8)
    conds = []
    for sc in run["scenarios"]:
        if condition(sc["name"]) not in conds:
            conds.append(condition(sc["name"]))
    acc = {(c, est): Acc(n_exc) for c in conds for est in range(m)}
    bound = {c: Acc(n_exc) for c in conds}
    bound_groups = set()
    for cid, c in sorted(cases.items()):
        est = cid % m
        group = cid // m
        e = (group // seeds) % n_exc
        s = group // seeds // n_exc
        cond = condition(run["scenarios"][s]["name"])
        n_steps = len(run["scenarios"][s]["step_times"])
        a = acc[(cond, est)]
        a.total[e] += n_steps
        first_of_group = group not in bound_groups and c.get("ok")
        if first_of_group:
            bound_groups.add(group)
            bound[cond].total[e] += n_steps
        if not c.get("ok"):
            continue
        for w in c["windows"]:
            if w["index"] == 0:
                continue
            if w["converged"]:
                a.conv[e] += 1
                a.delays[e].append(w["delay_s"])
            if w["mu_after"] < w["mu_before"]:
                a.over[e].append(w["overestimate_s"])
            u = w.get("info_delay_unknown_tyre_s")
            if u is not None:
                a.info[e].append(u)
            if first_of_group:
                if u is not None:
                    bound[cond].conv[e] += 1
                    bound[cond].info[e].append(u)
                if w.get("info_delay_s") is not None:
                    bound[cond].info_known[e].append(w["info_delay_s"])

    print("## %s (%d seed(s) per scenario, grid %s)" % (
        run["suite_name"], seeds, ", ".join("%g" % x for x in exc[:sweep_size])))
    print()
    print("| condition | estimator | converged at 0.7 | converged at 0.8 | threshold | "
          "median delay at 0.8 [s] | max over-estimation after downward steps at 0.8 [s] | "
          "delay / information delay, tyre unknown |")
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for cond in conds:
        for est in range(m):
            a = acc[(cond, est)]
            d = median(a.delays[i08]) if i08 is not None else None
            info = median(a.info[i08]) if i08 is not None else None
            over = max(a.over[i08]) if i08 is not None and a.over[i08] else None
            ratio = d / info if d is not None and info else None
            print("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                cond, names[est],
                pct(a.conv[i07], a.total[i07]) if i07 is not None else "-",
                pct(a.conv[i08], a.total[i08]) if i08 is not None else "-",
                fmt(threshold(a, sweep_size, exc, need), ".2f", "none"),
                fmt(d, ".2f"), fmt(over, ".2f"), fmt(ratio, ".0f")))
        b = bound[cond]
        bd = median(b.info[i08]) if i08 is not None else None
        bk = median(b.info_known[i08]) if i08 is not None else None
        print("| %s | information bound, tyre unknown (known) | %s | %s | %s | %s (%s) | - | 1 |" % (
            cond,
            pct(b.conv[i07], b.total[i07]) if i07 is not None else "-",
            pct(b.conv[i08], b.total[i08]) if i08 is not None else "-",
            fmt(threshold(b, sweep_size, exc, need), ".2f", "none"),
            fmt(bd, ".3f"), fmt(bk, ".3f")))
    print()


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for directory in sys.argv[1:]:
        table(directory)


if __name__ == "__main__":
    main()
