/// \file controller.hpp
/// \brief The tracking controller of docs/model.md section 14: the outer loop of the choice
///        OuterLoopSettingsTpl (outer_loops.hpp: Kanayama, the look-ahead point, pure pursuit), the
///        wheel-rate and wheel-acceleration limits with one common scale, the computed-torque
///        inner loop on the reduced dynamics, and TrackingControllerTpl, which runs them once per
///        control period.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double (the firmware example
/// runs it in float). The controller knows only its own model (ModelTpl): in a simulation that
/// model may differ from the robot's.
#pragma once

#include <cmath>
#include <limits>

#include "ricimaf/dynamics.hpp"
#include "ricimaf/kinematics.hpp"
#include "ricimaf/tracking/angle.hpp"
#include "ricimaf/tracking/outer_loops.hpp"
#include "ricimaf/tracking/reference.hpp"

namespace ricimaf {
namespace tracking {

/// The wheel-rate and wheel-acceleration limits (docs/model.md section 14, "Limits"), the same for both
/// wheels. An infinite value is no limit.
template <typename Scalar>
struct WheelLimitsTpl {
  Scalar max_rate = std::numeric_limits<Scalar>::infinity();  ///< eta_max [rad/s], > 0
  Scalar max_accel = std::numeric_limits<Scalar>::infinity(); ///< alpha_max [rad/s^2], > 0
};

/// A wheel-rate command after the limits.
template <typename Scalar>
struct LimitedRatesTpl {
  Vector2<Scalar> eta = Vector2<Scalar>::Zero(); ///< the command sent [rad/s]
  Scalar rate_scale = Scalar(1);                 ///< s_v in (0, 1]: the target's scale
  Scalar accel_scale = Scalar(1);                ///< s_a in [0, 1]: how far towards the target
  /// Whether a limit changed the command.
  bool active() const { return rate_scale < Scalar(1) || accel_scale < Scalar(1); }
};

/// The limits of docs/model.md section 14 with one common scale for both wheels:
///   target = s_v eta_c, s_v = min(1, eta_max / max_i |eta_c,i|)            (the curvature is kept)
///   eta    = eta_prev + s_a (target - eta_prev), s_a = min(1, alpha_max T / max_i |target_i - eta_prev,i|)
/// The rate limit is applied to the target first, then the acceleration limit towards it (the order
/// docs/model.md section 14 gives), because it keeps both limits: eta is a convex combination of
/// eta_prev and a target inside the box |eta_i| <= eta_max, so it is inside the box whenever
/// eta_prev is, and it moves by at most alpha_max T. The other order, as first specified
/// (the acceleration step first, then the rate scale), can exceed the acceleration limit when the
/// rate limit binds: from eta_prev = (25, 25) at eta_max = 25 towards (125, -75) with
/// alpha_max T = 0.1 it gives (25, 24.80), a change of 0.2 on the left wheel. When only the rate
/// limit binds both orders give s_v eta_c, whose wheel-rate ratio is that of eta_c; when the
/// acceleration limit binds the change keeps the direction of target - eta_prev.
/// \param eta_c   the outer loop's wheel rates [rad/s].
/// \param eta_prev the command of the previous period [rad/s].
/// \param period  T [s], > 0.
/// \param limits  eta_max [rad/s] and alpha_max [rad/s^2] (infinite: no limit).
template <typename Scalar>
LimitedRatesTpl<Scalar> limit_wheel_rates(const Vector2<Scalar> &eta_c, const Vector2<Scalar> &eta_prev,
                                          Scalar period, const WheelLimitsTpl<Scalar> &limits) {
  using std::abs;
  using std::max;
  LimitedRatesTpl<Scalar> out;
  const Scalar peak = max(abs(eta_c[0]), abs(eta_c[1]));
  if (peak > limits.max_rate) out.rate_scale = limits.max_rate / peak;
  const Vector2<Scalar> target = out.rate_scale * eta_c;
  const Vector2<Scalar> change = target - eta_prev;
  const Scalar step = max(abs(change[0]), abs(change[1])), allowed = limits.max_accel * period;
  if (step > allowed) out.accel_scale = allowed / step;
  out.eta = out.accel_scale < Scalar(1) ? Vector2<Scalar>(eta_prev + out.accel_scale * change) : target;
  return out;
}

/// The computed-torque inner loop on the wheel rates (docs/model.md section 14, torque drive):
///   tau = H(sigma_hat) (etadot_ff + k_v (eta_c - eta_hat)) + h(sigma_hat, eta_hat, sigmadot_hat),
/// H = S^T M S and h = S^T (M Sdot eta + c + D S eta) those of the reduced dynamics (docs/model.md
/// section 7), here through inverse_dynamics() of the controller's model at (sigma_hat, eta_hat)
/// with the desired wheel accelerations; sigmadot_hat is the caster swivel rate of that state,
/// caster_swivel_rate(sigma_hat, twist(eta_hat)) (docs/model.md section 5), as the reduced dynamics
/// have it. With a perfect model and sensing the wheel rates then obey etadot = etadot_ff +
/// k_v (eta_c - eta).
/// \param model     the controller's model.
/// \param sigma_hat caster angle estimate [rad]; \param eta_hat wheel-rate estimate [rad/s].
/// \param eta_c     wheel-rate command [rad/s]; \param etadot_ff feed-forward [rad/s^2].
/// \param kv        k_v [1/s].
/// \return (tau_r, tau_l) [N m] on the wheel axles.
template <typename Scalar>
Vector2<Scalar> computed_torque(const ModelTpl<Scalar> &model, Scalar sigma_hat,
                                const Vector2<Scalar> &eta_hat, const Vector2<Scalar> &eta_c,
                                const Vector2<Scalar> &etadot_ff, Scalar kv) {
  const Vector2<Scalar> etadot = etadot_ff + kv * (eta_c - eta_hat);
  return inverse_dynamics(model, sigma_hat, eta_hat, etadot).tau;
}

/// Settings of a TrackingControllerTpl.
/// \tparam Outer the choice of outer loops: the registry's (outer_loops.hpp), or a variant of fewer
///         of them, so that a firmware links only the loops it can run (examples/firmware).
template <typename Scalar, typename Outer = OuterLoopSettingsTpl<Scalar>>
struct ControllerSettingsTpl {
  /// The outer loop and its gains (default: the choice's first alternative, Kanayama, with its
  /// default gains).
  Outer outer;
  Scalar period = Scalar(1e-3);  ///< T [s], > 0
  WheelLimitsTpl<Scalar> limits; ///< the wheel-rate and acceleration limits
};

/// What one control period commands.
template <typename Scalar>
struct TrackingCommandTpl {
  ReferenceStateTpl<Scalar> reference; ///< the reference at the sample time
  TrackingErrorTpl<Scalar> error;      ///< errors of the pose estimate against it
  TwistTpl<Scalar> twist;              ///< the outer loop's twist (v_c, omega_c), before the limits
  LimitedRatesTpl<Scalar> rates;       ///< the wheel-rate command eta_c after the limits [rad/s]
  /// The feed-forward wheel accelerations [rad/s^2]: those of the reference's (vdot_d, omegadot_d).
  Vector2<Scalar> etadot_ff = Vector2<Scalar>::Zero();
};

/// The outer loop and the limits of docs/model.md section 14, once per control period, with its state:
/// the previous period's wheel-rate command (for the acceleration limit) and the outer loop's own
/// (pure pursuit's closest point).
///
/// Usage per sample t_k: `const auto cmd = ctl.update(reference, t_k, pose_hat);` then send
/// cmd.rates.eta as the step rate, or to computed_torque() with the same model.
template <typename Scalar, typename Outer = OuterLoopSettingsTpl<Scalar>>
class TrackingControllerTpl {
public:
  /// \param model the controller's model (its wheel radius and track width turn twists into
  ///        wheel rates; a torque drive's computed torque uses the same model).
  /// \param settings the outer loop, its gains, the period T and the limits.
  /// \param initial_rates the wheel rates [rad/s] the robot starts with (the previous command of
  ///        the first period).
  TrackingControllerTpl(const ModelTpl<Scalar> &model, const ControllerSettingsTpl<Scalar, Outer> &settings,
                        const Vector2<Scalar> &initial_rates = Vector2<Scalar>::Zero())
      : model_(model), settings_(settings), outer_(settings.outer), previous_(initial_rates) {
    visit_choice(outer_, [](auto &loop) { loop.start(); });
  }

  /// The controller's model.
  const ModelTpl<Scalar> &model() const { return model_; }
  /// The settings.
  const ControllerSettingsTpl<Scalar, Outer> &settings() const { return settings_; }
  /// The last command sent [rad/s].
  const Vector2<Scalar> &previous_rates() const { return previous_; }

  /// One period: the reference at t [s], the errors of the pose estimate, the outer loop's twist,
  /// its wheel rates through the limits, and the feed-forward accelerations.
  TrackingCommandTpl<Scalar> update(const ReferenceTpl<Scalar> &reference, Scalar t,
                                    const PoseTpl<Scalar> &pose) {
    TrackingCommandTpl<Scalar> c;
    c.reference = reference.at(t);
    c.error = tracking_error(c.reference, pose);
    const OuterLoopInputTpl<Scalar> in{reference, t, c.reference, c.error, pose};
    c.twist = visit_choice(outer_, [&](auto &loop) { return loop.twist(in); });
    c.rates = limit_wheel_rates(wheel_rates_from_twist(model_, c.twist), previous_, settings_.period,
                                settings_.limits);
    c.etadot_ff = wheel_rates_from_twist(model_, TwistTpl<Scalar>{c.reference.vdot, c.reference.omegadot});
    previous_ = c.rates.eta;
    return c;
  }

private:
  ModelTpl<Scalar> model_;
  ControllerSettingsTpl<Scalar, Outer> settings_;
  Outer outer_; ///< the outer loop at work (its own state, if any)
  Vector2<Scalar> previous_;
};
using TrackingController = TrackingControllerTpl<double>; ///< TrackingControllerTpl in double
using TrackingControllerf = TrackingControllerTpl<float>; ///< TrackingControllerTpl in float

} // namespace tracking
} // namespace ricimaf
