"""Every python example of docs/python.md runs as it stands, from a directory that is not the
repository (a fresh interpreter per block, in an empty temporary directory)."""

import os
import re
import subprocess
import sys

import pytest

from conftest import DATA

DOC = os.path.join(DATA, "docs", "python.md")


def python_blocks(path):
    """The ```python fenced blocks of a Markdown file, with the line each starts on."""
    with open(path) as f:
        text = f.read()
    blocks = []
    for m in re.finditer(r"^```python\n(.*?)^```$", text, flags=re.S | re.M):
        blocks.append((text.count("\n", 0, m.start()) + 1, m.group(1)))
    return blocks


BLOCKS = python_blocks(DOC)


def test_the_page_has_examples():
    assert len(BLOCKS) >= 2, f"no python examples found in {DOC}"


@pytest.mark.parametrize("line, code", BLOCKS, ids=[f"line{line}" for line, _ in BLOCKS])
def test_docs_example_runs_from_any_directory(tmp_path, line, code):
    script = tmp_path / "example.py"
    script.write_text(code)
    work = tmp_path / "cwd"
    work.mkdir()
    env = dict(os.environ, MPLBACKEND="Agg", TMPDIR=str(tmp_path))  # its temporary files here
    env.pop("DISPLAY", None)
    proc = subprocess.run([sys.executable, str(script)], cwd=work, capture_output=True,
                          text=True, env=env, timeout=300)
    assert proc.returncode == 0, (
        f"docs/python.md example at line {line} failed (exit {proc.returncode}):\n{proc.stderr}")
    assert list(work.iterdir()) == [], "the example wrote into the working directory"
