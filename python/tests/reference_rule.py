"""The comparison rule of tests/reference/README.md ("Tolerance to expect"), written from that
text for the Python suite (tests/reference_support.hpp is the C++ suite's copy of it).

At every row: the states x..dtheta_c, v, omega within 1e-6 max(1, max |expected|) of the column;
lambda_* within 1e-5 (max |expected| + 1e-3 N); kinetic_energy within 1e-6 of its largest value;
tau_* within 1e-6 N m; normal_* within 1e-6 m g (m g: the three normal loads of a row summed);
grip_* where both are finite within 1e-5 (max finite |expected| + 1e-3) + |expected| 1e-6 m g / N
(N that contact's expected normal load), inf matched by inf. Row counts equal, times to 1e-9 s.
The stepper columns of a drive case: theta_cmd_* by the state rule; load_angle_* within
1e-6 N_r N max(1, max |expected| of theta and of theta_cmd on that side) (`electrical_per_wheel`
= N_r N); lost_steps_* exactly (a row whose expected load angle is within that allowance of an odd
multiple of pi excused); torque_limit_* by the lambda rule.
"""

import numpy as np

import ricimaf

# the state columns: the coordinates and their rates (the robot's layout), the body twist
STATES = [*ricimaf.COORDINATES, *ricimaf.RATES, "v", "omega"]


def compare(header, expected, actual, electrical_per_wheel=None):
    """Compares `actual` (anything with actual[name] -> column) with the expected table;
    electrical_per_wheel (N_r N) is needed when the table has load_angle columns.

    Returns (ok, worst ratio of error to allowance, a description of the worst entry)."""
    col = {name: expected[:, j] for j, name in enumerate(header)}
    t_exp, t_act = col["t"], np.asarray(actual["t"])
    if t_exp.shape != t_act.shape:
        return False, np.inf, f"row counts differ: expected {t_exp.size}, actual {t_act.size}"
    if not np.all(np.abs(t_exp - t_act) <= 1e-9):
        return False, np.inf, "the row times differ"
    mg = col["normal_r"][0] + col["normal_l"][0] + col["normal_caster"][0]
    worst, where = 0.0, ""
    for name, e in col.items():
        if name.startswith("theta_cmd_") or name in STATES:
            allow = np.full_like(e, 1e-6 * max(1.0, np.max(np.abs(e))))
        elif name.startswith("load_angle_") or name.startswith("lost_steps_"):
            side = name[-2:]
            if electrical_per_wheel is None:
                raise ValueError(f"{name}: the load-angle rule needs electrical_per_wheel (N_r N)")
            scale = max(1.0, np.max(np.abs(col["theta" + side])), np.max(np.abs(col["theta_cmd" + side])))
            allow = np.full_like(e, 1e-6 * electrical_per_wheel * scale)
            if name.startswith("lost_steps_"):
                delta = col["load_angle" + side]
                near_flip = np.abs(np.remainder(delta, 2 * np.pi) - np.pi) <= allow
                a = np.asarray(actual[name], dtype=float)
                bad = (a != e) & ~near_flip
                if bad.any():
                    k = int(np.argmax(bad))
                    return False, np.inf, f"{name} at t = {t_exp[k]:.6g}: actual {a[k]!r}, expected {e[k]!r}"
                continue
        elif name.startswith("lambda_") or name.startswith("torque_limit_"):
            allow = np.full_like(e, 1e-5 * (np.max(np.abs(e)) + 1e-3))
        elif name == "kinetic_energy":
            allow = np.full_like(e, 1e-6 * np.max(np.abs(e)))
        elif name.startswith("tau_"):
            allow = np.full_like(e, 1e-6)
        elif name.startswith("normal_"):
            allow = np.full_like(e, 1e-6 * mg)
        elif name.startswith("grip_"):
            finite = np.isfinite(e)
            emax = np.max(np.abs(e[finite])) if finite.any() else 0.0
            with np.errstate(divide="ignore", invalid="ignore"):
                allow = 1e-5 * (emax + 1e-3) + np.abs(e) * 1e-6 * mg / np.abs(col["normal_" + name[5:]])
        else:
            continue  # t, constraint_residual: not compared
        a = np.asarray(actual[name], dtype=float)
        both_inf = np.isinf(e) & np.isinf(a) & (np.sign(e) == np.sign(a))
        with np.errstate(invalid="ignore"):
            ratio = np.where(both_inf, 0.0, np.abs(a - e) / np.where(allow > 0, allow, np.finfo(float).tiny))
        ratio = np.where(np.isnan(ratio), np.inf, ratio)  # inf against finite, or a NaN on one side
        k = int(np.argmax(ratio))
        if ratio[k] > worst or not where:
            worst = float(ratio[k])
            where = f"{name} at t = {t_exp[k]:.6g}: actual {a[k]!r}, expected {e[k]!r}, allowance {allow[k]:.3g}"
    return worst <= 1.0, worst, where
