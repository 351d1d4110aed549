/// \file component.hpp
/// \brief Inputs with continuous states of their own (components): the interface, the adapters
///        the integrators call, and the augmented right-hand side of the reduced ODE.
///
/// An input (input.hpp: a torque profile, a stepper drive, a closed-loop controller, a motor
/// model) may declare continuous states z of its own, as a Drake system declares its continuous
/// state: the simulators concatenate them with the robot's and integrate them together (the rk
/// path over 9 + NZ states x = (q, eta, z), the IDA path over 19 + NZ unknowns y = (q, v, lambda,
/// z)). As in MuJoCo, where an actuator's activation lives in mjData beside qpos and qvel, the
/// states live in the integrator, not in the input object: the input is handed z with every call
/// and never stores it, so an integrator can evaluate it at trial states, redo a step or continue
/// it backwards (the IDA history rebuild) without the input noticing.
///
/// An input with states declares
///
///     static constexpr int kStates = NZ;        // NZ > 0 (absent or 0: no states, input.hpp)
///
/// and has, with Z = Eigen::Matrix<Scalar, NZ, 1> (ComponentStateTpl<Scalar, NZ>):
///
///     Vector2<Scalar> torque(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
///                            InputJacobianTpl<Scalar> *J = nullptr,
///                            Eigen::Matrix<Scalar, 2, NZ> *Jz = nullptr) const;
///     Z state_rate(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
///                  Eigen::Matrix<Scalar, NZ, 14> *Jqv = nullptr,
///                  Eigen::Matrix<Scalar, NZ, NZ> *Jz = nullptr) const;
///     Z initial_state() const;                  // z at the start time
///     void sample(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z);
///     void switching(Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
///                    Scalar *g) const;
///     Scalar next_event(Scalar t) const;        // as in input.hpp
///
/// - torque(): the wheel torques [N m] as for a stateless input, now also of z; J receives
///   d tau / d(q, v) (2 x 14, as input.hpp), Jz d tau / dz (2 x NZ). Null pointers cost nothing.
/// - state_rate(): dz/dt = f_z(t, q, v, z) in the states' units per second; Jqv receives
///   d f_z / d(q, v) (NZ x 14: q columns, then v columns), Jz d f_z / dz (NZ x NZ).
/// - The states' units are the component's (a torque lag's N m, a phase current's A); the
///   integrators' absolute tolerance applies to them as to the robot's state, so a component
///   whose states are far from unit scale should say so in its documentation.
///
/// The integrators only call the free functions of namespace `component` below, which forward
/// to the stateless members of input.hpp when NZ = 0, so a stateless input compiles to exactly
/// what it did before components existed (the same instructions, byte-identical results).
#pragma once

#include <type_traits>

#include <Eigen/Core>

#include "ricimaf/dynamics.hpp"
#include "ricimaf/input.hpp"

namespace ricimaf {

/// The largest number of states an input may declare (a row's state vector has this capacity,
/// trajectory.hpp: fixed storage, no heap). Two stepper motors' phase currents are 4.
constexpr int kMaxComponentStates = 16;

/// Input::kStates when the input has it, else 0 (see the file comment).
template <typename Input, typename = void>
struct input_states : std::integral_constant<int, 0> {};
template <typename Input>
struct input_states<Input, std::void_t<decltype(Input::kStates)>>
    : std::integral_constant<int, int(Input::kStates)> {
  static_assert(int(Input::kStates) >= 0 && int(Input::kStates) <= kMaxComponentStates,
                "an input declares 0 to kMaxComponentStates continuous states");
};

/// The continuous states of a component (NZ of them; NZ = 0 is an empty vector, no storage).
template <typename Scalar, int NZ>
using ComponentStateTpl = Eigen::Matrix<Scalar, NZ, 1>;

/// The states of an input type, for Scalar.
template <typename Scalar, typename Input>
using InputStateTpl = ComponentStateTpl<Scalar, input_states<Input>::value>;

namespace component {

/// The input's torques [N m] at (t, q, v, z); J (optional) d tau / d(q, v), Jz (optional)
/// d tau / dz. For NZ = 0, input.torque(t, q, v, J) (z and Jz are empty).
template <typename Scalar, typename Input, int NZ = input_states<Input>::value>
Vector2<Scalar> torque(const Input &input, Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
                       const ComponentStateTpl<Scalar, NZ> &z, InputJacobianTpl<Scalar> *J = nullptr,
                       Eigen::Matrix<Scalar, 2, NZ> *Jz = nullptr) {
  if constexpr (NZ == 0) {
    (void)z, (void)Jz;
    return input.torque(t, q, v, J);
  } else {
    return input.torque(t, q, v, z, J, Jz);
  }
}

/// dz/dt at (t, q, v, z), with the optional Jacobians d f_z / d(q, v) (NZ x 14) and d f_z / dz.
/// Empty for NZ = 0.
template <typename Scalar, typename Input, int NZ = input_states<Input>::value>
ComponentStateTpl<Scalar, NZ> state_rate(const Input &input, Scalar t, const Vector7<Scalar> &q,
                                         const Vector7<Scalar> &v, const ComponentStateTpl<Scalar, NZ> &z,
                                         Eigen::Matrix<Scalar, NZ, 14> *Jqv = nullptr,
                                         Eigen::Matrix<Scalar, NZ, NZ> *Jz = nullptr) {
  if constexpr (NZ == 0) {
    (void)input, (void)t, (void)q, (void)v, (void)Jqv, (void)Jz;
    return z;
  } else {
    return input.state_rate(t, q, v, z, Jqv, Jz);
  }
}

/// The states at the start of a run (empty for NZ = 0).
template <typename Scalar, typename Input, int NZ = input_states<Input>::value>
ComponentStateTpl<Scalar, NZ> initial_state(const Input &input) {
  if constexpr (NZ == 0) {
    (void)input;
    return ComponentStateTpl<Scalar, 0>();
  } else {
    return input.initial_state();
  }
}

/// The input samples the state at an event (input.hpp, sample()).
template <typename Scalar, typename Input, int NZ = input_states<Input>::value>
void sample(Input &input, Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
            const ComponentStateTpl<Scalar, NZ> &z) {
  if constexpr (NZ == 0) {
    (void)z;
    input.sample(t, q, v);
  } else {
    input.sample(t, q, v, z);
  }
}

/// The input's switching functions g_i(t, q, v, z), i < Input::kSwitches (input.hpp).
template <typename Scalar, typename Input, int NZ = input_states<Input>::value>
void switching(const Input &input, Scalar t, const Vector7<Scalar> &q, const Vector7<Scalar> &v,
               const ComponentStateTpl<Scalar, NZ> &z, Scalar *g) {
  if constexpr (NZ == 0) {
    (void)z;
    input.switching(t, q, v, g);
  } else {
    input.switching(t, q, v, z, g);
  }
}

} // namespace component

/// The right-hand side of the reduced ODE augmented with the input's states, x = (q, eta, z)
/// (9 + NZ): (qdot, etadot, zdot) = (S(q) eta, reduced_dynamics(sigma, eta, tau(t, q, qdot, z)),
/// f_z(t, q, qdot, z)) (docs/model.md section 7 for the robot's part). For NZ = 0 exactly
/// reduced_ode_rate() (dynamics.hpp).
template <typename Scalar, typename Derived, typename Input>
Eigen::Matrix<Scalar, 9 + input_states<Input>::value, 1>
augmented_ode_rate(const ModelTpl<Scalar> &model, Scalar t, const Eigen::MatrixBase<Derived> &x,
                   const Input &input) {
  constexpr int NZ = input_states<Input>::value;
  if constexpr (NZ == 0) {
    return reduced_ode_rate(model, t, x, input);
  } else {
    Eigen::Matrix<Scalar, 9 + NZ, 1> xd;
    const SinCos<Scalar> sc{Scalar(x[coord::SIGMA])};
    const Vector7<Scalar> q = x.template head<7>();
    const Vector2<Scalar> eta(x[7], x[8]);
    const ComponentStateTpl<Scalar, NZ> z = x.template tail<NZ>();
    const Vector7<Scalar> qdot = coordinate_rates(model, q, eta);
    xd.template head<7>() = qdot;
    xd.template segment<2>(7) = reduced_dynamics(model, sc, eta, component::torque(input, t, q, qdot, z));
    xd.template tail<NZ>() = component::state_rate(input, t, q, qdot, z);
    return xd;
  }
}

} // namespace ricimaf
