/// \file electrical_drive.hpp
/// \brief The open-loop stepper drive with the phase currents as states (docs/model.md section 15): a
///        component (component.hpp) whose states are the two motors' phase currents and the
///        three energy integrals of each motor, driven by the step-rate command of a motion file
///        (`ricimaf-sim drive` with `stepper.driver: current` or `voltage`).
///
/// Core: Eigen only, no heap, no exceptions, float and double.
#pragma once

#include <cmath>
#include <limits>
#include <utility>

#include "ricimaf/component.hpp"
#include "ricimaf/stepper_drive.hpp"
#include "ricimaf/stepper_electrical.hpp"

namespace ricimaf {

/// Where each state of ElectricalStepperDriveTpl lives in z (right motor r, left motor l).
namespace electrical_state {
enum : int {
  CURRENT_A_R = 0, ///< i_A of the right motor [A]
  CURRENT_B_R = 1, ///< i_B of the right motor [A]
  CURRENT_A_L = 2, ///< i_A of the left motor [A]
  CURRENT_B_L = 3, ///< i_B of the left motor [A]
  SUPPLY_R = 4,    ///< integral of v.i [J], right motor: the energy taken from the supply
  SUPPLY_L = 5,    ///< same, left motor
  COPPER_R = 6,    ///< integral of R |i|^2 [J], right: the copper loss
  COPPER_L = 7,    ///< same, left
  WORK_R = 8,      ///< integral of T_em omega_m [J], right: the electromagnetic work on the rotor
  WORK_L = 9,      ///< same, left
  COUNT = 10,
};
} // namespace electrical_state

/// The two motors' electrical side as the robot's wheels see it (docs/model.md section 15): the
/// torques of the phase currents z, the rates of the currents and of the energy quadratures, the
/// driver law's switching functions, with their Jacobians. The table angles phi_q [electrical rad]
/// and the commanded shaft rates omega_cmd [rad/s] of both motors are arguments: the command is
/// the drive's (an open-loop profile, a controller's step rate). Per motor m (theta_e = N_r N
/// theta_m, omega_m = N thetadot_m):
///
///     tau_m = N [K_m (-i_A sin theta_e + i_B cos theta_e) - T_d sin(4 theta_e) - b_m omega_m]
///     L di/dt = v(driver) - R i - e(theta_e, omega_m)                         (PhaseElectricsTpl)
///
/// and, as quadratures (states that nothing depends on; they close the energy balance exactly to
/// the integrator's tolerance): the supply energy, the copper loss and the electromagnetic work.
template <typename Scalar>
class ElectricalPairTpl {
  /// How many continuous states of its own it has (the component concept, component.hpp).
public:
  static constexpr int kStates = electrical_state::COUNT;
  /// Its continuous states: the phase currents (docs/model.md section 15).
  using Z = ComponentStateTpl<Scalar, kStates>;

  ElectricalPairTpl() = default;
  /// The two motors' phase electrics (docs/model.md section 15) of `stepper` behind a gearbox of ratio
  /// `gear_ratio` [-].
  ElectricalPairTpl(const StepperTpl<Scalar> &stepper, Scalar gear_ratio)
      : el_(stepper, gear_ratio), per_wheel_(el_.rotor_teeth() * gear_ratio) {}

  /// The phase electrics of one motor (both are alike).
  const PhaseElectricsTpl<Scalar> &electrics() const { return el_; }
  /// N_r N [electrical rad per wheel rad].
  Scalar per_wheel() const { return per_wheel_; }
  /// The phase currents [A] of motor m (0 right, 1 left) in z.
  static PhasePairTpl<Scalar> currents(const Z &z, int m) { return {z[2 * m], z[2 * m + 1]}; }

  /// z at the start: the currents at their references i*(phi_q) (docs/model.md section 15), energies 0.
  Z initial_state(const Vector2<Scalar> &phi_q) const {
    Z z = Z::Zero();
    for (int m = 0; m < 2; ++m) {
      const PhasePairTpl<Scalar> i = el_.reference_currents(phi_q[m]);
      z[2 * m] = i.a;
      z[2 * m + 1] = i.b;
    }
    return z;
  }

  /// The wheel torques [N m]; J: d tau / d(q, v), Jz: d tau / dz.
  Vector2<Scalar> torque(const Vector7<Scalar> &q, const Vector7<Scalar> &v, const Z &z,
                         InputJacobianTpl<Scalar> *J = nullptr,
                         Eigen::Matrix<Scalar, 2, kStates> *Jz = nullptr) const {
    using std::cos;
    using std::sin;
    const auto &wheel = layout::wheel_coordinate;
    const Scalar n = el_.gear_ratio(), km = el_.torque_constant(), td = el_.detent_torque();
    if (J) J->setZero();
    if (Jz) Jz->setZero();
    Vector2<Scalar> tau;
    for (int m = 0; m < 2; ++m) {
      const Scalar th = per_wheel_ * Scalar(q[wheel[m]]);
      const Scalar s = sin(th), c = cos(th), s4 = sin(Scalar(4) * th);
      const Scalar ia = z[2 * m], ib = z[2 * m + 1];
      tau[m] = n * (km * (-ia * s + ib * c) - td * s4 - el_.damping() * n * Scalar(v[wheel[m]]));
      if (J) {
        (*J)(m, wheel[m]) = n * per_wheel_ * (km * (-ia * c - ib * s) - Scalar(4) * td * cos(Scalar(4) * th));
        (*J)(m, NQ + wheel[m]) = -n * n * el_.damping();
      }
      if (Jz) {
        (*Jz)(m, 2 * m) = -n * km * s;
        (*Jz)(m, 2 * m + 1) = n * km * c;
      }
    }
    return tau;
  }

  /// dz/dt at the table angles phi_q and commanded shaft rates omega_cmd; Jqv: d f_z / d(q, v),
  /// Jz: d f_z / dz.
  Z state_rate(const Vector2<Scalar> &phi_q, const Vector2<Scalar> &omega_cmd, const Vector7<Scalar> &q,
               const Vector7<Scalar> &v, const Z &z, Eigen::Matrix<Scalar, kStates, 14> *Jqv = nullptr,
               Eigen::Matrix<Scalar, kStates, kStates> *Jz = nullptr) const {
    using std::cos;
    using std::sin;
    namespace es = electrical_state;
    const auto &wheel = layout::wheel_coordinate;
    const Scalar n = el_.gear_ratio(), km = el_.torque_constant(), r = el_.resistance(), l = el_.inductance();
    Z zd = Z::Zero();
    if (Jqv) Jqv->setZero();
    if (Jz) Jz->setZero();
    for (int m = 0; m < 2; ++m) {
      const int ia_k = 2 * m, ib_k = 2 * m + 1;
      const Scalar th = per_wheel_ * Scalar(q[wheel[m]]);
      const Scalar w = n * Scalar(v[wheel[m]]); // omega_m
      const Scalar s = sin(th), c = cos(th);
      const PhasePairTpl<Scalar> i = currents(z, m);
      PhasePairTpl<Scalar> dv;
      const PhasePairTpl<Scalar> u = el_.voltages(phi_q[m], omega_cmd[m], i, Jqv || Jz ? &dv : nullptr);
      const PhasePairTpl<Scalar> di = el_.current_rate(th, w, i, u);
      const Scalar t_em = km * (-i.a * s + i.b * c);
      zd[ia_k] = di.a;
      zd[ib_k] = di.b;
      zd[es::SUPPLY_R + m] = u.a * i.a + u.b * i.b;
      zd[es::COPPER_R + m] = r * (i.a * i.a + i.b * i.b);
      zd[es::WORK_R + m] = t_em * w;
      if (Jqv) {
        const int cq = wheel[m], cv = NQ + wheel[m];
        // e_A = -K_m w sin th, e_B = K_m w cos th; di/dt = (v - R i - e) / L
        (*Jqv)(ia_k, cq) = km * w * c * per_wheel_ / l;
        (*Jqv)(ib_k, cq) = km * w * s * per_wheel_ / l;
        (*Jqv)(ia_k, cv) = km * n * s / l;
        (*Jqv)(ib_k, cv) = -km * n * c / l;
        (*Jqv)(es::WORK_R + m, cq) = km * (-i.a * c - i.b * s) * per_wheel_ * w;
        (*Jqv)(es::WORK_R + m, cv) = t_em * n;
      }
      if (Jz) {
        (*Jz)(ia_k, ia_k) = (dv.a - r) / l;
        (*Jz)(ib_k, ib_k) = (dv.b - r) / l;
        (*Jz)(es::SUPPLY_R + m, ia_k) = u.a + i.a * dv.a;
        (*Jz)(es::SUPPLY_R + m, ib_k) = u.b + i.b * dv.b;
        (*Jz)(es::COPPER_R + m, ia_k) = Scalar(2) * r * i.a;
        (*Jz)(es::COPPER_R + m, ib_k) = Scalar(2) * r * i.b;
        (*Jz)(es::WORK_R + m, ia_k) = -km * s * w;
        (*Jz)(es::WORK_R + m, ib_k) = km * c * w;
      }
    }
    return zd;
  }

  /// The driver law's switching functions, two per motor (PhaseElectricsTpl::switching()).
  void switching(const Vector2<Scalar> &phi_q, const Vector2<Scalar> &omega_cmd, const Z &z,
                 Scalar *g) const {
    for (int m = 0; m < 2; ++m)
      el_.switching(phi_q[m], omega_cmd[m], currents(z, m), g + 2 * m);
  }

  /// The first microstep boundary of either motor in (t, end] for the command angles theta_cmd
  /// [rad], their rates eta [rad/s] and accelerations a [rad/s^2] at t (quadratic to `end`);
  /// +infinity with the continuous table or when there is none.
  Scalar next_boundary(Scalar t, Scalar end, const Vector2<Scalar> &theta_cmd, const Vector2<Scalar> &eta,
                       const Vector2<Scalar> &a) const {
    Scalar best = std::numeric_limits<Scalar>::infinity();
    if (el_.microsteps() == 0) return best;
    for (int m = 0; m < 2; ++m) {
      const Scalar b = next_table_boundary(t, end, per_wheel_ * theta_cmd[m], per_wheel_ * eta[m],
                                           per_wheel_ * a[m], el_.microstep_angle());
      if (b < best) best = b;
    }
    return best;
  }

private:
  PhaseElectricsTpl<Scalar> el_;
  Scalar per_wheel_ = Scalar(50);
};

/// The stepper drive of StepperDriveTpl (the same command: theta_cmd(t) = theta(0) + integral of
/// eta_cmd) with the currents of docs/model.md section 15 as states instead of section 13's
/// quasi-static amplitude (ElectricalPairTpl).
///
/// Events: the command's breakpoints and, with a microstepped table, every microstep boundary of
/// either motor (the table angle is a staircase in t: the times are roots of the piecewise
/// quadratic command angle, known in advance); sample() holds the table level of the interval
/// that starts at the event. Switching functions: the driver law's corners (PhaseElectricsTpl::
/// switching(), two per motor): the clamp of the `current` bridge, or where the `voltage` drive's
/// amplitude meets the supply.
template <typename Scalar, typename Storage = BreakpointView<Scalar>>
class ElectricalStepperDriveTpl {
public:
  /// Whether tau depends on the state (the Input concept, input.hpp).
  static constexpr bool kStateDependent = true;
  static constexpr int kStates = electrical_state::COUNT; ///< how many continuous states of its own it has
                                                          ///< (the component concept, component.hpp)
  /// How many switching functions the input has (the Input concept, input.hpp).
  static constexpr int kSwitches = 4;
  using Command = StepperDriveTpl<Scalar, Storage>; ///< the step-rate command it follows
  using Profile = typename Command::Profile;        ///< the command's wheel-rate profile [rad/s against s]
  using Z = ComponentStateTpl<Scalar, kStates>; ///< its continuous states: the two motors' phase currents [A]
                                                ///< (docs/model.md section 15)

  /// \param motors  the motors (for the load angle and the section 13 helpers of the report).
  /// \param stepper the parameters (driver, table, electrical constants), the motors' own.
  /// \param command the step-rate command as wheel rates [rad/s] against t [s].
  /// \param theta0  the wheel angles at t = 0 [rad]: the rotors sit at the commanded angle.
  ElectricalStepperDriveTpl(const StepperPairTpl<Scalar> &motors, const StepperTpl<Scalar> &stepper,
                            Profile command, const Vector2<Scalar> &theta0)
      : cmd_(motors, std::move(command), theta0), pair_(stepper, motors.motor().gear_ratio()) {
    for (int m = 0; m < 2; ++m)
      level_[m] = electrics().table_level(pair_.per_wheel() * theta0[m]);
  }

  /// The step-rate command the drive follows.
  const Command &command() const { return cmd_; }
  /// The two motors (docs/model.md section 13).
  const StepperPairTpl<Scalar> &motors() const { return cmd_.motors(); }
  /// The phase electrics of one motor (docs/model.md section 15).
  const PhaseElectricsTpl<Scalar> &electrics() const { return pair_.electrics(); }
  /// The two motors' electrics.
  const ElectricalPairTpl<Scalar> &pair() const { return pair_; }
  /// The commanded wheel angles theta_cmd(t) [rad].
  Vector2<Scalar> theta_cmd(Scalar t) const { return cmd_.theta_cmd(t); }
  /// The commanded wheel rates eta_cmd(t) [rad/s].
  Vector2<Scalar> eta_cmd(Scalar t) const { return cmd_.eta_cmd(t); }

  /// The table angles phi_q [electrical rad] of both motors at t (the held levels with a
  /// microstepped table: valid between sample() at an event and the next event).
  Vector2<Scalar> table_angles(Scalar t) const {
    const Vector2<Scalar> phi = pair_.per_wheel() * cmd_.theta_cmd(t);
    return {electrics().table_angle(phi[0], level_[0]), electrics().table_angle(phi[1], level_[1])};
  }
  /// The commanded shaft rates N eta_cmd(t) [rad/s].
  Vector2<Scalar> omega_cmd(Scalar t) const { return electrics().gear_ratio() * cmd_.eta_cmd(t); }

  /// The phase voltages [V] (v_A, v_B) of motor m (0 right, 1 left) at (t, z).
  PhasePairTpl<Scalar> voltages(Scalar t, int m, const Z &z) const {
    return electrics().voltages(table_angles(t)[m], omega_cmd(t)[m],
                                ElectricalPairTpl<Scalar>::currents(z, m));
  }

  /// The states z at the start time (the component concept, component.hpp).
  Z initial_state() const { return pair_.initial_state(table_angles(Scalar(0))); }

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

  /// The first event after t: the command's next breakpoint or, with a microstepped table, the
  /// first microstep boundary of either motor's command angle before it.
  Scalar next_event(Scalar t) const {
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    const Scalar bp = cmd_.command().next_breakpoint_after(t, inf);
    if (electrics().microsteps() == 0) return bp;
    // the command angle within t's segment: phi(t + tau) = phi + w tau + a tau^2 / 2 (exact)
    const Scalar end = bp < inf ? bp : t + Scalar(1e9);
    const Scalar b = pair_.next_boundary(t, end, cmd_.theta_cmd(t), cmd_.eta_cmd(t), cmd_.command().slope(t));
    return b < bp ? b : bp;
  }

  /// At the start and at every event: the table levels of the interval that starts at t (taken
  /// at its midpoint, so a boundary at t itself counts on the side it leads to).
  void sample(Scalar t, const Vector7<Scalar> &, const Vector7<Scalar> &, const Z &) {
    if (electrics().microsteps() == 0) return;
    const Scalar next = next_event(t);
    const Scalar mid =
        next < std::numeric_limits<Scalar>::infinity() ? Scalar(0.5) * (t + next) : t + Scalar(1);
    const Vector2<Scalar> phi = pair_.per_wheel() * cmd_.theta_cmd(mid);
    for (int m = 0; m < 2; ++m)
      level_[m] = electrics().table_level(phi[m]);
  }

  /// The switching functions g_i, whose sign changes mark kinks of tau in the state (the Input concept,
  /// input.hpp).
  void switching(Scalar t, const Vector7<Scalar> &, const Vector7<Scalar> &, const Z &z, Scalar *g) const {
    pair_.switching(table_angles(t), omega_cmd(t), z, g);
  }

private:
  Command cmd_;
  ElectricalPairTpl<Scalar> pair_;
  Scalar level_[2] = {Scalar(0), Scalar(0)};
};

using ElectricalStepperDrive = ElectricalStepperDriveTpl<double>; ///< ElectricalStepperDriveTpl in double

} // namespace ricimaf
