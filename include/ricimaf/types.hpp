/// \file types.hpp
/// \brief Fixed-size Eigen types and the coordinate layout (MODEL.md section 2).
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace ricimaf {

/// Sizes of the problem: 7 generalised coordinates, 5 constraints, 2 inputs (wheel torques)
/// and 2 degrees of mobility (wheel rates).
enum : int { NQ = 7, NC = 5, NU = 2 };

/// Index of each generalised coordinate in q = (x, y, psi, theta_r, theta_l, sigma, theta_c)
/// (MODEL.md section 2): `q[coord::PSI]`. Scoped, so `using namespace ricimaf` brings no one-letter
/// names into a user's scope.
namespace coord {
enum Index : int { X = 0, Y = 1, PSI = 2, THETA_R = 3, THETA_L = 4, SIGMA = 5, THETA_C = 6 };
} // namespace coord
/// The body quasi-velocity nu = (u, w, omega, thetadot_r, thetadot_l, sigmadot, thetadot_c) shares
/// the layout of q: its first three slots are the forward speed u, the lateral speed w and the yaw
/// rate omega of O in the body frame (`nu[body::U]`); the others are the rates of the coordinates of
/// the same slot (`nu[coord::SIGMA]` is sigmadot).
namespace body {
enum Index : int { U = 0, W = 1, OMEGA = 2 };
} // namespace body
/// The body quasi-velocity components that couple, b = (u, w, omega, sigmadot): slot i of the
/// *_block() matrices (body_mass_block(), body_constraint_block()) is nu[COUPLED[i]]. The wheel
/// angles' rates enter M_b and A_b only through constant diagonal entries and constant columns.
inline constexpr int COUPLED[4] = {body::U, body::W, body::OMEGA, coord::SIGMA};
/// Index of each constraint row / multiplier (MODEL.md section 5, INTERFACE.md column order).
enum Constraint : int {
  LATERAL = 0,        ///< driven axle lateral, lambda_lat
  RIGHT_ROLL = 1,     ///< right wheel rolling, lambda_r
  LEFT_ROLL = 2,      ///< left wheel rolling, lambda_l
  CASTER_ROLL = 3,    ///< caster rolling, lambda_caster_roll
  CASTER_LATERAL = 4, ///< caster lateral, lambda_caster_lat
};

template <typename S>
using Vector2 = Eigen::Matrix<S, 2, 1>;
template <typename S>
using Vector4 = Eigen::Matrix<S, 4, 1>;
template <typename S>
using Matrix4 = Eigen::Matrix<S, 4, 4>;
template <typename S>
using Matrix5x4 = Eigen::Matrix<S, 5, 4>;
template <typename S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Vector5 = Eigen::Matrix<S, 5, 1>;
template <typename S>
using Vector7 = Eigen::Matrix<S, 7, 1>;
template <typename S>
using Matrix2 = Eigen::Matrix<S, 2, 2>;
template <typename S>
using Matrix3x2 = Eigen::Matrix<S, 3, 2>;
template <typename S>
using Matrix2x3 = Eigen::Matrix<S, 2, 3>;
template <typename S>
using Matrix5x7 = Eigen::Matrix<S, 5, 7>;
template <typename S>
using Matrix7 = Eigen::Matrix<S, 7, 7>;
template <typename S>
using Matrix7x2 = Eigen::Matrix<S, 7, 2>;
template <typename S>
using Matrix7x5 = Eigen::Matrix<S, 7, 5>;
template <typename S>
using Matrix5 = Eigen::Matrix<S, 5, 5>;

/// cos and sin of an angle, computed once and passed to the functions of the caster angle so a
/// caller that needs several of them pays for one sincos.
template <typename S>
struct SinCos {
  S c; ///< cos(angle)
  S s; ///< sin(angle)
  explicit SinCos(S angle) {
    using std::cos;
    using std::sin;
    c = cos(angle);
    s = sin(angle);
  }
  SinCos(S cos_value, S sin_value) : c(cos_value), s(sin_value) {}
  /// The n-th derivative (n >= 0) in the angle of (cos, sin): (-sin, cos) for n = 1,
  /// (-cos, -sin) for n = 2, and so on with period 4.
  SinCos derivative(int n) const {
    switch (n & 3) {
    case 0:
      return *this;
    case 1:
      return {-s, c};
    case 2:
      return {-c, -s};
    default:
      return {s, -c};
    }
  }
};

} // namespace ricimaf
