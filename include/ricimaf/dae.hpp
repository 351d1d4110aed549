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

namespace detail {
/// E = M_b (a + rho) + g(sigma, nu) + D nu - A_b^T lambda - B tau (7) [N, N m]: the equations of
/// motion in the body quasi-velocity (MODEL.md section 7; F_v = R^T E), from arho = a + rho(nu)
/// and the body momentum p = M_b nu. Shared by dae_residual() and dae_jacobian_to().
template <typename Scalar>
Vector7<Scalar> body_force_balance(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                   const Vector7<Scalar> &nu, const Vector7<Scalar> &arho,
                                   const Vector7<Scalar> &p, const Vector5<Scalar> &lambda,
                                   const Vector2<Scalar> &tau) {
  Vector7<Scalar> E = body_mass_times(model, sc, arho) + body_bias_from_momentum(model, sc, nu, p) +
                      damping_forces(model, nu) - body_constraint_transpose_times(model, sc, lambda);
  E[THETA_R] -= tau[0];
  E[THETA_L] -= tau[1];
  return E;
}
} // namespace detail

/// F(t, y, ydot) (19) of MODEL.md section 8 for the torques tau = tau(t) [N m] and Baumgarte
/// damping alpha >= 0 [1/s]. Rows: [m/s, rad/s] for F_q, [N, N m] for F_v, [m/s^2] for F_lambda.
template <typename Scalar, typename D1, typename D2>
DaeVector<Scalar> dae_residual(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                               const Eigen::MatrixBase<D2> &ydot, const Vector2<Scalar> &tau,
                               Scalar alpha = Scalar(0)) {
  const SinCos<Scalar> heading{Scalar(y[IQ + PSI])}, sc{Scalar(y[IQ + SIGMA])};
  const Vector7<Scalar> v = y.template segment<7>(IV);
  const Vector5<Scalar> lambda = y.template segment<5>(ILAMBDA);
  const Vector7<Scalar> nu = to_body(heading, v);
  Vector7<Scalar> a = to_body(heading, ydot.template segment<7>(IV));
  a[U] += nu[OMEGA] * nu[W]; // a + rho(nu)
  a[W] -= nu[OMEGA] * nu[U];
  const Vector7<Scalar> E =
      detail::body_force_balance(model, sc, nu, a, body_mass_times(model, sc, nu), lambda, tau);
  DaeVector<Scalar> F;
  F.template segment<7>(IQ) = ydot.template segment<7>(IQ) - v;
  F.template segment<7>(IV) = to_world(heading, E);
  F.template segment<5>(ILAMBDA) = body_constraint_times(model, sc, Vector7<Scalar>(a + alpha * nu)) +
                                   nu[SIGMA] * body_constraint_dsigma_times(model, sc, nu);
  return F;
}

/// Writes dF/dy + cj dF/dydot (19x19) into J (every entry), the iteration matrix IDA asks for (analytic;
/// tested against central finite differences). Independent of tau.
///
/// With P the (x, y) block [[0, 1], [-1, 0]] (dR/dpsi = P R, so dnu/dpsi = P nu, da/dpsi = P a) and
/// Drho = drho/dnu:
///   dF_v/dpsi = R^T (P^T E + M_b (P a + Drho P nu) + dg/dnu P nu), dF_v/dsigma = R^T (M_b' (a + rho)
///   + dg/dsigma - A_b'^T lambda), dF_v/dv = R^T (M_b Drho + dg/dnu + D) R, dF_v/dvdot = M,
///   dF_v/dlambda = -A^T; F_lambda likewise with A_b in place of M_b.
template <typename Scalar, typename D1, typename D2, typename DJ>
void dae_jacobian_to(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                     const Eigen::MatrixBase<D2> &ydot, const Vector2<Scalar> &tau, Scalar cj, Scalar alpha,
                     Eigen::MatrixBase<DJ> &J) {
  static_assert(int(DJ::RowsAtCompileTime) == int(NY) && int(DJ::ColsAtCompileTime) == int(NY),
                "J must be 19x19");
  const SinCos<Scalar> heading{Scalar(y[IQ + PSI])}, sc{Scalar(y[IQ + SIGMA])};
  const Scalar ch = heading.c, sh = heading.s;
  const Vector7<Scalar> v = y.template segment<7>(IV);
  const Vector5<Scalar> lambda = y.template segment<5>(ILAMBDA);
  const Vector7<Scalar> nu = to_body(heading, v);
  const Vector7<Scalar> a = to_body(heading, ydot.template segment<7>(IV));
  const Scalar u = nu[U], w = nu[W], om = nu[OMEGA], sd = nu[SIGMA];
  // R only mixes the (x, y) slots: R^T X mixes rows 0, 1 and X R columns 0, 1.
  auto rot_rows = [ch, sh](auto &&X) { // X <- R^T X
    for (int j = 0; j < X.cols(); ++j) {
      const Scalar x0 = X(0, j), x1 = X(1, j);
      X(0, j) = ch * x0 - sh * x1;
      X(1, j) = sh * x0 + ch * x1;
    }
  };
  auto rot_cols = [ch, sh](auto &&X) { // X <- X R
    for (int i = 0; i < X.rows(); ++i) {
      const Scalar x0 = X(i, 0), x1 = X(i, 1);
      X(i, 0) = ch * x0 - sh * x1;
      X(i, 1) = sh * x0 + ch * x1;
    }
  };
  // X Drho for a matrix X with 7 columns: Drho = drho/dnu has rows u: (0, om, w, 0...) and
  // w: (-om, 0, -u, 0...), so only columns u, w, omega of the product are nonzero.
  auto times_drho = [u, w, om](const auto &X, auto &&out) {
    out.col(U) -= om * X.col(W);
    out.col(W) += om * X.col(U);
    out.col(OMEGA) += w * X.col(U) - u * X.col(W);
  };

  Vector7<Scalar> rho = Vector7<Scalar>::Zero();
  rho[U] = om * w;
  rho[W] = -om * u;
  const Matrix7<Scalar> Mb = body_mass_matrix(model, sc);
  const Matrix5x7<Scalar> Ab = body_constraint_matrix(model, sc);
  const Matrix5x7<Scalar> Ab1 = body_constraint_matrix_dsigma(model, sc, 1);
  const Vector7<Scalar> pm = body_mass_times(model, sc, nu);           // body momentum p
  const Vector7<Scalar> p1 = body_mass_dsigma_times(model, sc, nu, 1); // dp/dsigma
  const Vector7<Scalar> p2 = body_mass_dsigma_times(model, sc, nu, 2);

  // g = sd Mb1 nu + G(p, nu); its derivatives in nu (7x7) and sigma (7)
  // K becomes dE/dnu = Mb Drho + Dg + D (+ cj Mb below); first sd dM_b/dsigma, on its nonzeros
  Matrix7<Scalar> K = Matrix7<Scalar>::Zero();
  {
    const Scalar ks = sd * model.k * sc.c, kc = -sd * model.k * sc.s, kpc = -sd * model.kp * sc.s;
    K(U, OMEGA) = K(OMEGA, U) = K(U, SIGMA) = K(SIGMA, U) = ks;
    K(W, OMEGA) = K(OMEGA, W) = K(W, SIGMA) = K(SIGMA, W) = -kc;
    K(OMEGA, OMEGA) = -Scalar(2) * kpc;
    K(OMEGA, SIGMA) = K(SIGMA, OMEGA) = -kpc;
  }
  K.col(SIGMA) += p1;
  K.row(U) += -om * Mb.row(W);
  K(U, OMEGA) += -pm[W];
  K.row(W) += om * Mb.row(U);
  K(W, OMEGA) += pm[U];
  K.row(OMEGA) += u * Mb.row(W) - w * Mb.row(U);
  K(OMEGA, U) += pm[W];
  K(OMEGA, W) += -pm[U];
  K.row(SIGMA) += -p1.transpose();
  // (Dg so far) applied to P nu = (w, -u, 0, ...), for the psi column
  const Vector7<Scalar> dg_pnu = w * K.col(U) - u * K.col(W);
  Vector7<Scalar> dg_dsigma = sd * p2;
  dg_dsigma[U] += -om * p1[W];
  dg_dsigma[W] += om * p1[U];
  dg_dsigma[OMEGA] += u * p1[W] - w * p1[U];
  dg_dsigma[SIGMA] += -Scalar(0.5) * nu.dot(p2);

  const Vector7<Scalar> arho = a + rho;
  const Vector7<Scalar> E = detail::body_force_balance(model, sc, nu, arho, pm, lambda, tau);
  // P a + Drho P nu = (a_w - om u, -a_u - om w, 0, ...)
  const Scalar y_u = a[W] - om * u, y_w = -a[U] - om * w;

  // Every entry of J is written once, column by column (J is column-major, so each zero run is
  // contiguous): the nonzero blocks below, zeros elsewhere. F_q = qdot - v gives the q rows
  // (cj I, -I, 0); F_v and F_lambda depend on q only through psi and sigma.
  for (int c = 0; c < NQ; ++c) {
    if (c == PSI || c == SIGMA)
      J.col(IQ + c).template segment<NQ>(IQ).setZero();
    else
      J.col(IQ + c).setZero();
    J(IQ + c, IQ + c) = cj;
    J.col(IV + c).template segment<NQ>(IQ).setZero();
    J(IQ + c, IV + c) = Scalar(-1);
  }
  for (int c = ILAMBDA; c < NY; ++c) {
    J.col(c).template segment<NQ>(IQ).setZero();
    J.col(c).template segment<NC>(ILAMBDA).setZero();
  }
  {
    Vector7<Scalar> col = y_u * Mb.col(U) + y_w * Mb.col(W) + dg_pnu; // dE/dpsi
    col[U] -= E[W];                                                   // + P^T E = (-E_w, E_u, 0, ...)
    col[W] += E[U];
    J.template block<7, 1>(IV, IQ + PSI) = to_world(heading, col);
    J.template block<7, 1>(IV, IQ + SIGMA) =
        to_world(heading, Vector7<Scalar>(body_mass_dsigma_times(model, sc, arho, 1) + dg_dsigma -
                                          body_constraint_dsigma_transpose_times(model, sc, lambda)));
  }
  times_drho(Mb, K);
  K += cj * Mb;
  K(THETA_R, THETA_R) += model.c_w;
  K(THETA_L, THETA_L) += model.c_w;
  K(SIGMA, SIGMA) += model.c_s;
  rot_rows(K);
  rot_cols(K);
  J.template block<7, 7>(IV, IV) = K;
  {
    auto At = J.template block<7, 5>(IV, ILAMBDA); // -R^T A_b^T
    At = -Ab.transpose();
    rot_rows(At);
  }
  // F_lambda = Ab (a + rho + alpha nu) + sd Ab1 nu
  const Vector5<Scalar> anu = Ab1 * nu;
  {
    const Scalar pu = w, pw = -u; // P nu
    J.template block<5, 1>(ILAMBDA, IQ + PSI) = (y_u + alpha * pu) * Ab.col(U) +
                                                (y_w + alpha * pw) * Ab.col(W) +
                                                sd * (pu * Ab1.col(U) + pw * Ab1.col(W));
    J.template block<5, 1>(ILAMBDA, IQ + SIGMA) =
        Ab1 * (arho + alpha * nu) + sd * body_constraint_matrix_dsigma(model, sc, 2) * nu;
  }
  {
    auto L = J.template block<5, 7>(ILAMBDA, IV);
    L = (alpha + cj) * Ab + sd * Ab1;
    times_drho(Ab, L);
    L.col(SIGMA) += anu;
    rot_cols(L);
  }
}

/// dF/dy + cj dF/dydot (19x19), as dae_jacobian_to() (which writes into a given matrix, e.g. the
/// solver's, without a copy).
template <typename Scalar, typename D1, typename D2>
DaeMatrix<Scalar> dae_jacobian(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &y,
                               const Eigen::MatrixBase<D2> &ydot, const Vector2<Scalar> &tau, Scalar cj,
                               Scalar alpha = Scalar(0)) {
  DaeMatrix<Scalar> J;
  dae_jacobian_to(model, y, ydot, tau, cj, alpha, J);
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
