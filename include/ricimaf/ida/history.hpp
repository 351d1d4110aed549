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

#include "ricimaf/dae.hpp"
#include "ricimaf/ida/sundials.hpp"
#include "ricimaf/rk.hpp"

namespace ricimaf {
namespace ida {
namespace detail {

/// Rebuilds IDA's history at its current point t_n (IDA stopped at an event, where the input
/// has just sampled; the state at t_n is IDA's phi_0). The nodes are t_n - psi[j-1], j = 1..K,
/// K = k + 1 for the order k of the next step (phi_{k+1} enters the order-raising test), at most
/// the maximum order and the nodes IDA still knows (k_used + 1). The reduced ODE (MODEL.md
/// section 7) is integrated from t_n back to the farthest node by Dormand-Prince at 1/1000 of
/// IDA's tolerances, the nodes taken from the continuous extension of the step covering each
/// (3 steps over 5 nodes on average, on the lemniscate at the default tolerances), each completed
/// to consistent (q, v, lambda) by dae_consistent_initial; phi_0..phi_K are then overwritten.
/// \param rtol, atol IDA's tolerances.
/// \param[out] at_n the consistent values at t_n under the new law (what IDA holds there now).
/// \return false, with IDA's memory unchanged, when it cannot be done: no step since the last
///         (re)initialisation, no internal header, a backward integration that fails or needs
///         more than 1000 steps, a value that is not finite.
template <typename Input>
bool rebuild_bdf_history(void *ida_memory, const Model &model, const Input &input, double rtol, double atol,
                         DaeInitialTpl<double> &at_n) {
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
  const Eigen::Map<const DaeVector<double>> yn(N_VGetArrayPointer(ida->ida_phi[0]));
  Eigen::Matrix<double, 9, 1> x;
  x << yn.segment<NQ>(IQ), yn[IV + coord::THETA_R], yn[IV + coord::THETA_L];
  at_n =
      dae_consistent_initial(model, tn, Vector7<double>(x.head<NQ>()), Vector2<double>(x.tail<2>()), input);
  if (!at_n.y.allFinite() || !at_n.ydot.allFinite()) return false;
  DaeVector<double> d[kNodes];
  d[0] = at_n.y;
  RkOptionsTpl<double> ro;
  ro.rtol = 1e-3 * rtol;
  ro.atol = 1e-3 * atol;
  ro.max_steps = 1000; // a few steps on any ordinary run; stiff here: the caller restarts instead
  DormandPrince<double, 9> rk(ro);
  // s = t_n - t: dx/ds = -f(t_n - s, x)
  const auto backwards = [&model, &input, tn](double s, const Eigen::Matrix<double, 9, 1> &xs,
                                              Eigen::Matrix<double, 9, 1> &dx) {
    dx = -reduced_ode_rate(model, tn - s, xs, input);
  };
  // free steps to the farthest node, the nodes from the continuous extension of the step that
  // covers them (21 right-hand sides a sample against about 32 stepping to each node; the 20 s
  // lemniscate's IDA run 167 against 208 ms, one run each beside a soak)
  double s = 0.0;
  for (int j = 1; j <= K;) {
    if (rk.step(backwards, s, x, -off[K]) != RkStatus::Ok || !x.allFinite()) return false;
    for (; j <= K && -off[j] <= s; ++j) {
      const Eigen::Matrix<double, 9, 1> xj = j == K ? x : rk.dense_output(-off[j]);
      d[j] = dae_consistent_initial(model, tn + off[j], Vector7<double>(xj.head<NQ>()),
                                    Vector2<double>(xj.tail<2>()), input)
                 .y;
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
    Eigen::Map<DaeVector<double>>(N_VGetArrayPointer(ida->ida_phi[j])) = scale * d[j];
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
