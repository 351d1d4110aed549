#!/usr/bin/env python3
"""A supply-voltage sweep of the electrical stepper drive: how fast can the robot cruise before a
motor loses steps, for each supply, with the phase currents as states (docs/model.md section 15)?

For each supply V_s and each cruise speed, `drive` runs a ramp at 40 rad/s^2 (at the wheel) to
that wheel rate, held 1 s, on the `current` driver (a 3 kHz chopper clamped to +-V_s), with ricimaf.sweep over
the grid. Prints the table of lost steps and the smallest torque margin, and the fastest speed
each supply keeps without a slip; the section 13 model's pull-out end speed beside it.

What it shows: from 9 to 12 V the supply sets the fastest cruise (30 then 40 rad/s, close to
the end of section 13's pull-out curve at that supply); beyond 12 V the damping estimate b_m does
(b_m omega_m = 0.25 N m at 50 rad/s against T_0 = 0.28 N m): 18 and 24 V keep no more than 12 V.
The margins are section 13's load-angle margins over the integrator's steps (docs/stepper.md).

    PYTHONPATH=build/python:python /usr/bin/python3 examples/python/supply_sweep.py [--workers 2]
"""

import argparse
import pathlib

import ricimaf

ROOT = pathlib.Path(__file__).resolve().parents[2]
SUPPLY = [9.0, 12.0, 18.0, 24.0]  # [V]
RATE = [20.0, 30.0, 40.0, 50.0, 60.0, 75.0, 90.0]  # wheel rates of the cruise [rad/s]
ACCEL = 40.0  # the ramp's acceleration at the wheel [rad/s^2]


def runs_of(params):
    runs = []
    for vs in SUPPLY:
        p = params.replace({"stepper.driver": "current", "stepper.supply_voltage": vs})
        for w in RATE:
            ramp = w / ACCEL
            motion = {"duration": ramp + 1.0, "output_step": 0.01,
                      "wheel_rates": [[0.0, 0.0, 0.0], [ramp, w, w], [ramp + 1.0, w, w]]}
            runs.append({"command": "drive", "params": p, "motion": motion})
    return runs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--params", default=str(ROOT / "data" / "params.yaml"))
    ap.add_argument("--workers", type=int, default=None, help="threads (default: the cores)")
    args = ap.parse_args()
    params = ricimaf.Params.from_file(args.params)
    results = ricimaf.sweep(runs_of(params), workers=args.workers, integrator="rk")
    print("lost steps (right) / smallest torque margin; rows V_s [V], columns the cruise wheel rate [rad/s]")
    print("V_s \\ rate " + "".join(f"{w:>12g}" for w in RATE))
    k = 0
    for vs in SUPPLY:
        cells, fastest = [], None
        for w in RATE:
            r = results[k]
            k += 1
            if not r.ok:
                cells.append(f"{'error':>12}")
                continue
            m = r.summary.stepper[0]
            cells.append(f"{m.lost_steps:>6d}/{m.min_torque_margin:5.2f}")
            if m.lost_steps == 0:
                fastest = w
        # the section 13 end of the pull-out curve at this supply, as a wheel rate
        p = params.replace({"stepper.supply_voltage": vs})
        curve = ricimaf.pullout_curve(p, 200)
        end = curve["wheel_rate"][-1]
        print(f"{vs:>10g} " + "".join(cells) +
              f"   fastest kept: {fastest} rad/s (section 13 curve ends at {end:.1f} rad/s)")
    print(f"({len(results)} runs; e.g. the first summary: {results[0].summary.text.splitlines()[0][:120]}...)")


if __name__ == "__main__":
    main()
