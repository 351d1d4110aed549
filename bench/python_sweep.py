#!/usr/bin/env python3
"""The Python binding's cost on bench10 (docs/performance.md, "Python: sweeps"): prints figures.

- the C++ command alone, per run: ricimaf._core._time_job (commands::simulate into a sink that
  discards the rows; into the binding's column buffer, freed and reused; into fresh buffers, every
  run's kept as a sweep keeps them), and `ricimaf-bench simulate` (the project's integration
  figure: the simulator's rows, no command, no recorder, no summary);
- `ricimaf.sweep` of N runs, workers 1 and 2, on the thread pool and on the native pool;
- the same N runs as separate `ricimaf-sim` processes, one after the other: CSV to a file, and
  CSV to a file read back into NumPy (what a script without the binding does).

Usage: PYTHONPATH=build/python:python python3 bench/python_sweep.py [--runs 1000] [--repeat 5]
       [--sim build/src/cli/ricimaf-sim] [--bench build/bench/ricimaf-bench] [--rtol 1e-8 --atol 1e-10]
"""

import argparse
import gc
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import ricimaf

ROOT = pathlib.Path(__file__).resolve().parents[1]


def timed(f):
    """(wall time [s], this process's CPU time [s], f())."""
    gc.collect()
    start, cpu = time.perf_counter(), time.process_time()
    out = f()
    return time.perf_counter() - start, time.process_time() - cpu, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=5, help="sweeps of each kind (median)")
    ap.add_argument("--process-runs", type=int, default=None, help="process loop runs (default: --runs)")
    ap.add_argument("--params", default=str(ROOT / "data" / "params.yaml"))
    ap.add_argument("--scenario", default=str(ROOT / "examples" / "scenarios" / "bench10.yaml"))
    ap.add_argument("--sim", default=str(ROOT / "build" / "src" / "cli" / "ricimaf-sim"))
    ap.add_argument("--bench", default=str(ROOT / "build" / "bench" / "ricimaf-bench"))
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-10)
    a = ap.parse_args()
    options = dict(integrator="rk", rtol=a.rtol, atol=a.atol)
    params = ricimaf.Params.from_file(a.params)
    scenario = ricimaf.Scenario.from_file(a.scenario)
    n = a.runs
    print(f"bench10 ({a.scenario}), rk, rtol {a.rtol:g}, atol {a.atol:g}; {n} runs; cpus {os.cpu_count()}; "
          f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")

    # --- the C++ command alone ------------------------------------------------------------------
    job = ricimaf._core.prepare("simulate", params, scenario, options)
    ricimaf._core._time_job(job, 20, True)  # warm up
    discard = statistics.median(ricimaf._core._time_job(job, 301, False))
    reuse = statistics.median(ricimaf._core._time_job(job, 301, True))
    retained, retained_cpu, discard_cpu = [], [], []
    for _ in range(a.repeat):
        wall, cpu, seconds = timed(lambda: ricimaf._core._time_job(job, n, True, True))
        retained.append(statistics.mean(seconds))
        retained_cpu.append(cpu / n)
        discard_cpu.append(timed(lambda: ricimaf._core._time_job(job, n, False))[1] / n)
    keep = statistics.median(retained)
    keep_cpu, discard_cpu = statistics.median(retained_cpu), statistics.median(discard_cpu)
    print(f"C++ commands::simulate per run, rows discarded: {discard * 1e3:.4f} ms (median of 301)")
    print(f"C++ commands::simulate per run, rows into the column buffer, freed and reused: {reuse * 1e3:.4f} ms")
    print(f"C++ commands::simulate per run, rows into the column buffer, every run's kept ({n} runs, as a sweep): "
          f"{keep * 1e3:.4f} ms (median of {a.repeat} means)")
    print(f"  CPU time a run (this process, immune to waiting for a busy core): rows discarded "
          f"{discard_cpu * 1e3:.4f} ms, every run's rows kept {keep_cpu * 1e3:.4f} ms")
    if os.path.exists(a.bench):
        out = subprocess.run([a.bench, "simulate", "--params", a.params, "--scenario", a.scenario, "--integrator", "rk",
                              "--rtol", str(a.rtol), "--atol", str(a.atol), "--repeat", "301"],
                             capture_output=True, text=True, check=True).stdout
        figures = dict(line.split(": ") for line in out.strip().splitlines())
        print(f"ricimaf-bench integration per run: {float(figures['integration_ms_median']):.4f} ms (median of 301)")

    # --- sweeps -----------------------------------------------------------------------------------
    runs = [{"params": params, "scenario": scenario}] * n
    expected = ricimaf.simulate(params, scenario, **options).values
    table = {}
    for workers, pool in [(1, "threads"), (2, "threads"), (1, "native"), (2, "native")]:
        times, cpus = [], []
        for _ in range(a.repeat):
            t, cpu, results = timed(lambda: ricimaf.sweep(runs, workers=workers, pool=pool, **options))
            assert all(r.ok for r in results) and np.array_equal(results[-1].values, expected)
            del results
            times.append(t)
            cpus.append(cpu)
        table[(workers, pool)] = statistics.median(times)
        per_run = table[(workers, pool)] / n
        cpu_run = statistics.median(cpus) / n
        print(f"sweep workers={workers} pool={pool}: {table[(workers, pool)]:.3f} s for {n} runs "
              f"(median of {a.repeat}; fastest {min(times):.3f} s), {per_run * 1e3:.4f} ms a run, "
              f"{(per_run / keep - 1) * 100:+.1f} % over the C++ command keeping every run's rows, "
              f"{(per_run / discard - 1) * 100:+.1f} % over the C++ command discarding them; CPU "
              f"{cpu_run * 1e3:.4f} ms a run, {(cpu_run / keep_cpu - 1) * 100:+.1f} % over the C++ command's CPU "
              f"keeping the rows, {(cpu_run / discard_cpu - 1) * 100:+.1f} % discarding them")
    for pool in ("threads", "native"):
        print(f"speed-up workers 2 / 1 ({pool}): {table[(1, pool)] / table[(2, pool)]:.2f}x")

    print(f"load average now {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    # --- the process loop -------------------------------------------------------------------------
    if os.path.exists(a.sim):
        m = a.process_runs or n
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "run.csv")
            cmd = [a.sim, "simulate", "--params", a.params, "--scenario", a.scenario, "--integrator", "rk", "--rtol",
                   str(a.rtol), "--atol", str(a.atol), "--output", out, "--quiet"]

            def loop(read):
                for _ in range(m):
                    subprocess.run(cmd, check=True)
                    if read:
                        np.loadtxt(out, delimiter=",", skiprows=1)

            t_files = timed(lambda: loop(False))[0]
            t_read = timed(lambda: loop(True))[0]
        best = min(table.values()) / n
        for label, t in (("CSV to a file", t_files), ("CSV to a file, read back with numpy.loadtxt", t_read)):
            print(f"process loop, {label}: {t:.3f} s for {m} runs, {t / m * 1e3:.3f} ms a run; "
                  f"sweep workers=1 threads is {t / m / (table[(1, 'threads')] / n):.1f}x faster, the fastest sweep "
                  f"{t / m / best:.1f}x")


if __name__ == "__main__":
    main()
