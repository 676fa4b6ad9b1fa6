"""motomu.compare: several estimators over one log, the same data as `motomu compare`."""

import os

import numpy as np
import pytest

import motomu
from conftest import DATA, SCENARIO, read_csv_columns, run_cli


@pytest.fixture(scope="module")
def short_log(tmp_path_factory):
    """The paper sawtooth cut to 14 s (one friction step at 12 s), as a CSV with truth."""
    scenario = motomu.Scenario(SCENARIO)
    scenario.duration = 14.0
    log = motomu.simulate(scenario)
    path = tmp_path_factory.mktemp("compare") / "log.csv"
    motomu.write_log(log, path)
    return log, path


def test_compare_returns_what_the_cli_writes(short_log, tmp_path):
    log, path = short_log
    result = motomu.compare(path, estimators=["ekf", "ekf-paper"], jobs=2)
    out = tmp_path / "out"
    run_cli("compare", path, "-e", "ekf,ekf-paper", "-o", out, "-q", "--no-figure")
    written = read_csv_columns(out / "estimates.csv")
    assert list(result["columns"]) == list(written)
    for name, column in written.items():
        np.testing.assert_array_equal(result["columns"][name], column, err_msg=name)
    # Estimates never share a name with the truth column.
    assert "mu_max" in result["columns"] and "mu_hat_ekf" in result["columns"]
    names = [e["name"] for e in result["estimators"]]
    assert names == ["ekf", "ekf-paper"]
    np.testing.assert_allclose(result["step_times"], [12.0], atol=1e-9)


def test_metrics_equal_the_harness_metric_functions(short_log):
    log, path = short_log
    result = motomu.compare(path, estimators=["ekf"], jobs=0)
    c = result["columns"]
    expected = motomu.metrics.run_metrics(c["t"], c["mu_max"], c["mu_hat_ekf"])
    got = result["estimators"][0]["metrics"]
    assert got["steps"] == expected["steps"] == 1
    assert got["rmse"] == expected["rmse"]
    assert [w["delay_s"] for w in got["windows"]] == [w["delay_s"] for w in expected["windows"]]


def test_estimates_equal_one_estimator_run(short_log):
    log, path = short_log
    config = os.path.join(DATA, "benchmarks", "estimators", "ekf-paper.yaml")
    result = motomu.compare(log, estimators=[config], jobs=0)
    single = motomu.Estimator.from_config(config).run(log)
    np.testing.assert_array_equal(result["columns"]["mu_hat_ekf-paper"], single["mu_max"])
    np.testing.assert_array_equal(result["columns"]["mu_sigma_ekf-paper"], single["mu_sigma"])
    # A mapping with every truth column is scored like the CSV.
    assert result["estimators"][0]["metrics"]["steps"] == 1


def test_a_log_without_truth_has_no_metrics(short_log):
    log, _ = short_log
    recorded = {k: log[k] for k in ("t", "T1", "T2", "ax", "omega1", "omega2")}
    result = motomu.compare(recorded, estimators=["ekf"], jobs=0)
    assert "mu_max" not in result["columns"]
    assert result["estimators"][0]["metrics"] is None


def test_bad_input_names_file_and_key(short_log, tmp_path):
    _, path = short_log
    with pytest.raises(motomu.InputError, match="nonesuch"):
        motomu.compare(path, estimators=["nonesuch"])
    bad = tmp_path / "bad.yaml"
    bad.write_text("type: ekf\nname: broken\noptions:\n  q_mu: -1\n")
    with pytest.raises(motomu.InputError, match="bad.yaml:4"):
        motomu.compare(path, estimators=[bad])
    with pytest.raises(motomu.InputError, match="key 'name'"):
        motomu.compare(path, estimators=["ekf", "ekf"])
    with pytest.raises(ValueError):
        motomu.compare(path, estimators=[])
