"""Issue 22 (hardening, second round): the bounds of the command line in Python, Ctrl-C, the
stepper report's figures, Tracking.base_dir and the messages. Each test failed before its fix."""

import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, SOURCE

MOTIONS = SOURCE / "examples" / "motions"
TRACKING = SOURCE / "examples" / "tracking"


def child(code, env_extra=None):
    """A Python child running `code` with this suite's module path; (process, start time)."""
    env = dict(os.environ)
    env.update(env_extra or {})
    return subprocess.Popen([sys.executable, "-c", textwrap.dedent(code)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


# --- item 1: the command line's bounds, from the same source -----------------------------------

def test_pullout_intervals_bounded_as_on_the_command_line():
    p = ricimaf.Params.from_file(DATA_PARAMS)
    # 10**9 asked for six 7.45 GiB columns; 2**40 was a raw pybind11 TypeError
    for n in (10**9, 2**40, 1000001, 1, -5):
        with pytest.raises(ValueError, match=r"intervals = -?\d+: must be an integer from 2 to 1000000"):
            ricimaf.pullout_curve(p, n)
    assert len(ricimaf.pullout_curve(p, 2)["wheel_rate"]) == 3


def test_planned_output_bounded_as_on_the_command_line(params):
    # ricimaf-sim refuses a run that plans more than 10 GB of CSV (tests/test_cli_faults.cpp:
    # "50000001 rows of 29 columns, up to 36.3 GB"); Python allocated 50e6 x 29 doubles (11.6 GB)
    # for it. Run in a child with its address space capped at 4 GB, so that a binding without the
    # bound fails with a MemoryError (or is killed) instead of taking this machine's memory.
    proc = child(f"""
        import resource, ricimaf
        resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
        scen = {{"duration": 50, "output_step": 1e-6, "torque": [[0, 0.01, 0.01]]}}
        try:
            ricimaf.simulate(ricimaf.Params(), scen, integrator="rk")
        except ValueError as e:
            print("ValueError:", e)
        """)
    out, err = proc.communicate(timeout=120)
    assert "ValueError: the run asks for 50000001 rows of 29 columns, up to 36.3 GB of CSV" in out, err
    assert "the cap is 10 GB" in out


def test_default_step_budget_as_on_the_command_line(params):
    # ricimaf-sim's default budget (10^6 + 10^6 per second + 10 per row) stops a run stuck in tiny
    # steps (a 1e-10 m caster trail in a turn: 1.5e6 rk steps take 0.6 s); Python's max_steps
    # defaulted to 0, no cap, and the same run went on for minutes. In a child with a deadline.
    proc = child("""
        import ricimaf
        p = ricimaf.Params()
        p["geometry.caster_trail"] = 1e-10
        scen = {"duration": 0.5, "output_step": 0.1, "torque": [[0, 0.02, 0.0]]}
        try:
            ricimaf.simulate(p, scen, integrator="rk")
        except ricimaf.SolverError as e:
            print("SolverError:", e, "| rows", len(e.result))
        r = ricimaf.simulate(p, {"duration": 0.01, "output_step": 0.01, "torque": [[0, 0.02, 0.0]]},
                             integrator="rk", max_steps=0)
        print("no cap:", r.ok)
        """)
    try:
        out, err = proc.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail("the run without a step budget did not end within 90 s")
    assert "step cap reached (max_steps 1500060); this is the default step budget of the run" in out, err
    assert "max_steps=N raises it, max_steps=0 removes it" in out
    assert "no cap: True" in out


def test_default_step_budget_counts_track_samples():
    t = ricimaf.Tracking.from_file(TRACKING / "circle_kanayama_torque.yaml")
    d = t.to_dict()
    d["duration"], d["output_step"] = 0.002, 0.001
    d["controller"]["period"] = 1e-8  # 2e5 samples, each a stop: within 10^6 + 10 per sample
    r = ricimaf.track(DATA_PARAMS, ricimaf.Tracking.from_dict(d, base_dir=t.base_dir), integrator="rk",
                      max_steps=None)
    assert r.ok and r.summary.steps >= 199999


# --- item 8: lost steps of NaN, inf, huge load angles -------------------------------------------

def test_lost_steps_saturate_and_nan_raises():
    big = ricimaf.stepper_lost_steps(np.array([np.inf, -np.inf, 1e20, -2e19, 1e30]))
    top = 8_000_000_000_000_000_000
    assert big.tolist() == [top, -top, top, -top, top]
    assert ricimaf.stepper_lost_steps(2e19) == top  # was a negative count (wrapped)
    with pytest.raises(ValueError, match="load angle is NaN"):
        ricimaf.stepper_lost_steps(np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="load angle is NaN"):
        ricimaf.stepper_lost_steps(float("nan"))


# --- item 9: messages ---------------------------------------------------------------------------

def test_sweep_native_pool_takes_any_worker_count(params):
    runs = [(params, {"duration": 0.1, "output_step": 0.05, "torque": [[0, 0.01, 0.01]]})] * 3
    native = ricimaf.sweep(runs, workers=2**40, pool="native", integrator="rk")
    threads = ricimaf.sweep(runs, workers=2**40, pool="threads", integrator="rk")
    assert all(r.ok for r in native + threads)
    assert all(np.array_equal(a.values, b.values) for a, b in zip(native, threads))


def test_motor_report_first_slip_none_without_a_slip(params):
    p = ricimaf.Params.from_file(SOURCE / "tests" / "reference" / "stepper_stall.params.yaml")
    r = ricimaf.drive(p, MOTIONS / "stepper_lost_steps.yaml", integrator="rk")
    right, left = r.summary.stepper
    assert right.pole_slip and right.first_pole_slip is not None and right.first_pole_slip > 0
    assert not left.pole_slip and left.first_pole_slip is None


def test_unknown_option_names_the_command_not_a_private_function(params):
    run = {"params": params, "tracking": TRACKING / "circle_kanayama_torque.yaml", "intergrator": "rk"}
    (result,) = ricimaf.sweep([run], workers=1)
    assert isinstance(result.error, TypeError)
    text = str(result.error)
    assert "_prepare" not in text
    assert "track run has no option 'intergrator'" in text
    assert "integrator, rtol, atol, max_steps" in text
    with pytest.raises(TypeError, match="intergrator") as e:
        ricimaf.track(params, TRACKING / "circle_kanayama_torque.yaml", intergrator="rk")
    assert "_prepare" not in str(e.value)


# --- item 5: Tracking.base_dir absolute ---------------------------------------------------------

def test_tracking_base_dir_is_absolute_and_survives_a_chdir(tmp_path, monkeypatch):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "plan.csv").write_text("t,x,y,psi,v,omega\n0,0,0,0,0.1,0\n1,0.1,0,0,0.1,0\n")
    (tmp_path / "robot.yaml").write_text(DATA_PARAMS.read_text())
    (tmp_path / "sub" / "run.yaml").write_text(
        "duration: 0.5\noutput_step: 0.1\ncontroller: {outer: kanayama, params: ../robot.yaml}\n"
        "drive: {kind: torque}\nreference: {kind: samples, file: plan.csv}\n")
    monkeypatch.chdir(tmp_path)
    t = ricimaf.Tracking.from_file("sub/run.yaml")  # a relative path
    assert os.path.isabs(t.base_dir)
    assert pathlib.Path(t.base_dir) == tmp_path / "sub"
    monkeypatch.chdir(tmp_path / "sub")  # elsewhere: the documented sweep recipe still works
    again = ricimaf.Tracking.from_dict(t.to_dict(), base_dir=t.base_dir)
    assert again.base_dir == t.base_dir
    monkeypatch.chdir("/")
    d = ricimaf.Tracking.from_yaml((tmp_path / "sub" / "run.yaml").read_text(), base_dir=tmp_path / "sub")
    assert os.path.isabs(d.base_dir)
    r = ricimaf.track(DATA_PARAMS, again, integrator="rk")
    assert r.ok and len(r) == 6


# --- item 2: Ctrl-C ------------------------------------------------------------------------------

LONG_DRIVE = """
    import signal, sys, time, ricimaf
    signal.signal(signal.SIGINT, signal.default_int_handler)  # also where the test runs with SIGINT ignored
    p = ricimaf.Params.from_file(sys.argv[1] if len(sys.argv) > 1 else {params!r})
    motion = {{"duration": 20000.0, "output_step": 0.1, "wheel_rates": [[0, 0, 0], [1, 3, 2]]}}
    print("start", flush=True)
    try:
        {call}
    except KeyboardInterrupt as e:
        print("interrupted:", type(e).__name__, flush=True)
        {report}
    """


def interrupt(code, after=1.5, deadline=30.0):
    """Runs `code` in a child, sends SIGINT `after` seconds after it printed "start", and returns
    (stdout, stderr, seconds from the signal to the child's end)."""
    proc = child(code)
    line = proc.stdout.readline()
    assert line.strip() == "start", proc.stderr.read()
    time.sleep(after)
    proc.send_signal(signal.SIGINT)
    sent = time.monotonic()
    try:
        out, err = proc.communicate(timeout=deadline)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        pytest.fail(f"SIGINT did not stop the run within {deadline} s: {out} {err}")
    return out, err, time.monotonic() - sent


def test_ctrl_c_stops_a_long_drive_with_the_rows_so_far():
    # A 20000 s drive (2e5 rows, minutes of work) raised KeyboardInterrupt only when it had finished.
    code = LONG_DRIVE.format(params=str(SOURCE / "tests" / "reference" / "stepper_gentle.params.yaml"),
                             call='ricimaf.drive(p, motion, integrator="rk")',
                             report='r = e.result; print("rows", len(r), "t_end", r.summary.t_end, "ok", r.ok)')
    out, err, took = interrupt(code)
    assert "interrupted: Interrupted" in out, err
    rows = int(out.split("rows ")[1].split()[0])
    t_end = float(out.split("t_end ")[1].split()[0])
    assert 0 < rows < 200001 and 0 < t_end < 20000.0
    assert "ok False" in out
    # between two rows, checked at least every 50 ms: far less than a second on any build
    assert took < 5.0


@pytest.mark.parametrize("pool", ["native", "threads"])
def test_ctrl_c_stops_a_sweep_with_the_results_so_far(pool):
    # The native pool finished every run and then threw all results away.
    code = LONG_DRIVE.format(
        params=str(SOURCE / "tests" / "reference" / "stepper_gentle.params.yaml"),
        call=f'ricimaf.sweep([{{"command": "drive", "params": p, "motion": motion}}] * 8, workers=2, '
             f'pool="{pool}", integrator="rk")',
        report='rs = e.results; print("runs", len(rs), "stopped", sum(r is not None and not r.ok for r in rs), '
               '"rows", sum(len(r) for r in rs if r is not None))')
    out, err, took = interrupt(code)
    assert "interrupted: Interrupted" in out, err
    assert "runs 8" in out
    stopped = int(out.split("stopped ")[1].split()[0])
    rows = int(out.split("rows ")[1].split()[0])
    assert stopped >= 1 and rows > 0
    assert took < 5.0
