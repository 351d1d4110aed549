#!/usr/bin/env python3
"""Animate a `ricimaf-sim track` CSV seen from above into a GIF: the reference path and the point
the robot should be at, the robot (chassis, driven wheels, caster fork and wheel at its swivel
angle sigma) and the trail of its axle midpoint O.

    /usr/bin/python3 examples/animate_tracking.py run.csv [out.gif] [--every 0.2] [--fps 10] [--title TEXT]
        [--track-width 0.20] [--wheel-radius 0.04] [--pivot 0.10] [--trail 0.02]

Needs Debian's python3-matplotlib and python3-pil (matplotlib's Pillow writer). The geometry
options draw the robot (data/params.yaml's values by default); the motion is the CSV's.
"""
import argparse
import pathlib
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from csv_columns import read_columns  # noqa: E402



def to_world(x, y, psi, points):
    """Body-frame points (x_b forward, y_b left) to world coordinates, as two lists."""
    c, s = math.cos(psi), math.sin(psi)
    return [x + c * px - s * py for px, py in points], [y + s * px + c * py for px, py in points]


def rectangle(cx, cy, length, width, angle=0.0):
    """The corners (closed) of a rectangle centred at (cx, cy), its length along `angle`."""
    c, s = math.cos(angle), math.sin(angle)
    pts = []
    for a, b in ((1, 1), (-1, 1), (-1, -1), (1, -1), (1, 1)):
        u, v = a * length / 2, b * width / 2
        pts.append((cx + c * u - s * v, cy + s * u + c * v))
    return pts


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("gif", nargs="?", help="the GIF (default: beside the CSV file, with .gif)")
    ap.add_argument("--every", type=float, default=0.2, help="time between frames [s]")
    ap.add_argument("--fps", type=float, default=10)
    ap.add_argument("--title", default=None)
    ap.add_argument("--track-width", type=float, default=0.20, help="l [m]")
    ap.add_argument("--wheel-radius", type=float, default=0.04, help="r [m]")
    ap.add_argument("--pivot", type=float, default=0.10, help="caster swivel axis ahead of O, a + b [m]")
    ap.add_argument("--trail", type=float, default=0.02, help="caster trail d [m]")
    ap.add_argument("--size", type=float, default=6.0, help="figure width [in]")
    ap.add_argument("--dpi", type=float, default=72)
    a = ap.parse_args()
    a.gif = a.gif or str(pathlib.Path(a.csv).with_suffix(".gif"))
    c = read_columns(a.csv)
    t = c["t"]
    step = t[1] - t[0]
    stride = max(1, int(round(a.every / step)))
    frames = list(range(0, len(t), stride))
    if frames[-1] != len(t) - 1:
        frames.append(len(t) - 1)

    l, r, p, d = a.track_width, a.wheel_radius, a.pivot, a.trail
    chassis = rectangle(0.05, 0.0, 0.20, l - 0.03)
    wheels = [rectangle(0.0, side * l / 2, 2 * r, 0.02) for side in (1, -1)]

    xs = c["x_ref"] + c["x"]
    ys = c["y_ref"] + c["y"]
    pad = 0.15
    x0, x1, y0, y1 = min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad
    # the figure's shape follows the data's, so the frames have no empty bands
    fig, ax = plt.subplots(figsize=(a.size, max(2.5, a.size * (y1 - y0) / (x1 - x0) + 0.6)), dpi=a.dpi)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]", fontsize=8)
    ax.set_ylabel("y [m]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.plot(c["x_ref"], c["y_ref"], color="0.8", lw=2.5, zorder=1)
    (trail_line,) = ax.plot([], [], color="tab:blue", lw=1, zorder=2)
    (chassis_line,) = ax.plot([], [], color="k", lw=1.2, zorder=4)
    wheel_lines = [ax.plot([], [], color="k", lw=2.2, zorder=4)[0] for _ in wheels]
    (fork_line,) = ax.plot([], [], color="tab:red", lw=1.2, zorder=5)
    (caster_line,) = ax.plot([], [], color="tab:red", lw=2.5, zorder=5)
    (ref_point,) = ax.plot([], [], "o", color="tab:orange", ms=3.5, zorder=6)
    (ref_arrow,) = ax.plot([], [], color="tab:orange", lw=1.5, zorder=6)
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, fontsize=8, va="top", family="monospace")
    ax.set_title(a.title or a.csv, fontsize=9)

    def draw(i):
        x, y, psi, sigma = c["x"][i], c["y"][i], c["psi"][i], c["sigma"][i]
        start = max(0, i - int(round(8.0 / step)))
        trail_line.set_data(c["x"][start : i + 1], c["y"][start : i + 1])
        chassis_line.set_data(*to_world(x, y, psi, chassis))
        for line, w in zip(wheel_lines, wheels):
            line.set_data(*to_world(x, y, psi, w))
        hx, hy = math.cos(sigma), math.sin(sigma)  # the caster wheel's rolling direction, in B
        wheel_centre = (p - d * hx, -d * hy)
        fork_line.set_data(*to_world(x, y, psi, [(p, 0.0), wheel_centre]))
        caster = [(wheel_centre[0] + 0.0125 * hx, wheel_centre[1] + 0.0125 * hy),
                  (wheel_centre[0] - 0.0125 * hx, wheel_centre[1] - 0.0125 * hy)]
        caster_line.set_data(*to_world(x, y, psi, caster))
        xr, yr, pr = c["x_ref"][i], c["y_ref"][i], c["psi_ref"][i]
        ref_point.set_data([xr], [yr])
        ref_arrow.set_data([xr, xr + 0.12 * math.cos(pr)], [yr, yr + 0.12 * math.sin(pr)])
        err = math.hypot(xr - x, yr - y)
        label.set_text("t = %5.1f s\n|p_d - p| = %.1e m" % (t[i], err))
        return [trail_line, chassis_line, fork_line, caster_line, ref_point, ref_arrow, label] + wheel_lines

    fig.tight_layout()
    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    anim.save(a.gif, writer=PillowWriter(fps=a.fps))


if __name__ == "__main__":
    main()
