"""Many runs at once: sweep() on the cores of this machine, or on a Dask cluster."""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any, Iterable, List, Mapping, Optional

import numpy as np

from . import _core
from ._commands import job_of
from ._results import Interrupted, Result, finish

__all__ = ["sweep"]


def _failed(error: BaseException) -> Result:
    return Result("", [], [], np.empty((0, 0)), None, error)


def _run_local(runs: List[Any], workers: int, pool: str, defaults: Mapping) -> List[Result]:
    results: List[Optional[Result]] = [None] * len(runs)
    jobs = []
    for i, run in enumerate(runs):
        try:
            jobs.append((i, job_of(run, defaults)))
        except Exception as e:  # a bad run is that run's error; the others go on
            results[i] = _failed(e)
    _core._clear_stop()
    if pool == "native":
        # C++ threads; Ctrl-C is seen between two rows by the run on this (the main) thread, which
        # stops the others there too; the runs not started come back as None
        outcomes = _core.execute_all([job for _, job in jobs], min(workers, max(1, len(jobs))))
        for (i, _), outcome in zip(jobs, outcomes):
            results[i] = None if outcome is None else finish(outcome, raise_errors=False)
    elif workers == 1 or len(jobs) <= 1:
        for i, job in jobs:
            results[i] = finish(_core.execute(job), raise_errors=False)
            if isinstance(results[i].error, KeyboardInterrupt):
                break
    else:
        ex = ThreadPoolExecutor(max_workers=min(workers, len(jobs)))
        futures = [(i, ex.submit(lambda job: finish(_core.execute(job), raise_errors=False), job)) for i, job in jobs]
        try:
            for i, future in futures:
                results[i] = future.result()
        except KeyboardInterrupt:
            # Ctrl-C reaches this (the main) thread: the runs in progress stop between two rows, the
            # ones not started are cancelled
            _core._stop_runs()
            ex.shutdown(wait=True, cancel_futures=True)
            for i, future in futures:
                if not future.cancelled() and future.done() and future.exception() is None:
                    results[i] = future.result()
            raise _interrupted(results) from None
        ex.shutdown(wait=True)
    if any(isinstance(r.error, KeyboardInterrupt) for r in results if r is not None) or _core._stopped():
        raise _interrupted(results)
    return results  # type: ignore[return-value]


def _interrupted(results: List[Optional[Result]]) -> Interrupted:
    done = sum(r is not None and r.ok for r in results)
    stopped = sum(r is not None and isinstance(r.error, KeyboardInterrupt) for r in results)
    return Interrupted(
        f"interrupted by SIGINT: {done} of {len(results)} runs completed, {stopped} stopped part-way, "
        f"{sum(r is None for r in results)} not started",
        results=results,
    )


def _run_chunk(runs: List[Any], defaults: Mapping) -> List[Result]:
    """A Dask task: one chunk of runs, one after the other on the worker's thread."""
    return _run_local(runs, 1, "threads", defaults)


def _run_dask(runs: List[Any], client: Any, chunk_size: Optional[int], defaults: Mapping) -> List[Result]:
    if not runs:
        return []
    if chunk_size is None:
        threads = sum(client.nthreads().values()) or 1
        chunk_size = max(1, math.ceil(len(runs) / (4 * threads)))  # a few chunks per worker thread
    chunks = [runs[k : k + chunk_size] for k in range(0, len(runs), chunk_size)]
    futures = client.map(_run_chunk, chunks, [dict(defaults)] * len(chunks), pure=False)
    results: List[Result] = []
    for chunk, future in zip(chunks, futures):
        try:
            part = future.result()
        except Exception as e:  # the chunk's task failed (a worker died): each of its runs says so
            part = [_failed(e) for _ in chunk]
        results.extend(part)
    return results


def sweep(
    runs: Iterable[Any],
    workers: Optional[int] = None,
    *,
    client: Any = None,
    chunk_size: Optional[int] = None,
    pool: str = "native",
    **defaults: Any,
) -> List[Result]:
    """Runs many commands, each with its own parameters and input; the results in input order.

    A run is a mapping ``{"params": ..., "scenario": ..., option: value, ...}`` (``"motion"`` for
    inverse; ``"command"`` names the command when the input key does not), or a ``(params,
    scenario)`` pair for simulate; ``defaults`` are options for every run (a run's own win), e.g.
    ``sweep(runs, integrator="rk")``. Parameters and inputs may be objects, file paths or dicts.

    workers: threads on this machine (default: os.cpu_count(); more than the runs is as many as the
    runs); each integration runs with the GIL released. pool: "native" (the default: one call, the
    runs on C++ threads, the Python objects built once at the end; 2.2-2.8x on two workers) or
    "threads" (a ThreadPoolExecutor calling the binding once per run, which holds the GIL to build
    each run's result: 1.1-1.5x on two workers for short runs, docs/performance.md). client: a ``distributed.Client``: the runs go in
    chunks of ``chunk_size`` (default: about four chunks per worker thread) to the cluster's
    workers, which must be able to import ricimaf.

    A run that fails is reported as its result's ``error`` (ValueError or TypeError for a bad
    input or option, SolverError with the rows so far); the other runs are not affected. Ctrl-C
    (SIGINT) stops the runs in progress between two rows and raises Interrupted (a
    KeyboardInterrupt) whose ``results`` are those so far (None for a run not started).
    """
    runs = list(runs)
    if client is not None:
        return _run_dask(runs, client, chunk_size, defaults)
    if workers is None:
        workers = os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, int):
        raise TypeError(f"workers = {workers!r} is a {type(workers).__name__}; expected an int >= 1")
    if workers < 1:
        raise ValueError(f"workers = {workers}: must be >= 1")
    if pool not in ("threads", "native"):
        raise ValueError(f"pool = {pool!r}: must be 'threads' or 'native'")
    return _run_local(runs, workers, pool, defaults)
