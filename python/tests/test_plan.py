"""ricimaf.plan (docs/model.md section 17): the Python face of ``ricimaf-sim plan``. The planner's
physics is tested in tests/test_plan.cpp; here: the result's fields, the motion running through
drive() as it is, the kinematic problem never slower, and the errors."""

import os

import numpy as np
import pytest

import ricimaf

SRC = os.path.join(os.path.dirname(__file__), "..", "..")
PARAMS = os.path.join(SRC, "data", "params.yaml")
LEMNISCATE = os.path.join(SRC, "examples", "plan", "lemniscate.path.yaml")


@pytest.fixture(scope="module")
def lap():
    return ricimaf.plan(PARAMS, LEMNISCATE)


def test_the_plan_runs_through_drive_without_losing_steps(lap):
    assert lap.torque_constrained and lap.grip_constrained and not lap.reverse
    p = lap.points
    n = len(p["s"])
    assert n == len(p["bound"]) and all(len(v) == n for k, v in p.items() if k != "bound")
    assert p["sdot"][0] == 0 and p["sdot"][-1] == 0 and lap.duration == pytest.approx(p["t"][-1])
    # the speed stays under every constraint's own limit (the planner's maximum velocity curve)
    assert np.all(p["sdot"] <= p["limit_all"] * (1 + 1e-9))
    assert np.all(p["limit_all"] <= np.minimum(p["limit_wheel_rate"], p["limit_torque"]) * (1 + 1e-9))
    assert {s.bound for s in lap.stretches} >= {"wheel rate", "torque", "ringing"}
    run = ricimaf.drive(PARAMS, lap.motion, integrator="rk")
    for m in run.summary.stepper:
        assert m.lost_steps == 0 and not m.pole_slip and m.min_torque_margin > 0.2
    assert run.summary.t_end == pytest.approx(lap.duration, abs=0.01)
    df = lap.to_pandas()
    assert list(df["bound"])[0] == p["bound"][0] and len(df) == n


def test_the_kinematic_problem_is_never_slower_and_the_summary_says_what_bound(lap):
    kin = ricimaf.plan(PARAMS, LEMNISCATE, constraints="kinematic")
    assert not kin.torque_constrained and not kin.grip_constrained
    assert kin.duration < lap.duration
    assert "torque not constrained" in kin.summary and "wheel rate" in kin.summary


def test_write_gives_a_motion_file(lap, tmp_path):
    f = tmp_path / "lap.motion.yaml"
    lap.write(f)
    m = ricimaf.Motion.from_file(str(f))
    assert m.duration == lap.duration and m.wheel_rates.shape == (len(lap.points["s"]), 3)


def test_bad_input_and_an_impossible_start(tmp_path):
    with pytest.raises(ValueError, match="intervals"):
        ricimaf.plan(PARAMS, LEMNISCATE, intervals=3)
    bad = tmp_path / "bad.path.yaml"
    bad.write_text("reference: {kind: circle, size: 1.0, rate: 0.3}\n"
                   "limits: {max_wheel_rate: 25, max_wheel_accel: 100, torque_reserve: 1.5, grip_reserve: 0.2}\n")
    with pytest.raises(ValueError, match="torque_reserve = 1.5 is out of range"):
        ricimaf.plan(PARAMS, bad)
    slippery = ricimaf.Params.from_file(PARAMS).replace({"friction.ground_mu": 0.0})
    with pytest.raises(ricimaf.PlanInfeasible, match="cannot even start.*grip"):
        ricimaf.plan(slippery, LEMNISCATE)
