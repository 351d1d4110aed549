/// \file history.hpp
/// \brief IDA's BDF step history rebuilt at an event of the input for the law the event set
///        (ida::Options::rebuild_history_at_events): the modified divided differences of the
///        solution under the new law continued backwards over IDA's own past nodes.
///
/// IDA (BDF in fixed-leading-coefficient form) keeps its history as phi_j = psi_0 ... psi_{j-1}
/// y[t_n, ..., t_{n-j}] with psi_{j} = t_n - t_{n-1-j} (Brenan, Campbell & Petzold, Numerical
/// Solution of Initial-Value Problems in DAEs, section 5.2; IDAMemRec::ida_phi and ida_psi as
/// IDASetCoeffs and IDACompleteStep leave them, ida.c). Where the torque jumps at a zero-order
/// hold's sample, that history describes the old torque, and IDA would have to restart at order 1.
/// Replacing it by the same differences of the solution under the new torque, continued backwards
/// from the sample (which exists: the input's law extends backwards, input_extends_backwards),
/// gives IDA the history of a smooth solution, on which it steps on at its order and step size.
/// Needs IDA's internal header (RICIMAF_IDA_PROJECTION, sundials.hpp); without it nothing is
/// rebuilt. Measurements and tests: docs/tracking.md, "The integrators in the closed loop".
#pragma once

#include <algorithm>

#include "ricimaf/component.hpp"
#include "ricimaf/dae.hpp"
#include "ricimaf/ida/sundials.hpp"
#include "ricimaf/rk.hpp"

namespace ricimaf {
namespace ida {
namespace detail {

/// Consistent values (y, ydot) of the DAE augmented with an input's NZ states, y = (q, v, lambda,
/// z) (19 + NZ).
template <int NZ>
struct ConsistentValues {
  Eigen::Matrix<double, NY + NZ, 1> y, ydot;
};

/// Consistent values at time t [s] from the reduced state x = (q, eta, z) (9 + NZ) under the
/// input: the robot's part by dae_consistent_initial() (docs/model.md section 8) with the torques
/// tau(t, q, S(q) eta, z), then z and dz/dt = f_z. For NZ = 0, dae_consistent_initial() itself.
template <typename Input, typename Derived>
ConsistentValues<input_states<Input>::value>
consistent_values(const Model &model, double t, const Eigen::MatrixBase<Derived> &x, const Input &input) {
  constexpr int NZ = input_states<Input>::value;
  const Vector7<double> q = x.template head<NQ>();
  const Vector2<double> eta(x[NQ], x[NQ + 1]);
  ConsistentValues<NZ> out;
  if constexpr (NZ == 0) {
    const DaeInitialTpl<double> init = dae_consistent_initial(model, t, q, eta, input);
    out.y = init.y;
    out.ydot = init.ydot;
  } else {
    const ComponentStateTpl<double, NZ> z = x.template tail<NZ>();
    const Vector7<double> v = coordinate_rates(model, q, eta);
    const DaeInitialTpl<double> init =
        dae_consistent_initial(model, q, eta, component::torque(input, t, q, v, z));
    out.y << init.y, z;
    out.ydot << init.ydot, component::state_rate(input, t, q, v, z);
  }
  return out;
}

/// Rebuilds IDA's history at its current point t_n (IDA stopped at an event, where the input
/// has just sampled; the state at t_n is IDA's phi_0). The nodes are t_n - psi[j-1], j = 1..K,
/// K = k + 1 for the order k of the next step (phi_{k+1} enters the order-raising test), at most
/// the maximum order and the nodes IDA still knows (k_used + 1). The reduced ODE (docs/model.md
/// section 7) is integrated from t_n back to the farthest node by Dormand-Prince at 1/1000 of
/// IDA's tolerances, the nodes taken from the continuous extension of the step covering each
/// (3 steps over 5 nodes on average, on the lemniscate at the default tolerances), each completed
/// to consistent (q, v, lambda) by dae_consistent_initial; phi_0..phi_K are then overwritten.
/// An input with states of its own (component.hpp) has them integrated backwards with the robot
/// (augmented_ode_rate()) and completed likewise (consistent_values()).
/// \param rtol, atol IDA's tolerances.
/// \param[out] at_n the consistent values at t_n under the new law (what IDA holds there now).
/// \return false, with IDA's memory unchanged, when it cannot be done: no step since the last
///         (re)initialisation, no internal header, a backward integration that fails or needs
///         more than 1000 steps, a value that is not finite.
template <typename Input>
bool rebuild_bdf_history(void *ida_memory, const Model &model, const Input &input, double rtol, double atol,
                         ConsistentValues<input_states<Input>::value> &at_n) {
  constexpr int NZ = input_states<Input>::value;
  using Y = Eigen::Matrix<double, NY + NZ, 1>;
  using X = Eigen::Matrix<double, 9 + NZ, 1>;
#if RICIMAF_IDA_PROJECTION
  IDAMem ida = static_cast<IDAMem>(ida_memory);
  if (ida->ida_nst < 1 || ida->ida_kused < 1) return false;
  const int K = std::min(ida->ida_kk + 1, std::min(ida->ida_maxord, ida->ida_kused + 1));
  constexpr int kNodes = MXORDP1; // phi[0..K]
  if (K + 1 > kNodes) return false;
  const double tn = ida->ida_tn;
  double off[kNodes]; // t_{n-j} - t_n [s]
  off[0] = 0.0;
  for (int j = 1; j <= K; ++j)
    off[j] = -ida->ida_psi[j - 1];
  const Eigen::Map<const Y> yn(N_VGetArrayPointer(ida->ida_phi[0]));
  X x;
  x.template head<NQ>() = yn.template segment<NQ>(IQ);
  x[NQ] = yn[IV + coord::THETA_R];
  x[NQ + 1] = yn[IV + coord::THETA_L];
  if constexpr (NZ > 0) x.template tail<NZ>() = yn.template tail<NZ>();
  at_n = consistent_values(model, tn, x, input);
  if (!at_n.y.allFinite() || !at_n.ydot.allFinite()) return false;
  Y d[kNodes];
  d[0] = at_n.y;
  RkOptionsTpl<double> ro;
  ro.rtol = 1e-3 * rtol;
  ro.atol = 1e-3 * atol;
  ro.max_steps = 1000; // a few steps on any ordinary run; stiff here: the caller restarts instead
  DormandPrince<double, 9 + NZ> rk(ro);
  // s = t_n - t: dx/ds = -f(t_n - s, x)
  const auto backwards = [&model, &input, tn](double s, const X &xs, X &dx) {
    dx = -augmented_ode_rate(model, tn - s, xs, input);
  };
  // free steps to the farthest node, the nodes from the continuous extension of the step that
  // covers them (21 right-hand sides a sample against about 32 stepping to each node; the 20 s
  // lemniscate's IDA run 167 against 208 ms, one run each beside a soak)
  double s = 0.0;
  for (int j = 1; j <= K;) {
    if (rk.step(backwards, s, x, -off[K]) != RkStatus::Ok || !x.allFinite()) return false;
    for (; j <= K && -off[j] <= s; ++j) {
      const X xj = j == K ? x : rk.dense_output(-off[j]);
      d[j] = consistent_values(model, tn + off[j], xj, input).y;
      if (!d[j].allFinite()) return false;
    }
  }
  // Newton's divided differences over the nodes, then phi_j = psi_0 ... psi_{j-1} d_j
  for (int m = 1; m <= K; ++m)
    for (int i = K; i >= m; --i)
      d[i] = (d[i] - d[i - 1]) / (off[i] - off[i - m]);
  double scale = 1.0;
  for (int j = 0; j <= K; ++j) {
    if (j > 0) scale *= ida->ida_psi[j - 1];
    Eigen::Map<Y>(N_VGetArrayPointer(ida->ida_phi[j])) = scale * d[j];
  }
  return true;
#else
  (void)ida_memory, (void)model, (void)input, (void)rtol, (void)atol, (void)at_n;
  return false;
#endif
}

} // namespace detail
} // namespace ida
} // namespace ricimaf
