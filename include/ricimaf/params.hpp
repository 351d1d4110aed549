/// \file params.hpp
/// \brief The robot's parameters (MODEL.md section 3), their validation, and the derived
///        constants every other core header uses.
///
/// Part of `ricimaf::core`: Eigen-free even, no heap, no exceptions.
#pragma once

#include <cmath>
#include <limits>

namespace ricimaf {

/// Geometry of the robot (MODEL.md section 3), all in metres.
template <typename Scalar>
struct GeometryTpl {
  Scalar wheel_radius = Scalar(0.04); ///< r [m], driven wheel radius (paper: 4 cm)
  Scalar track_width = Scalar(0.20);  ///< l [m], distance between the driven wheel centres (paper: 20 cm)
  Scalar com_offset = Scalar(0.02);   ///< a [m], chassis CoM ahead of O along x_b (estimate)
  Scalar caster_pivot_offset =
      Scalar(0.10);                   ///< p = a + b [m], swivel axis ahead of O (estimate; < 0: rear caster)
  Scalar caster_trail = Scalar(0.02); ///< d [m], swivel axis to caster wheel centre (estimate)
  Scalar caster_wheel_radius = Scalar(0.0125); ///< r_c [m], caster wheel radius (estimate)
  Scalar com_height = Scalar(0.05); ///< h_G [m], height of the whole robot's CoM (estimate; loads only)
};

/// Masses [kg] and inertias [kg m^2] of the five bodies (MODEL.md section 3, all estimates).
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

/// Drive train (MODEL.md section 3). Neutral values: rotor_inertia 0, gear_ratio 1.
template <typename Scalar>
struct MotorTpl {
  Scalar rotor_inertia = Scalar(5.4e-6); ///< J_m [kg m^2], motor rotor (NEMA-17 class stepper, estimate)
  Scalar gear_ratio = Scalar(1.0);       ///< N [-], motor turns per wheel turn
};

/// Friction (MODEL.md section 3). Neutral values: 0, 0, 0.8.
template <typename Scalar>
struct FrictionTpl {
  Scalar axle_viscous = Scalar(0.0);   ///< c_w [N m s/rad], at each driven axle
  Scalar swivel_viscous = Scalar(0.0); ///< c_s [N m s/rad], at the caster swivel
  Scalar ground_mu = Scalar(0.8);      ///< mu [-], floor friction coefficient (slip checks only)
};

template <typename Scalar>
struct StepperTpl; // the stepper drives (MODEL.md section 13), ricimaf/stepper.hpp

/// All parameters of the robot. Default-constructed, it holds the RICIMAF values of MODEL.md
/// section 3. Constant during a run (the Model half of a Model/Data split).
template <typename Scalar>
struct ParamsTpl {
  GeometryTpl<Scalar> geometry;
  InertiaTpl<Scalar> inertia;
  MotorTpl<Scalar> motor;
  FrictionTpl<Scalar> friction;
  StepperTpl<Scalar> stepper; ///< the wheel motors (MODEL.md section 13), used when has_stepper
  bool has_stepper = true;    ///< false when a parameter file has no `stepper:` section

  /// p = a + b [m]: the swivel axis position along x_b.
  Scalar pivot() const { return geometry.caster_pivot_offset; }
  /// J_w + N^2 J_m [kg m^2]: effective spin inertia of one driven wheel (MODEL.md section 3).
  Scalar effective_wheel_spin_inertia() const {
    return inertia.wheel_spin_inertia + motor.gear_ratio * motor.gear_ratio * motor.rotor_inertia;
  }
  /// m = m_c + 2 m_w + m_f + m_cw [kg]: total mass (MODEL.md section 10).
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
    o.stepper = stepper.template cast<Other>();
    o.has_stepper = has_stepper;
    return o;
  }
};

using Params = ParamsTpl<double>;
using Paramsf = ParamsTpl<float>;

/// The physical range a parameter must lie in (INTERFACE.md, "Parameter file").
enum class Range {
  Positive,    ///< finite and > 0
  NonNegative, ///< finite and >= 0
  Finite,      ///< any finite value
};

/// Text for a Range, for error messages: "> 0", ">= 0", "finite".
constexpr const char *range_text(Range r) {
  return r == Range::Positive ? "a finite number > 0"
                              : (r == Range::NonNegative ? "a finite number >= 0" : "a finite number");
}

/// Outcome of validate(): `ok` or the first parameter that is out of range.
struct ParamCheck {
  bool ok = true;
  const char *key = nullptr; ///< "section.key" as in the parameter file, e.g. "geometry.wheel_radius"
  double value = 0.0;        ///< the offending value
  Range allowed = Range::Finite;
};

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

/// True when `v` lies in `r`.
template <typename Scalar>
bool in_range(Scalar v, Range r) {
  if (!std::isfinite(v)) return false;
  if (r == Range::Positive) return v > Scalar(0);
  if (r == Range::NonNegative) return v >= Scalar(0);
  return true;
}

/// Checks every parameter against INTERFACE.md's ranges; no exceptions, usable in firmware.
/// \return the first parameter out of range, or `ok`.
template <typename Scalar>
ParamCheck validate(const ParamsTpl<Scalar> &params) {
  ParamCheck result;
  for_each_parameter(params, [&](const char *key, const Scalar &v, Range r) {
    if (result.ok && !in_range(v, r)) {
      result.ok = false;
      result.key = key;
      result.value = double(v);
      result.allowed = r;
    }
  });
  if (result.ok && params.has_stepper) return validate(params.stepper); // ricimaf/stepper.hpp
  return result;
}

/// Constants derived once from the parameters (the products that appear in the mass matrix of
/// MODEL.md section 6). Every physics function takes a ModelTpl, so it never recomputes them.
///
/// Notation (MODEL.md section 3): r, l, a, p = a + b, d, r_c; masses m_c, m_w, m_f, m_cw.
template <typename Scalar>
struct ModelTpl {
  ParamsTpl<Scalar> params;
  Scalar r, l, a, p, d, rc;    ///< geometry [m]
  Scalar half_r;               ///< r/2 [m]: u per unit of (thetadot_r + thetadot_l) (eq. 15)
  Scalar inv_r, inv_d, inv_rc; ///< 1/r, 1/d, 1/r_c [1/m]: the hot paths multiply instead of dividing
  Scalar r_over_l;             ///< r/l [-]: omega per unit of (thetadot_r - thetadot_l) (eq. 15)
  Scalar mass;                 ///< m [kg], total
  Scalar m_w_omega0;           ///< m_c a + (m_f + m_cw) p [kg m]: constant part of M_{w,omega}
  Scalar m_omega_omega0;       ///< constant part of M_{omega,omega} [kg m^2]
  Scalar m_sigma_sigma; ///< I_f + I_cd + m_cw d^2 [kg m^2]: M_{sigma,sigma}, constant part of M_{omega,sigma}
  Scalar k;             ///< m_cw d [kg m]: amplitude of the sigma-dependent entries
  Scalar kp;            ///< m_cw d p [kg m^2]
  Scalar j_wheel;       ///< J_w + N^2 J_m [kg m^2]
  Scalar j_caster;      ///< J_c [kg m^2]
  Scalar c_w, c_s;      ///< viscous friction [N m s/rad]
  Scalar xg0;           ///< (m_c a + (m_f + m_cw) p) / m [m]: the mass centre's x at sigma = pi/2
  Scalar kg;            ///< m_cw d / m [m]: the caster wheel's pull on the mass centre

  ModelTpl() : ModelTpl(ParamsTpl<Scalar>{}) {}
  explicit ModelTpl(const ParamsTpl<Scalar> &prm) : params(prm) {
    const auto &g = prm.geometry;
    const auto &in = prm.inertia;
    r = g.wheel_radius;
    l = g.track_width;
    a = g.com_offset;
    p = g.caster_pivot_offset;
    d = g.caster_trail;
    rc = g.caster_wheel_radius;
    half_r = r / Scalar(2);
    inv_r = Scalar(1) / r;
    inv_d = Scalar(1) / d;
    inv_rc = Scalar(1) / rc;
    r_over_l = r / l;
    mass = prm.total_mass();
    m_w_omega0 = in.chassis_mass * a + (in.fork_mass + in.caster_wheel_mass) * p;
    m_omega_omega0 = in.chassis_yaw_inertia + in.chassis_mass * a * a + in.wheel_mass * l * l / Scalar(2) +
                     Scalar(2) * in.wheel_yaw_inertia + in.fork_mass * p * p + in.fork_yaw_inertia +
                     in.caster_wheel_yaw_inertia + in.caster_wheel_mass * (p * p + d * d);
    m_sigma_sigma = in.fork_yaw_inertia + in.caster_wheel_yaw_inertia + in.caster_wheel_mass * d * d;
    k = in.caster_wheel_mass * d;
    kp = k * p;
    j_wheel = prm.effective_wheel_spin_inertia();
    j_caster = in.caster_wheel_spin_inertia;
    c_w = prm.friction.axle_viscous;
    c_s = prm.friction.swivel_viscous;
    xg0 = m_w_omega0 / mass;
    kg = k / mass;
  }
};

using Model = ModelTpl<double>;
using Modelf = ModelTpl<float>;

/// Standard gravity g [m/s^2] (MODEL.md section 10).
template <typename Scalar>
constexpr Scalar gravity() {
  return Scalar(9.80665);
}

} // namespace ricimaf

// StepperTpl, a member of ParamsTpl, is completed here: its header needs Range and ParamCheck above.
#include "ricimaf/stepper.hpp"
