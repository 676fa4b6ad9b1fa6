"""The Python module against the CLI: same numbers bit for bit, exceptions, shapes, dtypes."""

import json
import math
import os

import numpy as np
import pytest

import motomu
from conftest import SCENARIO, read_csv_columns, run_cli

SAMPLE_COLUMNS = ["t", "T1", "T2", "ax", "omega1", "omega2"]
ESTIMATE_COLUMNS = ["t", "mu_max", "mu_sigma", "vx", "omega1", "omega2"]


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory, cli):
    """`motomu simulate` (seed 3) and `motomu estimate` with both EKFs, as files."""
    d = tmp_path_factory.mktemp("cli")
    log = d / "log.csv"
    run_cli("simulate", SCENARIO, "--out", log, "--seed", 3)
    est = {}
    for name in ["ekf-paper", "ekf"]:
        out = d / f"est-{name}.csv"
        run_cli("estimate", "--log", log, "--estimator", name, "--out", out, "--quiet")
        est[name] = read_csv_columns(out)
    return {"log_path": log, "log": read_csv_columns(log), "est": est}


def test_simulate_is_bit_identical_to_the_cli(cli_run, sawtooth_log):
    cli_log = cli_run["log"]
    assert set(cli_log) == set(sawtooth_log)
    for name, values in cli_log.items():
        assert sawtooth_log[name].dtype == np.float64
        assert sawtooth_log[name].shape == (96001,)
        assert np.array_equal(sawtooth_log[name], values), name


@pytest.mark.parametrize("name", ["ekf-paper", "ekf"])
def test_estimator_run_is_bit_identical_to_the_cli(cli_run, sawtooth_log, name):
    cli_est = cli_run["est"][name]
    for source in (sawtooth_log, str(cli_run["log_path"])):
        est = motomu.Estimator.shipped(name).run(source)
        for c in ESTIMATE_COLUMNS:
            assert np.array_equal(est[c], cli_est[c]), c
        assert np.array_equal(est["status"], cli_est["status"])


def test_run_output_shapes_and_dtypes(sawtooth_log):
    est = motomu.Estimator.shipped("ekf-paper").run(sawtooth_log)
    n = sawtooth_log["t"].size
    assert set(est) == set(ESTIMATE_COLUMNS + ["status", "update_us", "iterations"])
    for c in ESTIMATE_COLUMNS + ["update_us"]:
        assert est[c].dtype == np.float64 and est[c].shape == (n,), c
        assert np.all(np.isfinite(est[c])), c
    assert est["iterations"].dtype == np.int32 and est["iterations"].shape == (n,)
    assert est["status"].dtype == np.dtype("<U7") and est["status"].shape == (n,)
    assert set(np.unique(est["status"])) <= {"ok", "gated", "hold", "missing", "failed", "timeout"}


def test_update_per_sample_equals_run(sawtooth_log):
    n = 3000
    part = {c: sawtooth_log[c][:n] for c in SAMPLE_COLUMNS}
    whole = motomu.Estimator.shipped("ekf").run(part)
    est = motomu.Estimator.shipped("ekf")
    assert est.name == "ekf" and est.type == "ekf"
    for i in range(n):
        e = est.update(*(float(part[c][i]) for c in SAMPLE_COLUMNS))
        assert e.mu_max == whole["mu_max"][i] and e.mu_sigma == whole["mu_sigma"][i]
        assert e.status == whole["status"][i]
    assert isinstance(e, motomu.Estimate)


def test_run_accepts_structured_arrays_and_casts_types(sawtooth_log):
    n = 500
    rec = np.zeros(n, dtype=[(c, np.float32 if c == "ax" else np.float64) for c in SAMPLE_COLUMNS])
    for c in SAMPLE_COLUMNS:
        rec[c] = sawtooth_log[c][:n]
    a = motomu.Estimator.shipped("ekf-paper").run(rec)
    b = motomu.Estimator.shipped("ekf-paper").run(
        {c: rec[c].astype(np.float64) for c in SAMPLE_COLUMNS})
    assert np.array_equal(a["mu_max"], b["mu_max"])


def test_missing_measurements_give_no_nan(sawtooth_log):
    est = motomu.Estimator.shipped("ekf")
    for i in range(200):
        est.update(*(float(sawtooth_log[c][i]) for c in SAMPLE_COLUMNS))
    e = est.update(0.2005, math.nan, math.nan, math.nan, math.nan, math.nan)
    assert math.isfinite(e.mu_max) and math.isfinite(e.mu_sigma) and e.status == "missing"
    log = {c: sawtooth_log[c][:400].copy() for c in SAMPLE_COLUMNS}
    for c in ["ax", "omega1", "T2"]:
        log[c][100:300] = np.nan
    for name in ["ekf-paper", "ekf"]:
        out = motomu.Estimator.shipped(name).run(log)
        for c in ESTIMATE_COLUMNS:
            assert np.all(np.isfinite(out[c])), (name, c)


def test_run_rejects_bad_arrays(sawtooth_log):
    est = motomu.Estimator.shipped("ekf")
    log = {c: sawtooth_log[c][:10] for c in SAMPLE_COLUMNS}
    with pytest.raises(KeyError, match="omega2"):
        est.run({c: v for c, v in log.items() if c != "omega2"})
    with pytest.raises(ValueError, match="'ax' has 9 values"):
        est.run(dict(log, ax=log["ax"][:9]))
    with pytest.raises(ValueError, match="one-dimensional"):
        est.run(dict(log, T1=np.zeros((10, 2))))
    with pytest.raises(ValueError, match="format"):
        est.run(log, format="x.yaml")


def test_input_error_carries_the_cli_message(tmp_path, cli):
    bad = tmp_path / "bad.yaml"
    bad.write_text("type: ekf-paper\noptions:\n  no_such_option: 1\n")
    with pytest.raises(motomu.InputError) as info:
        motomu.Estimator.from_config(bad)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.file == str(bad) and e.line == 3 and e.key == "options.no_such_option"
    proc = run_cli("estimate", "--log", "x.csv", "--config", bad, "--out", tmp_path / "e.csv",
                   check=False)
    # The CLI reads the log first; give it a valid one to reach the config.
    log = tmp_path / "log.csv"
    log.write_text("t,T1,T2,ax,omega1,omega2\n0,0,0,0,60,60\n")
    proc = run_cli("estimate", "--log", log, "--config", bad, "--out", tmp_path / "e.csv",
                   check=False)
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"motomu: error: {e}"


def test_input_errors_from_files(tmp_path):
    with pytest.raises(motomu.InputError, match="no estimator named 'nope'"):
        motomu.Estimator.shipped("nope")
    with pytest.raises(motomu.InputError, match="cannot open"):
        motomu.Tyre.from_tir(tmp_path / "missing.tir")
    bad_log = tmp_path / "log.csv"
    bad_log.write_text("t,T1,T2,ax,omega1\n0,0,0,0,1\n")
    with pytest.raises(motomu.InputError) as info:
        motomu.read_log(bad_log)
    assert "omega2" in str(info.value) and info.value.file == str(bad_log)
    bad_scenario = tmp_path / "s.yaml"
    bad_scenario.write_text("duration: -3\n")
    with pytest.raises(motomu.InputError, match="duration"):
        motomu.Scenario(bad_scenario)


def test_tyre_fx_is_vectorised(data_dir):
    tyre = motomu.Tyre.from_tir(os.path.join(data_dir, "data/tyres/rear_180_55_ZR17.tir"))
    fz = np.array([[800.0], [1400.0], [2000.0]])
    kappa = np.linspace(-0.2, 0.2, 5)
    fx = tyre.fx(fz, kappa)
    assert fx.shape == (3, 5) and fx.dtype == np.float64
    assert fx[1, 2] == pytest.approx(0.0, abs=50.0)  # near zero slip
    for i in range(3):
        for j in range(5):
            assert fx[i, j] == tyre.fx(float(fz[i, 0]), float(kappa[j]))
    assert np.all(np.diff(tyre.fx(1400.0, np.linspace(-0.05, 0.05, 11))) > 0)
    mu = float(tyre.peak_friction(1400.0))
    assert 1.0 < mu < 1.6
    tyre.set_scaling("LMUX", 0.5)
    assert tyre.scaling("LMUX") == 0.5
    assert float(tyre.peak_friction(1400.0)) == pytest.approx(0.5 * mu, rel=1e-12)
    with pytest.raises(ValueError, match="NOPE"):
        tyre.set_scaling("NOPE", 1.0)


def test_tyre_fx_matches_the_cli(tmp_path, cli, data_dir):
    tir = os.path.join(data_dir, "data/tyres/rear_180_55_ZR17.tir")
    points = tmp_path / "points.csv"
    fz = np.array([600.0, 1400.0, 2500.0, 1400.0, 1400.0])
    kappa = np.array([-0.1, 0.02, 0.15, -0.3, 0.05])
    gamma = np.array([0.0, 0.1, -0.2, 0.0, 0.0])
    vx = np.array([20.0, 35.0, 10.0, 20.0, -5.0])
    p = np.array([0.0, 0.0, 2.6e5, 0.0, 0.0])
    points.write_text("Fz,kappa,gamma,Vx,P\n" + "".join(
        ",".join(repr(float(x)) for x in row) + "\n" for row in zip(fz, kappa, gamma, vx, p)))
    proc = run_cli("tyre", "--tir", tir, "--points", points)
    out = tmp_path / "fx.csv"
    out.write_text(proc.stdout)
    cols = read_csv_columns(out)
    tyre = motomu.Tyre.from_tir(tir)
    assert np.array_equal(tyre.fx(fz, kappa, gamma, vx, p), cols["Fx"])


def test_scenario_exposes_steps_and_excitation():
    sc = motomu.Scenario(SCENARIO)
    assert sc.name == "paper_sawtooth" and sc.rate == 1000.0 and sc.excitation == 0.8
    assert [f["lambda_mux"] for f in sc.friction] == [1.0, 0.6, 1.0, 0.4, 1.0, 0.7, 1.0]
    assert sc.step_times == [12.0, 24.0, 36.0, 48.0, 60.0, 72.0]
    sc.duration = 26.0
    sim = sc.simulate(excitation=0.6, seed=2)
    assert [round(f["t"], 6) for f in sim.friction_steps] == [12.0, 24.0]
    reached = sim.excitation_reached
    assert reached.dtype == np.float64 and reached.size >= 10
    assert np.all(np.abs(reached - 0.6) < 0.05)
    assert all(s["requested"] == 0.6 for s in sim.segments)
    log = sim.log
    assert log["t"][-1] == pytest.approx(26.0) and log["mu_max"].shape == log["t"].shape
    same = motomu.simulate(sc, excitation=0.6, seed=2, truth=False)
    assert set(same) == set(SAMPLE_COLUMNS)
    assert np.array_equal(same["omega2"], log["omega2"])
    with pytest.raises(ValueError):
        sc.set_excitation(3.0)


def test_metrics_score_exactly_as_the_suite(tmp_path, data_dir):
    suite = os.path.join(data_dir, "benchmarks/suites/smoke.yaml")
    out = tmp_path / "smoke"
    summary = motomu.run_suite(suite, jobs=1, out=out)
    assert isinstance(summary, dict)
    assert json.loads((out / "summary.json").read_text()) == summary
    shard = next((out / "cases").glob("*.jsonl"))
    lines = shard.read_text().splitlines()
    head = json.loads(lines[0])
    cases = {c["id"]: c for c in map(json.loads, lines[1:])}
    run = head["run"]
    estimators, seeds = run["estimator_names"], run["seeds"]
    exc_index = run["reference_index"]
    base_seed = run["scenarios"][0]["base_seed"]
    sc = motomu.Scenario(os.path.join(data_dir, "benchmarks/scenarios/paper_sawtooth.yaml"))
    sc.duration = 26.0
    for k in range(seeds):
        log = motomu.simulate(sc, excitation=run["excitations"][exc_index], seed=base_seed + k)
        for j, name in enumerate(estimators):
            case = cases[(exc_index * seeds + k) * len(estimators) + j]
            assert case["estimator"] == name
            est = motomu.Estimator.shipped(name).run(log)
            metrics = motomu.metrics.run_metrics(log["t"], log["mu_max"], est["mu_max"],
                                                 band=run["band"], step_times=sc.step_times)
            # The same keys as the case's JSON (one field list); the information delays (tyre
            # known and unknown) come from the truth, not from the trace: None from a trace.
            assert [sorted(w) for w in metrics["windows"]] == [sorted(w) for w in case["windows"]]
            for w in metrics["windows"]:
                assert w["info_delay_s"] is None and w["info_delay_unknown_tyre_s"] is None
            windows = [{k: v for k, v in w.items() if not k.startswith("info_delay")}
                       for w in case["windows"]]
            assert [{k: v for k, v in w.items() if not k.startswith("info_delay")}
                    for w in metrics["windows"]] == windows
            assert metrics["rmse"] == case["rmse"]
            delays = motomu.metrics.adaption_delays(log["t"], log["mu_max"], est["mu_max"],
                                                    band=run["band"])
            assert delays == [w["delay_s"] for w in case["windows"] if w["index"] > 0]


def test_run_suite_without_out_leaves_nothing(data_dir, made_temp_dirs):
    made = made_temp_dirs  # the directory run_suite itself made
    summary = motomu.run_suite(os.path.join(data_dir, "benchmarks/suites/smoke.yaml"), jobs=2)
    assert json.dumps(summary)
    assert len(made) == 1 and os.path.basename(made[0]).startswith("motomu-suite-")
    assert not os.path.exists(made[0])
    with pytest.raises(motomu.InputError):
        motomu.run_suite(os.path.join(data_dir, "benchmarks/suites/nope.yaml"))


def test_excitation_threshold():
    pts = [(0.4, 1, 10), (0.6, 19, 20), (0.8, 20, 20)]
    assert motomu.metrics.excitation_threshold(pts) == 0.6
    assert motomu.metrics.excitation_threshold([(0.8, 1, 20)]) is None


def test_every_run_starts_from_the_initial_state_and_reset_restarts_update(sawtooth_log):
    n = 2000
    part = {c: sawtooth_log[c][:n] for c in SAMPLE_COLUMNS}
    est = motomu.Estimator.shipped("ekf")
    first = est.run(part)
    second = est.run(part)  # not "missing" for every sample: a fresh state again
    for c in ESTIMATE_COLUMNS:
        assert np.array_equal(first[c], second[c]), c
    assert np.array_equal(first["status"], second["status"])
    # update() after run() is the first update of its own stream (run did not touch it) ...
    row = [float(part[c][0]) for c in SAMPLE_COLUMNS]
    assert est.update(*row).mu_max == first["mu_max"][0]
    for i in range(1, 10):
        est.update(*(float(part[c][i]) for c in SAMPLE_COLUMNS))
    # ... and reset() starts that stream again.
    est.reset()
    e = est.update(*row)
    assert e.mu_max == first["mu_max"][0] and e.status == first["status"][0]


def test_ctrl_c_during_a_long_run_raises_keyboard_interrupt_quickly(sawtooth_log):
    import signal
    import threading
    import time

    est = motomu.Estimator.shipped("mhe")  # ~2.5 s for the 96 s log: long enough to interrupt
    # The latency is judged against this machine's own speed (the whole run), so that a loaded
    # machine does not fail the test: an interrupt must end the run, not wait for its end.
    start = time.monotonic()
    est.run(sawtooth_log)
    whole_run = time.monotonic() - start
    sent = []

    def interrupt():
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.3, interrupt)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        est.run(sawtooth_log)
    latency = time.monotonic() - sent[0]
    timer.join()
    assert latency < max(0.5, 0.2 * whole_run), (latency, whole_run)


def test_bad_arguments_raise_value_errors_naming_them(tmp_path, data_dir):
    binary = tmp_path / "binary.tir"
    binary.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(motomu.InputError):  # not UnicodeDecodeError
        motomu.Tyre.from_tir(binary)
    tyre = motomu.Tyre.from_tir(os.path.join(data_dir, "data", "tyres", "rear_180_55_ZR17.tir"))
    for fz in (float("nan"), -1400.0, 1e308):
        with pytest.raises(ValueError, match="fz"):
            tyre.fx(fz, 0.05)
    with pytest.raises(ValueError, match="kappa"):
        tyre.fx(1400.0, float("inf"))
    with pytest.raises(ValueError):  # shapes that cannot be broadcast: not RuntimeError
        tyre.fx(np.full(3, 1400.0), np.zeros(4))
    assert np.isfinite(tyre.fx(1400.0, 0.05))
    scenario = motomu.Scenario(SCENARIO)
    for d in (float("nan"), -1.0, float("inf")):
        with pytest.raises(ValueError, match="duration"):
            scenario.duration = d
    scenario.duration = 2.0
    assert scenario.duration == 2.0
