"""simulate() and inverse(): inputs in every form, the result object, the errors."""

import os
import pickle
import re
import threading
import time

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, REFERENCE, SCENARIOS

yaml = pytest.importorskip("yaml")
TURN = SCENARIOS / "turn.yaml"


def test_inputs_as_objects_paths_and_dicts(params):
    by_path = ricimaf.simulate(DATA_PARAMS, TURN, integrator="rk")
    scenario_dict = yaml.safe_load(open(TURN))
    by_dict = ricimaf.simulate(params.to_dict(), scenario_dict, integrator="rk")
    by_object = ricimaf.simulate(params, ricimaf.Scenario.from_dict(scenario_dict), integrator="rk")
    s = ricimaf.Scenario.from_file(TURN)
    by_ctor = ricimaf.simulate(params, ricimaf.Scenario(s.duration, s.output_step, s.torque, scenario_dict.get("initial")),
                               integrator="rk")
    for r in (by_dict, by_object, by_ctor):
        assert np.array_equal(r.values, by_path.values)
    assert ricimaf.Scenario.from_dict(s.to_dict()).to_dict() == s.to_dict()
    assert np.array_equal(by_path["t"], s.times)


def test_result_is_a_view_of_the_buffer(params):
    r = ricimaf.simulate(params, TURN, integrator="rk")
    assert r.values.shape == (len(r), 29) and r.values.dtype == np.float64
    x = r["x"]
    assert np.shares_memory(x, r.values) and x.flags["C_CONTIGUOUS"] and x is not r.values
    assert r.x is not None and np.array_equal(r.x, x)
    assert r.values.base is not None and not r.values.flags["OWNDATA"]
    assert r.units["lambda_r"] == "N" and r.units["dsigma"] == "rad/s"
    with pytest.raises(KeyError, match="no column 'z'"):
        r["z"]
    with pytest.raises(AttributeError):
        r.z
    del r  # the columns keep the buffer alive
    assert np.isfinite(x).all()


def test_to_pandas_and_pickle(params):
    pd = pytest.importorskip("pandas")
    r = ricimaf.inverse(params, REFERENCE / "hard_stop.motion.yaml")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == r.columns and len(df) == len(r)
    assert np.array_equal(df["grip_r"].to_numpy(), r["grip_r"])
    back = pickle.loads(pickle.dumps(r))
    assert back.columns == r.columns and np.array_equal(back.values, r.values) and back.summary == r.summary


def test_summary(params):
    r = ricimaf.inverse(params, REFERENCE / "hard_stop.motion.yaml", rtol=1e-10, atol=1e-12)
    s = r.summary
    assert s.command == "inverse" and s.rows == len(r) and s.t_end == 2.5
    assert s.max_power_error is None  # the power balance is simulate's
    # the reference README: the driven wheels need grip 2.067 from t = 1.50 s, more than mu = 0.8
    right, left, caster = s.contacts
    assert right.name == "right wheel" and right.floor_slip and left.floor_slip and not caster.floor_slip
    assert right.first_floor_slip == 1.5 and abs(right.max_grip - 2.067) < 1e-3
    assert s.floor_slip and not s.lifted and s.first_floor_slip == 1.5 and s.lost_steps is None
    # the contacts by name, and the old names of floor slip as deprecated aliases
    assert (s.right_wheel, s.left_wheel, s.caster) == s.contacts
    assert s.pole_slip is None  # no steppers in inverse: no pole slip report
    with pytest.warns(DeprecationWarning, match="floor_slip"):
        assert s.slipped is True
    with pytest.warns(DeprecationWarning, match="first_floor_slip"):
        assert s.right_wheel.first_slip == 1.5 and s.first_slip == 1.5
    flip = ricimaf.simulate(REFERENCE / "params_default.yaml", REFERENCE / "reverse_flip.scenario.yaml")
    # the left wheel's load is negative from 2.21 to 2.55 s (35 rows), the right's from 2.66 s
    assert flip.summary.lifted and flip.summary.contacts[1].lifted_rows == 35
    assert flip.summary.contacts[1].first_lift == pytest.approx(2.21)
    assert 0 < flip.summary.max_power_error < 1e-3 * flip.summary.max_power


def bad_scenario_texts():
    yield "duration: 5.0", "duration: -1.0"
    yield "output_step: 0.01", "output_step: .nan"
    yield "duration: 5.0", "duration: 5.0\nspeed: 3.0"
    yield "  - [0.0,", "  - [0.0, 1.0]\n  - [0.0,"
    yield "  sigma: 0.0", "  sigma: 0.0\n  omega: 1.0"


@pytest.mark.parametrize("old,new", list(bad_scenario_texts()))
def test_bad_scenario_dicts_give_the_loaders_sentence(old, new):
    text = open(TURN).read()
    assert old in text
    text = text.replace(old, new, 1)
    with pytest.raises(ValueError) as from_file:
        ricimaf.Scenario.from_yaml(text, "s.yaml")
    message = re.sub(r"^s\.yaml(:\d+:\d+)?: ", "", str(from_file.value))
    with pytest.raises(ValueError) as from_dict:
        ricimaf.Scenario.from_dict(yaml.safe_load(text))
    assert str(from_dict.value) == message


def test_breakpoint_order_and_missing_keys():
    with pytest.raises(ValueError, match=r"torque\[1\] t = 0.5 is not after torque\[0\] t = 1.0"):
        ricimaf.Scenario(1.0, 0.1, [[1.0, 0, 0], [0.5, 0, 0]])
    with pytest.raises(ValueError, match="missing required key"):
        ricimaf.Scenario.from_dict({"duration": 1.0})
    with pytest.raises(ValueError, match=r"not a breakpoint; expected a list of 3 numbers"):
        ricimaf.Scenario(1.0, 0.1, np.zeros((2, 2)))
    with pytest.raises(ValueError, match="not allowed in a motion file"):
        ricimaf.Motion(1.0, 0.1, [[0, 1, 1]], initial={"dtheta_r": 1.0})
    with pytest.raises(TypeError, match=r"duration = '1' is a str"):
        ricimaf.Scenario("1", 0.1, [[0, 0, 0]])
    with pytest.raises(TypeError, match=r"torque\[0\]\[1\] = None|torque\[0\]\[1\]"):
        ricimaf.Scenario(1.0, 0.1, [[0, object(), 0]])
    with pytest.raises(TypeError, match="dtype complex"):
        ricimaf.Scenario(1.0, 0.1, np.zeros((1, 3), dtype=complex))
    with pytest.raises(TypeError):
        ricimaf.simulate(ricimaf.Params(), 42)


@pytest.mark.parametrize("options,error,match", [
    ({"rtol": 0.0}, ValueError, r"rtol = 0: the relative tolerance must be a number from 1e-14 to 0\.01"),
    ({"atol": float("nan")}, ValueError, r"atol = nan"),
    ({"max_steps": -1}, ValueError, r"max_steps = -1"),
    ({"integrator": "euler"}, ValueError, r"integrator = 'euler': must be 'ida' or 'rk'"),
    ({"integrator": "rk", "alpha": 1.0}, ValueError, r"alpha = 1: applies to the ida integrator only"),
    ({"integrator": "rk", "interpolate": True}, ValueError, r"interpolate"),
    ({"rtol": "1e-8"}, TypeError, r"rtol = '1e-8' is a str"),
    ({"max_steps": 2.5}, TypeError, r"max_steps = 2.5 is a float"),
    ({"project": 1}, TypeError, r"project = 1 is a int"),
    ({"tolerance": 1e-8}, TypeError, r"tolerance"),
])
def test_bad_options(params, options, error, match):
    with pytest.raises(error, match=match):
        ricimaf.simulate(params, TURN, **options)


def test_refused_input_is_a_value_error(params):
    # a torque breakpoint table the integrator refuses before it starts would be a ValueError;
    # a NaN initial state is refused by the loader already (finite numbers only)
    with pytest.raises(ValueError, match="initial.sigma"):
        ricimaf.Scenario(1.0, 0.1, [[0, 0, 0]], initial={"sigma": float("nan")})


def test_solver_failure_keeps_the_rows(params):
    with pytest.raises(ricimaf.SolverError) as info:
        ricimaf.simulate(params, SCENARIOS / "bench10.yaml", integrator="rk", max_steps=100)
    r = info.value.result
    assert 0 < len(r) < 1001 and r.summary.rows == len(r) and not r.ok
    full = ricimaf.simulate(params, SCENARIOS / "bench10.yaml", integrator="rk")
    assert np.array_equal(r.values, full.values[: len(r)])
    assert "step cap reached" in str(info.value)
    back = pickle.loads(pickle.dumps(info.value))
    assert isinstance(back, ricimaf.SolverError) and len(back.result) == len(r)


def test_the_gil_is_released_while_integrating(params):
    # a long IDA run in a thread; this thread must keep running Python meanwhile
    scenario = ricimaf.Scenario(1200.0, 0.01, [[0.0, 0.02, 0.02], [30.0, 0.02, -0.01]])
    done = threading.Event()
    elapsed = []

    def worker():
        start = time.perf_counter()
        ricimaf.simulate(params, scenario, rtol=1e-10, atol=1e-12)
        elapsed.append(time.perf_counter() - start)
        done.set()

    thread = threading.Thread(target=worker)
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0)
    thread.join()
    # with the GIL held throughout, this loop would not run until the run ended
    assert elapsed[0] > 0.02 and ticks > 100, (elapsed, ticks)


def overcommit_refuses_23_gb():
    try:
        mode = open("/proc/sys/vm/overcommit_memory").read().strip()
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (OSError, ValueError):
        return False
    return mode in ("0", "2") and total < 16e9


def test_rows_beyond_the_cap_are_refused(params):
    # 1e9 rows are beyond the loader's cap of 1e8 (docs/reliability.md): ValueError naming it, at once
    with pytest.raises(ValueError, match="the cap is at most 100000000"):
        ricimaf.Scenario(1e7, 0.01, [[0.0, 0.0, 0.0]])


@pytest.mark.skipif(not overcommit_refuses_23_gb(), reason="the kernel might grant 23 GB of address space")
def test_rows_beyond_memory_are_a_memory_error(params):
    # 1e8 rows (the cap) of 29 columns would be 23 GB: refused before the run starts
    scenario = ricimaf.Scenario(1e6 - 0.01, 0.01, [[0.0, 0.0, 0.0]])
    with pytest.raises(MemoryError):
        ricimaf.simulate(params, scenario, integrator="rk")
    results = ricimaf.sweep([(params, scenario), (params, TURN)], workers=2)
    assert isinstance(results[0].error, MemoryError) and results[1].ok
