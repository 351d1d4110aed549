/// \file integrator.hpp
/// \brief The IDA integration of the index-reduced DAE of docs/model.md section 8 (dae.hpp) under a
///        wheel-torque input (input.hpp): options, counters and the integrator that owns every
///        SUNDIALS object. ida::Simulator (simulator.hpp) is its public face.
///
/// Unknowns y = (q, v, lambda), 7 + 7 + 5 = 19, and after them the input's own continuous states z
/// when it declares NZ > 0 of them (component.hpp: F_z = zdot - f_z(t, q, v, z), differential,
/// in the error test), with BDF (IDA), the analytic iteration matrix of
/// dae_jacobian_to() (with the input's d tau / d(q, v) when its torques depend on the state) and
/// the structured linear solver of linear_solver.hpp. q and v are differential, lambda algebraic
/// and kept out of IDA's error test (IDASetId + IDASetSuppressAlg). The integrator stops at every
/// event of the input (IDASetStopTime: torque breakpoints, controller samples), calls the input's
/// sample() there and restarts (IDAReInit) from consistent values, so no BDF step spans a kink,
/// unless the input's torque is continuous there (it steps on) or held until the next event (its
/// step history is rebuilt for the new torque, Options::rebuild_history_at_events); where a
/// switching function of the input changes sign (IDARootInit) it restarts as well. By
/// default v is projected onto the admissible velocities v = S(q) eta after every step and at
/// every interpolated output (Options::project; only where RICIMAF_IDA_PROJECTION, sundials.hpp).
/// Measurements behind these choices: docs/ida.md.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "ricimaf/component.hpp"
#include "ricimaf/dae.hpp"
#include "ricimaf/ida/history.hpp"
#include "ricimaf/ida/linear_solver.hpp"
#include "ricimaf/ida/sundials.hpp"
#include "ricimaf/ida/vector_ops.hpp"
#include "ricimaf/input.hpp"

namespace ricimaf {
namespace ida {

/// Integrator settings.
struct Options {
  double rtol = 1e-8;  ///< relative tolerance [-] (docs/files.md default of ricimaf-sim)
  double atol = 1e-10; ///< absolute tolerance [m, rad, m/s, rad/s] on q and v
  double alpha = 0.0;  ///< Baumgarte damping of the velocity constraint [1/s], >= 0 (docs/model.md section 8)
  long max_steps = 0;  ///< cap on the total number of steps over the run; 0: no cap
  /// true (default): IDASetStopTime at every output time, so each output row is the end of a
  /// step. false: free steps, outputs interpolated from IDA's polynomial: about half the steps
  /// and half the time, but the rows are then not states of the integration, and their
  /// power balance is 10x worse (reverse_flip at the default tolerances: 0.7-1.7e-7 of the
  /// energy, varying with rounding, against 0.5-1.6e-8; docs/ida.md). Events are stops and
  /// restarts either way.
  bool stop_at_outputs = true;
  /// true (default): after every accepted step, the velocities in IDA's history are projected onto
  /// the constraint manifold, v <- S(q) (thetadot_r, thetadot_l) (the wheel rates are kept, the
  /// other rates follow from the constraints, as at the start and at every restart), and so is v
  /// at every interpolated output. The index-1 DAE of docs/model.md section 8 only enforces
  /// d/dt (A v) = 0, so without it A v drifts with the local errors (up to 7e-7 m/s at the
  /// default tolerances on the reference cases, growing without bound over long runs); with it
  /// |A v| is at roundoff on every row, and the reference cases come out 2-38x more accurate
  /// (docs/ida.md). false: the plain DAE of section 8 (then alpha is the only drift control).
  /// Only where kProjectionAvailable (sundials.hpp); elsewhere true is refused.
  bool project = kProjectionAvailable;
  /// The first step after a restart (an event of the input where its torque jumps, a sign change
  /// of a switching function). false (default): IDA's own choice, 0.001 of the distance to the
  /// next stop and at most 0.5 / |ydot| in its error norm: nanoseconds here (the wheel angles
  /// move at rad/s against tolerances of 1e-10 rad), from which it doubles its way up. true: the
  /// backward-Euler step whose local error estimate (h^2 / 2) |q''| for the coordinates, in IDA's
  /// error weights (1 / (rtol |q_i| + atol)), is 1/16 of the tolerance (h = 0.25 sqrt(2 / |q''|),
  /// the quarter leaving room for the velocities' error, which the estimate cannot see), capped by
  /// the distance to the next event. A discrete-time controller with a zero-order-hold torque
  /// that restarts every period (rebuild_history_at_events off or unavailable): with IDA's own
  /// first step that costs 11-20 steps a period whatever the tolerance (each far below it); with
  /// the estimate the tolerance sets the steps and the error (docs/tracking.md has the
  /// work-precision table). The commands that restart rarely keep the default.
  bool estimate_restart_step = false;
  /// true (default): at an event where the input's law extends backwards (input_extends_backwards:
  /// the zero-order hold of a discrete-time controller's torque, which jumps there), IDA is not
  /// restarted at order 1. Its step history, the modified divided differences phi_j of BDF at
  /// the past step points t_n - psi_{j-1} (IDA's own nodes), is replaced by that of the solution
  /// under the new torque continued backwards from the sample: the reduced ODE (docs/model.md section
  /// 7) integrated from t_n back through those nodes by Dormand-Prince at 1/1000 of the
  /// tolerances (the nodes from its continuous extension), each node completed to consistent
  /// (q, v, lambda) (dae_consistent_initial). The BDF step that follows is then the one IDA would
  /// take on a smooth solution, at its order and step size, and its error test is as valid as
  /// anywhere else: one step a period instead of 11-20 (or the tolerance's number from the
  /// estimated restart step), and the error of an ordinary run instead of one order-1 start's a
  /// period (docs/tracking.md, "The integrators in the closed loop"). Where the history cannot be
  /// rebuilt (no step yet since the last (re)initialisation, a failed backward integration, a
  /// build without IDA's internal header, an input with switching functions), a restart as
  /// above.
  bool rebuild_history_at_events = true;
};

/// Solver counters, cumulative over the run (summed across the restarts).
struct Stats {
  long steps = 0;                   ///< BDF steps taken
  long residual_evals = 0;          ///< residual calls (including those of a difference-quotient Jacobian)
  long jacobian_evals = 0;          ///< iteration-matrix evaluations
  long error_test_failures = 0;     ///< rejected steps (local error test)
  long nonlinear_conv_failures = 0; ///< Newton convergence failures
  long restarts = 0;                ///< restarts at events and sign changes of switching functions
  long history_rebuilds = 0; ///< events passed with the history rebuilt (Options::rebuild_history_at_events)
};

/// How the integrator sets IDA up. The measurements of docs/ida.md compare other setups
/// (bench/ida_variants.cpp); the simulators always use this one.
struct DefaultSetup {
  static constexpr bool analytic_jacobian = true; ///< dae_jacobian_to(); false: IDA's difference quotients
  static constexpr bool suppress_lambda = true;   ///< keep lambda out of the error test
  /// The fixed-size vector operations of vector_ops.hpp (docs/ida.md: the serial N_Vector's
  /// N_VLinearSum alone was a fifth of a run's instructions).
  static void install_vector_ops(N_Vector v) { detail::FastVectorOps::install(v); }
  /// The structured 12x12 solver (docs/ida.md: a quarter of the factorisation work of the dense
  /// 19x19 LU); it relies on the q rows of the analytic Jacobian.
  static SUNLinearSolver linear_solver(N_Vector, SUNMatrix, SUNContext ctx) {
    return detail::StructuredSolver::create(ctx);
  }
};

namespace detail {

/// The integrator behind Simulator: owns the model, the input and every SUNDIALS object, and is
/// itself owned through a unique_ptr so that IDA's user-data pointer to it stays valid when a
/// Simulator is moved.
template <typename Input, typename Setup = DefaultSetup>
class Integrator {
public:
  /// The input's own states (component.hpp) and the number of unknowns, 19 + NZ; z starts at IZ.
  static constexpr int NZ = input_states<Input>::value;
  static constexpr int NT = NY + NZ;
  static constexpr int IZ = NY;
  using YVector = Eigen::Matrix<double, NT, 1>;
  using YMatrix = Eigen::Matrix<double, NT, NT>;
  using ComponentState = ComponentStateTpl<double, NZ>;

  Integrator(const Model &model, Input input, const Vector7<double> &q0, const Vector2<double> &eta0,
             double t0, const Options &opt)
      : model_(model), input_(std::move(input)), opt_(opt) {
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
    if (opt.project && !kProjectionAvailable)
      throw std::invalid_argument("ricimaf::ida: Options::project is not available in this build: " +
                                  projection_unavailable_reason() +
                                  "; set project = false (the plain DAE; alpha > 0 damps its drift)");

    SUNContext raw_ctx = nullptr;
    if (create_context(&raw_ctx) != 0 || !raw_ctx)
      throw std::runtime_error("ricimaf::ida: SUNContext_Create failed");
    ctx_.reset(raw_ctx);
    y_nv_.reset(N_VNew_Serial(NT, ctx_.get()));
    yp_nv_.reset(N_VNew_Serial(NT, ctx_.get()));
    id_nv_.reset(N_VNew_Serial(NT, ctx_.get()));
    if (!y_nv_ || !yp_nv_ || !id_nv_) throw std::runtime_error("ricimaf::ida: N_VNew_Serial failed");
    for (N_Vector v : {y_nv_.get(), yp_nv_.get(), id_nv_.get()}) {
      if constexpr (NZ == 0)
        Setup::install_vector_ops(v);
      else
        FastVectorOpsN<NT>::install(v); // with states: the default setup's operations, at size NT
    }
    matrix_.reset(SUNDenseMatrix(NT, NT, ctx_.get()));
    if (!matrix_) throw std::runtime_error("ricimaf::ida: SUNDenseMatrix failed");
    if constexpr (NZ == 0)
      solver_.reset(Setup::linear_solver(y_nv_.get(), matrix_.get(), ctx_.get()));
    else
      solver_.reset(StructuredSolverN<NT>::create(ctx_.get()));
    if (!solver_) throw std::runtime_error("ricimaf::ida: creating the linear solver failed");
    // IDA zeroes the matrix before every Jacobian call, and dae_jacobian_to() writes all 361
    // entries itself (tested: "dae_jacobian_to writes every entry of the matrix it is given"; with
    // an input's states, iteration_matrix_to() writes their rows and columns too):
    // SUNMatZero_Dense was 4.2 M of the 75 M instructions of a bench10 IDA run (callgrind).
    if (Setup::analytic_jacobian) matrix_->ops->zero = [](SUNMatrix) { return 0; };
    mem_.reset(IDACreate(ctx_.get()));
    if (!mem_) throw std::runtime_error("ricimaf::ida: IDACreate failed");

    time_ = t_int_ = t0;
    const ComponentState z0 = component::initial_state<double>(input_);
    if (!z0.allFinite())
      throw std::invalid_argument("ricimaf::ida: the input's initial states must be finite");
    component::sample(input_, t0, q0, coordinate_rates(model_, q0, eta0), z0);
    load_consistent(q0, eta0, z0);
    void *mem = mem_.get();
#if SUNDIALS_VERSION_MAJOR >= 7
    // the context's handlers: the default one prints to stderr; ours keeps the message for error()
    if (SUNContext_ClearErrHandlers(ctx_.get()) != 0 ||
        SUNContext_PushErrHandler(ctx_.get(), &Integrator::error_handler, this) != 0)
      throw std::runtime_error("ricimaf::ida: setting the SUNDIALS error handler failed");
#else
    check(IDASetErrHandlerFn(mem, &Integrator::error_handler, this), "IDASetErrHandlerFn");
#endif
    check(IDAInit(mem, &Integrator::residual, t0, y_nv_.get(), yp_nv_.get()), "IDAInit");
    check(IDASStolerances(mem, opt.rtol, opt.atol), "IDASStolerances");
    check(IDASetUserData(mem, this), "IDASetUserData");
    check(IDASetLinearSolver(mem, solver_.get(), matrix_.get()), "IDASetLinearSolver");
    if (Setup::analytic_jacobian) check(IDASetJacFn(mem, &Integrator::jacobian), "IDASetJacFn");
    Eigen::Map<YVector> id(N_VGetArrayPointer(id_nv_.get()));
    id.setOnes();
    id.template segment<NC>(ILAMBDA).setZero(); // lambda is algebraic; q, v and z differential
    check(IDASetId(mem, id_nv_.get()), "IDASetId");
    if (Setup::suppress_lambda) check(IDASetSuppressAlg(mem, SUNTRUE), "IDASetSuppressAlg");
    if (Input::kSwitches > 0)
      check(IDARootInit(mem, Input::kSwitches, &Integrator::switching), "IDARootInit");
  }

  bool advance_to(double tout) {
    if (failed_) return false;
    if (!std::isfinite(tout) || tout < time_) {
      return fail("advance_to(" + time_text(tout) +
                  "): the target must be finite and >= time() = " + time_text(time_) + " s");
    }
    for (;;) {
      // Within roundoff of the values held: nothing to integrate (IDA refuses a first step
      // shorter than its roundoff bound).
      if (tout - time_ <= roundoff(tout)) {
        if (tout > time_) time_ = tout;
        return true;
      }
      // The first event after the values held (IDA may already have stopped there while the
      // outputs before it were interpolated).
      const double tb = input_.next_event(time_ + roundoff(time_));
      if (t_int_ >= tb - roundoff(tb)) {
        if (tout < tb - roundoff(tb)) return interpolate(tout);
        if (!interpolate(tb)) return false;
        at_event();
        continue;
      }
      // An event at (or within roundoff of) tout is a stop and restart too.
      const bool to_event = tb <= tout + roundoff(tout);
      const double target = to_event ? tb : tout;
      // A stop time at the next event always; at the output too when asked to.
      const bool stop = to_event || opt_.stop_at_outputs;
      if (!integrate(target, stop ? target : tb, stop)) return false;
      if (!to_event) return true;
      at_event(); // the input samples, then (unless its torque is continuous there) a restart
    }
  }

  const std::string &error() const {
    return error_;
  }
  double time() const {
    return time_;
  }
  /// (q, v, lambda, z) at time() (19 + NZ).
  const YVector &y() const {
    return y_;
  }
  const YVector &ydot() const {
    return ydot_;
  }
  /// The input's own states at time() (empty for NZ = 0).
  ComponentState z() const {
    return y_.template tail<NZ>();
  }
  const Model &model() const {
    return model_;
  }
  const Input &input() const {
    return input_;
  }
  /// The input's torques [N m] at time() and the state held.
  Vector2<double> torque() const {
    return component::torque(input_, time_, Vector7<double>(y_.template segment<NQ>(IQ)),
                             Vector7<double>(y_.template segment<NQ>(IV)), z());
  }

  Stats stats() const {
    Stats s = done_;
    add_counters(s);
    return s;
  }

  /// Called after every accepted step with its start and end times [s] and the values at its end
  /// (y_end[IQ..], y_end[IV..]: q and v, projected as the step leaves them); a sign change of a
  /// switching function ends a step at the root. With an observer the steps are taken one at a
  /// time also without the projection (the same steps: IDA_NORMAL takes them so too). Empty: none.
  using StepObserver = std::function<void(double t_start, double t_end, const double *y_end)>;
  void observe_steps(StepObserver observer) {
    observer_ = std::move(observer);
  }

  /// IDA's memory, for measurements that change its settings (bench/ida_variants.cpp).
  void *ida_memory() const {
    return mem_.get();
  }

  /// The residual F(t, y, ydot) IDA integrates ((19 + NZ), rows as dae_residual() and then
  /// F_z = zdot - f_z(t, q, v, z) in the states' units per second), into F.
  template <typename DY, typename DYd, typename DF>
  void residual_to(double t, const Eigen::MatrixBase<DY> &y, const Eigen::MatrixBase<DYd> &ydot,
                   Eigen::MatrixBase<DF> &F) const {
    if constexpr (NZ == 0) {
      F = dae_residual(model_, t, y, ydot, input_, opt_.alpha);
    } else {
      // the robot's rows under the torques of (q, v, z), then F_z
      const Vector7<double> q = y.template segment<NQ>(IQ), v = y.template segment<NQ>(IV);
      const ComponentState z = y.template tail<NZ>();
      const Vector2<double> tau = component::torque(input_, t, q, v, z);
      F.template head<NY>() =
          dae_residual(model_, y.template head<NY>(), ydot.template head<NY>(), tau, opt_.alpha);
      F.template tail<NZ>() = ydot.template tail<NZ>() - component::state_rate(input_, t, q, v, z);
    }
  }

  /// The iteration matrix dF/dy + cj dF/dydot ((19 + NZ) square) IDA factors, into J (every
  /// entry written): dae_jacobian_to() with the input's d tau / d(q, v); for an input with states
  /// also -d tau / dz in the wheel rows of F_v and the z rows -d f_z / d(q, v), cj I - d f_z / dz.
  template <typename DY, typename DYd, typename DJ>
  void iteration_matrix_to(double t, const Eigen::MatrixBase<DY> &y, const Eigen::MatrixBase<DYd> &ydot,
                           double cj, Eigen::MatrixBase<DJ> &J) const {
    if constexpr (NZ == 0) {
      dae_jacobian_to(model_, t, y, ydot, cj, opt_.alpha, input_, J);
    } else {
      const Vector7<double> q = y.template segment<NQ>(IQ), v = y.template segment<NQ>(IV);
      const ComponentState z = y.template tail<NZ>();
      auto robot = J.template topLeftCorner<NY, NY>();
      dae_jacobian_to(model_, Eigen::Matrix<double, NY, 1>(y.template head<NY>()),
                      Eigen::Matrix<double, NY, 1>(ydot.template head<NY>()), cj, opt_.alpha, robot);
      InputJacobianTpl<double> dtau;
      Eigen::Matrix<double, 2, NZ> dtau_dz;
      component::torque(input_, t, q, v, z, &dtau, &dtau_dz);
      add_input_jacobian(dtau, robot);
      J.template rightCols<NZ>().setZero();
      J.template bottomRows<NZ>().setZero();
      J.template block<1, NZ>(IV + coord::THETA_R, IZ) = -dtau_dz.row(0);
      J.template block<1, NZ>(IV + coord::THETA_L, IZ) = -dtau_dz.row(1);
      Eigen::Matrix<double, NZ, 14> dfz_dqv;
      Eigen::Matrix<double, NZ, NZ> dfz_dz;
      component::state_rate(input_, t, q, v, z, &dfz_dqv, &dfz_dz);
      J.template block<NZ, NQ>(IZ, IQ) = -dfz_dqv.template leftCols<NQ>();
      J.template block<NZ, NQ>(IZ, IV) = -dfz_dqv.template rightCols<NQ>();
      J.template block<NZ, NZ>(IZ, IZ) = cj * Eigen::Matrix<double, NZ, NZ>::Identity() - dfz_dz;
    }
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

  /// A switching function changed sign at tret (IDA_ROOT_RETURN; y and ydot hold the values
  /// interpolated there): restart from there. A root within 1000 rounding units of `target` (a
  /// switching function of t alone that vanishes at a breakpoint, e.g. the commanded rate of
  /// docs/model.md section 15's voltage drive reaching 0 there) is taken at the target: IDA cannot
  /// step the 1e-14 s left ("tout too close to t0"), and the state moves by less than that times
  /// its rate.
  void at_root(double tret, double target) {
    const double t_start = t_int_;
    const bool snap = tret < target && target - tret <= 1000.0 * std::numeric_limits<double>::epsilon() *
                                                            std::fmax(1.0, std::fabs(target));
    t_int_ = time_ = snap ? target : tret;
    if (opt_.project) project(N_VGetArrayPointer(y_nv_.get()));
    copy_out();
    if (observer_) observer_(t_start, tret, y_.data());
    restart();
  }

  /// Before the first step after IDAInit or IDAReInit: IDA's first step is at most
  /// 0.5 / ||dy/dt||_WRMS (IDASolve). When that norm overflows (rates ~1e300, from torques out of
  /// any physical scale), or the step is below the spacing of doubles even near t = 1 s, the input
  /// is out of scale and IDA would fail with the misleading "tstop ... is behind current t"
  /// (IDA_ILL_INPUT): says why instead. When the step is ordinary but t is so large that t + step
  /// == t (a long run: 3e-12 s at rtol 1e-8 and 16 rad/s, against a spacing of 1.9e-9 s at
  /// t = 8.4e6 s), IDA is given the first step itself: 16 spacings of t, whose backward-Euler
  /// error (h^2 / 2) |q''| is far inside any tolerance the bounds allow, from which it grows.
  bool check_first_step() {
    if (!fresh_) return true;
    fresh_ = false;
    // a first step set at the restart (Options::estimate_restart_step) that t can resolve is used
    if (init_step_ > 0.0 && t_int_ + init_step_ != t_int_) return true;
    const double *y = N_VGetArrayPointer(y_nv_.get()), *yd = N_VGetArrayPointer(yp_nv_.get());
    double sum = 0.0, largest = 0.0;
    // the differential unknowns: q, v and an input's states z (lambda is kept out, IDASetId)
    const auto add = [&](int i) {
      const double w = yd[i] / (opt_.rtol * std::fabs(y[i]) + opt_.atol);
      sum += w * w;
      largest = std::fmax(largest, std::fabs(yd[i]));
    };
    for (int i = 0; i < ILAMBDA; ++i)
      add(i);
    for (int i = IZ; i < NT; ++i)
      add(i);
    const double h0 = 0.5 / std::sqrt(sum / NT);
    if (std::isfinite(sum) && t_int_ + h0 != t_int_) return true;
    constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
    if (std::isfinite(sum) && h0 >= kEpsilon) {
      const double spacing = std::nextafter(t_int_, std::numeric_limits<double>::infinity()) - t_int_;
      check(IDASetInitStep(mem_.get(), 16.0 * spacing), "IDASetInitStep");
      return true;
    }
    const Vector2<double> tau = torque();
    return fail("ricimaf::ida: cannot take a step from t = " + time_text(t_int_) +
                " s: the rates dq/dt, dv/dt" + std::string(NZ > 0 ? ", dz/dt" : "") + " reach " +
                short_text(largest) +
                ", so IDA's first step (0.5 / their weighted norm) rounds to nothing; the input is out of "
                "any physical scale (torques " +
                short_text(tau[0]) + ", " + short_text(tau[1]) + " N m)");
  }

  /// Integrates to target with IDA's stop time at tstop (inf: none). stop: the values at target
  /// are a step end (target == tstop); otherwise they are interpolated. Sets time_ = target.
  bool integrate(double target, double tstop, bool stop) {
    void *mem = mem_.get();
    double tret = t_int_;
    if (!prepare(tstop, target)) return false;
    if (!check_first_step()) return false;
    if (!opt_.project && !observer_) {
      for (;;) {
        last_message_.clear();
        const int flag = IDASolve(mem, target, &tret, y_nv_.get(), yp_nv_.get(), IDA_NORMAL);
        if (flag < 0) return solve_failed(flag, tret, target);
        if (flag == IDA_ROOT_RETURN) {
          at_root(tret, target);
          if (time_ >= target) return true; // at the target itself (at_root())
          if (!prepare(tstop, target)) return false;
          continue;
        }
        IDAGetCurrentTime(mem, &t_int_);
        if (stop) t_int_ = target;
        time_ = target;
        copy_out();
        return true;
      }
    }
    // One step at a time, each followed by the velocity projection; an output inside the last
    // step is interpolated from the projected history (and projected itself).
    for (;;) {
      if (!stop && t_int_ >= target) return interpolate(target);
      if (opt_.max_steps > 0 && stats().steps >= opt_.max_steps) return steps_used_up(target);
      last_message_.clear();
      const int flag = IDASolve(mem, target, &tret, y_nv_.get(), yp_nv_.get(), IDA_ONE_STEP);
      if (flag < 0) return solve_failed(flag, tret, target);
      if (flag == IDA_ROOT_RETURN) {
        at_root(tret, target);
        if (time_ >= target) return true; // at the target itself (at_root())
        if (!prepare(tstop, target)) return false;
        continue;
      }
      if (opt_.project) project_history();
      const double t_start = t_int_;
      IDAGetCurrentTime(mem, &t_int_);
      if (observer_)
        observer_(t_start, flag == IDA_TSTOP_RETURN && stop ? target : t_int_,
                  N_VGetArrayPointer(y_nv_.get()));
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
    Eigen::Map<DaeVector<double>> Y(y); // the robot's 19 (an input's states follow, untouched)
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
#if RICIMAF_IDA_PROJECTION
    IDAMem ida = static_cast<IDAMem>(mem_.get());
    double *phi0 = N_VGetArrayPointer(ida->ida_phi[0]);
    project(phi0);
    double *y = N_VGetArrayPointer(y_nv_.get());
    for (int i = IV; i < IV + NQ; ++i)
      y[i] = phi0[i];
#endif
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

  /// Consistent (y, ydot) at time_ from q, eta and the input's states z into the N_Vectors
  /// (dae_consistent_initial, consistent_values).
  void load_consistent(const Vector7<double> &q, const Vector2<double> &eta, const ComponentState &z) {
    Eigen::Matrix<double, 9 + NZ, 1> x;
    x << q, eta, z;
    const ConsistentValues<NZ> init = consistent_values(model_, time_, x, input_);
    if (!init.y.allFinite() || !init.ydot.allFinite())
      throw std::runtime_error("ricimaf::ida: consistent initial values are not finite at t = " +
                               time_text(time_));
    Eigen::Map<YVector>(N_VGetArrayPointer(y_nv_.get())) = init.y;
    Eigen::Map<YVector>(N_VGetArrayPointer(yp_nv_.get())) = init.ydot;
    y_ = init.y;
    ydot_ = init.ydot;
  }

  void copy_out() {
    y_ = Eigen::Map<const YVector>(N_VGetArrayPointer(y_nv_.get()));
    ydot_ = Eigen::Map<const YVector>(N_VGetArrayPointer(yp_nv_.get()));
  }

  /// At an event (time_ is the event time): the input samples the state; then, where its law
  /// extends backwards (input_extends_backwards) and Options::rebuild_history_at_events, IDA's
  /// step history is rebuilt for the new law; otherwise, where its torque is continuous across
  /// its events (input_continuous_at_events), IDA's step history stays as it is and it steps on;
  /// otherwise a restart from consistent values (also when the rebuild cannot be made).
  void at_event() {
    t_int_ = time_;
    const Vector7<double> q = y_.template segment<NQ>(IQ);
    const Vector2<double> eta(y_[IV + coord::THETA_R], y_[IV + coord::THETA_L]);
    component::sample(input_, time_, q, coordinate_rates(model_, q, eta), z());
    if constexpr (kCanRebuild) {
      if (opt_.rebuild_history_at_events) {
        if (rebuild_history()) {
          ++done_.history_rebuilds;
          return;
        }
        restart();
        return;
      }
    }
    if constexpr (!input_continuous_at_events<Input>::value) restart();
  }

  /// Whether Options::rebuild_history_at_events can apply: an input whose law extends backwards,
  /// without switching functions (IDA's root search resumes from its values of the last step;
  /// no input with both exists to test that on), and IDA's history reachable (ida_impl.h, as for
  /// the projection).
  static constexpr bool kCanRebuild =
      input_extends_backwards<Input>::value && Input::kSwitches == 0 && kProjectionAvailable;

  /// Options::rebuild_history_at_events after the input sampled at time_ (IDA stopped there):
  /// rebuild_bdf_history() (history.hpp), then the values held are the consistent ones at t_n.
  /// \return false (nothing changed) when it cannot: the caller restarts.
  bool rebuild_history() {
    ConsistentValues<NZ> at_n;
    if (!rebuild_bdf_history(mem_.get(), model_, input_, opt_.rtol, opt_.atol, at_n)) return false;
    Eigen::Map<YVector>(N_VGetArrayPointer(y_nv_.get())) = at_n.y;
    Eigen::Map<YVector>(N_VGetArrayPointer(yp_nv_.get())) = at_n.ydot;
    y_ = at_n.y;
    ydot_ = at_n.ydot;
    return true;
  }

  /// Restart at time_ from consistent values: v projected onto S(q) eta, lambda and vdot from
  /// the reduced dynamics (at an event, after the input sampled the state).
  void restart() {
    t_int_ = time_;
    add_counters(done_);
    ++done_.restarts;
    const Vector7<double> q = y_.template segment<NQ>(IQ);
    const Vector2<double> eta(y_[IV + coord::THETA_R], y_[IV + coord::THETA_L]);
    load_consistent(q, eta, z());
    const double h = opt_.estimate_restart_step ? restart_step() : 0.0; // 0: IDA's own choice
    check(IDAReInit(mem_.get(), time_, y_nv_.get(), yp_nv_.get()), "IDAReInit");
    check(IDASetInitStep(mem_.get(), h), "IDASetInitStep");
    init_step_ = h;
    fresh_ = true;
  }

  /// The first step after a restart of Options::estimate_restart_step, from the consistent
  /// values at time_ (y_, ydot_): 0.25 sqrt(2 / |q''|_w), |.|_w the weighted RMS norm of IDA's
  /// error test over the 14 differential components (the velocities' part, whose second
  /// derivative is not known, taken as 0), capped by the distance to the next event; 0 (IDA's
  /// own choice) when q'' = 0.
  double restart_step() const {
    double sum = 0.0;
    for (int i = 0; i < NQ; ++i) {
      const double w = ydot_[IV + i] / (opt_.rtol * std::fabs(y_[IQ + i]) + opt_.atol);
      sum += w * w;
    }
    const double norm = std::sqrt(sum / double(2 * NQ));
    if (!(norm > 0.0) || !std::isfinite(norm)) return 0.0;
    double h = 0.25 * std::sqrt(2.0 / norm);
    const double room = input_.next_event(time_ + roundoff(time_)) - time_;
    if (std::isfinite(room) && room > 0.0) h = std::fmin(h, room);
    return h;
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
    const Eigen::Map<const YVector> y(NV_DATA_S(yy)), ydot(NV_DATA_S(yp));
    Eigen::Map<YVector> F(NV_DATA_S(rr));
    self.residual_to(double(t), y, ydot, F);
    return F.allFinite() ? 0 : 1; // 1: recoverable, IDA retries with a smaller step
  }

  static int jacobian(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector, SUNMatrix Jac,
                      void *user, N_Vector, N_Vector, N_Vector) {
    const Integrator &self = *static_cast<const Integrator *>(user);
    const Eigen::Map<const YVector> y(NV_DATA_S(yy)), ydot(NV_DATA_S(yp));
    // SUNDenseMatrix stores column-major, as Eigen does by default.
    Eigen::Map<YMatrix> J(SUNDenseMatrix_Data(Jac));
    self.iteration_matrix_to(double(t), y, ydot, double(cj), J);
    // Any NaN or inf entry makes the sum NaN or inf (a sum that overflows, entries ~1e306, is a
    // harmless false alarm: IDA retries with a smaller step). One vectorised reduction: the
    // entry-by-entry allFinite() cost more than the Jacobian itself (~2700 instructions).
    return std::isfinite(J.sum()) ? 0 : 1;
  }

  static int switching(sunrealtype t, N_Vector yy, N_Vector, sunrealtype *gout, void *user) {
    const Integrator &self = *static_cast<const Integrator *>(user);
    const Eigen::Map<const YVector> y(NV_DATA_S(yy));
    component::switching(self.input_, double(t), Vector7<double>(y.template segment<NQ>(IQ)),
                         Vector7<double>(y.template segment<NQ>(IV)), ComponentState(y.template tail<NZ>()),
                         gout);
    return 0;
  }

#if SUNDIALS_VERSION_MAJOR >= 7
  static void error_handler(int, const char *function, const char *, const char *msg, SUNErrCode, void *user,
                            SUNContext) {
    Integrator &self = *static_cast<Integrator *>(user);
    self.last_message_ = std::string("IDA/") + (function ? function : "?") + ": " + (msg ? msg : "");
  }
#else
  static void error_handler(int, const char *module, const char *function, char *msg, void *user) {
    Integrator &self = *static_cast<Integrator *>(user);
    self.last_message_ =
        std::string(module ? module : "IDA") + "/" + (function ? function : "?") + ": " + (msg ? msg : "");
  }
#endif

  Model model_;
  Input input_;
  Options opt_;
  // Declaration order = reverse destruction order: IDA memory first, the context last.
  ContextPtr ctx_;
  VectorPtr y_nv_, yp_nv_, id_nv_;
  MatrixPtr matrix_;
  LinearSolverPtr solver_;
  IdaPtr mem_;
  double time_ = 0.0;  ///< time of the values in y_, ydot_ [s]
  double t_int_ = 0.0; ///< IDA's own time [s] (ahead of time_ when interpolating)
  YVector y_ = YVector::Zero(), ydot_ = YVector::Zero();
  Stats done_; ///< counters of the segments before the last restart
  bool failed_ = false;
  bool fresh_ = true;      ///< no step since IDAInit / IDAReInit (check_first_step)
  double init_step_ = 0.0; ///< the first step set at the last restart [s] (0: IDA's own choice)
  std::string error_, last_message_;
  StepObserver observer_;
};

} // namespace detail
} // namespace ida
} // namespace ricimaf
