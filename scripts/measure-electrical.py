#!/usr/bin/env python3
"""The figures of docs/stepper.md "Electrical drives" (docs/model.md section 15), measured with the
ricimaf-sim binary:

1. the dynamometer's unstable speeds of the motor alone per driver, at the estimate b_m and at
   b_m = 1e-3 N m s/rad, and beside it the linear stability of the motor's steady state at each
   speed (the voltage drive in the table's rotating frame, detent left out: the largest real
   part of the linearisation's eigenvalues by central differences, numpy only);
2. the decay rate of the load angle's ringing after a step of the command, per driver;
3. the pose-feedback bound of `track` (k_x on a nearly straight circle) per driver: the growth
   rate of the ringing at several k_x, and where it crosses 0.

    python3 scripts/measure-electrical.py build/src/cli/ricimaf-sim

Prints Markdown tables. Needs python3-yaml and python3-numpy. Takes about a minute.
"""
import csv
import io
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def params(driver, damping=None):
    with open(os.path.join(ROOT, "data", "params.yaml")) as f:
        p = yaml.safe_load(f)
    p["stepper"]["driver"] = driver
    if damping is not None:
        p["stepper"]["damping"] = damping
    return p


def write(tmp, name, obj):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        yaml.safe_dump(obj, f)
    return path


def run(sim, args):
    out = subprocess.run([sim] + args + ["-q"], check=True, capture_output=True, text=True).stdout
    rows = list(csv.DictReader(io.StringIO(out)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def bands(c):
    fs, un = c["full_steps_per_s"], c["unstable"]
    out, start = [], None
    for f, u in zip(fs, un):
        if u and start is None:
            start = f
        if not u and start is not None:
            out.append((start, prev))
            start = None
        prev = f
    if start is not None:
        out.append((start, fs[-1]))
    return out


def decay_rate(t, delta, t0, t1):
    """The exponential rate [1/s] of the peak-to-peak of delta over successive 0.25 s windows."""
    windows = np.arange(t0, t1, 0.25)
    amp = []
    for a in windows:
        m = (t >= a) & (t < a + 0.25)
        amp.append(delta[m].max() - delta[m].min())
    amp = np.array(amp)
    ok = amp > 1e-9
    return np.polyfit(windows[ok], np.log(amp[ok]), 1)[0]


def linear_voltage_scan(p, b_m):
    """The voltage drive of the motor alone (no detent, no load but b_m) in the table's rotating
    frame: states (delta, omega_m, Re I, Im I) with I the current phasor; the steady state at each
    speed and the largest real part of the eigenvalues of its linearisation [1/s]."""
    st = p["stepper"]
    nr, r, l = st["rotor_teeth"], st["phase_resistance"], st["phase_inductance"]
    km = st["holding_torque"] / (math.sqrt(2) * st["rated_current"])
    ipk = math.sqrt(2) * st.get("run_current", st["rated_current"])
    vs, g, jm = st["supply_voltage"], st.get("voltage_gradient", km), p["motor"]["rotor_inertia"]

    def rate(x, w):
        d, wm, a, b = x
        i = a + 1j * b
        va = min(vs, r * ipk + g * abs(w))
        di = (va - r * i - 1j * km * wm * np.exp(-1j * d) - 1j * nr * w * l * i) / l
        return np.array([nr * (w - wm), (km * np.imag(i * np.exp(1j * d)) - b_m * wm) / jm, di.real, di.imag])

    def steady(w):
        va = min(vs, r * ipk + g * abs(w))

        def excess(d):
            i = (va - 1j * km * w * np.exp(-1j * d)) / (r + 1j * nr * w * l)
            return km * np.imag(i * np.exp(1j * d)) - b_m * w, i

        ds = np.linspace(-math.pi / 2, math.pi, 4001)
        v = [excess(d)[0] for d in ds]
        for k in range(len(ds) - 1):
            if (v[k] <= 0) != (v[k + 1] <= 0):
                lo, hi = ds[k], ds[k + 1]
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    if (excess(lo)[0] <= 0) == (excess(mid)[0] <= 0):
                        lo = mid
                    else:
                        hi = mid
                i = excess(lo)[1]
                return np.array([lo, w, i.real, i.imag])
        return None

    out = []
    for fs in range(50, 4000, 50):
        w = fs * math.pi / 2 / nr
        x = steady(w)
        if x is None:
            break
        jac = np.zeros((4, 4))
        for k in range(4):
            e = np.zeros(4)
            e[k] = 1e-7 * max(1.0, abs(x[k]))
            jac[:, k] = (rate(x + e, w) - rate(x - e, w)) / (2 * e[k])
        out.append((fs, max(np.linalg.eigvals(jac).real)))
    return out


def main():
    sim = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "src", "cli", "ricimaf-sim")
    with tempfile.TemporaryDirectory() as tmp:
        print("## Unstable speeds of the motor alone (dynamometer, J_L = 0, alpha 2000 rad/s^2)\n")
        print("| driver | b_m [N m s/rad] | unstable [full steps/s] | largest pull-out torque [N m] |")
        print("|---|---|---|---|")
        for driver in ("current", "voltage"):
            for b in (5e-3, 1e-3):
                p = write(tmp, "p.yaml", params(driver, b))
                c = run(sim, ["pullout", "--params", p])
                text = ", ".join(f"{a:g}" if a == z else f"{a:g}-{z:g}" for a, z in bands(c))
                print(f"| {driver} | {b:g} | {text} | {c['torque_motor'].max():.4f} |")
        print()
        print("## Linear stability of the voltage drive's steady state (motor alone, no detent)\n")
        print("| b_m [N m s/rad] | linearly unstable [full steps/s] | last steady state [full steps/s] |")
        print("|---|---|---|")
        for b in (5e-3, 1e-3):
            scan = linear_voltage_scan(params("voltage", b), b)
            bad = [fs for fs, re in scan if re > 0]
            text = f"{min(bad)}-{max(bad)}" if bad else "none"
            print(f"| {b:g} | {text} | {scan[-1][0] if scan else 0} |")
        print()
        # 2. ringing after a step of the command: from 5 to 6 rad/s in 1 ms, straight, 2 s
        motion = {"duration": 2.5, "output_step": 0.0005,
                  "wheel_rates": [[0.0, 0.0, 0.0], [0.5, 5.0, 5.0], [1.0, 5.0, 5.0], [1.001, 6.0, 6.0],
                                  [2.5, 6.0, 6.0]]}
        m = write(tmp, "m.yaml", motion)
        print("## Ringing of the load angle after a step of the command (6 rad/s at the wheel)\n")
        print("| driver | decay rate [1/s] |")
        print("|---|---|")
        for driver in ("ideal", "current", "voltage"):
            p = write(tmp, "p.yaml", params(driver))
            c = run(sim, ["drive", "--params", p, "--motion", m, "--integrator", "rk", "--rtol", "1e-9",
                          "--atol", "1e-11"])
            print(f"| {driver} | {decay_rate(c['t'], c['load_angle_r'], 1.1, 2.4):.3f} |")
        print()
        # 3. the pose-feedback bound: k_x on a nearly straight circle at 0.3 m/s, true pose
        print("## Pose feedback through the motors' resonance (k_x, nearly straight, 0.3 m/s)\n")
        print("(growth inf: the motors lost steps, the loop is unstable)\n")
        print("| driver | k_x [1/s] | growth of the ringing [1/s] |")
        print("|---|---|---|")
        for driver in ("ideal", "current", "voltage"):
            p = write(tmp, "p.yaml", params(driver))
            rates = []
            for kx in ((2.0, 3.0, 4.0, 5.0) if driver != "voltage" else (4.0, 6.0, 8.0, 8.5, 9.0, 10.0)):
                tr = {"duration": 4.0, "output_step": 0.001,
                      "initial": {"x": -0.002, "dtheta_r": 7.5, "dtheta_l": 7.5},
                      "reference": {"kind": "circle", "centre": [0.0, 20.0], "size": 20.0, "rate": 0.015,
                                    "start_phase": -math.pi / 2},
                      "controller": {"outer": "kanayama", "gains": {"kx": kx, "ky": 1.0, "ktheta": 2.0},
                                     "period": 0.001, "max_wheel_rate": 25.0, "max_wheel_accel": 1e9,
                                     "pose": "true", "encoder_counts": 0, "caster": "true"},
                      "drive": {"kind": "stepper"}}
                t = write(tmp, "t.yaml", tr)
                try:
                    c = run(sim, ["track", "--params", p, "--tracking", t, "--integrator", "rk", "--rtol", "1e-9",
                                  "--atol", "1e-11"])
                    lost = int(max(abs(c["lost_steps_r"]).max(), abs(c["lost_steps_l"]).max()))
                    g = decay_rate(c["t"], c["load_angle_r"], 1.0, 3.75) if lost == 0 else float("inf")
                except subprocess.CalledProcessError:
                    g, lost = float("nan"), -1
                rates.append((kx, g))
                print(f"| {driver} | {kx:g} | {g:.3f}" + (f" (steps lost: {lost})" if lost else "") + " |")
            # the bound: linear interpolation of the growth rate's zero crossing
            for (k0, g0), (k1, g1) in zip(rates, rates[1:]):
                if g0 < 0 <= g1:
                    print(f"| {driver} | bound ~ {k0 + (k1 - k0) * (-g0) / (g1 - g0):.2f} | 0 |")
                    break


if __name__ == "__main__":
    main()
