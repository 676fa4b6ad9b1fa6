#!/usr/bin/env python3
"""Paste the tables of a finished `motomu run` into README.md, so that the README's results are
the command's own output, never typed in.

    python3 scripts/readme_results.py results/paper [--readme README.md]

Replaces everything between the lines `<!-- results:begin -->` and `<!-- results:end -->` with
DIR/comparison.md and a line saying which suite, how many jobs and how long (from
DIR/summary.json). Exits non-zero, naming the file, when the markers or the outputs are missing.
"""
import argparse
import json
import pathlib
import subprocess
import sys

BEGIN = "<!-- results:begin -->"
END = "<!-- results:end -->"


def fail(msg):
    print(f"readme_results.py: {msg}", file=sys.stderr)
    sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="output directory of `motomu run` (summary.json, comparison.md)")
    ap.add_argument("--readme", default=str(pathlib.Path(__file__).resolve().parent.parent / "README.md"))
    args = ap.parse_args()
    out = pathlib.Path(args.results)
    try:
        summary = json.loads((out / "summary.json").read_text())
        table = (out / "comparison.md").read_text().strip()
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{out}: {e}")
    for key in ("suite", "wall_time_s", "jobs", "cases"):
        if key not in summary:
            fail(f"{out / 'summary.json'}: key `{key}` missing (not a motomu run summary)")
    readme = pathlib.Path(args.readme)
    text = readme.read_text()
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        fail(f"{readme}: expected one line `{BEGIN}` followed by one line `{END}`")
    head = text[: text.index(BEGIN) + len(BEGIN)]
    tail = text[text.index(END):]
    # Provenance: the commit and path of the checkout the results were written in.
    def git(*args):
        try:
            return subprocess.run(["git", "-C", str(out.resolve()), *args], capture_output=True,
                                  text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return ""
    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    top = git("rev-parse", "--show-toplevel")
    shown = out.resolve() / "comparison.md"
    if top:
        shown = shown.relative_to(pathlib.Path(top).resolve())
    line = (f"Wall time {summary['wall_time_s']:.0f} s with `--jobs {summary['jobs']}` "
            f"(commit {commit}, `{shown}`):")
    block = f"\n{line}\n\n{table}\n"
    readme.write_text(head + block + tail)
    print(f"{readme}: results block replaced from {out}")


if __name__ == "__main__":
    main()
