#!/usr/bin/env python3
"""Independent check of the RICIMAF mass matrix and bias forces (docs/derivation.md).

Builds the kinetic energy body by body from world-frame positions (docs/model.md section 6), never
from the library's formulas, and then

1. prints M_b(sigma) = R(psi) M(q) R(psi)^T entry by entry, with M = d2T/dqdot2;
2. compares it with the entries typed from include/ricimaf/dynamics.hpp::body_mass_matrix;
3. compares c = d/dt(dT/dqdot) - dT/dq - M qddot (world-frame Lagrange) with the library's
   route c = R^T (M_b rho + g) of dynamics.hpp::bias_forces/body_bias, at random numeric points;
4. checks that A(q) S(q) = 0 for the docs/model.md section 5 rows and S;
5. checks the contact-point velocity components against the rows of A_b (constraints.hpp).

Run: python3 docs/tools/check_mass_matrix.py   (sympy >= 1.10; takes a few seconds)
Exit status 0 when every check passes.
"""
import random
import sys

import sympy as sp

t = sp.symbols("t")
names = ["x", "y", "psi", "th_r", "th_l", "sigma", "th_c"]
qf = [sp.Function(n)(t) for n in names]
x, y, psi, thr, thl, sig, thc = qf
qd_s = sp.symbols("xd yd psid thd_r thd_l sigmad thd_c")
qdd_s = sp.symbols("xdd ydd psidd thdd_r thdd_l sigmadd thdd_c")
q_s = sp.symbols("x_ y_ psi_ thr_ thl_ sigma_ thc_")

r, l, a, p, d, rc = sp.symbols("r l a p d r_c", positive=True)
m_c, I_c, m_w, J_w, I_wd, m_f, I_f, m_cw, J_c, I_cd, J_m, N = sp.symbols(
    "m_c I_c m_w J_w I_wd m_f I_f m_cw J_c I_cd J_m N", positive=True)

# --- geometry in the world frame (docs/model.md section 2) -------------------------------------
xb = sp.Matrix([sp.cos(psi), sp.sin(psi)])
yb = sp.Matrix([-sp.sin(psi), sp.cos(psi)])
O = sp.Matrix([x, y])
C = O + a * xb                       # chassis centre of mass
Wr = O - (l / 2) * yb                # right wheel centre
Wl = O + (l / 2) * yb                # left wheel centre
P = O + p * xb                       # swivel axis (fork centre of mass)
h = sp.cos(sig) * xb + sp.sin(sig) * yb
O3 = P - d * h                       # caster wheel centre

def v(pt):
    return pt.diff(t)

def half_m_v2(m, pt):
    vv = v(pt)
    return sp.Rational(1, 2) * m * (vv.T * vv)[0, 0]

psid, thrd, thld, sigd, thcd = psi.diff(t), thr.diff(t), thl.diff(t), sig.diff(t), thc.diff(t)
J_eff = J_w + N**2 * J_m             # wheel + rotor turning N times the wheel (relative to chassis)
T_bodies = {
    "chassis": half_m_v2(m_c, C) + sp.Rational(1, 2) * I_c * psid**2,
    "right_wheel": half_m_v2(m_w, Wr) + sp.Rational(1, 2) * (J_eff * thrd**2 + I_wd * psid**2),
    "left_wheel": half_m_v2(m_w, Wl) + sp.Rational(1, 2) * (J_eff * thld**2 + I_wd * psid**2),
    "fork": half_m_v2(m_f, P) + sp.Rational(1, 2) * I_f * (psid + sigd)**2,
    "caster_wheel": half_m_v2(m_cw, O3) + sp.Rational(1, 2) * (J_c * thcd**2 + I_cd * (psid + sigd)**2),
}
T = sum(T_bodies.values())

# replace q(t), qdot(t) by plain symbols
subs_d = {f.diff(t): s for f, s in zip(qf, qd_s)}
subs_q = {f: s for f, s in zip(qf, q_s)}
def plain(e):
    return e.subs(subs_d).subs(subs_q)

Tp = sp.expand(plain(T))
qd = sp.Matrix(qd_s)
M = sp.hessian(Tp, qd_s)

cps, sps = sp.cos(q_s[2]), sp.sin(q_s[2])
R = sp.eye(7)
R[0, 0], R[0, 1], R[1, 0], R[1, 1] = cps, sps, -sps, cps
Mb = sp.simplify(R * M * R.T)

# --- the library's M_b (typed from dynamics.hpp::body_mass_matrix and params.hpp::ModelTpl) --
s_, c_ = sp.sin(q_s[5]), sp.cos(q_s[5])
mass = m_c + 2 * m_w + m_f + m_cw
k = m_cw * d
kp = k * p
U, W, OM, TR, TL, SG, TC = range(7)
Mlib = sp.zeros(7, 7)
Mlib[U, U] = Mlib[W, W] = mass
Mlib[U, OM] = Mlib[OM, U] = k * s_
Mlib[U, SG] = Mlib[SG, U] = k * s_
Mlib[W, OM] = Mlib[OM, W] = m_c * a + (m_f + m_cw) * p - k * c_
Mlib[W, SG] = Mlib[SG, W] = -k * c_
m_oo0 = I_c + m_c * a**2 + m_w * l**2 / 2 + 2 * I_wd + m_f * p**2 + I_f + I_cd + m_cw * (p**2 + d**2)
m_ss = I_f + I_cd + m_cw * d**2
Mlib[OM, OM] = m_oo0 - 2 * kp * c_
Mlib[OM, SG] = Mlib[SG, OM] = m_ss - kp * c_
Mlib[SG, SG] = m_ss
Mlib[TR, TR] = Mlib[TL, TL] = J_eff
Mlib[TC, TC] = J_c

labels = ["u", "w", "omega", "thetadot_r", "thetadot_l", "sigmadot", "thetadot_c"]
ok = True
print("M_b(sigma) from the bodies (upper triangle, nonzero entries):")
for i in range(7):
    for j in range(i, 7):
        e = sp.factor_terms(sp.simplify(Mb[i, j]))
        if e != 0:
            print(f"  M_b[{labels[i]},{labels[j]}] = {e}")
        diff = sp.simplify(Mb[i, j] - Mlib[i, j])
        if diff != 0:
            ok = False
            print(f"  MISMATCH with body_mass_matrix at ({labels[i]},{labels[j]}): {diff}")
print("body_mass_matrix agrees entry by entry:", ok)

# per-body contributions (the trace used in docs/derivation.md)
print("\nPer-body contributions to M_b:")
for name, Tb in T_bodies.items():
    Mbb = sp.simplify(R * sp.hessian(sp.expand(plain(Tb)), qd_s) * R.T)
    ent = [f"[{labels[i]},{labels[j]}]={sp.factor_terms(sp.simplify(Mbb[i, j]))}"
           for i in range(7) for j in range(i, 7) if sp.simplify(Mbb[i, j]) != 0]
    print(f"  {name}: " + "; ".join(ent))

# --- bias forces: world-frame Lagrange vs R^T (M_b rho + g) ----------------------------------
dT_dqd = sp.Matrix([sp.diff(Tp, s) for s in qd_s])
dT_dq = sp.Matrix([sp.diff(Tp, s) for s in q_s])
# d/dt of dT/dqdot along (q, qd, qdd): chain rule over the plain symbols
ddt = lambda e: sum(sp.diff(e, qs) * qds for qs, qds in zip(q_s, qd_s)) + \
    sum(sp.diff(e, qds) * qdds for qds, qdds in zip(qd_s, qdd_s))
lag = sp.Matrix([ddt(dT_dqd[i]) for i in range(7)]) - dT_dq
c_lag = sp.expand(lag - M * sp.Matrix(qdd_s))        # must not contain qdd

def c_library(vals):
    """R^T (M_b rho + g), coded as in dynamics.hpp::bias_forces and body_bias, numerically."""
    num = lambda e: float(e.subs(vals))
    Mbn = sp.Matrix(Mlib.subs(vals)).evalf()
    ps, sg = vals[q_s[2]], vals[q_s[5]]
    cs, sn = float(sp.cos(ps)), float(sp.sin(ps))
    qdn = [vals[s] for s in qd_s]
    nu = [cs * qdn[0] + sn * qdn[1], -sn * qdn[0] + cs * qdn[1]] + qdn[2:]
    u, w, om, sd = nu[0], nu[1], nu[2], nu[5]
    cc, ss = float(sp.cos(sg)), float(sp.sin(sg))
    kk, kkp = num(k), num(kp)
    beta = om + sd
    # dM_b/dsigma nu, slots (u, w, omega, theta_r, theta_l, sigma, theta_c)
    dMnu = [kk * cc * beta, kk * ss * beta, kk * (cc * u + ss * w) + kkp * ss * (2 * om + sd),
            0.0, 0.0, kk * (cc * u + ss * w) + kkp * ss * om, 0.0]
    pm = [sum(float(Mbn[i, j]) * nu[j] for j in range(7)) for i in range(7)]
    g = [sd * e for e in dMnu]
    g[0] -= om * pm[1]
    g[1] += om * pm[0]
    g[2] += u * pm[1] - w * pm[0]
    g[5] -= 0.5 * sum(nu[i] * dMnu[i] for i in range(7))
    rho = [om * w, -om * u, 0, 0, 0, 0, 0]
    e = [sum(float(Mbn[i, j]) * rho[j] for j in range(7)) + g[i] for i in range(7)]
    world = [cs * e[0] - sn * e[1], sn * e[0] + cs * e[1]] + e[2:]
    return world

random.seed(1)
params = {r: 0.04, l: 0.20, a: 0.02, p: 0.10, d: 0.02, rc: 0.0125, m_c: 1.5, I_c: 0.012,
          m_w: 0.06, J_w: 4.8e-5, I_wd: 2.5e-5, m_f: 0.01, I_f: 1e-6, m_cw: 0.015, J_c: 1.17e-6,
          I_cd: 5.9e-7, J_m: 5.4e-6, N: 1.0}
worst = 0.0
assert all(c_lag[i].coeff(s) == 0 for i in range(7) for s in qdd_s)
for trial in range(5):
    vals = dict(params)
    for s in q_s:
        vals[s] = random.uniform(-3, 3)
    for s in qd_s:                       # arbitrary qdot: the identity holds off the constraints too
        vals[s] = random.uniform(-5, 5)
    if trial == 4:                       # and with p < 0 (rear caster), a < 0
        vals[p], vals[a] = -0.10, -0.02
    cl = [float(c_lag[i].subs(vals)) for i in range(7)]
    cb = c_library(vals)
    worst = max(worst, max(abs(x1 - x2) / (1 + abs(x1)) for x1, x2 in zip(cl, cb)))
print(f"\nbias forces: max relative difference Lagrange vs R^T(M_b rho + g) = {worst:.2e}")
ok = ok and worst < 1e-12

# --- constraints: contact-point velocities and A S = 0 ---------------------------------------
u_, w_, om_, sd_ = sp.symbols("u w omega sigmadot")
nu_s = sp.Matrix([u_, w_, om_, qd_s[3], qd_s[4], sd_, qd_s[6]])
sg = q_s[5]
cS, sS = sp.cos(sg), sp.sin(sg)
hB, nB = sp.Matrix([cS, sS]), sp.Matrix([-sS, cS])
vO = sp.Matrix([u_, w_])
perp = lambda rr: sp.Matrix([-rr[1], rr[0]])     # z x r
# contact-point velocity = centre velocity - (wheel radius) * spin * rolling direction
v_r = vO + om_ * perp(sp.Matrix([0, -l / 2])) - r * qd_s[3] * sp.Matrix([1, 0])
v_l = vO + om_ * perp(sp.Matrix([0, l / 2])) - r * qd_s[4] * sp.Matrix([1, 0])
v_3 = vO + om_ * perp(sp.Matrix([p, 0])) + (om_ + sd_) * perp(-d * hB) - rc * qd_s[6] * hB
rows = [v_r[1], v_r[0], v_l[0], (v_3.T * hB)[0], (v_3.T * nB)[0]]
Ab = sp.Matrix([[0, 1, 0, 0, 0, 0, 0],
                [1, 0, l / 2, -r, 0, 0, 0],
                [1, 0, -l / 2, 0, -r, 0, 0],
                [cS, sS, p * sS, 0, 0, 0, -rc],
                [-sS, cS, p * cS - d, 0, 0, -d, 0]])
row_ok = all(sp.simplify(rows[i] - (Ab.row(i) * nu_s)[0]) == 0 for i in range(5))
print("constraint rows = contact-point velocity components:", row_ok)
assert sp.simplify(v_l[1] - v_r[1]) == 0            # both driven wheels give the same lateral row
eta_r, eta_l = sp.symbols("eta_r eta_l")
uu, oo = r * (eta_r + eta_l) / 2, r * (eta_r - eta_l) / l
Sb_eta = sp.Matrix([uu, 0, oo, eta_r, eta_l, (-uu * sS + p * oo * cS) / d - oo, (uu * cS + p * oo * sS) / rc])
AS_ok = sp.simplify(Ab * Sb_eta) == sp.zeros(5, 1)
print("A_b S_b = 0:", AS_ok)
ok = ok and row_ok and AS_ok
print("\nALL CHECKS PASS" if ok else "\nSOME CHECK FAILED")
sys.exit(0 if ok else 1)
