/// \file simulate.hpp
/// \brief `simulate`: torques in (a scenario), motion out (docs/files.md), with either integrator.
///        The command as a library function: the CLI and the Python binding both call it.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/commands/command.hpp"
#include "ricimaf/commands/options.hpp"
#include "ricimaf/commands/runner.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/loop.hpp"

namespace ricimaf {
namespace commands {

/// The settings of `simulate`.
struct SimulateOptions {
  Tolerances tolerances; ///< rtol, atol, step cap
  /// IDA on the DAE or the core's Dormand-Prince on the reduced ODE.
  IntegratorKind integrator = IntegratorKind::Ida;
  double alpha = 0.0; ///< ida: Baumgarte damping [1/s], 0 <= alpha <= kMaxAlpha (docs/model.md section 8)
  /// Ida: rows interpolated between free steps (ida::Options::stop_at_outputs false).
  bool interpolate = false;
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

/// The description of `simulate` (command.hpp): the options of every run command, then the IDA
/// path's own (interpolate, project, alpha) and the integrator.
inline const CommandInfo &simulate_command() {
  static const CommandInfo info = run_command(
      "simulate", "forward dynamics: torques in (scenario file), motion out", "scenario",
      "scenario file (YAML: duration, output_step, initial, torque)",
      {flag_option("interpolate", "--interpolate",
                   "ida: interpolate the rows between free steps instead of ending a step at every "
                   "output time (about 2x faster; rows less consistent, docs/ida.md)"),
       flag_option("project", "--no-projection",
                   "ida: integrate the plain index-1 DAE, without projecting the velocities onto the "
                   "constraints after each step (A v then drifts; docs/ida.md)",
                   true),
       integrator_option(kIntegratorHelp),
       real_option("alpha", "A", "1/s", 0.0, 0.0, kMaxAlpha,
                   "Baumgarte damping of the velocity constraint [1/s] (0 to 1e6)")},
      {});
  return info;
}

/// The options of `simulate` given in `v` (unchecked: check()).
/// \throws OptionError for an integrator other than ida and rk.
inline SimulateOptions simulate_options(const OptionValues &v) {
  SimulateOptions opt = integrated_options<SimulateOptions>(v);
  opt.alpha = v.real("alpha");
  opt.interpolate = v.flag("interpolate");
  opt.project = v.flag("project");
  return opt;
}

/// Runs a scenario with the torques as the input (docs/model.md sections 7-8): the standard columns
/// (docs/files.md: the fixed and the load columns) into `sink`, the power balance checked on
/// every row. \throws OptionError for bad options and std::invalid_argument for inputs the
/// integrator refuses, both before anything reaches the sink; what the sink throws.
inline run::RunResult simulate(const Model &model, const run::Scenario &scenario, const SimulateOptions &opt,
                               run::RowSink &sink, const run::RunHooks &hooks = {}) {
  check(opt);
  const run::OutputTimes times(scenario.duration, scenario.output_step);
  const run::Recorder columns = run::standard_columns();
  run::SummaryBuilder summary(model, "simulate", true);
  // rk: free steps, rows from the 4th-order continuous extension
  const Integration how = integration(opt.integrator, rk_options(opt.tolerances, true), opt.tolerances,
                                      opt.alpha, opt.project, !opt.interpolate);
  run::RunResult result =
      with_runner(model, scenario.torque_input(), scenario.q0, scenario.eta0, how,
                  [&](auto &runner) { return run::run_rows(runner, times, columns, sink, summary, hooks); });
  result.notes = how.notes;
  return result;
}

} // namespace commands
} // namespace ricimaf
