#!/usr/bin/env python3
"""Paste the tables of a finished `motomu run` into README.md and docs/results/main_job.md, so
that the results they show are the command's own output, never typed in.

    python3 scripts/readme_results.py results/paper [--readme README.md]
                                      [--full docs/results/main_job.md]

In each file, everything between the lines `<!-- results:begin -->` and `<!-- results:end -->`
is replaced by a line saying how long the run took, with how many jobs, at which commit and
from which file (DIR/summary.json, the git checkout of DIR), followed by
- in the README: the headline of DIR/comparison.md, i.e. its first paragraph (suite, seeds,
  failed cases), its first table (one row per estimator) and the paragraph after it when that
  is the information-limit note;
- in the full document: the whole of DIR/comparison.md (cost, per-step delays, sweep,
  over-estimation tables).
Both files are checked before either is written. Exits with status 2, naming the file, when
the markers or the outputs are missing or comparison.md has no table.
"""
import argparse
import json
import pathlib
import subprocess
import sys

BEGIN = "<!-- results:begin -->"
END = "<!-- results:end -->"
ROOT = pathlib.Path(__file__).resolve().parent.parent


def fail(msg):
    print(f"readme_results.py: {msg}", file=sys.stderr)
    sys.exit(2)


def headline(table, source):
    """The first paragraph, the first table and an information-limit paragraph right after it."""
    lines = table.splitlines()
    first = next((i for i, line in enumerate(lines) if line.startswith("|")), None)
    if first is None:
        fail(f"{source}: no Markdown table")
    end = first
    while end < len(lines) and lines[end].startswith("|"):
        end += 1
    rest = end
    while rest < len(lines) and not lines[rest].strip():
        rest += 1
    if rest < len(lines) and lines[rest].startswith("Information limit"):
        end = rest
        while end < len(lines) and lines[end].strip():
            end += 1
    return "\n".join(lines[:end]).strip()


def split(path):
    """(text before and including BEGIN, text from END on) of a file with one marker pair."""
    try:
        text = path.read_text()
    except OSError as e:
        fail(f"{path}: {e}")
    if text.count(BEGIN) != 1 or text.count(END) != 1 or text.index(BEGIN) > text.index(END):
        fail(f"{path}: expected one line `{BEGIN}` followed by one line `{END}`")
    return text[: text.index(BEGIN) + len(BEGIN)], text[text.index(END):]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", help="output directory of `motomu run` (summary.json, comparison.md)")
    ap.add_argument("--readme", default=str(ROOT / "README.md"),
                    help="file that gets the headline table (default: README.md)")
    ap.add_argument("--full", default=str(ROOT / "docs" / "results" / "main_job.md"),
                    help="file that gets all tables (default: docs/results/main_job.md)")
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
    targets = [(pathlib.Path(args.readme), headline(table, out / "comparison.md")),
               (pathlib.Path(args.full), table)]
    parts = [split(path) for path, _ in targets]  # every file checked before any is written

    # Provenance: the commit and path of the checkout the results were written in.
    def git(*git_args):
        try:
            return subprocess.run(["git", "-C", str(out.resolve()), *git_args],
                                  capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return ""
    commit = git("rev-parse", "--short", "HEAD") or "unknown"
    top = git("rev-parse", "--show-toplevel")
    shown = out.resolve() / "comparison.md"
    if top:
        shown = shown.relative_to(pathlib.Path(top).resolve())
    line = (f"Wall time {summary['wall_time_s']:.0f} s with `--jobs {summary['jobs']}` "
            f"(commit {commit}, `{shown}`):")
    for (path, body), (head, tail) in zip(targets, parts):
        path.write_text(f"{head}\n{line}\n\n{body}\n{tail}")
        print(f"{path}: results block replaced from {out}")


if __name__ == "__main__":
    main()
