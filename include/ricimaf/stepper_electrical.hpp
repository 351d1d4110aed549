/// \file stepper_electrical.hpp
/// \brief One stepper motor's phase currents and its driver (docs/model.md section 15): the back-EMF,
///        the phase equations L di/dt = v - R i - e, the torque of the currents, the driver's
///        table angle (continuous or microstepped), and the two driver laws (`current`: a clamped
///        cycle-averaged chopper; `voltage`: voltage-mode PWM with a back-EMF gradient).
///
/// Part of `ricimaf::core`: no Eigen even, no heap, no exceptions; templates on the scalar (float
/// and double). The robot's component that makes these currents states of a run is
/// electrical_drive.hpp; the simulated dynamometer is stepper_dynamometer.hpp.
#pragma once

#include <cmath>
#include <limits>

#include "ricimaf/stepper.hpp"

namespace ricimaf {

/// Two numbers for the phases A and B of one motor (currents [A], voltages [V], ...).
template <typename Scalar>
struct PhasePairTpl {
  ///@{
  /// phase A's value, phase B's value
  Scalar a = Scalar(0), b = Scalar(0);
  ///@}
};

/// The electrical side of one motor with its driver (docs/model.md section 15). Notation: theta_e =
/// N_r theta_m the rotor's electrical angle [rad] (theta_m the shaft angle, theta_m = N theta),
/// omega_m the shaft speed [rad/s], phi_q the driver's table angle [electrical rad], i = (i_A, i_B)
/// the phase currents [A], v = (v_A, v_B) the phase voltages [V].
///
///     e_A = -K_m omega_m sin theta_e,   e_B = K_m omega_m cos theta_e        (back-EMF)
///     L di_A/dt = v_A - R i_A - e_A,     L di_B/dt = v_B - R i_B - e_B
///     T_em = K_m (-i_A sin theta_e + i_B cos theta_e)                        (torque of the currents)
///
/// With i = I (cos phi, sin phi), T_em = K_m I sin(phi - theta_e), section 13's law, and the
/// power the currents take from the supply splits exactly as v.i = R |i|^2 + d/dt (L |i|^2 / 2) +
/// T_em omega_m (the energy balance of section 15).
///
/// Preconditions (not checked: no exceptions here): validate(stepper).ok, gear ratio finite > 0.
template <typename Scalar>
class PhaseElectricsTpl {
public:
  PhaseElectricsTpl() : PhaseElectricsTpl(StepperTpl<Scalar>{}, Scalar(1)) {}

  /// \param[in] stepper    the motor and driver (docs/model.md sections 13 and 15).
  /// \param[in] gear_ratio N [-], motor turns per wheel turn.
  PhaseElectricsTpl(const StepperTpl<Scalar> &stepper, Scalar gear_ratio)
      : driver_(stepper.driver), microsteps_(stepper.microsteps), gear_(gear_ratio) {
    const Scalar sqrt2 = Scalar(1.41421356237309504880);
    teeth_ = Scalar(stepper.rotor_teeth);
    k_m_ = stepper.holding_torque / (sqrt2 * stepper.rated_current);
    i_pk_ = sqrt2 * stepper.run_current;
    r_ = stepper.phase_resistance;
    l_ = stepper.phase_inductance;
    v_s_ = stepper.supply_voltage;
    omega_c_l_ = Scalar(2) * Scalar(3.14159265358979323846) * stepper.current_bandwidth * l_;
    g_ = stepper.voltage_gradient;
    b_m_ = stepper.damping;
    t_d_ = stepper.detent_torque;
    step_ = microsteps_ > 0 ? Scalar(3.14159265358979323846) / Scalar(2 * microsteps_) : Scalar(0);
  }

  /// The driver (docs/model.md section 15): ideal, current or voltage.
  StepperDriver driver() const { return driver_; }
  /// mu, microsteps per full step (0: the continuous table).
  int microsteps() const { return microsteps_; }
  /// D = pi / (2 mu) [electrical rad], one microstep of the table; 0 for the continuous table.
  Scalar microstep_angle() const { return step_; }
  Scalar torque_constant() const { return k_m_; } ///< K_m [N m/A = V s/rad]
  Scalar peak_current() const { return i_pk_; }   ///< I_pk = sqrt 2 I_run [A]
  Scalar resistance() const { return r_; }        ///< R [ohm]
  Scalar inductance() const { return l_; }        ///< L [H]
  Scalar supply_voltage() const { return v_s_; }  ///< V_s [V]
  Scalar rotor_teeth() const { return teeth_; }   ///< N_r [-]
  Scalar gear_ratio() const { return gear_; }     ///< N [-]
  Scalar loop_gain() const { return omega_c_l_; } ///< omega_c L = 2 pi f_c L [ohm], the chopper's gain
  Scalar voltage_gradient() const { return g_; }  ///< g [V s/rad]
  Scalar damping() const { return b_m_; }         ///< b_m [N m s/rad]
  Scalar detent_torque() const { return t_d_; }   ///< T_d [N m]

  /// The table level of the commanded electrical angle phi_cmd [rad]: floor(phi_cmd / D + 1/2)
  /// (docs/model.md section 15), as a Scalar holding an integer; 0 for the continuous table.
  Scalar table_level(Scalar phi_cmd) const {
    using std::floor;
    return microsteps_ > 0 ? floor(phi_cmd / step_ + Scalar(0.5)) : Scalar(0);
  }
  /// The table angle phi_q [electrical rad] of a level (microstepped table) or of phi_cmd itself
  /// (continuous table: `level` is ignored).
  Scalar table_angle(Scalar phi_cmd, Scalar level) const { return microsteps_ > 0 ? step_ * level : phi_cmd; }

  /// The reference currents i* = I_pk (cos phi_q, sin phi_q) [A].
  PhasePairTpl<Scalar> reference_currents(Scalar phi_q) const {
    using std::cos;
    using std::sin;
    return {i_pk_ * cos(phi_q), i_pk_ * sin(phi_q)};
  }

  /// The `current` driver's unclamped bridge command u = R i* + omega_c L (i* - i) [V] per phase.
  PhasePairTpl<Scalar> chopper_command(Scalar phi_q, const PhasePairTpl<Scalar> &i) const {
    const PhasePairTpl<Scalar> ref = reference_currents(phi_q);
    return {r_ * ref.a + omega_c_l_ * (ref.a - i.a), r_ * ref.b + omega_c_l_ * (ref.b - i.b)};
  }

  /// The `voltage` driver's amplitude V_a = min(V_s, R I_pk + g |omega_cmd|) [V] at the commanded
  /// shaft rate omega_cmd [rad/s].
  Scalar voltage_amplitude(Scalar omega_cmd) const {
    using std::abs;
    const Scalar va = r_ * i_pk_ + g_ * abs(omega_cmd);
    return va < v_s_ ? va : v_s_;
  }

  /// The phase voltages the driver applies [V] (docs/model.md section 15): `current`: clamp(u, -V_s,
  /// V_s) per phase (chopper_command()); `voltage`: V_a (cos phi_q, sin phi_q); `ideal`: the
  /// voltages that hold the currents at their references in the steady state, R i* (a driver
  /// without dynamics has no other; only for completeness).
  /// \param[in]  phi_q     the driver's table angle [electrical rad] (table_angle()).
  /// \param[in]  omega_cmd the commanded shaft speed [rad/s] (the voltage driver's amplitude grows with it).
  /// \param[in]  i         the phase currents [A].
  /// \param[out] dv_di if not null, dv_A/di_A and dv_B/di_B: -omega_c L where a `current` phase is
  ///             not clamped, else 0.
  PhasePairTpl<Scalar> voltages(Scalar phi_q, Scalar omega_cmd, const PhasePairTpl<Scalar> &i,
                                PhasePairTpl<Scalar> *dv_di = nullptr) const {
    using std::cos;
    using std::sin;
    if (dv_di) *dv_di = PhasePairTpl<Scalar>{};
    if (driver_ == StepperDriver::Current) {
      PhasePairTpl<Scalar> u = chopper_command(phi_q, i);
      Scalar *ua[2] = {&u.a, &u.b};
      Scalar *da[2] = {dv_di ? &dv_di->a : nullptr, dv_di ? &dv_di->b : nullptr};
      for (int k = 0; k < 2; ++k) {
        Scalar &x = *ua[k];
        if (x > v_s_)
          x = v_s_;
        else if (x < -v_s_)
          x = -v_s_;
        else if (da[k])
          *da[k] = -omega_c_l_;
      }
      return u;
    }
    if (driver_ == StepperDriver::Voltage) {
      const Scalar va = voltage_amplitude(omega_cmd);
      return {va * cos(phi_q), va * sin(phi_q)};
    }
    const PhasePairTpl<Scalar> ref = reference_currents(phi_q);
    return {r_ * ref.a, r_ * ref.b};
  }

  /// The switching functions of the driver law at (phi_q, omega_cmd, i) into g[0], g[1]: where a
  /// law has a corner. `current`: |u_A| - V_s and |u_B| - V_s (the clamp's corners); `voltage`:
  /// R I_pk + g |omega_cmd| - V_s (where V_a meets the supply) and omega_cmd (the corner of
  /// |omega_cmd|); `ideal`: 1, 1 (none).
  void switching(Scalar phi_q, Scalar omega_cmd, const PhasePairTpl<Scalar> &i, Scalar *g) const {
    using std::abs;
    if (driver_ == StepperDriver::Current) {
      const PhasePairTpl<Scalar> u = chopper_command(phi_q, i);
      g[0] = abs(u.a) - v_s_;
      g[1] = abs(u.b) - v_s_;
    } else if (driver_ == StepperDriver::Voltage) {
      g[0] = r_ * i_pk_ + g_ * abs(omega_cmd) - v_s_;
      g[1] = omega_cmd;
    } else {
      g[0] = g[1] = Scalar(1);
    }
  }

  /// di/dt [A/s] at the rotor's electrical angle theta_e [rad], shaft speed omega_m [rad/s],
  /// currents i and voltages v: (v - R i - e) / L with the back-EMF e of the file comment.
  PhasePairTpl<Scalar> current_rate(Scalar theta_e, Scalar omega_m, const PhasePairTpl<Scalar> &i,
                                    const PhasePairTpl<Scalar> &v) const {
    using std::cos;
    using std::sin;
    const Scalar kw = k_m_ * omega_m;
    return {(v.a - r_ * i.a + kw * sin(theta_e)) / l_, (v.b - r_ * i.b - kw * cos(theta_e)) / l_};
  }

  /// T_em = K_m (-i_A sin theta_e + i_B cos theta_e) [N m], the torque of the currents.
  Scalar electromagnetic_torque(Scalar theta_e, const PhasePairTpl<Scalar> &i) const {
    using std::cos;
    using std::sin;
    return k_m_ * (-i.a * sin(theta_e) + i.b * cos(theta_e));
  }

  /// The shaft torque T_m = T_em - T_d sin(4 theta_e) - b_m omega_m [N m] (docs/model.md section 15).
  Scalar shaft_torque(Scalar theta_e, Scalar omega_m, const PhasePairTpl<Scalar> &i) const {
    using std::sin;
    return electromagnetic_torque(theta_e, i) - t_d_ * sin(Scalar(4) * theta_e) - b_m_ * omega_m;
  }

  /// The magnetic energy L |i|^2 / 2 [J] of both phases.
  Scalar magnetic_energy(const PhasePairTpl<Scalar> &i) const {
    return Scalar(0.5) * l_ * (i.a * i.a + i.b * i.b);
  }

private:
  StepperDriver driver_;
  int microsteps_;
  Scalar gear_;
  Scalar teeth_ = Scalar(50), k_m_ = Scalar(0), i_pk_ = Scalar(0), r_ = Scalar(0), l_ = Scalar(0);
  Scalar v_s_ = Scalar(0), omega_c_l_ = Scalar(0), g_ = Scalar(0), b_m_ = Scalar(0), t_d_ = Scalar(0);
  Scalar step_ = Scalar(0);
};

using PhaseElectrics = PhaseElectricsTpl<double>; ///< PhaseElectricsTpl in double

/// The first time s in (t, t_end] at which a quadratic angle phi(s) = phi_t + w (s - t) + a (s -
/// t)^2 / 2 [rad] crosses a boundary of the microstep table between two levels, D (n + 1/2), or
/// +infinity when it crosses none. The boundaries tried are the four nearest phi_t, which covers
/// phi_t lying on a boundary itself (just reached by an event) whichever way it rounded; a root
/// closer to t than 1e-14 max(1, |t|) (the boundary t itself sits on) is not counted.
/// \param[in] t     the start of the interval [s].
/// \param[in] t_end its end [s].
/// \param[in] phi_t the angle at t [rad].
/// \param[in] w     its rate at t [rad/s].
/// \param[in] a     its acceleration [rad/s^2].
/// \param[in] D the microstep angle [rad], > 0.
template <typename Scalar>
Scalar next_table_boundary(Scalar t, Scalar t_end, Scalar phi_t, Scalar w, Scalar a, Scalar D) {
  using std::abs;
  using std::floor;
  using std::sqrt;
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar n = floor(phi_t / D + Scalar(0.5));
  const Scalar eps = Scalar(1e-14) * (abs(t) > Scalar(1) ? abs(t) : Scalar(1));
  const Scalar span = t_end - t;
  Scalar best = inf;
  for (int k = -2; k <= 1; ++k) {
    const Scalar c = phi_t - D * (n + Scalar(k) + Scalar(0.5)); // phi(t) - boundary
    // a/2 tau^2 + w tau + c = 0, roots without cancellation
    Scalar roots[2] = {inf, inf};
    if (a == Scalar(0)) {
      if (w != Scalar(0)) roots[0] = -c / w;
    } else {
      const Scalar disc = w * w - Scalar(2) * a * c;
      if (disc >= Scalar(0)) {
        const Scalar q = -(w + (w >= Scalar(0) ? sqrt(disc) : -sqrt(disc)));
        if (q != Scalar(0)) {
          roots[0] = q / a;
          roots[1] = Scalar(2) * c / q;
        } else {
          roots[0] = Scalar(0); // w = 0 and c = 0
        }
      }
    }
    for (const Scalar tau : roots)
      if (tau > eps && tau <= span && tau < best) best = tau;
  }
  return best == inf ? inf : t + best;
}

} // namespace ricimaf
