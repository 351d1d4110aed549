/// \file motion.hpp
/// \brief Integration along a commanded motion and along the reduced forward dynamics with the
///        core's Dormand-Prince integrator (rk.hpp): no heap, no exceptions.
///
/// - MotionIntegratorTpl: q(t) from qdot = S(q) eta(t) for a piecewise-linear wheel-rate profile
///   eta(t) (docs/model.md section 11). The caller computes tau and lambda at its output times with
///   inverse_dynamics(model, q, profile.value(t), profile.slope(t)), or takes row().
/// - ReducedSimulatorTpl: the 9-state ODE (q, eta) of the reduced dynamics (docs/model.md section 7)
///   under a wheel-torque input (input.hpp); the constraints hold by construction.
///
/// Both own what they integrate: the model (copied) and the profile or input (held by value; a
/// view input refers to breakpoints its creator keeps). Both stop at every event (profile
/// breakpoints, an input's event times) and restart the step history there (the right-hand side
/// has a kink or a jump in time), so no step straddles one; ReducedSimulatorTpl also stops where a
/// switching function of its input changes sign (input.hpp).
#pragma once

#include "ricimaf/component.hpp"
#include "ricimaf/dynamics.hpp"
#include "ricimaf/input.hpp"
#include "ricimaf/profile.hpp"
#include "ricimaf/rk.hpp"
#include "ricimaf/trajectory.hpp"

#include <limits>
#include <utility>

namespace ricimaf {

namespace detail {

/// True when g moved from one side of 0 to the other (or onto 0) between a and b.
template <typename Scalar>
bool sign_changed(Scalar a, Scalar b) {
  return (a < Scalar(0) && b >= Scalar(0)) || (a > Scalar(0) && b <= Scalar(0));
}

/// Integrates (t, x) to `goal` one step at a time and, where a switching function of `ev` changes
/// sign inside a step, redoes that step so that it ends on the sign change (located on the step's
/// dense output by bisection to the resolution of t) and restarts the step history there. The
/// function that just changed sign keeps its new side until it really changes sign again.
template <typename Scalar, typename Rk, typename F, typename State, typename Events>
RkStatus integrate_switching(Rk &rk, F &&f, const Events &ev, Scalar &t, State &x, Scalar goal) {
  constexpr int K = Events::kSwitches;
  Scalar g0[K], g1[K], gm[K];
  ev.switching(t, x, g0);
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  while (t < goal) {
    const Scalar t0 = t;
    const State x0 = x;
    RkStatus s = rk.step(f, t, x, goal);
    if (s != RkStatus::Ok) return s;
    ev.switching(t, x, g1);
    Scalar t_root = t;
    int hit = -1;
    for (int i = 0; i < K; ++i) {
      if (!sign_changed(g0[i], g1[i])) continue;
      Scalar lo = t0, hi = t; // g_i has g0's sign at lo, g1's at hi
      for (int it = 0; it < 200 && hi - lo > Scalar(4) * eps * (Scalar(1) + (hi < 0 ? -hi : hi)); ++it) {
        const Scalar mid = lo + (hi - lo) / Scalar(2);
        ev.switching(mid, rk.dense_output(mid), gm);
        (sign_changed(g0[i], gm[i]) ? hi : lo) = mid;
      }
      if (hi < t_root || hit < 0) {
        t_root = hi;
        hit = i;
      }
    }
    if (hit < 0) {
      for (int i = 0; i < K; ++i)
        g0[i] = g1[i];
      continue;
    }
    if (t_root < t) { // redo the step, ending on the sign change
      t = t0;
      x = x0;
      rk.discard_derivative();
      s = rk.integrate(f, t, x, t_root, t_root);
      if (s != RkStatus::Ok) return s;
    }
    rk.reset(); // a kink of the right-hand side: restart the step history
    ev.switching(t, x, g0);
    g0[hit] = g1[hit]; // already on its new side (|g| is at rounding level here)
  }
  return RkStatus::Ok;
}

/// Advances the integrator state (t_int, x_int) so that it covers t_target, through the events of
/// `ev` (`ev.next(t)`: the first event time after t; landing on each, resetting `rk` and calling
/// `ev.at_event(t, x)` there), and sets (t_out, x_out) to the state at t_target: x_int itself when
/// the steps end there, else the dense output of the covering step. On failure (t_out, x_out) is
/// the last accepted step. With switching functions (Events::kSwitches > 0) every output time is
/// a step end. With Events::kContinuous (the right-hand side is continuous across the events,
/// input_continuous_at_events) the integrator keeps its step history at an event.
///
/// With dense output a free step may end exactly on an event beyond t_target (its limit): that
/// event is then left pending (`*ev.pending`) and handled at the start of the next call, so the
/// output at t_target is computed with the input as it was before the event (an input with state,
/// a sampled controller, must not show a later sample's output at an earlier row).
template <typename Scalar, typename Rk, typename F, typename State, typename Events>
RkStatus advance_through_events(Rk &rk, F &&f, Events &ev, Scalar &t_int, State &x_int, Scalar t_target,
                                Scalar &t_out, State &x_out) {
  const bool dense = rk.options().dense_output && Events::kSwitches == 0;
  const auto on_event = [&] {
    if constexpr (!Events::kContinuous) {
      if (rk.options().keep_step_at_events)
        rk.discard_derivative();
      else
        rk.reset();
    }
    ev.at_event(t_int, x_int);
  };
  if (*ev.pending && t_target >= t_int) { // an event reached by the last call's free step
    *ev.pending = false;
    on_event();
  }
  while (t_int < t_target) {
    const Scalar tb = ev.next(t_int);
    const bool land = tb <= t_target; // land on the event and restart there
    const Scalar goal = land ? tb : t_target;
    RkStatus s;
    if constexpr (Events::kSwitches > 0)
      s = integrate_switching(rk, f, ev, t_int, x_int, goal);
    else
      s = rk.integrate(f, t_int, x_int, goal, land || !dense ? goal : tb);
    if (s != RkStatus::Ok) {
      t_out = t_int;
      x_out = x_int;
      return s;
    }
    // On the event: landed there, or (dense output) a free step ended exactly at its limit tb,
    // beyond t_target: handled by the next call.
    if (t_int == tb) {
      if (land)
        on_event();
      else
        *ev.pending = true;
    }
  }
  t_out = t_target;
  x_out = t_int == t_target ? x_int : rk.dense_output(t_target);
  return RkStatus::Ok;
}

} // namespace detail

/// q(t) along a commanded wheel-rate motion (docs/model.md section 11).
/// \tparam Profile the wheel-rate profile, PiecewiseLinearTpl<Scalar> (a view) by default or one
///         that owns its breakpoints.
template <typename Scalar, typename Profile = PiecewiseLinearTpl<Scalar>>
class MotionIntegratorTpl {
public:
  /// \param model the robot.
  /// \param profile wheel rates (dtheta_r, dtheta_l) [rad/s] against t [s] (held by value).
  /// \param q0 coordinates at t0 [m, rad].
  /// \param t0 the start time [s].
  /// \param opt the integrator's tolerances and step limits.
  MotionIntegratorTpl(const ModelTpl<Scalar> &model, Profile profile, const Vector7<Scalar> &q0, Scalar t0,
                      const RkOptionsTpl<Scalar> &opt = {})
      : model_(model), profile_(std::move(profile)), rk_(opt), t_(t0), t_int_(t0), q_(q0), q_int_(q0) {}

  /// Integrates to t >= time(). False when the integrator stops early (status() says why;
  /// time() and q() hold the last accepted step).
  bool advance_to(Scalar t) {
    auto f = [this](Scalar tt, const Vector7<Scalar> &q, Vector7<Scalar> &qd) {
      qd = coordinate_rates(model_, q, profile_.value(tt));
    };
    Events ev{&profile_, &event_pending_};
    status_ = detail::advance_through_events(rk_, f, ev, t_int_, q_int_, t, t_, q_);
    return status_ == RkStatus::Ok;
  }

  /// The time reached [s].
  Scalar time() const { return t_; }
  /// The coordinates q at time() [m, rad].
  const Vector7<Scalar> &q() const { return q_; }
  /// Wheel rates eta(t) [rad/s] at time().
  Vector2<Scalar> eta() const { return profile_.value(t_); }
  /// Their rate of change [rad/s^2] at time(): the slope of the segment that starts at or contains
  /// time() (docs/model.md section 11).
  Vector2<Scalar> etadot() const { return profile_.slope(t_); }
  /// qdot = S(q) eta at time().
  Vector7<Scalar> qdot() const { return coordinate_rates(model_, q_, eta()); }
  /// Why the last advance_to() stopped (Ok when it reached its time).
  RkStatus status() const { return status_; }
  /// The integrator's step counts.
  const RkStats &stats() const { return rk_.stats(); }
  /// The robot's model.
  const ModelTpl<Scalar> &model() const { return model_; }
  /// The wheel-rate profile [rad/s against s].
  const Profile &profile() const { return profile_; }

  /// The output row at time(): the torques and floor forces the motion needs (inverse dynamics,
  /// docs/model.md sections 7 and 11), the accelerations S etadot + Sdot eta, the energy and the loads.
  TrajectoryRowTpl<Scalar> row() const {
    const Vector2<Scalar> e = eta(), ed = etadot();
    const InverseResultTpl<Scalar> inv = inverse_dynamics(model_, q_, e, ed);
    const SinCos<Scalar> sc{Scalar(q_[coord::SIGMA])}, heading{Scalar(q_[coord::PSI])};
    const Vector7<Scalar> nu = admissible_body_velocity(model_, sc, e);
    return make_row_body(model_, t_, q_, to_world(heading, nu), nu,
                         body_to_world_acceleration(heading, nu, inv.nudot), sc, inv.tau, inv.lambda);
  }

private:
  struct Events {
    static constexpr int kSwitches = 0;
    static constexpr bool kContinuous = false;
    const Profile *profile;
    bool *pending;
    Scalar next(Scalar t) const {
      return profile->next_breakpoint_after(t, std::numeric_limits<Scalar>::infinity());
    }
    void at_event(Scalar, const Vector7<Scalar> &) const {}
    void switching(Scalar, const Vector7<Scalar> &, Scalar *) const {}
  };

  ModelTpl<Scalar> model_;
  Profile profile_;
  DormandPrince<Scalar, 7> rk_;
  Scalar t_, t_int_; // reported time; the integrator's own (>= t_ with dense output)
  Vector7<Scalar> q_, q_int_;
  RkStatus status_ = RkStatus::Ok;
  bool event_pending_ = false; ///< an event at t_int_ not yet handled (advance_through_events)
};
using MotionIntegrator = MotionIntegratorTpl<double>; ///< MotionIntegratorTpl in double

/// The reduced forward dynamics (docs/model.md section 7) under a wheel-torque input (input.hpp), as
/// the ODE x = (q, eta, z) of 9 + NZ states: qdot = S(q) eta, etadot = reduced_dynamics(sigma,
/// eta, tau(t, q, qdot, z)), zdot = the input's state_rate() (augmented_ode_rate(),
/// component.hpp). NZ = input_states<Input>::value is 0 for an input without states of its own
/// (then x = (q, eta), 9 states, as before components existed).
/// \tparam Input TorqueProfileTpl<Scalar> (a scenario's torques) by default; any type with the
///         members input.hpp lists (and component.hpp's, for an input with states).
template <typename Scalar, typename Input = TorqueProfileTpl<Scalar>>
class ReducedSimulatorTpl {
public:
  /// The number of the input's own states.
  static constexpr int NZ = input_states<Input>::value;
  using State = Eigen::Matrix<Scalar, 9 + NZ, 1>;       ///< (q, eta) and the inputs' own states
  using ComponentState = ComponentStateTpl<Scalar, NZ>; ///< the inputs' own states (component.hpp)

  /// \param model the robot.
  /// \param input the wheel torques (held by value; its sample() is called here at t0).
  /// \param t0 the start time [s].
  /// \param opt the integrator's tolerances and step limits.
  /// \param q0 initial coordinates [m, rad]; \param eta0 initial wheel rates [rad/s]; the input's
  ///        states start at its initial_state().
  ReducedSimulatorTpl(const ModelTpl<Scalar> &model, Input input, const Vector7<Scalar> &q0,
                      const Vector2<Scalar> &eta0, Scalar t0, const RkOptionsTpl<Scalar> &opt = {})
      : model_(model), input_(std::move(input)), rk_(opt), t_(t0), t_int_(t0) {
    x_.template head<7>() = q0;
    x_.template segment<2>(7) = eta0;
    if constexpr (NZ > 0) x_.template tail<NZ>() = component::initial_state<Scalar>(input_);
    x_int_ = x_;
    component::sample(input_, t0, q0, qdot(), z());
  }

  /// Integrates to t >= time() [s]. False when the integrator stops early (status() says why; time() and
  /// state() hold the last accepted step).
  bool advance_to(Scalar t) {
    auto f = [this](Scalar tt, const State &x, State &xd) { xd = augmented_ode_rate(model_, tt, x, input_); };
    Events ev{this, &event_pending_};
    status_ = detail::advance_through_events(rk_, f, ev, t_int_, x_int_, t, t_, x_);
    return status_ == RkStatus::Ok;
  }

  /// The time reached [s].
  Scalar time() const { return t_; }
  /// The coordinates q at time() [m, rad].
  Vector7<Scalar> q() const { return x_.template head<7>(); }
  /// The wheel rates eta = (thetadot_r, thetadot_l) at time() [rad/s].
  Vector2<Scalar> eta() const { return x_.template segment<2>(7); }
  /// The input's own states at time() (empty for NZ = 0).
  ComponentState z() const { return x_.template tail<NZ>(); }
  /// The whole state (q, eta, the input's states).
  const State &state() const { return x_; }
  /// The coordinate rates qdot = S(q) eta at time() [m/s, rad/s] (docs/model.md section 5).
  Vector7<Scalar> qdot() const { return coordinate_rates(model_, q(), eta()); }
  /// The input's torques [N m] at time() and the current state.
  Vector2<Scalar> torque() const { return component::torque(input_, t_, q(), qdot(), z()); }
  /// etadot [rad/s^2] at time().
  Vector2<Scalar> etadot() const {
    return reduced_dynamics(model_, Scalar(x_[coord::SIGMA]), eta(), torque());
  }
  /// Why the last advance_to() stopped (Ok when it reached its time).
  RkStatus status() const { return status_; }
  /// The integrator's step counts.
  const RkStats &stats() const { return rk_.stats(); }
  /// The robot's model.
  const ModelTpl<Scalar> &model() const { return model_; }
  /// The wheel-torque input.
  const Input &input() const { return input_; }

  /// Reports every accepted step of the integrator to `observer` (DormandPrince::observe_steps:
  /// its start and end times and the state x = (q, eta) at its end), e.g. a report that must not
  /// depend on the output rows (run/stepper_report.hpp). nullptr: none.
  void observe_steps(typename DormandPrince<Scalar, int(State::RowsAtCompileTime)>::StepObserver observer,
                     void *context) {
    rk_.observe_steps(observer, context);
  }

  /// The output row at time(): rates, accelerations, torques, the multipliers from the inverse
  /// dynamics at the current etadot (docs/model.md section 7), the energy, the constraint residual,
  /// the loads and the input's states.
  TrajectoryRowTpl<Scalar> row() const {
    const SinCos<Scalar> sc{Scalar(x_[coord::SIGMA])}, heading{Scalar(x_[coord::PSI])};
    const Vector2<Scalar> e = eta();
    const Vector7<Scalar> nu = admissible_body_velocity(model_, sc, e), qd = to_world(heading, nu);
    const Vector2<Scalar> tau = component::torque(input_, t_, q(), qd, z());
    const Vector2<Scalar> ed = reduced_dynamics(model_, sc, e, tau);
    const InverseResultTpl<Scalar> inv = inverse_dynamics(model_, sc, e, ed);
    TrajectoryRowTpl<Scalar> r =
        make_row_body(model_, t_, x_.template head<7>(), qd, nu,
                      body_to_world_acceleration(heading, nu, inv.nudot), sc, tau, inv.lambda);
    if constexpr (NZ > 0) r.z = z();
    return r;
  }

private:
  /// The input's events and switching functions, on the ODE state.
  struct Events {
    static constexpr int kSwitches = Input::kSwitches;
    static constexpr bool kContinuous = input_continuous_at_events<Input>::value;
    ReducedSimulatorTpl *sim;
    bool *pending;
    Scalar next(Scalar t) const { return sim->input_.next_event(t); }
    void at_event(Scalar t, const State &x) const {
      const Vector7<Scalar> q = x.template head<7>();
      component::sample(sim->input_, t, q,
                        coordinate_rates(sim->model_, q, Vector2<Scalar>(x.template segment<2>(7))),
                        ComponentState(x.template tail<NZ>()));
    }
    void switching(Scalar t, const State &x, Scalar *g) const {
      const Vector7<Scalar> q = x.template head<7>();
      component::switching(sim->input_, t, q,
                           coordinate_rates(sim->model_, q, Vector2<Scalar>(x.template segment<2>(7))),
                           ComponentState(x.template tail<NZ>()), g);
    }
  };

  ModelTpl<Scalar> model_;
  Input input_;
  DormandPrince<Scalar, 9 + NZ> rk_;
  Scalar t_, t_int_;
  State x_, x_int_;
  RkStatus status_ = RkStatus::Ok;
  bool event_pending_ = false; ///< an event at t_int_ not yet handled (advance_through_events)
};
using ReducedSimulator = ReducedSimulatorTpl<double>; ///< ReducedSimulatorTpl in double

} // namespace ricimaf
