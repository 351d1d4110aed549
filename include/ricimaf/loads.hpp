/// \file loads.hpp
/// \brief Normal loads on the three contacts and the friction each needs (docs/model.md section 10):
///        is the rigid no-slip model still true?
#pragma once

#include <cmath>
#include <limits>

#include "ricimaf/dynamics.hpp"

namespace ricimaf {

/// Normal loads [N] and grip [-] of the three contacts at one instant (docs/model.md section 10).
template <typename Scalar>
struct ContactLoadsTpl {
  bool determinate = true; ///< false when the three contacts are collinear: loads and grips are NaN
  ///@{
  /// The normal load of the right wheel, the left wheel and the caster wheel [N] (docs/model.md section 10).
  Scalar normal_r = Scalar(0), normal_l = Scalar(0), normal_caster = Scalar(0);
  ///@}
  ///@{
  /// The friction coefficient each contact needs: |tangential force| / N [-]; +inf where that
  /// contact has lifted (N <= 0).
  Scalar grip_r = Scalar(0), grip_l = Scalar(0), grip_caster = Scalar(0);
  ///@}
};
using ContactLoads = ContactLoadsTpl<double>; ///< ContactLoadsTpl in double

/// The robot's mass centre G in the body frame [m] (docs/model.md section 10): the mass-weighted mean of
/// the body centres of section 6 (it moves with sigma through the caster wheel).
template <typename Scalar>
Vector2<Scalar> mass_centre(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc) {
  // (m_c a + m_f p + m_cw (p - d cos sigma)) / m, -m_cw d sin sigma / m
  return {model.xg0() - model.kg() * sc.c, -model.kg() * sc.s};
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar>
Vector2<Scalar> mass_centre(const ModelTpl<Scalar> &model, Scalar sigma) {
  return mass_centre(model, SinCos<Scalar>(sigma));
}

/// The caster wheel's contact point in the body frame [m]: (p - d cos sigma, -d sin sigma).
template <typename Scalar>
Vector2<Scalar> caster_contact(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc) {
  return {model.p() - model.d() * sc.c, -model.d() * sc.s};
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar>
Vector2<Scalar> caster_contact(const ModelTpl<Scalar> &model, Scalar sigma) {
  return caster_contact(model, SinCos<Scalar>(sigma));
}

/// The floor's total horizontal force on the robot in the body frame [N] (docs/model.md section 10):
/// F = (lambda_r + lambda_l) x_b + lambda_lat y_b + lambda_caster_roll h + lambda_caster_lat n.
template <typename Scalar, typename Derived>
Vector2<Scalar> floor_force(const SinCos<Scalar> &sc, const Eigen::MatrixBase<Derived> &lambda) {
  const Scalar c = sc.c, s = sc.s;
  return {lambda[RIGHT_ROLL] + lambda[LEFT_ROLL] + c * lambda[CASTER_ROLL] - s * lambda[CASTER_LATERAL],
          lambda[LATERAL] + s * lambda[CASTER_ROLL] + c * lambda[CASTER_LATERAL]};
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar, typename Derived>
Vector2<Scalar> floor_force(Scalar sigma, const Eigen::MatrixBase<Derived> &lambda) {
  return floor_force(SinCos<Scalar>(sigma), lambda);
}

/// Normal loads and grip (docs/model.md section 10) from the caster angle and the five multipliers.
///
/// All masses lumped at the height h_G, the bodies' own heights and the wheels' spin momentum
/// neglected (a few percent of the load transfer on RICIMAF; docs/derivation.md). With F from
/// floor_force(), the loads solve N_r + N_l + N_c = m g and sum_k N_k (x_k - x_G) = -h_G F_x,
/// sum_k N_k (y_k - y_G) = -h_G F_y. The determinant of that system is -l x_c (x_c: the caster
/// contact's x), so the loads are indeterminate exactly when the caster contact lies on the axle
/// line; then `determinate` is false and every load and grip is NaN (never an invented number).
template <typename Scalar, typename Derived>
ContactLoadsTpl<Scalar> contact_loads(const ModelTpl<Scalar> &model, const SinCos<Scalar> &sc,
                                      const Eigen::MatrixBase<Derived> &lambda_in) {
  const Vector5<Scalar> lambda = lambda_in;
  using std::abs;
  using std::sqrt;
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  ContactLoadsTpl<Scalar> out;
  const Vector2<Scalar> G = mass_centre(model, sc);
  const Vector2<Scalar> C = caster_contact(model, sc);
  const Vector2<Scalar> F = floor_force(sc, lambda);
  const Scalar hl = model.l() / Scalar(2);
  const Scalar weight = model.mass() * gravity<Scalar>();
  const Scalar scale = abs(model.p()) + model.d() + model.l();
  if (!(abs(C[0]) > Scalar(64) * std::numeric_limits<Scalar>::epsilon() * scale)) {
    out.determinate = false;
    out.normal_r = out.normal_l = out.normal_caster = nan;
    out.grip_r = out.grip_l = out.grip_caster = nan;
    return out;
  }
  const Scalar h = model.params().geometry.com_height;
  // Moments about G: x-equation gives N_c directly (the wheels sit at x = 0).
  // sum N_k x_k - x_G m g = -h F_x  ->  N_c x_c = x_G m g - h F_x
  out.normal_caster = (G[0] * weight - h * F[0]) / C[0];
  // y-equation: -hl N_r + hl N_l + y_c N_c - y_G m g = -h F_y, with N_r + N_l = m g - N_c
  const Scalar wheels = weight - out.normal_caster;
  const Scalar diff = (G[1] * weight - h * F[1] - C[1] * out.normal_caster) / hl; // N_l - N_r
  out.normal_r = Scalar(0.5) * (wheels - diff);
  out.normal_l = Scalar(0.5) * (wheels + diff);
  // Split of the lateral force between the driven wheels, in proportion to max(N, 0).
  const Scalar nr = out.normal_r > Scalar(0) ? out.normal_r : Scalar(0);
  const Scalar nl = out.normal_l > Scalar(0) ? out.normal_l : Scalar(0);
  if (nr + nl > Scalar(0)) {
    const Scalar sr = nr / (nr + nl), sl = Scalar(1) - sr;
    const Scalar lat = lambda[LATERAL];
    out.grip_r = nr > Scalar(0)
                     ? sqrt(lambda[RIGHT_ROLL] * lambda[RIGHT_ROLL] + sr * lat * sr * lat) / out.normal_r
                     : inf;
    out.grip_l = nl > Scalar(0)
                     ? sqrt(lambda[LEFT_ROLL] * lambda[LEFT_ROLL] + sl * lat * sl * lat) / out.normal_l
                     : inf;
  } else {
    out.grip_r = out.grip_l = inf;
  }
  out.grip_caster = out.normal_caster > Scalar(0) ? sqrt(lambda[CASTER_ROLL] * lambda[CASTER_ROLL] +
                                                         lambda[CASTER_LATERAL] * lambda[CASTER_LATERAL]) /
                                                        out.normal_caster
                                                  : inf;
  return out;
}

/// Overload on the caster angle sigma [rad].
template <typename Scalar, typename Derived>
ContactLoadsTpl<Scalar> contact_loads(const ModelTpl<Scalar> &model, Scalar sigma,
                                      const Eigen::MatrixBase<Derived> &lambda) {
  return contact_loads(model, SinCos<Scalar>(sigma), lambda);
}

} // namespace ricimaf
