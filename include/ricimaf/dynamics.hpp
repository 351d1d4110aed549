/// \file dynamics.hpp
/// \brief Constrained Lagrangian dynamics (docs/model.md sections 6-7; the corrected paper eq. 50-74):
///        the kinetic energy body by body, M(q), c(q, qdot), B, D, the KKT forward dynamics,
///        the reduced dynamics on the wheel rates, the inverse dynamics and the power terms.
///
/// Derivation (docs/derivation.md). T depends on psi only through the rotation nu = R(psi) qdot
/// of the coordinate rates into the body quasi-velocity nu = (u, w, omega, thetadot_r,
/// thetadot_l, sigmadot, thetadot_c), and T = 1/2 nu^T M_b(sigma) nu with M_b of
/// body_mass_matrix(). Lagrange's equations in q are then equivalent to the Boltzmann-Hamel
/// equations in nu,
///
///     M_b nudot + g(sigma, nu) = B tau - D nu + A_b^T lambda,
///     g = sigmadot dM_b/dsigma nu + G,   G = (-omega p_w, omega p_u, u p_w - w p_u, 0, 0,
///                                             -1/2 nu^T dM_b/dsigma nu, 0),   p = M_b nu,
///
/// and the world-frame terms follow as M = R^T M_b R and c = R^T (M_b rho + g) with
/// rho = dR/dt qdot = omega (w, -u, 0, ..., 0).
#pragma once

#include <Eigen/LU>
#include <cmath>

#include "ricimaf/constraints.hpp"
#include "ricimaf/input.hpp"

namespace ricimaf {

/// M_b(sigma) on the coupled components b = (u, w, omega, sigmadot) (4x4, slot i is nu[COUPLED[i]]):
/// every entry of body_mass_matrix() but the wheel angles' constant diagonal. With k = m_cw d,
/// kp = m_cw d p and c, s = cos, sin sigma: M_uu = M_ww = m; M_{u,omega} = M_{u,sigma} = k s;
/// M_{w,omega} = m_c a + (m_f + m_cw) p - k c; M_{w,sigma} = -k c; M_{omega,omega} = I_c + m_c a^2
/// + m_w l^2/2 + 2 I_wd + m_f p^2 + I_f + I_cd + m_cw (p^2 + d^2) - 2 kp c; M_{omega,sigma} = I_f
/// + I_cd + m_cw d^2 - kp c; M_{sigma,sigma} = I_f + I_cd + m_cw d^2 (docs/model.md section 6).
/// \param model the robot.
/// \param sc    cos and sin of the caster angle sigma.
/// \param order 0 for the block of M_b, 1 or 2 for that of its first or second derivative in sigma.
template <typename Scalar>
EIGEN_ALWAYS_INLINE Matrix4<Scalar> body_mass_block(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                                    int order = 0) {
  const SinCos<Scalar> dn = sc.derivative(order);
  const Scalar c = dn.c, s = dn.s;
  // the constant parts, which the derivatives drop (selected, not multiplied by 0: folds away)
  const bool d0 = order == 0;
  const Scalar z = Scalar(0), m = d0 ? model.mass() : z, m_wo0 = d0 ? model.m_w_omega0() : z;
  const Scalar m_oo0 = d0 ? model.m_omega_omega0() : z, m_ss = d0 ? model.m_sigma_sigma() : z;
  const Scalar ks = model.k() * s, kc = model.k() * c, kpc = model.kp() * c;
  const Scalar m_wo = m_wo0 - kc, m_os = m_ss - kpc;
  Matrix4<Scalar> M; // symmetric; written entry by entry (Eigen's comma initialiser costs more here)
  M(0, 0) = M(1, 1) = m;
  M(0, 1) = M(1, 0) = z;
  M(0, 2) = M(2, 0) = M(0, 3) = M(3, 0) = ks;
  M(1, 2) = M(2, 1) = m_wo;
  M(1, 3) = M(3, 1) = -kc;
  M(2, 2) = m_oo0 - Scalar(2) * kpc;
  M(2, 3) = M(3, 2) = m_os;
  M(3, 3) = m_ss;
  return M;
}

/// M_b(sigma) (7x7), the mass matrix in the body quasi-velocity (docs/model.md section 6):
/// T = 1/2 nu^T M_b nu. The entries of body_mass_block() on b = (u, w, omega, sigmadot) and the
/// constant diagonal M_{theta_r,theta_r} = M_{theta_l,theta_l} = J_w + N^2 J_m, M_{theta_c,theta_c} = J_c.
/// \param model the robot.
/// \param sc    cos and sin of the caster angle sigma.
/// \param order 0 for M_b, 1 or 2 for its first or second derivative in sigma.
template <typename Scalar>
Matrix7<Scalar> body_mass_matrix(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc, int order = 0) {
  const Matrix4<Scalar> Mb = body_mass_block(model, sc, order);
  Matrix7<Scalar> M = Matrix7<Scalar>::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      M(COUPLED[i], COUPLED[j]) = Mb(i, j);
  if (order == 0) {
    M(coord::THETA_R, coord::THETA_R) = model.j_wheel();
    M(coord::THETA_L, coord::THETA_L) = model.j_wheel();
    M(coord::THETA_C, coord::THETA_C) = model.j_caster();
  }
  return M;
}

/// Overload on the angle sigma [rad].
template <typename Scalar>
Matrix7<Scalar> body_mass_matrix(const ModelTpl<Scalar> &model, Scalar sigma, int order = 0) {
  return body_mass_matrix(model, SinCos<Scalar>(sigma), order);
}

/// M_b(sigma) x (7) without forming M_b: the 12 nonzero entries of body_mass_matrix() applied to
/// x. The fast path of the dynamics (a dense 7x7 product costs four times as much).
template <typename Scalar, typename Derived>
Vector7<Scalar> body_mass_times(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                const Eigen::MatrixBase<Derived> &x) {
  const Scalar ks = model.k() * sc.s, kc = model.k() * sc.c;
  const Scalar m_wo = model.m_w_omega0() - kc;
  const Scalar m_oo = model.m_omega_omega0() - Scalar(2) * model.kp() * sc.c;
  const Scalar m_os = model.m_sigma_sigma() - model.kp() * sc.c;
  Vector7<Scalar> y;
  y[body::U] = model.mass() * x[body::U] + ks * (x[body::OMEGA] + x[coord::SIGMA]);
  y[body::W] = model.mass() * x[body::W] + m_wo * x[body::OMEGA] - kc * x[coord::SIGMA];
  y[body::OMEGA] = ks * x[body::U] + m_wo * x[body::W] + m_oo * x[body::OMEGA] + m_os * x[coord::SIGMA];
  y[coord::THETA_R] = model.j_wheel() * x[coord::THETA_R];
  y[coord::THETA_L] = model.j_wheel() * x[coord::THETA_L];
  y[coord::SIGMA] =
      ks * x[body::U] - kc * x[body::W] + m_os * x[body::OMEGA] + model.m_sigma_sigma() * x[coord::SIGMA];
  y[coord::THETA_C] = model.j_caster() * x[coord::THETA_C];
  return y;
}

/// d^n M_b / dsigma^n x (7), n = 1 or 2, without forming the matrix: only the caster entries of
/// body_mass_matrix() depend on sigma (M_{u,omega} = M_{u,sigma} = k s, M_{w,omega} = const - k c,
/// M_{w,sigma} = -k c, M_{omega,omega} = const - 2 k p c, M_{omega,sigma} = const - k p c).
template <typename Scalar, typename Derived>
Vector7<Scalar> body_mass_dsigma_times(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                       const Eigen::MatrixBase<Derived> &x, int order = 1) {
  // n-th derivatives of sin and cos
  const SinCos<Scalar> dn = sc.derivative(order);
  const Scalar ds = dn.s, dc = dn.c;
  const Scalar ks = model.k() * ds, kc = model.k() * dc, kpc = model.kp() * dc;
  Vector7<Scalar> y = Vector7<Scalar>::Zero();
  y[body::U] = ks * (x[body::OMEGA] + x[coord::SIGMA]);
  y[body::W] = -kc * (x[body::OMEGA] + x[coord::SIGMA]);
  y[body::OMEGA] =
      ks * x[body::U] - kc * x[body::W] - Scalar(2) * kpc * x[body::OMEGA] - kpc * x[coord::SIGMA];
  y[coord::SIGMA] = ks * x[body::U] - kc * x[body::W] - kpc * x[body::OMEGA];
  return y;
}

/// g(sigma, nu) (7) from the body momentum p = M_b nu: the velocity-product terms of the
/// Boltzmann-Hamel equations (file comment).
template <typename Scalar, typename D1, typename D2>
Vector7<Scalar> body_bias_from_momentum(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                        const Eigen::MatrixBase<D1> &nu, const Eigen::MatrixBase<D2> &p) {
  const Scalar c = sc.c, s = sc.s;
  const Scalar u = nu[body::U], w = nu[body::W], om = nu[body::OMEGA], sd = nu[coord::SIGMA];
  const Scalar beta = om + sd; // caster yaw rate
  // dM_b/dsigma nu, from the entries of body_mass_matrix(order = 1)
  const Scalar kcs = model.k() * (c * u + s * w);
  const Scalar d_u = model.k() * c * beta, d_w = model.k() * s * beta;
  const Scalar d_om = kcs + model.kp() * s * (Scalar(2) * om + sd);
  const Scalar d_sg = kcs + model.kp() * s * om;
  const Scalar pu = p[body::U], pw = p[body::W];
  Vector7<Scalar> g;
  g[body::U] = sd * d_u - om * pw;
  g[body::W] = sd * d_w + om * pu;
  g[body::OMEGA] = sd * d_om + u * pw - w * pu;
  g[coord::THETA_R] = Scalar(0);
  g[coord::THETA_L] = Scalar(0);
  // sigmadot dM_b/dsigma nu - dT/dsigma, dT/dsigma = 1/2 nu^T dM_b/dsigma nu
  g[coord::SIGMA] = sd * d_sg - Scalar(0.5) * (u * d_u + w * d_w + om * d_om + sd * d_sg);
  g[coord::THETA_C] = Scalar(0);
  return g;
}

/// g(sigma, nu) (7): the velocity-product terms of the Boltzmann-Hamel equations (file comment).
/// \param model the robot.
/// \param sc    cos and sin of the caster angle sigma.
/// \param nu    the body quasi-velocity (u, w, omega, thetadot_r, thetadot_l, sigmadot, thetadot_c) [m/s,
/// rad/s]. \param Mb body_mass_matrix(model, sigma), passed in so callers that have it do not rebuild it.
template <typename Scalar, typename Derived>
Vector7<Scalar> body_bias(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc, const Matrix7<Scalar> &Mb,
                          const Eigen::MatrixBase<Derived> &nu) {
  const Vector7<Scalar> nuv = nu;
  return body_bias_from_momentum(model, sc, nuv, Vector7<Scalar>(Mb * nuv));
}

/// Overload on the angle sigma [rad].
template <typename Scalar, typename Derived>
Vector7<Scalar> body_bias(const ModelTpl<Scalar> &model, Scalar sigma, const Matrix7<Scalar> &Mb,
                          const Eigen::MatrixBase<Derived> &nu) {
  return body_bias(model, SinCos<Scalar>(sigma), Mb, nu);
}

/// The kinetic energy of each body [J] (docs/model.md section 6), and their sum.
template <typename Scalar>
struct KineticEnergyTpl {
  Scalar chassis = Scalar(0);      ///< [J]
  Scalar right_wheel = Scalar(0);  ///< with the right motor's rotor
  Scalar left_wheel = Scalar(0);   ///< with the left motor's rotor
  Scalar fork = Scalar(0);         ///< the caster fork's [J]
  Scalar caster_wheel = Scalar(0); ///< the caster wheel's [J]
  /// T [J], the sum of the five bodies'.
  Scalar total() const { return chassis + right_wheel + left_wheel + fork + caster_wheel; }
};

/// T(q, qdot) body by body, straight from the body velocities of docs/model.md section 6 (no mass
/// matrix): the independent route that body_mass_matrix() is tested against.
template <typename Scalar, typename D1, typename D2>
KineticEnergyTpl<Scalar> kinetic_energy_bodies(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                               const Eigen::MatrixBase<D2> &qdot) {
  using std::cos;
  using std::sin;
  const auto &in = model.params().inertia;
  const Vector7<Scalar> nu = to_body(Scalar(q[coord::PSI]), qdot);
  const Scalar u = nu[body::U], w = nu[body::W], om = nu[body::OMEGA], half = Scalar(0.5);
  const Scalar hl = model.l() / Scalar(2);
  auto sq = [](Scalar x, Scalar y) { return x * x + y * y; };
  KineticEnergyTpl<Scalar> T;
  T.chassis = half * in.chassis_mass * sq(u, w + model.a() * om) + half * in.chassis_yaw_inertia * om * om;
  T.right_wheel = half * in.wheel_mass * sq(u + om * hl, w) +
                  half * model.j_wheel() * nu[coord::THETA_R] * nu[coord::THETA_R] +
                  half * in.wheel_yaw_inertia * om * om;
  T.left_wheel = half * in.wheel_mass * sq(u - om * hl, w) +
                 half * model.j_wheel() * nu[coord::THETA_L] * nu[coord::THETA_L] +
                 half * in.wheel_yaw_inertia * om * om;
  const Scalar beta = om + nu[coord::SIGMA];
  T.fork = half * in.fork_mass * sq(u, w + model.p() * om) + half * in.fork_yaw_inertia * beta * beta;
  // caster wheel centre O3 = P - d h: velocity (u, w + p omega) - d beta n, n = (-sin, cos)
  const Scalar c = cos(Scalar(q[coord::SIGMA])), s = sin(Scalar(q[coord::SIGMA]));
  const Scalar vx = u + model.d() * beta * s, vy = w + model.p() * om - model.d() * beta * c;
  T.caster_wheel = half * in.caster_wheel_mass * sq(vx, vy) +
                   half * model.j_caster() * nu[coord::THETA_C] * nu[coord::THETA_C] +
                   half * in.caster_wheel_yaw_inertia * beta * beta;
  return T;
}

/// T(q, qdot) = 1/2 qdot^T M(q) qdot [J].
template <typename Scalar, typename D1, typename D2>
Scalar kinetic_energy(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                      const Eigen::MatrixBase<D2> &qdot) {
  const Vector7<Scalar> nu = to_body(Scalar(q[coord::PSI]), qdot);
  return Scalar(0.5) * nu.dot(body_mass_matrix(model, Scalar(q[coord::SIGMA])) * nu);
}

/// M(q) (7x7) = d2T/dqdot2 (docs/model.md section 7), = R(psi)^T M_b(sigma) R(psi). Symmetric;
/// positive definite when every body has mass and inertia, semi-definite with a massless caster.
template <typename Scalar, typename Derived>
Matrix7<Scalar> mass_matrix(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<Derived> &q) {
  const Matrix7<Scalar> R = body_rotation(Scalar(q[coord::PSI]));
  return R.transpose() * body_mass_matrix(model, Scalar(q[coord::SIGMA])) * R;
}

/// c(q, qdot) (7) = Mdot qdot - dT/dq (docs/model.md section 7), = R^T (M_b rho + g).
template <typename Scalar, typename D1, typename D2>
Vector7<Scalar> bias_forces(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                            const Eigen::MatrixBase<D2> &qdot) {
  const Scalar psi = q[coord::PSI], sigma = q[coord::SIGMA];
  const Vector7<Scalar> nu = to_body(psi, qdot);
  const Matrix7<Scalar> Mb = body_mass_matrix(model, sigma);
  Vector7<Scalar> rho = Vector7<Scalar>::Zero();
  rho[body::U] = nu[body::OMEGA] * nu[body::W];
  rho[body::W] = -nu[body::OMEGA] * nu[body::U];
  return to_world(psi, Mb * rho + body_bias(model, sigma, Mb, nu));
}

/// B (7x2): the wheel torques tau = (tau_r, tau_l) [N m] act on the theta_r and theta_l rows
/// (docs/model.md section 7; the paper's eq. 74 lacks it, erratum 13).
template <typename Scalar>
Matrix7x2<Scalar> input_matrix() {
  Matrix7x2<Scalar> B = Matrix7x2<Scalar>::Zero();
  B(coord::THETA_R, 0) = Scalar(1);
  B(coord::THETA_L, 1) = Scalar(1);
  return B;
}

/// D (7x7, diagonal): c_w on theta_r and theta_l, c_s on sigma [N m s/rad] (docs/model.md section 7).
template <typename Scalar>
Matrix7<Scalar> damping_matrix(const ModelTpl<Scalar> &model) {
  Matrix7<Scalar> D = Matrix7<Scalar>::Zero();
  D(coord::THETA_R, coord::THETA_R) = model.c_w();
  D(coord::THETA_L, coord::THETA_L) = model.c_w();
  D(coord::SIGMA, coord::SIGMA) = model.c_s();
  return D;
}

/// D qdot (7) [N m]: the viscous friction torques (D does not touch the (x, y) rows, so the same
/// in world and body coordinates).
template <typename Scalar, typename Derived>
Vector7<Scalar> damping_forces(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<Derived> &qdot) {
  Vector7<Scalar> f = Vector7<Scalar>::Zero();
  f[coord::THETA_R] = model.c_w() * qdot[coord::THETA_R];
  f[coord::THETA_L] = model.c_w() * qdot[coord::THETA_L];
  f[coord::SIGMA] = model.c_s() * qdot[coord::SIGMA];
  return f;
}

/// Mechanical power delivered by the wheel torques [W]: tau_r thetadot_r + tau_l thetadot_l.
template <typename Scalar, typename Derived>
Scalar power_input(const Eigen::MatrixBase<Derived> &qdot, const Vector2<Scalar> &tau) {
  return tau[0] * qdot[coord::THETA_R] + tau[1] * qdot[coord::THETA_L];
}

/// Power dissipated by viscous friction [W]: qdot^T D qdot >= 0.
template <typename Scalar, typename Derived>
Scalar power_dissipated(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<Derived> &qdot) {
  return model.c_w() *
             (qdot[coord::THETA_R] * qdot[coord::THETA_R] + qdot[coord::THETA_L] * qdot[coord::THETA_L]) +
         model.c_s() * qdot[coord::SIGMA] * qdot[coord::SIGMA];
}

/// dT/dt [W] along a motion with rates qdot and accelerations qddot: with nu = R qdot and
/// nudot = R qddot + rho(nu), dT/dt = nu^T M_b nudot + 1/2 sigmadot nu^T dM_b/dsigma nu.
/// Equal to power_input() - power_dissipated() on every solution (docs/model.md section 7).
template <typename Scalar, typename D1, typename D2, typename D3>
Scalar kinetic_energy_rate(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                           const Eigen::MatrixBase<D2> &qdot, const Eigen::MatrixBase<D3> &qddot) {
  const SinCos<Scalar> heading{Scalar(q[coord::PSI])}, sc{Scalar(q[coord::SIGMA])};
  const Vector7<Scalar> nu = to_body(heading, qdot);
  Vector7<Scalar> nudot = to_body(heading, qddot);
  nudot[body::U] += nu[body::OMEGA] * nu[body::W];
  nudot[body::W] -= nu[body::OMEGA] * nu[body::U];
  return nu.dot(body_mass_times(model, sc, nudot)) +
         Scalar(0.5) * nu[coord::SIGMA] * nu.dot(body_mass_dsigma_times(model, sc, nu, 1));
}

/// Accelerations and multipliers of a forward-dynamics solve.
template <typename Scalar>
struct ForwardResultTpl {
  Vector7<Scalar> qddot;  ///< [m/s^2, rad/s^2]
  Vector5<Scalar> lambda; ///< floor forces [N], docs/model.md section 5 order
};
using ForwardResult = ForwardResultTpl<double>; ///< ForwardResultTpl in double

/// Forward dynamics by the KKT system of docs/model.md section 7 in world coordinates:
/// [[M, -A^T], [A, 0]] [qddot; lambda] = [B tau - D qdot - c; -Adot qdot]. A dense 12x12 LU
/// (fixed size, no heap); the cross-check route for reduced_dynamics().
/// \param model the robot.
/// \param q     the coordinates [m, rad].
/// \param qdot  the coordinate rates [m/s, rad/s]; must satisfy A(q) qdot = 0.
/// \param tau   the wheel torques (tau_r, tau_l) [N m].
template <typename Scalar, typename D1, typename D2>
ForwardResultTpl<Scalar> forward_dynamics_kkt(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                              const Eigen::MatrixBase<D2> &qdot, const Vector2<Scalar> &tau) {
  Eigen::Matrix<Scalar, 12, 12> K = Eigen::Matrix<Scalar, 12, 12>::Zero();
  const Matrix5x7<Scalar> A = constraint_matrix(model, q);
  K.template topLeftCorner<7, 7>() = mass_matrix(model, q);
  K.template topRightCorner<7, 5>() = -A.transpose();
  K.template bottomLeftCorner<5, 7>() = A;
  Eigen::Matrix<Scalar, 12, 1> rhs;
  rhs.template head<7>() =
      input_matrix<Scalar>() * tau - damping_forces(model, qdot) - bias_forces(model, q, qdot);
  rhs.template tail<5>() = -constraint_bias(model, q, qdot);
  const Eigen::Matrix<Scalar, 12, 1> sol = Eigen::PartialPivLU<Eigen::Matrix<Scalar, 12, 12>>(K).solve(rhs);
  return {sol.template head<7>(), sol.template tail<5>()};
}

/// Reduced dynamics (docs/model.md section 7): etadot [rad/s^2] from
/// (S^T M S) etadot + S^T (M Sdot eta + c + D S eta) = tau, evaluated in body terms
/// (S_b^T M_b S_b) etadot = tau - S_b^T (M_b sigmadot dS_b/dsigma eta + g + D nu). Depends on
/// sigma and eta alone: the right-hand side of the 9-state ODE (q, eta).
template <typename Scalar, typename D2>
Vector2<Scalar> reduced_dynamics(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                 const Eigen::MatrixBase<D2> &eta, const Vector2<Scalar> &tau) {
  // The same products as S_b^T M_b S_b etc., written out on the nonzero entries of S_b
  // (body_null_space_basis) and M_b (body_mass_matrix): w = 0 on admissible motion, the wheel rows
  // of S_b are the identity. ~110 flops and one sincos; tested against the KKT route.
  const Scalar c = sc.c, s = sc.s, hr = model.half_r(), rl = model.r_over_l();
  const Scalar pd = model.p() * model.inv_d(), prc = model.p() * model.inv_rc();
  // caster rows of S_b and of dS_b/dsigma, per wheel column (r: +, l: -)
  const Scalar hrd = hr * model.inv_d(), hrc = hr * model.inv_rc();
  const Scalar su = -s * hrd, so = pd * c * rl - rl;
  const Scalar cu = c * hrc, co = prc * s * rl;
  const Scalar dsu = -c * hrd, dso = -pd * s * rl;
  const Scalar dcu = -s * hrc, dco = prc * c * rl;
  const Scalar sg[2] = {su + so, su - so}, cw[2] = {cu + co, cu - co}, xo[2] = {rl, -rl};
  const Scalar er = eta[0], el = eta[1];
  const Scalar u = hr * (er + el), om = rl * (er - el);
  const Scalar sd = sg[0] * er + sg[1] * el; // sigmadot
  // sigmadot dS_b/dsigma eta: its sigma and theta_c entries
  const Scalar xs = sd * ((dsu + dso) * er + (dsu - dso) * el);
  const Scalar xc = sd * ((dcu + dco) * er + (dcu - dco) * el);
  // entries of M_b
  const Scalar ks = model.k() * s, kc = model.k() * c;
  const Scalar m_wo = model.m_w_omega0() - kc, m_oo = model.m_omega_omega0() - Scalar(2) * model.kp() * c;
  const Scalar m_os = model.m_sigma_sigma() - model.kp() * c, m_ss = model.m_sigma_sigma();
  // M_b S_b, column j: rows u, omega, sigma, theta_c (the w row does not meet S_b's zero w row)
  Scalar mu_[2], mo_[2], ms_[2], mc_[2];
  for (int j = 0; j < 2; ++j) {
    mu_[j] = model.mass() * hr + ks * (xo[j] + sg[j]);
    mo_[j] = ks * hr + m_oo * xo[j] + m_os * sg[j];
    ms_[j] = ks * hr + m_os * xo[j] + m_ss * sg[j];
    mc_[j] = model.j_caster() * cw[j];
  }
  Scalar H[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      H[i][j] = hr * mu_[j] + xo[i] * mo_[j] + sg[i] * ms_[j] + cw[i] * mc_[j] +
                (i == j ? model.j_wheel() : Scalar(0));
  // g (body_bias_from_momentum) with w = 0, and the damping
  const Scalar beta = om + sd;
  const Scalar pw = m_wo * om - kc * sd;
  const Scalar d_u = kc * beta, kcs = kc * u;
  const Scalar d_om = kcs + model.kp() * s * (Scalar(2) * om + sd), d_sg = kcs + model.kp() * s * om;
  const Scalar z_u = sd * d_u - om * pw;
  const Scalar z_om = sd * d_om + u * pw;
  const Scalar z_sg = sd * d_sg - Scalar(0.5) * (u * d_u + om * d_om + sd * d_sg) + model.c_s() * sd;
  const Scalar z_th[2] = {model.c_w() * er, model.c_w() * el};
  Scalar rhs[2];
  for (int j = 0; j < 2; ++j)
    rhs[j] = tau[j] - (ms_[j] * xs + mc_[j] * xc) - (hr * z_u + xo[j] * z_om + z_th[j] + sg[j] * z_sg);
  const Scalar det = H[0][0] * H[1][1] - H[0][1] * H[1][0]; // > 0: S^T M S is positive definite
  const Scalar inv_det = Scalar(1) / det;
  return Vector2<Scalar>((H[1][1] * rhs[0] - H[0][1] * rhs[1]) * inv_det,
                         (H[0][0] * rhs[1] - H[1][0] * rhs[0]) * inv_det);
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar, typename D2>
Vector2<Scalar> reduced_dynamics(const ModelTpl<Scalar> &model, Scalar sigma,
                                 const Eigen::MatrixBase<D2> &eta, const Vector2<Scalar> &tau) {
  return reduced_dynamics(model, SinCos<Scalar>(sigma), eta, tau);
}

/// The right-hand side of the 9-state reduced ODE x = (q, eta) (docs/model.md section 7) under a
/// wheel-torque input (input.hpp): (qdot, etadot) = (S(q) eta, reduced_dynamics(sigma, eta,
/// tau(t, q, qdot))), with one sincos of sigma and one of psi.
template <typename Scalar, typename Derived, typename Input>
Eigen::Matrix<Scalar, 9, 1> reduced_ode_rate(const ModelTpl<Scalar> &model, Scalar t,
                                             const Eigen::MatrixBase<Derived> &x, const Input &input) {
  const SinCos<Scalar> sc{Scalar(x[coord::SIGMA])}, heading{Scalar(x[coord::PSI])};
  const Vector2<Scalar> eta(x[7], x[8]);
  const TwistTpl<Scalar> tw = twist_from_wheel_rates(model, eta[0], eta[1]);
  Eigen::Matrix<Scalar, 9, 1> xd; // S(q) eta written out (coordinate_rates), sharing the sincos
  xd[coord::X] = tw.u * heading.c;
  xd[coord::Y] = tw.u * heading.s;
  xd[coord::PSI] = tw.omega;
  xd[coord::THETA_R] = eta[0];
  xd[coord::THETA_L] = eta[1];
  xd[coord::SIGMA] = caster_swivel_rate(model, sc, tw);
  xd[coord::THETA_C] = caster_wheel_rate(model, sc, tw);
  const Vector7<Scalar> q = x.template head<7>(), qdot = xd.template head<7>();
  xd.template tail<2>() = reduced_dynamics(model, sc, eta, input.torque(t, q, qdot));
  return xd;
}

/// The same for torques tau [N m] held constant.
template <typename Scalar, typename Derived>
Eigen::Matrix<Scalar, 9, 1> reduced_ode_rate(const ModelTpl<Scalar> &model,
                                             const Eigen::MatrixBase<Derived> &x,
                                             const Vector2<Scalar> &tau) {
  return reduced_ode_rate(model, Scalar(0), x, ConstantTorqueTpl<Scalar>(tau));
}

/// Overload on the full configuration (only q[coord::SIGMA] is used).
template <typename Scalar, typename D1, typename D2>
Vector2<Scalar> reduced_dynamics(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                 const Eigen::MatrixBase<D2> &eta, const Vector2<Scalar> &tau) {
  return reduced_dynamics(model, Scalar(q[coord::SIGMA]), eta, tau);
}

/// Torques and multipliers of an inverse-dynamics solve.
template <typename Scalar>
struct InverseResultTpl {
  Vector2<Scalar> tau;    ///< (tau_r, tau_l) [N m]
  Vector5<Scalar> lambda; ///< floor forces [N], docs/model.md section 5 order
  /// nudot = S_b etadot + sigmadot dS_b/dsigma eta [m/s^2, rad/s^2]: the body acceleration of the
  /// motion (body_to_world_acceleration() gives qddot), a by-product the rows reuse
  Vector7<Scalar> nudot;
};
using InverseResult = InverseResultTpl<double>; ///< InverseResultTpl in double

/// Inverse dynamics (docs/model.md section 7): the torques tau a motion (q, eta, etadot) needs, from the
/// reduced equation, and the floor forces lambda from the full one.
///
/// With nudot = S_b etadot + sigmadot dS_b/dsigma eta and f = M_b nudot + g + D nu, tau = S_b^T f
/// (S_b^T B = I, S_b^T A_b^T = 0) and A_b^T lambda = f - B tau. A_b has one column of its own per
/// multiplier but the first (theta_r, theta_l, theta_c and sigma carry -r, -r, -r_c, -d), so
/// lambda follows row by row, exactly: lambda_r = (tau_r - f_{theta_r}) / r, ... The remaining two
/// rows hold by the choice of tau.
template <typename Scalar, typename D2, typename D3>
InverseResultTpl<Scalar> inverse_dynamics(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                          const Eigen::MatrixBase<D2> &eta,
                                          const Eigen::MatrixBase<D3> &etadot) {
  const Matrix7x2<Scalar> Sb = body_null_space_basis(model, sc);
  const Vector7<Scalar> nu = Sb * eta;
  const Vector7<Scalar> nudot =
      Sb * etadot + nu[coord::SIGMA] * (body_null_space_basis_dsigma(model, sc) * eta);
  const Vector7<Scalar> f = body_mass_times(model, sc, nudot) +
                            body_bias_from_momentum(model, sc, nu, body_mass_times(model, sc, nu)) +
                            damping_forces(model, nu);
  InverseResultTpl<Scalar> out;
  out.tau = Sb.transpose() * f;
  out.nudot = nudot;
  const Scalar c = sc.c, s = sc.s;
  Vector5<Scalar> &lam = out.lambda;
  lam[RIGHT_ROLL] = (out.tau[0] - f[coord::THETA_R]) * model.inv_r();
  lam[LEFT_ROLL] = (out.tau[1] - f[coord::THETA_L]) * model.inv_r();
  lam[CASTER_ROLL] = -f[coord::THETA_C] * model.inv_rc();
  lam[CASTER_LATERAL] = -f[coord::SIGMA] * model.inv_d();
  lam[LATERAL] = f[body::W] - s * lam[CASTER_ROLL] - c * lam[CASTER_LATERAL];
  return out;
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar, typename D2, typename D3>
InverseResultTpl<Scalar> inverse_dynamics(const ModelTpl<Scalar> &model, Scalar sigma,
                                          const Eigen::MatrixBase<D2> &eta,
                                          const Eigen::MatrixBase<D3> &etadot) {
  return inverse_dynamics(model, SinCos<Scalar>(sigma), eta, etadot);
}

/// Overload on the full configuration (only q[coord::SIGMA] is used).
template <typename Scalar, typename D1, typename D2, typename D3>
InverseResultTpl<Scalar> inverse_dynamics(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                          const Eigen::MatrixBase<D2> &eta,
                                          const Eigen::MatrixBase<D3> &etadot) {
  return inverse_dynamics(model, Scalar(q[coord::SIGMA]), eta, etadot);
}

} // namespace ricimaf
