#!/usr/bin/env python3
"""Symbolic check of the paper's own derivation steps that no library function implements.

docs/paper-mapping.md, section 3: errata 14, 16, 21, 24 and 25 are statements about how the
paper's equations follow (or fail to follow) from one another inside its Lagrangian section,
eq. (47)-(70). The convention mappings and every formula the library implements are checked by
ctest through the library's own functions (tests/test_paper_mapping.cpp); this script covers
the rest, in the paper's own variables:

  thd_i, thd_d  wheel rates (Delta = thd_i - thd_d, Sigma = thd_i + thd_d), psi the heading,
  (x_c, y_c) the chassis centre, a, b, l, r, m_c, M, I_r, I_rlo, I_c as in the paper.

The paper's procedure for (59)-(61) is the sum of the partial derivatives of k_T, k_R, k_C with
respect to all the rates (it collapses the gradient into a scalar, erratum 11); (59) and (60)
show it: their I_r Sigma and m_c r^2 Sigma are exactly what that sum gives. Run:
python3 docs/tools/check_paper_derivation.py (sympy); exit status 0 when every statement holds.
"""
import sys

import sympy as sp

t = sp.symbols("t")
psi = sp.Function("psi")(t)
thi, thd = sp.Function("theta_i")(t), sp.Function("theta_d")(t)
xc, yc = sp.Function("x_c")(t), sp.Function("y_c")(t)
x, y = sp.Function("x")(t), sp.Function("y")(t)
M, mc, r, l, a, b, d, Ir, Irlo, Ic = sp.symbols("M m_c r l a b d I_r I_rlo I_c", positive=True)
phi = sp.symbols("phi")

wi, wd = thi.diff(t), thd.diff(t)
ai, ad = wi.diff(t), wd.diff(t)
Dl, Sg = wi - wd, wi + wd
A = (a + b) / l
s, c = sp.sin(psi), sp.cos(psi)
psid = psi.diff(t)

failures = []


def holds(what, expr):
    ok = sp.simplify(sp.expand(expr)) == 0
    print(("ok     " if ok else "FAILED ") + what)
    if not ok:
        failures.append(what)


def sum_of_partials(expr, rates):
    return sp.expand(sum(sp.diff(expr, q) for q in rates))


# --- erratum 24: (56)'s caster bracket is the square of (47), with psi where (47) has phi ---------
thlo47 = A * sp.cos(phi) * Dl + sp.sin(phi) * Sg / 2
bracket56 = A**2 * c**2 * Dl**2 + s**2 * Sg**2 / 4 + A * s * c * Dl * Sg
holds("(56) caster bracket = (47)^2 with phi -> psi (erratum 24)",
      (thlo47**2).subs(phi, psi) - bracket56)

# --- erratum 16, (59): the procedure on (55) gives 2 M (xdot_c + ydot_c) + m_c r^2 Sigma -------
kT55 = M * (xc.diff(t)**2 + yc.diff(t)**2) + mc * r**2 * ((a / l)**2 * Dl**2 + Sg**2 / 4)
T1 = sum_of_partials(kT55, [xc.diff(t), yc.diff(t), wi, wd])
printed59 = 2 * (xc.diff(t) + yc.diff(t)) + mc * r**2 * Sg
holds("(59): the procedure on (55) gives 2 M (xdot_c + ydot_c) + m_c r^2 Sigma",
      T1 - (2 * M * (xc.diff(t) + yc.diff(t)) + mc * r**2 * Sg))
holds("(59) as printed lacks exactly the factor M on its first term (erratum 16)",
      (T1 - printed59) - 2 * (M - 1) * (xc.diff(t) + yc.diff(t)))

# --- erratum 16, (60), and (63): (63) follows from (56), the printed (60) has an extra term ------
kR56 = (Ir / 2 * ((wi**2 + wd**2) + 2 * (r / l)**2 * Dl**2) + Irlo / 2 * bracket56
        + r**2 / (2 * l**2) * Ic * Dl**2)
T2 = sum_of_partials(kR56, [wi, wd])
holds("(60): the procedure on (56) gives I_r Sigma + I_rlo [(1/2) sin^2 psi Sigma + A sin psi cos psi Delta]",
      T2 - (Ir * Sg + Irlo * (s**2 * Sg / 2 + A * s * c * Dl)))
printed60 = Ir * Sg + Irlo * (s**2 * Sg / 2 - A * s * c * Sg / 2 + A * s * c * Dl)
holds("(60) as printed has the extra term -(1/2) A sin psi cos psi Sigma (erratum 16)",
      printed60 - T2 + Irlo * A * s * c * Sg / 2)
printed63 = (Ir * (ai + ad) + Irlo * (A * s * c * (ai - ad) + s**2 * (ai + ad) / 2
                                      + A * (c**2 - s**2) * Dl * psid + s * c * Sg * psid))
holds("(63) is d/dt of the procedure's T_2, i.e. follows from (56)", T2.diff(t) - printed63)
extra = sp.expand(printed60.diff(t) - printed63)
ok = sp.simplify(extra) != 0
print(("ok     " if ok else "FAILED ") + "(63) is not d/dt of the printed (60): the difference is "
      + str(sp.factor(sp.simplify(extra))))
if not ok:
    failures.append("(63) vs printed (60)")

# --- erratum 25, (69): m_23, m_24 are (63)'s coefficients of thdd_i, thdd_d ---------------------
coef_i = sp.expand(printed63).coeff(ai)
coef_d = sp.expand(printed63).coeff(ad)
m23 = Ir + Irlo * (A * s * c + s**2 / 2)
m24 = -Ir + Irlo * (-A * s * c + s**2 / 2)
holds("(69) m_23 = (63)'s coefficient of thdd_i", coef_i - m23)
holds("(69) m_24 differs from (63)'s coefficient of thdd_d by exactly -2 I_r (erratum 25)",
      m24 - coef_d + 2 * Ir)

# --- erratum 16, (61): the procedure on (54) gives r/(2l), not r/l ------------------------------
kC54 = mc / 2 * (r / l) * Dl * (x.diff(t) * s - y.diff(t) * c)
T3 = sum_of_partials(kC54, [x.diff(t), y.diff(t), wi, wd])
printed61 = mc * (r / l) * ((s - c) * wi + (c - s) * wd)
holds("(61): the procedure on (54) gives m_c r/(2l) [(sin - cos) thd_i + (cos - sin) thd_d]",
      T3 - mc * r / (2 * l) * ((s - c) * wi + (c - s) * wd))
holds("(61) as printed is twice that (erratum 16)", printed61 - 2 * T3)
# m_33, m_34 of (70) against (61)'s coefficients of thd_i, thd_d (their time derivatives' thdd terms)
m33 = -mc * (r / l) * (c - s)
m34 = -mc * (r / l) * (c - s)
holds("(70) m_33 = (61)'s coefficient of thd_i", m33 - sp.expand(printed61).coeff(wi))
holds("(70) m_34 = minus (61)'s coefficient of thd_d (erratum 16: the signs contradict)",
      m34 + sp.expand(printed61).coeff(wd))

# --- erratum 25, (64): d/dt of (61) ---------------------------------------------------------------
printed64 = mc * (r / l) * ((s + c) * psid * wi + (s - c) * psid * wd + (s - c) * ai - (s + c) * ad)
diff64 = sp.expand(printed64 - printed61.diff(t))
holds("(64): its psidot thd_i term is d/dt of (61)'s", diff64.coeff(wi))
holds("(64): its thdd_i term is d/dt of (61)'s", diff64.coeff(ai))
holds("(64): its thd_d terms differ from d/dt of (61)'s by 2 m_c (r/l)(sin psi psidot thd_d - cos psi thdd_d)",
      diff64 - 2 * mc * (r / l) * (s * psid * wd - c * ad))

# --- erratum 21: the printed (49) is minus the printed (47) plus the printed (48) -----------------
sph, cph = sp.sin(phi), sp.cos(phi)
printed47 = A * cph * Dl + sph * Sg / 2
printed48 = -((r * (a + b)) / (d * l) * sph - r / l) * Dl + r / (2 * d) * Sg * cph
printed49 = (r / l - A * cph - r * (a + b) / (d * l) * sph) * Dl + (r / (2 * d) * cph - sph / 2) * Sg
holds("(49) = -(47) + (48), both as printed (a spin and a yaw rate added, w_c of (38) dropped; erratum 21)",
      printed49 - (-printed47 + printed48))

# --- erratum 14: with I_c about O, (51) + (52) count (1/2) m_c a^2 psidot^2 twice -----------------
u, w, om, Ic_C = sp.symbols("u w omega I_C")
vC2 = u**2 + (w + a * om)**2                       # chassis centre C at a along the axis
T_true = mc / 2 * vC2 + Ic_C / 2 * om**2           # Koenig about C
T_about_O = mc / 2 * (u**2 + w**2) + mc * a * om * w + (Ic_C + mc * a**2) / 2 * om**2
holds("the chassis energy about O uses I_c(O) = I_c(C) + m_c a^2", T_true - T_about_O)
T_paper = mc / 2 * vC2 + (Ic_C + mc * a**2) / 2 * om**2  # (51) at v_C, (52) with I_c about O
holds("(51) + (52) with the paper's I_c exceed the energy by (1/2) m_c a^2 omega^2 (erratum 14)",
      T_paper - T_true - mc * a**2 * om**2 / 2)

if failures:
    print(f"{len(failures)} statement(s) FAILED")
    sys.exit(1)
print("every statement holds")
