/// \file electrical_step_rate.hpp
/// \brief The closed loop's stepper drive with the phase currents as states (docs/model.md sections 14
///        and 15): the controller's step rate as in StepRateDriveTpl, the motors' torques from
///        their currents (ElectricalPairTpl), which are states of the run.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <cmath>
#include <limits>

#include "ricimaf/electrical_drive.hpp"
#include "ricimaf/tracking/closed_loop.hpp"

namespace ricimaf {
namespace tracking {

/// `drive.kind: stepper` on a robot whose `stepper.driver` is `current` or `voltage`: the step
/// rate of StepRateDriveTpl (ramping over each period when the acceleration is limited) is the
/// command of the drivers of docs/model.md section 15; the currents and the energy quadratures are the
/// component's states (electrical_drive.hpp). A component of component.hpp through ClosedLoopTpl,
/// which forwards the states.
///
/// Events of its own: with a microstepped table every microstep boundary of the command angle
/// (next_event() within the current period; on_event() holds the level of the interval that
/// starts there). Switching functions: the driver law's corners.
///
/// \tparam Stepped whether the driver's table is microstepped (`stepper.microsteps` > 0). With the
///   continuous table (false) the currents' rates are continuous across a control sample too (the
///   step rate is, so the reference currents and V_a are C1 in t): the integrators keep their
///   step history there, as for the section 13 drive. A microstep's voltage jumps, so a stepped
///   table restarts them at every event (true). Measured on lemniscate_kanayama_stepper.yaml with
///   the `current` driver, rk: 747 222 steps restarting at each sample, docs/performance.md.
template <typename Scalar, bool Stepped = false>
class ElectricalStepRateDriveTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = true;
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = 4;
  /// Whether the drive has commanded wheel angles theta_cmd (PoseSensing::Steps possible).
  static constexpr bool kSteps = true;
  /// Whether a sample's law extends to earlier times (the Input concept, input.hpp).
  static constexpr bool kExtendsBackwards = false;
  /// Whether tau is continuous in t across its events (the Input concept, input.hpp).
  static constexpr bool kContinuousAtEvents = !Stepped;
  static constexpr int kStates = electrical_state::COUNT; ///< how many continuous states of its own it has
                                                          ///< (the component concept, component.hpp)
  using Z = ComponentStateTpl<Scalar, kStates>;           ///< its continuous states: the phase currents [A]
                                                          ///< (docs/model.md section 15)

  /// \param motors the motors; \param stepper their parameters (driver and table);
  /// \param ramp as StepRateDriveTpl.
  ElectricalStepRateDriveTpl(const StepperPairTpl<Scalar> &motors, const StepperTpl<Scalar> &stepper,
                             bool ramp)
      : rate_(motors, ramp), pair_(stepper, motors.motor().gear_ratio()) {}

  /// The wheel angles at the start [rad] (the rotors sit at the commanded angle, the currents at
  /// their references): needed before the first sample, for initial_state().
  void set_start_angles(const Vector2<Scalar> &theta0) {
    theta0_ = theta0;
    for (int m = 0; m < 2; ++m)
      level_[m] = electrics().table_level(pair_.per_wheel() * theta0[m]);
  }

  /// The two motors (docs/model.md section 13).
  const StepperPairTpl<Scalar> &motors() const { return rate_.motors(); }
  /// The phase electrics of one motor (docs/model.md section 15).
  const PhaseElectricsTpl<Scalar> &electrics() const { return pair_.electrics(); }
  /// The two motors' electrics.
  const ElectricalPairTpl<Scalar> &pair() const { return pair_; }
  /// Whether the step rate ramps over each period.
  bool ramp() const { return rate_.ramp(); }

  /// Starts at t0 [s] with the wheel angles theta0 [rad] and rates eta0 [rad/s] (the step-rate drive's
  /// start).
  void start(Scalar t0, const Vector2<Scalar> &theta0, const Vector2<Scalar> &eta0) {
    rate_.start(t0, theta0, eta0);
  }
  /// Takes the controller's wheel-rate command eta [rad/s] at the sample t [s] for the period [s] (the
  /// step-rate drive's command).
  template <typename Model, typename Estimate>
  void command(Scalar t, const Vector2<Scalar> &eta, Scalar period, const Vector2<Scalar> &ff,
               const Model &model, const Estimate &estimate) {
    rate_.command(t, eta, period, ff, model, estimate);
  }
  /// The commanded wheel angles theta_cmd(t) [rad].
  Vector2<Scalar> theta_cmd(Scalar t) const { return rate_.theta_cmd(t); }
  /// The commanded wheel rates eta_cmd(t) [rad/s].
  Vector2<Scalar> eta_cmd(Scalar t) const { return rate_.eta_cmd(t); }
  /// The commanded shaft speeds N eta_cmd(t) [rad/s].
  Vector2<Scalar> omega_cmd(Scalar t) const { return electrics().gear_ratio() * rate_.eta_cmd(t); }

  /// The table angles [electrical rad] at t (the held levels with a microstepped table).
  Vector2<Scalar> table_angles(Scalar t) const {
    const Vector2<Scalar> phi = pair_.per_wheel() * rate_.theta_cmd(t);
    return {electrics().table_angle(phi[0], level_[0]), electrics().table_angle(phi[1], level_[1])};
  }
  /// The phase voltages [V] of motor m at (t, z).
  PhasePairTpl<Scalar> voltages(Scalar t, int m, const Z &z) const {
    return electrics().voltages(table_angles(t)[m], omega_cmd(t)[m],
                                ElectricalPairTpl<Scalar>::currents(z, m));
  }

  /// The states z at the start time (the component concept, component.hpp).
  Z initial_state() const { return pair_.initial_state(table_angles_at_start()); }
  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  Vector2<Scalar> torque(Scalar, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
                         InputJacobianTpl<Scalar> *J = nullptr,
                         Eigen::Matrix<Scalar, 2, kStates> *Jz = nullptr) const {
    return pair_.torque(q, v, z, J, Jz);
  }
  /// dz/dt of its states in their units per second, with the Jacobians when asked (the component concept,
  /// component.hpp).
  Z state_rate(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
               Eigen::Matrix<Scalar, kStates, 14> *Jqv = nullptr,
               Eigen::Matrix<Scalar, kStates, kStates> *Jz = nullptr) const {
    return pair_.state_rate(table_angles(t), omega_cmd(t), q, v, z, Jqv, Jz);
  }
  /// The switching functions g_i, whose sign changes mark kinks of tau in the state (the Input concept,
  /// input.hpp).
  void switching(Scalar t, const Z &z, Scalar *g) const {
    pair_.switching(table_angles(t), omega_cmd(t), z, g);
  }

  /// The first microstep boundary after t and before `limit` (the next control sample) [s], or
  /// `limit`; the ramp's end splits the search (the command angle is one quadratic on each side).
  Scalar next_event(Scalar t, Scalar limit) const {
    if (electrics().microsteps() == 0) return limit;
    const Scalar kink = rate_.next_kink(t);
    const Scalar end = kink < limit ? kink : limit;
    const Scalar b = pair_.next_boundary(t, end, rate_.theta_cmd(t), rate_.eta_cmd(t), rate_.accel_cmd(t));
    if (b < end) return b;
    if (end < limit) { // past the ramp: the linear part up to the sample
      const Scalar b2 =
          pair_.next_boundary(end, limit, rate_.theta_cmd(end), rate_.eta_cmd(end), Vector2<Scalar>::Zero());
      return b2 < limit ? b2 : limit;
    }
    return limit;
  }
  /// At every event (after the sample's command, if there is one): the table levels of the
  /// interval from t to the next event `next` (at its midpoint).
  void on_event(Scalar t, Scalar next) {
    if (electrics().microsteps() == 0) return;
    const Scalar mid = Scalar(0.5) * (t + next);
    const Vector2<Scalar> phi = pair_.per_wheel() * rate_.theta_cmd(mid);
    for (int m = 0; m < 2; ++m)
      level_[m] = electrics().table_level(phi[m]);
  }

private:
  Vector2<Scalar> table_angles_at_start() const {
    const Vector2<Scalar> phi = pair_.per_wheel() * theta0_;
    return {electrics().table_angle(phi[0], level_[0]), electrics().table_angle(phi[1], level_[1])};
  }

  StepRateDriveTpl<Scalar> rate_;
  ElectricalPairTpl<Scalar> pair_;
  Vector2<Scalar> theta0_ = Vector2<Scalar>::Zero();
  Scalar level_[2] = {Scalar(0), Scalar(0)};
};

} // namespace tracking
} // namespace ricimaf
