/// \file stepper_dynamometer.hpp
/// \brief The pull-out torque of a motor with a non-ideal driver as a dynamometer measures it
///        (docs/model.md section 15, "Pull-out curve with a non-ideal driver"): the motor alone, its
///        command accelerated from rest to a speed, held, then braked by a rising torque until
///        the first pole slip. Core: Eigen only (the Dormand-Prince integrator), no heap, no
///        exceptions, float and double.
#pragma once

#include <cmath>
#include <limits>

#include "ricimaf/rk.hpp"
#include "ricimaf/stepper_electrical.hpp"

namespace ricimaf {

/// The protocol of the simulated dynamometer (docs/model.md section 15). Units at the motor shaft.
template <typename Scalar>
struct DynamometerTpl {
  Scalar load_inertia = Scalar(0);    ///< J_L [kg m^2] at the shaft, beside the rotor's J_m; >= 0
  Scalar acceleration = Scalar(2000); ///< alpha_p [rad/s^2] of the command from rest; > 0
  Scalar hold = Scalar(0.1);          ///< [s] at the speed before the brake starts
  Scalar brake_rate = Scalar(1);      ///< rho [N m/s], the brake torque's slope
  Scalar rtol = Scalar(1e-10);        ///< the integrator's relative tolerance
  Scalar atol = Scalar(1e-12);        ///< its absolute tolerance [rad, rad/s, A]
  long max_steps = 20000000;          ///< cap on the integrator's steps per speed
};

/// How one dynamometer run ended.
enum class DynamometerStatus : int {
  Slipped = 0,  ///< the rotor slipped while braked: torque is the pull-out torque
  Unstable = 1, ///< it slipped before the brake started (during the acceleration or the hold)
  NoSlip = 2,   ///< it did not slip by the end of the run (t_brake + 2 T_max / rho): no figure
  Failed = 3,   ///< the integrator stopped (step cap, non-finite state)
};

/// One speed of the dynamometer.
template <typename Scalar>
struct DynamometerPointTpl {
  DynamometerStatus status = DynamometerStatus::Failed; ///< how the run at this speed ended
  Scalar torque = Scalar(0);    ///< the brake torque at the first pole slip [N m] (0 unless Slipped)
  Scalar slip_time = Scalar(0); ///< when |delta| first reached pi [s]
  long steps = 0;               ///< accepted integrator steps
};

/// The dynamometer of docs/model.md section 15 at the shaft speed `speed` [rad/s] (>= 0): the motor
/// alone, (J_m + J_L) omega_m' = T_m - T_L, with T_m = T_em - T_d sin 4 theta_e - b_m omega_m and
/// the phase currents of `el` (PhaseElectricsTpl at gear ratio 1) as states. The command starts at
/// rest with the rotor at its angle and the currents at their references, accelerates at alpha_p
/// to `speed`, holds it for `hold`, then T_L = rho (t - t_brake) acts against the command (at
/// speed 0 in the negative sense) until |delta| = pi, delta = phi_cmd - N_r theta_m.
///
/// Integration: Dormand-Prince 5(4), restarted at the end of the acceleration, at the brake's
/// start and at every microstep boundary of the table (roots of the command angle), and at every
/// corner of the driver law (PhaseElectricsTpl::switching(): the clamp of the `current` bridge,
/// where the `voltage` amplitude meets the supply), located on the dense output by bisection and
/// re-integrated to as a step end. The slip time is located the same way.
template <typename Scalar>
DynamometerPointTpl<Scalar> dynamometer_point(const PhaseElectricsTpl<Scalar> &el, Scalar rotor_inertia,
                                              Scalar speed, const DynamometerTpl<Scalar> &d) {
  using std::abs;
  using std::sin;
  using State = Eigen::Matrix<Scalar, 4, 1>; // theta_m [rad], omega_m [rad/s], i_A, i_B [A]
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar pi = Scalar(3.14159265358979323846);
  const Scalar nr = el.rotor_teeth(), J = rotor_inertia + d.load_inertia, alpha = d.acceleration;
  const Scalar t_acc = speed / alpha, t_brake = t_acc + d.hold;
  // the largest torque the currents can give: the clamp's corner |v| = sqrt 2 V_s over R
  const Scalar t_max =
      el.torque_constant() * Scalar(1.5) * el.supply_voltage() / el.resistance() + el.detent_torque();
  const Scalar t_end = t_brake + Scalar(2) * t_max / d.brake_rate;
  const auto theta_cmd = [&](Scalar t) {
    return t < t_acc ? Scalar(0.5) * alpha * t * t
                     : Scalar(0.5) * alpha * t_acc * t_acc + speed * (t - t_acc);
  };
  const auto omega_cmd = [&](Scalar t) { return t < t_acc ? alpha * t : speed; };
  Scalar level = Scalar(0);
  const auto phi_q = [&](Scalar t) { return el.table_angle(nr * theta_cmd(t), level); };
  const auto f = [&](Scalar t, const State &x, State &xd) {
    const PhasePairTpl<Scalar> i{x[2], x[3]};
    const Scalar th = nr * x[0];
    const PhasePairTpl<Scalar> v = el.voltages(phi_q(t), omega_cmd(t), i);
    const PhasePairTpl<Scalar> di = el.current_rate(th, x[1], i, v);
    const Scalar brake = t > t_brake ? d.brake_rate * (t - t_brake) : Scalar(0);
    xd[0] = x[1];
    xd[1] = (el.shaft_torque(th, x[1], i) - brake) / J;
    xd[2] = di.a;
    xd[3] = di.b;
  };
  const auto switches = [&](Scalar t, const State &x, Scalar *g) {
    el.switching(phi_q(t), omega_cmd(t), PhasePairTpl<Scalar>{x[2], x[3]}, g);
  };
  const auto slip = [&](Scalar t, const State &x) { return abs(nr * (theta_cmd(t) - x[0])) - pi; };

  RkOptionsTpl<Scalar> opt;
  opt.rtol = d.rtol;
  opt.atol = d.atol;
  opt.max_steps = d.max_steps;
  DormandPrince<Scalar, 4> dp(opt);
  DynamometerPointTpl<Scalar> out;
  Scalar t = Scalar(0);
  State x;
  {
    const PhasePairTpl<Scalar> i0 = el.reference_currents(Scalar(0));
    x << Scalar(0), Scalar(0), i0.a, i0.b;
  }
  const auto next_boundary = [&](Scalar from) {
    Scalar e = t_end;
    if (from < t_acc)
      e = t_acc;
    else if (from < t_brake)
      e = t_brake;
    if (el.microsteps() > 0) {
      const Scalar a = from < t_acc ? alpha : Scalar(0);
      const Scalar b = next_table_boundary(from, e, nr * theta_cmd(from), nr * omega_cmd(from), nr * a,
                                           el.microstep_angle());
      if (b < e) e = b;
    }
    return e;
  };
  // bisection on the dense output for the first zero of h in (ta, tb]
  const auto locate = [&](Scalar ta, Scalar tb, auto &&h) {
    Scalar lo = ta, hi = tb;
    for (int k = 0;
         k < 200 && hi - lo > Scalar(4) * std::numeric_limits<Scalar>::epsilon() * (Scalar(1) + abs(hi));
         ++k) {
      const Scalar mid = Scalar(0.5) * (lo + hi);
      if (h(mid))
        hi = mid;
      else
        lo = mid;
    }
    return hi;
  };
  while (t < t_end) {
    const Scalar seg_end = next_boundary(t);
    if (el.microsteps() > 0) level = el.table_level(nr * theta_cmd(Scalar(0.5) * (t + seg_end)));
    dp.reset();
    Scalar g0[2];
    switches(t, x, g0);
    while (t < seg_end) {
      const Scalar ta = t;
      const State xa = x;
      const RkStatus s = dp.step(f, t, x, seg_end);
      if (s != RkStatus::Ok) {
        out.status = DynamometerStatus::Failed;
        out.steps = dp.stats().steps;
        return out;
      }
      // a corner of the driver law inside the step: redo the step to it
      Scalar g1[2];
      switches(t, x, g1);
      Scalar t_corner = inf;
      int k_corner = -1;
      for (int k = 0; k < 2; ++k)
        if ((g0[k] < Scalar(0)) != (g1[k] < Scalar(0))) {
          const bool before = g0[k] < Scalar(0);
          const Scalar tc = locate(ta, t, [&](Scalar s2) {
            Scalar g[2];
            switches(s2, dp.dense_output(s2), g);
            return (g[k] < Scalar(0)) != before;
          });
          if (tc < t_corner) {
            t_corner = tc;
            k_corner = k;
          }
        }
      if (k_corner >= 0 && t_corner < t) {
        const bool after = !(g0[k_corner] < Scalar(0));
        t = ta;
        x = xa;
        dp.discard_derivative();
        if (dp.integrate(f, t, x, t_corner) != RkStatus::Ok) {
          out.status = DynamometerStatus::Failed;
          out.steps = dp.stats().steps;
          return out;
        }
        dp.reset();
        // the sides from here: the crossed function on its new side, the others where they are
        switches(t, x, g0);
        g0[k_corner] = after ? Scalar(-1) : Scalar(1);
        continue;
      }
      // the first pole slip on this step
      if (slip(t, x) >= Scalar(0)) {
        const Scalar ts =
            locate(ta, t, [&](Scalar s2) { return slip(s2, dp.dense_output(s2)) >= Scalar(0); });
        out.slip_time = ts;
        out.steps = dp.stats().steps;
        if (ts <= t_brake) {
          out.status = DynamometerStatus::Unstable;
        } else {
          out.status = DynamometerStatus::Slipped;
          out.torque = d.brake_rate * (ts - t_brake);
        }
        return out;
      }
      for (int k = 0; k < 2; ++k)
        g0[k] = g1[k];
    }
  }
  out.status = DynamometerStatus::NoSlip;
  out.steps = dp.stats().steps;
  return out;
}

/// One row of the dynamometer's pull-out curve (docs/files.md `pullout` with a non-ideal driver):
/// the ideal curve's columns, torque_motor the dynamometer's figure, then the section 13 value and
/// the flag.
template <typename Scalar>
struct DynamometerRowTpl {
  PullOutRowTpl<Scalar> curve;     ///< speeds; torque_motor, torque_wheel the dynamometer's [N m]
  Scalar torque_motor_ideal;       ///< max(T_0(omega_m) - b_m omega_m, 0) [N m] (docs/model.md section 13)
  bool unstable;                   ///< slipped before the brake started (torque 0)
  DynamometerPointTpl<Scalar> run; ///< how the run at this speed ended
};

/// The dynamometer's pull-out curve (docs/model.md section 15): calls `f(const DynamometerRowTpl &)`
/// for the shaft speeds 0, s, 2 s, ... (s = `step_full_steps` full steps per second) with the
/// section 13 onset and end speed inserted, continued past the end until the first unstable row,
/// which is the last one. Stops early when `f` returns false, when a run fails (its row is still
/// given, run.status Failed or NoSlip) or after `max_rows` rows.
/// \param[in] motor the section 13 motor (the ideal column, the grid's inserted speeds).
/// \param[in] el    the electrical model at gear ratio 1 (the motor alone).
/// \param[in] rotor_inertia J_m [kg m^2], the rotor's (the load's is in `d`).
/// \param[in] wheel_radius r [m], for the rows' robot speed.
/// \param[in] d     the dynamometer's settings (load inertia, acceleration, brake; docs/model.md section 15).
/// \param[in] step_full_steps the grid's step s [full steps/s], > 0.
/// \param[in] max_rows the most rows given.
/// \param[in] f     called with each row; returns false to stop.
/// \return the number of rows given.
template <typename Scalar, typename F>
long for_each_dynamometer_row(const StepperMotorTpl<Scalar> &motor, const PhaseElectricsTpl<Scalar> &el,
                              Scalar rotor_inertia, Scalar wheel_radius, const DynamometerTpl<Scalar> &d,
                              Scalar step_full_steps, long max_rows, F &&f) {
  const Scalar rad_per_step = Scalar(1.57079632679489661923) / motor.rotor_teeth(); // (pi/2) / N_r
  const Scalar onset = motor.voltage_limit_onset(), end = motor.pullout_zero_speed();
  const Scalar n = motor.gear_ratio();
  long rows = 0;
  long k = 0;       // the next grid index
  int inserted = 0; // how many of (onset, end) are behind
  const Scalar special[2] = {onset, end};
  Scalar previous = Scalar(-1); // the last row's speed
  while (rows < max_rows) {
    const Scalar grid = Scalar(k) * step_full_steps * rad_per_step;
    while (inserted < 2 && !(special[inserted] > previous)) // at or before a row already given
      ++inserted;
    Scalar w;
    if (inserted < 2 && special[inserted] < grid) {
      w = special[inserted++];
    } else {
      w = grid;
      ++k;
    }
    previous = w;
    DynamometerRowTpl<Scalar> row;
    row.curve.full_steps_per_s = w / rad_per_step;
    row.curve.motor_rev_per_s = w * Scalar(0.15915494309189533577);
    row.curve.wheel_rate = w / n;
    row.curve.robot_speed = wheel_radius * row.curve.wheel_rate;
    const Scalar ideal = motor.pullout_torque(w);
    row.torque_motor_ideal = ideal > Scalar(0) ? ideal : Scalar(0);
    row.run = dynamometer_point(el, rotor_inertia, w, d);
    row.unstable = row.run.status == DynamometerStatus::Unstable;
    row.curve.torque_motor = row.run.status == DynamometerStatus::Slipped ? row.run.torque : Scalar(0);
    row.curve.torque_wheel = n * row.curve.torque_motor;
    ++rows;
    if (!f(static_cast<const DynamometerRowTpl<Scalar> &>(row))) break;
    if (row.unstable || row.run.status == DynamometerStatus::Failed ||
        row.run.status == DynamometerStatus::NoSlip)
      break;
  }
  return rows;
}

} // namespace ricimaf
