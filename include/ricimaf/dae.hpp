/// \file dae.hpp
/// \brief The index-reduced DAE of docs/model.md section 8: residual, its analytic Jacobian and
///        consistent initial values. Eigen only (the IDA wrapper in ricimaf/ida/ calls these).
///
/// Unknowns y = (q, v, lambda) (7 + 7 + 5 = 19); residual F(t, y, ydot) = 0:
///
///     F_q      = qdot - v
///     F_v      = M(q) vdot + c(q, v) - B tau(t) - A(q)^T lambda + D v
///     F_lambda = A(q) vdot + Adot(q, v) v + alpha A(q) v
///
/// All three are evaluated through the body quasi-velocity nu = R v and a = R vdot
/// (constraints.hpp): F_v = R^T E with E = M_b (a + rho(nu)) + g(sigma, nu) + D nu - B tau
/// - A_b^T lambda, and F_lambda = A_b (a + rho + alpha nu) + sigmadot dA_b/dsigma nu.
#pragma once

#include "ricimaf/dynamics.hpp"

namespace ricimaf {

/// Size and layout of the DAE unknowns: q at 0, v at 7, lambda at 14.
enum : int { NY = 19, IQ = 0, IV = 7, ILAMBDA = 14 };

/// Fixed-size NY-vector of S.
template <typename S>
using DaeVector = Eigen::Matrix<S, NY, 1>;
/// Fixed-size NY x NY matrix of S.
template <typename S>
using DaeMatrix = Eigen::Matrix<S, NY, NY>;

namespace detail {
/// E = M_b (a + rho) + g(sigma, nu) + D nu - A_b^T lambda - B tau (7) [N, N m]: the equations of
/// motion in the body quasi-velocity (docs/model.md section 7; F_v = R^T E), from arho = a + rho(nu)
/// and the body momentum p = M_b nu. Shared by dae_residual() and dae_jacobian_to().
template <typename Scalar>
Vector7<Scalar> body_force_balance(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                   const Vector7<Scalar> &nu, const Vector7<Scalar> &arho,
                                   const Vector7<Scalar> &p, const Vector5<Scalar> &lambda,
                                   const Vector2<Scalar> &tau) {
  Vector7<Scalar> E = body_mass_times(model, sc, arho) + body_bias_from_momentum(model, sc, nu, p) +
                      damping_forces(model, nu) - body_constraint_transpose_times(model, sc, lambda);
  E[coord::THETA_R] -= tau[0];
  E[coord::THETA_L] -= tau[1];
  return E;
}
} // namespace detail

/// F(t, y, ydot) (19) of docs/model.md section 8 for the wheel-torque input tau(t, q, v) (input.hpp)
/// at time t [s] and Baumgarte damping alpha >= 0 [1/s]. Rows: [m/s, rad/s] for F_q, [N, N m] for
/// F_v, [m/s^2] for F_lambda.
template <typename Scalar, typename D1, typename D2, typename Input>
DaeVector<Scalar> dae_residual(const ModelTpl<Scalar> &model, Scalar t, const Eigen::MatrixBase<D1> &y,
                               const Eigen::MatrixBase<D2> &ydot, const Input &input,
                               Scalar alpha = Scalar(0)) {
  const SinCos<Scalar> heading{Scalar(y[IQ + coord::PSI])}, sc{Scalar(y[IQ + coord::SIGMA])};
  const Vector7<Scalar> v = y.template segment<7>(IV);
  const Vector5<Scalar> lambda = y.template segment<5>(ILAMBDA);
  const Vector7<Scalar> nu = to_body(heading, v);
  const Vector2<Scalar> tau = input.torque(t, Vector7<Scalar>(y.template segment<7>(IQ)), v);
  Vector7<Scalar> a = to_body(heading, ydot.template segment<7>(IV));
  a[body::U] += nu[body::OMEGA] * nu[body::W]; // a + rho(nu)
  a[body::W] -= nu[body::OMEGA] * nu[body::U];
  const Vector7<Scalar> E =
      detail::body_force_balance(model, sc, nu, a, body_mass_times(model, sc, nu), lambda, tau);
  DaeVector<Scalar> F;
  F.template segment<7>(IQ) = ydot.template segment<7>(IQ) - v;
  F.template segment<7>(IV) = to_world(heading, E);
  F.template segment<5>(ILAMBDA) = body_constraint_times(model, sc, Vector7<Scalar>(a + alpha * nu)) +
                                   nu[coord::SIGMA] * body_constraint_dsigma_times(model, sc, nu);
  return F;
}

/// F(y, ydot) (19) for wheel torques tau [N m] held constant.
template <typename Scalar, typename D1, typename D2>
DaeVector<Scalar> dae_residual(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                               const Eigen::MatrixBase<D2> &ydot, const Vector2<Scalar> &tau,
                               Scalar alpha = Scalar(0)) {
  return dae_residual(model, Scalar(0), y, ydot, ConstantTorqueTpl<Scalar>(tau), alpha);
}

/// Writes dF/dy + cj dF/dydot (19x19) into J (every entry), the iteration matrix IDA asks for (analytic;
/// tested against central finite differences), for torques that do not depend on the state (F is
/// affine in tau, so J takes none; the overload with an input adds d tau / d(q, v)).
///
/// With P the (x, y) block [[0, 1], [-1, 0]] (dR/dpsi = P R, so dnu/dpsi = P nu, da/dpsi = P a) and
/// Drho = drho/dnu:
///   dF_v/dpsi = R^T (P^T E + M_b (P a + Drho P nu) + dg/dnu P nu), dF_v/dsigma = R^T (M_b' (a + rho)
///   + dg/dsigma - A_b'^T lambda), dF_v/dv = R^T (M_b Drho + dg/dnu + D) R, dF_v/dvdot = M,
///   dF_v/dlambda = -A^T; F_lambda likewise with A_b in place of M_b.
///
/// Only b = (u, w, omega, sigmadot) couple: M_b, its sigma derivatives, g and rho involve the
/// three wheel angles' rates through nothing but constant diagonal terms (J_w, J_c, the damping)
/// and constant columns of A_b. So the blocks are formed on b (4x4, 5x4) and the wheel-angle
/// entries written directly; J is zeroed once and the nonzeros scattered into it.
template <typename Scalar, typename D1, typename D2, typename DJ>
void dae_jacobian_to(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                     const Eigen::MatrixBase<D2> &ydot, Scalar cj, Scalar alpha, Eigen::MatrixBase<DJ> &J) {
  static_assert(int(DJ::RowsAtCompileTime) == int(NY) && int(DJ::ColsAtCompileTime) == int(NY),
                "J must be 19x19");
  using Vector4 = ricimaf::Vector4<Scalar>;
  using Matrix4 = ricimaf::Matrix4<Scalar>;
  using Matrix5x4 = ricimaf::Matrix5x4<Scalar>;
  const SinCos<Scalar> heading{Scalar(y[IQ + coord::PSI])}, sc{Scalar(y[IQ + coord::SIGMA])};
  const Scalar ch = heading.c, sh = heading.s;
  const Vector7<Scalar> v = y.template segment<7>(IV);
  const Vector5<Scalar> lambda = y.template segment<5>(ILAMBDA);
  const Vector7<Scalar> nu = to_body(heading, v);
  const Vector7<Scalar> a = to_body(heading, ydot.template segment<7>(IV));
  const Scalar u = nu[body::U], w = nu[body::W], om = nu[body::OMEGA], sd = nu[coord::SIGMA];
  const Vector4 nub(u, w, om, sd);
  const Vector4 arhob(a[body::U] + om * w, a[body::W] - om * u, a[body::OMEGA],
                      a[coord::SIGMA]); // a + rho(nu) on b

  // M_b, A_b and their first two sigma derivatives on b (slots of COUPLED)
  const Matrix4 Mb = body_mass_block(model, sc), M1 = body_mass_block(model, sc, 1),
                M2 = body_mass_block(model, sc, 2);
  const Matrix5x4 Ab = body_constraint_block(model, sc), Ab1 = body_constraint_block(model, sc, 1),
                  Ab2 = body_constraint_block(model, sc, 2);

  const Vector4 pm = Mb * nub, p1 = M1 * nub, p2 = M2 * nub; // momentum p = M_b nu and its sigma derivatives
  const Scalar pu = pm[0], pw = pm[1];

  // K becomes dE/dnu on b: sd dM_b/dsigma + d(g)/dnu, then M_b Drho, cj M_b and D
  Matrix4 K = sd * M1;
  K.col(3) += p1;
  K.row(0) += -om * Mb.row(1);
  K(0, 2) -= pw;
  K.row(1) += om * Mb.row(0);
  K(1, 2) += pu;
  K.row(2) += u * Mb.row(1) - w * Mb.row(0);
  K(2, 0) += pw;
  K(2, 1) -= pu;
  K.row(3) -= p1.transpose();
  // (Dg so far) applied to P nu = (w, -u, 0, ...), for the psi column
  const Vector4 dg_pnu = w * K.col(0) - u * K.col(1);
  Vector4 dg_dsigma = sd * p2;
  dg_dsigma[0] += -om * p1[1];
  dg_dsigma[1] += om * p1[0];
  dg_dsigma[2] += u * p1[1] - w * p1[0];
  dg_dsigma[3] += -Scalar(0.5) * nub.dot(p2);

  // the u and w rows of E = M_b (a + rho) + g - A_b^T lambda (D nu and B tau have none), with
  // g_u = sd p1_u - om p_w, g_w = sd p1_w + om p_u (body_bias_from_momentum())
  const Vector4 mb_arho = Mb * arhob;
  const Scalar E_u = mb_arho[0] + sd * p1[0] - om * pw - Ab.col(0).dot(lambda);
  const Scalar E_w = mb_arho[1] + sd * p1[1] + om * pu - Ab.col(1).dot(lambda);
  // P a + Drho P nu = (a_w - om u, -a_u - om w, 0, ...)
  const Scalar y_u = a[body::W] - om * u, y_w = -a[body::U] - om * w;
  Vector4 col_psi = y_u * Mb.col(0) + y_w * Mb.col(1) + dg_pnu; // dE/dpsi
  col_psi[0] -= E_w;                                            // + P^T E = (-E_w, E_u, 0, ...)
  col_psi[1] += E_u;
  Vector4 col_sigma = M1 * arhob + dg_dsigma - Ab1.transpose() * lambda; // dE/dsigma

  K.col(0) -= om * Mb.col(1); // K Drho
  K.col(1) += om * Mb.col(0);
  K.col(2) += w * Mb.col(0) - u * Mb.col(1);
  K += cj * Mb;
  K(3, 3) += model.c_s();

  // F_lambda = Ab (a + rho + alpha nu) + sd Ab1 nu
  const Vector5<Scalar> lam_psi =
      (y_u + alpha * w) * Ab.col(0) + (y_w - alpha * u) * Ab.col(1) + sd * (w * Ab1.col(0) - u * Ab1.col(1));
  const Vector5<Scalar> lam_sigma = Ab1 * (arhob + alpha * nub) + sd * (Ab2 * nub);
  Matrix5x4 L = (alpha + cj) * Ab + sd * Ab1;
  L.col(0) -= om * Ab.col(1);
  L.col(1) += om * Ab.col(0);
  L.col(2) += w * Ab.col(0) - u * Ab.col(1);
  L.col(3) += Ab1 * nub;

  // R^T X mixes the first two slots of a column, X R the first two columns
  auto rot = [ch, sh](Scalar &x0, Scalar &x1) {
    const Scalar t0 = x0, t1 = x1;
    x0 = ch * t0 - sh * t1;
    x1 = sh * t0 + ch * t1;
  };
  rot(col_psi[0], col_psi[1]);
  rot(col_sigma[0], col_sigma[1]);
  for (int j = 0; j < 4; ++j)
    rot(K(0, j), K(1, j));
  for (int i = 0; i < 4; ++i)
    rot(K(i, 0), K(i, 1));
  for (int i = 0; i < NC; ++i)
    rot(L(i, 0), L(i, 1));

  J.setZero();
  for (int k = 0; k < NQ; ++k) { // F_q = qdot - v
    J(IQ + k, IQ + k) = cj;
    J(IQ + k, IV + k) = Scalar(-1);
  }
  for (int i = 0; i < 4; ++i) {
    J(IV + COUPLED[i], IQ + coord::PSI) = col_psi[i];
    J(IV + COUPLED[i], IQ + coord::SIGMA) = col_sigma[i];
    for (int j = 0; j < 4; ++j)
      J(IV + COUPLED[i], IV + COUPLED[j]) = K(i, j);
  }
  J(IV + coord::THETA_R, IV + coord::THETA_R) = cj * model.j_wheel() + model.c_w();
  J(IV + coord::THETA_L, IV + coord::THETA_L) = cj * model.j_wheel() + model.c_w();
  J(IV + coord::THETA_C, IV + coord::THETA_C) = cj * model.j_caster();
  for (int k = 0; k < NC; ++k) { // dF_v/dlambda = -R^T A_b^T on b
    Scalar t0 = -Ab(k, 0), t1 = -Ab(k, 1);
    rot(t0, t1);
    J(IV + body::U, ILAMBDA + k) = t0;
    J(IV + body::W, ILAMBDA + k) = t1;
    J(IV + body::OMEGA, ILAMBDA + k) = -Ab(k, 2);
    J(IV + coord::SIGMA, ILAMBDA + k) = -Ab(k, 3);
  }
  // the wheel-angle columns of A_b: -r, -r, -r_c in the rolling rows
  J(IV + coord::THETA_R, ILAMBDA + RIGHT_ROLL) = model.r();
  J(IV + coord::THETA_L, ILAMBDA + LEFT_ROLL) = model.r();
  J(IV + coord::THETA_C, ILAMBDA + CASTER_ROLL) = model.rc();
  const Scalar ac = alpha + cj;
  for (int k = 0; k < NC; ++k) {
    J(ILAMBDA + k, IQ + coord::PSI) = lam_psi[k];
    J(ILAMBDA + k, IQ + coord::SIGMA) = lam_sigma[k];
    for (int j = 0; j < 4; ++j)
      J(ILAMBDA + k, IV + COUPLED[j]) = L(k, j);
  }
  J(ILAMBDA + RIGHT_ROLL, IV + coord::THETA_R) = -ac * model.r();
  J(ILAMBDA + LEFT_ROLL, IV + coord::THETA_L) = -ac * model.r();
  J(ILAMBDA + CASTER_ROLL, IV + coord::THETA_C) = -ac * model.rc();
}

/// J += the torque terms of an input whose torques depend on the state: F_v's theta_r and theta_l
/// rows hold -tau (the rotation R^T leaves them alone), so they gain -d tau / d(q, v) in the q and
/// v columns.
template <typename Scalar, typename DJ>
void add_input_jacobian(const InputJacobianTpl<Scalar> &dtau, Eigen::MatrixBase<DJ> &J) {
  for (int j = 0; j < NQ; ++j) {
    J(IV + coord::THETA_R, IQ + j) -= dtau(0, j);
    J(IV + coord::THETA_L, IQ + j) -= dtau(1, j);
    J(IV + coord::THETA_R, IV + j) -= dtau(0, NQ + j);
    J(IV + coord::THETA_L, IV + j) -= dtau(1, NQ + j);
  }
}

/// dF/dy + cj dF/dydot (19x19) into J for the wheel-torque input tau(t, q, v) (input.hpp) at
/// time t [s]: dae_jacobian_to() plus, when Input::kStateDependent, add_input_jacobian() of the
/// input's own Jacobian.
template <typename Scalar, typename D1, typename D2, typename Input, typename DJ>
void dae_jacobian_to(const ModelTpl<Scalar> &model, Scalar t, const Eigen::MatrixBase<D1> &y,
                     const Eigen::MatrixBase<D2> &ydot, Scalar cj, Scalar alpha, const Input &input,
                     Eigen::MatrixBase<DJ> &J) {
  dae_jacobian_to(model, y, ydot, cj, alpha, J);
  if constexpr (Input::kStateDependent) {
    InputJacobianTpl<Scalar> dtau;
    input.torque(t, Vector7<Scalar>(y.template segment<7>(IQ)), Vector7<Scalar>(y.template segment<7>(IV)),
                 &dtau);
    add_input_jacobian(dtau, J);
  }
}

/// dF/dy + cj dF/dydot (19x19), as dae_jacobian_to() (which writes into a given matrix, e.g. the
/// solver's, without a copy).
template <typename Scalar, typename D1, typename D2>
DaeMatrix<Scalar> dae_jacobian(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                               const Eigen::MatrixBase<D2> &ydot, Scalar cj, Scalar alpha = Scalar(0)) {
  DaeMatrix<Scalar> J;
  dae_jacobian_to(model, y, ydot, cj, alpha, J);
  return J;
}

/// Consistent initial values of the DAE (docs/model.md section 8) from a configuration q and wheel
/// rates eta: v = S(q) eta; etadot from the reduced dynamics, vdot = S etadot + Sdot eta
/// (admissible_acceleration()) and lambda from the inverse dynamics at that etadot; qdot = v.
/// Returns y and ydot. The same values as the KKT system of forward_dynamics_kkt() (the two
/// routes are tested against each other, test_dynamics), at a ninth of its cost (0.2 against
/// 1.8 us): an IDA run restarts from here at every sample of a discrete-time controller.
template <typename Scalar>
struct DaeInitialTpl {
  ///@{
  /// y = (q, v, lambda) [m, rad; m/s, rad/s; N] and ydot = (qdot, vdot, lambdadot) (lambdadot 0)
  DaeVector<Scalar> y, ydot;
  ///@}
};

/// The consistent initial values of DaeInitialTpl at coordinates q [m, rad], wheel rates eta
/// [rad/s] and wheel torques tau [N m] (docs/model.md section 8).
template <typename Scalar, typename D1, typename D2>
DaeInitialTpl<Scalar> dae_consistent_initial(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                             const Eigen::MatrixBase<D2> &eta, const Vector2<Scalar> &tau) {
  DaeInitialTpl<Scalar> init;
  const Vector7<Scalar> qv = q;
  const Vector2<Scalar> e = eta;
  const SinCos<Scalar> sc{Scalar(qv[coord::SIGMA])}, heading{Scalar(qv[coord::PSI])};
  const Vector7<Scalar> v = coordinate_rates(model, qv, e);
  const Vector2<Scalar> etadot = reduced_dynamics(model, sc, e, tau);
  init.y << qv, v, inverse_dynamics(model, sc, e, etadot).lambda;
  init.ydot.setZero();
  init.ydot.template segment<7>(IQ) = v;
  init.ydot.template segment<7>(IV) = admissible_acceleration(model, sc, heading, e, etadot);
  return init;
}

/// Consistent initial values at time t [s] for a wheel-torque input (input.hpp): as above with
/// tau = input.torque(t, q, S(q) eta).
template <typename Scalar, typename D1, typename D2, typename Input>
DaeInitialTpl<Scalar> dae_consistent_initial(const ModelTpl<Scalar> &model, Scalar t,
                                             const Eigen::MatrixBase<D1> &q, const Eigen::MatrixBase<D2> &eta,
                                             const Input &input) {
  const Vector7<Scalar> qv = q, v = coordinate_rates(model, qv, eta);
  return dae_consistent_initial(model, qv, eta, input.torque(t, qv, v));
}

} // namespace ricimaf
