#!/usr/bin/env python3
"""The planner against TOPP-RA on the kinematic-only problem (issue #25; docs/planning.md,
docs/performance.md): one lap of examples/plan/lemniscate.path.yaml with the wheel-rate and
acceleration limits alone, timed side by side in one run, at the same number of grid points.

TOPP-RA (PyPI ``toppra``, Pham and Pham 2018) gets the path as the two wheel angles theta_r(s),
theta_l(s), built here independently of ricimaf: the lemniscate sampled densely, its arc length by
the trapezoid rule on a fine grid, its curvature from the closed-form derivatives, theta_i(s) the
integral of (1 +- kappa l / 2) / r; a cubic spline through them. The wheel-rate limit is TOPP-RA's
joint velocity constraint, the acceleration limit its joint acceleration constraint.

    python3 -m venv --system-site-packages /tmp/v && /tmp/v/bin/pip install toppra
    PYTHONPATH=build/python:python /tmp/v/bin/python scripts/bench_plan_toppra.py

Prints the two times of the lap, their difference, and the planning times (best of 5)."""

import os
import sys
import time

import numpy as np

import ricimaf

try:
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint
except ImportError:  # an optional benchmark
    print("bench_plan_toppra: toppra is not installed (pip install toppra); skipped")
    sys.exit(0)

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
PARAMS = os.path.join(SRC, "data", "params.yaml")
PATH = os.path.join(SRC, "examples", "plan", "lemniscate.path.yaml")


def wheel_path(a, r, l, n=200001):
    """theta_r(s), theta_l(s) of one lap of the lemniscate of Gerono of size a, driven forward."""
    tau = np.linspace(0, 2 * np.pi, n)
    dx, dy = a * np.cos(tau), a * np.cos(2 * tau)
    ddx, ddy = -a * np.sin(tau), -2 * a * np.sin(2 * tau)
    speed = np.hypot(dx, dy)
    kappa = (dx * ddy - dy * ddx) / speed**3
    s = np.concatenate([[0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(tau))])
    cr, cl = (1 + kappa * l / 2) / r, (1 - kappa * l / 2) / r
    th_r = np.concatenate([[0], np.cumsum(0.5 * (cr[1:] + cr[:-1]) * np.diff(s))])
    th_l = np.concatenate([[0], np.cumsum(0.5 * (cl[1:] + cl[:-1]) * np.diff(s))])
    return s, np.stack([th_r, th_l], axis=1)


def best_of(f, n=5):
    best, out = float("inf"), None
    for _ in range(n):
        t0 = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main():
    p = ricimaf.Params.from_file(PARAMS)
    r, l = p["geometry.wheel_radius"], p["geometry.track_width"]
    t_ours, ours = best_of(lambda: ricimaf.plan(PARAMS, PATH, constraints="kinematic"))
    n = len(ours.points["s"])
    s, th = wheel_path(1.0, r, l)
    keep = np.linspace(0, len(s) - 1, 20001).astype(int)  # a spline through 20 000 points
    path = ta.SplineInterpolator(s[keep], th[keep])
    vlim = np.array([[-25.0, 25.0], [-25.0, 25.0]])
    alim = np.array([[-100.0, 100.0], [-100.0, 100.0]])
    cons = [constraint.JointVelocityConstraint(vlim), constraint.JointAccelerationConstraint(alim)]
    grid = np.linspace(0, s[-1], n)

    def toppra_lap():
        inst = algo.TOPPRA(cons, path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
        return inst.compute_parameterization(0, 0)

    t_toppra, (sdd, sd, v) = best_of(toppra_lap)
    # the time of TOPP-RA's profile on its grid: sum of 2 ds / (sdot_k + sdot_k+1)
    sdot = np.asarray(sd)
    T_toppra = float(np.sum(2 * np.diff(grid) / (sdot[1:] + sdot[:-1])))
    print(f"lemniscate lap, kinematic limits, {n} grid points:")
    print(f"  ricimaf plan: {ours.duration:.5f} s lap, planned in {t_ours * 1e3:.2f} ms (best of 5, with "
          f"the path file, the result's arrays and the motion text)")
    print(f"  TOPP-RA     : {T_toppra:.5f} s lap, planned in {t_toppra * 1e3:.2f} ms (best of 5, "
          f"compute_parameterization alone)")
    print(f"  difference  : {100 * (ours.duration - T_toppra) / T_toppra:+.3f} % in the lap time, "
          f"planning time ratio {t_ours / t_toppra:.2f}")


if __name__ == "__main__":
    main()
