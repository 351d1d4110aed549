/// \file motor_controller.hpp
/// \brief What the motor controller of a RICIMAF robot runs every control period, built on
///        `ricimaf::core` (normally with `float`): wheel-rate set-points from a commanded twist,
///        exact-arc odometry from encoder increments, tracking of the unmeasured caster angle, the
///        torque feed-forward of the inverse dynamics, and the check that the stepper motors can
///        give that torque (MODEL.md section 13), which limits the acceleration when they cannot.
///
/// Firmware rules: fixed sizes only, no heap, no exceptions, no I/O. Everything here is a
/// function of the state it holds and the arguments it is given; the hardware (timers, encoder
/// registers, PWM or step generators) stays in the caller.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "ricimaf/dynamics.hpp"
#include "ricimaf/stepper.hpp"

namespace ricimaf {
namespace firmware {

/// Settings of one controller: the robot, its encoders and the control period.
template <typename Scalar>
struct ControllerConfigTpl {
  ParamsTpl<Scalar> params;           ///< the robot (MODEL.md section 3)
  std::int32_t counts_per_rev = 4096; ///< encoder counts per revolution of the motor shaft [-]
  Scalar period = Scalar(1e-3);       ///< control period T [s]
  /// The torque margin 1 - |sin delta| [-] the stepper motors must keep at the set-point's steady
  /// load angle (MODEL.md section 13; used when params.has_stepper). The load angle rings about
  /// that value when the acceleration changes, up to about twice it for a sudden ramp, and the
  /// detent torque (5 % of T_0 for RICIMAF) comes on top. 0.3 separates the two reference drive
  /// cases: the stepper_stall ramp needs 0.24 on the right motor (which slips) and 0.41-0.49 on
  /// the left (which holds, its load angle ringing to a margin of 0.078); stepper_gentle needs
  /// 0.81 and more.
  Scalar min_torque_margin = Scalar(0.3);
};
using ControllerConfigf = ControllerConfigTpl<float>;

/// Torques the commanded motion needs (MODEL.md sections 7 and 11).
template <typename Scalar>
struct FeedForwardTpl {
  Vector2<Scalar> wheel_torque; ///< (tau_r, tau_l) [N m] on the wheel axles, after the gearbox
  Vector2<Scalar> motor_torque; ///< (tau_r, tau_l) / N [N m] at the motor shafts (ideal gearbox)
};

/// Set-points of one control period.
template <typename Scalar>
struct SetpointTpl {
  Vector2<Scalar> wheel_rate;    ///< (thetadot_r, thetadot_l) [rad/s]
  Vector2<Scalar> wheel_accel;   ///< (thetaddot_r, thetaddot_l) [rad/s^2], after the torque check
  FeedForwardTpl<Scalar> torque; ///< feed-forward for that motion at the tracked caster angle
  /// Steady torque margin of each stepper for this set-point (StepperMotorTpl::steady_torque_margin;
  /// < 0: it cannot give the torque); +infinity when the robot has no stepper parameters.
  Vector2<Scalar> torque_margin;
  /// The factor in [0, 1] the requested accelerations were scaled by so that both motors keep
  /// ControllerConfigTpl::min_torque_margin (1: as requested). One factor for both wheels, so the
  /// commanded curvature's rate of change keeps its direction (MODEL.md section 14, "Limits").
  Scalar accel_scale = Scalar(1);
  /// False when no acceleration in [0, 1] of the request keeps the margin: the wheel rate itself is
  /// too fast for the load (then accel_scale is 0 and the caller must slow down).
  bool torque_ok = true;
};

/// sigma -> sigma - 2 pi k in [-pi, pi] [rad]. 2 pi is split Cody-Waite style into 6.28125 (8
/// significant bits, so k * 6.28125 is exact in float for |k| < 2^16) and the small rest; a single
/// float 2 pi would add k * 1.7e-7 rad of error per call.
template <typename Scalar>
Scalar wrap_angle(Scalar angle) {
  using std::floor;
  const Scalar two_pi_hi = Scalar(6.28125);
  const Scalar two_pi_lo = Scalar(1.9353071795864769253e-3); // 2 pi - 6.28125
  const Scalar turns = floor(angle * Scalar(0.15915494309189533577) + Scalar(0.5));
  return (angle - turns * two_pi_hi) - turns * two_pi_lo;
}

/// The per-period work of a differential-drive motor controller (MODEL.md sections 4, 5, 7, 11).
///
/// State: the integer encoder totals, the integer heading count, the odometry position and the
/// caster angle estimate. Call update() once per period with the encoder increments, then
/// setpoint() with the commanded twist.
template <typename Scalar>
class MotorControllerTpl {
  static_assert(std::is_floating_point<Scalar>::value, "MotorControllerTpl needs a floating-point Scalar");

public:
  /// Upper bound of the RK4 substeps per period in the caster tracking.
  enum : int { kMaxCasterSubsteps = 8 };
  /// Largest h L of one RK4 substep, h the substep [s] and L the bound of |d sigmadot / d sigma|
  /// [1/s] (see update()). At h L = 0.1 the RK4 local error, of order (h L)^5 / 120 = 8e-8 rad,
  /// is at the level of float rounding.
  static constexpr Scalar kMaxCasterStiffnessStep = Scalar(0.1);

  explicit MotorControllerTpl(const ControllerConfigTpl<Scalar> &config)
      : model_(config.params), period_(config.period),
        rad_per_count_(Scalar(6.283185307179586477) /
                       (Scalar(config.counts_per_rev) * config.params.motor.gear_ratio)),
        heading_per_count_(model_.r_over_l() * rad_per_count_),
        motor_(config.params.stepper, config.params.motor.gear_ratio),
        has_stepper_(config.params.has_stepper), min_torque_margin_(config.min_torque_margin),
        torque_limit_fraction_(Scalar(1) - config.min_torque_margin) {}

  /// The robot's model (derived constants), e.g. for logging.
  const ModelTpl<Scalar> &model() const { return model_; }
  /// Wheel turn per encoder count [rad]: 2 pi / (counts_per_rev N).
  Scalar rad_per_count() const { return rad_per_count_; }
  /// The stepper motor of each wheel (MODEL.md section 13).
  const StepperMotorTpl<Scalar> &motor() const { return motor_; }

  /// Wheel-rate set-points (thetadot_r, thetadot_l) [rad/s] of a commanded body twist (u [m/s],
  /// omega [rad/s]) (MODEL.md section 4): wheel_rates_from_twist().
  Vector2<Scalar> wheel_rates(const TwistTpl<Scalar> &command) const {
    return wheel_rates_from_twist(model_, command);
  }

  /// Feed-forward torques (MODEL.md section 7, inverse dynamics) for the wheel rates `rate`
  /// [rad/s] and their rates of change `accel` [rad/s^2], at the tracked caster angle.
  FeedForwardTpl<Scalar> feed_forward(const Vector2<Scalar> &rate, const Vector2<Scalar> &accel) const {
    const InverseResultTpl<Scalar> inv = inverse_dynamics(model_, sigma_, rate, accel);
    return {inv.tau, inv.tau / model_.params().motor.gear_ratio};
  }

  /// Everything one period commands: the wheel rates and accelerations of the twist `command`
  /// and its rate of change `command_rate` (du/dt [m/s^2], domega/dt [rad/s^2]; the map is
  /// linear), the feed-forward torques of that motion, and the stepper torque check.
  ///
  /// Torque check (with stepper parameters): each motor must give its wheel torque with a steady
  /// torque margin of at least min_torque_margin, i.e. |tau_j / N + b_m omega_m,j| <= (1 - m)
  /// T_0(omega_m,j) (StepperMotorTpl::steady_torque_margin, MODEL.md section 13), evaluated at
  /// the set-point's wheel rates. When the requested accelerations need more, they are scaled by
  /// the largest k in [0, 1] that both motors can give: the torque is affine in the acceleration
  /// (tau(k) = tau(0) + k (tau(1) - tau(0)), inverse dynamics at fixed rates and caster angle),
  /// so each motor bounds k by a linear inequality. If not even k = 0 passes, the set-point is
  /// flagged (torque_ok false) with k = 0. A second inverse-dynamics call is made only then.
  SetpointTpl<Scalar> setpoint(const TwistTpl<Scalar> &command, const TwistTpl<Scalar> &command_rate) const {
    SetpointTpl<Scalar> s;
    s.wheel_rate = wheel_rates(command);
    s.wheel_accel = wheel_rates(command_rate);
    s.torque = feed_forward(s.wheel_rate, s.wheel_accel);
    if (!has_stepper_) {
      s.torque_margin.setConstant(std::numeric_limits<Scalar>::infinity());
      return s;
    }
    s.torque_margin = torque_margins(s.wheel_rate, s.torque.wheel_torque);
    if (s.torque_margin.minCoeff() >= min_torque_margin_) return s;
    // Too much: the largest feasible k for both motors, from the torques at k = 0 and k = 1.
    const FeedForwardTpl<Scalar> hold = feed_forward(s.wheel_rate, Vector2<Scalar>::Zero());
    Scalar k_lo = Scalar(0), k_hi = Scalar(1);
    for (int j = 0; j < 2; ++j) {
      const Scalar omega_m = motor_.gear_ratio() * s.wheel_rate[j];
      const Scalar limit = torque_limit_fraction_ * motor_.amplitude(omega_m); // [N m] at the shaft
      const Scalar c = hold.motor_torque[j] + motor_.parameters().damping * omega_m;
      const Scalar d = s.torque.motor_torque[j] - hold.motor_torque[j];
      using std::abs;
      if (!(limit > Scalar(0))) { // no amplitude left at this speed: nothing can be given
        k_hi = Scalar(-1);
        continue;
      }
      if (d == Scalar(0)) { // the acceleration does not load this motor: k is free if it holds
        if (abs(c) > limit) k_hi = Scalar(-1);
        continue;
      }
      // -limit <= c + k d <= limit
      const Scalar k1 = (-limit - c) / d, k2 = (limit - c) / d;
      k_lo = std::max(k_lo, std::min(k1, k2));
      k_hi = std::min(k_hi, std::max(k1, k2));
    }
    s.torque_ok = k_lo <= k_hi;
    s.accel_scale = s.torque_ok ? k_hi : Scalar(0);
    s.wheel_accel *= s.accel_scale;
    s.torque.wheel_torque = hold.wheel_torque + s.accel_scale * (s.torque.wheel_torque - hold.wheel_torque);
    s.torque.motor_torque = hold.motor_torque + s.accel_scale * (s.torque.motor_torque - hold.motor_torque);
    s.torque_margin = torque_margins(s.wheel_rate, s.torque.wheel_torque);
    return s;
  }

  /// Steady torque margin of each motor (StepperMotorTpl::steady_torque_margin, MODEL.md section
  /// 13) for the wheel torques `wheel_torque` [N m] at the wheel rates `rate` [rad/s].
  Vector2<Scalar> torque_margins(const Vector2<Scalar> &rate, const Vector2<Scalar> &wheel_torque) const {
    return Vector2<Scalar>(motor_.steady_torque_margin(wheel_torque[0], rate[0]),
                           motor_.steady_torque_margin(wheel_torque[1], rate[1]));
  }

  /// Advances the estimates by one period from the encoder increments (counts since the last call,
  /// signed, positive when the wheel drives the robot forward).
  ///
  /// Odometry (MODEL.md section 4): the wheel totals and the heading count D = n_r - n_l are kept
  /// as integers, so the heading psi = D (r/l) (2 pi / counts) is computed afresh each period
  /// with one rounding instead of being summed in float period after period: its error stays at
  /// eps |psi|, the floor set by the float parameters themselves, however many periods pass
  /// (float(D) is exact for |D| < 2^24). The position moves by the exact arc of odometry_step()
  /// from the previous heading, summed with Kahan compensation, so the sum adds O(eps |x|) in
  /// total instead of O(n eps |x|) after n periods.
  ///
  /// Caster (MODEL.md section 5): sigma is not measured; it obeys sigmadot =
  /// caster_swivel_rate(sigma, twist). Over a period the encoder increments give the mean twist;
  /// taking it constant over the period (the assumption exact-arc odometry makes too), the swivel
  /// equation is an autonomous scalar ODE, integrated by classical RK4 in n substeps. Its
  /// Lipschitz constant is |d sigmadot / d sigma| = |u cos sigma + p omega sin sigma| / d <=
  /// L = (|u| + |p omega|) / d, and n is the smallest count with (T/n) L <= kMaxCasterStiffnessStep
  /// (at most kMaxCasterSubsteps): one substep at RICIMAF speeds and a 1 ms period (u = 0.5 m/s
  /// gives T L = 0.025), more for fast turns or long periods. Errors of the estimate decay as the
  /// caster settles in forward motion (the ODE contracts there), so they do not accumulate. The
  /// increments are summed with Kahan compensation too: near sigma = pi (reversing) a float ulp
  /// is 2.4e-7 rad, and an increment h sigmadot below half of it would otherwise be rounded away,
  /// stalling the estimate up to ulp / (2 T L) (6e-6 rad at 0.37 m/s) short of the equilibrium.
  void update(std::int32_t delta_counts_r, std::int32_t delta_counts_l) {
    const Scalar psi_before = heading();
    // Integer bookkeeping in unsigned arithmetic: wraps instead of overflowing.
    counts_r_ = wrap_add(counts_r_, delta_counts_r);
    counts_l_ = wrap_add(counts_l_, delta_counts_l);
    heading_counts_ = wrap_add(heading_counts_, wrap_sub(delta_counts_r, delta_counts_l));

    const Scalar dr = Scalar(delta_counts_r) * rad_per_count_, dl = Scalar(delta_counts_l) * rad_per_count_;
    PoseTpl<Scalar> start;
    start.psi = psi_before;
    const PoseTpl<Scalar> arc = odometry_step(model_, start, dr, dl); // displacement from (0, 0)
    kahan_add(x_, x_carry_, arc.x);
    kahan_add(y_, y_carry_, arc.y);

    track_caster(twist_from_wheel_rates(model_, dr / period_, dl / period_));
  }

  /// Odometry pose: (x, y) [m] of the axle midpoint since the start, heading psi in [-pi, pi] [rad].
  PoseTpl<Scalar> pose() const {
    PoseTpl<Scalar> p;
    p.x = x_;
    p.y = y_;
    p.psi = heading();
    return p;
  }

  /// Heading psi in [-pi, pi] [rad], from the integer heading count.
  Scalar heading() const { return wrap_angle(Scalar(heading_counts_) * heading_per_count_); }
  /// Caster swivel angle estimate sigma in [-pi, pi] [rad] (MODEL.md section 2).
  Scalar caster_angle() const { return sigma_; }
  /// Substeps the last caster update used.
  int last_caster_substeps() const { return last_substeps_; }
  /// Encoder totals [counts] since the start (wheel angle = total * rad_per_count()).
  std::int32_t counts_right() const { return counts_r_; }
  std::int32_t counts_left() const { return counts_l_; }

  /// Restarts the odometry at `pose` and the caster estimate at `sigma` [rad]. The heading is
  /// kept as an integer count, so psi is rounded to the nearest count.
  void reset(const PoseTpl<Scalar> &pose, Scalar sigma) {
    using std::floor;
    counts_r_ = counts_l_ = 0;
    heading_counts_ = std::int32_t(floor(wrap_angle(pose.psi) / heading_per_count_ + Scalar(0.5)));
    x_ = pose.x;
    y_ = pose.y;
    x_carry_ = y_carry_ = Scalar(0);
    sigma_ = wrap_angle(sigma);
    sigma_carry_ = Scalar(0);
  }

private:
  static std::int32_t wrap_add(std::int32_t a, std::int32_t b) {
    return std::int32_t(std::uint32_t(a) + std::uint32_t(b));
  }
  static std::int32_t wrap_sub(std::int32_t a, std::int32_t b) {
    return std::int32_t(std::uint32_t(a) - std::uint32_t(b));
  }
  /// sum += term with Kahan's compensation `carry` (the low-order part lost so far).
  static void kahan_add(Scalar &sum, Scalar &carry, Scalar term) {
    const Scalar y = term - carry;
    const Scalar t = sum + y;
    carry = (t - sum) - y;
    sum = t;
  }

  void track_caster(const TwistTpl<Scalar> &twist) {
    using std::abs;
    using std::ceil;
    using std::floor;
    const Scalar stiffness = (abs(twist.u) + abs(model_.p() * twist.omega)) / model_.d(); // L [1/s]
    const Scalar wanted = ceil(period_ * stiffness / kMaxCasterStiffnessStep);
    int n = 1;
    if (wanted > Scalar(kMaxCasterSubsteps))
      n = kMaxCasterSubsteps;
    else if (wanted > Scalar(1))
      n = int(wanted);
    const Scalar h = period_ / Scalar(n);
    for (int i = 0; i < n; ++i) {
      const Scalar s = sigma_;
      const Scalar k1 = caster_swivel_rate(model_, s, twist);
      const Scalar k2 = caster_swivel_rate(model_, s + Scalar(0.5) * h * k1, twist);
      const Scalar k3 = caster_swivel_rate(model_, s + Scalar(0.5) * h * k2, twist);
      const Scalar k4 = caster_swivel_rate(model_, s + h * k3, twist);
      kahan_add(sigma_, sigma_carry_, h / Scalar(6) * (k1 + Scalar(2) * (k2 + k3) + k4));
    }
    // Back into [-pi, pi]: subtracting 6.28125 is exact (Sterbenz: |sigma| is within a factor 2
    // of it), and the small rest of 2 pi goes through the compensated sum.
    const Scalar pi = Scalar(3.14159265358979323846);
    if (sigma_ > pi || sigma_ < -pi) {
      const Scalar turns = floor(sigma_ * Scalar(0.15915494309189533577) + Scalar(0.5));
      sigma_ -= turns * Scalar(6.28125);
      kahan_add(sigma_, sigma_carry_, -turns * Scalar(1.9353071795864769253e-3));
    }
    last_substeps_ = n;
  }

  ModelTpl<Scalar> model_;
  Scalar period_;
  Scalar rad_per_count_;     ///< [rad/count] of wheel turn
  Scalar heading_per_count_; ///< [rad/count] of heading per count of n_r - n_l
  std::int32_t counts_r_ = 0, counts_l_ = 0, heading_counts_ = 0;
  Scalar x_ = Scalar(0), y_ = Scalar(0), x_carry_ = Scalar(0), y_carry_ = Scalar(0);
  Scalar sigma_ = Scalar(0), sigma_carry_ = Scalar(0); ///< caster angle [rad] and its Kahan carry
  int last_substeps_ = 0;
  StepperMotorTpl<Scalar> motor_; ///< the same motor on both wheels (MODEL.md section 13)
  bool has_stepper_;
  Scalar min_torque_margin_;     ///< ControllerConfigTpl::min_torque_margin [-]
  Scalar torque_limit_fraction_; ///< 1 - min_torque_margin: the share of T_0 a motor may use
};

using MotorControllerf = MotorControllerTpl<float>;

} // namespace firmware
} // namespace ricimaf
