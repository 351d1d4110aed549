/// \file motor_controller.hpp
/// \brief What the motor controller of a RICIMAF robot runs every control period, built on
///        `ricimaf::core` (normally with `float`): wheel-rate set-points from a commanded twist,
///        exact-arc odometry from encoder increments and tracking of the unmeasured caster angle
///        (the core's ricimaf/tracking/sensing.hpp, which the simulator's closed loop runs too),
///        the torque feed-forward of the inverse dynamics, and the check that the stepper motors
///        can give that torque (docs/model.md section 13), which limits the acceleration when they
///        cannot.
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

#include "ricimaf/drive_params.hpp"
#include "ricimaf/dynamics.hpp"
#include "ricimaf/tracking/sensing.hpp"

namespace ricimaf {
namespace firmware {

/// Settings of one controller: the robot, its encoders and the control period.
template <typename Scalar>
struct ControllerConfigTpl {
  DriveParamsTpl<Scalar> params;      ///< the robot (docs/model.md section 3) and its motors (section 13)
  std::int32_t counts_per_rev = 4096; ///< encoder counts per revolution of the motor shaft [-]
  Scalar period = Scalar(1e-3);       ///< control period T [s]
  /// The torque margin 1 - |sin delta| [-] the stepper motors must keep at the set-point's steady
  /// load angle (docs/model.md section 13; used when params.stepper is there). The load angle rings about
  /// that value when the acceleration changes, up to about twice it for a sudden ramp, and the
  /// detent torque (5 % of T_0 for RICIMAF) comes on top. 0.3 separates the two reference drive
  /// cases: the stepper_stall ramp needs 0.24 on the right motor (which slips) and 0.41-0.49 on
  /// the left (which holds, its load angle ringing to a margin of 0.078); stepper_gentle needs
  /// 0.81 and more.
  Scalar min_torque_margin = Scalar(0.3);
};
using ControllerConfigf = ControllerConfigTpl<float>;

/// Torques the commanded motion needs (docs/model.md sections 7 and 11).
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
  /// commanded curvature's rate of change keeps its direction (docs/model.md section 14, "Limits").
  Scalar accel_scale = Scalar(1);
  /// False when no acceleration in [0, 1] of the request keeps the margin: the wheel rate itself is
  /// too fast for the load (then accel_scale is 0 and the caller must slow down).
  bool torque_ok = true;
};

/// The core's angle wrap into [-pi, pi] (ricimaf/tracking/angle.hpp), by its firmware name.
using ricimaf::tracking::wrap_angle;

/// The per-period work of a differential-drive motor controller (docs/model.md sections 4, 5, 7, 11).
///
/// State: the integer encoder totals, the integer heading count, the odometry position and the
/// caster angle estimate. Call update() once per period with the encoder increments, then
/// setpoint() with the commanded twist.
template <typename Scalar>
class MotorControllerTpl {
  static_assert(std::is_floating_point<Scalar>::value, "MotorControllerTpl needs a floating-point Scalar");

public:
  /// Upper bound of the RK4 substeps per period in the caster tracking (CasterTrackerTpl).
  enum : int { kMaxCasterSubsteps = tracking::CasterTrackerTpl<Scalar>::kMaxSubsteps };
  /// Largest h L of one RK4 substep of the caster tracking (CasterTrackerTpl).
  static constexpr Scalar kMaxCasterStiffnessStep = tracking::CasterTrackerTpl<Scalar>::kMaxStiffnessStep;

  explicit MotorControllerTpl(const ControllerConfigTpl<Scalar> &config)
      : model_(config.params), period_(config.period), odometry_(model_, config.counts_per_rev),
        caster_(config.period),
        motor_(model_.stepper().has_value() ? *model_.stepper() : StepperTpl<Scalar>{},
               model_.params().motor.gear_ratio),
        has_stepper_(model_.stepper().has_value()), min_torque_margin_(config.min_torque_margin),
        torque_limit_fraction_(Scalar(1) - config.min_torque_margin) {}

  /// The robot's model (derived constants), e.g. for logging.
  const ModelTpl<Scalar> &model() const { return model_; }
  /// Wheel turn per encoder count [rad]: 2 pi / (counts_per_rev N).
  Scalar rad_per_count() const { return odometry_.rad_per_count(); }
  /// The stepper motor of each wheel (docs/model.md section 13).
  const StepperMotorTpl<Scalar> &motor() const { return motor_; }

  /// Wheel-rate set-points (thetadot_r, thetadot_l) [rad/s] of a commanded body twist (u [m/s],
  /// omega [rad/s]) (docs/model.md section 4): wheel_rates_from_twist().
  Vector2<Scalar> wheel_rates(const TwistTpl<Scalar> &command) const {
    return wheel_rates_from_twist(model_, command);
  }

  /// Feed-forward torques (docs/model.md section 7, inverse dynamics) for the wheel rates `rate`
  /// [rad/s] and their rates of change `accel` [rad/s^2], at the tracked caster angle.
  FeedForwardTpl<Scalar> feed_forward(const Vector2<Scalar> &rate, const Vector2<Scalar> &accel) const {
    const InverseResultTpl<Scalar> inv = inverse_dynamics(model_, caster_.angle(), rate, accel);
    return {inv.tau, inv.tau / model_.params().motor.gear_ratio};
  }

  /// Everything one period commands: the wheel rates and accelerations of the twist `command`
  /// and its rate of change `command_rate` (du/dt [m/s^2], domega/dt [rad/s^2]; the map is
  /// linear), the feed-forward torques of that motion, and the stepper torque check.
  ///
  /// Torque check (with stepper parameters): each motor must give its wheel torque with a steady
  /// torque margin of at least min_torque_margin, i.e. |tau_j / N + b_m omega_m,j| <= (1 - m)
  /// T_0(omega_m,j) (StepperMotorTpl::steady_torque_margin, docs/model.md section 13), evaluated at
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

  /// Steady torque margin of each motor (StepperMotorTpl::steady_torque_margin, docs/model.md section
  /// 13) for the wheel torques `wheel_torque` [N m] at the wheel rates `rate` [rad/s].
  Vector2<Scalar> torque_margins(const Vector2<Scalar> &rate, const Vector2<Scalar> &wheel_torque) const {
    return Vector2<Scalar>(motor_.steady_torque_margin(wheel_torque[0], rate[0]),
                           motor_.steady_torque_margin(wheel_torque[1], rate[1]));
  }

  /// Advances the estimates by one period from the encoder increments (counts since the last call,
  /// signed, positive when the wheel drives the robot forward): the core's exact-arc odometry
  /// (tracking::WheelOdometryTpl, integer heading count and Kahan-summed position) and caster
  /// tracking (tracking::CasterTrackerTpl, RK4 substeps on the period's mean twist), docs/model.md
  /// sections 4, 5 and 14.
  void update(std::int32_t delta_counts_r, std::int32_t delta_counts_l) {
    odometry_.update_counts(delta_counts_r, delta_counts_l);
    const Scalar k = odometry_.rad_per_count();
    caster_.update(model_, twist_from_wheel_rates(model_, Scalar(delta_counts_r) * k / period_,
                                                  Scalar(delta_counts_l) * k / period_));
  }

  /// Odometry pose: (x, y) [m] of the axle midpoint since the start, heading psi in [-pi, pi] [rad].
  PoseTpl<Scalar> pose() const { return odometry_.pose(); }
  /// Heading psi in [-pi, pi] [rad], from the integer heading count.
  Scalar heading() const { return odometry_.heading(); }
  /// Caster swivel angle estimate sigma in [-pi, pi] [rad] (docs/model.md section 2).
  Scalar caster_angle() const { return caster_.angle(); }
  /// Substeps the last caster update used.
  int last_caster_substeps() const { return caster_.last_substeps(); }
  /// Encoder totals [counts] since the start (wheel angle = total * rad_per_count()).
  std::int32_t counts_right() const { return odometry_.counts_right(); }
  std::int32_t counts_left() const { return odometry_.counts_left(); }
  /// The odometry and the caster tracking themselves (the core's, as the simulator runs them).
  const tracking::WheelOdometryTpl<Scalar> &odometry() const { return odometry_; }
  const tracking::CasterTrackerTpl<Scalar> &caster() const { return caster_; }

  /// Restarts the odometry at `pose` (the heading is kept exactly, as an offset of the integer
  /// heading count) and the caster estimate at `sigma` [rad].
  void reset(const PoseTpl<Scalar> &pose, Scalar sigma) {
    odometry_.reset(pose);
    caster_.reset(sigma);
  }

private:
  DriveModelTpl<Scalar> model_; ///< the robot, its stepper section validated too
  Scalar period_;
  tracking::WheelOdometryTpl<Scalar> odometry_;
  tracking::CasterTrackerTpl<Scalar> caster_;
  StepperMotorTpl<Scalar> motor_; ///< the same motor on both wheels (docs/model.md section 13)
  bool has_stepper_;
  Scalar min_torque_margin_;     ///< ControllerConfigTpl::min_torque_margin [-]
  Scalar torque_limit_fraction_; ///< 1 - min_torque_margin: the share of T_0 a motor may use
};

using MotorControllerf = MotorControllerTpl<float>;

} // namespace firmware
} // namespace ricimaf
