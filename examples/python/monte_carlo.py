#!/usr/bin/env python3
"""Monte Carlo over the estimated parameters of data/params.yaml: where does a brisk turn end,
how much grip does it need, and how likely does a wheel slip?

Every parameter the file marks as an estimate is drawn around its value (the spreads below), the
floor's mu uniformly between 0.5 and 0.9; each draw runs the same scenario (a hard start, a
turn, a brake) with the rk integrator through ricimaf.sweep. Prints the distribution of the final
pose, of the largest grip any contact needs and the probability of slip, with the sensitivity of
the largest grip to each parameter; saves the histograms (--output, default monte_carlo.png in the
working directory).

    PYTHONPATH=build/python:python /usr/bin/python3 examples/python/monte_carlo.py [--runs 2000]
        [--workers 2 | --scheduler tcp://host:8786] [--output monte_carlo.png]
"""

import argparse
import pathlib

import numpy as np

import ricimaf

ROOT = pathlib.Path(__file__).resolve().parents[2]

# A hard start (0.05 N m on each wheel), a left turn, a brake: 3 s, rows every 0.01 s.
SCENARIO = {
    "duration": 3.0,
    "output_step": 0.01,
    "initial": {"sigma": 0.2},
    "torque": [[0.0, 0.0, 0.0], [0.2, 0.05, 0.05], [1.0, 0.05, 0.05], [1.2, 0.05, -0.02], [2.0, 0.05, -0.02],
               [2.2, -0.03, -0.03], [3.0, -0.03, -0.03]],
}

# (key, how it is drawn): "rel" a normal spread relative to the estimate, "abs" an absolute one
# [SI units], "uniform" between two values. The paper's wheel radius and track width stay fixed.
SPREADS = [
    ("geometry.com_offset", "abs", 0.005),
    ("geometry.caster_pivot_offset", "abs", 0.01),
    ("geometry.caster_trail", "rel", 0.15),
    ("geometry.com_height", "rel", 0.2),
    ("inertia.chassis_mass", "rel", 0.1),
    ("inertia.chassis_yaw_inertia", "rel", 0.2),
    ("inertia.wheel_mass", "rel", 0.1),
    ("inertia.caster_wheel_mass", "rel", 0.2),
    ("motor.rotor_inertia", "rel", 0.2),
    ("friction.ground_mu", "uniform", (0.5, 0.9)),
]


def draw(base, rng, n):
    """n parameter sets and the drawn values {key: array}."""
    drawn = {}
    for key, kind, spread in SPREADS:
        if kind == "uniform":
            v = rng.uniform(*spread, size=n)
        elif kind == "abs":
            v = base[key] + rng.normal(scale=spread, size=n)
        else:  # relative, kept positive
            v = base[key] * np.exp(rng.normal(scale=spread, size=n))
        drawn[key] = v
    sets = [base.replace({key: float(values[i]) for key, values in drawn.items()}) for i in range(n)]
    return sets, drawn


def largest_grip(result):
    """The largest finite grip over the rows and the three contacts [1] (inf: a contact lifted)."""
    g = result.values[:, [result.columns.index(c) for c in ("grip_r", "grip_l", "grip_caster")]]
    return float(np.max(g))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2000)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--scheduler", help="a Dask scheduler address: run the sweep on that cluster")
    ap.add_argument("--seed", type=int, default=14)
    ap.add_argument("--output", default="monte_carlo.png", help="the figure (default: monte_carlo.png here)")
    a = ap.parse_args()

    base = ricimaf.Params.from_file(ROOT / "data" / "params.yaml")
    scenario = ricimaf.Scenario.from_dict(SCENARIO)
    rng = np.random.default_rng(a.seed)
    sets, drawn = draw(base, rng, a.runs)
    runs = [{"params": p, "scenario": scenario} for p in sets]
    client = None
    if a.scheduler:
        import distributed

        client = distributed.Client(a.scheduler)
    results = ricimaf.sweep(runs, workers=a.workers, client=client, integrator="rk", rtol=1e-7, atol=1e-9)
    failed = [r for r in results if not r.ok]
    if failed:
        print(f"{len(failed)} runs failed, e.g. {failed[0].error}")
    ok = np.array([r.ok for r in results])
    x = np.array([r["x"][-1] if r.ok else np.nan for r in results])
    y = np.array([r["y"][-1] if r.ok else np.nan for r in results])
    psi = np.array([r["psi"][-1] if r.ok else np.nan for r in results])
    grip = np.array([largest_grip(r) if r.ok else np.nan for r in results])
    slipped = np.array([r.ok and r.summary.floor_slip for r in results])
    lifted = np.array([r.ok and r.summary.lifted for r in results])
    mu = drawn["friction.ground_mu"]
    n = int(ok.sum())
    p_slip = slipped[ok].mean()
    nominal = ricimaf.simulate(base, scenario, integrator="rk", rtol=1e-7, atol=1e-9)

    print(f"{n} runs of {a.runs} completed")
    print(f"nominal parameters: final pose ({nominal['x'][-1]:.4f} m, {nominal['y'][-1]:.4f} m, "
          f"{nominal['psi'][-1]:.4f} rad), largest grip {largest_grip(nominal):.4f}")
    print(f"final x: mean {np.nanmean(x):.4f} m, std {np.nanstd(x):.4f} m; y: mean {np.nanmean(y):.4f} m, "
          f"std {np.nanstd(y):.4f} m; psi: mean {np.nanmean(psi):.4f} rad, std {np.nanstd(psi):.4f} rad")
    finite = np.isfinite(grip)
    q = np.quantile(grip[finite], [0.05, 0.5, 0.95])
    print(f"largest grip: 5 % {q[0]:.4f}, median {q[1]:.4f}, 95 % {q[2]:.4f}; a contact lifted in {lifted.sum()} runs")
    print(f"probability of slip (grip > mu on some row): {p_slip:.4f} +- {np.sqrt(p_slip * (1 - p_slip) / n):.4f}")
    print("sensitivity of the largest grip (rank correlation with each drawn parameter):")
    rank = lambda v: np.argsort(np.argsort(v))
    sens = {}
    for key, _, _ in SPREADS:
        if key == "friction.ground_mu":
            continue
        sens[key] = np.corrcoef(rank(drawn[key][finite]), rank(grip[finite]))[0, 1]
        print(f"  {key:32s} {sens[key]:+.3f}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(2, 2, figsize=(11, 8.5))
    a0, a1, a2, a3 = ax.ravel()
    a0.scatter(x[~slipped], y[~slipped], s=4, alpha=0.5, label="no slip")
    a0.scatter(x[slipped], y[slipped], s=4, alpha=0.5, color="C3", label="slips")
    a0.plot(nominal["x"], nominal["y"], color="k", lw=1, label="nominal path")
    a0.set_xlabel("x [m]")
    a0.set_ylabel("y [m]")
    a0.set_aspect("equal", adjustable="datalim")
    a0.set_title("final position")
    a0.legend(loc="best", fontsize=8)
    a1.hist(psi[ok], bins=50, color="C0")
    a1.axvline(nominal["psi"][-1], color="k", lw=1)
    a1.set_xlabel("final heading psi [rad]")
    a1.set_ylabel("runs")
    a1.set_title("final heading")
    a2.hist(grip[finite], bins=60, color="C1", alpha=0.8, label="largest grip needed")
    a2.axvspan(0.5, 0.9, color="C2", alpha=0.15, label="mu drawn in [0.5, 0.9]")
    a2.set_xlabel("largest grip over the run [1]")
    a2.set_ylabel("runs")
    a2.set_title(f"grip: P(slip) = {p_slip:.3f}")
    a2.legend(loc="best", fontsize=8)
    keys = list(sens)
    a3.barh([k.split(".")[1] for k in keys], [sens[k] for k in keys], color="C4")
    a3.axvline(0, color="k", lw=0.5)
    a3.set_xlabel("rank correlation with the largest grip")
    a3.set_title("sensitivity")
    fig.suptitle(f"Monte Carlo, {n} runs: the estimated parameters of data/params.yaml drawn around their values")
    fig.tight_layout()
    out = pathlib.Path(a.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
