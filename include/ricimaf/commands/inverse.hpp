/// \file inverse.hpp
/// \brief `inverse`: commanded wheel rates in (a motion), the torques the motion needs and the
///        floor forces out (docs/model.md section 11, docs/files.md). The command as a library function.
#pragma once

#include "ricimaf/commands/command.hpp"
#include "ricimaf/commands/options.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/loop.hpp"
#include "ricimaf/run/stepper_report.hpp"

namespace ricimaf {
namespace commands {

/// The settings of `inverse`.
struct InverseOptions {
  Tolerances tolerances; ///< rtol, atol, step cap
};

/// The description of `inverse` (command.hpp): the options of every run command; with a stepper
/// section the torque-need report.
inline const CommandInfo &inverse_command() {
  static const CommandInfo info = run_command(
      "inverse", "inverse dynamics: commanded wheel rates in (motion file), torques out", "motion",
      "motion file (YAML: duration, output_step, initial, wheel_rates)", {}, {Report::TorqueNeed});
  return info;
}

/// The options of `inverse` given in `v` (unchecked: check()).
inline InverseOptions inverse_options(const OptionValues &v) {
  InverseOptions opt;
  opt.tolerances = tolerances_of(v);
  return opt;
}

/// \throws OptionError for bad tolerances.
inline void check(const InverseOptions &opt) {
  check(opt.tolerances);
}

/// Integrates q along the motion (qdot = S(q) eta(t), the core's Dormand-Prince stopping at every
/// output time and breakpoint) and writes the standard columns with the inverse dynamics' tau and
/// lambda at each row (at a breakpoint, the slope of the segment that starts there). With a
/// stepper section (docs/model.md section 13) also torque_limit_r, torque_limit_l, and the result's
/// torque_need report says where the motion needs more torque than the motors give.
/// \throws OptionError for bad tolerances (before anything reaches the sink); what the sink throws.
inline run::RunResult inverse(const DriveModel &model, const run::Motion &motion, const InverseOptions &opt,
                              run::RowSink &sink, const run::RunHooks &hooks = {}) {
  check(opt);
  const run::OutputTimes times(motion.duration, motion.output_step);
  run::Recorder columns = run::standard_columns();
  run::SummaryBuilder summary(model, "inverse", false);
  run::InverseRunner runner(model, motion.owned_wheel_rate_profile(), motion.q0,
                            rk_options(opt.tolerances, false));
  if (!model.stepper().has_value()) return run::run_rows(runner, times, columns, sink, summary, hooks);
  const StepperPair motors(model);
  run::add_torque_limit_columns(columns, motors);
  run::TorqueNeedMonitor need(motors);
  run::RunResult result = run::run_rows(runner, times, columns, sink, summary, hooks,
                                        {[&need](const TrajectoryRow &r) { need.add(r); }});
  result.torque_need = need.result();
  return result;
}

} // namespace commands
} // namespace ricimaf
