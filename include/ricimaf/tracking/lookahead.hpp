/// \file lookahead.hpp
/// \brief The look-ahead outer loop (docs/model.md section 14; Yun & Yamamoto 1993), an alternative
///        of the outer-loop choice (outer_loops.hpp): `outer: lookahead`, gains distance, k.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <cmath>

#include "ricimaf/tracking/outer_loop.hpp"

namespace ricimaf {
namespace tracking {

template <typename Scalar>
struct LookaheadGainsTpl;

/// The look-ahead point P = O + L_p (cos psi, sin psi) of a pose [m].
template <typename Scalar>
Vector2<Scalar> lookahead_point(Scalar x, Scalar y, Scalar psi, Scalar distance) {
  using std::cos;
  using std::sin;
  return {x + distance * cos(psi), y + distance * sin(psi)};
}

/// The look-ahead law (docs/model.md section 14): (v_c, omega_c) = A(psi)^-1 (pdot_Pd + k (p_Pd - p_P)),
/// A = [cos psi, -L_p sin psi; sin psi, L_p cos psi] (det A = L_p), p_Pd = p_d + L_p (cos psi_d,
/// sin psi_d) and pdot_Pd = v_d (cos psi_d, sin psi_d) + L_p omega_d (-sin psi_d, cos psi_d). With
/// the commanded twist realised, p_P' = pdot_Pd + k (p_Pd - p_P): the point's error decays as
/// e^{-k t} exactly, while the heading is internal dynamics, stable for v_d / L_p > 0 and unstable
/// for v_d / L_p < 0 (a robot reversing with the point ahead of it turns around).
template <typename Scalar>
TwistTpl<Scalar> lookahead(const ReferenceStateTpl<Scalar> &ref, const PoseTpl<Scalar> &pose,
                           const LookaheadGainsTpl<Scalar> &g) {
  using std::cos;
  using std::sin;
  const Scalar L = g.distance;
  const Scalar cd = cos(ref.psi), sd = sin(ref.psi);
  const Vector2<Scalar> pd(ref.x + L * cd, ref.y + L * sd);
  const Vector2<Scalar> pd_rate(ref.v * cd - L * ref.omega * sd, ref.v * sd + L * ref.omega * cd);
  const Scalar c = cos(pose.psi), s = sin(pose.psi);
  const Vector2<Scalar> p(pose.x + L * c, pose.y + L * s);
  const Vector2<Scalar> w = pd_rate + g.k * (pd - p);
  // A^-1 = [cos psi, sin psi; -sin psi / L_p, cos psi / L_p]
  return {c * w[0] + s * w[1], (-s * w[0] + c * w[1]) / L};
}

/// Gains of the look-ahead loop (docs/model.md section 14; Yun & Yamamoto 1993), and the loop itself
/// as an outer loop of the choice (outer_loop.hpp).
template <typename Scalar>
struct LookaheadGainsTpl {
  Scalar distance = Scalar(0.05); ///< L_p [m], != 0: the point P = O + L_p (cos psi, sin psi)
  Scalar k = Scalar(5);           ///< k [1/s], > 0: the point's error decays at k

  /// The name the tracking file and Python give this choice (tracking/choice.hpp).
  static constexpr const char *kName = "lookahead";
  /// Calls f(key, value, range) for each setting, in the file's order: the loader, the checks and Python read
  /// them from it.
  template <typename Self, typename F>
  static void for_each_setting(Self &g, F &&f) {
    f(Setting{"distance", "m", Bound::NonZero, "< 0: a point behind the axle"}, g.distance);
    f(Setting{"k", "1/s", Bound::Positive}, g.k);
  }
  /// Nothing to reset at the start of a run.
  void start() {}
  /// The twist command (v [m/s], omega [rad/s]) of the look-ahead law (docs/model.md section 14).
  TwistTpl<Scalar> twist(const OuterLoopInputTpl<Scalar> &in) const {
    return lookahead(in.at, in.pose, *this);
  }
};

} // namespace tracking
} // namespace ricimaf
