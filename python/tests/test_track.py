"""ricimaf.Tracking and ricimaf.track: the tracking file's rules through Python, the closed loop's
figures, pickling (what Dask ships) and sweeps over the controller's gains. That track gives the
CLI's numbers is test_reference.py's test_same_numbers_as_the_cli."""

import math
import pickle

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, REFERENCE, SOURCE

TRACKING = SOURCE / "examples" / "tracking"
CIRCLE = TRACKING / "circle_kanayama_torque.yaml"


def short(path, duration=2.0, **controller):
    """The tracking file at `path` as a dict, shortened, with controller keys changed."""
    d = ricimaf.Tracking.from_file(path).to_dict()
    d["duration"] = duration
    d["controller"].update(controller)
    return d


def test_to_dict_reads_back_to_the_same_run():
    t = ricimaf.Tracking.from_file(CIRCLE)
    again = ricimaf.Tracking.from_dict(t.to_dict(), base_dir=t.base_dir)
    a = ricimaf.track(DATA_PARAMS, t, integrator="rk")
    b = ricimaf.track(DATA_PARAMS, again, integrator="rk")
    assert a.columns == b.columns and np.array_equal(a.values, b.values)
    assert (t.drive, t.reference, t.period, t.duration) == ("torque", "circle", 0.001, 20.0)
    assert t.controller_params is None


def test_the_tracking_figures_are_those_of_the_rows():
    r = ricimaf.track(DATA_PARAMS, short(CIRCLE), integrator="rk")
    s = r.summary.tracking
    e = np.hypot(r["x_ref"] - r["x"], r["y_ref"] - r["y"])
    assert s.rows == len(r) == 201
    assert s.rms_position_error == pytest.approx(math.sqrt(np.mean(e**2)), rel=1e-12)
    assert s.max_position_error == pytest.approx(e.max(), rel=1e-12)
    assert s.final_position_error == pytest.approx(e[-1], rel=1e-12)
    assert s.periods == 2000  # 2 s at 1 ms (the sample on the last row acts after the run)
    assert r.summary.stepper is None and r.summary.lost_steps is None


def test_the_late_window_is_that_of_the_rows_after_its_start():
    r = ricimaf.track(DATA_PARAMS, short(CIRCLE), integrator="rk")
    s = r.summary.tracking
    e = np.hypot(r["x_ref"] - r["x"], r["y_ref"] - r["y"])
    h = np.abs(np.angle(np.exp(1j * (r["psi_ref"] - r["psi"]))))
    late = r["t"] >= 1.0
    # the default window: the second half of the 2 s run, the start transient left out
    assert s.window_from == 1.0 and s.window_rows == late.sum() == 101
    assert s.window_rms_position_error == pytest.approx(math.sqrt(np.mean(e[late] ** 2)), rel=1e-12)
    assert s.window_max_position_error == pytest.approx(e[late].max(), rel=1e-12)
    assert s.window_rms_heading_error == pytest.approx(math.sqrt(np.mean(h[late] ** 2)), rel=1e-9)
    assert s.window_max_heading_error == pytest.approx(h[late].max(), rel=1e-9)
    assert s.window_rms_position_error < s.rms_position_error  # the transient is in the whole run only
    # a window of one's own
    w = ricimaf.track(DATA_PARAMS, short(CIRCLE), integrator="rk", window_from=1.5).summary.tracking
    assert w.window_from == 1.5 and w.window_rows == (r["t"] >= 1.5).sum()
    assert w.window_rms_position_error == pytest.approx(math.sqrt(np.mean(e[r["t"] >= 1.5] ** 2)), rel=1e-12)
    with pytest.raises(ValueError, match="window_from"):
        ricimaf.track(DATA_PARAMS, short(CIRCLE), integrator="rk", window_from=-1.0)


def test_a_stepper_drive_reports_its_motors():
    d = short(TRACKING / "lemniscate_kanayama_stepper.yaml")
    r = ricimaf.track(DATA_PARAMS, d, integrator="rk")
    assert r.summary.lost_steps == (0, 0)
    assert [m.name for m in r.summary.stepper] == ["right", "left"]
    assert "load_angle_r" in r.columns
    # weak motors lose steps (examples/tracking/lost_steps.yaml): the report and the column agree
    lost = ricimaf.track(TRACKING / "weak_motors.params.yaml", short(TRACKING / "lost_steps.yaml", 1.0),
                         integrator="rk")
    assert lost.summary.lost_steps == (int(lost["lost_steps_r"][-1]), int(lost["lost_steps_l"][-1]))
    assert lost.summary.lost_steps[0] != 0 and lost.summary.stepper[0].pole_slip and lost.summary.pole_slip
    assert r.summary.pole_slip is False  # steppers, none lost a step
    with pytest.warns(DeprecationWarning, match="pole_slip"):
        assert lost.summary.stepper[0].slipped  # the old name, kept as an alias


def test_the_controller_model_of_the_file_is_used():
    t = ricimaf.Tracking.from_file(TRACKING / "wrong_model.yaml")
    assert t.controller_params["inertia.chassis_mass"] == pytest.approx(1.3 * ricimaf.Params.from_file(
        DATA_PARAMS)["inertia.chassis_mass"])
    # the same file without the controller's model: another run
    d = t.to_dict()
    del d["controller"]["params"]
    d["duration"] = 1.0
    own = ricimaf.track(DATA_PARAMS, ricimaf.Tracking.from_dict(d), integrator="rk")
    d["controller"]["params"] = "controller_mass30.params.yaml"
    wrong = ricimaf.track(DATA_PARAMS, ricimaf.Tracking.from_dict(d, base_dir=TRACKING), integrator="rk")
    assert not np.array_equal(own["tau_r"], wrong["tau_r"])


def test_pickled_inputs_give_the_same_run():
    for name in ["wrong_model.yaml", "samples_kanayama_torque.yaml"]:
        t = ricimaf.Tracking.from_file(TRACKING / name)
        u = pickle.loads(pickle.dumps(t))
        assert (u.reference, u.drive, u.duration) == (t.reference, t.drive, t.duration)
        assert (u.controller_params is None) == (t.controller_params is None)
        d = t.to_dict()
        d["duration"] = 0.5
        a = ricimaf.track(DATA_PARAMS, ricimaf.Tracking.from_dict(d, base_dir=t.base_dir), integrator="rk")
        b = ricimaf.track(DATA_PARAMS, pickle.loads(pickle.dumps(ricimaf.Tracking.from_dict(d, base_dir=t.base_dir))),
                          integrator="rk")
        assert np.array_equal(a.values, b.values)


@pytest.mark.parametrize("change,message", [
    (lambda d: d["controller"]["gains"].update(kq=1.0), "unknown key controller.gains.kq"),
    (lambda d: d["controller"].update(period="fast"), "controller.period"),
    (lambda d: d["controller"].update(period=-1e-3), "controller.period"),
    (lambda d: d["controller"].update(pose="steps"), "needs drive.kind stepper"),
    (lambda d: d["reference"].update(kind="spiral"), "reference.kind"),
    (lambda d: d.update(duration=math.nan), "duration"),
    (lambda d: d["controller"].update(params="no_such_file.yaml"), "no_such_file.yaml"),
])
def test_bad_tracking_inputs_are_value_errors_naming_the_key(change, message):
    d = ricimaf.Tracking.from_file(CIRCLE).to_dict()
    change(d)
    with pytest.raises(ValueError, match=message.replace(".", r"\.")):
        ricimaf.Tracking.from_dict(d)


def test_wrong_kinds_are_type_errors():
    with pytest.raises(TypeError, match="mapping"):
        ricimaf.Tracking.from_dict([1, 2])
    d = ricimaf.Tracking.from_file(CIRCLE).to_dict()
    d["controller"]["gains"] = {1, 2}
    with pytest.raises(TypeError, match="controller.gains"):
        ricimaf.Tracking.from_dict(d)
    with pytest.raises(TypeError, match="tracking"):
        ricimaf.track(DATA_PARAMS, 42)
    with pytest.raises(ValueError, match="integrator"):
        ricimaf.track(DATA_PARAMS, CIRCLE, integrator="euler")


def test_a_stepper_drive_needs_the_stepper_section():
    with pytest.raises(ValueError, match="stepper"):
        ricimaf.track(REFERENCE / "params_default.yaml", TRACKING / "lemniscate_kanayama_stepper.yaml")


def test_a_gain_sweep_keeps_each_runs_error():
    base = short(CIRCLE, 1.0)
    runs = []
    for kx in [2.0, 5.0, 10.0]:
        d = {**base, "controller": {**base["controller"], "gains": {**base["controller"]["gains"], "kx": kx}}}
        runs.append({"params": DATA_PARAMS, "tracking": d})
    bad = {**base, "controller": {**base["controller"], "gains": {**base["controller"]["gains"], "kx": -1.0}}}
    runs.append({"params": DATA_PARAMS, "tracking": bad})
    results = ricimaf.sweep(runs, workers=2, integrator="rk")
    assert [r.ok for r in results] == [True, True, True, False]
    assert isinstance(results[3].error, ValueError) and "controller.gains" in str(results[3].error)
    one = ricimaf.track(DATA_PARAMS, runs[1]["tracking"], integrator="rk")
    assert np.array_equal(one.values, results[1].values)
    # a faster longitudinal gain closes the initial 5 cm gap sooner
    rms = [r.summary.tracking.rms_position_error for r in results[:3]]
    assert rms[0] > rms[2]


def test_the_outer_loops_and_their_gains_come_from_the_registry():
    loops = ricimaf.outer_loops()
    assert list(loops) == ["kanayama", "lookahead", "pure_pursuit"]
    assert loops["kanayama"]["ky"] == {"unit": "1/m^2", "range": "a finite number > 0", "default": 64.0}
    assert loops["pure_pursuit"] == {"distance": {"unit": "m", "range": "a finite number > 0", "default": 0.2}}
    # a partial map takes the other gains' defaults (docs/files.md lists them)
    t = ricimaf.Tracking.from_dict(short(CIRCLE, gains={"kx": 3.0}))
    assert (t.outer, t.gains) == ("kanayama", {"kx": 3.0, "ky": 64.0, "ktheta": 16.0})


def test_pure_pursuit_from_python_follows_the_circle():
    # examples/tracking/circle_pure_pursuit_torque.yaml's circle (centre (0, 1), R 1 m) with
    # L_d = 0.25 m: after 20 s the robot is on the circle to the encoder quantisation (one count is
    # 61 um of wheel arc; the odometry's error is a few counts), far inside the 5 cm it started off
    t = ricimaf.Tracking.from_dict(short(CIRCLE, 20.0, outer="pure_pursuit", gains={"distance": 0.25}))
    assert (t.outer, t.gains) == ("pure_pursuit", {"distance": 0.25})
    r = ricimaf.track(DATA_PARAMS, t, integrator="rk")
    radial = np.hypot(r["x"], r["y"] - 1.0) - 1.0
    assert abs(radial[0]) > 0.04 and abs(radial[-1]) < 5e-4
    with pytest.raises(ValueError, match="unknown key controller.gains.k for controller.outer pure_pursuit; "
                                         "its gains are distance"):
        ricimaf.Tracking.from_dict(short(CIRCLE, outer="pure_pursuit", gains={"k": 1.0}))
