/// \file input.hpp
/// \brief The wheel-torque input of the simulators: tau(t, q, v), its optional Jacobian, the events
///        where the integrators stop and restart, and the first implementations.
///
/// An *input* for scalar type Scalar is any type with these members (a compile-time interface: the
/// integrators are templates on it, so a time-only profile costs nothing for the state arguments it
/// ignores):
///
///     static constexpr bool kStateDependent;    // false: tau depends on t only (no Jacobian terms)
///     static constexpr int kSwitches;           // number of switching functions (0: none)
///     Vector2<Scalar> torque(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
///                            InputJacobianTpl<Scalar> *J = nullptr) const;
///     Scalar next_event(Scalar t) const;        // the first event time > t, +inf if none
///     void sample(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v);
///     void switching(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, Scalar *g) const;
///
/// - torque(): the wheel torques (tau_r, tau_l) [N m] on the axles (docs/model.md section 7: B tau)
///   at time t [s], coordinates q and coordinate rates v = qdot [m/s, rad/s]. When J is not null,
///   also d tau / d(q, v) into it (2 x 14: the q columns, then the v columns); a null J must cost
///   nothing (manif's optional-Jacobian pattern).
/// - next_event(): the times where tau(t, ...) has a kink or a jump in t (profile breakpoints,
///   controller samples). Both integrators stop exactly there and restart their step history
///   (docs/model.md section 8: consistent values again), so no step spans one.
/// - sample(): called by the integrators at the start time and at every event time they reach,
///   with the state there, before they integrate on: a discrete-time controller samples its
///   sensors and sets the output it holds until the next event (zero-order hold). The row written
///   at an event time shows the torque after the sample. A stateless input does nothing.
/// - switching(): g_i(t, q, v) for i < kSwitches, functions of the state whose sign changes mark
///   kinks of tau in the state (e.g. where a motor's voltage limit begins); an integrator that
///   supports them stops where one changes sign and restarts there.
///
/// Optional member:
///
///     static constexpr bool kContinuousAtEvents;   // default false
///
/// true promises that tau(t, q, v) is continuous in t across every event whatever sample() does
/// there (a controller commanding a continuous step-rate profile: only the torque's derivatives
/// change at a sample). Both integrators still stop at each event and call sample(), but keep
/// their step history (the solution's first derivatives do not jump), instead of restarting from
/// consistent values as they must where the torque jumps (a zero-order-hold torque).
/// input_continuous_at_events<Input>::value reads it.
///
///     static constexpr bool kExtendsBackwards;     // default false
///
/// true promises that the law an event's sample() sets for [t_k, t_{k+1}) extends smoothly to
/// times before t_k: torque(t, q, v) for t < t_k, called after the sample, is that law's
/// continuation (a zero-order hold: the same torques; a step-rate ramp: the same polynomial in t),
/// so the solution under the new law can be continued backwards from t_k. IDA
/// (ida/integrator.hpp, Options::rebuild_history_at_events) uses that to rebuild its step history
/// at a sample and keep its order and step size there, where the torque (or one of its
/// derivatives) jumps. input_extends_backwards<Input> reads it.
///
/// Simulators own their input (they hold it by value); an input may itself hold a view of
/// caller-owned data (BreakpointView), or own it (a host-side container).
#pragma once

#include <limits>
#include <type_traits>
#include <utility>

#include "ricimaf/profile.hpp"

namespace ricimaf {

/// Input::kContinuousAtEvents when the input has it, else false (see the file comment).
template <typename Input, typename = void>
struct input_continuous_at_events : std::false_type {};
template <typename Input>
struct input_continuous_at_events<Input, std::void_t<decltype(Input::kContinuousAtEvents)>>
    : std::integral_constant<bool, bool(Input::kContinuousAtEvents)> {};

/// Input::kExtendsBackwards when the input has it, else false (see the file comment).
template <typename Input, typename = void>
struct input_extends_backwards : std::false_type {};
template <typename Input>
struct input_extends_backwards<Input, std::void_t<decltype(Input::kExtendsBackwards)>>
    : std::integral_constant<bool, bool(Input::kExtendsBackwards)> {};

/// d tau / d(q, v) (2 x 14) [N m / m, N m / rad, N m s / m, N m s / rad]: columns 0-6 the
/// coordinates q, columns 7-13 their rates v.
template <typename Scalar>
using InputJacobianTpl = Eigen::Matrix<Scalar, 2, 14>;
using InputJacobian = InputJacobianTpl<double>; ///< InputJacobianTpl in double

/// Wheel torques held constant (tau_r, tau_l) [N m]: no events, no state dependence.
template <typename Scalar>
class ConstantTorqueTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = false;
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = 0;

  ConstantTorqueTpl() = default;
  /// Torques tau = (tau_r, tau_l) [N m] held for all t.
  explicit ConstantTorqueTpl(const Vector2<Scalar> &tau) : tau_(tau) {}

  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  Vector2<Scalar> torque(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &,
                         InputJacobianTpl<Scalar> *J = nullptr) const {
    if (J) J->setZero();
    return tau_;
  }
  /// The first event time after t [s], +inf if none (the Input concept, input.hpp).
  Scalar next_event(Scalar) const { return std::numeric_limits<Scalar>::infinity(); }
  /// Nothing to sample: the torques do not depend on the state (the Input concept, input.hpp).
  void sample(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &) {}
  /// No switching functions (the Input concept, input.hpp).
  void switching(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &, Scalar *) const {}

private:
  Vector2<Scalar> tau_ = Vector2<Scalar>::Zero();
};
using ConstantTorque = ConstantTorqueTpl<double>; ///< ConstantTorqueTpl in double

/// The torques of a scenario file (docs/files.md): a piecewise-linear profile of t, whose
/// breakpoints are the events.
/// \tparam Storage the profile's storage (BreakpointView: caller-owned; a container: owned).
template <typename Scalar, typename Storage = BreakpointView<Scalar>>
class TorqueProfileTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = false;
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = 0;
  using Profile = PiecewiseLinearTpl<Scalar, Storage>; ///< the breakpoints of the torques [N m against s]

  TorqueProfileTpl() = default;
  /// Implicit: a profile of torques is a torque input.
  TorqueProfileTpl(Profile profile) : profile_(std::move(profile)) {}

  /// The wheel torques (tau_r, tau_l) [N m] at (t, q, v), and their Jacobian into J when it is given (the
  /// Input concept, input.hpp).
  Vector2<Scalar> torque(Scalar t, const Vector7<Scalar> &, const Vector7<Scalar> &,
                         InputJacobianTpl<Scalar> *J = nullptr) const {
    if (J) J->setZero();
    return profile_.value(t);
  }
  /// The first event time after t [s], +inf if none (the Input concept, input.hpp).
  Scalar next_event(Scalar t) const {
    return profile_.next_breakpoint_after(t, std::numeric_limits<Scalar>::infinity());
  }
  /// Nothing to sample: the torques do not depend on the state (the Input concept, input.hpp).
  void sample(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &) {}
  /// No switching functions (the Input concept, input.hpp).
  void switching(Scalar, const Vector7<Scalar> &, const Vector7<Scalar> &, Scalar *) const {}

  /// The torque profile [N m against s].
  const Profile &profile() const { return profile_; }

private:
  Profile profile_;
};
using TorqueProfile = TorqueProfileTpl<double>; ///< TorqueProfileTpl in double

/// A torque profile over a view of `count` caller-owned breakpoints (they must outlive its use).
template <typename Scalar>
TorqueProfileTpl<Scalar> torque_profile(const BreakpointTpl<Scalar> *points, int count) {
  return TorqueProfileTpl<Scalar>(PiecewiseLinearTpl<Scalar>(points, count));
}

} // namespace ricimaf
