/// \file inputs.hpp
/// \brief What a run starts from, as plain values (part of `ricimaf::run`, the host layer: the
///        standard library's containers are allowed here, the core's are fixed-size): the
///        scenario of `simulate` (torques in) and the motion of `inverse` (wheel rates in),
///        docs/files.md. The YAML loaders (ricimaf/io/) fill them; a binding may build them itself.
#pragma once

#include <vector>

#include "ricimaf/input.hpp"
#include "ricimaf/profile.hpp"
#include "ricimaf/types.hpp"

namespace ricimaf {
namespace run {

/// A piecewise-linear profile that owns its breakpoints.
using Profile = PiecewiseLinearTpl<double, std::vector<Breakpoint>>;
/// A torque input (input.hpp) that owns its breakpoints.
using OwnedTorqueProfile = TorqueProfileTpl<double, std::vector<Breakpoint>>;

/// A `simulate` input: initial state and a piecewise-linear torque profile.
struct Scenario {
  double duration = 0.0;    ///< [s], > 0
  double output_step = 0.0; ///< [s], > 0
  /// q(0) = (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, m, rad, rad, rad, rad, rad].
  Vector7<double> q0 = Vector7<double>::Zero();
  /// (dtheta_r, dtheta_l)(0) [rad/s]; the other rates follow from the constraints.
  Vector2<double> eta0 = Vector2<double>::Zero();
  /// Breakpoints (t [s], tau_r [N m], tau_l [N m]), at least one, strictly increasing t.
  std::vector<Breakpoint> torque;

  /// The torque profile, a view on `torque` (valid while this Scenario lives and is unchanged).
  PiecewiseLinear torque_profile() const { return PiecewiseLinear(torque.data(), int(torque.size())); }
  /// The torques as an input that owns a copy of the breakpoints.
  OwnedTorqueProfile torque_input() const { return OwnedTorqueProfile(Profile(torque)); }
};

/// An `inverse` (or stepper `drive`) input: initial configuration and a piecewise-linear
/// wheel-rate profile.
struct Motion {
  double duration = 0.0;    ///< [s], > 0
  double output_step = 0.0; ///< [s], > 0
  /// q(0) [m, rad], as in Scenario; the initial wheel rates are the profile's value at t = 0.
  Vector7<double> q0 = Vector7<double>::Zero();
  /// Breakpoints (t [s], dtheta_r [rad/s], dtheta_l [rad/s]), at least one, strictly increasing t.
  std::vector<Breakpoint> wheel_rates;

  /// The wheel-rate profile, a view on `wheel_rates`.
  PiecewiseLinear wheel_rate_profile() const {
    return PiecewiseLinear(wheel_rates.data(), int(wheel_rates.size()));
  }
  /// The wheel-rate profile, owning a copy of the breakpoints.
  Profile owned_wheel_rate_profile() const { return Profile(wheel_rates); }
};

} // namespace run
} // namespace ricimaf
