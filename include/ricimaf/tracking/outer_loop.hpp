/// \file outer_loop.hpp
/// \brief What every outer loop of docs/model.md section 14 sees: the tracking errors in the robot
///        frame, and the inputs of one control period (OuterLoopInputTpl). The outer loops
///        themselves are the alternatives of OuterLoopSettingsTpl (outer_loops.hpp), one header
///        each (kanayama.hpp, lookahead.hpp, pure_pursuit.hpp).
///
/// An outer loop `A` (an alternative of the choice, choice.hpp) provides, besides kName and
/// for_each_setting():
///   - `void start()`: forget any state of its own (called when a controller is built, so at the
///     first sample of a closed loop);
///   - `TwistTpl<Scalar> twist(const OuterLoopInputTpl<Scalar> &in)`: the commanded twist
///     (v_c [m/s], omega_c [rad/s]) of one period; it may update the loop's own state.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <cmath>

#include "ricimaf/kinematics.hpp"
#include "ricimaf/tracking/angle.hpp"
#include "ricimaf/tracking/choice.hpp"
#include "ricimaf/tracking/reference.hpp"

namespace ricimaf {
namespace tracking {

/// Tracking errors (docs/model.md section 14) of a pose against the reference, in the robot frame.
template <typename Scalar>
struct TrackingErrorTpl {
  Scalar x = Scalar(0);   ///< e_x = cos psi (x_d - x) + sin psi (y_d - y) [m], ahead of the robot
  Scalar y = Scalar(0);   ///< e_y = -sin psi (x_d - x) + cos psi (y_d - y) [m], to its left
  Scalar psi = Scalar(0); ///< e_psi = psi_d - psi wrapped to (-pi, pi] [rad]
};

/// The errors of `pose` against the reference state `ref` (docs/model.md section 14).
template <typename Scalar>
TrackingErrorTpl<Scalar> tracking_error(const ReferenceStateTpl<Scalar> &ref, const PoseTpl<Scalar> &pose) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(pose.psi), s = sin(pose.psi);
  const Scalar dx = ref.x - pose.x, dy = ref.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_to_half_open(ref.psi - pose.psi)};
}

/// What an outer loop gets in one period.
template <typename Scalar>
struct OuterLoopInputTpl {
  const ReferenceTpl<Scalar> &reference; ///< the whole reference (a path-following loop searches it)
  Scalar t;                              ///< the sample time [s]
  ReferenceStateTpl<Scalar> at;          ///< the reference at t
  TrackingErrorTpl<Scalar> error;        ///< the errors of the pose estimate against `at`
  PoseTpl<Scalar> pose;                  ///< the pose estimate [m, rad]
};

} // namespace tracking
} // namespace ricimaf
