#!/usr/bin/env python3
"""Plot a `ricimaf-sim pullout` CSV (the pull-out curve, MODEL.md section 13) into a PNG.

    python3 examples/plot_pullout.py pullout.csv params.yaml out.png

The pull-out torque at the motor shaft against full steps per second (bottom axis) and the
robot's speed (top axis), with the onset of the voltage limit marked; the supply voltage and the
driver's current from the parameter file in the title. Needs python3-matplotlib and python3-yaml.

With a current or voltage driver (MODEL.md section 15) the CSV is the dynamometer's: its curve,
the section 13 curve beside it (torque_motor_ideal, dashed) and the speeds flagged unstable
(the motor slipped before the brake) shaded.
"""
import argparse

import matplotlib
import yaml

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from csv_columns import read_columns  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("params")
    ap.add_argument("png")
    ap.add_argument("--linear-band", nargs=2, type=float, metavar=("LO", "HI"),
                    help="dynamometer: shade the speeds [full steps/s] where the steady state is linearly "
                         "unstable (scripts/measure-electrical.py)")
    a = ap.parse_args()
    c = read_columns(a.csv)
    with open(a.params) as f:
        st = yaml.safe_load(f)["stepper"]
    current = st.get("run_current", st["rated_current"])
    fs, torque, speed = c["full_steps_per_s"], c["torque_motor"], c["robot_speed"]
    if "torque_motor_ideal" in c:
        return dynamometer(a, c, st, current)
    # the onset: where the curve leaves its straight line (T_0 flat, minus b_m omega)
    slope0 = (torque[1] - torque[0]) / (fs[1] - fs[0])
    onset = next((fs[i] for i in range(2, len(fs))
                  if abs(torque[i] - (torque[0] + slope0 * fs[i])) > 1e-9 * torque[0]), None)
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    ax.plot(fs, torque, "k-", lw=1.5, label="pull-out torque T_0 - b_m omega_m")
    ax.fill_between(fs, 0, torque, color="tab:green", alpha=0.15, label="steady loads the motor holds")
    if onset is not None:
        ax.axvline(fs[fs.index(onset) - 1], color="tab:red", ls="--", lw=1, label="onset of the voltage limit")
    ax.set_xlabel("full steps per second")
    ax.set_ylabel("torque at the motor shaft [N m]")
    ax.set_xlim(0, fs[-1] * 1.02)
    ax.set_ylim(0, max(torque) * 1.1)
    top = ax.twiny()
    top.set_xlim(0, speed[-1] * 1.02)
    top.set_xlabel("robot speed [m/s] (r times the wheel rate)")
    ax.legend(loc="lower left", fontsize=8)
    fig.suptitle(f"Pull-out curve: {st['supply_voltage']:g} V supply, {current:g} A RMS per phase, "
                 f"{st['holding_torque']:g} N m holding torque at {st['rated_current']:g} A", fontsize=10)
    fig.savefig(a.png, dpi=90)


def dynamometer(a, c, st, current):
    """The dynamometer's curve (MODEL.md section 15) with the ideal one and the unstable speeds."""
    fs, torque, ideal, unstable = c["full_steps_per_s"], c["torque_motor"], c["torque_motor_ideal"], c["unstable"]
    speed = c["robot_speed"]
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    ax.plot(fs, ideal, "k--", lw=1.2, label="section 13: T_0(omega) - b_m omega (quasi-static)")
    stable = [(f, t) for f, t, u in zip(fs, torque, unstable) if u == 0]
    ax.plot([f for f, _ in stable], [t for _, t in stable], "o-", color="tab:blue", ms=3, lw=1.5,
            label=f"dynamometer, {st['driver']} driver (slip under a rising brake)")
    # each unstable row shaded over half a grid step on either side
    half = (fs[1] - fs[0]) / 2 if len(fs) > 1 else 1.0
    labelled = False
    for f, u in zip(fs, unstable):
        if u:
            ax.axvspan(f - half, f + half, color="tab:red", alpha=0.25,
                       label=None if labelled else "unstable: slipped before the brake")
            labelled = True
    ax.set_xlabel("full steps per second")
    if a.linear_band:
        ax.axvspan(a.linear_band[0], a.linear_band[1], color="tab:orange", alpha=0.15,
                   label="steady state linearly unstable (mid-band): a bounded oscillation, a dip")
    ax.set_ylabel("pull-out torque at the motor shaft [N m]")
    ax.set_xlim(0, fs[-1] * 1.02)
    ax.set_ylim(0, max(max(torque), max(ideal)) * 1.12)
    top = ax.twiny()
    top.set_xlim(0, speed[-1] * 1.02)
    top.set_xlabel("robot speed [m/s] (r times the wheel rate)")
    ax.legend(loc="lower left", fontsize=8)
    fig.suptitle(f"Pull-out curve on the dynamometer: {st['supply_voltage']:g} V, {current:g} A RMS, "
                 f"b_m = {st['damping']:g} N m s/rad, {st['driver']} driver", fontsize=10)
    fig.savefig(a.png, dpi=90)


if __name__ == "__main__":
    main()
