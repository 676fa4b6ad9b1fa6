"""Finding and building estimators: shipped_estimators(), Estimator.from_dict, the docstrings
generated from the registry and its option tables, and the minimum scored window."""

import math
import os

import numpy as np
import pytest

import motomu
from conftest import SCENARIO, run_cli

SAMPLE_COLUMNS = ("t", "T1", "T2", "ax", "omega1", "omega2")


@pytest.fixture(scope="module")
def short_log():
    sc = motomu.Scenario(SCENARIO)
    sc.duration = 15.0
    return sc.simulate(excitation=0.8, seed=2).log


# ------------------------------------------------------------------------ shipped_estimators


def test_shipped_estimators_are_what_the_cli_lists(cli):
    shipped = motomu.shipped_estimators()
    assert [e["name"] for e in shipped] == sorted(e["name"] for e in shipped)
    assert len(shipped) >= 10
    lines = run_cli("estimators").stdout.splitlines()
    assert lines[0].split() == ["name", "type", "description"]
    rows = lines[1:-1]
    assert len(rows) == len(shipped)
    for e, row in zip(shipped, rows):
        assert row.split()[:2] == [e["name"], e["type"]]
        text = row.split(None, 2)[2] if len(row.split()) > 2 else ""
        assert text == e["description"] + (" [default]" if e["default"] else "")
        assert e["description"], e["name"]  # every shipped config says what it is
        assert os.path.isfile(e["path"]) and e["path"].endswith(e["name"] + ".yaml")
    assert [e["name"] for e in shipped if e["default"]] == ["recommended"]
    # Every one builds.
    assert motomu.Estimator.shipped(shipped[0]["name"]).type == shipped[0]["type"]


# ------------------------------------------------------------------------ Estimator.from_dict


def test_from_dict_is_the_file_config(tmp_path, short_log):
    path = tmp_path / "cfg.yaml"
    path.write_text("type: ekf\nname: my-ekf\noptions:\n  q_mu: 2.5e-6\n  gate_reset: 40\n"
                    "  mu0: 0.9\n")
    config = {"type": "ekf", "name": "my-ekf",
              "options": {"q_mu": 2.5e-6, "gate_reset": np.int64(40), "mu0": np.float32(0.9)}}
    from_file = motomu.Estimator.from_config(path)
    from_dict = motomu.Estimator.from_dict(config)
    assert (from_dict.name, from_dict.type, from_dict.config) == ("my-ekf", "ekf", "<dict>")
    # np.float32(0.9) is not 0.9: compare with the same value as the file has.
    config["options"]["mu0"] = 0.9
    from_dict = motomu.Estimator.from_dict(config)
    a, b = from_file.run(short_log), from_dict.run(short_log)
    assert np.array_equal(a["mu_max"], b["mu_max"]) and np.array_equal(a["status"], b["status"])
    # Not the defaults: the options were read.
    default = motomu.Estimator.from_dict({"type": "ekf"}).run(short_log)
    assert not np.array_equal(default["mu_max"], a["mu_max"])
    # The mapping is copied: changing it afterwards changes neither run() nor reset().
    config["options"]["q_mu"] = 1e-2
    assert np.array_equal(from_dict.run(short_log)["mu_max"], b["mu_max"])
    from_dict.reset()
    row = [float(short_log[c][0]) for c in SAMPLE_COLUMNS]
    assert from_dict.update(*row).mu_max == b["mu_max"][0]


def test_from_config_keeps_the_config_read_at_construction(tmp_path, short_log):
    path = tmp_path / "cfg.yaml"
    path.write_text("type: ekf\noptions: {q_mu: 2.5e-6}\n")
    est = motomu.Estimator.from_config(path)
    first = est.run(short_log)
    path.write_text("type: ekf\noptions: {q_mu: 1.0e-2}\n")  # edited: the estimator keeps its own
    assert np.array_equal(est.run(short_log)["mu_max"], first["mu_max"])


def test_from_dict_builds_wrappers_and_shipped_models(short_log, data_dir):
    fused = motomu.Estimator.from_dict({"type": "aligned", "inner": "ekf"})
    assert fused.type == "aligned"
    shipped_file = motomu.Estimator.shipped("ekf", bike=os.path.join(data_dir, "data/bikes/touring.yaml"))
    as_dict = motomu.Estimator.from_dict(
        {"type": "ekf", "name": "ekf", "description": "joint EKF"},
        bike=os.path.join(data_dir, "data/bikes/touring.yaml"))
    assert as_dict.model["bike_file"] == shipped_file.model["bike_file"]


def _message_without_file(err):
    """The message after 'FILE[:LINE]: '."""
    prefix = err.file + (f":{err.line}" if err.line > 0 else "") + ": "
    text = str(err)
    assert text.startswith(prefix), text
    return text[len(prefix):]


@pytest.mark.parametrize("options_yaml, options", [
    ("{q_mu: -1.0}", {"q_mu": -1.0}),                     # out of range
    ("{q_mu: .nan}", {"q_mu": math.nan}),                 # NaN
    ("{gate_reset: 2.5}", {"gate_reset": 2.5}),           # not an integer
    ("{no_such_option: 1}", {"no_such_option": 1}),       # unknown key
    ("{q_mu: fast}", {"q_mu": "fast"}),                   # not a number
    ("{slip_stiffness: {q: -3}}", {"slip_stiffness": {"q": -3}}),  # nested key path
])
def test_from_dict_errors_are_the_file_errors(tmp_path, options_yaml, options):
    path = tmp_path / "bad.yaml"
    path.write_text(f"type: ekf\noptions: {options_yaml}\n")
    with pytest.raises(motomu.InputError) as from_file:
        motomu.Estimator.from_config(path)
    with pytest.raises(motomu.InputError) as from_dict:
        motomu.Estimator.from_dict({"type": "ekf", "options": options})
    f, d = from_file.value, from_dict.value
    assert (d.file, d.line) == ("<dict>", 0)
    assert f.file == str(path) and f.line > 0
    assert d.key == f.key and d.key.startswith("options")
    assert _message_without_file(d) == _message_without_file(f)
    assert str(d).startswith("<dict>: key '" + f.key + "': ")


def test_from_dict_refuses_what_yaml_could_not_say():
    with pytest.raises(motomu.InputError) as e:
        motomu.Estimator.from_dict({"type": "ekf", "options": {"q_mu": object()}})
    assert (e.value.file, e.value.key) == ("<dict>", "options.q_mu")
    assert "got a object" in str(e.value)
    with pytest.raises(motomu.InputError) as e:
        motomu.Estimator.from_dict({"type": "ekf", "options": {1: 2.0}})
    assert e.value.key == "options" and "expected str keys" in str(e.value)
    with pytest.raises(motomu.InputError) as e:
        motomu.Estimator.from_dict([("type", "ekf")])
    assert e.value.file == "<dict>" and "expected an estimator config mapping" in str(e.value)
    with pytest.raises(motomu.InputError) as e:
        motomu.Estimator.from_dict({"type": "no-such-type"})
    assert e.value.key == "type" and "no-such-type" in str(e.value)
    with pytest.raises(motomu.InputError) as e:
        motomu.Estimator.from_dict({"options": {}})
    assert e.value.file == "<dict>" and e.value.key == "type"


# ------------------------------------------------------------------------ docstrings


def test_docstrings_list_every_type_with_its_description_and_options():
    types = motomu.estimator_types()
    assert {"ekf-paper", "ekf", "mhe", "full-information", "aligned", "fused",
            "two-timescale"} <= set(types)
    docs = {"Estimator": motomu.Estimator.__doc__,
            "from_config": motomu.Estimator.from_config.__doc__,
            "from_dict": motomu.Estimator.from_dict.__doc__,
            "shipped": motomu.Estimator.shipped.__doc__,
            "estimator_types": motomu.estimator_types.__doc__}
    for where, doc in docs.items():
        assert doc, where
        for t in types:
            assert f"\n  {t}: " in doc, (where, t)
            line = doc.split(f"\n  {t}: ", 1)[1].split("\n", 1)[0]
            assert len(line) > 20, (where, t, line)  # a description, not an empty slot
            for o in motomu.estimator_options(t):
                assert f"{o['key']} [{o['min']:g}, {o['max']:g}]" in doc, (where, t, o["key"])
    assert motomu.estimator_options("aligned") == []
    ekf = {o["key"]: o for o in motomu.estimator_options("ekf")}
    assert ekf["q_mu"]["scale"] == "log" and ekf["gate_reset"]["kind"] == "integer"
    with pytest.raises(ValueError, match="unknown estimator type 'nope'"):
        motomu.estimator_options("nope")
    assert "recommended" in motomu.Estimator.shipped.__doc__


# ------------------------------------------------------------------------ the minimum window


def test_a_step_at_the_very_end_is_not_scored():
    t = np.arange(0, 10001) * 1e-3  # 10 s at 1 kHz
    mu_true = np.full(t.size, 1.0)
    mu_hat = np.full(t.size, 1.0)
    # A step one sample before the end: a two-sample window, shorter than 0.5 s.
    late = mu_true.copy()
    late[-2:] = 0.5
    m = motomu.metrics.run_metrics(t, late, mu_hat)
    assert m["steps"] == 0 and [w["index"] for w in m["windows"]] == [0]
    assert motomu.metrics.adaption_delays(t, late, mu_hat) == []
    # 0.6 s before the end: scored (and not converged: the estimate stays at 1.0).
    scored = mu_true.copy()
    scored[t >= 9.4 - 1e-9] = 0.5
    m = motomu.metrics.run_metrics(t, scored, mu_hat)
    assert m["steps"] == 1 and m["converged_steps"] == 0
    assert [w["index"] for w in m["windows"]] == [0, 1]
    assert motomu.metrics.adaption_delays(t, scored, mu_hat) == [None]


def test_compare_does_not_score_a_step_at_the_end_of_the_log(tmp_path):
    # The sawtooth cut at 24 s: its second step (24 s) falls on the last sample.
    sc = motomu.Scenario(SCENARIO)
    sc.duration = 24.0
    log = sc.simulate(excitation=0.8, seed=1).log
    assert log["t"][-1] == pytest.approx(24.0) and log["mu_max"][-1] != log["mu_max"][-2]
    cmp = motomu.compare(log, estimators=["ekf"], jobs=0)
    metrics = cmp["estimators"][0]["metrics"]
    assert len(cmp["step_times"]) == 2
    assert metrics["steps"] == 1 and [w["index"] for w in metrics["windows"]] == [0, 1]
    # The CLI shares it: `motomu compare` on the same log says so in its table.
    path = tmp_path / "cut.csv"
    motomu.write_log(log, path)
    run_cli("compare", path, "--estimators", "ekf", "--no-figure", "-o", tmp_path / "cmp")
    md = (tmp_path / "cmp" / "metrics.md").read_text()
    assert "2 friction step(s) (1 scored: a window shorter than 0.5 s is not)" in md
    assert "| ekf | ekf | " in md and f"| {metrics['converged_steps']}/1 |" in md
