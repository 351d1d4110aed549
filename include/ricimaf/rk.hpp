/// \file rk.hpp
/// \brief An adaptive embedded Runge-Kutta integrator, Dormand-Prince 5(4) with FSAL, on
///        fixed-size Eigen states: no heap, no exceptions, usable in firmware.
///
/// The tableau is the standard one (Dormand & Prince, 1980; Hairer, Norsett & Wanner, Solving
/// ODEs I, table 5.2). The step is accepted when the weighted RMS norm of the embedded error,
/// err_i / (atol + rtol max(|x_i|, |x_new_i|)), is at most 1; the next step size follows
/// h_new = h min(5, max(0.2, 0.9 err^(-1/5))). integrate() never steps past its end time, so a
/// caller that stops at breakpoints and output times gets rows that are steps, not interpolations.
#pragma once

#include <cmath>
#include <limits>

#include <Eigen/Core>

namespace ricimaf {

/// Why an integration stopped.
enum class RkStatus {
  Ok,           ///< reached the end time
  StepTooSmall, ///< the step size fell below the resolution of t
  MaxSteps,     ///< the step cap of RkOptions was reached
  NonFinite,    ///< the right-hand side returned inf or NaN
};

/// Text for an RkStatus, for messages.
constexpr const char *rk_status_text(RkStatus s) {
  return s == RkStatus::Ok             ? "ok"
         : s == RkStatus::StepTooSmall ? "step size too small (stiff or singular right-hand side)"
         : s == RkStatus::MaxSteps     ? "step cap reached"
                                       : "right-hand side not finite";
}

/// Tolerances and limits of DormandPrince.
template <typename Scalar>
struct RkOptionsTpl {
  Scalar rtol = Scalar(1e-8);  ///< relative tolerance [-]
  Scalar atol = Scalar(1e-10); ///< absolute tolerance [units of the state]
  long max_steps = 0;          ///< cap on accepted + rejected steps over the integrator's life; 0: none
  /// Simulators built on DormandPrince (motion.hpp): false, every output time is a step end;
  /// true, the steps run freely (still stopping at breakpoints) and outputs come from the
  /// 4th-order dense output of the step that covers them (fewer steps at the same tolerance).
  bool dense_output = false;
  /// Simulators built on DormandPrince (motion.hpp): at an event of the input (a profile
  /// breakpoint, a controller sample), false restarts from scratch (reset(): a new starting step
  /// is estimated, at the cost of one more right-hand-side evaluation and the estimate's own work);
  /// true keeps the step size and drops only the stored derivative (discard_derivative(): the
  /// right-hand side may jump there). For a discrete-time controller, whose samples come every
  /// period and change the right-hand side by a bounded jump, the step size before a sample is a
  /// good one after it: 7 right-hand sides a period instead of 8 and no starting-step estimate
  /// (docs/tracking.md, "The integrators in the closed loop").
  bool keep_step_at_events = false;
};

/// Work counters (cumulative).
struct RkStats {
  long steps = 0;     ///< accepted steps
  long rejected = 0;  ///< rejected steps
  long rhs_evals = 0; ///< right-hand side evaluations
};

/// Dormand-Prince 5(4) for x' = f(t, x), x of fixed size N. f is any callable
/// `void f(Scalar t, const State &x, State &dxdt)`.
template <typename Scalar, int N>
class DormandPrince {
  /// The integrated state.
public:
  using State = Eigen::Matrix<Scalar, N, 1>;

  /// An integrator with the tolerances and step limits of `opt`.
  explicit DormandPrince(const RkOptionsTpl<Scalar> &opt = {}) : opt_(opt) {}

  /// Called after every accepted step with its start and end times and the state at its end;
  /// dense_output() covers the step during the call. A step that a caller then redoes shorter
  /// (motion.hpp's switching functions) is reported again from its start. A plain function and a
  /// context, no heap (firmware).
  using StepObserver = void (*)(void *context, Scalar t_start, Scalar t_end, const State &x_end);

  /// Reports every accepted step from now on to `observer` (nullptr: none, the default).
  void observe_steps(StepObserver observer, void *context) {
    observer_ = observer;
    observer_context_ = context;
  }

  /// Forget the step-size history and the stored derivative (call at a kink of f in time, e.g.
  /// a profile breakpoint, or after the state was changed from outside).
  void reset() {
    have_k1_ = false;
    h_ = Scalar(0);
  }

  /// Accepted and rejected steps and right-hand side evaluations so far.
  const RkStats &stats() const { return stats_; }
  /// The options it was built with.
  const RkOptionsTpl<Scalar> &options() const { return opt_; }

  /// Integrates from (t, x) to t_end, updating both. Returns Ok or why it stopped (t, x then hold
  /// the last accepted step).
  template <typename F>
  RkStatus integrate(F &&f, Scalar &t, State &x, Scalar t_end) {
    return integrate(f, t, x, t_end, t_end);
  }

  /// Steps from (t, x) until t >= t_goal, never past t_limit >= t_goal (where it lands exactly).
  /// With t_limit > t_goal the last step may end beyond t_goal: dense_output() then gives the
  /// state at t_goal.
  template <typename F>
  RkStatus integrate(F &&f, Scalar &t, State &x, Scalar t_goal, Scalar t_limit) {
    if (!(t_goal > t)) return RkStatus::Ok;
    RkStatus s = prepare(f, t, x, t_limit);
    while (s == RkStatus::Ok && t < t_goal)
      s = one_step(f, t, x, t_limit);
    return s;
  }

  /// One accepted step from (t, x) (rejected attempts included), never past t_limit, where it
  /// lands exactly. For callers that inspect every step (switching functions, motion.hpp).
  template <typename F>
  RkStatus step(F &&f, Scalar &t, State &x, Scalar t_limit) {
    if (!(t_limit > t)) return RkStatus::Ok;
    const RkStatus s = prepare(f, t, x, t_limit);
    return s == RkStatus::Ok ? one_step(f, t, x, t_limit) : s;
  }

  /// Forget the stored derivative f(t, x) but keep the step size (after the caller moved the
  /// state back to an earlier point, e.g. the start of a step it wants to redo shorter).
  void discard_derivative() { have_k1_ = false; }

  /// The state at s inside the last accepted step [t_prev, t_prev + h] by the 4th-order continuous
  /// extension of Dormand-Prince (exact at both ends).
  State dense_output(Scalar s) const {
    const Scalar th = h_last_ > Scalar(0) ? (s - t_prev_) / h_last_ : Scalar(1), th1 = Scalar(1) - th;
    return r1_ + th * (r2_ + th1 * (r3_ + th * (r4_ + th1 * r5_)));
  }
  /// Start of the last accepted step (dense_output() is valid on [last_step_start(), t]).
  Scalar last_step_start() const { return t_prev_; }

private:
  /// Evaluates the stored derivative and the first step size when they are missing.
  template <typename F>
  RkStatus prepare(F &&f, Scalar t, const State &x, Scalar t_limit) {
    if (!have_k1_) {
      f(t, x, k1_);
      ++stats_.rhs_evals;
      if (!k1_.allFinite()) return RkStatus::NonFinite;
      have_k1_ = true;
    }
    if (h_ <= Scalar(0)) h_ = initial_step(f, t, x, t_limit);
    return RkStatus::Ok;
  }

  /// One accepted step (see step()); prepare() has run.
  template <typename F>
  RkStatus one_step(F &&f, Scalar &t, State &x, Scalar t_limit) {
    using std::abs;
    using std::max;
    using std::min;
    using std::pow;
    using std::sqrt;
    const Scalar t_end = t_limit;
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    State k2, k3, k4, k5, k6, k7, xs, xn, err;
    for (;;) {
      if (opt_.max_steps > 0 && stats_.steps + stats_.rejected >= opt_.max_steps) return RkStatus::MaxSteps;
      const Scalar remaining = t_end - t;
      if (remaining <= Scalar(16) * eps * max(abs(t), Scalar(1))) {
        // An interval at the resolution of t (e.g. an output time that rounds to just past a
        // breakpoint): one Euler step is exact to rounding there.
        t_prev_ = t;
        h_last_ = remaining;
        r1_ = x;
        x += remaining * k1_;
        r2_ = x - r1_;
        r4_.setZero();
        r5_.setZero();
        r3_.setZero();
        t = t_end;
        if (observer_) observer_(observer_context_, t_prev_, t, x);
        return RkStatus::Ok;
      }
      Scalar h = h_;
      bool last = false;
      if (t + h >= t_end || t_end - (t + h) < Scalar(1e-3) * h) { // land exactly on t_end
        h = t_end - t;
        last = true;
      }
      if (h < Scalar(16) * eps * max(abs(t), Scalar(1))) return RkStatus::StepTooSmall; // step size collapsed
      xs = x + h * (Scalar(a21) * k1_);
      f(t + Scalar(c2) * h, xs, k2);
      xs = x + h * (Scalar(a31) * k1_ + Scalar(a32) * k2);
      f(t + Scalar(c3) * h, xs, k3);
      xs = x + h * (Scalar(a41) * k1_ + Scalar(a42) * k2 + Scalar(a43) * k3);
      f(t + Scalar(c4) * h, xs, k4);
      xs = x + h * (Scalar(a51) * k1_ + Scalar(a52) * k2 + Scalar(a53) * k3 + Scalar(a54) * k4);
      f(t + Scalar(c5) * h, xs, k5);
      xs = x + h * (Scalar(a61) * k1_ + Scalar(a62) * k2 + Scalar(a63) * k3 + Scalar(a64) * k4 +
                    Scalar(a65) * k5);
      f(t + h, xs, k6);
      xn = x + h * (Scalar(b1) * k1_ + Scalar(b3) * k3 + Scalar(b4) * k4 + Scalar(b5) * k5 + Scalar(b6) * k6);
      f(t + h, xn, k7);
      stats_.rhs_evals += 6;
      err = h * (Scalar(e1) * k1_ + Scalar(e3) * k3 + Scalar(e4) * k4 + Scalar(e5) * k5 + Scalar(e6) * k6 +
                 Scalar(e7) * k7);
      Scalar sum = Scalar(0);
      for (int i = 0; i < x.size(); ++i) {
        const Scalar sc = opt_.atol + opt_.rtol * max(abs(x[i]), abs(xn[i]));
        const Scalar e = err[i] / sc;
        sum += e * e;
      }
      const Scalar en = sqrt(sum / Scalar(x.size()));
      if (!(en == en) || !xn.allFinite() || !k7.allFinite()) { // NaN or inf: shrink hard
        ++stats_.rejected;
        h_ = h * Scalar(0.1);
        continue;
      }
      // 0.9 en^(-1/5) >= 5 for en <= 0.18^5 = 1.8896e-4, where the growth is capped at 5 anyway:
      // no pow (20 ns) for the steps that an event or an output time cut far below their size
      // (a controller sample every period: one such step a period; pow was 3 % of the 20 s
      // lemniscate's rk run in perf, a few per cent that the identical results make free)
      const Scalar fac = en > Scalar(1.8e-4) ? Scalar(0.9) * pow(en, Scalar(-0.2)) : Scalar(5);
      if (en <= Scalar(1)) {
        ++stats_.steps;
        // dense output coefficients (Hairer, Norsett & Wanner, Solving ODEs I, section II.6)
        t_prev_ = t;
        h_last_ = h;
        r1_ = x;
        r2_ = xn - x;
        r3_ = h * k1_ - r2_;
        r4_ = r2_ - h * k7 - r3_;
        r5_ = h * (Scalar(d1) * k1_ + Scalar(d3) * k3 + Scalar(d4) * k4 + Scalar(d5) * k5 + Scalar(d6) * k6 +
                   Scalar(d7) * k7);
        t = last ? t_end : t + h;
        x = xn;
        k1_ = k7; // FSAL
        // keep h_ from growing off a forced short last step
        const Scalar grown = h * min(Scalar(5), max(Scalar(0.2), fac));
        h_ = last ? max(h_, grown) : grown;
        if (observer_) observer_(observer_context_, t_prev_, t, x);
        return RkStatus::Ok;
      } else {
        ++stats_.rejected;
        h_ = h * min(Scalar(1), max(Scalar(0.2), fac));
      }
    }
  }

  template <typename F>
  Scalar initial_step(F &&f, Scalar t, const State &x, Scalar t_end) {
    // Hairer, Norsett & Wanner, Solving ODEs I, section II.4: h from |x| / |f| and a probe step.
    using std::abs;
    using std::max;
    using std::min;
    using std::pow;
    using std::sqrt;
    Scalar d0 = 0, d1 = 0;
    for (int i = 0; i < x.size(); ++i) {
      const Scalar sc = opt_.atol + opt_.rtol * abs(x[i]);
      d0 += (x[i] / sc) * (x[i] / sc);
      d1 += (k1_[i] / sc) * (k1_[i] / sc);
    }
    d0 = sqrt(d0 / Scalar(x.size()));
    d1 = sqrt(d1 / Scalar(x.size()));
    Scalar h0 = (d0 < Scalar(1e-5) || d1 < Scalar(1e-5)) ? Scalar(1e-6) : Scalar(0.01) * d0 / d1;
    h0 = min(h0, t_end - t);
    State x1 = x + h0 * k1_, f1;
    f(t + h0, x1, f1);
    ++stats_.rhs_evals;
    Scalar d2 = 0;
    for (int i = 0; i < x.size(); ++i) {
      const Scalar sc = opt_.atol + opt_.rtol * abs(x[i]);
      d2 += ((f1[i] - k1_[i]) / sc) * ((f1[i] - k1_[i]) / sc);
    }
    d2 = sqrt(d2 / Scalar(x.size())) / h0;
    const Scalar dm = max(d1, d2);
    const Scalar h1 =
        dm <= Scalar(1e-15) ? max(Scalar(1e-6), h0 * Scalar(1e-3)) : pow(Scalar(0.01) / dm, Scalar(0.2));
    return min(Scalar(100) * h0, h1);
  }

  // Dormand-Prince 5(4) coefficients.
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                          a65 = -5103.0 / 18656;
  static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                          b6 = 11.0 / 84;
  // e = b - b_hat (the 4th-order embedded weights)
  // dense output (Hairer's DOPRI5 contd5)
  static constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                          d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                          d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                          e6 = 22.0 / 525, e7 = -1.0 / 40;

  RkOptionsTpl<Scalar> opt_;
  RkStats stats_;
  State k1_ = State::Zero();
  bool have_k1_ = false;
  Scalar h_ = Scalar(0);
  Scalar t_prev_ = Scalar(0), h_last_ = Scalar(0);
  State r1_ = State::Zero(), r2_ = State::Zero(), r3_ = State::Zero(), r4_ = State::Zero(),
        r5_ = State::Zero();
  StepObserver observer_ = nullptr;
  void *observer_context_ = nullptr;
};

} // namespace ricimaf
