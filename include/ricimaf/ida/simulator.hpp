/// \file simulator.hpp
/// \brief Torque-driven simulation of the RICIMAF robot with SUNDIALS IDA (target `ricimaf::ida`).
///
/// Integrates the index-reduced DAE of MODEL.md section 8 (dae.hpp): unknowns y = (q, v, lambda),
/// 7 + 7 + 5 = 19, with BDF (IDA), the dense linear solver and the analytic iteration matrix
/// dae_jacobian(). q and v are differential, lambda algebraic and kept out of IDA's error test
/// (IDASetId + IDASetSuppressAlg). The torque profile is piecewise linear: the integrator stops
/// at every breakpoint (IDASetStopTime) and restarts there (IDAReInit) from consistent values, so
/// no BDF step spans a kink. Measurements behind these choices: docs/ida.md.
///
/// Not part of the core umbrella header ricimaf/ricimaf.hpp: include it explicitly and link
/// `ricimaf::ida` (SUNDIALS 6.x: IDA, serial N_Vector, dense matrix and linear solver).
#pragma once

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "ricimaf/dae.hpp"
#include "ricimaf/profile.hpp"

namespace ricimaf {
namespace ida {

static_assert(std::is_same<sunrealtype, double>::value,
              "ricimaf::ida needs SUNDIALS built with double precision");

/// Integrator settings.
struct Options {
  double rtol = 1e-8;  ///< relative tolerance [-] (INTERFACE.md default of ricimaf-sim)
  double atol = 1e-10; ///< absolute tolerance [m, rad, m/s, rad/s] on q and v
  double alpha = 0.0;  ///< Baumgarte damping of the velocity constraint [1/s], >= 0 (MODEL.md section 8)
  long max_steps = 0;  ///< cap on the total number of steps over the run; 0: no cap
  /// true: IDASetStopTime at every output time, so each output is a step end, not IDA's
  /// interpolation. false (default): free steps, outputs interpolated; about half the steps, and
  /// at equal work more accurate (docs/ida.md). Torque breakpoints are stops either way.
  bool stop_at_outputs = false;
};

/// Solver counters, cumulative over the run (summed across the restarts at breakpoints).
struct Stats {
  long steps = 0;                   ///< BDF steps taken
  long residual_evals = 0;          ///< residual calls (including those of a difference-quotient Jacobian)
  long jacobian_evals = 0;          ///< iteration-matrix evaluations
  long error_test_failures = 0;     ///< rejected steps (local error test)
  long nonlinear_conv_failures = 0; ///< Newton convergence failures
};

namespace detail {

/// Switches used only by the measurements of docs/ida.md (tests/ida_measure.cpp); the public
/// Simulator always runs with the defaults.
struct Tuning {
  bool suppress_lambda = true;     ///< keep lambda out of the error test
  bool analytic_jacobian = true;   ///< dae_jacobian(); false: IDA's internal difference quotients
  bool fixed_linear_solver = true; ///< FixedDenseSolver below; false: SUNLinSol_Dense
  bool fast_vector_ops = true;     ///< FastVectorOps below; false: the serial N_Vector's own
};

/// Fixed-size (19) versions of the N_Vector operations IDA spends its time in, installed into the
/// serial template vector before IDAInit (IDA's internal vectors are clones and share the ops).
/// Same arithmetic as the serial N_Vector's; measured in docs/ida.md (callgrind: N_VLinearSum_Serial
/// alone was a fifth of a run's instructions).
struct FastVectorOps {
  using V = Eigen::Map<DaeVector<double>>;
  using CV = Eigen::Map<const DaeVector<double>>;
  static V map(N_Vector v) { return V(N_VGetArrayPointer_Serial(v)); }
  static CV cmap(N_Vector v) { return CV(N_VGetArrayPointer_Serial(v)); }

  static void install(N_Vector v) {
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = [](sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
      map(z) = a * cmap(x) + b * cmap(y);
    };
    o->nvconst = [](sunrealtype c, N_Vector z) { map(z).setConstant(c); };
    o->nvscale = [](sunrealtype c, N_Vector x, N_Vector z) { map(z) = c * cmap(x); };
    o->nvaddconst = [](N_Vector x, sunrealtype b, N_Vector z) { map(z) = cmap(x).array() + b; };
    o->nvprod = [](N_Vector x, N_Vector y, N_Vector z) { map(z) = cmap(x).cwiseProduct(cmap(y)); };
    o->nvwsqrsumlocal = [](N_Vector x, N_Vector w) -> sunrealtype {
      return cmap(x).cwiseProduct(cmap(w)).squaredNorm();
    };
    o->nvwrmsnorm = [](N_Vector x, N_Vector w) -> sunrealtype {
      return std::sqrt(cmap(x).cwiseProduct(cmap(w)).squaredNorm() / NY);
    };
    // mask: the components with id > 0 (the differential unknowns)
    o->nvwsqrsummasklocal = [](N_Vector x, N_Vector w, N_Vector id) -> sunrealtype {
      return (cmap(id).array() > 0.0).select(cmap(x).cwiseProduct(cmap(w)).array().square(), 0.0).sum();
    };
    o->nvwrmsnormmask = [](N_Vector x, N_Vector w, N_Vector id) -> sunrealtype {
      const double s =
          (cmap(id).array() > 0.0).select(cmap(x).cwiseProduct(cmap(w)).array().square(), 0.0).sum();
      return std::sqrt(s / NY);
    };
    o->nvlinearcombination = [](int n, sunrealtype *c, N_Vector *X, N_Vector z) -> int {
      DaeVector<double> acc = c[0] * cmap(X[0]);
      for (int i = 1; i < n; ++i)
        acc += c[i] * cmap(X[i]);
      map(z) = acc;
      return 0;
    };
    o->nvscaleaddmulti = [](int n, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z) -> int {
      const DaeVector<double> xv = cmap(x);
      for (int i = 0; i < n; ++i)
        map(Z[i]) = a[i] * xv + cmap(Y[i]);
      return 0;
    };
  }
};

/// A SUNDIALS direct linear solver on the dense 19x19 iteration matrix: LU with partial (row)
/// pivoting, as SUNLinSol_Dense does, written for the fixed size so the compiler unrolls and
/// vectorises it. SUNLinSol_Dense's back-substitution alone was a quarter of an IDA run here
/// (docs/ida.md).
struct FixedDenseSolver {
  double lu[NY][NY]; // row-major copy: lu[i][j], L below the diagonal (unit), U on and above
  int perm[NY];

  static SUNLinearSolver create(SUNContext ctx) {
    SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
    if (!ls) return nullptr;
    ls->content = new FixedDenseSolver();
    ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
    ls->ops->setup = [](SUNLinearSolver self, SUNMatrix A) -> int {
      return static_cast<FixedDenseSolver *>(self->content)->factor(SUNDenseMatrix_Data(A));
    };
    ls->ops->solve = [](SUNLinearSolver self, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) -> int {
      static_cast<const FixedDenseSolver *>(self->content)
          ->solve(N_VGetArrayPointer(b), N_VGetArrayPointer(x));
      return SUNLS_SUCCESS;
    };
    ls->ops->free = [](SUNLinearSolver self) -> int {
      if (!self) return SUNLS_SUCCESS;
      delete static_cast<FixedDenseSolver *>(self->content);
      self->content = nullptr;
      SUNLinSolFreeEmpty(self);
      return SUNLS_SUCCESS;
    };
    return ls;
  }

  /// Factors the column-major matrix `a` (SUNDenseMatrix_Data). A zero pivot (a singular
  /// iteration matrix) is a recoverable failure: IDA then cuts the step.
  int factor(const double *a) {
    for (int j = 0; j < NY; ++j)
      for (int i = 0; i < NY; ++i)
        lu[i][j] = a[j * NY + i];
    for (int k = 0; k < NY; ++k) {
      int p = k;
      double best = std::fabs(lu[k][k]);
      for (int i = k + 1; i < NY; ++i)
        if (std::fabs(lu[i][k]) > best) {
          best = std::fabs(lu[i][k]);
          p = i;
        }
      perm[k] = p;
      if (best == 0.0) return SUNLS_LUFACT_FAIL;
      if (p != k)
        for (int j = 0; j < NY; ++j)
          std::swap(lu[k][j], lu[p][j]);
      const double inv = 1.0 / lu[k][k];
      for (int i = k + 1; i < NY; ++i) {
        const double f = lu[i][k] * inv;
        lu[i][k] = f;
        for (int j = k + 1; j < NY; ++j)
          lu[i][j] -= f * lu[k][j];
      }
    }
    return SUNLS_SUCCESS;
  }

  /// x = A^{-1} b (x and b may alias).
  void solve(const double *b, double *x) const {
    double y[NY];
    for (int i = 0; i < NY; ++i)
      y[i] = b[i];
    for (int k = 0; k < NY; ++k)
      std::swap(y[k], y[perm[k]]);
    for (int i = 1; i < NY; ++i) {
      double sum = y[i];
      for (int j = 0; j < i; ++j)
        sum -= lu[i][j] * y[j];
      y[i] = sum;
    }
    for (int i = NY - 1; i >= 0; --i) {
      double sum = y[i];
      for (int j = i + 1; j < NY; ++j)
        sum -= lu[i][j] * y[j];
      y[i] = sum / lu[i][i];
    }
    for (int i = 0; i < NY; ++i)
      x[i] = y[i];
  }
};

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver ls) const { SUNLinSolFree(ls); }
};
struct IdaDeleter {
  void operator()(void *mem) const { IDAFree(&mem); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer<SUNContext>::type, ContextDeleter>;
using VectorPtr = std::unique_ptr<std::remove_pointer<N_Vector>::type, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer<SUNMatrix>::type, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<std::remove_pointer<SUNLinearSolver>::type, LinearSolverDeleter>;
using IdaPtr = std::unique_ptr<void, IdaDeleter>;

/// SUNDIALS' name for a return flag (IDAGetReturnFlagName returns a malloc'ed string).
inline std::string flag_name(int flag) {
  char *name = IDAGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}

/// Shortest round-trip text of a time [s].
inline std::string time_text(double t) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", t);
  return buf;
}

/// The integrator behind Simulator: owns every SUNDIALS object, and is itself owned through a
/// unique_ptr so that IDA's user-data pointer to it stays valid when a Simulator is moved.
class Integrator {
public:
  Integrator(const Model &model, const PiecewiseLinear &torque, const Vector7<double> &q0,
             const Vector2<double> &eta0, double t0, const Options &opt, const Tuning &tuning)
      : model_(model), torque_(torque), opt_(opt), tuning_(tuning) {
    if (!(opt.rtol > 0.0) || !std::isfinite(opt.rtol))
      throw std::invalid_argument("ricimaf::ida: rtol must be a finite number > 0, got " +
                                  time_text(opt.rtol));
    if (!(opt.atol > 0.0) || !std::isfinite(opt.atol))
      throw std::invalid_argument("ricimaf::ida: atol must be a finite number > 0, got " +
                                  time_text(opt.atol));
    if (!(opt.alpha >= 0.0) || !std::isfinite(opt.alpha))
      throw std::invalid_argument("ricimaf::ida: alpha must be a finite number >= 0 [1/s], got " +
                                  time_text(opt.alpha));
    if (opt.max_steps < 0)
      throw std::invalid_argument("ricimaf::ida: max_steps must be >= 0 (0: no cap), got " +
                                  std::to_string(opt.max_steps));
    if (!std::isfinite(t0)) throw std::invalid_argument("ricimaf::ida: t0 must be finite");
    if (!q0.allFinite() || !eta0.allFinite())
      throw std::invalid_argument("ricimaf::ida: the initial coordinates and wheel rates must be finite");

    SUNContext raw_ctx = nullptr;
    if (SUNContext_Create(nullptr, &raw_ctx) != 0 || !raw_ctx)
      throw std::runtime_error("ricimaf::ida: SUNContext_Create failed");
    ctx_.reset(raw_ctx);
    y_nv_.reset(N_VNew_Serial(NY, ctx_.get()));
    yp_nv_.reset(N_VNew_Serial(NY, ctx_.get()));
    id_nv_.reset(N_VNew_Serial(NY, ctx_.get()));
    if (!y_nv_ || !yp_nv_ || !id_nv_) throw std::runtime_error("ricimaf::ida: N_VNew_Serial failed");
    if (tuning_.fast_vector_ops)
      for (N_Vector v : {y_nv_.get(), yp_nv_.get(), id_nv_.get()})
        FastVectorOps::install(v);
    matrix_.reset(SUNDenseMatrix(NY, NY, ctx_.get()));
    if (!matrix_) throw std::runtime_error("ricimaf::ida: SUNDenseMatrix failed");
    solver_.reset(tuning_.fixed_linear_solver ? FixedDenseSolver::create(ctx_.get())
                                              : SUNLinSol_Dense(y_nv_.get(), matrix_.get(), ctx_.get()));
    if (!solver_) throw std::runtime_error("ricimaf::ida: SUNLinSol_Dense failed");
    mem_.reset(IDACreate(ctx_.get()));
    if (!mem_) throw std::runtime_error("ricimaf::ida: IDACreate failed");

    time_ = t_int_ = t0;
    load_consistent(q0, eta0);
    void *mem = mem_.get();
    check(IDASetErrHandlerFn(mem, &Integrator::error_handler, this), "IDASetErrHandlerFn");
    check(IDAInit(mem, &Integrator::residual, t0, y_nv_.get(), yp_nv_.get()), "IDAInit");
    check(IDASStolerances(mem, opt.rtol, opt.atol), "IDASStolerances");
    check(IDASetUserData(mem, this), "IDASetUserData");
    check(IDASetLinearSolver(mem, solver_.get(), matrix_.get()), "IDASetLinearSolver");
    if (tuning_.analytic_jacobian) check(IDASetJacFn(mem, &Integrator::jacobian), "IDASetJacFn");
    Eigen::Map<DaeVector<double>> id(N_VGetArrayPointer(id_nv_.get()));
    id.setOnes();
    id.segment<NC>(ILAMBDA).setZero(); // lambda is algebraic
    check(IDASetId(mem, id_nv_.get()), "IDASetId");
    if (tuning_.suppress_lambda) check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
  }

  bool advance_to(double tout) {
    if (failed_) return false;
    if (!std::isfinite(tout) || tout < time_) {
      return fail("advance_to(" + time_text(tout) +
                  "): the target must be finite and >= time() = " + time_text(time_) + " s");
    }
    void *mem = mem_.get();
    const double inf = std::numeric_limits<double>::infinity();
    for (;;) {
      // Within roundoff of the values held: nothing to integrate (IDA refuses a first step
      // shorter than its roundoff bound).
      if (tout - time_ <= roundoff(tout)) {
        if (tout > time_) time_ = tout;
        return true;
      }
      const double tb = torque_.next_breakpoint_after(t_int_ + roundoff(t_int_), inf);
      const bool to_breakpoint = tb < tout - roundoff(tout);
      const double target = to_breakpoint ? tb : tout;
      // A stop time at the next breakpoint always; at the output too when asked to (and never
      // behind IDA's current time, where IDA would reject it).
      const double tstop = (to_breakpoint || opt_.stop_at_outputs) ? target : tb;
      if (tstop < inf)
        check(IDASetStopTime(mem, tstop), "IDASetStopTime");
      else
        check(IDASetStopTime(mem, std::numeric_limits<double>::max()), "IDASetStopTime");
      if (opt_.max_steps > 0) {
        const long left = opt_.max_steps - stats().steps;
        if (left <= 0) {
          return fail("ricimaf::ida: Options::max_steps = " + std::to_string(opt_.max_steps) +
                      " steps used up at t = " + time_text(t_int_) +
                      " s before reaching t = " + time_text(tout) + " s");
        }
        check(IDASetMaxNumSteps(mem, left), "IDASetMaxNumSteps");
      } else {
        // No cap on the run: a per-call limit so large that a long output interval never fails.
        check(IDASetMaxNumSteps(mem, std::numeric_limits<long>::max() / 2), "IDASetMaxNumSteps");
      }
      double tret = t_int_;
      last_message_.clear();
      const int flag = IDASolve(mem, target, &tret, y_nv_.get(), yp_nv_.get(), IDA_NORMAL);
      double tcur = tret;
      IDAGetCurrentTime(mem, &tcur);
      if (flag < 0) {
        t_int_ = tcur;
        time_ = tret;
        copy_out();
        std::string msg = "ricimaf::ida: IDA failed at t = " + time_text(tcur) +
                          " s while integrating to t = " + time_text(target) + " s: " + flag_name(flag);
        if (!last_message_.empty()) msg += " (" + last_message_ + ")";
        if (flag == IDA_TOO_MUCH_WORK && opt_.max_steps > 0)
          msg += "; the cap Options::max_steps = " + std::to_string(opt_.max_steps) + " was reached";
        return fail(msg);
      }
      t_int_ = tcur;
      time_ = tret;
      copy_out();
      if (!to_breakpoint) {
        if (flag == IDA_TSTOP_RETURN) t_int_ = tret;
        time_ = tout;
        return true;
      }
      // At a torque breakpoint: restart from consistent values (v projected onto S(q) eta).
      t_int_ = time_ = tb;
      restart();
    }
  }

  const std::string &error() const { return error_; }
  double time() const { return time_; }
  const DaeVector<double> &y() const { return y_; }
  const DaeVector<double> &ydot() const { return ydot_; }
  Vector2<double> torque() const { return torque_.value(time_); }

  Stats stats() const {
    Stats s = done_;
    add_counters(s);
    return s;
  }

private:
  static double roundoff(double t) {
    return 64.0 * std::numeric_limits<double>::epsilon() * std::fmax(1.0, std::fabs(t));
  }

  void check(int flag, const char *what) {
    if (flag < 0) {
      std::string msg = std::string("ricimaf::ida: ") + what + " failed: " + flag_name(flag);
      if (!last_message_.empty()) msg += " (" + last_message_ + ")";
      throw std::runtime_error(msg);
    }
  }

  bool fail(const std::string &msg) {
    failed_ = true;
    error_ = msg;
    return false;
  }

  /// Consistent (y, ydot) at time_ from q and eta into the N_Vectors (dae_consistent_initial).
  void load_consistent(const Vector7<double> &q, const Vector2<double> &eta) {
    const DaeInitialTpl<double> init = dae_consistent_initial(model_, q, eta, torque_.value(time_));
    if (!init.y.allFinite() || !init.ydot.allFinite())
      throw std::runtime_error("ricimaf::ida: consistent initial values are not finite at t = " +
                               time_text(time_));
    Eigen::Map<DaeVector<double>>(N_VGetArrayPointer(y_nv_.get())) = init.y;
    Eigen::Map<DaeVector<double>>(N_VGetArrayPointer(yp_nv_.get())) = init.ydot;
    y_ = init.y;
    ydot_ = init.ydot;
  }

  void copy_out() {
    y_ = Eigen::Map<const DaeVector<double>>(N_VGetArrayPointer(y_nv_.get()));
    ydot_ = Eigen::Map<const DaeVector<double>>(N_VGetArrayPointer(yp_nv_.get()));
  }

  void restart() {
    add_counters(done_);
    const Vector7<double> q = y_.segment<NQ>(IQ);
    const Vector2<double> eta(y_[IV + THETA_R], y_[IV + THETA_L]);
    load_consistent(q, eta);
    check(IDAReInit(mem_.get(), time_, y_nv_.get(), yp_nv_.get()), "IDAReInit");
  }

  /// Adds IDA's counters since the last (re)initialisation to s (IDAReInit zeroes them).
  void add_counters(Stats &s) const {
    void *mem = mem_.get();
    long n = 0;
    if (IDAGetNumSteps(mem, &n) == IDA_SUCCESS) s.steps += n;
    n = 0;
    if (IDAGetNumResEvals(mem, &n) == IDA_SUCCESS) s.residual_evals += n;
    n = 0;
    if (IDAGetNumLinResEvals(mem, &n) == IDA_SUCCESS) s.residual_evals += n;
    n = 0;
    if (IDAGetNumJacEvals(mem, &n) == IDA_SUCCESS) s.jacobian_evals += n;
    n = 0;
    if (IDAGetNumErrTestFails(mem, &n) == IDA_SUCCESS) s.error_test_failures += n;
    n = 0;
    if (IDAGetNumNonlinSolvConvFails(mem, &n) == IDA_SUCCESS) s.nonlinear_conv_failures += n;
  }

  static int residual(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *user) {
    const Integrator &self = *static_cast<const Integrator *>(user);
    const Eigen::Map<const DaeVector<double>> y(N_VGetArrayPointer(yy)), ydot(N_VGetArrayPointer(yp));
    Eigen::Map<DaeVector<double>> F(N_VGetArrayPointer(rr));
    F = dae_residual(self.model_, y, ydot, self.torque_.value(t), self.opt_.alpha);
    return F.allFinite() ? 0 : 1; // 1: recoverable, IDA retries with a smaller step
  }

  static int jacobian(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector, SUNMatrix Jac,
                      void *user, N_Vector, N_Vector, N_Vector) {
    const Integrator &self = *static_cast<const Integrator *>(user);
    const Eigen::Map<const DaeVector<double>> y(N_VGetArrayPointer(yy)), ydot(N_VGetArrayPointer(yp));
    // SUNDenseMatrix stores column-major, as Eigen does by default.
    Eigen::Map<DaeMatrix<double>> J(SUNDenseMatrix_Data(Jac));
    J = dae_jacobian(self.model_, y, ydot, self.torque_.value(t), cj, self.opt_.alpha);
    return J.allFinite() ? 0 : 1;
  }

  static void error_handler(int, const char *module, const char *function, char *msg, void *user) {
    Integrator &self = *static_cast<Integrator *>(user);
    self.last_message_ =
        std::string(module ? module : "IDA") + "/" + (function ? function : "?") + ": " + (msg ? msg : "");
  }

  Model model_;
  const PiecewiseLinear &torque_;
  Options opt_;
  Tuning tuning_;
  // Declaration order = reverse destruction order: IDA memory first, the context last.
  ContextPtr ctx_;
  VectorPtr y_nv_, yp_nv_, id_nv_;
  MatrixPtr matrix_;
  LinearSolverPtr solver_;
  IdaPtr mem_;
  double time_ = 0.0;  ///< time of the values in y_, ydot_ [s]
  double t_int_ = 0.0; ///< IDA's own time [s] (ahead of time_ when interpolating)
  DaeVector<double> y_ = DaeVector<double>::Zero(), ydot_ = DaeVector<double>::Zero();
  Stats done_; ///< counters of the segments before the last restart
  bool failed_ = false;
  std::string error_, last_message_;
};

} // namespace detail

/// Torque-driven simulation of the DAE of MODEL.md section 8 with SUNDIALS IDA.
///
/// Typical use: construct, then call advance_to() at each output time and read time(), y(),
/// ydot() and torque() (e.g. into ricimaf::make_row with lambda = y().tail<5>()). Memory is
/// constant: nothing is stored per step.
class Simulator {
public:
  /// \param model the robot (copied)
  /// \param torque wheel torques tau(t) = (tau_r, tau_l) [N m]; must outlive the simulator
  /// \param q0 initial coordinates (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad]
  /// \param eta0 initial wheel rates (thetadot_r, thetadot_l) [rad/s]; the other rates follow
  ///        from the constraints, v0 = S(q0) eta0
  /// \param t0 initial time [s]
  /// \param opt tolerances, Baumgarte damping, step cap, output mode
  /// Computes consistent initial values with dae_consistent_initial(). Throws
  /// std::invalid_argument for bad options or non-finite initial values, std::runtime_error when
  /// SUNDIALS cannot be set up.
  Simulator(const Model &model, const PiecewiseLinear &torque, const Vector7<double> &q0,
            const Vector2<double> &eta0, double t0, const Options &opt)
      : impl_(new detail::Integrator(model, torque, q0, eta0, t0, opt, detail::Tuning{})) {}

  /// Integrates to t >= time() [s], stopping (and restarting from consistent values) at every
  /// torque breakpoint in between. \return false on solver failure (then error() says why, and
  /// time() / y() hold the point IDA reached); every later call returns false too.
  bool advance_to(double t) { return impl_->advance_to(t); }
  /// After a failure: what failed, the time reached, and SUNDIALS' flag name and message.
  const std::string &error() const { return impl_->error(); }
  /// Current time [s].
  double time() const { return impl_->time(); }
  /// (q, v, lambda) at time(): coordinates [m, rad], their rates [m/s, rad/s], floor forces [N].
  const DaeVector<double> &y() const { return impl_->y(); }
  /// d/dt of y() at time() (the lambda part is IDA's estimate and has no physical use).
  const DaeVector<double> &ydot() const { return impl_->ydot(); }
  /// tau(time()) = (tau_r, tau_l) [N m].
  Vector2<double> torque() const { return impl_->torque(); }
  /// Solver counters, cumulative over the run.
  Stats stats() const { return impl_->stats(); }

private:
  std::unique_ptr<detail::Integrator> impl_;
};

} // namespace ida
} // namespace ricimaf
