"""Ctrl-C during motomu.run_suite: KeyboardInterrupt soon (judged against the whole run's time
on this machine, not an absolute bound), `finally` blocks run, every worker process gone, the
temporary output directory removed, and an out= directory without a complete-looking report."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

import motomu
from conftest import DATA

REPORT = ["summary.json", "comparison.csv", "comparison.md", "comparison.tex"]


@pytest.fixture(autouse=True)
def keyboard_interrupt_on_sigint():
    """Python's own SIGINT handler, also when the test was started with SIGINT ignored (a
    shell's background job: Python then installs none)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def write_suite(path):
    """A suite of a few seconds: the sawtooth cut to 26 s, the MHE and an EKF, 2 seeds, 2
    excitations (8 cases)."""
    scenario = os.path.join(DATA, "benchmarks", "scenarios", "paper_sawtooth.yaml")
    path.write_text(textwrap.dedent(f"""\
        name: interruptible
        scenarios: {scenario}
        duration_s: 26.0
        estimators: [mhe, ekf]
        reference_excitation: 0.8
        sweep: [0.6, 0.8]
        seeds: 2
        """))
    return path


def children(pid):
    """Pids of the processes whose parent is `pid` (zombies included: not reaped yet)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue  # ended meanwhile
        if int(fields[1]) == pid:
            found.append(int(entry))
    return found


def interrupter(sent, workers):
    """A timer callback: records this process's children (the workers) and the time, then
    sends SIGINT to this process (a Ctrl-C)."""

    def interrupt():
        workers.extend(children(os.getpid()))
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    return interrupt


@pytest.mark.parametrize("jobs", [2, 0])
def test_ctrl_c_stops_run_suite_cleans_up_and_raises_keyboard_interrupt(tmp_path, made_temp_dirs, jobs):
    suite = write_suite(tmp_path / "suite.yaml")
    out = tmp_path / "out"
    # The whole run on this machine, now: the interrupt is judged against it. It also leaves a
    # complete report in out/, which the interrupted run must not leave looking complete.
    start = time.monotonic()
    motomu.run_suite(suite, jobs=jobs, out=out)
    whole_run = time.monotonic() - start
    assert all((out / name).exists() for name in REPORT)

    made = made_temp_dirs
    for target in (None, out):
        made.clear()
        sent, workers = [], []
        interrupt = interrupter(sent, workers)

        timer = threading.Timer(0.3 * whole_run, interrupt)
        finally_ran = False
        timer.start()
        try:
            with pytest.raises(KeyboardInterrupt):
                try:
                    motomu.run_suite(suite, jobs=jobs, out=target)
                finally:
                    finally_ran = True
        finally:
            timer.cancel()
            timer.join()
        latency = time.monotonic() - sent[0]
        assert finally_ran
        assert latency < max(0.5, 0.2 * whole_run), (latency, whole_run)
        # Every worker process is gone (killed and reaped), none started after the signal.
        if jobs > 0:
            assert workers, "the interrupt came before any worker ran"
        assert not [p for p in workers if os.path.exists(f"/proc/{p}")], workers
        assert not children(os.getpid())
        if target is None:
            assert len(made) == 1 and os.path.basename(made[0]).startswith("motomu-suite-")
            assert not os.path.exists(made[0])
        else:
            assert not made
            assert not [n for n in REPORT if (out / n).exists()]
            assert not list((out / "cases").glob("*.jsonl"))
    # A run after an interrupted one is whole again (the signal handling was restored).
    smoke = os.path.join(DATA, "benchmarks", "suites", "smoke.yaml")
    summary = motomu.run_suite(smoke, jobs=jobs, out=out)
    assert summary and all((out / name).exists() for name in REPORT)


def test_a_terminal_ctrl_c_to_the_process_group_ends_in_keyboard_interrupt(tmp_path):
    """A terminal's Ctrl-C goes to the whole foreground group: the workers die of it at the
    same time as the interpreter sees it. Nothing of the group may survive, no new worker may
    start, and the interpreter ends with KeyboardInterrupt after its `finally`."""
    suite = write_suite(tmp_path / "suite.yaml")
    script = textwrap.dedent(f"""\
        import signal, sys, tempfile, time
        import motomu
        signal.signal(signal.SIGINT, signal.default_int_handler)  # also if started ignored
        real = tempfile.mkdtemp
        def mkdtemp(*a, **k):
            d = real(*a, **k)
            print("TMP", d, flush=True)
            return d
        tempfile.mkdtemp = mkdtemp
        start = time.monotonic()
        motomu.run_suite({str(suite)!r}, jobs=2)
        print("WHOLE", time.monotonic() - start, flush=True)
        try:
            motomu.run_suite({str(suite)!r}, jobs=2)
        except KeyboardInterrupt:
            print("INTERRUPTED", time.monotonic(), flush=True)
            raise
        finally:
            print("FINALLY", flush=True)
        """)
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        lines = []
        while not (lines and lines[-1].startswith("WHOLE")):
            line = proc.stdout.readline()
            assert line, (proc.wait(), lines)
            lines.append(line.strip())
        whole_run = float(lines[-1].split()[1])
        time.sleep(0.3 * whole_run)
        workers = children(proc.pid)
        sent = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        # The rest through the same buffered reader (communicate() would skip what readline
        # has buffered already); a hung interpreter is killed by the watchdog.
        watchdog = threading.Timer(60, os.killpg, (proc.pid, signal.SIGKILL))
        watchdog.start()
        rest = proc.stdout.read()
        proc.wait()
        watchdog.cancel()
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    lines += rest.split("\n")
    interrupted = [float(l.split()[1]) for l in lines if l.startswith("INTERRUPTED")]
    assert interrupted and "FINALLY" in lines, lines
    assert interrupted[0] - sent < max(0.5, 0.2 * whole_run), (interrupted[0] - sent, whole_run)
    assert proc.returncode != 0
    assert workers, "the interrupt came before any worker ran"
    assert not [p for p in workers if os.path.exists(f"/proc/{p}")], workers
    temporaries = [l.split()[1] for l in lines if l.startswith("TMP")]
    assert len(temporaries) == 2 and not [d for d in temporaries if os.path.exists(d)], lines


@pytest.mark.parametrize("jobs", [2, 0])
def test_ctrl_c_stops_compare_with_every_worker_gone(sawtooth_log, jobs):
    estimators = ["mhe", "ekf"]  # the MHE: ~1.3 s over the first 48 s of the log
    log = {c: v[:48000] for c, v in sawtooth_log.items()}
    start = time.monotonic()
    motomu.compare(log, estimators=estimators, jobs=jobs)
    whole_run = time.monotonic() - start
    sent, workers = [], []
    interrupt = interrupter(sent, workers)

    timer = threading.Timer(0.3 * whole_run, interrupt)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            motomu.compare(log, estimators=estimators, jobs=jobs)
    finally:
        timer.cancel()
        timer.join()
    latency = time.monotonic() - sent[0]
    assert latency < max(0.5, 0.2 * whole_run), (latency, whole_run)
    if jobs > 0:
        assert workers, "the interrupt came before any worker ran"
    assert not [p for p in workers if os.path.exists(f"/proc/{p}")], workers
    assert not children(os.getpid())
