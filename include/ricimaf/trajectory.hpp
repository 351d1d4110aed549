/// \file trajectory.hpp
/// \brief One output row of a trajectory (the docs/files.md CSV columns) from a state, the
///        torques and the multipliers, shared by the torque-driven and the motion-driven paths.
#pragma once

#include "ricimaf/component.hpp"
#include "ricimaf/loads.hpp"

namespace ricimaf {

/// Everything a trajectory row reports (docs/files.md "Trajectory CSV" and "Load columns").
template <typename Scalar>
struct TrajectoryRowTpl {
  Scalar t = Scalar(0);                             ///< [s]
  Vector7<Scalar> q = Vector7<Scalar>::Zero();      ///< coordinates [m, rad]
  Vector7<Scalar> qdot = Vector7<Scalar>::Zero();   ///< their rates [m/s, rad/s]
  Vector7<Scalar> qddot = Vector7<Scalar>::Zero();  ///< their accelerations [m/s^2, rad/s^2]
  Scalar u = Scalar(0);                             ///< forward speed [m/s] (column `v`)
  Scalar omega = Scalar(0);                         ///< yaw rate [rad/s]
  Vector2<Scalar> tau = Vector2<Scalar>::Zero();    ///< wheel torques [N m]
  Vector5<Scalar> lambda = Vector5<Scalar>::Zero(); ///< floor forces [N]
  Scalar kinetic_energy = Scalar(0);                ///< T [J]
  Scalar constraint_residual = Scalar(0);           ///< |A(q) qdot| [m/s]
  ContactLoadsTpl<Scalar> loads;                    ///< normal loads [N] and grips [-]
  /// The input's own continuous states at t (component.hpp; empty for an input without states),
  /// in the component's units. Fixed capacity kMaxComponentStates: no heap.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxComponentStates, 1> z;
};
using TrajectoryRow = TrajectoryRowTpl<double>; ///< TrajectoryRowTpl in double

/// Fills a row from qdot and its body quasi-velocity nu = R(psi) qdot, with the sine and cosine of
/// sigma already at hand (the fast path of make_row(), for callers that have both).
template <typename Scalar, typename D1, typename D2, typename D3, typename D4>
TrajectoryRowTpl<Scalar> make_row_body(const ModelTpl<Scalar> &model, Scalar t,
                                       const Eigen::MatrixBase<D1> &q, const Eigen::MatrixBase<D2> &qdot,
                                       const Eigen::MatrixBase<D3> &nu, const Eigen::MatrixBase<D4> &qddot,
                                       const SinCos<Scalar> &sc, const Vector2<Scalar> &tau,
                                       const Vector5<Scalar> &lambda) {
  TrajectoryRowTpl<Scalar> row;
  row.t = t;
  row.q = q;
  row.qdot = qdot;
  row.qddot = qddot;
  row.u = nu[body::U];
  row.omega = nu[body::OMEGA];
  row.tau = tau;
  row.lambda = lambda;
  row.kinetic_energy = Scalar(0.5) * nu.dot(body_mass_times(model, sc, nu));
  row.constraint_residual = body_constraint_times(model, sc, nu).norm();
  row.loads = contact_loads(model, sc, lambda);
  return row;
}

/// Fills a row from (t, q, qdot, qddot, tau, lambda): the twist, T, |A qdot| and the loads.
template <typename Scalar, typename D1, typename D2, typename D3>
TrajectoryRowTpl<Scalar> make_row(const ModelTpl<Scalar> &model, Scalar t, const Eigen::MatrixBase<D1> &q,
                                  const Eigen::MatrixBase<D2> &qdot, const Eigen::MatrixBase<D3> &qddot,
                                  const Vector2<Scalar> &tau, const Vector5<Scalar> &lambda) {
  return make_row_body(model, t, q, qdot, to_body(Scalar(q[coord::PSI]), qdot), qddot,
                       SinCos<Scalar>{Scalar(q[coord::SIGMA])}, tau, lambda);
}

} // namespace ricimaf
