#!/usr/bin/env python3
"""A gain sweep of Kanayama's tracking controller on any tracking file: which gains follow the
reference best, and (stepper drive) where do the steppers stop following?

Kanayama's loop (docs/model.md section 14) on the tracking file given (default
examples/tracking/circle_kanayama_stepper.yaml; any file whose controller.outer is kanayama: a
circle, a lemniscate or a samples reference, a stepper or a torque drive), for a grid of the
longitudinal gain k_x and the lateral gain k_y (k_theta = 2 sqrt(k_y): the heading loop's two
poles at v_d sqrt(k_y), critically damped), each run with the rk integrator through
ricimaf.sweep. Prints the table of the RMS position error over the late window (the second half
of each run: summary.tracking.window_rms_position_error, where the start transient has died out)
and the lost steps; saves the map.

What it shows on the default circle: the converged error falls as k_y rises and is smallest for
k_x up to about 3; past the stepper loop's stability bound k_x < b_m N^2 / J_eff (3.64 1/s for
data/params.yaml, docs/tracking.md "Two findings") the load angles keep ringing and the error
grows tenfold, and from k_x = 5-6 the motors slip and the robot is lost, whatever k_y.

    PYTHONPATH=build/python:python /usr/bin/python3 examples/python/gain_sweep.py [TRACKING.yaml]
        [--workers 2] [--duration 20] [--kx 1,2,3] [--ky 4,16] [--output gain_sweep.png]

The map goes to --output, by default gain_sweep.png in the working directory.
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


def numbers(text):
    """A comma-separated list of numbers ("1,2.5,4")."""
    return [float(v) for v in text.split(",") if v.strip()]


def runs_of(params, base, duration, kxs, kys):
    """One run per (k_x, k_y): the tracking file with its gains and (if given) its duration changed."""
    runs = []
    for ky in kys:
        for kx in kxs:
            d = base.to_dict()
            if duration is not None:
                d["duration"] = duration
            d["controller"]["gains"] = {"kx": kx, "ky": ky, "ktheta": 2.0 * math.sqrt(ky)}
            runs.append({"params": params, "tracking": ricimaf.Tracking.from_dict(d, base_dir=base.base_dir)})
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("tracking", nargs="?", default=str(TRACKING), help="a tracking file whose outer loop is kanayama")
    ap.add_argument("--params", default=str(ROOT / "data" / "params.yaml"))
    ap.add_argument("--duration", type=float, default=None, help="[s] each run (default: the tracking file's)")
    ap.add_argument("--kx", type=numbers, default=KX, help="k_x values [1/s], comma-separated")
    ap.add_argument("--ky", type=numbers, default=KY, help="k_y values [1/m^2], comma-separated")
    ap.add_argument("--workers", type=int, default=None, help="threads (default: the cores)")
    ap.add_argument("--output", default="gain_sweep.png", help="the map (default: gain_sweep.png here)")
    args = ap.parse_args()

    params = ricimaf.Params.from_file(args.params)
    base = ricimaf.Tracking.from_file(args.tracking)
    if base.outer != "kanayama":
        ap.error(f"{args.tracking}: controller.outer is {base.outer}; this sweep varies Kanayama's gains")
    kxs, kys = args.kx, args.ky
    results = ricimaf.sweep(runs_of(params, base, args.duration, kxs, kys), workers=args.workers, integrator="rk")

    rms = np.full((len(kys), len(kxs)), np.nan)  # over the late window [m]
    lost = np.zeros((len(kys), len(kxs)), dtype=int)  # |right| + |left| full steps at the end
    window = None
    for k, r in enumerate(results):
        i, j = divmod(k, len(kxs))
        if not r.ok:
            print(f"k_x {kxs[j]}, k_y {kys[i]}: {r.error}")
            continue
        rms[i, j] = r.summary.tracking.window_rms_position_error
        window = r.summary.tracking.window_from
        lost[i, j] = sum(abs(s) for s in r.summary.lost_steps) if r.summary.lost_steps else 0

    print(f"{pathlib.Path(args.tracking).name} ({base.reference}, {base.drive} drive): RMS position error from "
          f"t = {window:g} s [mm] (* : steps lost); rows k_y [1/m^2], columns k_x [1/s]")
    print("k_y \\ k_x " + "".join(f"{kx:>9g}" for kx in kxs))
    for i, ky in enumerate(kys):
        cells = "".join(f"{1e3 * rms[i, j]:>8.3f}{'*' if lost[i, j] else ' '}" for j in range(len(kxs)))
        print(f"{ky:>9g} " + cells)
    stable = (lost == 0) & np.isfinite(rms)
    if stable.any():
        i, j = np.unravel_index(np.nanargmin(np.where(stable, rms, np.nan)), rms.shape)
        print(f"best without lost steps: k_x {kxs[j]}, k_y {kys[i]}, k_theta {2 * math.sqrt(kys[i]):.3g}: "
              f"{1e3 * rms[i, j]:.3f} mm")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    img = ax.imshow(rms * 1e3, origin="lower", aspect="auto", cmap="viridis", norm=LogNorm(),
                    extent=(-0.5, len(kxs) - 0.5, -0.5, len(kys) - 0.5))
    for i in range(len(kys)):
        for j in range(len(kxs)):
            if lost[i, j]:
                ax.text(j, i, "x", ha="center", va="center", color="red", fontsize=12, fontweight="bold")
    ax.set_xticks(range(len(kxs)), [f"{k:g}" for k in kxs])
    ax.set_yticks(range(len(kys)), [f"{k:g}" for k in kys])
    ax.set_xlabel("k_x [1/s]")
    ax.set_ylabel("k_y [1/m^2]  (k_theta = 2 sqrt(k_y))")
    ax.set_title(f"Kanayama, {pathlib.Path(args.tracking).name} ({base.reference}, {base.drive} drive):\n"
                 f"RMS position error from t = {window:g} s; x = steps lost")
    fig.colorbar(img, ax=ax, label="[mm]")
    fig.tight_layout()
    pathlib.Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.output, dpi=110)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
