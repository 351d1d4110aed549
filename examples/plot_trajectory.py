#!/usr/bin/env python3
"""Plot a ricimaf-sim trajectory CSV (simulate or inverse) into a PNG.

    python3 examples/plot_trajectory.py trajectory.csv [out.png] [--mu 0.8] [--title TEXT]   (default: beside the CSV)

Panels: the path of O with heading arrows and caster marks; the wheel rates; the torques; the
floor's contact forces; the grip each contact needs against mu. Needs python3-matplotlib.
"""
import argparse
import pathlib
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from csv_columns import read_columns  # noqa: E402



def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("png", nargs="?", help="the PNG (default: beside the CSV file, with .png)")
    ap.add_argument("--mu", type=float, default=0.8, help="friction coefficient to draw on the grip panel")
    ap.add_argument("--title", default=None)
    ap.add_argument("--caster-offset", type=float, default=0.10, help="swivel axis ahead of O [m] (marks only)")
    a = ap.parse_args()
    a.png = a.png or str(pathlib.Path(a.csv).with_suffix(".png"))
    c = read_columns(a.csv)
    t = c["t"]
    fig = plt.figure(figsize=(12, 9), constrained_layout=True)
    gs = fig.add_gridspec(3, 2)
    ax = fig.add_subplot(gs[:, 0])
    ax.plot(c["x"], c["y"], "k-", lw=1, label="path of O")
    n = len(t)
    every = max(1, n // 25)
    for i in range(0, n, every):
        x, y, psi, sg = c["x"][i], c["y"][i], c["psi"][i], c["sigma"][i]
        ax.annotate("", xy=(x + 0.08 * math.cos(psi), y + 0.08 * math.sin(psi)), xytext=(x, y),
                    arrowprops=dict(arrowstyle="->", color="tab:blue", lw=1))
        px, py = x + a.caster_offset * math.cos(psi), y + a.caster_offset * math.sin(psi)
        h = psi + sg  # caster rolling direction in the world
        ax.plot([px, px - 0.03 * math.cos(h)], [py, py - 0.03 * math.sin(h)], color="tab:red", lw=2)
    ax.plot([], [], color="tab:blue", label="heading")
    ax.plot([], [], color="tab:red", lw=2, label="caster (pivot to wheel)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best", fontsize=8)
    ax.set_title(a.title or a.csv)

    ax1 = fig.add_subplot(gs[0, 1])
    ax1.plot(t, c["dtheta_r"], label="right")
    ax1.plot(t, c["dtheta_l"], label="left")
    ax1.set_ylabel("wheel rate [rad/s]")
    ax1.legend(fontsize=8)
    ax2 = fig.add_subplot(gs[1, 1], sharex=ax1)
    ax2.plot(t, c["tau_r"], label="tau_r")
    ax2.plot(t, c["tau_l"], label="tau_l")
    ax2.set_ylabel("torque [N m]")
    ax2b = ax2.twinx()
    for k, name in [("lambda_lat", "lateral"), ("lambda_r", "traction r"), ("lambda_l", "traction l"),
                    ("lambda_caster_roll", "caster roll"), ("lambda_caster_lat", "caster lat")]:
        ax2b.plot(t, c[k], lw=0.8, ls="--", label=name)
    ax2b.set_ylabel("contact force [N] (dashed)")
    ax2.legend(loc="upper left", fontsize=7)
    ax2b.legend(loc="upper right", fontsize=7)
    ax3 = fig.add_subplot(gs[2, 1], sharex=ax1)
    if "grip_r" in c:
        for k in ("grip_r", "grip_l", "grip_caster"):
            vals = [v if math.isfinite(v) else float("nan") for v in c[k]]
            ax3.plot(t, vals, label=k)
        ax3.axhline(a.mu, color="k", ls=":", label=f"mu = {a.mu}")
        ax3.set_yscale("symlog", linthresh=0.1)
        ax3.legend(fontsize=8)
    ax3.set_ylabel("grip needed [-]")
    ax3.set_xlabel("t [s]")
    fig.savefig(a.png, dpi=90)


if __name__ == "__main__":
    main()
