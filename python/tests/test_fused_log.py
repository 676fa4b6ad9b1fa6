"""A fused estimator (type: fused) from Python as from `motomu estimate`: the log's
road-condition columns replayed on their rows (bit-identical to the CLI), a log without them
refused naming wet_class, never run unfused."""

import os

import numpy as np
import pytest

import motomu
from conftest import DATA, read_csv_columns, run_cli

ESTIMATE_COLUMNS = ["t", "mu_max", "mu_sigma", "vx", "omega1", "omega2"]
WET_COLUMNS = ["wet_class", "water_height_mm", "wet_confidence", "wet_water_probability"]


@pytest.fixture(scope="module")
def logs(tmp_path_factory, cli):
    """A 2 s run on a wet road, simulated without and with the wetness sensor (CLI)."""
    d = tmp_path_factory.mktemp("fused")
    scenario = d / "s.yaml"
    scenario.write_text("name: s\nduration: 2.0\nroad:\n  segments:\n"
                        "    - {t: 0.0, surface: asphalt, water_mm: 0.5}\n")
    dry, wet = d / "log.csv", d / "wet.csv"
    run_cli("simulate", scenario, "--out", dry)
    run_cli("simulate", scenario, "--wetness",
            os.path.join(DATA, "data", "wetness", "fender.yaml"), "--out", wet)
    return {"dir": d, "dry": dry, "wet": wet}


@pytest.mark.parametrize("name", ["ekf-fused", "mhe-fused"])
def test_a_log_without_road_conditions_is_refused_naming_wet_class(logs, name):
    est = motomu.Estimator.shipped(name)
    with pytest.raises(motomu.InputError, match="wet_class") as e:
        est.run(logs["dry"])
    assert (e.value.file, e.value.line, e.value.key) == (str(logs["dry"]), 1, "wet_class")
    in_memory = motomu.read_log(logs["dry"])
    assert not set(WET_COLUMNS) & set(in_memory)
    with pytest.raises(motomu.InputError, match="wet_class") as e:
        est.run(in_memory)
    assert (e.value.line, e.value.key) == (0, "wet_class")
    with pytest.raises(motomu.InputError, match="wet_class"):
        motomu.compare(logs["dry"], estimators=["ekf", name], jobs=0)
    # An estimator that is not fused runs on the same log.
    assert motomu.Estimator.shipped("ekf").run(logs["dry"])["mu_max"].size > 0


def test_the_road_conditions_are_replayed_as_the_cli_does(logs):
    out = logs["dir"] / "est.csv"
    run_cli("estimate", "--log", logs["wet"], "--estimator", "ekf-fused", "--out", out, "--quiet")
    cli = read_csv_columns(out)
    in_memory = motomu.read_log(logs["wet"])  # the wet_* columns as arrays, NaN: no report
    assert set(WET_COLUMNS) <= set(in_memory)
    reports = ~np.isnan(in_memory["wet_class"])
    assert 0 < reports.sum() < reports.size
    est = motomu.Estimator.shipped("ekf-fused")
    for source in (logs["wet"], in_memory):
        got = est.run(source)
        for c in ESTIMATE_COLUMNS:
            assert np.array_equal(got[c], cli[c]), c
        assert np.array_equal(got["status"], cli["status"])
    # The reports change the estimate: the fused estimator is not its inner one.
    inner = motomu.Estimator.shipped("ekf").run(logs["wet"])
    assert not np.array_equal(inner["mu_max"], cli["mu_max"])
    # A report the CSV reader would refuse is refused from arrays too, naming the column.
    bad = dict(in_memory)
    bad["wet_class"] = np.where(reports, 7.0, np.nan)
    with pytest.raises(ValueError, match="wet_class"):
        est.run(bad)
