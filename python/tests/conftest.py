"""Shared fixtures: the CLI built beside the module, the repository's data, CSV helpers."""

import csv
import os
import subprocess

import numpy as np
import pytest

import motomu

CLI = os.environ.get("MOTOMU_CLI", "")
DATA = os.environ.get("MOTOMU_DATA_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
SCENARIO = os.path.join(DATA, "benchmarks", "scenarios", "paper_sawtooth.yaml")


@pytest.fixture(scope="session")
def cli():
    if not CLI or not os.path.exists(CLI):
        pytest.fail("MOTOMU_CLI must name the built motomu executable (set by ctest)")
    return CLI


def run_cli(*args, check=True):
    """Runs the motomu CLI; returns the CompletedProcess (text)."""
    proc = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"motomu {' '.join(map(str, args))} exited {proc.returncode}:\n{proc.stderr}")
    return proc


def read_csv_columns(path):
    """CSV with a header -> dict of arrays. Numeric columns through numpy's parser (correctly
    rounded: exact for %.17g), non-numeric columns as arrays of str."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    numeric = [i for i, name in enumerate(header)
               if not body or _is_number(body[0][i])]
    values = np.loadtxt(path, delimiter=",", skiprows=1, usecols=numeric, ndmin=2)
    out = {header[i]: values[:, k].copy() for k, i in enumerate(numeric)}
    for i, name in enumerate(header):
        if name not in out:
            out[name] = np.array([r[i] for r in body])
    return out


def _is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


@pytest.fixture(scope="session")
def shipped_scenario():
    return SCENARIO


@pytest.fixture(scope="session")
def data_dir():
    return DATA


@pytest.fixture(scope="session")
def sawtooth_log():
    """The shipped 96 s scenario, seed 3, as the bindings simulate it."""
    return motomu.simulate(SCENARIO, seed=3)


@pytest.fixture
def made_temp_dirs(monkeypatch):
    """The directories tempfile.mkdtemp makes during the test (run_suite's own temporary
    output; other tests running beside this one make theirs in the same temp directory)."""
    import tempfile

    made = []
    real_mkdtemp = tempfile.mkdtemp

    def recording_mkdtemp(*args, **kwargs):
        made.append(real_mkdtemp(*args, **kwargs))
        return made[-1]

    monkeypatch.setattr(tempfile, "mkdtemp", recording_mkdtemp)
    return made
