/// \file angle.hpp
/// \brief Angle wrapping for the tracking layer (docs/model.md section 14: e_psi wrapped to (-pi, pi];
///        the odometry heading and the caster estimate kept in [-pi, pi]). Core: no heap, no
///        exceptions, float and double.
#pragma once

#include <cmath>

namespace ricimaf {
namespace tracking {

/// pi in the scalar type.
template <typename Scalar>
constexpr Scalar pi() {
  return Scalar(3.14159265358979323846264338327950288);
}

/// angle -> angle - 2 pi k in [-pi, pi] [rad] (k the nearest integer to angle / (2 pi)).
///
/// 2 pi is split Cody-Waite style into 6.28125 (8 significant bits, so k * 6.28125 is exact in
/// float for |k| < 2^16) and the small rest 2 pi - 6.28125: a single rounded float 2 pi would add
/// k * 1.7e-7 rad of error per call, 1e-4 rad after a hundred turns. (Moved into the core from the
/// firmware example, where it keeps the odometry heading and the caster estimate accurate.)
template <typename Scalar>
Scalar wrap_angle(Scalar angle) {
  using std::floor;
  const Scalar two_pi_hi = Scalar(6.28125);
  const Scalar two_pi_lo = Scalar(1.9353071795864769253e-3); // 2 pi - 6.28125
  const Scalar turns = floor(angle * Scalar(0.15915494309189533577) + Scalar(0.5));
  return (angle - turns * two_pi_hi) - turns * two_pi_lo;
}

/// The heading error convention of docs/model.md section 14: angle wrapped to (-pi, pi] [rad] (a
/// result at -pi, to rounding, is reported as +pi).
template <typename Scalar>
Scalar wrap_to_half_open(Scalar angle) {
  const Scalar a = wrap_angle(angle);
  return a <= -pi<Scalar>() ? a + Scalar(2) * pi<Scalar>() : a;
}

} // namespace tracking
} // namespace ricimaf
