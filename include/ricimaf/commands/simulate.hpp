/// \file simulate.hpp
/// \brief `simulate`: torques in (a scenario), motion out (INTERFACE.md), with either integrator.
///        The command as a library function: the CLI and the Python binding both call it.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/commands/options.hpp"
#include "ricimaf/ida/simulator.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/loop.hpp"

namespace ricimaf {
namespace commands {

/// A runner (run/loop.hpp) on the IDA simulator.
template <typename Input>
class IdaRunner {
public:
  IdaRunner(const Model &model, Input input, const Vector7<double> &q0, const Vector2<double> &eta0,
            const ida::Options &opt)
      : sim_(model, std::move(input), q0, eta0, 0.0, opt) {}
  bool advance_to(double t) { return sim_.advance_to(t); }
  /// Reports every accepted IDA step (and a step ended at a sign change of a switching function).
  void observe_steps(run::StepObserver observer) {
    sim_.observe_steps([observer](double t_start, double t_end, const double *y) {
      observer(t_start, t_end, Eigen::Map<const Vector7<double>>(y + IQ),
               Vector2<double>(y[IV + coord::THETA_R], y[IV + coord::THETA_L]));
    });
  }
  std::string failure() const { return "solver failure: " + sim_.error(); }
  TrajectoryRow row() const { return sim_.row(); }
  long steps() const { return sim_.stats().steps; }
  const ida::Simulator<Input> &simulator() const { return sim_; }

private:
  ida::Simulator<Input> sim_;
};

/// The Baumgarte damping [1/s] the IDA runs use instead of the velocity projection where this
/// build has none (ida::kProjectionAvailable false) and the options left alpha at 0. 10 1/s damps
/// the drift of A v without stiffening the DAE: bench10 over 200 s at the default tolerances,
/// plain DAE: max |A v| 8.1e-7 m/s with alpha 0, 3.0e-8 with 10 (the same 21 404 steps), 7.9e-7
/// with 100 and 6.0e-8 with 1000 (1.6x and 15x the steps); docs/reliability.md.
constexpr double kFallbackAlpha = 10.0;

/// The IDA settings of a command: the tolerances and step cap, Baumgarte damping alpha [1/s], the
/// velocity projection when `project`, rows at step ends when `stop_at_outputs`. Where this build
/// has no projection and `project` asks for it: the plain DAE with alpha (kFallbackAlpha when 0),
/// and `notes` gets a line that says so and why.
inline ida::Options ida_options(const Tolerances &tol, double alpha, bool project, bool stop_at_outputs,
                                std::vector<std::string> &notes) {
  ida::Options o;
  o.rtol = tol.rtol;
  o.atol = tol.atol;
  o.alpha = alpha;
  o.max_steps = tol.max_steps;
  o.stop_at_outputs = stop_at_outputs;
  o.project = project && ida::kProjectionAvailable;
  if (project && !ida::kProjectionAvailable) {
    if (o.alpha == 0.0) o.alpha = kFallbackAlpha;
    notes.push_back("no velocity projection in this build: " + ida::projection_unavailable_reason() +
                    "; the IDA path integrates the plain DAE of MODEL.md section 8 with Baumgarte damping "
                    "alpha = " +
                    run::summary_number(o.alpha) + " 1/s, so constraint_residual drifts (docs/ida.md)");
  }
  return o;
}

/// The settings of `simulate`.
struct SimulateOptions {
  Tolerances tolerances;
  IntegratorKind integrator = IntegratorKind::Ida;
  double alpha = 0.0; ///< ida: Baumgarte damping [1/s], 0 <= alpha <= kMaxAlpha (MODEL.md section 8)
  bool interpolate =
      false;           ///< ida: rows interpolated between free steps (ida::Options::stop_at_outputs false)
  bool project = true; ///< ida: velocity projection after every step (ida::Options::project)
};

/// The largest Baumgarte damping check() allows [1/s]: a constraint error decays as exp(-alpha t),
/// so beyond the inverse of the smallest useful step (IDA's steps here are 1e-4 to 1e-2 s) alpha
/// only stiffens the DAE: from 1e9 IDA fails on bench10, at 1e100 it ran for ever
/// (docs/reliability.md, "Bounds").
constexpr double kMaxAlpha = 1e6;

/// \throws OptionError for a tolerance out of range, alpha not within [0, kMaxAlpha], or an
///         IDA-only option with the rk integrator.
inline void check(const SimulateOptions &opt) {
  check(opt.tolerances);
  if (!(std::isfinite(opt.alpha) && opt.alpha >= 0.0 && opt.alpha <= kMaxAlpha))
    throw OptionError(
        "alpha", run::summary_number(opt.alpha),
        "the Baumgarte damping must be a number from 0 to 1e+06 (1/s; larger only makes the DAE "
        "stiffer)");
  if (opt.integrator == IntegratorKind::Rk) {
    if (opt.alpha != 0.0)
      throw OptionError("alpha", run::summary_number(opt.alpha),
                        "applies to the ida integrator only (the rk path has no constraint drift)");
    if (opt.interpolate || !opt.project)
      throw OptionError(opt.interpolate ? "interpolate" : "no_projection", "true",
                        "applies to the ida integrator only (the rk path always interpolates its dense "
                        "output and has no constraint drift)");
  }
}

/// Runs a scenario with the torques as the input (MODEL.md sections 7-8): the standard columns
/// (INTERFACE.md: the fixed and the load columns) into `sink`, the power balance checked on
/// every row. \throws OptionError for bad options and std::invalid_argument for inputs the
/// integrator refuses, both before anything reaches the sink; what the sink throws.
inline run::RunResult simulate(const Model &model, const run::Scenario &scenario, const SimulateOptions &opt,
                               run::RowSink &sink, const run::RunHooks &hooks = {}) {
  check(opt);
  const run::OutputTimes times(scenario.duration, scenario.output_step);
  const run::Recorder columns = run::standard_columns();
  run::SummaryBuilder summary(model, "simulate", true);
  if (opt.integrator == IntegratorKind::Rk) {
    // free steps, rows from the 4th-order continuous extension
    run::RkRunner<run::OwnedTorqueProfile> runner(model, scenario.torque_input(), scenario.q0, scenario.eta0,
                                                  rk_options(opt.tolerances, true));
    return run::run_rows(runner, times, columns, sink, summary, hooks);
  }
  std::vector<std::string> notes;
  const ida::Options ida_opt = ida_options(opt.tolerances, opt.alpha, opt.project, !opt.interpolate, notes);
  IdaRunner<run::OwnedTorqueProfile> runner(model, scenario.torque_input(), scenario.q0, scenario.eta0,
                                            ida_opt);
  run::RunResult result = run::run_rows(runner, times, columns, sink, summary, hooks);
  result.notes = notes;
  return result;
}

} // namespace commands
} // namespace ricimaf
