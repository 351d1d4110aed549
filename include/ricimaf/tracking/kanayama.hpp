/// \file kanayama.hpp
/// \brief The Kanayama outer loop (docs/model.md section 14; Kanayama et al. 1990), an alternative of
///        the outer-loop choice (outer_loops.hpp): `outer: kanayama`, gains kx, ky, ktheta.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <cmath>

#include "ricimaf/tracking/outer_loop.hpp"

namespace ricimaf {
namespace tracking {

template <typename Scalar>
struct KanayamaGainsTpl;

/// Kanayama's law (docs/model.md section 14): v_c = v_d cos e_psi + k_x e_x, omega_c = omega_d +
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

/// Gains of the Kanayama loop (docs/model.md section 14; Kanayama et al. 1990), and the loop itself
/// as an outer loop of the choice (outer_loop.hpp).
template <typename Scalar>
struct KanayamaGainsTpl {
  Scalar kx = Scalar(10);     ///< k_x [1/s]: e_x decays at k_x (the pole s = -k_x)
  Scalar ky = Scalar(64);     ///< k_y [1/m^2]: omega gets v_d k_y e_y [rad/s]
  Scalar ktheta = Scalar(16); ///< k_theta [1/m]: omega gets |v_d| k_theta sin e_psi [rad/s]

  /// The name the tracking file and Python give this choice (tracking/choice.hpp).
  static constexpr const char *kName = "kanayama";
  /// Calls f(key, value, range) for each setting, in the file's order: the loader, the checks and Python read
  /// them from it.
  template <typename Self, typename F>
  static void for_each_setting(Self &g, F &&f) {
    f(Setting{"kx", "1/s", Bound::Positive}, g.kx);
    f(Setting{"ky", "1/m^2", Bound::Positive}, g.ky);
    f(Setting{"ktheta", "1/m", Bound::Positive}, g.ktheta);
  }
  /// Nothing to reset at the start of a run.
  void start() {}
  /// The twist command (v [m/s], omega [rad/s]) of Kanayama's law (docs/model.md section 14).
  TwistTpl<Scalar> twist(const OuterLoopInputTpl<Scalar> &in) const {
    return kanayama(in.at, in.error, *this);
  }
};

} // namespace tracking
} // namespace ricimaf
