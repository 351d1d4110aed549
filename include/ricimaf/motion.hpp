/// \file motion.hpp
/// \brief Integration along a commanded motion and along the reduced forward dynamics with the
///        core's Dormand-Prince integrator (rk.hpp): no heap, no exceptions.
///
/// - MotionIntegratorTpl: q(t) from qdot = S(q) eta(t) for a piecewise-linear wheel-rate profile
///   eta(t) (MODEL.md section 11). The caller computes tau and lambda at its output times with
///   inverse_dynamics(model, q, profile.value(t), profile.slope(t)).
/// - ReducedSimulatorTpl: the 9-state ODE (q, eta) of the reduced dynamics (MODEL.md section 7)
///   under a piecewise-linear torque profile; the constraints hold by construction.
///
/// Both stop at every breakpoint of their profile and restart the step history there (the
/// right-hand side has a kink in time), so no step straddles a breakpoint.
#pragma once

#include "ricimaf/dynamics.hpp"
#include "ricimaf/profile.hpp"
#include "ricimaf/rk.hpp"
#include "ricimaf/trajectory.hpp"

#include <limits>

namespace ricimaf {

namespace detail {
/// Advances the integrator state (t_int, x_int) so that it covers t_target, through the breakpoints
/// of `profile` (landing on each and resetting `rk` there), and sets (t_out, x_out) to the state at
/// t_target: x_int itself when the steps end there, else the dense output of the covering step.
/// On failure (t_out, x_out) is the last accepted step.
template <typename Scalar, typename Rk, typename F, typename State>
RkStatus advance_through_breakpoints(Rk &rk, F &&f, const PiecewiseLinearTpl<Scalar> &profile, Scalar &t_int,
                                     State &x_int, Scalar t_target, Scalar &t_out, State &x_out) {
  const bool dense = rk.options().dense_output;
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  while (t_int < t_target) {
    const Scalar tb = profile.next_breakpoint_after(t_int, inf);
    const bool land = tb <= t_target; // land on the breakpoint and restart there
    const RkStatus s = land ? rk.integrate(f, t_int, x_int, tb, tb)
                            : rk.integrate(f, t_int, x_int, t_target, dense ? tb : t_target);
    if (s != RkStatus::Ok) {
      t_out = t_int;
      x_out = x_int;
      return s;
    }
    if (land) rk.reset();
  }
  t_out = t_target;
  x_out = t_int == t_target ? x_int : rk.dense_output(t_target);
  return RkStatus::Ok;
}
} // namespace detail

/// q(t) along a commanded wheel-rate motion (MODEL.md section 11).
template <typename Scalar>
class MotionIntegratorTpl {
public:
  /// \param profile wheel rates (dtheta_r, dtheta_l) [rad/s] against t [s]; must outlive this object.
  /// \param q0 coordinates at t0 [m, rad].
  MotionIntegratorTpl(const ModelTpl<Scalar> &model, const PiecewiseLinearTpl<Scalar> &profile,
                      const Vector7<Scalar> &q0, Scalar t0, const RkOptionsTpl<Scalar> &opt = {})
      : model_(&model), profile_(&profile), rk_(opt), t_(t0), t_int_(t0), q_(q0), q_int_(q0) {}

  /// Integrates to t >= time(). False when the integrator stops early (status() says why;
  /// time() and q() hold the last accepted step).
  bool advance_to(Scalar t) {
    auto f = [this](Scalar tt, const Vector7<Scalar> &q, Vector7<Scalar> &qd) {
      qd = coordinate_rates(*model_, q, profile_->value(tt));
    };
    status_ = detail::advance_through_breakpoints(rk_, f, *profile_, t_int_, q_int_, t, t_, q_);
    return status_ == RkStatus::Ok;
  }

  Scalar time() const { return t_; }
  const Vector7<Scalar> &q() const { return q_; }
  /// Wheel rates eta(t) [rad/s] at time().
  Vector2<Scalar> eta() const { return profile_->value(t_); }
  /// qdot = S(q) eta at time().
  Vector7<Scalar> qdot() const { return coordinate_rates(*model_, q_, eta()); }
  RkStatus status() const { return status_; }
  const RkStats &stats() const { return rk_.stats(); }

private:
  const ModelTpl<Scalar> *model_;
  const PiecewiseLinearTpl<Scalar> *profile_;
  DormandPrince<Scalar, 7> rk_;
  Scalar t_, t_int_; // reported time; the integrator's own (>= t_ with dense output)
  Vector7<Scalar> q_, q_int_;
  RkStatus status_ = RkStatus::Ok;
};
using MotionIntegrator = MotionIntegratorTpl<double>;

/// The reduced forward dynamics (MODEL.md section 7) under a torque profile, as the 9-state ODE
/// x = (q, eta): qdot = S(q) eta, etadot = reduced_dynamics(sigma, eta, tau(t)).
template <typename Scalar>
class ReducedSimulatorTpl {
public:
  using State = Eigen::Matrix<Scalar, 9, 1>;

  /// \param torque (tau_r, tau_l) [N m] against t [s]; must outlive this object.
  /// \param eta0 initial wheel rates [rad/s].
  ReducedSimulatorTpl(const ModelTpl<Scalar> &model, const PiecewiseLinearTpl<Scalar> &torque,
                      const Vector7<Scalar> &q0, const Vector2<Scalar> &eta0, Scalar t0,
                      const RkOptionsTpl<Scalar> &opt = {})
      : model_(&model), torque_(&torque), rk_(opt), t_(t0), t_int_(t0) {
    x_ << q0, eta0;
    x_int_ = x_;
  }

  bool advance_to(Scalar t) {
    auto f = [this](Scalar tt, const State &x, State &xd) {
      xd = reduced_ode_rate(*model_, x, torque_->value(tt));
    };
    status_ = detail::advance_through_breakpoints(rk_, f, *torque_, t_int_, x_int_, t, t_, x_);
    return status_ == RkStatus::Ok;
  }

  Scalar time() const { return t_; }
  Vector7<Scalar> q() const { return x_.template head<7>(); }
  Vector2<Scalar> eta() const { return x_.template tail<2>(); }
  const State &state() const { return x_; }
  Vector7<Scalar> qdot() const { return coordinate_rates(*model_, q(), eta()); }
  Vector2<Scalar> torque() const { return torque_->value(t_); }
  /// etadot [rad/s^2] at time().
  Vector2<Scalar> etadot() const {
    return reduced_dynamics(*model_, Scalar(x_[coord::SIGMA]), eta(), torque());
  }
  RkStatus status() const { return status_; }
  const RkStats &stats() const { return rk_.stats(); }

  /// The output row at time(): rates, torques, the multipliers from the inverse dynamics at the
  /// current etadot (MODEL.md section 7), the energy, the constraint residual and the loads.
  TrajectoryRowTpl<Scalar> row() const {
    const ModelTpl<Scalar> &m = *model_;
    const SinCos<Scalar> sc{Scalar(x_[coord::SIGMA])}, heading{Scalar(x_[coord::PSI])};
    const Vector2<Scalar> eta = x_.template tail<2>(), tau = torque();
    const InverseResultTpl<Scalar> inv = inverse_dynamics(m, sc, eta, reduced_dynamics(m, sc, eta, tau));
    const Vector7<Scalar> nu = admissible_body_velocity(m, sc, eta);
    return make_row_body(m, t_, x_.template head<7>(), to_world(heading, nu), nu, sc, tau, inv.lambda);
  }

private:
  const ModelTpl<Scalar> *model_;
  const PiecewiseLinearTpl<Scalar> *torque_;
  DormandPrince<Scalar, 9> rk_;
  Scalar t_, t_int_;
  State x_, x_int_;
  RkStatus status_ = RkStatus::Ok;
};
using ReducedSimulator = ReducedSimulatorTpl<double>;

} // namespace ricimaf
