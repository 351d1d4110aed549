#!/usr/bin/env python3
"""A gain sweep of the tracking controller on the stepper drive: which Kanayama gains follow the
circle best, and where do the steppers stop following?

Kanayama's loop (MODEL.md section 14) on examples/tracking/circle_kanayama_stepper.yaml, for a
grid of the longitudinal gain k_x and the lateral gain k_y (k_theta = 2 sqrt(k_y): the heading
loop's two poles at v_d sqrt(k_y), critically damped), each run 20 s with the rk integrator
through ricimaf.sweep. Prints the table of the RMS position error over the second half and the
lost steps; saves the map (docs/img/gain_sweep.png).

What it shows: the converged error falls as k_y rises and is smallest for k_x up to about 3;
past the stepper loop's stability bound k_x < b_m N^2 / J_eff (3.64 1/s for data/params.yaml,
docs/tracking.md "Two findings") the load angles keep ringing and the error grows tenfold, and
from k_x = 5-6 the motors slip and the robot is lost, whatever k_y.

    PYTHONPATH=build/python:python /usr/bin/python3 examples/python/gain_sweep.py [--workers 2]
        [--duration 20] [--output docs/img/gain_sweep.png]
"""

import argparse
import math
import pathlib

import numpy as np

import ricimaf

ROOT = pathlib.Path(__file__).resolve().parents[2]
TRACKING = ROOT / "examples" / "tracking" / "circle_kanayama_stepper.yaml"
KX = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0]  # [1/s]
KY = [1.0, 4.0, 9.0, 16.0, 25.0, 36.0]  # [1/m^2]


def runs_of(params, base, duration):
    """One run per (k_x, k_y): the tracking file with its gains and duration changed."""
    runs = []
    for ky in KY:
        for kx in KX:
            d = base.to_dict()
            d["duration"] = duration
            d["controller"]["gains"] = {"kx": kx, "ky": ky, "ktheta": 2.0 * math.sqrt(ky)}
            runs.append({"params": params, "tracking": ricimaf.Tracking.from_dict(d, base_dir=base.base_dir)})
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--params", default=str(ROOT / "data" / "params.yaml"))
    ap.add_argument("--duration", type=float, default=20.0, help="[s] each run")
    ap.add_argument("--workers", type=int, default=None, help="threads (default: the cores)")
    ap.add_argument("--output", default=str(ROOT / "docs" / "img" / "gain_sweep.png"))
    args = ap.parse_args()

    params = ricimaf.Params.from_file(args.params)
    base = ricimaf.Tracking.from_file(TRACKING)
    results = ricimaf.sweep(runs_of(params, base, args.duration), workers=args.workers, integrator="rk")

    rms = np.full((len(KY), len(KX)), np.nan)  # second half [m]
    lost = np.zeros((len(KY), len(KX)), dtype=int)  # |right| + |left| full steps at the end
    for k, r in enumerate(results):
        i, j = divmod(k, len(KX))
        if not r.ok:
            print(f"k_x {KX[j]}, k_y {KY[i]}: {r.error}")
            continue
        half = r["t"] >= 0.5 * args.duration
        e = np.hypot(r["x_ref"] - r["x"], r["y_ref"] - r["y"])[half]
        rms[i, j] = math.sqrt(np.mean(e**2))
        lost[i, j] = sum(abs(s) for s in r.summary.lost_steps)

    print("RMS position error over the second half [mm] (* : steps lost); rows k_y [1/m^2], columns k_x [1/s]")
    print("k_y \\ k_x " + "".join(f"{kx:>9g}" for kx in KX))
    for i, ky in enumerate(KY):
        cells = "".join(f"{1e3 * rms[i, j]:>8.3f}{'*' if lost[i, j] else ' '}" for j in range(len(KX)))
        print(f"{ky:>9g} " + cells)
    stable = lost == 0
    if stable.any():
        i, j = np.unravel_index(np.nanargmin(np.where(stable, rms, np.nan)), rms.shape)
        print(f"best without lost steps: k_x {KX[j]}, k_y {KY[i]}, k_theta {2 * math.sqrt(KY[i]):.3g}: "
              f"{1e3 * rms[i, j]:.3f} mm")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    img = ax.imshow(rms * 1e3, origin="lower", aspect="auto", cmap="viridis", norm=LogNorm(),
                    extent=(-0.5, len(KX) - 0.5, -0.5, len(KY) - 0.5))
    for i in range(len(KY)):
        for j in range(len(KX)):
            if lost[i, j]:
                ax.text(j, i, "x", ha="center", va="center", color="red", fontsize=12, fontweight="bold")
    ax.set_xticks(range(len(KX)), [f"{k:g}" for k in KX])
    ax.set_yticks(range(len(KY)), [f"{k:g}" for k in KY])
    ax.set_xlabel("k_x [1/s]")
    ax.set_ylabel("k_y [1/m^2]  (k_theta = 2 sqrt(k_y))")
    ax.set_title("Kanayama on the stepper drive, circle R 1 m at 0.3 m/s:\n"
                 "RMS position error over the second half; x = steps lost")
    fig.colorbar(img, ax=ax, label="[mm]")
    fig.tight_layout()
    pathlib.Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
