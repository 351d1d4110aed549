/// \file kinematics.hpp
/// \brief Differential-drive kinematics (docs/model.md section 4; paper eq. 1-15): wheel rates and
///        body twist, the pose-rate Jacobian J(psi) and its pseudo-inverse, the wheel-rate
///        Jacobian of eq. (15), exact-arc odometry, the holonomic invariant of eq. (24), and the
///        paper-convention mapping.
#pragma once

#include <cmath>

#include "ricimaf/params.hpp"
#include "ricimaf/types.hpp"

namespace ricimaf {

/// Planar pose of the axle midpoint O in the world frame W.
template <typename Scalar>
struct PoseTpl {
  Scalar x = Scalar(0);   ///< [m]
  Scalar y = Scalar(0);   ///< [m]
  Scalar psi = Scalar(0); ///< heading [rad], from X to x_b, counter-clockwise positive
};
using Pose = PoseTpl<double>; ///< PoseTpl in double
using Posef = PoseTpl<float>; ///< PoseTpl in float

/// Body twist of O: forward speed u [m/s] (the CSV's `v`) and yaw rate omega [rad/s].
template <typename Scalar>
struct TwistTpl {
  Scalar u = Scalar(0);     ///< [m/s]
  Scalar omega = Scalar(0); ///< [rad/s]
};
using Twist = TwistTpl<double>; ///< TwistTpl in double
using Twistf = TwistTpl<float>; ///< TwistTpl in float

/// Wheel rates (thetadot_r, thetadot_l) [rad/s] to the body twist (docs/model.md section 4;
/// the corrected paper eq. 11-12): u = r (thetadot_r + thetadot_l) / 2, omega = r (thetadot_r -
/// thetadot_l) / l.
template <typename Scalar>
TwistTpl<Scalar> twist_from_wheel_rates(const ModelTpl<Scalar> &model, Scalar rate_r, Scalar rate_l) {
  return {model.half_r() * (rate_r + rate_l), model.r_over_l() * (rate_r - rate_l)};
}

/// Overload on eta = (thetadot_r, thetadot_l) [rad/s].
template <typename Scalar>
TwistTpl<Scalar> twist_from_wheel_rates(const ModelTpl<Scalar> &model, const Vector2<Scalar> &eta) {
  return twist_from_wheel_rates(model, eta[0], eta[1]);
}

/// Body twist to the wheel rates [rad/s] (docs/model.md section 4; the paper's garbled eq. 13):
/// thetadot_r = (u + omega l/2) / r, thetadot_l = (u - omega l/2) / r.
template <typename Scalar>
Vector2<Scalar> wheel_rates_from_twist(const ModelTpl<Scalar> &model, const TwistTpl<Scalar> &twist) {
  const Scalar half_turn = twist.omega * model.l() / Scalar(2);
  return {(twist.u + half_turn) * model.inv_r(), (twist.u - half_turn) * model.inv_r()};
}

/// J(psi) (3x2), pose rate = J [u, omega]^T (docs/model.md section 4; paper eq. 4-6 in this
/// convention): J = [[cos psi, 0], [sin psi, 0], [0, 1]].
template <typename Scalar>
Matrix3x2<Scalar> pose_rate_jacobian(Scalar psi) {
  using std::cos;
  using std::sin;
  Matrix3x2<Scalar> J;
  J << cos(psi), Scalar(0), sin(psi), Scalar(0), Scalar(0), Scalar(1);
  return J;
}

/// The pseudo-inverse J^+ = J^T (2x3) of pose_rate_jacobian() (J^T J = I; paper eq. 8-9).
/// Applied to any pose rate it returns the least-squares twist.
template <typename Scalar>
Matrix2x3<Scalar> pose_rate_jacobian_pinv(Scalar psi) {
  return pose_rate_jacobian(psi).transpose();
}

/// Least-squares twist of a pose rate (xdot, ydot, psidot) [m/s, m/s, rad/s]: J^+ pdot. The
/// lateral part (-xdot sin psi + ydot cos psi), which the no-slip condition forbids, is dropped.
template <typename Scalar>
TwistTpl<Scalar> twist_from_pose_rate(Scalar psi, const Vector3<Scalar> &pose_rate) {
  const Vector2<Scalar> t = pose_rate_jacobian_pinv(psi) * pose_rate;
  return {t[0], t[1]};
}

/// The 2x2 map eta -> (u, omega): [[r/2, r/2], [r/l, -r/l]] (the constant part of eq. 15).
template <typename Scalar>
Matrix2<Scalar> twist_wheel_matrix(const ModelTpl<Scalar> &model) {
  Matrix2<Scalar> T;
  T << model.half_r(), model.half_r(), model.r_over_l(), -model.r_over_l();
  return T;
}

/// The wheel-rate Jacobian of the corrected paper eq. (15) (3x2): pose rate = J_w(psi) eta,
/// J_w = J(psi) [[r/2, r/2], [r/l, -r/l]]. With RICIMAF's values the position rows carry
/// r/2 = 0.02 m and the heading row r/l = 0.2 (docs/model.md section 9, erratum 4).
template <typename Scalar>
Matrix3x2<Scalar> wheel_rate_jacobian(const ModelTpl<Scalar> &model, Scalar psi) {
  return pose_rate_jacobian(psi) * twist_wheel_matrix(model);
}

namespace detail {
/// sin(x)/x, by its series below |x| = 1e-3 (remainder x^6/5040 < 2e-22): never divides by a
/// tiny x, exact 1 at x = 0.
template <typename Scalar>
Scalar sinc(Scalar x) {
  using std::abs;
  using std::sin;
  if (abs(x) < Scalar(1e-3)) {
    const Scalar x2 = x * x;
    return Scalar(1) - x2 / Scalar(6) * (Scalar(1) - x2 / Scalar(20));
  }
  return sin(x) / x;
}
} // namespace detail

/// Exact-arc odometry (docs/model.md section 4): the pose after moving for `dt` [s] with a constant
/// twist. With the travelled distance ds = u dt and the turn dpsi = omega dt, the chord has length
/// ds sinc(dpsi/2) and direction psi + dpsi/2. Exact for any turn; at dpsi -> 0 it uses the
/// series of sinc, so omega = 0 and omega = 1e-12 rad/s are as exact as any other value.
template <typename Scalar>
PoseTpl<Scalar> integrate_arc(const PoseTpl<Scalar> &pose, const TwistTpl<Scalar> &twist, Scalar dt) {
  using std::cos;
  using std::sin;
  const Scalar ds = twist.u * dt;
  const Scalar half_turn = twist.omega * dt / Scalar(2);
  const Scalar chord = ds * detail::sinc(half_turn);
  const Scalar mid = pose.psi + half_turn;
  return {pose.x + chord * cos(mid), pose.y + chord * sin(mid), pose.psi + Scalar(2) * half_turn};
}

/// Odometry from wheel-angle increments (e.g. encoder or step counts converted to rad): the
/// exact arc a constant-twist motion with these increments traces. delta_r, delta_l [rad].
template <typename Scalar>
PoseTpl<Scalar> odometry_step(const ModelTpl<Scalar> &model, const PoseTpl<Scalar> &pose, Scalar delta_r,
                              Scalar delta_l) {
  // A unit "dt" turns the increments into a twist with the same arc.
  return integrate_arc(pose, twist_from_wheel_rates(model, delta_r, delta_l), Scalar(1));
}

/// The holonomic invariant of the driven wheels (docs/model.md section 9 item 17 / paper eq. (24)):
/// psi - (r/l)(theta_r - theta_l) [rad]. The two rolling rows of A(q) (docs/model.md section 5, rows 2
/// and 3) differ by l omega - r (thetadot_r - thetadot_l) = l d/dt of this value, so it stays
/// constant along every admissible motion; the paper's integrated (24) states it with the
/// constant taken as 0. Along a simulation its change from t = 0 is a position-level check
/// beside the velocity residual |A(q) qdot|: both of the library's integrators keep it to
/// rounding at any tolerance, since it is linear in q with constant coefficients
/// (tests/test_paper_holonomic.cpp), so a larger change means a state that left the
/// constraints some other way.
/// \param model the robot (r, l).
/// \param q coordinates (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad] (dim 7)
/// \return psi - (r/l)(theta_r - theta_l) [rad]
template <typename Scalar, typename Derived>
Scalar holonomic_invariant(const ModelTpl<Scalar> &model, const Eigen::MatrixBase<Derived> &q) {
  return Scalar(q[coord::PSI]) - model.r_over_l() * (Scalar(q[coord::THETA_R]) - Scalar(q[coord::THETA_L]));
}

/// The paper's first-section convention (eq. 1-15) as a pose: heading along the body j axis,
/// xdot = -v sin psi. (X_paper, Y_paper, psi_paper) = (y, x, -psi) (docs/model.md section 2).
/// The map is its own inverse.
template <typename Scalar>
PoseTpl<Scalar> to_paper_pose(const PoseTpl<Scalar> &pose) {
  return {pose.y, pose.x, -pose.psi};
}

/// Inverse of to_paper_pose() (the same swap).
template <typename Scalar>
PoseTpl<Scalar> from_paper_pose(const PoseTpl<Scalar> &paper) {
  return {paper.y, paper.x, -paper.psi};
}

} // namespace ricimaf
