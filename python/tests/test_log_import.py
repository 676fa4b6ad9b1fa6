"""Real-log import (docs/log_import.md): units, multi-rate zero-order hold, CLI and bindings."""

import math
import os

import numpy as np
import pytest

import motomu
from conftest import SCENARIO, read_csv_columns, run_cli

RADIUS = 0.3  # m, rolling radius the synthetic logger uses for its km/h wheel speed
SAMPLE_COLUMNS = ["t", "T1", "T2", "ax", "omega1", "omega2"]

DESCRIPTION = """\
# A logger with its own names and units: ms time, g, km/h, rpm, kN m.
rate: 1000
time: {{column: Time_ms, unit: ms}}
signals:
  ax:     {{column: AccX, unit: g}}
  omega1: {{column: WheelFront, unit: km/h, radius: {radius}}}
  omega2: {{column: WheelRear, unit: rpm}}
  T1:     {{column: BrakeTorque, unit: kN m}}
  T2:     {{column: DriveTorque, unit: N m, scale: -1}}
"""


def write_logger_csv(path, log, wheel_every=1, ax_every=1):
    """The log as a logger writes it: renamed columns, ms, g, km/h, rpm, kN m, a drive torque
    of opposite sign; wheel speeds only every `wheel_every`-th row (others empty)."""
    n = log["t"].size
    t_ms = np.round(log["t"] * 1000.0, 6)
    g = 9.80665
    with open(path, "w") as f:
        f.write("Time_ms,AccX,WheelFront,WheelRear,BrakeTorque,DriveTorque,Comment\n")
        for i in range(n):
            w = i % wheel_every == 0
            a = i % ax_every == 0
            fields = [
                repr(float(t_ms[i])),
                repr(float(log["ax"][i] / g)) if a else "",
                repr(float(log["omega1"][i] * RADIUS * 3.6)) if w else "",
                repr(float(log["omega2"][i] * 60.0 / (2.0 * math.pi))) if w else "",
                repr(float(log["T1"][i] / 1000.0)),
                repr(float(-log["T2"][i])),
                "x",
            ]
            f.write(",".join(fields) + "\n")


def short_log(duration=30.0, seed=5):
    sc = motomu.Scenario(SCENARIO)
    sc.duration = duration
    return motomu.simulate(sc, seed=seed)


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    d = tmp_path_factory.mktemp("import")
    log = short_log()
    fmt = d / "ride.yaml"
    fmt.write_text(DESCRIPTION.format(radius=RADIUS))
    same_rate = d / "ride_1khz.csv"
    write_logger_csv(same_rate, log)
    multi_rate = d / "ride_multirate.csv"
    write_logger_csv(multi_rate, log, wheel_every=10, ax_every=2)
    canonical = d / "log.csv"
    motomu.write_log({c: log[c] for c in SAMPLE_COLUMNS}, canonical)
    return {"dir": d, "log": log, "format": fmt, "same_rate": same_rate,
            "multi_rate": multi_rate, "canonical": canonical}


def test_units_and_names_convert_to_the_canonical_log(logs):
    imported = motomu.import_log(logs["same_rate"], logs["format"])
    log = logs["log"]
    assert set(imported) == set(SAMPLE_COLUMNS)
    assert imported["t"].size == log["t"].size
    # Conversion round trips (x / g * g, x * r * 3.6 / 3.6 / r, ...) cost a few ulp at most.
    for c in SAMPLE_COLUMNS:
        np.testing.assert_allclose(imported[c], log[c], rtol=1e-14, atol=1e-12, err_msg=c)


def hand_held(log, wheel_every, ax_every):
    """The canonical log with the zero-order hold of docs/log_import.md done by hand: each
    slow channel keeps the value of its latest logged row."""
    out = {c: log[c].copy() for c in SAMPLE_COLUMNS}
    k = np.arange(log["t"].size)
    for c, every in [("omega1", wheel_every), ("omega2", wheel_every), ("ax", ax_every)]:
        out[c] = log[c][(k // every) * every]
    return out


def assert_estimates_close(est, ref, t, mu_true, label):
    """Tolerance of the unit conversions (a few ulp per value; the switching EKF amplifies them
    to < 0.01 in mu_max): max |difference| after the first second < 0.01 and every adaption
    delay within 0.05 s."""
    late = t >= 1.0
    diff = np.max(np.abs(est["mu_max"][late] - ref["mu_max"][late]))
    assert diff < 0.01, (label, diff)
    steps = [12.0, 24.0]
    d_ref = motomu.metrics.adaption_delays(t, mu_true, ref["mu_max"], step_times=steps)
    d_est = motomu.metrics.adaption_delays(t, mu_true, est["mu_max"], step_times=steps)
    for a, b in zip(d_ref, d_est):
        assert (a is None) == (b is None) and (a is None or abs(a - b) < 0.05), (label, d_ref, d_est)


def test_same_rate_import_estimates_equal_the_canonical(logs):
    log = logs["log"]
    for name in ["ekf-paper", "ekf"]:
        ref = motomu.Estimator.shipped(name).run(log)
        est = motomu.Estimator.shipped(name).run(str(logs["same_rate"]), format=logs["format"])
        assert_estimates_close(est, ref, log["t"], log["mu_max"], name)


def test_multi_rate_import_is_the_zero_order_hold(logs):
    """100 Hz wheel speeds and 500 Hz a_x in a 1 kHz logger file: the import equals the
    canonical log held by hand, and so do the estimates (within the conversion tolerance)."""
    imported = motomu.import_log(logs["multi_rate"], logs["format"])
    log = logs["log"]
    held = hand_held(log, wheel_every=10, ax_every=2)
    assert imported["t"].size == log["t"].size
    for c in SAMPLE_COLUMNS:
        np.testing.assert_allclose(imported[c], held[c], rtol=1e-14, atol=1e-12, err_msg=c)
    for name in ["ekf-paper", "ekf"]:
        ref = motomu.Estimator.shipped(name).run(held)
        est = motomu.Estimator.shipped(name).run(str(logs["multi_rate"]), format=logs["format"])
        assert_estimates_close(est, ref, log["t"], log["mu_max"], name)


def test_zero_order_hold_never_looks_ahead(tmp_path):
    fmt = tmp_path / "f.yaml"
    fmt.write_text("""\
rate: 1000
max_hold: 0.004
time: {column: ms, unit: ms}
signals:
  ax: {column: a, unit: m/s^2}
  omega1: {column: w, unit: rad/s}
  omega2: {column: w, unit: rad/s}
  T1: {brake_pressure: p, unit: bar, gain: 20}
  T2: {column: tq, unit: N m}
""")
    csv = tmp_path / "r.csv"
    csv.write_text("ms,a,w,p,tq\n10,1,5,2,7\n13,,6,,\n13.5,3,,,\n20,4,7,1,8\n")
    log = motomu.import_log(csv, fmt)
    assert np.allclose(log["t"], np.arange(11) * 1e-3)
    nan = math.nan
    # grid 10..20 ms; row 13.5 ms is held from 14 ms on, never before.
    expect_ax = [1, 1, 1, 1, 3, 3, 3, 3, nan, nan, 4]  # 3 held 13.5 -> 17.5 ms (max_hold 4 ms)
    expect_w = [5, 5, 5, 6, 6, 6, 6, 6, nan, nan, 7]
    np.testing.assert_array_equal(log["ax"], expect_ax)
    np.testing.assert_array_equal(log["omega1"], expect_w)
    np.testing.assert_array_equal(log["T1"], [-40] * 5 + [nan] * 5 + [-20])
    np.testing.assert_array_equal(log["T2"][:5], [7] * 5)


def test_timestamps_pulses_and_units(tmp_path):
    fmt = tmp_path / "f.yaml"
    fmt.write_text("""\
rate: 100
delimiter: ";"
time: {column: stamp, unit: timestamp}
signals:
  ax: {column: a, unit: g, scale: 2, offset: 0.5}
  omega1: {column: f, unit: Hz, pulses_per_revolution: 48}
  omega2: {column: d, unit: deg/s}
  T1: {column: b, unit: kNm}
  T2: {column: m, unit: Nm}
""")
    csv = tmp_path / "r.csv"
    csv.write_text("stamp;a;f;d;b;m\n"
                   "2026-05-01 23:59:59.99;1;480;180;-0.5;10\n"
                   "2026-05-02T00:00:00.00Z;0;96;360;-1;20\n")
    log = motomu.import_log(csv, fmt)
    np.testing.assert_allclose(log["t"], [0.0, 0.01])
    np.testing.assert_allclose(log["ax"], [2.5 * 9.80665, 0.5 * 9.80665])
    np.testing.assert_allclose(log["omega1"], [2 * math.pi * 10, 2 * math.pi * 2])
    np.testing.assert_allclose(log["omega2"], [math.pi, 2 * math.pi])
    np.testing.assert_allclose(log["T1"], [-500.0, -1000.0])
    np.testing.assert_allclose(log["T2"], [10.0, 20.0])


def test_cli_import_and_estimate_agree_with_the_bindings(logs, cli):
    d = logs["dir"]
    out = d / "imported.csv"
    proc = run_cli("import", logs["multi_rate"], "--format", logs["format"], "--out", out)
    assert "omega1" in proc.stdout and "values" in proc.stdout
    a = d / "est_a.csv"
    b = d / "est_b.csv"
    run_cli("estimate", "--log", out, "--estimator", "ekf", "--out", a, "--quiet")
    run_cli("estimate", "--log", logs["multi_rate"], "--format", logs["format"], "--estimator",
            "ekf", "--out", b, "--quiet")
    ea, eb = read_csv_columns(a), read_csv_columns(b)
    py = motomu.Estimator.shipped("ekf").run(str(logs["multi_rate"]), format=str(logs["format"]))
    for c in ["t", "mu_max", "mu_sigma", "vx", "omega1", "omega2"]:
        assert np.array_equal(ea[c], eb[c]) and np.array_equal(ea[c], py[c]), c


BAD_CASES = [
    # (description edit, csv edit, expected location, expected key, expected text)
    (lambda s: s.replace("unit: g}", "unit: furlong}"), None, "ride.yaml:5", "signals.ax.unit",
     "unknown unit 'furlong'"),
    (lambda s: s.replace("column: WheelRear", "column: RearWheel"), None, "ride.yaml:7",
     "signals.omega2.column", "column 'RearWheel' is not in the header"),
    (lambda s: s.replace("  T2:     {column: DriveTorque, unit: N m, scale: -1}\n", ""), None,
     "ride.yaml:4", "signals.T2", "no column for the rear drive torque T2"),
    (lambda s: s.replace("  T1:     {column: BrakeTorque, unit: kN m}\n", ""), None,
     "ride.yaml:4", "signals.T1", "brake_pressure"),
    (lambda s: s.replace("unit: rpm}", "unit: Hz}"), None, "ride.yaml:7",
     "signals.omega2.teeth", "needs teeth"),
    (lambda s: s.replace("rate: 1000\n", "rate: 1000\nrat: 5\n"), None, "ride.yaml:3", "rat",
     "unknown"),
    (None, lambda rows: rows[:5] + [rows[6], rows[5]] + rows[7:], "ride.csv:7", "Time_ms",
     "time must increase"),
    (None, lambda rows: rows[:3] + [rows[3].replace(",x", ",x,extra")] + rows[4:], "ride.csv:4",
     None, "expected 7 fields"),
]


@pytest.mark.parametrize("case", range(len(BAD_CASES)))
def test_bad_descriptions_exit_2_with_file_line_key(logs, tmp_path, cli, case):
    edit_fmt, edit_csv, where, key, text = BAD_CASES[case]
    fmt_text = DESCRIPTION.format(radius=RADIUS)
    fmt = tmp_path / "ride.yaml"
    fmt.write_text(edit_fmt(fmt_text) if edit_fmt else fmt_text)
    rows = logs["same_rate"].read_text().splitlines(keepends=True)[:20]
    csv = tmp_path / "ride.csv"
    csv.write_text("".join(edit_csv(rows) if edit_csv else rows))
    proc = run_cli("import", csv, "--format", fmt, "--out", tmp_path / "o.csv", check=False)
    assert proc.returncode == 2, proc.stderr
    msg = proc.stderr
    assert f"{tmp_path}/{where}:" in msg, msg
    if key:
        assert f"key '{key}'" in msg, msg
    assert text in msg, msg
    with pytest.raises(motomu.InputError) as info:
        motomu.import_log(csv, fmt)
    assert f"motomu: error: {info.value}" == msg.strip()
    proc = run_cli("estimate", "--log", csv, "--format", fmt, "--estimator", "ekf", "--out",
                   tmp_path / "e.csv", check=False)
    assert proc.returncode == 2 and msg.strip() in proc.stderr
