/// \file params.hpp
/// \brief The robot's parameters (docs/model.md section 3), their validation, and the derived
///        constants every other core header uses.
///
/// Part of `ricimaf::core`: Eigen-free even, no heap; exceptions only where the compiler has them
/// (the ModelTpl constructor's InvalidParameter), ModelTpl::create() for builds without. The
/// stepper motors' parameters are not the robot's: stepper.hpp has them, drive_params.hpp holds
/// both (what a parameter file gives).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#if defined(__cpp_exceptions)
#include <stdexcept>
#endif

#include "ricimaf/validation.hpp"

namespace ricimaf {

/// Geometry of the robot (docs/model.md section 3), all in metres.
template <typename Scalar>
struct GeometryTpl {
  Scalar wheel_radius = Scalar(0.04); ///< r [m], driven wheel radius (paper: 4 cm)
  Scalar track_width = Scalar(0.20);  ///< l [m], distance between the driven wheel centres (paper: 20 cm)
  Scalar com_offset = Scalar(0.02);   ///< a [m], chassis CoM ahead of O along x_b (estimate)
  /// P = a + b [m], swivel axis ahead of O (estimate; < 0: rear caster).
  Scalar caster_pivot_offset = Scalar(0.10);
  Scalar caster_trail = Scalar(0.02);          ///< d [m], swivel axis to caster wheel centre (estimate)
  Scalar caster_wheel_radius = Scalar(0.0125); ///< r_c [m], caster wheel radius (estimate)
  Scalar com_height = Scalar(0.05); ///< h_G [m], height of the whole robot's CoM (estimate; loads only)
};

/// Masses [kg] and inertias [kg m^2] of the five bodies (docs/model.md section 3, all estimates).
template <typename Scalar>
struct InertiaTpl {
  Scalar chassis_mass = Scalar(1.5);          ///< m_c [kg]
  Scalar chassis_yaw_inertia = Scalar(0.012); ///< I_c [kg m^2], about the vertical through C
  Scalar wheel_mass = Scalar(0.06);           ///< m_w [kg], each driven wheel
  Scalar wheel_spin_inertia = Scalar(4.8e-5); ///< J_w [kg m^2], each driven wheel about its axle
  Scalar wheel_yaw_inertia = Scalar(2.5e-5);  ///< I_wd [kg m^2], each driven wheel about a vertical diameter
  Scalar fork_mass = Scalar(0.01);            ///< m_f [kg], CoM on the swivel axis
  Scalar fork_yaw_inertia = Scalar(1.0e-6);   ///< I_f [kg m^2], about the swivel axis
  Scalar caster_wheel_mass = Scalar(0.015);   ///< m_cw [kg]
  Scalar caster_wheel_spin_inertia = Scalar(1.17e-6); ///< J_c [kg m^2], about its axle
  Scalar caster_wheel_yaw_inertia = Scalar(5.9e-7);   ///< I_cd [kg m^2], about a vertical diameter
};

/// Drive train (docs/model.md section 3). Neutral values: rotor_inertia 0, gear_ratio 1.
template <typename Scalar>
struct MotorTpl {
  Scalar rotor_inertia = Scalar(5.4e-6); ///< J_m [kg m^2], motor rotor (NEMA-17 class stepper, estimate)
  Scalar gear_ratio = Scalar(1.0);       ///< N [-], motor turns per wheel turn
};

/// Friction (docs/model.md section 3). Neutral values: 0, 0, 0.8.
template <typename Scalar>
struct FrictionTpl {
  Scalar axle_viscous = Scalar(0.0);   ///< c_w [N m s/rad], at each driven axle
  Scalar swivel_viscous = Scalar(0.0); ///< c_s [N m s/rad], at the caster swivel
  Scalar ground_mu = Scalar(0.8);      ///< mu [-], floor friction coefficient (slip checks only)
};

/// All parameters of the robot. Default-constructed, it holds the RICIMAF values of docs/model.md
/// section 3. Plain values: ModelTpl validates them and derives its constants from them. The
/// stepper motors that may drive its wheels are DriveParamsTpl's (drive_params.hpp).
template <typename Scalar>
struct ParamsTpl {
  GeometryTpl<Scalar> geometry; ///< r, l, a, p, d, r_c, h_G [m] (docs/model.md section 3)
  InertiaTpl<Scalar>
      inertia;            ///< the five bodies' masses [kg] and inertias [kg m^2] (docs/model.md section 3)
  MotorTpl<Scalar> motor; ///< the drive train: J_m [kg m^2], N [-]
  FrictionTpl<Scalar> friction; ///< c_w, c_s [N m s/rad], mu [-]

  /// p = a + b [m]: the swivel axis position along x_b.
  Scalar pivot() const { return geometry.caster_pivot_offset; }
  /// J_w + N^2 J_m [kg m^2]: effective spin inertia of one driven wheel (docs/model.md section 3).
  Scalar effective_wheel_spin_inertia() const {
    return inertia.wheel_spin_inertia + motor.gear_ratio * motor.gear_ratio * motor.rotor_inertia;
  }
  /// m = m_c + 2 m_w + m_f + m_cw [kg]: total mass (docs/model.md section 10).
  Scalar total_mass() const {
    return inertia.chassis_mass + Scalar(2) * inertia.wheel_mass + inertia.fork_mass +
           inertia.caster_wheel_mass;
  }

  /// The same parameters in another scalar type (e.g. `params.template cast<float>()`).
  template <typename Other>
  ParamsTpl<Other> cast() const {
    ParamsTpl<Other> o;
    o.geometry = {Other(geometry.wheel_radius), Other(geometry.track_width),
                  Other(geometry.com_offset),   Other(geometry.caster_pivot_offset),
                  Other(geometry.caster_trail), Other(geometry.caster_wheel_radius),
                  Other(geometry.com_height)};
    o.inertia = {Other(inertia.chassis_mass),
                 Other(inertia.chassis_yaw_inertia),
                 Other(inertia.wheel_mass),
                 Other(inertia.wheel_spin_inertia),
                 Other(inertia.wheel_yaw_inertia),
                 Other(inertia.fork_mass),
                 Other(inertia.fork_yaw_inertia),
                 Other(inertia.caster_wheel_mass),
                 Other(inertia.caster_wheel_spin_inertia),
                 Other(inertia.caster_wheel_yaw_inertia)};
    o.motor = {Other(motor.rotor_inertia), Other(motor.gear_ratio)};
    o.friction = {Other(friction.axle_viscous), Other(friction.swivel_viscous), Other(friction.ground_mu)};
    return o;
  }
};

using Params = ParamsTpl<double>; ///< ParamsTpl in double
using Paramsf = ParamsTpl<float>; ///< ParamsTpl in float

/// Calls `f(key, value_ref, range)` for every parameter, in parameter-file order. The one list
/// of keys and ranges that validate() and the YAML loader both use.
/// `P` is `ParamsTpl<Scalar>` or `const ParamsTpl<Scalar>`.
template <typename P, typename F>
void for_each_parameter(P &p, F &&f) {
  f("geometry.wheel_radius", p.geometry.wheel_radius, Range::Positive);
  f("geometry.track_width", p.geometry.track_width, Range::Positive);
  f("geometry.com_offset", p.geometry.com_offset, Range::Finite);
  f("geometry.caster_pivot_offset", p.geometry.caster_pivot_offset, Range::Finite);
  f("geometry.caster_trail", p.geometry.caster_trail, Range::Positive);
  f("geometry.caster_wheel_radius", p.geometry.caster_wheel_radius, Range::Positive);
  f("geometry.com_height", p.geometry.com_height, Range::NonNegative);
  f("inertia.chassis_mass", p.inertia.chassis_mass, Range::Positive);
  f("inertia.chassis_yaw_inertia", p.inertia.chassis_yaw_inertia, Range::Positive);
  f("inertia.wheel_mass", p.inertia.wheel_mass, Range::NonNegative);
  f("inertia.wheel_spin_inertia", p.inertia.wheel_spin_inertia, Range::NonNegative);
  f("inertia.wheel_yaw_inertia", p.inertia.wheel_yaw_inertia, Range::NonNegative);
  f("inertia.fork_mass", p.inertia.fork_mass, Range::NonNegative);
  f("inertia.fork_yaw_inertia", p.inertia.fork_yaw_inertia, Range::NonNegative);
  f("inertia.caster_wheel_mass", p.inertia.caster_wheel_mass, Range::NonNegative);
  f("inertia.caster_wheel_spin_inertia", p.inertia.caster_wheel_spin_inertia, Range::NonNegative);
  f("inertia.caster_wheel_yaw_inertia", p.inertia.caster_wheel_yaw_inertia, Range::NonNegative);
  f("motor.rotor_inertia", p.motor.rotor_inertia, Range::NonNegative);
  f("motor.gear_ratio", p.motor.gear_ratio, Range::Positive);
  f("friction.axle_viscous", p.friction.axle_viscous, Range::NonNegative);
  f("friction.swivel_viscous", p.friction.swivel_viscous, Range::NonNegative);
  f("friction.ground_mu", p.friction.ground_mu, Range::NonNegative);
}

/// Checks every parameter against docs/files.md's ranges; no exceptions, usable in firmware.
/// \return the first parameter out of range, or `ok`.
template <typename Scalar>
ParamCheck validate(const ParamsTpl<Scalar> &params) {
  FirstOutOfRange first;
  for_each_parameter(params, first);
  return first.result;
}

#if defined(__cpp_exceptions)
/// Thrown by the ModelTpl constructor when the parameters fail validate(); what() is the same
/// sentence the parameter-file loader gives for that key (without the file position).
class InvalidParameter : public std::invalid_argument {
public:
  /// The exception of a failed check, with describe()'s sentence as what().
  explicit InvalidParameter(const ParamCheck &check) : std::invalid_argument(describe(check).text) {}
};
#endif

/// What the ModelTpl constructor calls on invalid parameters when exceptions are off
/// (-fno-exceptions): a function that must not return normally (it may reset the controller).
/// Default: __builtin_trap() (no library call, nothing linked). Firmware that wants a status instead uses
/// ModelTpl::create().
using InvalidParameterHandler = void (*)(const ParamCheck &);
/// The handler in force (a reference: assign a function to replace the default trap).
inline InvalidParameterHandler &invalid_parameter_handler() {
  static InvalidParameterHandler handler = [](const ParamCheck &) { __builtin_trap(); };
  return handler;
}

/// What a validating constructor (ModelTpl's, DriveModelTpl's) does with a failed check: throws
/// InvalidParameter when exceptions are on; otherwise calls invalid_parameter_handler().
[[noreturn]] inline void reject_parameters(const ParamCheck &check) {
#if defined(__cpp_exceptions)
  throw InvalidParameter(check);
#else
  invalid_parameter_handler()(check);
  __builtin_trap(); // the handler must not return
#endif
}

/// The robot: its parameters (docs/model.md section 3), validated, and the constants derived from them
/// once (the products that appear in the mass matrix of docs/model.md section 6). Every physics
/// function takes a ModelTpl, so it never recomputes them. Immutable: the accessors are read-only,
/// so the cache cannot disagree with the parameters; to change a parameter, build a new model
/// from modified ParamsTpl (which validates it again). There is no separate workspace ("Data")
/// object: every function of the core returns its fixed-size result by value.
///
/// Notation (docs/model.md section 3): r, l, a, p = a + b, d, r_c; masses m_c, m_w, m_f, m_cw.
template <typename Scalar>
class ModelTpl {
public:
  /// The RICIMAF values of docs/model.md section 3 (ParamsTpl's defaults).
  ModelTpl() { derive(); }

  /// Validates `prm` (validate(): docs/files.md's ranges) and derives the constants. On invalid
  /// parameters: throws InvalidParameter when exceptions are on; otherwise calls
  /// invalid_parameter_handler() (a trap by default). Firmware: see create().
  explicit ModelTpl(const ParamsTpl<Scalar> &prm) : params_(prm) {
    const ParamCheck check = validate(prm);
    if (!check.ok) reject_parameters(check);
    derive();
  }

  /// The firmware form of the validating constructor: no exception, no abort. On success `out`
  /// holds the model of `prm`; on failure `out` is unchanged. \return the outcome of validate().
  static ParamCheck create(const ParamsTpl<Scalar> &prm, ModelTpl &out) {
    const ParamCheck check = validate(prm);
    if (check.ok) {
      out.params_ = prm;
      out.derive();
    }
    return check;
  }

  /// The same model in another scalar type (e.g. `model.template cast<float>()`).
  template <typename Other>
  ModelTpl<Other> cast() const {
    return ModelTpl<Other>(params_.template cast<Other>());
  }

  /// The parameters the model was built from (validated).
  const ParamsTpl<Scalar> &params() const { return params_; }
  Scalar r() const { return r_; }           ///< wheel radius r [m]
  Scalar l() const { return l_; }           ///< track width l [m]
  Scalar a() const { return a_; }           ///< chassis CoM offset a [m]
  Scalar p() const { return p_; }           ///< swivel axis offset p = a + b [m]
  Scalar d() const { return d_; }           ///< caster trail d [m]
  Scalar rc() const { return rc_; }         ///< caster wheel radius r_c [m]
  Scalar half_r() const { return half_r_; } ///< r/2 [m]: u per unit of (thetadot_r + thetadot_l) (eq. 15)
  Scalar inv_r() const { return inv_r_; }   ///< 1/r [1/m]
  Scalar inv_d() const { return inv_d_; }   ///< 1/d [1/m]
  Scalar inv_rc() const { return inv_rc_; } ///< 1/r_c [1/m]
  Scalar r_over_l() const {
    return r_over_l_;
  }                                     ///< r/l [-]: omega per unit of (thetadot_r - thetadot_l) (eq. 15)
  Scalar mass() const { return mass_; } ///< m [kg], total
  Scalar m_w_omega0() const {
    return m_w_omega0_;
  } ///< m_c a + (m_f + m_cw) p [kg m]: constant part of M_{w,omega}
  Scalar m_omega_omega0() const { return m_omega_omega0_; } ///< constant part of M_{omega,omega} [kg m^2]
  /// I_f + I_cd + m_cw d^2 [kg m^2]: M_{sigma,sigma}, constant part of M_{omega,sigma}
  Scalar m_sigma_sigma() const { return m_sigma_sigma_; }
  Scalar k() const { return k_; }               ///< m_cw d [kg m]: amplitude of the sigma-dependent entries
  Scalar kp() const { return kp_; }             ///< m_cw d p [kg m^2]
  Scalar j_wheel() const { return j_wheel_; }   ///< J_w + N^2 J_m [kg m^2]
  Scalar j_caster() const { return j_caster_; } ///< J_c [kg m^2]
  Scalar c_w() const { return c_w_; }           ///< axle viscous friction c_w [N m s/rad]
  Scalar c_s() const { return c_s_; }           ///< swivel viscous friction c_s [N m s/rad]
  Scalar xg0() const {
    return xg0_;
  }                                 ///< (m_c a + (m_f + m_cw) p) / m [m]: the mass centre's x at sigma = pi/2
  Scalar kg() const { return kg_; } ///< m_cw d / m [m]: the caster wheel's pull on the mass centre

private:
  void derive() {
    const auto &g = params_.geometry;
    const auto &in = params_.inertia;
    r_ = g.wheel_radius;
    l_ = g.track_width;
    a_ = g.com_offset;
    p_ = g.caster_pivot_offset;
    d_ = g.caster_trail;
    rc_ = g.caster_wheel_radius;
    half_r_ = r_ / Scalar(2);
    inv_r_ = Scalar(1) / r_;
    inv_d_ = Scalar(1) / d_;
    inv_rc_ = Scalar(1) / rc_;
    r_over_l_ = r_ / l_;
    mass_ = params_.total_mass();
    m_w_omega0_ = in.chassis_mass * a_ + (in.fork_mass + in.caster_wheel_mass) * p_;
    m_omega_omega0_ = in.chassis_yaw_inertia + in.chassis_mass * a_ * a_ +
                      in.wheel_mass * l_ * l_ / Scalar(2) + Scalar(2) * in.wheel_yaw_inertia +
                      in.fork_mass * p_ * p_ + in.fork_yaw_inertia + in.caster_wheel_yaw_inertia +
                      in.caster_wheel_mass * (p_ * p_ + d_ * d_);
    m_sigma_sigma_ = in.fork_yaw_inertia + in.caster_wheel_yaw_inertia + in.caster_wheel_mass * d_ * d_;
    k_ = in.caster_wheel_mass * d_;
    kp_ = k_ * p_;
    j_wheel_ = params_.effective_wheel_spin_inertia();
    j_caster_ = in.caster_wheel_spin_inertia;
    c_w_ = params_.friction.axle_viscous;
    c_s_ = params_.friction.swivel_viscous;
    xg0_ = m_w_omega0_ / mass_;
    kg_ = k_ / mass_;
  }

  ParamsTpl<Scalar> params_;
  Scalar r_, l_, a_, p_, d_, rc_, half_r_, inv_r_, inv_d_, inv_rc_, r_over_l_, mass_;
  Scalar m_w_omega0_, m_omega_omega0_, m_sigma_sigma_, k_, kp_, j_wheel_, j_caster_, c_w_, c_s_, xg0_, kg_;
};

using Model = ModelTpl<double>; ///< ModelTpl in double
using Modelf = ModelTpl<float>; ///< ModelTpl in float

/// Standard gravity g [m/s^2] (docs/model.md section 10).
template <typename Scalar>
constexpr Scalar gravity() {
  return Scalar(9.80665);
}

} // namespace ricimaf
