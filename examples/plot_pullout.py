#!/usr/bin/env python3
"""Plot one or more `ricimaf-sim pullout` CSVs (pull-out curves, docs/model.md section 13) into
a PNG, and mark the operating points of `drive` or `track` runs on them.

    python3 examples/plot_pullout.py CURVE.csv [PARAMS.yaml] [OUT.png]
    python3 examples/plot_pullout.py CURVE_12V.csv CURVE_24V.csv --params p12.yaml --params p24.yaml \\
        --run drive.csv [--output OUT.png]

Each curve is the pull-out torque at the motor shaft against full steps per second (bottom axis)
and the robot's speed (top axis), with the onset of the voltage limit marked where it lies on the
curve. Several curves (two supplies, two current settings) are overlaid, each labelled with its
parameter file's supply and current (`--params`, one per curve, or one for all). `--run` (any
number of times) marks the rows of a `drive` or `track` CSV: each wheel's motor at its shaft
speed, with the steady load it carried, |tau| / N (the torque the pull-out curve bounds); points
above a curve are loads that motor cannot hold at that supply.

With a current or voltage driver (docs/model.md section 15) a CSV is the dynamometer's: its
curve, the section 13 curve beside it (torque_motor_ideal, dashed) and the speeds flagged
unstable (the motor slipped before the brake) shaded.

The PNG goes to --output (or the last positional .png), else beside the first CSV (its name with
.png). Needs python3-matplotlib and python3-yaml.
"""
import argparse
import math
import pathlib

import yaml

from csv_columns import read_columns


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+", help="pull-out CSVs; a .yaml is a parameter file, a .png the output")
    ap.add_argument("--params", action="append", default=[],
                    help="parameter file of a curve (repeat: one per curve, in order; one: for all)")
    ap.add_argument("--run", action="append", default=[], help="a drive or track CSV whose operating points to mark")
    ap.add_argument("--output", "-o", help="the PNG (default: beside the first CSV)")
    ap.add_argument("--linear-band", nargs=2, type=float, metavar=("LO", "HI"),
                    help="dynamometer: shade the speeds [full steps/s] where the steady state is linearly "
                         "unstable (scripts/measure-electrical.py)")
    a = ap.parse_args(argv)
    a.curves = [f for f in a.files if f.endswith(".csv")]
    a.params += [f for f in a.files if f.endswith((".yaml", ".yml"))]
    pngs = [f for f in a.files if f.endswith(".png")]
    other = [f for f in a.files if f not in a.curves and f not in a.params and f not in pngs]
    if other or not a.curves:
        ap.error(f"give pull-out CSVs (.csv), parameter files (.yaml) and at most one .png; not {other or a.files}")
    if len(pngs) > 1 or (pngs and a.output):
        ap.error("one output PNG: the positional .png or --output")
    if not a.params:
        ap.error("a parameter file is needed (the supply, current and gear ratio): --params PARAMS.yaml")
    if len(a.params) not in (1, len(a.curves)):
        ap.error(f"{len(a.params)} parameter files for {len(a.curves)} curves: give one for all or one per curve")
    out = a.output or (pngs[0] if pngs else None)
    a.png = pathlib.Path(out) if out else pathlib.Path(a.curves[0]).with_suffix(".png")
    return a


def stepper_of(path):
    """The stepper section and the gear ratio of a parameter file."""
    with open(path) as f:
        p = yaml.safe_load(f)
    return p["stepper"], p.get("motor", {}).get("gear_ratio", 1.0)


def label_of(st):
    current = st.get("run_current", st["rated_current"])
    return f"{st['supply_voltage']:g} V, {current:g} A RMS"


def onset_of(fs, torque):
    """The first row where the curve leaves its straight start (T_0 flat, minus b_m omega), or None."""
    if len(fs) < 3:
        return None
    slope0 = (torque[1] - torque[0]) / (fs[1] - fs[0])
    i = next((i for i in range(2, len(fs)) if abs(torque[i] - (torque[0] + slope0 * fs[i])) > 1e-9 * torque[0]), None)
    return None if i is None else fs[i - 1]


def operating_points(path, st, gear):
    """(full steps/s, |tau| / N [N m]) of each row and wheel of a drive or track CSV."""
    c = read_columns(path)
    steps_per_rad = 2.0 * st["rotor_teeth"] / math.pi  # a full step is (pi/2) / N_r of shaft angle
    pts = []
    for rate, tau in (("dtheta_r", "tau_r"), ("dtheta_l", "tau_l")):
        for w, t in zip(c[rate], c[tau]):
            pts.append((abs(w) * gear * steps_per_rad, abs(t) / gear))
    return pts


def main(argv=None):
    a = parse_args(argv)
    import matplotlib  # after the arguments: a usage error costs no matplotlib start-up

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    top_speed, top_steps, top_torque = 0.0, 0.0, 0.0
    summary = []
    for k, path in enumerate(a.curves):
        st, gear = stepper_of(a.params[k if len(a.params) > 1 else 0])
        c = read_columns(path)
        fs, torque, speed = c["full_steps_per_s"], c["torque_motor"], c["robot_speed"]
        colour = f"C{k}"
        label = label_of(st) if len(a.curves) > 1 else "pull-out torque T_0 - b_m omega_m"
        if "torque_motor_ideal" in c:
            dynamometer(ax, a, c, st, colour)
            top_torque = max(top_torque, max(c["torque_motor_ideal"]))
        else:
            ax.plot(fs, torque, "-", color=colour if len(a.curves) > 1 else "k", lw=1.5, label=label)
            if len(a.curves) == 1:
                ax.fill_between(fs, 0, torque, color="tab:green", alpha=0.15, label="steady loads the motor holds")
            onset = onset_of(fs, torque)
            if onset is not None:
                ax.axvline(onset, color=colour if len(a.curves) > 1 else "tab:red", ls="--", lw=1,
                           label=f"onset of the voltage limit ({label_of(st)})")
        top_speed, top_steps = max(top_speed, speed[-1]), max(top_steps, fs[-1])
        top_torque = max(top_torque, max(torque))
        summary.append(f"curve {path}: {label_of(st)}, {len(fs)} rows to {fs[-1]:g} full steps/s")
    st0, gear0 = stepper_of(a.params[0])
    for k, path in enumerate(a.run):
        pts = operating_points(path, st0, gear0)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", ms=3, color=f"C{len(a.curves) + k}", alpha=0.6,
                label=f"operating points of {pathlib.Path(path).name} (|tau| / N per wheel and row)")
        top_steps = max(top_steps, max(p[0] for p in pts))
        top_torque = max(top_torque, max(p[1] for p in pts))
        summary.append(f"run {path}: {len(pts)} operating points")
    ax.set_xlabel("full steps per second")
    ax.set_ylabel("torque at the motor shaft [N m]")
    ax.set_xlim(0, top_steps * 1.02)
    ax.set_ylim(0, top_torque * 1.12)
    top = ax.twiny()
    # the robot speed for the same axis range: speed is proportional to full steps/s (r / (N steps_per_rad))
    ratio = top_speed / top_steps if top_steps > 0 else 1.0
    top.set_xlim(0, top_steps * 1.02 * ratio)
    top.set_xlabel("robot speed [m/s] (r times the wheel rate)")
    ax.legend(loc="lower left", fontsize=8)
    if len(a.curves) == 1 and not a.run:
        title = (f"Pull-out curve: {st0['supply_voltage']:g} V supply, {st0.get('run_current', st0['rated_current']):g} "
                 f"A RMS per phase, {st0['holding_torque']:g} N m holding torque at {st0['rated_current']:g} A")
    else:
        title = "Pull-out curves" + (" and operating points" if a.run else "")
    fig.suptitle(title, fontsize=10)
    a.png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.png, dpi=90)
    for line in summary:
        print(line)
    print(f"wrote {a.png}")


def dynamometer(ax, a, c, st, colour):
    """The dynamometer's curve (docs/model.md section 15) with the ideal one and the unstable speeds."""
    fs, torque, ideal, unstable = c["full_steps_per_s"], c["torque_motor"], c["torque_motor_ideal"], c["unstable"]
    ax.plot(fs, ideal, "--", color="k", lw=1.2, label="section 13: T_0(omega) - b_m omega (quasi-static)")
    stable = [(f, t) for f, t, u in zip(fs, torque, unstable) if u == 0]
    ax.plot([f for f, _ in stable], [t for _, t in stable], "o-", color=colour, ms=3, lw=1.5,
            label=f"dynamometer, {st['driver']} driver, {label_of(st)} (slip under a rising brake)")
    # each unstable row shaded over half a grid step on either side
    half = (fs[1] - fs[0]) / 2 if len(fs) > 1 else 1.0
    labelled = False
    for f, u in zip(fs, unstable):
        if u:
            ax.axvspan(f - half, f + half, color="tab:red", alpha=0.25,
                       label=None if labelled else "unstable: slipped before the brake")
            labelled = True
    if a.linear_band:
        ax.axvspan(a.linear_band[0], a.linear_band[1], color="tab:orange", alpha=0.15,
                   label="steady state linearly unstable (mid-band): a bounded oscillation, a dip")


if __name__ == "__main__":
    main()
