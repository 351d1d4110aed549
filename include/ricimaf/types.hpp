/// \file types.hpp
/// \brief Fixed-size Eigen types (docs/model.md section 2); the sizes and indices they are used with
///        (NQ, coord::, body::, Constraint, ...) are those of layout.hpp, which it includes.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "ricimaf/layout.hpp"

namespace ricimaf {

/// The body quasi-velocity components that couple, b = (u, w, omega, sigmadot): slot i of the
/// *_block() matrices (body_mass_block(), body_constraint_block()) is nu[COUPLED[i]]. The wheel
/// angles' rates enter M_b and A_b only through constant diagonal entries and constant columns.
inline constexpr int COUPLED[4] = {body::U, body::W, body::OMEGA, coord::SIGMA};

/// Fixed-size 2-vector of S.
template <typename S>
using Vector2 = Eigen::Matrix<S, 2, 1>;
/// Fixed-size 4-vector of S.
template <typename S>
using Vector4 = Eigen::Matrix<S, 4, 1>;
/// Fixed-size 4 x 4 matrix of S.
template <typename S>
using Matrix4 = Eigen::Matrix<S, 4, 4>;
/// Fixed-size 5 x 4 matrix of S.
template <typename S>
using Matrix5x4 = Eigen::Matrix<S, 5, 4>;
/// Fixed-size 3-vector of S.
template <typename S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
/// Fixed-size 5-vector of S.
template <typename S>
using Vector5 = Eigen::Matrix<S, 5, 1>;
/// Fixed-size 7-vector of S.
template <typename S>
using Vector7 = Eigen::Matrix<S, 7, 1>;
/// Fixed-size 2 x 2 matrix of S.
template <typename S>
using Matrix2 = Eigen::Matrix<S, 2, 2>;
/// Fixed-size 3 x 2 matrix of S.
template <typename S>
using Matrix3x2 = Eigen::Matrix<S, 3, 2>;
/// Fixed-size 2 x 3 matrix of S.
template <typename S>
using Matrix2x3 = Eigen::Matrix<S, 2, 3>;
/// Fixed-size 5 x 7 matrix of S.
template <typename S>
using Matrix5x7 = Eigen::Matrix<S, 5, 7>;
/// Fixed-size 7 x 7 matrix of S.
template <typename S>
using Matrix7 = Eigen::Matrix<S, 7, 7>;
/// Fixed-size 7 x 2 matrix of S.
template <typename S>
using Matrix7x2 = Eigen::Matrix<S, 7, 2>;
/// Fixed-size 7 x 5 matrix of S.
template <typename S>
using Matrix7x5 = Eigen::Matrix<S, 7, 5>;
/// Fixed-size 5 x 5 matrix of S.
template <typename S>
using Matrix5 = Eigen::Matrix<S, 5, 5>;

/// cos and sin of an angle, computed once and passed to the functions of the caster angle so a
/// caller that needs several of them pays for one sincos.
template <typename S>
struct SinCos {
  S c; ///< cos(angle)
  S s; ///< sin(angle)
  /// cos and sin of `angle` [rad].
  explicit SinCos(S angle) {
    using std::cos;
    using std::sin;
    c = cos(angle);
    s = sin(angle);
  }
  /// From the cosine and sine already known.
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
