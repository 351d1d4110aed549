/// \file sensing.hpp
/// \brief What a tracking controller knows of the robot (docs/model.md section 14, "Sensing"): the
///        exact-arc odometry of the wheel angles (encoder counts, or exact angles), and the
///        tracking of the unmeasured caster angle from the odometry twist. Moved into the core from
///        the firmware example (examples/firmware/motor_controller.hpp), so that the firmware and
///        the simulator run the same code.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

#include "ricimaf/constraints.hpp"
#include "ricimaf/kinematics.hpp"
#include "ricimaf/tracking/angle.hpp"

namespace ricimaf {
namespace tracking {

namespace detail {
/// sum += term with Kahan's compensation `carry` (the low-order part lost so far).
template <typename Scalar>
void kahan_add(Scalar &sum, Scalar &carry, Scalar term) {
  const Scalar y = term - carry;
  const Scalar t = sum + y;
  carry = (t - sum) - y;
  sum = t;
}
inline std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
  return std::int32_t(std::uint32_t(a) + std::uint32_t(b));
}
inline std::int32_t wrap_sub(std::int32_t a, std::int32_t b) {
  return std::int32_t(std::uint32_t(a) - std::uint32_t(b));
}
} // namespace detail

/// Exact-arc odometry of the two driven wheels (docs/model.md sections 4 and 14).
///
/// Two ways to feed it. A firmware passes encoder *increments*, update_counts(); a simulator
/// passes absolute wheel-angle *readings*, update_angles(), which are quantised to the encoder
/// counts first (floor(theta / k), k = 2 pi / (counts N) the wheel turn per count) or, with
/// `counts_per_rev` 0, used as exact angles.
///
/// Heading: with counts, the heading count D = n_r - n_l is kept as an integer and psi = psi0 +
/// D (r/l) k is computed afresh each period with one rounding, never summed in floating point
/// period after period (float(D) is exact for |D| < 2^24), so its error stays at eps |psi|, the
/// floor the parameters themselves set. With exact angles psi = psi0 + (r/l) ((theta_r -
/// theta_r0) - (theta_l - theta_l0)) from the readings, likewise. Both are the holonomic relation
/// of docs/model.md section 9 item 17: the heading follows from the wheel angles alone, so its error is
/// that of the readings, (r/l) k at most with counts, and does not grow.
///
/// Position: each period moves it by the exact arc of odometry_step() (docs/model.md section 4) from
/// the previous heading, summed with Kahan compensation (O(eps |x|) in total, not O(n eps |x|)).
template <typename Scalar>
class WheelOdometryTpl {
  static_assert(std::is_floating_point<Scalar>::value, "WheelOdometryTpl needs a floating-point Scalar");

public:
  /// \param model the controller's model (r, l, motor.gear_ratio N).
  /// \param counts_per_rev encoder counts per motor revolution, > 0; 0: exact angles.
  WheelOdometryTpl(const ModelTpl<Scalar> &model, std::int32_t counts_per_rev)
      : half_r_(model.half_r()), r_over_l_(model.r_over_l()), counts_(counts_per_rev),
        rad_per_count_(counts_per_rev > 0 ? Scalar(6.283185307179586477) /
                                                (Scalar(counts_per_rev) * model.params().motor.gear_ratio)
                                          : Scalar(0)),
        heading_per_count_(r_over_l_ * rad_per_count_) {}

  /// Wheel turn per encoder count k [rad] (0 with exact angles).
  Scalar rad_per_count() const { return rad_per_count_; }
  /// Encoder counts per motor revolution (0: exact angles).
  std::int32_t counts_per_rev() const { return counts_; }

  /// Restarts at `pose` with zero count totals (the encoder interface).
  void reset(const PoseTpl<Scalar> &pose) {
    counts_r_ = counts_l_ = 0;
    psi0_ = pose.psi;
    x_ = pose.x;
    y_ = pose.y;
    x_carry_ = y_carry_ = Scalar(0);
    turn_ = Scalar(0);
  }

  /// Restarts at `pose` with the wheel-angle readings (theta_r, theta_l) [rad] of that moment (the
  /// reading interface).
  void reset(const PoseTpl<Scalar> &pose, Scalar theta_r, Scalar theta_l) {
    reset(pose);
    theta_r0_ = theta_r;
    theta_l0_ = theta_l;
    if (counts_ > 0) {
      reading_r_ = count_of(theta_r);
      reading_l_ = count_of(theta_l);
    } else {
      last_r_ = theta_r;
      last_l_ = theta_l;
    }
  }

  /// One period from encoder increments (counts since the last call, signed, positive when the
  /// wheel drives the robot forward). Integer bookkeeping wraps instead of overflowing.
  void update_counts(std::int32_t delta_r, std::int32_t delta_l) {
    const Scalar psi_before = heading();
    counts_r_ = detail::wrap_add(counts_r_, delta_r);
    counts_l_ = detail::wrap_add(counts_l_, delta_l);
    move(psi_before, Scalar(delta_r) * rad_per_count_, Scalar(delta_l) * rad_per_count_);
  }

  /// One period from absolute wheel-angle readings [rad] (after reset(pose, theta_r, theta_l)).
  /// \return the wheel-angle increments of the period as the odometry saw them [rad]: whole
  ///         counts with an encoder, exact differences without.
  Vector2<Scalar> update_angles(Scalar theta_r, Scalar theta_l) {
    if (counts_ > 0) {
      const long long nr = count_of(theta_r), nl = count_of(theta_l);
      const std::int32_t dr = std::int32_t(nr - reading_r_), dl = std::int32_t(nl - reading_l_);
      reading_r_ = nr;
      reading_l_ = nl;
      update_counts(dr, dl);
      return {Scalar(dr) * rad_per_count_, Scalar(dl) * rad_per_count_};
    }
    const Scalar psi_before = heading();
    const Scalar dr = theta_r - last_r_, dl = theta_l - last_l_;
    last_r_ = theta_r;
    last_l_ = theta_l;
    turn_ = r_over_l_ * ((theta_r - theta_r0_) - (theta_l - theta_l0_));
    move(psi_before, dr, dl);
    return {dr, dl};
  }

  /// The odometry pose: (x, y) [m] of the axle midpoint, heading psi in [-pi, pi] [rad].
  PoseTpl<Scalar> pose() const {
    PoseTpl<Scalar> p;
    p.x = x_;
    p.y = y_;
    p.psi = heading();
    return p;
  }
  /// Heading psi in [-pi, pi] [rad], from the integer heading count counts_r - counts_l (modulo
  /// 2^32, as the totals wrap) or the exact readings.
  Scalar heading() const {
    const Scalar turn =
        counts_ > 0 ? wrap_angle(Scalar(detail::wrap_sub(counts_r_, counts_l_)) * heading_per_count_) : turn_;
    return wrap_angle(psi0_ + turn);
  }
  /// Encoder totals [counts] since reset (the wheel angle is total * rad_per_count()).
  std::int32_t counts_right() const { return counts_r_; }
  /// The left wheel's encoder count.
  std::int32_t counts_left() const { return counts_l_; }

private:
  /// The encoder count of a wheel angle theta [rad]: floor(theta / k) (a count ticks as a line
  /// passes).
  long long count_of(Scalar theta) const {
    using std::floor;
    return static_cast<long long>(floor(theta / rad_per_count_));
  }

  /// Moves the position by the exact arc of the increments from the heading psi_before.
  void move(Scalar psi_before, Scalar dr, Scalar dl) {
    PoseTpl<Scalar> start;
    start.psi = psi_before;
    // A unit "dt" turns the increments into a twist with the same arc (odometry_step()).
    const PoseTpl<Scalar> arc =
        integrate_arc(start, TwistTpl<Scalar>{half_r_ * (dr + dl), r_over_l_ * (dr - dl)},
                      Scalar(1)); // displacement from (0, 0)
    detail::kahan_add(x_, x_carry_, arc.x);
    detail::kahan_add(y_, y_carry_, arc.y);
  }

  Scalar half_r_, r_over_l_;
  std::int32_t counts_;
  Scalar rad_per_count_;     ///< [rad/count] of wheel turn
  Scalar heading_per_count_; ///< [rad/count] of heading per count of n_r - n_l
  std::int32_t counts_r_ = 0, counts_l_ = 0;
  long long reading_r_ = 0, reading_l_ = 0;        ///< the last readings [counts]
  Scalar last_r_ = Scalar(0), last_l_ = Scalar(0); ///< the last exact readings [rad]
  Scalar theta_r0_ = Scalar(0), theta_l0_ = Scalar(0),
         turn_ = Scalar(0); ///< exact readings at reset, turn since
  Scalar psi0_ = Scalar(0);
  Scalar x_ = Scalar(0), y_ = Scalar(0), x_carry_ = Scalar(0), y_carry_ = Scalar(0);
};
using WheelOdometry = WheelOdometryTpl<double>; ///< WheelOdometryTpl in double
using WheelOdometryf = WheelOdometryTpl<float>; ///< WheelOdometryTpl in float

/// Tracking of the unmeasured caster angle (docs/model.md sections 5 and 14): sigma obeys sigmadot =
/// caster_swivel_rate(sigma, twist). Over a period the odometry increments give the mean twist;
/// taking it constant over the period (the assumption exact-arc odometry makes too), the swivel
/// equation is an autonomous scalar ODE, integrated by classical RK4 in n substeps. Its Lipschitz
/// constant is |d sigmadot / d sigma| = |u cos sigma + p omega sin sigma| / d <= L = (|u| +
/// |p omega|) / d, and n is the smallest count with (T/n) L <= kMaxStiffnessStep (at most
/// kMaxSubsteps): one substep at RICIMAF speeds and a 1 ms period (u = 0.5 m/s gives T L = 0.025),
/// more for fast turns or long periods. Errors of the estimate decay as the caster settles in
/// forward motion (the ODE contracts there), so they do not accumulate. The increments are summed
/// with Kahan compensation: near sigma = pi (reversing) a float ulp is 2.4e-7 rad, and an increment
/// h sigmadot below half of it would otherwise be rounded away, stalling the estimate up to
/// ulp / (2 T L) (6e-6 rad at 0.37 m/s) short of the equilibrium.
template <typename Scalar>
class CasterTrackerTpl {
  static_assert(std::is_floating_point<Scalar>::value, "CasterTrackerTpl needs a floating-point Scalar");

public:
  /// Upper bound of the RK4 substeps per period.
  enum : int { kMaxSubsteps = 8 };
  /// Largest h L of one RK4 substep, h the substep [s] and L the bound of |d sigmadot / d sigma|
  /// [1/s]. At h L = 0.1 the RK4 local error, of order (h L)^5 / 120 = 8e-8 rad, is at the level
  /// of float rounding.
  static constexpr Scalar kMaxStiffnessStep = Scalar(0.1);

  /// \param period the control period T [s], > 0.
  explicit CasterTrackerTpl(Scalar period) : period_(period) {}

  /// Restarts the estimate at sigma [rad].
  void reset(Scalar sigma) {
    sigma_ = wrap_angle(sigma);
    carry_ = Scalar(0);
  }

  /// Advances the estimate over one period with the period's mean twist (from the odometry
  /// increments: the twist of (delta_r, delta_l) / T), using the caster geometry of `model`.
  void update(const ModelTpl<Scalar> &model, const TwistTpl<Scalar> &twist) {
    using std::abs;
    using std::ceil;
    using std::floor;
    const Scalar stiffness = (abs(twist.u) + abs(model.p() * twist.omega)) / model.d(); // L [1/s]
    const Scalar wanted = ceil(period_ * stiffness / kMaxStiffnessStep);
    int n = 1;
    if (wanted > Scalar(kMaxSubsteps))
      n = kMaxSubsteps;
    else if (wanted > Scalar(1))
      n = int(wanted);
    const Scalar h = period_ / Scalar(n);
    for (int i = 0; i < n; ++i) {
      const Scalar s = sigma_;
      const Scalar k1 = caster_swivel_rate(model, s, twist);
      const Scalar k2 = caster_swivel_rate(model, s + Scalar(0.5) * h * k1, twist);
      const Scalar k3 = caster_swivel_rate(model, s + Scalar(0.5) * h * k2, twist);
      const Scalar k4 = caster_swivel_rate(model, s + h * k3, twist);
      detail::kahan_add(sigma_, carry_, h / Scalar(6) * (k1 + Scalar(2) * (k2 + k3) + k4));
    }
    // Back into [-pi, pi]: subtracting 6.28125 is exact (Sterbenz: |sigma| is within a factor 2
    // of it), and the small rest of 2 pi goes through the compensated sum.
    if (sigma_ > pi<Scalar>() || sigma_ < -pi<Scalar>()) {
      const Scalar turns = floor(sigma_ * Scalar(0.15915494309189533577) + Scalar(0.5));
      sigma_ -= turns * Scalar(6.28125);
      detail::kahan_add(sigma_, carry_, -turns * Scalar(1.9353071795864769253e-3));
    }
    last_substeps_ = n;
  }

  /// The caster angle estimate sigma in [-pi, pi] [rad] (docs/model.md section 2).
  Scalar angle() const { return sigma_; }
  /// Substeps the last update used.
  int last_substeps() const { return last_substeps_; }
  /// The sampling period T [s].
  Scalar period() const { return period_; }

private:
  Scalar period_;
  Scalar sigma_ = Scalar(0), carry_ = Scalar(0); ///< caster angle [rad] and its Kahan carry
  int last_substeps_ = 0;
};
using CasterTracker = CasterTrackerTpl<double>; ///< CasterTrackerTpl in double
using CasterTrackerf = CasterTrackerTpl<float>; ///< CasterTrackerTpl in float

} // namespace tracking
} // namespace ricimaf
