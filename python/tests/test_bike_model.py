"""The estimator's bike and tyres from Python: Estimator.shipped(name, bike=, front_tyre=,
rear_tyre=) as `motomu estimate --bike/--front-tyre/--rear-tyre`, the model it reports, errors
naming the file, and the default estimator (no name) picked up from the data directory."""

import os

import numpy as np
import pytest

import motomu
from conftest import read_csv_columns, run_cli


@pytest.fixture(scope="module")
def short_log(tmp_path_factory, shipped_scenario):
    """The first 4 s of the shipped sawtooth as a canonical log file."""
    sc = motomu.Scenario(shipped_scenario)
    sc.duration = 4.0
    log = tmp_path_factory.mktemp("bike") / "log.csv"
    motomu.write_log(sc.simulate(seed=1).log, str(log))
    return log


def touring(data_dir):
    return os.path.join(data_dir, "data/bikes/touring.yaml")


def test_shipped_with_a_bike_models_it_as_the_cli_does(tmp_path, short_log, data_dir):
    est = motomu.Estimator.shipped("ekf", bike=touring(data_dir))
    assert est.model["bike"] == "touring"
    assert est.model["bike_file"] == touring(data_dir)
    assert est.model["simplified_mf"] == "rule" and est.model["same_tyres"]
    out = est.run(str(short_log))
    cli_out = tmp_path / "est.csv"
    proc = run_cli("estimate", "--log", short_log, "--estimator", "ekf", "--bike",
                   touring(data_dir), "--out", cli_out)
    assert f"motomu estimate: model: {est.model['description']}" in proc.stderr
    ref = read_csv_columns(cli_out)
    np.testing.assert_array_equal(out["mu_max"], ref["mu_max"])
    # The sport tourer's model gives other estimates.
    plain = motomu.Estimator.shipped("ekf").run(str(short_log))
    assert plain["mu_max"][-1] != out["mu_max"][-1]
    assert motomu.Estimator.shipped("ekf").model["bike"] == "sport-tourer"


def test_a_fitted_file_is_refitted_for_other_tyres(data_dir):
    file_model = motomu.Estimator.shipped("mhe-fitted").model
    assert file_model["simplified_mf"] == "file"
    assert file_model["simplified_mf_file"].endswith("simplified_sport_tourer.yaml")
    rear = os.path.join(data_dir, "data/tyres/rear_180_55_ZR17.tir")
    front = os.path.join(data_dir, "data/tyres/front_120_70_ZR17.tir")
    est = motomu.Estimator.from_config(os.path.join(data_dir, "benchmarks/estimators/mhe-fitted.yaml"),
                                       front_tyre=front, rear_tyre=rear)
    m = est.model
    assert m["simplified_mf"] == "fit" and not m["same_tyres"]
    assert m["front_tyre"] == front and m["rear_tyre"] == rear
    assert "instead of the config's simplified_mf_file" in m["description"]
    assert "points" in m["fit_summary"]
    assert est.models == [m]


def test_bad_bike_and_tyre_files_raise_input_error(tmp_path, data_dir):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(motomu.InputError, match="no such file") as info:
        motomu.Estimator.shipped("ekf", bike=missing)
    assert info.value.file == str(missing)
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(touring(data_dir)).read().replace("mass: 335.9", "mass: -3.0"))
    with pytest.raises(motomu.InputError) as info:
        motomu.Estimator.shipped("ekf", bike=bad)
    assert info.value.file == str(bad) and info.value.key == "mass" and info.value.line > 0
    with pytest.raises(motomu.InputError, match="front tyre"):
        motomu.Estimator.shipped("mhe", front_tyre=tmp_path)


def test_shipped_without_a_name_is_the_default(tmp_path, data_dir, monkeypatch):
    root = tmp_path / "data_dir"
    (root / "benchmarks" / "estimators").mkdir(parents=True)
    os.symlink(os.path.join(data_dir, "data"), root / "data")
    monkeypatch.setenv("MOTOMU_DATA_DIR", str(root))
    with pytest.raises(motomu.InputError, match="the default estimator 'recommended' is not installed"):
        motomu.Estimator.shipped()
    text = open(os.path.join(data_dir, "benchmarks/estimators/ekf.yaml")).read()
    (root / "benchmarks" / "estimators" / "recommended.yaml").write_text(
        text.replace("name: ekf", "name: default-under-test"))
    est = motomu.Estimator.shipped(bike=touring(data_dir))
    assert est.name == "default-under-test" and est.type == "ekf"
    assert est.model["bike"] == "touring"


def test_the_shipped_default_is_the_two_timescale_recommended(data_dir):
    est = motomu.Estimator.shipped(bike=touring(data_dir))
    assert est.name == "recommended" and est.type == "two-timescale"
    assert est.model["bike"] == "touring" and est.model["simplified_mf"] == "fit"
