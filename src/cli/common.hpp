// ricimaf-sim: what the subcommands share: exit codes, the bad-input error, the common options,
// the progress line and the end-of-run report. Files, terminals and exit codes live only in
// src/cli/; the commands themselves are library functions (ricimaf/commands/).
#pragma once

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "ricimaf/commands/options.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/run/loop.hpp"

namespace ricimaf {
namespace cli {

enum ExitCode : int { kOk = 0, kSolverFailure = 1, kBadInput = 2 };

/// A bad command-line option or input, reported with exit status 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Formats a number for messages (6 significant digits).
inline std::string num(double v) {
  return run::summary_number(v);
}

/// Options every subcommand has.
struct Common {
  std::string params_file;
  std::string input_file; // scenario or motion
  std::string output_file;
  commands::Tolerances tolerances;
  bool quiet = false;
};

/// Adds --params, the input option, --rtol, --atol, --output, --max-steps and --quiet to `cmd`.
inline void add_common(CLI::App &cmd, Common &c, const char *input_flag, const char *input_help) {
  cmd.add_option("--params", c.params_file, "parameter file (YAML, MODEL.md section 3 keys)")
      ->required()
      ->type_name("FILE");
  cmd.add_option(input_flag, c.input_file, input_help)->required()->type_name("FILE");
  cmd.add_option("--rtol", c.tolerances.rtol, "relative tolerance of the integrator (> 0)")
      ->capture_default_str()
      ->type_name("R");
  cmd.add_option("--atol", c.tolerances.atol, "absolute tolerance of the integrator (> 0)")
      ->capture_default_str()
      ->type_name("A");
  cmd.add_option("--output,-o", c.output_file, "write the CSV to FILE instead of standard output")
      ->type_name("FILE");
  cmd.add_option("--max-steps", c.tolerances.max_steps,
                 "stop with a solver failure after N integrator steps (0: no cap)")
      ->type_name("N");
  cmd.add_flag("--quiet,-q", c.quiet, "no progress and no summary on standard error");
}

/// The command-line spelling of a library option name: "max_steps" -> "--max-steps".
inline std::string flag_of(const std::string &option) {
  std::string f = "--" + option;
  for (char &ch : f)
    if (ch == '_') ch = '-';
  return f;
}

/// A commands::OptionError as the command line says it: "--rtol 0: ...".
inline BadInput bad_option(const commands::OptionError &e) {
  return BadInput(flag_of(e.option()) + " " + e.value() + ": " + e.allowed());
}

/// Loads a parameter file that must have a stepper: section (`drive`, `pullout`).
/// \throws io::InputError as the loader does, and BadInput naming the file when the section is missing.
inline Params load_stepper_params(const std::string &path, const char *command) {
  const Params p = io::load_params_file(path);
  if (!p.has_stepper)
    throw BadInput(
        path + ": no stepper: section; ricimaf-sim " + command +
        " needs one (MODEL.md section 13: rotor_teeth, holding_torque, rated_current, "
        "phase_resistance, phase_inductance, detent_torque, damping, run_current, supply_voltage)");
  return p;
}

/// Progress on standard error, only when it is a terminal and not --quiet; at most 10 updates/s.
class Progress {
public:
  explicit Progress(bool quiet) : on_(!quiet && isatty(STDERR_FILENO) != 0) {}
  ~Progress() { clear(); }
  void update(double t, double duration) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\r  t = %.4g / %.4g s (%3.0f%%)", t, duration, 100.0 * t / duration);
    std::fflush(stderr);
  }
  void clear() {
    if (on_ && shown_) std::fprintf(stderr, "\r%40s\r", "");
    shown_ = false;
  }
  /// The hooks of a run that update this line.
  run::RunHooks hooks() {
    run::RunHooks h;
    if (on_) h.progress = [this](double t, double duration) { update(t, duration); };
    return h;
  }

private:
  bool on_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_;
};

/// Reports a finished run on standard error (the failure, then the summary unless quiet) and
/// returns its exit status.
inline int report(const run::RunResult &result, Progress &progress, bool quiet) {
  progress.clear();
  if (!result.ok())
    std::cerr << "ricimaf-sim: error: " << result.error << "; " << result.summary.rows << " rows written\n";
  if (!quiet) std::cerr << run::result_text(result) << '\n';
  return result.ok() ? kOk : kSolverFailure;
}

} // namespace cli
} // namespace ricimaf
