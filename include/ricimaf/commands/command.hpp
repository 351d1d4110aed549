/// \file command.hpp
/// \brief One description per command (part of `ricimaf::commands`): its options with their
///        kind, default, bounds, unit and help text, where each exists (the command line,
///        Python or both), and the reports its result carries. The command line builds its
///        options and --help from it (src/cli/), the Python binding its keyword arguments
///        (python/src/runs.cpp, exported as `ricimaf._core.commands()`; python/tests check the
///        Python signatures against it). The values given travel as OptionValues, by name; each
///        command's header turns them into its typed options (e.g. simulate_options()).
#pragma once

#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/commands/bounds.hpp"
#include "ricimaf/commands/options.hpp"

namespace ricimaf {
namespace commands {

/// What kind of value an option takes.
enum class OptionKind {
  InputFile,  ///< a file the run reads (a path; the output must not be it)
  OutputFile, ///< the file the rows go to (a path; empty: standard output)
  Choice,     ///< one word of OptionInfo::choices
  Real,       ///< a double
  Integer,    ///< a long
  Count,      ///< an int (a grid size)
  Flag,       ///< true or false
};

/// Where an option exists (every option is the command line's).
enum class OptionScope {
  Everywhere, ///< the command line and Python (a keyword argument; files: a positional one)
  Cli,        ///< the command line only (output, progress and the like)
};

/// One option of a command.
struct OptionInfo {
  std::string name;                   ///< the library and Python name ("rtol", "max_steps", "project")
  OptionKind kind = OptionKind::Real; ///< what kind of value it takes
  OptionScope scope = OptionScope::Everywhere; ///< where it exists (the command line only, or Python too)
  std::string flags;                ///< the command line's names, CLI11 style ("--rtol", "--output,-o")
  std::string type_name;            ///< the placeholder in --help ("R", "N", "FILE"); empty: CLI11's own
  std::string unit;                 ///< the unit of the value ("1", "1/s", "m, rad, m/s, rad/s"); empty: none
  std::string help;                 ///< the help text of --help and of the docs
  double default_value = 0.0;       ///< Real, Integer, Count; Flag: 1 true, 0 false
  std::string default_text;         ///< Choice: the default word; files: "" (none)
  std::vector<std::string> choices; ///< Choice: the words allowed
  ///@{
  /// the range allowed [min, max] (Real, Integer, Count), as the command's check() enforces it
  double min = -std::numeric_limits<double>::infinity(), max = std::numeric_limits<double>::infinity();
  ///@}
  /// where the command line itself checks the range (an option of the command line only): what
  /// its error says after the option's name; empty: checked by the command (check()) or not at all
  std::string allowed;
  bool show_default = true; ///< --help shows the default
  /// Integer: when the option is not given, the run computes its value (max_steps: the default
  /// step budget of the run, default_step_budget()) rather than taking default_value; Python's
  /// default is then None
  bool run_default = false;
  bool required = false; ///< files: the command line needs it
  /// Flag: the command-line flag sets the option to false (--no-projection for project = false)
  bool negated = false;
};

/// The reports a command's result carries besides the base summary (run::RunSummary).
enum class Report {
  Stepper,    ///< the motors' pole slips, lost steps and margins (run::StepperReport)
  TorqueNeed, ///< where the motion needs more torque than the motors give (run::TorqueNeedReport)
  Tracking,   ///< the tracking figures (TrackingReport)
  Electrical, ///< the motors' currents and energies with a current/voltage driver (run::ElectricalReport)
};

/// The name of a report, as the Python summary's field calls it.
inline const char *report_name(Report r) {
  return r == Report::Stepper      ? "stepper"
         : r == Report::TorqueNeed ? "torque_need"
         : r == Report::Electrical ? "electrical"
                                   : "tracking";
}

/// The description of a command.
struct CommandInfo {
  std::string name;   ///< "simulate", "inverse", "drive", "pullout", "track"
  std::string help;   ///< one line, as the command line's help lists it
  std::string input;  ///< the name of its input option ("scenario", "motion", "tracking"); "" none
  bool python = true; ///< a Python function of the same name runs it (ricimaf.NAME)
  std::vector<OptionInfo> options; ///< in the order --help lists them
  std::vector<Report> reports;     ///< besides the base summary (some only for some inputs)

  /// The option called `name`. \throws std::out_of_range when there is none.
  const OptionInfo &option(const std::string &option_name) const {
    for (const OptionInfo &o : options)
      if (o.name == option_name) return o;
    throw std::out_of_range(name + " has no option " + option_name);
  }
};

/// The value of one option (the member of its kind; `given`: set by the caller rather than the
/// default).
struct OptionValue {
  double real = 0.0;  ///< a Real option's value
  long integer = 0;   ///< an Integer option's value
  int count = 0;      ///< a Count option's value
  bool flag = false;  ///< a Flag option's value
  std::string text;   ///< Choice, files
  bool given = false; ///< whether the caller set it (else the default)
};

/// The values of a command's options by name, starting from the description's defaults.
class OptionValues {
public:
  /// The description's defaults for every option of `info`.
  explicit OptionValues(const CommandInfo &info) {
    for (const OptionInfo &o : info.options) {
      OptionValue &v = values_[o.name];
      v.real = o.default_value;
      v.integer = long(o.default_value);
      v.count = int(o.default_value);
      v.flag = o.default_value != 0.0;
      v.text = o.default_text;
    }
  }
  /// The value of `name`, to set. \throws std::out_of_range for a name the command does not have.
  OptionValue &at(const std::string &name) { return values_.at(name); }
  /// The value of `name`. \throws std::out_of_range for a name the command does not have.
  const OptionValue &at(const std::string &name) const { return values_.at(name); }
  /// The Real value of `name`.
  double real(const std::string &name) const { return at(name).real; }
  /// The Integer value of `name`.
  long integer(const std::string &name) const { return at(name).integer; }
  /// The Count value of `name`.
  int count(const std::string &name) const { return at(name).count; }
  /// The Flag value of `name`.
  bool flag(const std::string &name) const { return at(name).flag; }
  /// The text of `name` (a Choice's word, a file's path).
  const std::string &text(const std::string &name) const { return at(name).text; }
  /// Whether `name` was given.
  bool given(const std::string &name) const { return at(name).given; }

private:
  std::map<std::string, OptionValue> values_; // nodes stay put: the command line binds to them
};

// --- the options several commands share ----------------------------------------------------

/// A file option (`flags` "--<name>" on the command line).
inline OptionInfo file_option(std::string name, OptionKind kind, std::string help) {
  OptionInfo o;
  o.flags = "--" + name;
  o.name = std::move(name);
  o.kind = kind;
  o.type_name = "FILE";
  o.help = std::move(help);
  o.show_default = false;
  o.required = kind == OptionKind::InputFile;
  return o;
}

/// --params: the robot's parameter file.
inline OptionInfo params_option(std::string help = "parameter file (YAML, docs/model.md section 3 keys)") {
  return file_option("params", OptionKind::InputFile, std::move(help));
}

/// --output, -o: where the rows go (the command line only).
inline OptionInfo output_option() {
  OptionInfo o =
      file_option("output", OptionKind::OutputFile, "write the CSV to FILE instead of standard output");
  o.flags = "--output,-o";
  o.scope = OptionScope::Cli;
  return o;
}

/// --integrator: ida or rk (IntegratorKind), with `help`.
inline OptionInfo integrator_option(std::string help) {
  OptionInfo o;
  o.name = "integrator";
  o.kind = OptionKind::Choice;
  o.flags = "--integrator";
  o.help = std::move(help);
  o.default_text = "ida";
  o.choices = {"ida", "rk"};
  return o;
}

/// The help text of --integrator for the commands that run the DAE or the reduced ODE.
constexpr const char *kIntegratorHelp = "ida: SUNDIALS IDA on the 19-unknown DAE (the reference path); rk: "
                                        "Dormand-Prince 5(4) on the reduced 9-state ODE (faster)";

/// A real option with its range, unit and help text.
inline OptionInfo real_option(std::string name, std::string type_name, std::string unit, double default_value,
                              double min, double max, std::string help) {
  OptionInfo o;
  o.flags = "--" + name;
  for (char &c : o.flags)
    if (c == '_') c = '-';
  o.name = std::move(name);
  o.kind = OptionKind::Real;
  o.type_name = std::move(type_name);
  o.unit = std::move(unit);
  o.default_value = default_value;
  o.min = min;
  o.max = max;
  o.help = std::move(help);
  return o;
}

/// A flag (default false unless `negated`: then the option defaults to true and the flag `flags`
/// sets it false).
inline OptionInfo flag_option(std::string name, std::string flags, std::string help, bool negated = false) {
  OptionInfo o;
  o.name = std::move(name);
  o.kind = OptionKind::Flag;
  o.flags = std::move(flags);
  o.help = std::move(help);
  o.default_value = negated ? 1.0 : 0.0;
  o.negated = negated;
  o.show_default = false;
  return o;
}

/// --quiet, -q (the command line only).
inline OptionInfo quiet_option(std::string help = "no progress, heartbeat or summary on standard error") {
  OptionInfo o = flag_option("quiet", "--quiet,-q", std::move(help));
  o.scope = OptionScope::Cli;
  return o;
}

/// The options of a command that integrates an input file over time, in the order --help lists
/// them: --params, the input (`input`: its name, `input_help`), --rtol, --atol, --output,
/// --max-steps, --heartbeat, --quiet. Bounds: Tolerances, check().
inline std::vector<OptionInfo> run_options(const std::string &input, std::string input_help) {
  std::vector<OptionInfo> o;
  o.push_back(params_option());
  o.push_back(file_option(input, OptionKind::InputFile, std::move(input_help)));
  const Tolerances defaults;
  o.push_back(real_option("rtol", "R", "1", defaults.rtol, kMinRtol, kMaxRtol,
                          "relative tolerance of the integrator (" + tolerance_range("rtol") + ")"));
  o.push_back(real_option("atol", "A", "m, rad, m/s, rad/s", defaults.atol, kMinAtol, kMaxAtol,
                          "absolute tolerance of the integrator (" + tolerance_range("atol") + ")"));
  o.push_back(output_option());
  OptionInfo steps = real_option(
      "max_steps", "N", "1", double(defaults.max_steps), 0.0, double(std::numeric_limits<long>::max()),
      "stop with a solver failure after N integrator steps (0: no cap; default: " + step_budget_rule() +
          ", track: + 10 per control period)");
  steps.kind = OptionKind::Integer;
  steps.show_default = false; // the default is a budget (bounds.hpp), the run's own
  steps.run_default = true;
  o.push_back(steps);
  OptionInfo heartbeat =
      real_option("heartbeat", "S", "s", 60.0, 0.0, std::numeric_limits<double>::infinity(),
                  "when standard error is not a terminal, a progress line there every S seconds (0: none)");
  heartbeat.scope = OptionScope::Cli;
  heartbeat.allowed = "must be a number of seconds >= 0 (0: no heartbeat)";
  o.push_back(heartbeat);
  o.push_back(quiet_option());
  return o;
}

/// The description of a command that integrates an input file over time: run_options(input,
/// input_help), then the command's own options `own`; the reports beyond the base summary.
inline CommandInfo run_command(std::string name, std::string help, const std::string &input,
                               std::string input_help, const std::vector<OptionInfo> &own,
                               std::vector<Report> reports) {
  CommandInfo c;
  c.name = std::move(name);
  c.help = std::move(help);
  c.input = input;
  c.options = run_options(input, std::move(input_help));
  c.options.insert(c.options.end(), own.begin(), own.end());
  c.reports = std::move(reports);
  return c;
}

/// The tolerances given in `v` (rtol, atol, max_steps).
inline Tolerances tolerances_of(const OptionValues &v) {
  Tolerances t;
  t.rtol = v.real("rtol");
  t.atol = v.real("atol");
  t.max_steps = v.integer("max_steps");
  return t;
}

/// The integrator given in `v`. \throws OptionError for a word other than ida and rk.
inline IntegratorKind integrator_of(const OptionValues &v) {
  const std::string &word = v.text("integrator");
  if (word == "ida") return IntegratorKind::Ida;
  if (word == "rk") return IntegratorKind::Rk;
  throw OptionError("integrator", "'" + word + "'", "must be 'ida' or 'rk'");
}

/// Options of type O (a struct with `tolerances` and `integrator`) with those given in `v`, its
/// other members at their defaults. \throws OptionError for an integrator other than ida and rk.
template <typename O>
O integrated_options(const OptionValues &v) {
  O opt;
  opt.tolerances = tolerances_of(v);
  opt.integrator = integrator_of(v);
  return opt;
}

} // namespace commands
} // namespace ricimaf
