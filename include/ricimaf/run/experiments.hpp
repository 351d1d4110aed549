/// \file experiments.hpp
/// \brief What an identification starts from, as plain values (part of `ricimaf::run`, the host
///        layer): the parameters to fit with their bounds and scales, and the experiments, each an
///        input (a scenario for `simulate`, a motion for `drive`), a log and the noise of its
///        columns (docs/model.md section 16, docs/files.md "Identification: identify"). The loader
///        (ricimaf/io/experiments_yaml.hpp) fills them; a binding or a test may build them itself.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/memory_sink.hpp"

namespace ricimaf {
namespace run {

/// The command that reproduces an experiment.
enum class ExperimentCommand {
  Simulate, ///< torques in: the input is a Scenario (`simulate`, docs/model.md sections 7-8)
  Drive,    ///< step-rate command in: the input is a Motion (`drive`, docs/model.md section 13)
};

/// The word of an experiment command in a file ("simulate", "drive").
inline const char *experiment_command_name(ExperimentCommand c) {
  return c == ExperimentCommand::Simulate ? "simulate" : "drive";
}

/// One logged column used by the fit and its noise standard deviation.
struct LoggedColumn {
  std::string name;   ///< a trajectory column ("x", "psi", "theta_r", ...)
  double sigma = 1.0; ///< noise standard deviation, in the column's unit, > 0
};

/// One logged run.
struct Experiment {
  std::string name;                                        ///< its name (messages, the report)
  ExperimentCommand command = ExperimentCommand::Simulate; ///< simulate or drive
  Scenario scenario;                                       ///< the input when command is Simulate
  Motion motion;                                           ///< the input when command is Drive
  ColumnTable log;                ///< t [s] (strictly increasing, within the input's duration) and columns
  std::vector<LoggedColumn> used; ///< the columns compared, each present in `log`
  bool holdout = false;           ///< predicted, not fitted
  ///@{
  /// where the input and the log came from (messages only; may be empty)
  std::string input_path, log_path;
  ///@}

  /// The input's duration [s].
  double duration() const {
    return command == ExperimentCommand::Simulate ? scenario.duration : motion.duration;
  }
  /// The input's output step [s].
  double output_step() const {
    return command == ExperimentCommand::Simulate ? scenario.output_step : motion.output_step;
  }
};

/// One fitted parameter: its key and the box it must stay in.
struct FittedKey {
  std::string key; ///< a key of the parameter file, "inertia.chassis_mass"
  double lower = -std::numeric_limits<double>::infinity(); ///< in the key's unit
  double upper = std::numeric_limits<double>::infinity();  ///< the largest value allowed [the key's unit]
  /// the lower bound itself is not allowed (a parameter that must be > 0 with the default bound 0)
  bool lower_open = false;
  /// the scale of the key [its unit] used for the steps, the Jacobian's columns and the singular
  /// values; 0: |start|, or 1e-3 when the start is 0 (commands/identify.hpp)
  double scale = 0.0;
};

/// An identification problem without its start parameters.
struct Experiments {
  std::vector<FittedKey> fit;          ///< in the order of the file's `fit:`
  std::vector<Experiment> experiments; ///< in file order
};

} // namespace run
} // namespace ricimaf
