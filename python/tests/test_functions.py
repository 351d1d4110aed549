"""The core functions on NumPy arrays: against docs/model.md's formulas and identities, batched
against one element at a time, and with bad arrays (shapes, dtypes, layouts, NaN)."""

import math

import numpy as np
import pytest

import ricimaf

rng = np.random.default_rng(20261215)


@pytest.fixture(scope="module")
def p():
    return ricimaf.Params()


def states(n, p):
    """n random admissible states: q, eta, qdot = S(q) eta."""
    q = rng.normal(size=(n, 7))
    eta = rng.normal(scale=10.0, size=(n, 2))
    return q, eta


def test_twist_formula(p):
    # docs/model.md section 4: u = r (eta_r + eta_l) / 2, omega = r (eta_r - eta_l) / l
    r, l = p["geometry.wheel_radius"], p["geometry.track_width"]
    eta = rng.normal(size=(50, 2))
    tw = ricimaf.twist_from_wheel_rates(p, eta)
    assert tw.shape == (50, 2)
    np.testing.assert_allclose(tw[:, 0], r * (eta[:, 0] + eta[:, 1]) / 2, rtol=1e-15, atol=1e-16)
    np.testing.assert_allclose(tw[:, 1], r * (eta[:, 0] - eta[:, 1]) / l, rtol=1e-15, atol=1e-16)
    np.testing.assert_allclose(ricimaf.wheel_rates_from_twist(p, tw), eta, rtol=1e-13, atol=1e-13)


def test_constraints_and_null_space(p):
    q, eta = states(40, p)
    A = ricimaf.constraint_matrix(p, q)
    S = ricimaf.null_space_basis(p, q)
    assert A.shape == (40, 5, 7) and S.shape == (40, 7, 2)
    np.testing.assert_allclose(A @ S, 0.0, atol=1e-14)
    qdot = ricimaf.coordinate_rates(p, q, eta)
    np.testing.assert_allclose(qdot, np.einsum("nij,nj->ni", S, eta), rtol=1e-14, atol=1e-14)
    # rows 2 and 3 of A hold the wheels' rolling: (row 2 - row 3)/l of A qdot is the rate of the
    # holonomic invariant psi - (r/l)(theta_r - theta_l) (docs/model.md section 9 item 17)
    h = ricimaf.holonomic_invariant(p, q)
    r, l = p["geometry.wheel_radius"], p["geometry.track_width"]
    np.testing.assert_allclose(h, q[:, 2] - r / l * (q[:, 3] - q[:, 4]), rtol=1e-15, atol=1e-15)
    # dS/dt by a central difference along qdot = S eta
    dt = 1e-6
    Sd = ricimaf.null_space_basis_dot(p, q, eta)
    fd = (ricimaf.null_space_basis(p, q + dt * qdot) - ricimaf.null_space_basis(p, q - dt * qdot)) / (2 * dt)
    np.testing.assert_allclose(Sd, fd, rtol=1e-6, atol=1e-6)
    Ad = ricimaf.constraint_matrix_dot(p, q, qdot)
    fd = (ricimaf.constraint_matrix(p, q + dt * qdot) - ricimaf.constraint_matrix(p, q - dt * qdot)) / (2 * dt)
    np.testing.assert_allclose(Ad, fd, rtol=1e-6, atol=1e-6)


def test_dynamics_identities(p):
    q, eta = states(30, p)
    qdot = ricimaf.coordinate_rates(p, q, eta)
    M = ricimaf.mass_matrix(p, q)
    np.testing.assert_allclose(M, np.swapaxes(M, 1, 2), atol=1e-15)
    T = ricimaf.kinetic_energy(p, q, qdot)
    np.testing.assert_allclose(T, 0.5 * np.einsum("ni,nij,nj->n", qdot, M, qdot), rtol=1e-12)
    tau = rng.normal(scale=0.05, size=(30, 2))
    # the KKT forward dynamics and the reduced dynamics give the same wheel accelerations
    qdd, lam = ricimaf.forward_dynamics(p, q, qdot, tau)
    etadot = ricimaf.reduced_dynamics(p, q, eta, tau)
    np.testing.assert_allclose(qdd[:, 3:5], etadot, rtol=1e-9, atol=1e-9)
    # and the inverse dynamics of that motion gives back the torques and the multipliers
    tau_back, lam_back = ricimaf.inverse_dynamics(p, q, eta, etadot)
    np.testing.assert_allclose(tau_back, tau, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(lam_back, lam, rtol=1e-8, atol=1e-9)
    # M qdd + c = B tau + A^T lambda (docs/model.md section 7; no friction in these parameters)
    c = ricimaf.bias_forces(p, q, qdot)
    A = ricimaf.constraint_matrix(p, q)
    B = np.zeros((7, 2))
    B[3, 0] = B[4, 1] = 1.0
    lhs = np.einsum("nij,nj->ni", M, qdd) + c
    rhs = tau @ B.T + np.einsum("nji,nj->ni", A, lam)
    np.testing.assert_allclose(lhs, rhs, atol=1e-9)


def test_loads_carry_the_weight(p):
    q, eta = states(20, p)
    q[:, 5] = rng.uniform(-0.5, 0.5, size=20)  # caster contact off the axle line
    _, lam = ricimaf.inverse_dynamics(p, q, eta, rng.normal(size=(20, 2)))
    normal, grip = ricimaf.contact_loads(p, q, lam)
    assert normal.shape == grip.shape == (20, 3)
    np.testing.assert_allclose(normal.sum(axis=1), p.total_mass * 9.80665, rtol=1e-13)
    # at rest: no floor force, no grip
    n0, g0 = ricimaf.contact_loads(p, np.zeros(7), np.zeros(5))
    assert np.all(g0 == 0) and math.isclose(n0.sum(), p.total_mass * 9.80665, rel_tol=1e-14)


def test_batch_equals_one_at_a_time(p):
    q = rng.normal(size=(3, 4, 7))
    eta = rng.normal(size=(3, 4, 2))
    tau = rng.normal(size=2)  # one value for every element
    batched = ricimaf.reduced_dynamics(p, q, eta, tau)
    assert batched.shape == (3, 4, 2)
    for i in range(3):
        for j in range(4):
            assert np.array_equal(batched[i, j], ricimaf.reduced_dynamics(p, q[i, j], eta[i, j], tau))
    M = ricimaf.mass_matrix(p, q)
    assert M.shape == (3, 4, 7, 7) and np.array_equal(M[2, 1], ricimaf.mass_matrix(p, q[2, 1]))
    assert isinstance(ricimaf.kinetic_energy(p, q[0, 0], q[0, 1]), float)
    assert ricimaf.mass_matrix(p, np.zeros((0, 7))).shape == (0, 7, 7)


def test_layouts_and_dtypes(p):
    wide = rng.normal(size=(10, 14))
    q = wide[:, ::2]  # not contiguous
    assert not q.flags["C_CONTIGUOUS"]
    expected = ricimaf.constraint_matrix(p, np.ascontiguousarray(q))
    assert np.array_equal(ricimaf.constraint_matrix(p, q), expected)
    assert np.array_equal(ricimaf.constraint_matrix(p, np.asfortranarray(q)), expected)
    ints = np.arange(14).reshape(2, 7)
    assert np.array_equal(ricimaf.mass_matrix(p, ints), ricimaf.mass_matrix(p, ints.astype(float)))
    assert np.array_equal(ricimaf.mass_matrix(p, ints.astype(np.float32)), ricimaf.mass_matrix(p, ints.astype(float)))
    assert np.array_equal(ricimaf.mass_matrix(p, ints.tolist()), ricimaf.mass_matrix(p, ints.astype(float)))


@pytest.mark.parametrize("bad,error,match", [
    (np.zeros(6), ValueError, r"q must have shape \(\.\.\., 7\); got \(6,\)"),
    (np.zeros((3, 7, 1)), ValueError, r"got \(3, 7, 1\)"),
    (np.zeros((2, 7), dtype=complex), TypeError, "dtype complex128"),
    (np.array([["a"] * 7]), TypeError, "dtype <U1"),
    (np.zeros((2, 7), dtype=bool), TypeError, "dtype bool"),
    ([1, 2, None, 4, 5, 6, 7], TypeError, "q has dtype object"),
    (None, TypeError, "q is None"),
    ("1234567", TypeError, "dtype <U7"),
])
def test_bad_arrays(p, bad, error, match):
    with pytest.raises(error, match=match):
        ricimaf.mass_matrix(p, bad)


def test_batch_mismatch_and_nan(p):
    with pytest.raises(ValueError, match=r"eta has the batch shape \(4,\) and q \(3,\)"):
        ricimaf.coordinate_rates(p, np.zeros((3, 7)), np.zeros((4, 2)))
    q = np.full((2, 7), np.nan)
    out = ricimaf.reduced_dynamics(p, q, np.full((2, 2), np.nan), [0.0, 0.0])
    assert out.shape == (2, 2) and np.all(np.isnan(out))
    normal, grip = ricimaf.contact_loads(p, q, np.full(5, np.nan))
    assert np.all(np.isnan(normal))
    with pytest.raises(TypeError):
        ricimaf.mass_matrix({"geometry": {}}, np.zeros(7))


# --- the stepper motor law (docs/model.md section 13), written from its text ----------------------

def amplitude(p, omega_m):
    """T_0(omega_m) by docs/model.md section 13: K_m I at the peak current while the supply covers
    (N_r w L I)^2 + (R I + K_m w)^2 <= V_s^2, else K_m times the positive root I(w)."""
    g = lambda k: p["stepper." + k]
    K = g("holding_torque") / (math.sqrt(2) * g("rated_current"))
    I, R, L, V, Nr = math.sqrt(2) * g("run_current"), g("phase_resistance"), g("phase_inductance"), \
        g("supply_voltage"), g("rotor_teeth")
    out = []
    for w in np.abs(np.atleast_1d(omega_m)):
        if (Nr * w * L * I) ** 2 + (R * I + K * w) ** 2 <= V ** 2:
            out.append(K * I)
        elif K * w >= V:
            out.append(0.0)
        else:
            a, b, c = (Nr * w * L) ** 2 + R ** 2, 2 * R * K * w, (K * w) ** 2 - V ** 2
            out.append(K * (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a))
    return np.array(out)


def test_stepper_torque_law(p):
    N, Nr, Td, bm = p["motor.gear_ratio"], p["stepper.rotor_teeth"], p["stepper.detent_torque"], p["stepper.damping"]
    theta_cmd = rng.normal(size=200)
    theta = theta_cmd + rng.normal(scale=0.02, size=200)
    thetadot = rng.uniform(-60, 60, size=200)  # across the voltage-limit onset (35.7 rad/s at N = 1)
    omega_m = N * thetadot
    T0 = amplitude(p, omega_m)
    np.testing.assert_allclose(ricimaf.stepper_amplitude(p, omega_m), T0, rtol=1e-12, atol=1e-15)
    delta = Nr * N * (theta_cmd - theta)
    expected = N * (T0 * np.sin(delta) - Td * np.sin(4 * Nr * N * theta) - bm * N * thetadot)
    tau = ricimaf.stepper_wheel_torque(p, theta_cmd, theta, thetadot)
    np.testing.assert_allclose(tau, expected, rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(ricimaf.stepper_load_angle(p, theta_cmd, theta), delta, rtol=1e-14)
    np.testing.assert_allclose(ricimaf.stepper_wheel_torque_limit(p, thetadot), N * T0, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(ricimaf.stepper_pullout_torque(p, omega_m), T0 - bm * np.abs(omega_m), rtol=1e-12,
                               atol=1e-15)
    np.testing.assert_allclose(ricimaf.stepper_motor_torque(p, delta, N * theta, omega_m), expected / N, rtol=1e-10,
                               atol=1e-13)
    # the derivatives against central differences
    t, d_theta, d_rate, d_cmd = ricimaf.stepper_wheel_torque(p, theta_cmd, theta, thetadot, derivatives=True)
    h = 1e-7
    f = lambda c, x, v: ricimaf.stepper_wheel_torque(p, c, x, v)
    np.testing.assert_allclose(d_theta, (f(theta_cmd, theta + h, thetadot) - f(theta_cmd, theta - h, thetadot)) / (2 * h),
                               rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(d_cmd, (f(theta_cmd + h, theta, thetadot) - f(theta_cmd - h, theta, thetadot)) / (2 * h),
                               rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(d_rate, (f(theta_cmd, theta, thetadot + h) - f(theta_cmd, theta, thetadot - h)) / (2 * h),
                               rtol=1e-4, atol=1e-6)


def test_stepper_steps_margins_and_curve(p):
    delta = np.array([0.0, 3.0, np.pi, -np.pi, 2 * np.pi + 0.1, -7.0])
    steps = ricimaf.stepper_lost_steps(delta)
    assert steps.dtype == np.int64
    assert steps.tolist() == [0, 0, 4, -4, 4, -4]  # 4 round(delta / 2 pi), half away from zero
    np.testing.assert_allclose(ricimaf.stepper_torque_margin(delta), 1 - np.abs(np.sin(delta)), atol=1e-15)
    # a NaN load angle has no count (ValueError; it was 0): test_hardening.py
    const = ricimaf.stepper_constants(p)
    assert math.isclose(const["voltage_limit_onset"], 35.708, rel_tol=1e-4)  # docs/model.md / the reference README
    curve = ricimaf.pullout_curve(p, 40)
    assert len(curve["torque_motor"]) == 41 and curve["torque_motor"][-1] == 0.0
    assert const["voltage_limit_onset"] in set(curve["wheel_rate"] * p["motor.gear_ratio"])
    margin = ricimaf.stepper_steady_torque_margin(p, [0.1, 1.0], [5.0, 5.0])
    assert margin[0] > 0 > margin[1]
    no_stepper = ricimaf.Params()
    no_stepper.has_stepper = False
    with pytest.raises(ValueError, match="no stepper"):
        ricimaf.stepper_wheel_torque(no_stepper, 0.0, 0.0, 0.0)
