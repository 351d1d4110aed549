#!/usr/bin/env python3
"""Plot a `ricimaf-sim drive` CSV (the stepper drive, docs/model.md section 13) into a PNG.

    python3 examples/plot_drive.py drive.csv [out.png] [--title TEXT]   (default: drive.png beside the CSV)

Panels: the path of O; the commanded and the actual wheel rates; the load angles against the
pull-out angle +-pi/2 and the pole-slip angle +-pi, with each pole slip marked; the wheel torques
against the torque limit N T_0 of the motors; the lost steps. Needs python3-matplotlib.
"""
import argparse
import pathlib
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from csv_columns import read_columns  # noqa: E402



def first_slip(t, delta):
    """Time of the first row where |delta| passes pi, or None."""
    for ti, d in zip(t, delta):
        if abs(d) > math.pi:
            return ti
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("png", nargs="?", help="the PNG (default: beside the CSV file, with .png)")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    a.png = a.png or str(pathlib.Path(a.csv).with_suffix(".png"))
    c = read_columns(a.csv)
    for k in ("theta_cmd_r", "load_angle_r", "torque_limit_r", "lost_steps_r"):
        if k not in c:
            raise SystemExit(f"{a.csv}: no column {k}: not a `ricimaf-sim drive` CSV")
    t = c["t"]
    fig = plt.figure(figsize=(12, 9), constrained_layout=True)
    gs = fig.add_gridspec(4, 2)
    ax = fig.add_subplot(gs[:, 0])
    ax.plot(c["x"], c["y"], "k-", lw=1)
    ax.plot(c["x"][0], c["y"][0], "go", label="start")
    ax.plot(c["x"][-1], c["y"][-1], "rs", label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=8)
    ax.set_title(a.title or a.csv)

    # commanded wheel rates: the slope of theta_cmd between rows
    def rate(theta):
        return [(theta[i + 1] - theta[i]) / (t[i + 1] - t[i]) for i in range(len(t) - 1)]

    tm = [(t[i] + t[i + 1]) / 2 for i in range(len(t) - 1)]
    ax1 = fig.add_subplot(gs[0, 1])
    ax1.plot(t, c["dtheta_r"], color="tab:blue", lw=1, label="right")
    ax1.plot(t, c["dtheta_l"], color="tab:orange", lw=1, label="left")
    ax1.plot(tm, rate(c["theta_cmd_r"]), color="tab:blue", ls=":", lw=1, label="right, commanded")
    ax1.plot(tm, rate(c["theta_cmd_l"]), color="tab:orange", ls=":", lw=1, label="left, commanded")
    ax1.set_ylabel("wheel rate [rad/s]")
    ax1.legend(fontsize=7, ncol=2)

    ax2 = fig.add_subplot(gs[1, 1], sharex=ax1)
    ax2.plot(t, c["load_angle_r"], color="tab:blue", label="delta right")
    ax2.plot(t, c["load_angle_l"], color="tab:orange", label="delta left")
    for y, style, lab in ((math.pi / 2, "--", "+-pi/2 (pull-out)"), (math.pi, ":", "+-pi (pole slip)")):
        ax2.axhline(y, color="k", ls=style, lw=0.8, label=lab)
        ax2.axhline(-y, color="k", ls=style, lw=0.8)
    for side, color in (("r", "tab:blue"), ("l", "tab:orange")):
        ts = first_slip(t, c["load_angle_" + side])
        if ts is not None:
            ax2.axvline(ts, color=color, lw=1.5, alpha=0.6)
            ax2.annotate(f"slip ({side})", (ts, math.pi), color=color, fontsize=8)
    top = max(max(abs(v) for v in c["load_angle_r"]), max(abs(v) for v in c["load_angle_l"]))
    ax2.set_ylim(-min(top, 4 * math.pi) * 1.1 - 0.2, min(top, 4 * math.pi) * 1.1 + 0.2)
    ax2.set_ylabel("load angle [el. rad]")
    ax2.legend(fontsize=7, ncol=2)

    ax3 = fig.add_subplot(gs[2, 1], sharex=ax1)
    ax3.plot(t, c["tau_r"], color="tab:blue", lw=0.8, label="tau_r")
    ax3.plot(t, c["tau_l"], color="tab:orange", lw=0.8, label="tau_l")
    ax3.plot(t, c["torque_limit_r"], color="k", ls="--", lw=1, label="torque limit N T_0")
    ax3.plot(t, [-v for v in c["torque_limit_r"]], color="k", ls="--", lw=1)
    ax3.set_ylabel("wheel torque [N m]")
    ax3.legend(fontsize=7)

    ax4 = fig.add_subplot(gs[3, 1], sharex=ax1)
    ax4.step(t, c["lost_steps_r"], where="post", color="tab:blue", label="right")
    ax4.step(t, c["lost_steps_l"], where="post", color="tab:orange", label="left")
    ax4.set_ylabel("lost full steps")
    ax4.set_xlabel("t [s]")
    ax4.legend(fontsize=7)
    fig.savefig(a.png, dpi=90)


if __name__ == "__main__":
    main()
