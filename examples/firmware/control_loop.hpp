/// \file control_loop.hpp
/// \brief One control period of the firmware example (docs/model.md section 14): the encoder counts
///        in, the step-rate set-points and the telemetry out. The flash build (main.cpp, the
///        counters and outputs stand-ins for registers) and the emulated board's build
///        (qemu/pil_main.cpp, the counts and set-points through semihosting files) run this same
///        code, so what the emulator measures is what the flash image runs.
///
/// The settings are those of examples/tracking/lemniscate_kanayama_stepper.yaml: a lemniscate of
/// size 1 m at 0.3 rad/s from the origin, Kanayama gains (2, 9, 6), 25 rad/s and 100 rad/s^2,
/// 4096 counts per motor revolution, a 1 ms period.
#pragma once

#include <cstdint>
#include <variant>

#include "motor_controller.hpp"
#include "ricimaf/tracking/controller.hpp"

namespace ricimaf {
namespace firmware {

/// What one period gives the step generators and the telemetry.
template <typename Scalar>
struct PeriodOutputsTpl {
  Scalar rate[2] = {0, 0};          ///< wheel-rate set-points for the step generators [rad/s]
  Scalar accel[2] = {0, 0};         ///< their change over the period / T [rad/s^2]
  Scalar motor_torque[2] = {0, 0};  ///< feed-forward motor torques [N m]
  Scalar torque_margin[2] = {0, 0}; ///< the motors' torque margin at the set-point [1]
  bool torque_fault = false;        ///< the motors cannot give the commanded motion under this load
  bool limited = false;             ///< the wheel-rate or acceleration limit shaped the command
  Scalar error[3] = {0, 0, 0};      ///< tracking errors e_x, e_y [m], e_psi [rad]
  Scalar pose[3] = {0, 0, 0};       ///< odometry (x, y, psi) [m, m, rad]
  Scalar caster = 0;                ///< caster angle estimate [rad]
};

/// The firmware's controller: odometry and caster tracking (MotorControllerTpl), the Kanayama
/// loop and limits (tracking::TrackingControllerTpl), the stepper torque check of the set-point.
template <typename Scalar>
class ControlLoopTpl {
public:
  using Outer = std::variant<tracking::KanayamaGainsTpl<Scalar>>; ///< only the outer loop this firmware runs
  static ControllerConfigTpl<Scalar> config() {
    ControllerConfigTpl<Scalar> c;
    c.counts_per_rev = 4096;
    c.period = Scalar(1e-3);
    return c;
  }
  static tracking::ControllerSettingsTpl<Scalar, Outer> settings(Scalar period) {
    tracking::ControllerSettingsTpl<Scalar, Outer> s;
    s.outer = tracking::KanayamaGainsTpl<Scalar>{Scalar(2), Scalar(9), Scalar(6)};
    s.period = period;
    s.limits.max_rate = Scalar(25);
    s.limits.max_accel = Scalar(100);
    return s;
  }

  /// \param right, left the encoder counters at the start [counts].
  ControlLoopTpl(std::int32_t right, std::int32_t left) : ControlLoopTpl(config(), right, left) {}
  /// With the robot, encoders and period of `cfg` (its parameters validated by the caller: the
  /// model's constructor traps on an invalid one without exceptions; docs/firmware.md).
  ControlLoopTpl(const ControllerConfigTpl<Scalar> &cfg, std::int32_t right, std::int32_t left)
      : period_(cfg.period), controller_(cfg), reference_(tracking::ReferenceTpl<Scalar>::lemniscate(
                                                   {Scalar(0), Scalar(0), Scalar(1), Scalar(0.3)})),
        tracker_(controller_.model(), settings(cfg.period)), last_right_(right), last_left_(left) {}

  /// The period that starts at tick `tick` (t = tick T), with the counters read then.
  PeriodOutputsTpl<Scalar> period(std::uint32_t tick, std::int32_t right, std::int32_t left) {
    // Counter differences in unsigned arithmetic: a wrapping 32-bit (or 16-bit, sign-extended)
    // hardware counter gives the right increment across the wrap.
    controller_.update(std::int32_t(std::uint32_t(right) - std::uint32_t(last_right_)),
                       std::int32_t(std::uint32_t(left) - std::uint32_t(last_left_)));
    last_right_ = right;
    last_left_ = left;
    // The sample time from the period counter (no float sum of periods).
    const Scalar t = Scalar(tick) * period_;
    const tracking::TrackingCommandTpl<Scalar> cmd = tracker_.update(reference_, t, controller_.pose());
    const Vector2<Scalar> rate = cmd.rates.eta, accel = (rate - previous_) / period_;
    previous_ = rate;
    // The stepper torque check of the motion commanded (docs/model.md section 13).
    const SetpointTpl<Scalar> sp = controller_.setpoint(twist_from_wheel_rates(controller_.model(), rate),
                                                        twist_from_wheel_rates(controller_.model(), accel));
    PeriodOutputsTpl<Scalar> out;
    for (int i = 0; i < 2; ++i) {
      out.rate[i] = rate[i];
      out.accel[i] = accel[i];
      out.motor_torque[i] = sp.torque.motor_torque[i];
      out.torque_margin[i] = sp.torque_margin[i];
    }
    out.torque_fault = !sp.torque_ok || sp.accel_scale < Scalar(1);
    out.limited = cmd.rates.active();
    out.error[0] = cmd.error.x;
    out.error[1] = cmd.error.y;
    out.error[2] = cmd.error.psi;
    const PoseTpl<Scalar> pose = controller_.pose();
    out.pose[0] = pose.x;
    out.pose[1] = pose.y;
    out.pose[2] = pose.psi;
    out.caster = controller_.caster_angle();
    return out;
  }

private:
  Scalar period_; ///< T [s]
  MotorControllerTpl<Scalar> controller_;
  tracking::ReferenceTpl<Scalar> reference_;
  tracking::TrackingControllerTpl<Scalar, Outer> tracker_;
  std::int32_t last_right_, last_left_;
  Vector2<Scalar> previous_ = Vector2<Scalar>::Zero(); ///< the step rate of the last period
};

using ControlLoopf = ControlLoopTpl<float>;

} // namespace firmware
} // namespace ricimaf
