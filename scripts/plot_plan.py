#!/usr/bin/env python3
"""Plots a plan (ricimaf.plan, docs/model.md section 17): the speed along the path with each
constraint's own speed limit and the binding constraint of each stretch shaded; below, the motor
loads (over T_0) and the largest grip (over its bound) along the path.

    PYTHONPATH=build/python:python python3 scripts/plot_plan.py --params data/params.yaml \\
        --path examples/plan/lemniscate.path.yaml [--output FILE.png]

The figure goes to --output, by default beside the path file (<path file without .yaml>.png)."""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ricimaf  # noqa: E402

COLOURS = {"wheel rate": "#c6dbef", "wheel acceleration": "#fdd0a2", "torque": "#fcbba1", "grip": "#c7e9c0",
           "lift": "#dadaeb", "ringing": "#fee391", "none": "#ffffff"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--params", required=True)
    ap.add_argument("--path", required=True)
    ap.add_argument("--output", help="the PNG (default: beside the path file)")
    a = ap.parse_args()
    out = a.output or (a.path[:-5] if a.path.endswith(".yaml") else a.path) + ".png"
    res = ricimaf.plan(a.params, a.path)
    kin = ricimaf.plan(a.params, a.path, constraints="kinematic")
    p = res.points
    s = p["s"]
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    for st in res.stretches:
        for axis in (ax, bx):
            axis.axvspan(st.s0, st.s1, color=COLOURS.get(st.bound, "#eeeeee"), lw=0)
    finite = lambda v: np.where(np.isfinite(v), v, np.nan)  # noqa: E731
    ax.plot(s, finite(p["limit_wheel_rate"]), "b--", lw=1, label="wheel-rate limit")
    if res.torque_constrained:
        ax.plot(s, finite(p["limit_torque"]), "r--", lw=1, label="torque limit (steady)")
    if res.grip_constrained:
        ax.plot(s, finite(p["limit_grip"]), "g--", lw=1, label="grip and lift limit")
    ax.plot(s, finite(p["limit_all"]), "k:", lw=1, label="all together (maximum velocity curve)")
    ax.plot(kin.points["s"], kin.points["sdot"], color="0.5", lw=1,
            label=f"kinematic limits alone: {kin.duration:.3f} s")
    ax.plot(s, p["sdot"], "k", lw=1.8, label=f"plan: {res.duration:.3f} s")
    top = np.nanmax(finite(p["limit_wheel_rate"]))
    ax.set_ylim(0, 1.15 * top)
    ax.set_ylabel("speed along the path sdot [m/s]")
    ax.legend(loc="lower center", fontsize=8, ncol=2)
    handles = [plt.Rectangle((0, 0), 1, 1, color=COLOURS[b]) for b in COLOURS if b != "none"]
    ax.set_title(f"{os.path.basename(a.path)}: binding constraint shaded", fontsize=10)
    fig.legend(handles, [b for b in COLOURS if b != "none"], loc="upper right", fontsize=7, ncol=6)
    if res.torque_constrained:
        bx.plot(s, p["load_r"], "r", lw=1, label="right motor load / T_0")
        bx.plot(s, p["load_l"], "m", lw=1, label="left motor load / T_0")
        for sign in (1, -1):
            bx.axhline(sign * (1 - res.limits["torque_reserve"]), color="r", ls="--", lw=0.8)
    bx.plot(s, p["max_grip"] / res.grip_bound, "g", lw=1, label="largest grip / its bound")
    bx.axhline(1, color="g", ls="--", lw=0.8)
    bx.set_ylim(-1.1, 1.2)
    bx.set_xlabel("arc length s [m]")
    bx.legend(loc="lower right", fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(out, dpi=110)
    print(f"plot_plan: {out}")


if __name__ == "__main__":
    main()
