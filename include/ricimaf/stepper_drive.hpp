/// \file stepper_drive.hpp
/// \brief The robot's two stepper motors as a wheel-torque input (input.hpp): the torques the
///        motors give at the commanded wheel angles (docs/model.md section 13), with their Jacobian and
///        the switching functions of the voltage limit, and the open-loop drive whose step-rate
///        command is a motion file's wheel-rate profile (`ricimaf-sim drive`).
///
/// Core: Eigen only, no heap, no exceptions, float and double.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include "ricimaf/drive_params.hpp"
#include "ricimaf/input.hpp"
#include "ricimaf/profile.hpp"

namespace ricimaf {

/// The two wheel motors (identical, docs/model.md section 13) at given commanded wheel angles: the
/// torque law of StepperMotorTpl on both wheels, with the entries of d tau / d(q, v) and the
/// switching functions where T_0 has a kink in the shaft speed.
template <typename Scalar>
class StepperPairTpl {
public:
  /// Two switching functions per motor (right, then left): |omega_m| - onset of the voltage
  /// limit, and |omega_m| - V_s / K_m where the amplitude reaches 0 (StepperMotorTpl).
  static constexpr int kSwitches = 4;

  StepperPairTpl() : motor_(StepperTpl<Scalar>{}, Scalar(1)) {}
  /// Two motors with the parameters `stepper` behind gearboxes of ratio `gear_ratio` [-].
  StepperPairTpl(const StepperTpl<Scalar> &stepper, Scalar gear_ratio) : motor_(stepper, gear_ratio) {}
  /// The motors of a model's `stepper` and `motor.gear_ratio` parameters.
  /// Precondition (not checked: no exceptions here): model.stepper().has_value().
  explicit StepperPairTpl(const DriveModelTpl<Scalar> &model)
      : motor_(*model.stepper(), model.params().motor.gear_ratio) {}

  /// One motor (both are alike).
  const StepperMotorTpl<Scalar> &motor() const { return motor_; }

  /// (tau_r, tau_l) [N m] on the wheel axles for the commanded wheel angles theta_cmd [rad] at
  /// the coordinates q and rates v (docs/model.md section 13: tau = N T_m). With J, also d tau / d(q, v)
  /// (only the wheel angles and their rates enter); with dtau_dcmd, d tau_i / d theta_cmd_i.
  Vector2<Scalar> torque(const Vector2<Scalar> &theta_cmd, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
                         InputJacobianTpl<Scalar> *J = nullptr, Vector2<Scalar> *dtau_dcmd = nullptr) const {
    Vector2<Scalar> tau;
    Scalar dth[2] = {0, 0}, dthd[2] = {0, 0}, dcmd[2] = {0, 0};
    const auto &wheel = layout::wheel_coordinate;
    for (int i = 0; i < 2; ++i)
      tau[i] =
          motor_.wheel_torque(theta_cmd[i], Scalar(q[wheel[i]]), Scalar(v[wheel[i]]), J ? &dth[i] : nullptr,
                              J ? &dthd[i] : nullptr, dtau_dcmd ? &dcmd[i] : nullptr);
    if (J) {
      J->setZero();
      for (int i = 0; i < 2; ++i) {
        (*J)(i, wheel[i]) = dth[i];
        (*J)(i, NQ + wheel[i]) = dthd[i];
      }
    }
    if (dtau_dcmd) *dtau_dcmd = Vector2<Scalar>(dcmd[0], dcmd[1]);
    return tau;
  }

  /// The switching functions at the rates v (kSwitches values into g).
  void switching(const Vector7<Scalar> &v, Scalar *g) const {
    using std::abs;
    const Scalar n = motor_.gear_ratio();
    const Scalar wr = abs(n * Scalar(v[coord::THETA_R])), wl = abs(n * Scalar(v[coord::THETA_L]));
    g[0] = wr - motor_.voltage_limit_onset();
    g[1] = wr - motor_.amplitude_zero_speed();
    g[2] = wl - motor_.voltage_limit_onset();
    g[3] = wl - motor_.amplitude_zero_speed();
  }

  /// Load angles delta = N_r N (theta_cmd - theta) [electrical rad] (right, left).
  Vector2<Scalar> load_angle(const Vector2<Scalar> &theta_cmd, const Vector7<Scalar> &q) const {
    return {motor_.load_angle(theta_cmd[0], Scalar(q[coord::THETA_R])),
            motor_.load_angle(theta_cmd[1], Scalar(q[coord::THETA_L]))};
  }
  /// The torque amplitude at the wheel, N T_0(N thetadot) [N m] (right, left).
  Vector2<Scalar> torque_limit(const Vector7<Scalar> &v) const {
    return {motor_.wheel_torque_limit(Scalar(v[coord::THETA_R])),
            motor_.wheel_torque_limit(Scalar(v[coord::THETA_L]))};
  }

private:
  StepperMotorTpl<Scalar> motor_;
};
using StepperPair = StepperPairTpl<double>; ///< StepperPairTpl in double

/// The open-loop stepper drive (docs/model.md section 13, `ricimaf-sim drive`): the step-rate command
/// is a wheel-rate profile eta_cmd(t) (a motion file's wheel_rates), the commanded wheel angles
/// theta_cmd(t) = theta(0) + integral of eta_cmd from 0 (piecewise quadratic), and the wheel
/// torques those of the two motors. An input of input.hpp: state dependent (the wheel angles and
/// rates), events at the profile's breakpoints, four switching functions.
/// \tparam Storage the profile's storage (BreakpointView: caller-owned; a container: owned).
template <typename Scalar, typename Storage = BreakpointView<Scalar>>
class StepperDriveTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = true;
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = StepperPairTpl<Scalar>::kSwitches;
  using Profile = PiecewiseLinearTpl<Scalar, Storage>; ///< the commanded wheel rates [rad/s against s]
                                                       ///< (docs/model.md section 13)

  /// \param motors the two motors (docs/model.md section 13).
  /// \param command the step-rate command as wheel rates (dtheta_r, dtheta_l) [rad/s] against t [s].
  /// \param theta0 the wheel angles at t = 0 [rad] (the rotors sit at the commanded angle: load
  ///        angle 0, docs/model.md section 13).
  StepperDriveTpl(const StepperPairTpl<Scalar> &motors, Profile command, const Vector2<Scalar> &theta0)
      : motors_(motors), command_(std::move(command)), theta0_(theta0),
        F0_(command_.antiderivative(Scalar(0))) {}

  /// The commanded wheel angles theta_cmd(t) [rad].
  Vector2<Scalar> theta_cmd(Scalar t) const {
    const int k = command_.segment(t);
    if (k != cache_seg_) { // antiderivative at the start of t's segment, reused until t leaves it
      cache_seg_ = k;
      cache_F_ = k < 0 ? Vector2<Scalar>::Zero() : command_.antiderivative(command_[k].t);
    }
    const Vector2<Scalar> F =
        k < 0 ? command_.antiderivative(t) : command_.antiderivative_from(t, k, k, cache_F_);
    return theta0_ + (F - F0_);
  }
  /// The commanded wheel rates eta_cmd(t) [rad/s].
  Vector2<Scalar> eta_cmd(Scalar t) const { return command_.value(t); }

  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  Vector2<Scalar> torque(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
                         InputJacobianTpl<Scalar> *J = nullptr) const {
    return motors_.torque(theta_cmd(t), q, v, J);
  }
  /// The first event time after t [s], +inf if none (the Input concept, input.hpp).
  Scalar next_event(Scalar t) const {
    return command_.next_breakpoint_after(t, std::numeric_limits<Scalar>::infinity());
  }
  /// Nothing to sample: the torques do not depend on the state (the Input concept, input.hpp).
  void sample(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &) {}
  /// The switching functions g_i, whose sign changes mark kinks of tau in the state (the Input concept,
  /// input.hpp).
  void switching(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &v, Scalar *g) const {
    motors_.switching(v, g);
  }

  /// The two motors (docs/model.md section 13).
  const StepperPairTpl<Scalar> &motors() const { return motors_; }
  /// The step-rate command as wheel rates [rad/s against s].
  const Profile &command() const { return command_; }

private:
  StepperPairTpl<Scalar> motors_;
  Profile command_;
  Vector2<Scalar> theta0_;
  Vector2<Scalar> F0_; ///< the command's antiderivative at t = 0 [rad]
  mutable int cache_seg_ = -2;
  mutable Vector2<Scalar> cache_F_ = Vector2<Scalar>::Zero();
};
using StepperDrive = StepperDriveTpl<double>; ///< StepperDriveTpl in double

} // namespace ricimaf
