/// \file controller.hpp
/// \brief The tracking controller of MODEL.md section 14: tracking errors in the robot frame, the
///        two outer loops (Kanayama; the look-ahead point's input-output linearisation), the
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
#include "ricimaf/tracking/reference.hpp"

namespace ricimaf {
namespace tracking {

/// Tracking errors (MODEL.md section 14) of a pose against the reference, in the robot frame.
template <typename Scalar>
struct TrackingErrorTpl {
  Scalar x = Scalar(0);   ///< e_x = cos psi (x_d - x) + sin psi (y_d - y) [m], ahead of the robot
  Scalar y = Scalar(0);   ///< e_y = -sin psi (x_d - x) + cos psi (y_d - y) [m], to its left
  Scalar psi = Scalar(0); ///< e_psi = psi_d - psi wrapped to (-pi, pi] [rad]
};

/// The errors of `pose` against the reference state `ref` (MODEL.md section 14).
template <typename Scalar>
TrackingErrorTpl<Scalar> tracking_error(const ReferenceStateTpl<Scalar> &ref, const PoseTpl<Scalar> &pose) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(pose.psi), s = sin(pose.psi);
  const Scalar dx = ref.x - pose.x, dy = ref.y - pose.y;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_to_half_open(ref.psi - pose.psi)};
}

/// Gains of the Kanayama loop (MODEL.md section 14; Kanayama et al. 1990).
template <typename Scalar>
struct KanayamaGainsTpl {
  Scalar kx = Scalar(10);     ///< k_x [1/s]: e_x decays at k_x (the pole s = -k_x)
  Scalar ky = Scalar(64);     ///< k_y [1/m^2]: omega gets v_d k_y e_y [rad/s]
  Scalar ktheta = Scalar(16); ///< k_theta [1/m]: omega gets |v_d| k_theta sin e_psi [rad/s]
};

/// Kanayama's law (MODEL.md section 14): v_c = v_d cos e_psi + k_x e_x, omega_c = omega_d +
/// v_d k_y e_y + |v_d| k_theta sin e_psi. Linearised about e = 0 on a straight reference the
/// errors obey e_x' = -k_x e_x and (e_y, e_psi)' = [[0, v_d], [-v_d k_y, -|v_d| k_theta]] (e_y,
/// e_psi): the poles of (s + k_x)(s^2 + |v_d| k_theta s + v_d^2 k_y), stable for either sign of v_d
/// (the |v_d| is what keeps a reversing robot stable) and critically damped at k_theta = 2
/// sqrt(k_y). On a curve omega_d couples e_x and e_y, adding omega_d^2 (s + |v_d| k_theta) to that
/// polynomial.
/// \return the commanded twist (v_c [m/s], omega_c [rad/s]).
template <typename Scalar>
TwistTpl<Scalar> kanayama(const ReferenceStateTpl<Scalar> &ref, const TrackingErrorTpl<Scalar> &e,
                          const KanayamaGainsTpl<Scalar> &g) {
  using std::abs;
  using std::cos;
  using std::sin;
  return {ref.v * cos(e.psi) + g.kx * e.x,
          ref.omega + ref.v * g.ky * e.y + abs(ref.v) * g.ktheta * sin(e.psi)};
}

/// Gains of the look-ahead loop (MODEL.md section 14; Yun & Yamamoto 1993).
template <typename Scalar>
struct LookaheadGainsTpl {
  Scalar distance = Scalar(0.05); ///< L_p [m], != 0: the point P = O + L_p (cos psi, sin psi)
  Scalar k = Scalar(5);           ///< k [1/s], > 0: the point's error decays at k
};

/// The look-ahead point P = O + L_p (cos psi, sin psi) of a pose [m].
template <typename Scalar>
Vector2<Scalar> lookahead_point(Scalar x, Scalar y, Scalar psi, Scalar distance) {
  using std::cos;
  using std::sin;
  return {x + distance * cos(psi), y + distance * sin(psi)};
}

/// The look-ahead law (MODEL.md section 14): (v_c, omega_c) = A(psi)^-1 (pdot_Pd + k (p_Pd - p_P)),
/// A = [cos psi, -L_p sin psi; sin psi, L_p cos psi] (det A = L_p), p_Pd = p_d + L_p (cos psi_d,
/// sin psi_d) and pdot_Pd = v_d (cos psi_d, sin psi_d) + L_p omega_d (-sin psi_d, cos psi_d). With
/// the commanded twist realised, p_P' = pdot_Pd + k (p_Pd - p_P): the point's error decays as
/// e^{-k t} exactly, while the heading is internal dynamics, stable for v_d / L_p > 0 and unstable
/// for v_d / L_p < 0 (a robot reversing with the point ahead of it turns around).
template <typename Scalar>
TwistTpl<Scalar> lookahead(const ReferenceStateTpl<Scalar> &ref, const PoseTpl<Scalar> &pose,
                           const LookaheadGainsTpl<Scalar> &g) {
  using std::cos;
  using std::sin;
  const Scalar L = g.distance;
  const Scalar cd = cos(ref.psi), sd = sin(ref.psi);
  const Vector2<Scalar> pd(ref.x + L * cd, ref.y + L * sd);
  const Vector2<Scalar> pd_rate(ref.v * cd - L * ref.omega * sd, ref.v * sd + L * ref.omega * cd);
  const Scalar c = cos(pose.psi), s = sin(pose.psi);
  const Vector2<Scalar> p(pose.x + L * c, pose.y + L * s);
  const Vector2<Scalar> w = pd_rate + g.k * (pd - p);
  // A^-1 = [cos psi, sin psi; -sin psi / L_p, cos psi / L_p]
  return {c * w[0] + s * w[1], (-s * w[0] + c * w[1]) / L};
}

/// The wheel-rate and wheel-acceleration limits (MODEL.md section 14, "Limits"), the same for both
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
  bool active() const { return rate_scale < Scalar(1) || accel_scale < Scalar(1); }
};

/// The limits of MODEL.md section 14 with one common scale for both wheels:
///   target = s_v eta_c, s_v = min(1, eta_max / max_i |eta_c,i|)            (the curvature is kept)
///   eta    = eta_prev + s_a (target - eta_prev), s_a = min(1, alpha_max T / max_i |target_i - eta_prev,i|)
/// The rate limit is applied to the target first, then the acceleration limit towards it. This is
/// MODEL.md's pair of scalings in the other order, chosen because it keeps both limits: eta is
/// a convex combination of eta_prev and a target inside the box |eta_i| <= eta_max, so it is
/// inside the box whenever eta_prev is, and it moves by at most alpha_max T. MODEL.md's order
/// (the acceleration step first, then the rate scale) can exceed the acceleration limit when the
/// rate limit binds: from eta_prev = (25, 25) at eta_max = 25 towards (125, -75) with
/// alpha_max T = 0.1 it gives (25, 24.80), a change of 0.2 on the left wheel. When only the rate
/// limit binds both orders give s_v eta_c, whose wheel-rate ratio is that of eta_c; when the
/// acceleration limit binds the change keeps the direction of target - eta_prev.
/// \param eta_c   the outer loop's wheel rates [rad/s].
/// \param eta_prev the command of the previous period [rad/s].
/// \param period  T [s], > 0.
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

/// The computed-torque inner loop on the wheel rates (MODEL.md section 14, torque drive):
///   tau = H(sigma_hat) (etadot_ff + k_v (eta_c - eta_hat)) + h(sigma_hat, eta_hat, sigmadot_hat),
/// H = S^T M S and h = S^T (M Sdot eta + c + D S eta) those of the reduced dynamics (MODEL.md
/// section 7), here through inverse_dynamics() of the controller's model at (sigma_hat, eta_hat)
/// with the desired wheel accelerations; sigmadot_hat is the caster swivel rate of that state,
/// caster_swivel_rate(sigma_hat, twist(eta_hat)) (MODEL.md section 5), as the reduced dynamics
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

/// Which outer loop (MODEL.md section 14).
enum class OuterLoop : int { Kanayama = 0, Lookahead = 1 };

/// Settings of a TrackingControllerTpl.
template <typename Scalar>
struct ControllerSettingsTpl {
  OuterLoop outer = OuterLoop::Kanayama;
  KanayamaGainsTpl<Scalar> kanayama;
  LookaheadGainsTpl<Scalar> lookahead;
  Scalar period = Scalar(1e-3); ///< T [s], > 0
  WheelLimitsTpl<Scalar> limits;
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

/// The outer loop and the limits of MODEL.md section 14, once per control period, with its one
/// piece of state: the previous period's wheel-rate command (for the acceleration limit).
///
/// Usage per sample t_k: `const auto cmd = ctl.update(reference, t_k, pose_hat);` then send
/// cmd.rates.eta as the step rate, or to computed_torque() with the same model.
template <typename Scalar>
class TrackingControllerTpl {
public:
  /// \param model the controller's model (its wheel radius and track width turn twists into
  ///        wheel rates; a torque drive's computed torque uses the same model).
  /// \param initial_rates the wheel rates [rad/s] the robot starts with (the previous command of
  ///        the first period).
  TrackingControllerTpl(const ModelTpl<Scalar> &model, const ControllerSettingsTpl<Scalar> &settings,
                        const Vector2<Scalar> &initial_rates = Vector2<Scalar>::Zero())
      : model_(model), settings_(settings), previous_(initial_rates) {}

  const ModelTpl<Scalar> &model() const { return model_; }
  const ControllerSettingsTpl<Scalar> &settings() const { return settings_; }
  /// The last command sent [rad/s].
  const Vector2<Scalar> &previous_rates() const { return previous_; }

  /// One period: the reference at t [s], the errors of the pose estimate, the outer loop's twist,
  /// its wheel rates through the limits, and the feed-forward accelerations.
  TrackingCommandTpl<Scalar> update(const ReferenceTpl<Scalar> &reference, Scalar t,
                                    const PoseTpl<Scalar> &pose) {
    TrackingCommandTpl<Scalar> c;
    c.reference = reference.at(t);
    c.error = tracking_error(c.reference, pose);
    c.twist = settings_.outer == OuterLoop::Kanayama ? kanayama(c.reference, c.error, settings_.kanayama)
                                                     : lookahead(c.reference, pose, settings_.lookahead);
    c.rates = limit_wheel_rates(wheel_rates_from_twist(model_, c.twist), previous_, settings_.period,
                                settings_.limits);
    c.etadot_ff = wheel_rates_from_twist(model_, TwistTpl<Scalar>{c.reference.vdot, c.reference.omegadot});
    previous_ = c.rates.eta;
    return c;
  }

private:
  ModelTpl<Scalar> model_;
  ControllerSettingsTpl<Scalar> settings_;
  Vector2<Scalar> previous_;
};
using TrackingController = TrackingControllerTpl<double>;
using TrackingControllerf = TrackingControllerTpl<float>;

} // namespace tracking
} // namespace ricimaf
