#!/usr/bin/env python3
"""Check that the references in README.md and docs/**/*.md resolve.

    /usr/bin/python3 scripts/check_doc_links.py [--root DIR] [--paths] [FILE.md ...]

Checked, in every Markdown file given (default: README.md and docs/**/*.md):
- Markdown links [text](target) with a relative target: the file exists (relative to the
  document), and a `#fragment` names a heading of that file (GitHub's slug rule);
- a document named in the text (`docs/NAME.md`, `docs/results/NAME.md`, `README.md`,
  `ARCHITECTURE.md`) exists in the repository (`../shared/ARCHITECTURE.md`, the design brief
  outside the repository, is accepted as such);
- a section cited as `docs/NAME.md, "Title"` or `docs/NAME.md ("Title")`: the document has a
  heading or a bold paragraph lead (`**Title.** ...`) that starts with Title;
- without FILE arguments: every docs/**/*.md is linked from docs/index.md;
- with --paths also every backticked repository path (`benchmarks/estimators/ekf.yaml`,
  `ekf/src/`): it exists. Paths with placeholders (capitals such as NAME, `*`, `{`, `<`) and
  paths under build/ or results/ are skipped.

Prints one line per broken reference (FILE:LINE: what) and exits 1 if there is any, else 0.
"""
import argparse
import pathlib
import re
import sys

LINK = re.compile(r"\[([^\]]*)\]\(([^)\s]+)\)")
DOC = re.compile(r"(?<![\w/.-])((?:\.\./shared/)?(?:docs/(?:results/)?[\w.-]+\.md|README\.md|ARCHITECTURE\.md))")
SECTION = re.compile(r"((?:docs/(?:results/)?)?[\w.-]+\.md)\)?(?:,\s*|\s*\(|\s*§\s*)\"([^\"]+)\"")
BACKTICK = re.compile(r"`([^`\s]+)`")
CODE_FENCE = re.compile(r"^\s*(```|~~~)")


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def headings(path, cache={}):
    if path not in cache:
        titles = []
        fenced = False
        for line in path.read_text(encoding="utf-8").splitlines():
            if CODE_FENCE.match(line):
                fenced = not fenced
                continue
            if fenced:
                continue
            if line.startswith("#"):
                titles.append(line.lstrip("#").strip())
            elif line.startswith("**") and "**" in line[2:]:
                # A bold paragraph lead is cited like a section: **Title.** text
                titles.append(line[2:line.index("**", 2)].strip())
        cache[path] = titles
    return cache[path]


def clean_title(title):
    """A heading as it is cited: without Markdown backticks and emphasis."""
    title = title.replace("`", "").replace("*", "").strip()
    return re.sub(r"^\d+\.\s+", "", title)  # "2. Bikes (...)" is cited as "Bikes"


def check_file(md, root, check_paths):
    problems = []
    fenced = False
    top_dirs = {p.name for p in root.iterdir() if p.is_dir() and not p.name.startswith(".")}
    for number, line in enumerate(md.read_text(encoding="utf-8").splitlines(), 1):
        if CODE_FENCE.match(line):
            fenced = not fenced
            continue
        where = f"{md.relative_to(root)}:{number}"
        if not fenced:
            for _, target in LINK.findall(line):
                if re.match(r"^[a-z]+:", target):
                    continue  # http:, https:, mailto:
                file_part, _, fragment = target.partition("#")
                dest = (md.parent / file_part).resolve() if file_part else md.resolve()
                if not dest.exists():
                    problems.append(f"{where}: link target {target} does not exist")
                    continue
                if fragment and dest.suffix == ".md":
                    if fragment not in {slug(h) for h in headings(dest)}:
                        problems.append(f"{where}: {target}: no heading with anchor #{fragment}")
        for name in DOC.findall(line):
            if name == "../shared/ARCHITECTURE.md":
                continue
            if name == "ARCHITECTURE.md":
                problems.append(f"{where}: ARCHITECTURE.md is not in the repository (the design "
                                "brief is ../shared/ARCHITECTURE.md; in the repository: "
                                "docs/architecture.md)")
                continue
            if not (root / name).exists() and not (md.parent / name).exists():
                problems.append(f"{where}: {name} does not exist")
        for name, title in SECTION.findall(line):
            dest = root / name if "/" in name else md.parent / name
            if not dest.exists():
                continue  # reported above
            wanted = clean_title(title).lower()
            if not any(clean_title(h).lower().startswith(wanted) for h in headings(dest)):
                problems.append(f"{where}: {name} has no section \"{title}\"")
        if check_paths:
            for path in BACKTICK.findall(line):
                path = path.rstrip(".,;:")
                first = path.split("/")[0]
                if ("/" not in path or first not in top_dirs or first in ("build", "results")
                        or re.search(r"[A-Z]{2,}|[*{}<>$]|\.\.\.|…", path)):
                    continue
                if not (root / path).exists():
                    problems.append(f"{where}: path {path} does not exist")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("files", nargs="*", help="Markdown files (default: README.md, docs/**/*.md)")
    ap.add_argument("--root", default=str(pathlib.Path(__file__).resolve().parent.parent))
    ap.add_argument("--paths", action="store_true", help="also check backticked repository paths")
    args = ap.parse_args()
    root = pathlib.Path(args.root).resolve()
    files = ([pathlib.Path(f).resolve() for f in args.files] if args.files
             else [root / "README.md", *sorted((root / "docs").rglob("*.md"))])
    problems = []
    for md in files:
        problems += check_file(md, root, args.paths)
    index = root / "docs" / "index.md"
    if index.exists() and not args.files:
        listed = {(index.parent / target.partition("#")[0]).resolve()
                  for _, target in LINK.findall(index.read_text(encoding="utf-8"))}
        for md in sorted((root / "docs").rglob("*.md")):
            if md != index and md.resolve() not in listed:
                problems.append(f"docs/index.md: {md.relative_to(root)} is not listed")
    for p in problems:
        print(p)
    print(f"{len(files)} files checked, {len(problems)} broken references", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
