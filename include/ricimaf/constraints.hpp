/// \file constraints.hpp
/// \brief The five nonholonomic constraints A(q) qdot = 0 (docs/model.md section 5; paper eq. 20-29),
///        their null-space basis S(q), the time derivatives of both, and the caster kinematics
///        (paper eq. 38-49).
///
/// Every function here is built on one observation: the constraints and the energy depend on
/// the heading psi only through the rotation of (xdot, ydot) into the body frame. With the body
/// quasi-velocity nu = R(psi) qdot = (u, w, omega, thetadot_r, thetadot_l, sigmadot, thetadot_c),
/// A(q) = A_b(sigma) R(psi) and S(q) = R(psi)^T S_b(sigma), where A_b and S_b depend on the caster
/// angle sigma alone. The `body_*` functions give A_b and S_b; the others give the world-frame
/// matrices docs/model.md writes.
#pragma once

#include <cmath>

#include "ricimaf/kinematics.hpp"

namespace ricimaf {

/// R(psi) qdot: the body quasi-velocity nu of a coordinate rate (docs/model.md section 2):
/// u = xdot cos psi + ydot sin psi, w = -xdot sin psi + ydot cos psi; the other 5 unchanged.
template <typename Scalar, typename Derived>
Vector7<Scalar> to_body(const SinCos<Scalar> &heading, const Eigen::MatrixBase<Derived> &qdot) {
  const Scalar c = heading.c, s = heading.s;
  Vector7<Scalar> nu = qdot;
  nu[body::U] = c * qdot[coord::X] + s * qdot[coord::Y];
  nu[body::W] = -s * qdot[coord::X] + c * qdot[coord::Y];
  return nu;
}

/// Overload on the heading psi [rad].
template <typename Scalar, typename Derived>
Vector7<Scalar> to_body(Scalar psi, const Eigen::MatrixBase<Derived> &qdot) {
  return to_body(SinCos<Scalar>(psi), qdot);
}

/// R(psi)^T nu: the inverse of to_body() (R is orthogonal).
template <typename Scalar, typename Derived>
Vector7<Scalar> to_world(const SinCos<Scalar> &heading, const Eigen::MatrixBase<Derived> &nu) {
  const Scalar c = heading.c, s = heading.s;
  Vector7<Scalar> v = nu;
  v[coord::X] = c * nu[body::U] - s * nu[body::W];
  v[coord::Y] = s * nu[body::U] + c * nu[body::W];
  return v;
}

/// Overload on the heading psi [rad].
template <typename Scalar, typename Derived>
Vector7<Scalar> to_world(Scalar psi, const Eigen::MatrixBase<Derived> &nu) {
  return to_world(SinCos<Scalar>(psi), nu);
}

/// The rotation R(psi) (7x7, identity but for the (x, y) block) of to_body().
template <typename Scalar>
Matrix7<Scalar> body_rotation(Scalar psi) {
  using std::cos;
  using std::sin;
  Matrix7<Scalar> R = Matrix7<Scalar>::Identity();
  const Scalar c = cos(psi), s = sin(psi);
  R(0, 0) = c;
  R(0, 1) = s;
  R(1, 0) = -s;
  R(1, 1) = c;
  return R;
}

/// Caster swivel rate sigmadot [rad/s] (docs/model.md section 5; the corrected paper eq. 48):
/// sigmadot = (-u sin sigma + p omega cos sigma) / d - omega. The caster's lateral constraint
/// solved for sigmadot with w = 0.
template <typename Scalar>
Scalar caster_swivel_rate(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                          const TwistTpl<Scalar> &twist) {
  return (-twist.u * sc.s + model.p() * twist.omega * sc.c) * model.inv_d() - twist.omega;
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar>
Scalar caster_swivel_rate(const ModelTpl<Scalar> &model, Scalar sigma, const TwistTpl<Scalar> &twist) {
  return caster_swivel_rate(model, SinCos<Scalar>(sigma), twist);
}

/// Caster wheel spin rate thetadot_c [rad/s] (docs/model.md section 5; the corrected paper eq. 47,
/// with the caster wheel's own radius r_c): thetadot_c = (u cos sigma + p omega sin sigma) / r_c.
template <typename Scalar>
Scalar caster_wheel_rate(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                         const TwistTpl<Scalar> &twist) {
  return (twist.u * sc.c + model.p() * twist.omega * sc.s) * model.inv_rc();
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar>
Scalar caster_wheel_rate(const ModelTpl<Scalar> &model, Scalar sigma, const TwistTpl<Scalar> &twist) {
  return caster_wheel_rate(model, SinCos<Scalar>(sigma), twist);
}

/// nu = S_b(sigma) eta (7): the body quasi-velocity of the admissible motion with wheel rates
/// eta [rad/s] (docs/model.md sections 4-5): (u, 0, omega, eta_r, eta_l, sigmadot, thetadot_c).
template <typename Scalar, typename Derived>
Vector7<Scalar> admissible_body_velocity(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                         const Eigen::MatrixBase<Derived> &eta) {
  const TwistTpl<Scalar> tw = twist_from_wheel_rates(model, Scalar(eta[0]), Scalar(eta[1]));
  Vector7<Scalar> nu;
  nu[body::U] = tw.u;
  nu[body::W] = Scalar(0);
  nu[body::OMEGA] = tw.omega;
  nu[coord::THETA_R] = eta[0];
  nu[coord::THETA_L] = eta[1];
  nu[coord::SIGMA] = caster_swivel_rate(model, sc, tw);
  nu[coord::THETA_C] = caster_wheel_rate(model, sc, tw);
  return nu;
}

/// A_b(sigma) on the coupled components b = (u, w, omega, sigmadot) (5x4, slot i is
/// nu[COUPLED[i]]), or its n-th sigma derivative (order n = 1 or 2: only the caster rows 4, 5
/// depend on sigma). The wheel-angle columns of body_constraint_matrix() are constant.
template <typename Scalar>
EIGEN_ALWAYS_INLINE Matrix5x4<Scalar> body_constraint_block(const ModelTpl<Scalar> &model,
                                                            const SinCos<Scalar> &sc, int order = 0) {
  const SinCos<Scalar> dn = sc.derivative(order);
  const Scalar c = dn.c, s = dn.s;
  // the constant entries, which the derivatives drop (selected, not multiplied by 0: folds away)
  const bool d0 = order == 0;
  const Scalar z = Scalar(0), one = d0 ? Scalar(1) : z, hl = d0 ? model.l() / Scalar(2) : z,
               d = d0 ? model.d() : z;
  Matrix5x4<Scalar> A; // written column by column (Eigen's comma initialiser costs more here)
  A.col(0) << z, one, one, c, -s;
  A.col(1) << one, z, z, s, c;
  A.col(2) << z, hl, -hl, model.p() * s, model.p() * c - d;
  A.col(3) << z, z, z, z, -d;
  return A;
}

/// A_b(sigma) (5x7): the constraint rows on the body quasi-velocity, A(q) = A_b(sigma) R(psi).
/// Row k is one velocity component of a contact point [m/s] (docs/model.md section 5):
/// 1 w; 2 u + (l/2) omega - r thetadot_r; 3 u - (l/2) omega - r thetadot_l;
/// 4 u cos sigma + (w + p omega) sin sigma - r_c thetadot_c;
/// 5 -u sin sigma + (w + p omega) cos sigma - d (omega + sigmadot).
/// The columns of body_constraint_block() on b and the constant wheel-angle columns.
template <typename Scalar>
Matrix5x7<Scalar> body_constraint_matrix(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc) {
  const Matrix5x4<Scalar> Ab = body_constraint_block(model, sc);
  Matrix5x7<Scalar> A = Matrix5x7<Scalar>::Zero();
  for (int j = 0; j < 4; ++j)
    A.col(COUPLED[j]) = Ab.col(j);
  A(RIGHT_ROLL, coord::THETA_R) = -model.r();
  A(LEFT_ROLL, coord::THETA_L) = -model.r();
  A(CASTER_ROLL, coord::THETA_C) = -model.rc();
  return A;
}

/// Overload on the angle sigma [rad].
template <typename Scalar>
Matrix5x7<Scalar> body_constraint_matrix(const ModelTpl<Scalar> &model, Scalar sigma) {
  return body_constraint_matrix(model, SinCos<Scalar>(sigma));
}

/// d^n A_b / d sigma^n (5x7), n = 1 or 2: only the caster rows depend on sigma
/// (body_constraint_block()).
template <typename Scalar>
Matrix5x7<Scalar> body_constraint_matrix_dsigma(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                                int order = 1) {
  const Matrix5x4<Scalar> Ab = body_constraint_block(model, sc, order);
  Matrix5x7<Scalar> dA = Matrix5x7<Scalar>::Zero();
  for (int j = 0; j < 4; ++j)
    dA.col(COUPLED[j]) = Ab.col(j);
  return dA;
}

/// Overload on the angle sigma [rad].
template <typename Scalar>
Matrix5x7<Scalar> body_constraint_matrix_dsigma(const ModelTpl<Scalar> &model, Scalar sigma, int order = 1) {
  return body_constraint_matrix_dsigma(model, SinCos<Scalar>(sigma), order);
}

/// A_b(sigma) x (5) without forming A_b (the rows of body_constraint_matrix()).
template <typename Scalar, typename Derived>
Vector5<Scalar> body_constraint_times(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                      const Eigen::MatrixBase<Derived> &x) {
  const Scalar c = sc.c, s = sc.s, hl = model.l() / Scalar(2);
  const Scalar wp = x[body::W] + model.p() * x[body::OMEGA];
  Vector5<Scalar> y;
  y[LATERAL] = x[body::W];
  y[RIGHT_ROLL] = x[body::U] + hl * x[body::OMEGA] - model.r() * x[coord::THETA_R];
  y[LEFT_ROLL] = x[body::U] - hl * x[body::OMEGA] - model.r() * x[coord::THETA_L];
  y[CASTER_ROLL] = c * x[body::U] + s * wp - model.rc() * x[coord::THETA_C];
  y[CASTER_LATERAL] = -s * x[body::U] + c * wp - model.d() * (x[body::OMEGA] + x[coord::SIGMA]);
  return y;
}

/// dA_b/dsigma x (5): only the caster rows depend on sigma.
template <typename Scalar, typename Derived>
Vector5<Scalar> body_constraint_dsigma_times(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                             const Eigen::MatrixBase<Derived> &x) {
  const Scalar wp = x[body::W] + model.p() * x[body::OMEGA];
  Vector5<Scalar> y;
  y[LATERAL] = y[RIGHT_ROLL] = y[LEFT_ROLL] = Scalar(0);
  y[CASTER_ROLL] = -sc.s * x[body::U] + sc.c * wp;
  y[CASTER_LATERAL] = -sc.c * x[body::U] - sc.s * wp;
  return y;
}

/// A_b(sigma)^T lambda (7) [N, N m]: the generalised force of the floor's contact forces in the
/// body quasi-velocity.
template <typename Scalar, typename Derived>
Vector7<Scalar> body_constraint_transpose_times(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                                const Eigen::MatrixBase<Derived> &lambda) {
  const Scalar c = sc.c, s = sc.s, hl = model.l() / Scalar(2);
  const Scalar l1 = lambda[LATERAL], l2 = lambda[RIGHT_ROLL], l3 = lambda[LEFT_ROLL];
  const Scalar l4 = lambda[CASTER_ROLL], l5 = lambda[CASTER_LATERAL];
  const Scalar caster_w = s * l4 + c * l5; // along y_b
  Vector7<Scalar> y;
  y[body::U] = l2 + l3 + c * l4 - s * l5;
  y[body::W] = l1 + caster_w;
  y[body::OMEGA] = hl * (l2 - l3) + model.p() * caster_w - model.d() * l5;
  y[coord::THETA_R] = -model.r() * l2;
  y[coord::THETA_L] = -model.r() * l3;
  y[coord::SIGMA] = -model.d() * l5;
  y[coord::THETA_C] = -model.rc() * l4;
  return y;
}

/// A(q) (5x7) of docs/model.md section 5: A(q) qdot = 0 on every admissible motion.
template <typename Scalar, typename Derived>
Matrix5x7<Scalar> constraint_matrix(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<Derived> &q) {
  using std::cos;
  using std::sin;
  Matrix5x7<Scalar> A = body_constraint_matrix(model, Scalar(q[coord::SIGMA]));
  const Scalar c = cos(q[coord::PSI]), s = sin(q[coord::PSI]);
  for (int i = 0; i < NC; ++i) { // A_b R: only the (x, y) columns mix
    const Scalar au = A(i, 0), aw = A(i, 1);
    A(i, 0) = au * c - aw * s;
    A(i, 1) = au * s + aw * c;
  }
  return A;
}

/// Adot(q, qdot) (5x7): the time derivative of A(q(t)) along a motion with rate qdot.
/// Adot = sigmadot dA_b/dsigma R + A_b dR/dt, with dR/dt = psidot P R, P the (x, y) block
/// [[0, 1], [-1, 0]].
template <typename Scalar, typename D1, typename D2>
Matrix5x7<Scalar> constraint_matrix_dot(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                        const Eigen::MatrixBase<D2> &qdot) {
  const Scalar sigma = q[coord::SIGMA];
  const Matrix7<Scalar> R = body_rotation(Scalar(q[coord::PSI]));
  Matrix7<Scalar> Rdot = Matrix7<Scalar>::Zero();
  Rdot(0, 0) = R(1, 0); // d/dpsi (c, s; -s, c) = (-s, c; -c, -s) = P R
  Rdot(0, 1) = R(1, 1);
  Rdot(1, 0) = -R(0, 0);
  Rdot(1, 1) = -R(0, 1);
  Rdot *= qdot[coord::PSI];
  return Scalar(qdot[coord::SIGMA]) * body_constraint_matrix_dsigma(model, sigma) * R +
         body_constraint_matrix(model, sigma) * Rdot;
}

/// Adot(q, qdot) qdot (5): the velocity-product term of the differentiated constraint.
/// In body terms: sigmadot dA_b/dsigma nu + A_b rho(nu), rho = omega (w, -u, 0, ..., 0).
template <typename Scalar, typename D1, typename D2>
Vector5<Scalar> constraint_bias(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                const Eigen::MatrixBase<D2> &qdot) {
  using std::cos;
  using std::sin;
  const Vector7<Scalar> nu = to_body(Scalar(q[coord::PSI]), qdot);
  const Scalar c = cos(Scalar(q[coord::SIGMA])), s = sin(Scalar(q[coord::SIGMA]));
  const Scalar rho_u = nu[body::OMEGA] * nu[body::W], rho_w = -nu[body::OMEGA] * nu[body::U];
  const Scalar sd = nu[coord::SIGMA];
  Vector5<Scalar> b;
  b[0] = rho_w;
  b[1] = rho_u;
  b[2] = rho_u;
  b[3] = c * rho_u + s * rho_w + sd * (-s * nu[body::U] + c * nu[body::W] + model.p() * c * nu[body::OMEGA]);
  b[4] = -s * rho_u + c * rho_w + sd * (-c * nu[body::U] - s * nu[body::W] - model.p() * s * nu[body::OMEGA]);
  return b;
}

/// S_b(sigma) (7x2): nu = S_b eta for eta = (thetadot_r, thetadot_l) (docs/model.md section 5).
/// Rows: u = r/2 (eta_r + eta_l); w = 0; omega = r/l (eta_r - eta_l); the wheel rates; the caster
/// swivel and spin rates of caster_swivel_rate() and caster_wheel_rate().
template <typename Scalar>
Matrix7x2<Scalar> body_null_space_basis(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc) {
  using std::cos;
  using std::sin;
  const Scalar c = sc.c, s = sc.s;
  const Scalar hr = model.half_r(), rl = model.r_over_l();
  // sigmadot = (-s u + p c omega)/d - omega; thetadot_c = (c u + p s omega)/r_c
  const Scalar su = -s * hr * model.inv_d(), so = model.p() * c * rl * model.inv_d() - rl;
  const Scalar cu = c * hr * model.inv_rc(), co = model.p() * s * rl * model.inv_rc();
  Matrix7x2<Scalar> S;
  S << hr, hr,              //
      Scalar(0), Scalar(0), //
      rl, -rl,              //
      Scalar(1), Scalar(0), //
      Scalar(0), Scalar(1), //
      su + so, su - so,     //
      cu + co, cu - co;
  return S;
}

/// Overload on the angle sigma [rad].
template <typename Scalar>
Matrix7x2<Scalar> body_null_space_basis(const ModelTpl<Scalar> &model, Scalar sigma) {
  return body_null_space_basis(model, SinCos<Scalar>(sigma));
}

/// d S_b / d sigma (7x2): only the caster rows depend on sigma.
template <typename Scalar>
Matrix7x2<Scalar> body_null_space_basis_dsigma(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc) {
  using std::cos;
  using std::sin;
  const Scalar c = sc.c, s = sc.s;
  const Scalar hr = model.half_r(), rl = model.r_over_l();
  const Scalar su = -c * hr * model.inv_d(), so = -model.p() * s * rl * model.inv_d();
  const Scalar cu = -s * hr * model.inv_rc(), co = model.p() * c * rl * model.inv_rc();
  Matrix7x2<Scalar> dS = Matrix7x2<Scalar>::Zero();
  dS(coord::SIGMA, 0) = su + so;
  dS(coord::SIGMA, 1) = su - so;
  dS(coord::THETA_C, 0) = cu + co;
  dS(coord::THETA_C, 1) = cu - co;
  return dS;
}

/// Overload on the angle sigma [rad].
template <typename Scalar>
Matrix7x2<Scalar> body_null_space_basis_dsigma(const ModelTpl<Scalar> &model, Scalar sigma) {
  return body_null_space_basis_dsigma(model, SinCos<Scalar>(sigma));
}

/// S(q) (7x2) of docs/model.md section 5: qdot = S(q) eta, and A(q) S(q) = 0 identically.
template <typename Scalar, typename Derived>
Matrix7x2<Scalar> null_space_basis(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<Derived> &q) {
  using std::cos;
  using std::sin;
  Matrix7x2<Scalar> S = body_null_space_basis(model, Scalar(q[coord::SIGMA]));
  const Scalar c = cos(Scalar(q[coord::PSI])), s = sin(Scalar(q[coord::PSI]));
  for (int j = 0; j < NU; ++j) { // R^T S_b; the w row of S_b is zero
    const Scalar su = S(0, j);
    S(0, j) = c * su;
    S(1, j) = s * su;
  }
  return S;
}

/// Sdot(q, eta) (7x2): the time derivative of S(q(t)) along the motion qdot = S(q) eta.
template <typename Scalar, typename D1, typename D2>
Matrix7x2<Scalar> null_space_basis_dot(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                       const Eigen::MatrixBase<D2> &eta) {
  using std::cos;
  using std::sin;
  const Scalar sigma = q[coord::SIGMA], psi = q[coord::PSI];
  const Matrix7x2<Scalar> Sb = body_null_space_basis(model, sigma);
  const Vector7<Scalar> nu = Sb * eta;
  Matrix7x2<Scalar> Sd = nu[coord::SIGMA] * body_null_space_basis_dsigma(model, sigma);
  const Scalar c = cos(psi), s = sin(psi), om = nu[body::OMEGA];
  for (int j = 0; j < NU; ++j) { // d/dt (c, s) S_b(0, j) with S_b(0, j) constant
    Sd(0, j) = -s * om * Sb(0, j);
    Sd(1, j) = c * om * Sb(0, j);
  }
  return Sd;
}

/// qdot = S(q) eta (7) [m/s, rad/s]: the coordinate rates of the admissible motion with wheel
/// rates eta = (thetadot_r, thetadot_l) [rad/s].
template <typename Scalar, typename D1, typename D2>
Vector7<Scalar> coordinate_rates(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<D1> &q,
                                 const Eigen::MatrixBase<D2> &eta) {
  return to_world(Scalar(q[coord::PSI]),
                  admissible_body_velocity(model, SinCos<Scalar>{Scalar(q[coord::SIGMA])}, eta));
}

/// qddot (7) [m/s^2, rad/s^2] from the body velocity nu and its rate nudot: qdot = R(psi)^T nu, so
/// qddot = R^T nudot + dR^T/dt nu, i.e. xddot = c udot - s wdot - omega (s u + c w), yddot =
/// s udot + c wdot + omega (c u - s w); the other five are nudot's own.
template <typename Scalar, typename D1, typename D2>
Vector7<Scalar> body_to_world_acceleration(const SinCos<Scalar> &heading, const Eigen::MatrixBase<D1> &nu,
                                           const Eigen::MatrixBase<D2> &nudot) {
  const Scalar c = heading.c, s = heading.s, om = nu[body::OMEGA], u = nu[body::U], w = nu[body::W];
  Vector7<Scalar> a = nudot;
  a[coord::X] = c * nudot[body::U] - s * nudot[body::W] - om * (s * u + c * w);
  a[coord::Y] = s * nudot[body::U] + c * nudot[body::W] + om * (c * u - s * w);
  return a;
}

/// qddot (7) [m/s^2, rad/s^2] of the admissible motion with wheel rates eta [rad/s] and wheel
/// accelerations etadot [rad/s^2]: d/dt (S(q) eta) = S etadot + Sdot eta, evaluated in body terms
/// (nu = S_b eta, nudot = S_b etadot + sigmadot dS_b/dsigma eta; body_to_world_acceleration()),
/// with the sines and cosines of sigma and psi at hand.
template <typename Scalar, typename D1, typename D2>
Vector7<Scalar> admissible_acceleration(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                        const SinCos<Scalar> &heading, const Eigen::MatrixBase<D1> &eta,
                                        const Eigen::MatrixBase<D2> &etadot) {
  const Matrix7x2<Scalar> Sb = body_null_space_basis(model, sc);
  const Vector2<Scalar> e = eta, ed = etadot;
  const Vector7<Scalar> nu = Sb * e;
  return body_to_world_acceleration(
      heading, nu, Sb * ed + nu[coord::SIGMA] * (body_null_space_basis_dsigma(model, sc) * e));
}

} // namespace ricimaf
