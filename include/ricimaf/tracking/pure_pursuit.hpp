/// \file pure_pursuit.hpp
/// \brief The pure-pursuit outer loop (docs/model.md section 14; Coulter 1992, Nav2's Regulated Pure
///        Pursuit without its regulations), an alternative of the outer-loop choice
///        (outer_loops.hpp): `outer: pure_pursuit`, `gains: {distance: L_d}`. The worked example
///        of docs/extending.md, "Add a controller (outer loop)".
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <cmath>
#include <limits>

#include "ricimaf/tracking/outer_loop.hpp"

namespace ricimaf {
namespace tracking {

/// Pure pursuit (docs/model.md section 14): the goal G is the path point at the distance L_d (straight
/// line) from the path point C closest to O, searched along the path forwards (in the direction of
/// travel, increasing reference time); with (g_x, g_y) = R(psi)^T (G - O) in the robot frame,
///   v_c = v_d(C),   omega_c = v_c 2 g_y / L_d^2.
/// Reversing (v_d < 0) needs no case of its own: a robot facing backwards, with x and y turned
/// round, would pursue the same goal at the speed |v_d| and the same omega, and the formula with
/// the signed v_c and the robot's own g_y is that.
///
/// It follows the path, not its timing: on a circle of radius R the circle itself is the steady
/// state. On it C = O, |G - O| = L_d, and the chord of length L_d makes the angle phi/2 with the
/// tangent (2 R sin(phi/2) = L_d), so g_y = L_d sin(phi/2) = L_d^2 / (2R) and omega_c = v_c / R:
/// the curvature of the circle. Off it, on a concentric circle of radius R' with the tangent
/// heading, the loop asks for the curvature 2 (R' - R cos phi) / L_d^2, equal to 1/R' only for
/// R' = R (the other root, R (cos phi - 1), is negative). With the goal taken at the arc length L_d
/// instead of the chord (a common shortcut) the fixed point would be a circle of radius
/// (R cos phi + sqrt(R^2 cos^2 phi + 2 L_d^2)) / 2, about L_d^4 / (24 R^3) larger. Linearised on a
/// straight path the cross-track error obeys e'' + (2 v / L_d) e' + 2 (v / L_d)^2 e = 0: it decays
/// at the rate |v| / L_d.
///
/// The closest point is found by a Newton iteration on (p_d(tau) - O) . pdot_d(tau) = 0 from the
/// previous period's (from the sample time at the first period), so the loop keeps to the stretch of
/// path it is on where the path passes near itself (the lemniscate's crossing); pdot_d = v_d (cos
/// psi_d, sin psi_d) and pddot_d follow from the reference state. The goal is then a Newton
/// iteration on |p_d(tau) - p_d(C)| = L_d from tau_C + L_d / |v_d| (the chord is at most the arc,
/// so the start is at or short of the goal). L_d should be below the size of the path's bends (on a
/// circle, its diameter 2 R): beyond it the goal stops at the farthest point of the bend.
template <typename Scalar>
class PurePursuitTpl {
  /// L_d [m], > 0: the goal's distance from the closest path point.
public:
  Scalar distance = Scalar(0.2);

  PurePursuitTpl() = default;
  /// \param distance_ L_d [m], > 0.
  explicit PurePursuitTpl(Scalar distance_) : distance(distance_) {}

  /// The name the tracking file and Python give this choice (tracking/choice.hpp).
  static constexpr const char *kName = "pure_pursuit";
  /// Calls f(key, value, range) for each setting, in the file's order: the loader, the checks and Python read
  /// them from it.
  template <typename Self, typename F>
  static void for_each_setting(Self &g, F &&f) {
    f(Setting{"distance", "m", Bound::Positive, "the goal's distance from the closest path point"},
      g.distance);
  }

  /// Most Newton iterations per search (each a reference evaluation); at the steady state two or
  /// three suffice, since the closest point moves by about v_d T a period.
  enum : int { kMaxIterations = 12 };

  /// Forgets the goal: the first sample searches the whole path.
  void start() { started_ = false; }

  /// The twist command (v [m/s], omega [rad/s]) of pure pursuit (docs/extending.md).
  TwistTpl<Scalar> twist(const OuterLoopInputTpl<Scalar> &in) {
    using std::cos;
    using std::sin;
    if (!started_) {
      closest_ = in.t;
      started_ = true;
    }
    closest_ = closest_time(in.reference, closest_, in.pose.x, in.pose.y);
    const ReferenceStateTpl<Scalar> c = in.reference.at(closest_);
    goal_ = goal_time(in.reference, closest_, c);
    const ReferenceStateTpl<Scalar> g = in.reference.at(goal_);
    const Scalar cp = cos(in.pose.psi), sp = sin(in.pose.psi);
    const Scalar gy = -sp * (g.x - in.pose.x) + cp * (g.y - in.pose.y);
    return {c.v, c.v * Scalar(2) * gy / (distance * distance)};
  }

  /// The reference times [s] of the last period's closest point C and goal G.
  Scalar closest() const { return closest_; }
  /// The reference time of the goal point [s].
  Scalar goal() const { return goal_; }

private:
  static Scalar tolerance(Scalar tau) {
    using std::abs;
    return Scalar(4) * std::numeric_limits<Scalar>::epsilon() * (Scalar(1) + abs(tau));
  }

  /// The reference time of the path point closest to (x, y), by Newton from tau.
  Scalar closest_time(const ReferenceTpl<Scalar> &ref, Scalar tau, Scalar x, Scalar y) const {
    using std::abs;
    using std::cos;
    using std::sin;
    using std::sqrt;
    for (int i = 0; i < kMaxIterations; ++i) {
      const ReferenceStateTpl<Scalar> r = ref.at(tau);
      const Scalar c = cos(r.psi), s = sin(r.psi);
      const Scalar px = r.x - x, py = r.y - y;
      const Scalar speed2 = r.v * r.v;
      if (!(speed2 > Scalar(0))) break;          // the path stands still here
      const Scalar d1 = r.v * (px * c + py * s); // (p - O) . pdot
      const Scalar ax = r.vdot * c - r.v * r.omega * s, ay = r.vdot * s + r.v * r.omega * c; // pddot
      Scalar d2 = speed2 + px * ax + py * ay;                                                // d/dtau of d1
      if (!(d2 > Scalar(0.5) * speed2)) d2 = speed2; // far off a bend: a Gauss-Newton step instead
      Scalar step = -d1 / d2;
      const Scalar most = distance / sqrt(speed2); // move the point by at most L_d an iteration
      if (step > most) step = most;
      if (step < -most) step = -most;
      tau += step;
      if (abs(step) <= tolerance(tau)) break;
    }
    return tau;
  }

  /// The reference time of the goal: |p_d(tau) - p_d(C)| = L_d with tau > tau_C, by Newton.
  Scalar goal_time(const ReferenceTpl<Scalar> &ref, Scalar tau_c, const ReferenceStateTpl<Scalar> &c) const {
    using std::abs;
    using std::cos;
    using std::sin;
    using std::sqrt;
    const Scalar speed = abs(c.v);
    if (!(speed > Scalar(0))) return tau_c;
    Scalar tau = tau_c + distance / speed;
    for (int i = 0; i < kMaxIterations; ++i) {
      const ReferenceStateTpl<Scalar> r = ref.at(tau);
      const Scalar dx = r.x - c.x, dy = r.y - c.y;
      const Scalar chord = sqrt(dx * dx + dy * dy);
      if (!(chord > Scalar(0))) break;
      const Scalar rate = r.v * (dx * cos(r.psi) + dy * sin(r.psi)) / chord; // d chord / d tau
      if (!(rate > Scalar(0))) break; // past the farthest point of the bend
      Scalar step = (distance - chord) / rate;
      if (tau + step <= tau_c) step = Scalar(0.5) * (tau_c - tau); // stay ahead of C
      tau += step;
      if (abs(step) <= tolerance(tau)) break;
    }
    return tau;
  }

  bool started_ = false;
  Scalar closest_ = Scalar(0), goal_ = Scalar(0);
};

} // namespace tracking
} // namespace ricimaf
