/// \file dae.hpp
/// \brief The index-reduced DAE of MODEL.md section 8: residual, its analytic Jacobian and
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

template <typename S>
using DaeVector = Eigen::Matrix<S, NY, 1>;
template <typename S>
using DaeMatrix = Eigen::Matrix<S, NY, NY>;

/// F(t, y, ydot) (19) of MODEL.md section 8 for the torques tau = tau(t) [N m] and Baumgarte
/// damping alpha >= 0 [1/s]. Rows: [m/s, rad/s] for F_q, [N, N m] for F_v, [m/s^2] for F_lambda.
template <typename Scalar, typename D1, typename D2>
DaeVector<Scalar> dae_residual(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                               const Eigen::MatrixBase<D2> &ydot, const Vector2<Scalar> &tau,
                               Scalar alpha = Scalar(0)) {
  using std::cos;
  using std::sin;
  const Scalar psi = y[IQ + PSI], sigma = y[IQ + SIGMA];
  const Vector7<Scalar> v = y.template segment<7>(IV);
  const Vector5<Scalar> lambda = y.template segment<5>(ILAMBDA);
  const SinCos<Scalar> heading(psi), sc(sigma);
  const Vector7<Scalar> nu = to_body(heading, v);
  Vector7<Scalar> a = to_body(heading, ydot.template segment<7>(IV));
  a[U] += nu[OMEGA] * nu[W]; // a + rho(nu)
  a[W] -= nu[OMEGA] * nu[U];
  Vector7<Scalar> E = body_mass_times(model, sc, a) +
                      body_bias_from_momentum(model, sc, nu, body_mass_times(model, sc, nu)) +
                      damping_forces(model, nu) - body_constraint_transpose_times(model, sc, lambda);
  E[THETA_R] -= tau[0];
  E[THETA_L] -= tau[1];
  DaeVector<Scalar> F;
  F.template segment<7>(IQ) = ydot.template segment<7>(IQ) - v;
  F.template segment<7>(IV) = to_world(heading, E);
  F.template segment<5>(ILAMBDA) = body_constraint_times(model, sc, Vector7<Scalar>(a + alpha * nu)) +
                                   nu[SIGMA] * body_constraint_dsigma_times(model, sc, nu);
  return F;
}

/// dF/dy + cj dF/dydot (19x19), the iteration matrix IDA asks for (analytic; tested against
/// central finite differences). Independent of tau.
///
/// With P the (x, y) block [[0, 1], [-1, 0]] (dR/dpsi = P R, so dnu/dpsi = P nu, da/dpsi = P a) and
/// Drho = drho/dnu:
///   dF_v/dpsi = R^T (P^T E + M_b (P a + Drho P nu) + dg/dnu P nu), dF_v/dsigma = R^T (M_b' (a + rho)
///   + dg/dsigma - A_b'^T lambda), dF_v/dv = R^T (M_b Drho + dg/dnu + D) R, dF_v/dvdot = M,
///   dF_v/dlambda = -A^T; F_lambda likewise with A_b in place of M_b.
template <typename Scalar, typename D1, typename D2>
DaeMatrix<Scalar> dae_jacobian(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                               const Eigen::MatrixBase<D2> &ydot, const Vector2<Scalar> &tau, Scalar cj,
                               Scalar alpha = Scalar(0)) {
  using std::cos;
  using std::sin;
  const Scalar psi = y[IQ + PSI], sigma = y[IQ + SIGMA];
  const Vector7<Scalar> v = y.template segment<7>(IV);
  const Vector5<Scalar> lambda = y.template segment<5>(ILAMBDA);
  const Matrix7<Scalar> R = body_rotation(psi);
  const Vector7<Scalar> nu = to_body(psi, v);
  const Vector7<Scalar> a = to_body(psi, ydot.template segment<7>(IV));
  const Scalar u = nu[U], w = nu[W], om = nu[OMEGA], sd = nu[SIGMA];

  Vector7<Scalar> rho = Vector7<Scalar>::Zero();
  rho[U] = om * w;
  rho[W] = -om * u;
  Matrix7<Scalar> Drho = Matrix7<Scalar>::Zero();
  Drho(U, W) = om;
  Drho(U, OMEGA) = w;
  Drho(W, U) = -om;
  Drho(W, OMEGA) = -u;
  auto P = [](const Vector7<Scalar> &x) { // P x: (w, -u, 0, ...)
    Vector7<Scalar> r = Vector7<Scalar>::Zero();
    r[U] = x[W];
    r[W] = -x[U];
    return r;
  };
  auto Pt = [](const Vector7<Scalar> &x) { // P^T x: (-w, u, 0, ...)
    Vector7<Scalar> r = Vector7<Scalar>::Zero();
    r[U] = -x[W];
    r[W] = x[U];
    return r;
  };

  const Matrix7<Scalar> Mb = body_mass_matrix(model, sigma);
  const Matrix7<Scalar> Mb1 = body_mass_matrix(model, sigma, 1);
  const Matrix7<Scalar> Mb2 = body_mass_matrix(model, sigma, 2);
  const Matrix5x7<Scalar> Ab = body_constraint_matrix(model, sigma);
  const Matrix5x7<Scalar> Ab1 = body_constraint_matrix_dsigma(model, sigma, 1);
  const Matrix5x7<Scalar> Ab2 = body_constraint_matrix_dsigma(model, sigma, 2);
  const Vector7<Scalar> pm = Mb * nu;  // body momentum p
  const Vector7<Scalar> p1 = Mb1 * nu; // dp/dsigma
  const Vector7<Scalar> p2 = Mb2 * nu;

  // g = sd Mb1 nu + G(p, nu); its derivatives in nu (7x7) and sigma (7)
  Matrix7<Scalar> Dg = sd * Mb1;
  Dg.col(SIGMA) += p1;
  Dg.row(U) += -om * Mb.row(W);
  Dg(U, OMEGA) += -pm[W];
  Dg.row(W) += om * Mb.row(U);
  Dg(W, OMEGA) += pm[U];
  Dg.row(OMEGA) += u * Mb.row(W) - w * Mb.row(U);
  Dg(OMEGA, U) += pm[W];
  Dg(OMEGA, W) += -pm[U];
  Dg.row(SIGMA) += -p1.transpose();
  Vector7<Scalar> dg_dsigma = sd * p2;
  dg_dsigma[U] += -om * p1[W];
  dg_dsigma[W] += om * p1[U];
  dg_dsigma[OMEGA] += u * p1[W] - w * p1[U];
  dg_dsigma[SIGMA] += -Scalar(0.5) * nu.dot(p2);

  const Vector7<Scalar> arho = a + rho;
  Vector7<Scalar> E =
      Mb * arho + body_bias(model, sigma, Mb, nu) + damping_forces(model, nu) - Ab.transpose() * lambda;
  E[THETA_R] -= tau[0];
  E[THETA_L] -= tau[1];
  const Matrix7<Scalar> D = damping_matrix(model);
  const Vector7<Scalar> Pnu = P(nu), Pa = P(a);

  DaeMatrix<Scalar> J = DaeMatrix<Scalar>::Zero();
  // F_q = qdot - v
  J.template block<7, 7>(IQ, IQ).diagonal().setConstant(cj);
  J.template block<7, 7>(IQ, IV).diagonal().setConstant(Scalar(-1));
  // F_v = R^T E
  const Vector7<Scalar> dE_dpsi = Mb * (Pa + Drho * Pnu) + Dg * Pnu;
  J.template block<7, 1>(IV, IQ + PSI) = to_world(psi, Vector7<Scalar>(Pt(E) + dE_dpsi));
  J.template block<7, 1>(IV, IQ + SIGMA) =
      to_world(psi, Vector7<Scalar>(Mb1 * arho + dg_dsigma - Ab1.transpose() * lambda));
  J.template block<7, 7>(IV, IV) = R.transpose() * ((Mb * Drho + Dg + D) * R + cj * (Mb * R));
  J.template block<7, 5>(IV, ILAMBDA) = -R.transpose() * Ab.transpose();
  // F_lambda = Ab (a + rho + alpha nu) + sd Ab1 nu
  const Vector5<Scalar> anu = Ab1 * nu;
  J.template block<5, 1>(ILAMBDA, IQ + PSI) = Ab * (Pa + Drho * Pnu + alpha * Pnu) + sd * (Ab1 * Pnu);
  J.template block<5, 1>(ILAMBDA, IQ + SIGMA) = Ab1 * (arho + alpha * nu) + sd * (Ab2 * nu);
  Matrix5x7<Scalar> dFl_dnu = Ab * (Drho + alpha * Matrix7<Scalar>::Identity()) + sd * Ab1;
  dFl_dnu.col(SIGMA) += anu;
  J.template block<5, 7>(ILAMBDA, IV) = (dFl_dnu + cj * Ab) * R;
  return J;
}

/// Consistent initial values of the DAE (MODEL.md section 8) from a configuration q and wheel
/// rates eta: v = S(q) eta; vdot and lambda from the KKT system of forward_dynamics_kkt();
/// qdot = v. Returns y and ydot.
template <typename Scalar>
struct DaeInitialTpl {
  DaeVector<Scalar> y, ydot;
};

template <typename Scalar, typename D1, typename D2>
DaeInitialTpl<Scalar> dae_consistent_initial(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                             const Eigen::MatrixBase<D2> &eta, const Vector2<Scalar> &tau) {
  DaeInitialTpl<Scalar> init;
  const Vector7<Scalar> v = coordinate_rates(model, q, eta);
  const ForwardResultTpl<Scalar> fw = forward_dynamics_kkt(model, q, v, tau);
  init.y << q, v, fw.lambda;
  init.ydot.setZero();
  init.ydot.template segment<7>(IQ) = v;
  init.ydot.template segment<7>(IV) = fw.qddot;
  return init;
}

} // namespace ricimaf
