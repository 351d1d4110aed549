/// \file simulator.hpp
/// \brief Torque-driven simulation of the RICIMAF robot with SUNDIALS IDA (target `ricimaf::ida`).
///
/// Integrates the index-reduced DAE of MODEL.md section 8 (dae.hpp): unknowns y = (q, v, lambda),
/// 7 + 7 + 5 = 19, with BDF (IDA), the dense linear solver and the analytic iteration matrix
/// dae_jacobian(). q and v are differential, lambda algebraic and kept out of IDA's error test
/// (IDASetId + IDASetSuppressAlg). The torque profile is piecewise linear: the integrator stops
/// at every breakpoint (IDASetStopTime) and restarts there (IDAReInit) from consistent values, so
/// no BDF step spans a kink. By default v is projected onto the admissible velocities
/// v = S(q) eta after every step and at every interpolated output (Options::project), which
/// removes the drift of A(q) v that the index-1 DAE only controls at the acceleration level.
/// Measurements behind these choices: docs/ida.md.
///
/// Not part of the core umbrella header ricimaf/ricimaf.hpp: include it explicitly and link
/// `ricimaf::ida` (SUNDIALS 6.x: IDA, serial N_Vector, dense matrix and linear solver).
#pragma once

#include <ida/ida.h>
#include <ida/ida_impl.h> // IDAMem::ida_phi, for the velocity projection (see project_history)
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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
// The velocity projection writes IDA's history array (IDAMem::ida_phi[0] = y_n after a step), a
// layout checked against SUNDIALS 6.x (Debian 12 ships 6.4.1; ida_impl.h is installed with it).
static_assert(SUNDIALS_VERSION_MAJOR == 6, "ricimaf::ida is written against the SUNDIALS 6.x IDA internals");

/// Integrator settings.
struct Options {
  double rtol = 1e-8;  ///< relative tolerance [-] (INTERFACE.md default of ricimaf-sim)
  double atol = 1e-10; ///< absolute tolerance [m, rad, m/s, rad/s] on q and v
  double alpha = 0.0;  ///< Baumgarte damping of the velocity constraint [1/s], >= 0 (MODEL.md section 8)
  long max_steps = 0;  ///< cap on the total number of steps over the run; 0: no cap
  /// true (default): IDASetStopTime at every output time, so each output row is the end of a
  /// step. false: free steps, outputs interpolated from IDA's polynomial: about half the steps
  /// and half the time, but the rows are then not states of the integration, and their
  /// power balance is 10x worse (reverse_flip at the default tolerances: 0.7-1.7e-7 of the
  /// energy, varying with rounding, against 0.5-1.6e-8; docs/ida.md). Torque breakpoints are
  /// stops and restarts either way.
  bool stop_at_outputs = true;
  /// true (default): after every accepted step, the velocities in IDA's history are projected onto
  /// the constraint manifold, v <- S(q) (thetadot_r, thetadot_l) (the wheel rates are kept, the
  /// other rates follow from the constraints, as at the start and at every restart), and so is v
  /// at every interpolated output. The index-1 DAE of MODEL.md section 8 only enforces
  /// d/dt (A v) = 0, so without it A v drifts with the local errors (up to 7e-7 m/s at the
  /// default tolerances on the reference cases, growing without bound over long runs); with it
  /// |A v| is at roundoff on every row, and the reference cases come out 2-38x more accurate
  /// (docs/ida.md). false: the plain DAE of section 8 (then alpha is the only drift control).
  bool project = true;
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
  bool fixed_linear_solver = true; ///< StructuredSolver below (FixedDenseSolver with the
                                   ///< difference-quotient Jacobian); false: SUNLinSol_Dense
  bool structured_solver = true;   ///< with fixed_linear_solver and the analytic Jacobian:
                                   ///< StructuredSolver; false: FixedDenseSolver (19x19 LU)
  bool fast_vector_ops = true;     ///< FastVectorOps below; false: the serial N_Vector's own
};

/// Fixed-size (19) versions of the N_Vector operations IDA spends its time in, installed into the
/// serial template vector before IDAInit (IDA's internal vectors are clones and share the ops).
/// Same arithmetic as the serial N_Vector's; measured in docs/ida.md (callgrind: N_VLinearSum_Serial
/// alone was a fifth of a run's instructions).
struct FastVectorOps {
  using V = Eigen::Map<DaeVector<double>>;
  using CV = Eigen::Map<const DaeVector<double>>;
  // NV_DATA_S: the serial vector's data pointer, inline (N_VGetArrayPointer_Serial is a call into
  // the shared library: 2.8 % of a run's instructions).
  static V map(N_Vector v) { return V(NV_DATA_S(v)); }
  static CV cmap(N_Vector v) { return CV(NV_DATA_S(v)); }

  /// sum of (x_i w_i)^2 over the components with id_i > 0
  static sunrealtype masked_square_sum(N_Vector x, N_Vector w, N_Vector id) {
    return (cmap(id).array() > 0.0).select(cmap(x).cwiseProduct(cmap(w)).array().square(), 0.0).sum();
  }

  static void install(N_Vector v) {
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = [](sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
      map(z) = a * cmap(x) + b * cmap(y);
    };
    o->nvconst = [](sunrealtype c, N_Vector z) { map(z).setConstant(c); };
    o->nvscale = [](sunrealtype c, N_Vector x, N_Vector z) { map(z) = c * cmap(x); };
    o->nvaddconst = [](N_Vector x, sunrealtype b, N_Vector z) { map(z) = cmap(x).array() + b; };
    o->nvprod = [](N_Vector x, N_Vector y, N_Vector z) { map(z) = cmap(x).cwiseProduct(cmap(y)); };
    // the error weights, every step: 1 / (rtol |y| + atol) through abs, scale, addconst, inv
    o->nvabs = [](N_Vector x, N_Vector z) { map(z) = cmap(x).cwiseAbs(); };
    o->nvinv = [](N_Vector x, N_Vector z) { map(z) = cmap(x).cwiseInverse(); };
    o->nvwsqrsumlocal = [](N_Vector x, N_Vector w) -> sunrealtype {
      return cmap(x).cwiseProduct(cmap(w)).squaredNorm();
    };
    o->nvwrmsnorm = [](N_Vector x, N_Vector w) -> sunrealtype {
      return std::sqrt(cmap(x).cwiseProduct(cmap(w)).squaredNorm() / NY);
    };
    // mask: the components with id > 0 (the differential unknowns)
    o->nvwsqrsummasklocal = &masked_square_sum;
    o->nvwrmsnormmask = [](N_Vector x, N_Vector w, N_Vector id) -> sunrealtype {
      return std::sqrt(masked_square_sum(x, w, id) / NY);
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

/// A SUNDIALS direct linear solver whose content is a `Solver` with
/// `int factor(const double *column_major_19x19)` (0 or SUNLS_LUFACT_FAIL) and
/// `void solve(const double *b, double *x) const` (x and b may alias).
template <typename Solver>
SUNLinearSolver make_direct_solver(SUNContext ctx) {
  SUNLinearSolver ls = SUNLinSolNewEmpty(ctx);
  if (!ls) return nullptr;
  ls->content = new Solver();
  ls->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  ls->ops->setup = [](SUNLinearSolver self, SUNMatrix A) -> int {
    return static_cast<Solver *>(self->content)->factor(SUNDenseMatrix_Data(A));
  };
  ls->ops->solve = [](SUNLinearSolver self, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) -> int {
    static_cast<const Solver *>(self->content)->solve(NV_DATA_S(b), NV_DATA_S(x));
    return SUNLS_SUCCESS;
  };
  ls->ops->free = [](SUNLinearSolver self) -> int {
    if (!self) return SUNLS_SUCCESS;
    delete static_cast<Solver *>(self->content);
    self->content = nullptr;
    SUNLinSolFreeEmpty(self);
    return SUNLS_SUCCESS;
  };
  return ls;
}

/// LU with row pivoting of the N x N matrix in `lu`, stored column-major (lu[j][i] = entry (i, j)),
/// in place: L below the diagonal (unit), U on and above, and the reciprocals of U's diagonal in
/// inv_diag (so lu_solve() multiplies instead of dividing); right-looking, so each update is an
/// axpy on a contiguous column. \return 0, or SUNLS_LUFACT_FAIL on a zero pivot (a singular
/// iteration matrix: IDA then cuts the step).
template <int N>
int lu_factor(double (&lu)[N][N], int (&perm)[N], double (&inv_diag)[N]) {
  for (int k = 0; k < N; ++k) {
    int p = k;
    double best = std::fabs(lu[k][k]);
    for (int i = k + 1; i < N; ++i)
      if (std::fabs(lu[k][i]) > best) {
        best = std::fabs(lu[k][i]);
        p = i;
      }
    perm[k] = p;
    if (best == 0.0) return SUNLS_LUFACT_FAIL;
    if (p != k)
      for (int j = 0; j < N; ++j)
        std::swap(lu[j][k], lu[j][p]);
    const double inv = 1.0 / lu[k][k];
    inv_diag[k] = inv;
    for (int i = k + 1; i < N; ++i)
      lu[k][i] *= inv;
    for (int j = k + 1; j < N; ++j) {
      const double f = lu[j][k];
      for (int i = k + 1; i < N; ++i)
        lu[j][i] -= f * lu[k][i];
    }
  }
  return SUNLS_SUCCESS;
}

/// y <- A^{-1} y with the factors of lu_factor(). Works on a local copy of y: through the pointer
/// the compiler would have to assume y may alias the factors and reload every entry.
template <int N>
void lu_solve(const double (&lu)[N][N], const int (&perm)[N], const double (&inv_diag)[N], double *y_io) {
  double y[N];
  for (int k = 0; k < N; ++k)
    y[k] = y_io[k];
  for (int k = 0; k < N; ++k) { // the factorisation's row interchanges, in order
    std::swap(y[k], y[perm[k]]);
  }
  // Fully unrolled (N is 12 or 19): 3x faster than the loops with their varying trip counts
  // (measured for N = 12: ~230 -> 76-100 ns); unrolling lu_factor likewise made it slower.
#pragma GCC unroll 32
  for (int k = 0; k < N; ++k) // L (unit), column by column
#pragma GCC unroll 32
    for (int i = k + 1; i < N; ++i)
      y[i] -= lu[k][i] * y[k];
#pragma GCC unroll 32
  for (int k = N - 1; k >= 0; --k) { // U, column by column
    y[k] *= inv_diag[k];
#pragma GCC unroll 32
    for (int i = 0; i < k; ++i)
      y[i] -= lu[k][i] * y[k];
  }
  for (int k = 0; k < N; ++k)
    y_io[k] = y[k];
}

/// A SUNDIALS direct linear solver on the dense 19x19 iteration matrix: LU with partial (row)
/// pivoting, as SUNLinSol_Dense does (same pivots, another order of the sums), written for the
/// fixed size so the compiler unrolls and vectorises it. SUNLinSol_Dense's back-substitution alone was a
/// quarter of an IDA run here (docs/ida.md).
struct FixedDenseSolver {
  double lu[NY][NY]; // column-major, as SUNDIALS stores the matrix: lu[j][i] = entry (i, j)
  int perm[NY];
  double inv_diag[NY];

  static SUNLinearSolver create(SUNContext ctx) { return make_direct_solver<FixedDenseSolver>(ctx); }

  /// Factors the column-major matrix `a` (SUNDenseMatrix_Data).
  int factor(const double *a) {
    std::memcpy(lu, a, sizeof lu);
    return lu_factor(lu, perm, inv_diag);
  }

  /// x = A^{-1} b (x and b may alias).
  void solve(const double *b, double *x) const {
    double y[NY];
    std::memcpy(y, b, sizeof y);
    lu_solve(lu, perm, inv_diag, y);
    std::memcpy(x, y, sizeof y);
  }
};

/// The linear solver IDA calls with the iteration matrix J = dF/dy + cj dF/dydot of
/// dae_jacobian(), using its structure: the q rows are (cj I, -I, 0) (F_q = qdot - v), so
/// Delta q = (b_q + Delta v) / cj and the 19x19 system reduces to the 12x12 one in (v, lambda)
///
///     (J_xv + J_xq / cj) Delta v + J_xlambda Delta lambda = b_x - J_xq b_q / cj,  x = v, lambda
///
/// factored by LU with row pivoting on a compile-time array. Measured in docs/ida.md: a quarter
/// of the factorisation work of the 19x19 LU, and the same solution to rounding. Only valid for
/// matrices with those q rows: used with the analytic Jacobian only.
struct StructuredSolver {
  enum : int { NR = NY - NQ }; // 12 reduced unknowns (v, lambda)
  double lu[NR][NR];           // column-major, lu[j][i] = (i, j): L below the diagonal (unit), U on and above
  double jq[NQ][NR];           // J_xq, column-major: the q columns of the (v, lambda) rows
  int q_cols[NQ];              // the nonzero columns of J_xq (psi and sigma for dae_jacobian)
  int nq_cols = 0;
  double inv_cj = 0.0;
  int perm[NR];
  double inv_diag[NR];

  static SUNLinearSolver create(SUNContext ctx) { return make_direct_solver<StructuredSolver>(ctx); }

  /// Factors the column-major 19x19 matrix `a` (SUNDenseMatrix_Data). A zero pivot (a singular
  /// iteration matrix) is a recoverable failure: IDA then cuts the step.
  int factor(const double *a) {
    const double cj = a[IQ * NY + IQ]; // J(0, 0)
    if (!(cj != 0.0)) return SUNLS_LUFACT_FAIL;
    inv_cj = 1.0 / cj;
    nq_cols = 0;
    for (int j = 0; j < NQ; ++j) {
      bool nonzero = false;
      for (int i = 0; i < NR; ++i) {
        jq[j][i] = a[(IQ + j) * NY + NQ + i];
        nonzero = nonzero || jq[j][i] != 0.0;
      }
      if (nonzero) q_cols[nq_cols++] = j;
    }
    for (int j = 0; j < NR; ++j)
      for (int i = 0; i < NR; ++i)
        lu[j][i] = a[(NQ + j) * NY + NQ + i];
    for (int n = 0; n < nq_cols; ++n) { // + J_xq / cj in the v columns
      const int j = q_cols[n];
      for (int i = 0; i < NR; ++i)
        lu[j][i] += jq[j][i] * inv_cj;
    }
    return lu_factor(lu, perm, inv_diag);
  }

  /// x = J^{-1} b (x and b may alias).
  void solve(const double *b, double *x) const {
    double bq[NQ], y[NR];
    for (int j = 0; j < NQ; ++j)
      bq[j] = b[IQ + j] * inv_cj;
    for (int i = 0; i < NR; ++i)
      y[i] = b[NQ + i];
    for (int n = 0; n < nq_cols; ++n) { // - J_xq b_q / cj, on the nonzero columns of J_xq
      const int j = q_cols[n];
      for (int i = 0; i < NR; ++i)
        y[i] -= jq[j][i] * bq[j];
    }
    lu_solve(lu, perm, inv_diag, y);
    for (int i = 0; i < NR; ++i)
      x[NQ + i] = y[i];
    for (int j = 0; j < NQ; ++j) // Delta q = (b_q + Delta v) / cj
      x[IQ + j] = bq[j] + y[j] * inv_cj;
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
    if (!tuning_.fixed_linear_solver)
      solver_.reset(SUNLinSol_Dense(y_nv_.get(), matrix_.get(), ctx_.get()));
    else if (tuning_.structured_solver && tuning_.analytic_jacobian)
      solver_.reset(StructuredSolver::create(ctx_.get()));
    else
      solver_.reset(FixedDenseSolver::create(ctx_.get()));
    // IDA zeroes the matrix before every Jacobian call; dae_jacobian_to() writes all 361 entries.
    if (tuning_.analytic_jacobian) matrix_->ops->zero = [](SUNMatrix) { return 0; };
    if (!solver_) throw std::runtime_error("ricimaf::ida: creating the linear solver failed");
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
    const double inf = std::numeric_limits<double>::infinity();
    for (;;) {
      // Within roundoff of the values held: nothing to integrate (IDA refuses a first step
      // shorter than its roundoff bound).
      if (tout - time_ <= roundoff(tout)) {
        if (tout > time_) time_ = tout;
        return true;
      }
      // The first breakpoint after the values held (IDA may already have stopped there while
      // the outputs before it were interpolated).
      const double tb = torque_.next_breakpoint_after(time_ + roundoff(time_), inf);
      if (t_int_ >= tb - roundoff(tb)) {
        if (tout < tb - roundoff(tb)) return interpolate(tout);
        if (!interpolate(tb)) return false;
        restart();
        continue;
      }
      // A breakpoint at (or within roundoff of) tout is a stop and restart too.
      const bool to_breakpoint = tb <= tout + roundoff(tout);
      const double target = to_breakpoint ? tb : tout;
      // A stop time at the next breakpoint always; at the output too when asked to.
      const bool stop = to_breakpoint || opt_.stop_at_outputs;
      if (!integrate(target, stop ? target : tb, stop)) return false;
      if (!to_breakpoint) return true;
      restart(); // at a torque breakpoint: restart from consistent values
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

  /// Sets IDA's stop time (tstop = inf: none) and its step budget from Options::max_steps.
  /// \return false (after fail()) when the budget is used up.
  bool prepare(double tstop, double target) {
    void *mem = mem_.get();
    check(IDASetStopTime(mem, std::isfinite(tstop) ? tstop : std::numeric_limits<double>::max()),
          "IDASetStopTime");
    if (opt_.max_steps > 0) {
      const long left = opt_.max_steps - stats().steps;
      if (left <= 0) return steps_used_up(target);
      check(IDASetMaxNumSteps(mem, left), "IDASetMaxNumSteps");
    } else {
      // No cap on the run: a per-call limit so large that a long output interval never fails.
      check(IDASetMaxNumSteps(mem, std::numeric_limits<long>::max() / 2), "IDASetMaxNumSteps");
    }
    return true;
  }

  /// The step cap of Options::max_steps reached before target [s].
  bool steps_used_up(double target) {
    return fail("ricimaf::ida: Options::max_steps = " + std::to_string(opt_.max_steps) +
                " steps used up at t = " + time_text(t_int_) + " s before reaching t = " + time_text(target) +
                " s");
  }

  /// Failure of IDASolve (flag < 0) while integrating to target: keeps the point IDA reached.
  bool solve_failed(int flag, double tret, double target) {
    double tcur = tret;
    IDAGetCurrentTime(mem_.get(), &tcur);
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

  /// Integrates to target with IDA's stop time at tstop (inf: none). stop: the values at target
  /// are a step end (target == tstop); otherwise they are interpolated. Sets time_ = target.
  bool integrate(double target, double tstop, bool stop) {
    void *mem = mem_.get();
    double tret = t_int_;
    if (!prepare(tstop, target)) return false;
    if (!opt_.project) {
      last_message_.clear();
      const int flag = IDASolve(mem, target, &tret, y_nv_.get(), yp_nv_.get(), IDA_NORMAL);
      if (flag < 0) return solve_failed(flag, tret, target);
      IDAGetCurrentTime(mem, &t_int_);
      if (stop) t_int_ = target;
      time_ = target;
      copy_out();
      return true;
    }
    // One step at a time, each followed by the velocity projection; an output inside the last
    // step is interpolated from the projected history (and projected itself).
    for (;;) {
      if (!stop && t_int_ >= target) return interpolate(target);
      if (opt_.max_steps > 0 && stats().steps >= opt_.max_steps) return steps_used_up(target);
      last_message_.clear();
      const int flag = IDASolve(mem, target, &tret, y_nv_.get(), yp_nv_.get(), IDA_ONE_STEP);
      if (flag < 0) return solve_failed(flag, tret, target);
      project_history();
      IDAGetCurrentTime(mem, &t_int_);
      if (flag == IDA_TSTOP_RETURN && stop) {
        t_int_ = time_ = target;
        copy_out();
        return true;
      }
    }
  }

  /// Values at t from IDA's interpolating polynomial (t within the last step); with
  /// Options::project, v projected as after a step. Sets time_ = t.
  bool interpolate(double t) {
    void *mem = mem_.get();
    const int f0 = IDAGetDky(mem, t, 0, y_nv_.get());
    const int f1 = f0 == IDA_SUCCESS ? IDAGetDky(mem, t, 1, yp_nv_.get()) : f0;
    if (f1 != IDA_SUCCESS)
      return fail("ricimaf::ida: IDAGetDky failed at t = " + time_text(t) + ": " + flag_name(f1));
    if (opt_.project) project(N_VGetArrayPointer(y_nv_.get()));
    time_ = t;
    copy_out();
    return true;
  }

  /// v <- S(q) (thetadot_r, thetadot_l) in the 19 values at y (the projection of Options::project).
  void project(double *y) const {
    Eigen::Map<DaeVector<double>> Y(y);
    const Vector7<double> q = Y.segment<NQ>(IQ);
    Y.segment<NQ>(IV) =
        coordinate_rates(model_, q, Vector2<double>(Y[IV + coord::THETA_R], Y[IV + coord::THETA_L]));
  }

  /// After an accepted step: projects y_n in IDA's history (phi[0] = y_n) and in the returned
  /// vector. Shifting phi[0] shifts the predictor and the interpolant of the next step by the
  /// same correction, which is the projection method for invariants (Hairer, Lubich, Wanner,
  /// Geometric Numerical Integration, IV.4; CVODE's CVodeSetProjFn does this for ODEs, IDA 6.4
  /// has no such hook). The higher differences phi[1..k] are left as they are.
  void project_history() {
    IDAMem ida = static_cast<IDAMem>(mem_.get());
    double *phi0 = N_VGetArrayPointer(ida->ida_phi[0]);
    project(phi0);
    double *y = N_VGetArrayPointer(y_nv_.get());
    for (int i = IV; i < IV + NQ; ++i)
      y[i] = phi0[i];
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

  /// Restart at time_ (a torque breakpoint) from consistent values: v projected onto S(q) eta,
  /// lambda and vdot from the KKT system.
  void restart() {
    t_int_ = time_;
    add_counters(done_);
    const Vector7<double> q = y_.segment<NQ>(IQ);
    const Vector2<double> eta(y_[IV + coord::THETA_R], y_[IV + coord::THETA_L]);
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
    const Eigen::Map<const DaeVector<double>> y(NV_DATA_S(yy)), ydot(NV_DATA_S(yp));
    Eigen::Map<DaeVector<double>> F(NV_DATA_S(rr));
    F = dae_residual(self.model_, y, ydot, self.torque_.value(t), self.opt_.alpha);
    return F.allFinite() ? 0 : 1; // 1: recoverable, IDA retries with a smaller step
  }

  static int jacobian(sunrealtype, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector, SUNMatrix Jac,
                      void *user, N_Vector, N_Vector, N_Vector) {
    const Integrator &self = *static_cast<const Integrator *>(user);
    const Eigen::Map<const DaeVector<double>> y(NV_DATA_S(yy)), ydot(NV_DATA_S(yp));
    // SUNDenseMatrix stores column-major, as Eigen does by default.
    Eigen::Map<DaeMatrix<double>> J(SUNDenseMatrix_Data(Jac));
    dae_jacobian_to(self.model_, y, ydot, cj, self.opt_.alpha, J);
    // Any NaN or inf entry makes the sum NaN or inf (a sum that overflows, entries ~1e306, is a
    // harmless false alarm: IDA retries with a smaller step). One vectorised reduction: the
    // entry-by-entry allFinite() cost more than the Jacobian itself (~2700 instructions).
    return std::isfinite(J.sum()) ? 0 : 1;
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
