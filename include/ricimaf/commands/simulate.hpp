/// \file simulate.hpp
/// \brief `simulate`: torques in (a scenario), motion out (INTERFACE.md), with either integrator.
///        The command as a library function: the CLI and the Python binding both call it.
#pragma once

#include <memory>
#include <string>
#include <utility>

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
  std::string failure() const { return "solver failure: " + sim_.error(); }
  TrajectoryRow row() const { return sim_.row(); }
  long steps() const { return sim_.stats().steps; }
  const ida::Simulator<Input> &simulator() const { return sim_; }

private:
  ida::Simulator<Input> sim_;
};

/// The settings of `simulate`.
struct SimulateOptions {
  Tolerances tolerances;
  IntegratorKind integrator = IntegratorKind::Ida;
  double alpha = 0.0; ///< ida: Baumgarte damping [1/s], >= 0 (MODEL.md section 8)
  bool interpolate =
      false;           ///< ida: rows interpolated between free steps (ida::Options::stop_at_outputs false)
  bool project = true; ///< ida: velocity projection after every step (ida::Options::project)
};

/// \throws OptionError for a tolerance out of range, alpha not finite or < 0, or an IDA-only
///         option with the rk integrator.
inline void check(const SimulateOptions &opt) {
  check(opt.tolerances);
  if (!(std::isfinite(opt.alpha) && opt.alpha >= 0.0))
    throw OptionError("alpha", run::summary_number(opt.alpha),
                      "the Baumgarte damping must be a finite number >= 0 (1/s)");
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
  ida::Options ida_opt;
  ida_opt.rtol = opt.tolerances.rtol;
  ida_opt.atol = opt.tolerances.atol;
  ida_opt.alpha = opt.alpha;
  ida_opt.max_steps = opt.tolerances.max_steps;
  ida_opt.stop_at_outputs = !opt.interpolate;
  ida_opt.project = opt.project;
  IdaRunner<run::OwnedTorqueProfile> runner(model, scenario.torque_input(), scenario.q0, scenario.eta0,
                                            ida_opt);
  return run::run_rows(runner, times, columns, sink, summary, hooks);
}

} // namespace commands
} // namespace ricimaf
