"""sweep(): many runs on this machine's threads, in input order, each run's error its own."""

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, REFERENCE, SCENARIOS

BENCH = SCENARIOS / "bench10.yaml"


def family(n):
    """n parameter sets with the chassis mass spread around its estimate."""
    base = ricimaf.Params.from_file(DATA_PARAMS)
    return [base.replace({"inertia.chassis_mass": 1.5 * (0.8 + 0.4 * k / max(n - 1, 1))}) for k in range(n)]


@pytest.mark.parametrize("workers,pool", [(1, "threads"), (2, "threads"), (2, "native"), (3, "native")])
def test_results_in_input_order(workers, pool):
    params = family(6)
    scenario = ricimaf.Scenario.from_file(BENCH)
    results = ricimaf.sweep([{"params": p, "scenario": scenario} for p in params], workers=workers, pool=pool,
                            integrator="rk")
    assert len(results) == 6
    for p, r in zip(params, results):
        assert r.ok and np.array_equal(r.values, ricimaf.simulate(p, scenario, integrator="rk").values)
    # a heavier chassis gets less far under the same torques
    assert all(a.x[-1] > b.x[-1] for a, b in zip(results, results[1:]))


def test_failed_runs_keep_their_errors():
    p = ricimaf.Params()
    runs = [
        (p, BENCH),
        {"params": {"geometry": {"wheel_radius": 0.04}}, "scenario": BENCH},  # missing keys
        {"params": p, "scenario": BENCH, "integrator": "rk", "max_steps": 50},  # solver failure
        {"params": p, "scenario": BENCH, "rtol": -1.0},  # bad option
        {"params": p, "scenario": BENCH, "rtol": "tight"},  # wrong kind
        {"params": p, "motion": REFERENCE / "hard_stop.motion.yaml"},  # inverse
        "not a run",
        {"params": p, "scenario": BENCH, "motion": REFERENCE / "hard_stop.motion.yaml"},
    ]
    for pool in ("threads", "native"):
        results = ricimaf.sweep(runs, workers=2, pool=pool)
        assert [r.ok for r in results] == [True, False, False, False, False, True, False, False]
        assert isinstance(results[1].error, ValueError) and "missing required key(s)" in str(results[1].error)
        assert isinstance(results[2].error, ricimaf.SolverError) and 0 < len(results[2]) < 1001
        assert results[2].error.result is results[2]
        assert isinstance(results[3].error, ValueError) and "rtol = -1" in str(results[3].error)
        assert isinstance(results[4].error, TypeError) and "rtol" in str(results[4].error)
        assert results[5].command == "inverse" and len(results[5]) == 251
        assert isinstance(results[6].error, TypeError) and isinstance(results[7].error, ValueError)
        with pytest.raises(ValueError):
            results[1].raise_error()
        assert results[0].raise_error() is results[0]


def test_defaults_and_arguments():
    p = ricimaf.Params()
    r = ricimaf.sweep([{"params": p, "scenario": BENCH}, {"params": p, "scenario": BENCH, "integrator": "ida"}],
                      integrator="rk", rtol=1e-6, atol=1e-8)
    assert r[0].summary.steps != r[1].summary.steps  # rk there, ida here
    assert ricimaf.sweep([]) == []
    with pytest.raises(ValueError, match="workers = 0"):
        ricimaf.sweep([(p, BENCH)], workers=0)
    with pytest.raises(TypeError, match="workers"):
        ricimaf.sweep([(p, BENCH)], workers=1.5)
    with pytest.raises(ValueError, match="pool"):
        ricimaf.sweep([(p, BENCH)], pool="processes")


def test_native_pool_refuses_a_missing_job():
    # ricimaf._core.execute_all is the native pool under sweep(); a None among its jobs is a
    # TypeError naming the item, not a null dereference
    from ricimaf import _core

    with pytest.raises(TypeError, match=r"jobs\[0\] is None"):
        _core.execute_all([None], 1)
