#!/usr/bin/env python3
"""Numeric check of the convention mappings of docs/paper-mapping.md.

For random states it evaluates the paper's (corrected) formulas in the paper's own variables and
the library's formulas (MODEL.md sections 4-5, typed here from kinematics.hpp/constraints.hpp), and
checks that they agree under

  M1 (eq. 1-15):  (X_P, Y_P, psi_P) = (y, x, -psi), v_P = u, w_P = -omega, i = left, d = right
  M2 (eq. 16-29): (X_P, Y_P, psi_P) = (x, -y, -psi), i = left, d = right
  M3 (eq. 32-49): body axes (i, j, k) = (y_b, x_b, -z_b), psidot_P = -omega, a_lib = -a_P,
                  p_lib = -(a_P + b_P), sigma_lib = pi/2 - phi_P, thetadot_lo = thetadot_c,
                  caster radius r_c.

It also shows that the printed (uncorrected) forms fail. Pure Python; exit status 0 on success.
"""
import math
import random
import sys

r, l, d, rc = 0.04, 0.20, 0.02, 0.0125
fails = []

def close(a, b, what, tol=1e-12):
    if abs(a - b) > tol * (1 + abs(a) + abs(b)):
        fails.append(f"{what}: {a} vs {b}")

def lib_twist(thr, thl):
    return r * (thr + thl) / 2, r * (thr - thl) / l

random.seed(7)
for _ in range(200):
    psi = random.uniform(-math.pi, math.pi)
    thr, thl = random.uniform(-30, 30), random.uniform(-30, 30)
    u, om = lib_twist(thr, thl)
    xd, yd, psid = u * math.cos(psi), u * math.sin(psi), om      # library pose rate (J(psi))
    w = random.uniform(-1, 1)                                    # a lateral slip, for the constraints

    # ---- M1: eq. (5)/(6), (9), (11)-(15) ---------------------------------------------------
    XPd, YPd, psiP, psiPd = yd, xd, -psi, -psid
    vP, wP = u, -om
    ti, td = thl, thr
    close(XPd, -math.sin(psiP) * vP, "(5) row 1")
    close(YPd, math.cos(psiP) * vP, "(5) row 2")
    close(psiPd, wP, "(5) row 3")
    close(vP, -math.sin(psiP) * XPd + math.cos(psiP) * YPd, "(9) row 1")
    close(wP, psiPd, "(9) row 2")
    close(vP, r * (ti + td) / 2, "(11) corrected")
    close(wP, r * (ti - td) / l, "(12)")
    close(ti, (vP + wP * l / 2) / r, "(13) corrected, i")
    close(td, (vP - wP * l / 2) / r, "(13) corrected, d")
    # (15) corrected: [[-r/2 s, -r/2 s], [r/2 c, r/2 c], [r/l, -r/l]] (ti, td)
    close(XPd, -(r / 2) * math.sin(psiP) * (ti + td), "(15) row 1")
    close(YPd, (r / 2) * math.cos(psiP) * (ti + td), "(15) row 2")
    close(psiPd, (r / l) * ti - (r / l) * td, "(15) row 3")

    # ---- M2: eq. (20)-(26), (29) on an arbitrary (slipping) velocity ---------------------------
    xs, ys = u * math.cos(psi) - w * math.sin(psi), u * math.sin(psi) + w * math.cos(psi)
    tr2, tl2 = random.uniform(-30, 30), random.uniform(-30, 30)   # wheel rates not tied to (u, om)
    row1 = w
    row2 = u + (l / 2) * om - r * tr2
    row3 = u - (l / 2) * om - r * tl2
    XP, YP, pP, pPd = xs, -ys, -psi, -om
    ti2, td2 = tl2, tr2
    fwdP = XP * math.cos(pP) + YP * math.sin(pP)
    close(fwdP + (l / 2) * pPd - r * ti2, row3, "(20) = left rolling row")
    close(fwdP - (l / 2) * pPd - r * td2, row2, "(21) = right rolling row")
    close(-XP * math.sin(pP) + YP * math.cos(pP), -row1, "(22) = -(lateral row)")
    close(XP * math.sin(pP) - YP * math.cos(pP), row1, "(25) = lateral row")
    close(fwdP - (r / 2) * (ti2 + td2), (row2 + row3) / 2, "(26)/(29) row 2 corrected")
    close(pPd - (r / l) * (ti2 - td2), -(row2 - row3) / l, "(24)")

    # ---- M3: eq. (35), (40), (42)-(48) ------------------------------------------------------
    aP, bP = random.uniform(0.0, 0.05), random.uniform(0.0, 0.1)
    a_lib, p_lib = -aP, -(aP + bP)
    sigma = random.uniform(-math.pi, math.pi)
    phi = math.pi / 2 - sigma
    Dl, Sg = ti - td, ti + td                                  # paper's (thd_i - thd_d), (thd_i + thd_d)
    wc = (r / l) * Dl                                          # eq. (34)
    close(wc, -om, "(34) psidot_P = -omega")
    # (35): v_C = a wc i + (r/2) Sg j, with i = y_b, j = x_b  ->  (x_b, y_b) components
    vC = ((r / 2) * Sg, aP * wc)
    close(vC[0], u, "(35) forward")
    close(vC[1], a_lib * om, "(35) lateral = a_lib omega")
    # (40): Pdot = v_C + b wc i
    Pd = (vC[0], vC[1] + bP * wc)
    close(Pd[1], p_lib * om, "(40) lateral = p_lib omega")
    # (44): e3 = -sin(phi) i + cos(phi) j, f3 = -cos(phi) i - sin(phi) j
    e3 = (math.cos(phi), -math.sin(phi))
    f3 = (-math.sin(phi), -math.cos(phi))
    h = (math.cos(sigma), math.sin(sigma))
    n = (-math.sin(sigma), math.cos(sigma))
    close(e3[0], -n[0], "(44) e3 = -n"); close(e3[1], -n[1], "(44) e3 = -n")
    close(f3[0], -h[0], "(44) f3 = -h"); close(f3[1], -h[1], "(44) f3 = -h")
    # library caster kinematics (constraints.hpp::caster_swivel_rate, caster_wheel_rate)
    sig_dot = (-u * math.sin(sigma) + p_lib * om * math.cos(sigma)) / d - om
    thc_dot = (u * math.cos(sigma) + p_lib * om * math.sin(sigma)) / rc
    # (47) corrected: factor r/r_c
    th_lo = (r / rc) * ((aP + bP) / l * math.cos(phi) * Dl + 0.5 * math.sin(phi) * Sg)
    close(th_lo, thc_dot, "(47) corrected = thetadot_c")
    # (42) from (41): thd_lo = -(1/r_c) [v_C.f3 + b wc i.f3]
    dot = lambda x, y: x[0] * y[0] + x[1] * y[1]
    i_ax = (0.0, 1.0)
    close(-(dot(vC, f3) + bP * wc * dot(i_ax, f3)) / rc, thc_dot, "(42) with r_c")
    # (43) corrected: sigdot_P = (1/d)[v_C.e3 + b wc i.e3 - d wc]; library sigdot = -phidot
    phid = (dot(vC, e3) + bP * wc * dot(i_ax, e3) - d * wc) / d
    close(-phid, sig_dot, "(43) corrected")
    phid48 = -((r * (aP + bP)) / (d * l) * math.sin(phi) + r / l) * Dl + r / (2 * d) * Sg * math.cos(phi)
    close(-phid48, sig_dot, "(48) corrected")
    # caster yaw rate, the yaw part of (49) corrected: wc + phidot = -(omega + sigmadot)
    close(wc + phid48, -(om + sig_dot), "(49) yaw part")
    beta = (-u * math.sin(sigma) + p_lib * om * math.cos(sigma)) / d
    close(om + sig_dot, beta, "omega + sigmadot = (-u s + p omega c)/d")

# the printed forms must fail somewhere (a check that the checks can fail)
psi, thr, thl = 0.7, 3.0, 1.0
u, om = lib_twist(thr, thl)
printed14 = (thl - thr) * r / 4                      # printed (14): psidot = (thi - thd) r/4
printed_fails = abs(printed14 - (-om)) > 1e-9
sigma, aP, bP = 0.4, 0.02, 0.08
phi = math.pi / 2 - sigma
Dl, Sg = thl - thr, thl + thr
printed48 = -((r * (aP + bP)) / (d * l) * math.sin(phi) - r / l) * Dl + r / (2 * d) * Sg * math.cos(phi)
sig_dot = (-u * math.sin(sigma) - (aP + bP) * om * math.cos(sigma)) / d - om
printed_fails = printed_fails and abs(-printed48 - sig_dot) > 1e-9

if fails:
    print("FAILED:\n  " + "\n  ".join(fails[:20]))
print("printed (14) and (48) disagree with the library, as they should:", printed_fails)
ok = not fails and printed_fails
print("ALL MAPPING CHECKS PASS" if ok else "SOME CHECK FAILED")
sys.exit(0 if ok else 1)
