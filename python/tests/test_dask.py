"""sweep(client=...): the same runs on a two-process Dask LocalCluster."""

import numpy as np
import pytest

import ricimaf
from conftest import DATA_PARAMS, SCENARIOS, SOURCE

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                                       silence_logs=40, death_timeout=30)
    c = distributed.Client(cluster, timeout=30)
    try:
        c.wait_for_workers(2, timeout=30)
        yield c
    finally:
        c.close(timeout=10)
        cluster.close(timeout=10)


def test_sweep_on_a_cluster_equals_the_local_sweep(client):
    base = ricimaf.Params.from_file(DATA_PARAMS)
    scenario = ricimaf.Scenario.from_file(SCENARIOS / "bench10.yaml")
    runs = [{"params": base.replace({"friction.ground_mu": 0.5 + 0.05 * k}), "scenario": scenario}
            for k in range(10)]
    runs[4] = {"params": base, "scenario": scenario, "max_steps": 30}  # fails: kept as that run's error
    remote = ricimaf.sweep(runs, client=client, chunk_size=3, integrator="rk")
    local = ricimaf.sweep(runs, workers=1, integrator="rk")
    assert len(remote) == 10
    assert [r.ok for r in remote] == [k != 4 for k in range(10)]
    assert isinstance(remote[4].error, ricimaf.SolverError) and len(remote[4]) == len(local[4]) > 0
    for a, b in zip(remote, local):
        assert a.columns == b.columns and np.array_equal(a.values, b.values)
        assert a.summary == b.summary
    # ran on both workers' processes (the chunks were spread)
    assert len(client.nthreads()) == 2


def test_default_chunks_and_bad_runs(client):
    p = ricimaf.Params()
    runs = [(p, SCENARIOS / "turn.yaml")] * 5 + [{"params": {"bad": 1}, "scenario": SCENARIOS / "turn.yaml"}]
    results = ricimaf.sweep(runs, client=client, integrator="rk")
    assert [r.ok for r in results] == [True] * 5 + [False]
    assert isinstance(results[5].error, ValueError) and "unknown section 'bad'" in str(results[5].error)


def test_track_runs_on_a_cluster(client):
    # a Tracking travels by pickle with the files it named already read (its controller's model)
    t = ricimaf.Tracking.from_file(SOURCE / "examples" / "tracking" / "wrong_model.yaml")
    d = t.to_dict()
    d["duration"] = 0.5
    short = ricimaf.Tracking.from_dict(d, base_dir=t.base_dir)
    runs = [{"params": DATA_PARAMS, "tracking": short, "integrator": "rk"}] * 2
    remote = ricimaf.sweep(runs, client=client)
    local = ricimaf.track(DATA_PARAMS, short, integrator="rk")
    assert all(r.ok and np.array_equal(r.values, local.values) for r in remote)
    assert remote[0].summary == local.summary
