"""The notebook in examples/ runs headless: executed cell by cell in a Jupyter kernel (nbclient,
Debian's python3-nbclient and python3-ipykernel, installed by scripts/setup.sh) in an empty
temporary directory, without a display."""

import os

import pytest

from conftest import DATA

NOTEBOOK = os.path.join(DATA, "examples", "friction_notebook.ipynb")


def test_notebook_runs_headless_and_draws_its_figure(tmp_path, monkeypatch):
    try:
        import nbclient
        import nbformat
    except ImportError as e:  # never a silent pass: the notebook would go untested
        pytest.fail(f"cannot execute the notebook: {e} (install python3-nbclient and "
                    "python3-ipykernel: scripts/setup.sh)")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)  # a reader's Jupyter opens it
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), \
        "commit the notebook without outputs"
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.delenv("DISPLAY", raising=False)
    # Generous limits: on a loaded machine the kernel alone took over 40 s to start (measured
    # beside two builds); the cells need a few seconds of CPU.
    client = nbclient.NotebookClient(nb, timeout=300, startup_timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()  # CellExecutionError (with the cell and its traceback) if a cell fails
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                   for o in c.outputs)
    assert "converged" in text and "wrote mu_hat.png" in text, text
    figure = tmp_path / "mu_hat.png"
    assert figure.exists() and figure.stat().st_size > 10000
