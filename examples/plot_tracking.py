#!/usr/bin/env python3
"""Plot a `ricimaf-sim track` CSV into a PNG: the path against the reference, the errors over time,
and the commands against the limits.

    /usr/bin/python3 examples/plot_tracking.py run.csv [out.png] [--max-rate 25] [--max-accel 100] [--title TEXT]

Panels: the path of O, the reference and the controller's own estimate (x_est, y_est); the
position error |p_d - p| (log scale) and the tracking errors e_x, e_y, e_psi; the commanded wheel
rates (dtheta_cmd_*) against the wheel rates and +-max_wheel_rate, with the rows where a limit was
active shaded; the commands' change between rows against +-max_wheel_accel; the stepper load
angles (a stepper drive) or the wheel torques (a torque drive). Needs Debian's python3-matplotlib.
"""
import argparse
import pathlib
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from csv_columns import read_columns  # noqa: E402



def shade_limits(ax, t, active):
    """Shades the spans of rows with limit_active = 1."""
    start = None
    for i, a in enumerate(active):
        if a > 0.5 and start is None:
            start = t[i]
        if (a < 0.5 or i == len(active) - 1) and start is not None:
            ax.axvspan(start, t[i], color="tab:orange", alpha=0.15, lw=0)
            start = None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("png", nargs="?", help="the PNG (default: beside the CSV file, with .png)")
    ap.add_argument("--max-rate", type=float, default=None, help="controller.max_wheel_rate [rad/s], drawn")
    ap.add_argument("--max-accel", type=float, default=None, help="controller.max_wheel_accel [rad/s^2], drawn")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    a.png = a.png or str(pathlib.Path(a.csv).with_suffix(".png"))
    c = read_columns(a.csv)
    t = c["t"]
    stepper = "load_angle_r" in c
    fig = plt.figure(figsize=(13, 11), constrained_layout=True)
    gs = fig.add_gridspec(5, 2)

    ax = fig.add_subplot(gs[:, 0])
    ax.plot(c["x_ref"], c["y_ref"], color="0.6", lw=3, label="reference p_d")
    ax.plot(c["x"], c["y"], "k-", lw=1, label="robot O")
    ax.plot(c["x_est"], c["y_est"], "--", color="tab:blue", lw=0.8, label="controller's estimate")
    ax.plot(c["x"][0], c["y"][0], "ko", ms=5)
    ax.plot(c["x_ref"][0], c["y_ref"][0], "o", color="0.6", ms=5)
    n = len(t)
    for i in range(0, n, max(1, n // 30)):
        x, y, psi = c["x"][i], c["y"][i], c["psi"][i]
        ax.annotate("", xy=(x + 0.06 * math.cos(psi), y + 0.06 * math.sin(psi)), xytext=(x, y),
                    arrowprops=dict(arrowstyle="->", color="k", lw=0.8))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="best", fontsize=8)
    ax.set_title(a.title or a.csv)

    ax1 = fig.add_subplot(gs[0, 1])
    err = [max(1e-9, math.hypot(xr - x, yr - y)) for xr, yr, x, y in zip(c["x_ref"], c["y_ref"], c["x"], c["y"])]
    ax1.semilogy(t, err, "k", lw=1, label="|p_d - p|")
    ax1.semilogy(t, [max(1e-9, abs(e)) for e in c["e_psi"]], color="tab:red", lw=0.8, label="|e_psi| [rad]")
    ax1.set_ylabel("error [m]")
    ax1.legend(loc="upper right", fontsize=8)
    ax1.grid(True, which="both", alpha=0.3)

    ax2 = fig.add_subplot(gs[1, 1], sharex=ax1)
    ax2.plot(t, c["e_x"], label="e_x [m]")
    ax2.plot(t, c["e_y"], label="e_y [m]")
    ax2.plot(t, c["e_psi"], label="e_psi [rad]")
    ax2.set_ylabel("tracking errors")
    ax2.legend(loc="upper right", fontsize=8)
    ax2.grid(True, alpha=0.3)

    ax3 = fig.add_subplot(gs[2, 1], sharex=ax1)
    shade_limits(ax3, t, c["limit_active"])
    ax3.plot(t, c["dtheta_cmd_r"], color="tab:blue", lw=1, label="command, right")
    ax3.plot(t, c["dtheta_cmd_l"], color="tab:green", lw=1, label="command, left")
    ax3.plot(t, c["dtheta_r"], ":", color="tab:blue", lw=1, label="wheel rate, right")
    ax3.plot(t, c["dtheta_l"], ":", color="tab:green", lw=1, label="wheel rate, left")
    if a.max_rate:
        for s in (1, -1):
            ax3.axhline(s * a.max_rate, color="tab:orange", ls="--", lw=1)
    ax3.set_ylabel("wheel rate [rad/s]")
    ax3.legend(loc="upper right", fontsize=7, ncol=2)
    ax3.grid(True, alpha=0.3)

    ax4 = fig.add_subplot(gs[3, 1], sharex=ax1)
    shade_limits(ax4, t, c["limit_active"])
    for k, color in (("dtheta_cmd_r", "tab:blue"), ("dtheta_cmd_l", "tab:green")):
        rate = [(c[k][i + 1] - c[k][i]) / (t[i + 1] - t[i]) for i in range(n - 1)]
        ax4.plot(t[1:], rate, color=color, lw=0.8, label="change of the command, " + ("right" if k.endswith("r") else "left"))
    if a.max_accel:
        for s in (1, -1):
            ax4.axhline(s * a.max_accel, color="tab:orange", ls="--", lw=1)
    ax4.set_ylabel("command change\n[rad/s^2]")
    ax4.legend(loc="upper right", fontsize=7)
    ax4.grid(True, alpha=0.3)

    ax5 = fig.add_subplot(gs[4, 1], sharex=ax1)
    if stepper:
        ax5.plot(t, c["load_angle_r"], color="tab:blue", lw=0.8, label="load angle, right")
        ax5.plot(t, c["load_angle_l"], color="tab:green", lw=0.8, label="load angle, left")
        ax5.set_ylabel("load angle\n[electrical rad]")
    else:
        ax5.plot(t, c["tau_r"], color="tab:blue", lw=0.8, label="tau_r")
        ax5.plot(t, c["tau_l"], color="tab:green", lw=0.8, label="tau_l")
        ax5.set_ylabel("wheel torque [N m]")
    ax5.legend(loc="upper right", fontsize=8)
    ax5.set_xlabel("t [s]")
    ax5.grid(True, alpha=0.3)
    fig.savefig(a.png, dpi=90)


if __name__ == "__main__":
    main()
