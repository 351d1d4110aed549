// ricimaf-sim: a subcommand's options built from its description (ricimaf/commands/command.hpp),
// and the sequence every run command shares once its inputs are loaded: the output opened, the
// progress line or heartbeat, the run, the report on standard error and the exit status.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>

#include "ricimaf/commands/command.hpp"
#include "ricimaf/run/loop.hpp"

#include "common.hpp"
#include "csv_sink.hpp"

namespace ricimaf {
namespace cli {

/// The options of a subcommand as the command line gave them: the values by name (the
/// description's defaults where an option was not given).
class Invocation {
public:
  explicit Invocation(const commands::CommandInfo &info) : info_(info), values_(info) {}
  Invocation(const Invocation &) = delete;
  Invocation &operator=(const Invocation &) = delete;

  const commands::CommandInfo &info() const { return info_; }
  const commands::OptionValues &values() const { return values_; }
  /// The path given to the file option `name` ("params", "output"; empty: not given).
  const std::string &file(const std::string &name) const { return values_.text(name); }
  /// The path of the command's input file (--scenario, --motion, --tracking).
  const std::string &input_file() const { return values_.text(info_.input); }
  bool quiet() const { return values_.flag("quiet"); }

  /// The tolerances of a run of `duration` [s] with rows every `output_step` [s] and a control
  /// period `period` [s] (`track`; 0: none): as given, and the default step budget
  /// (commands::default_step_budget(), the Python binding's too) when --max-steps was not given.
  /// `events`: the run's other stops of the integrator, counted as control periods (`drive`'s
  /// microstep boundaries, commands::microstep_events()).
  commands::Tolerances run_tolerances(double duration, double output_step, double period = 0.0,
                                      double events = 0.0) const {
    commands::Tolerances tol = commands::tolerances_of(values_);
    if (values_.given("max_steps")) {
      detail::g_default_step_budget = 0;
      return tol;
    }
    const double samples = (period > 0.0 ? std::floor(duration / period) : 0.0) + events;
    tol.max_steps =
        commands::default_step_budget(duration, run::OutputTimes(duration, output_step).count(), samples);
    detail::g_default_step_budget = tol.max_steps;
    detail::g_budget_duration = duration;
    detail::g_budget_period = period;
    return tol;
  }

  /// Adds the options of the description to `cmd` (every option is the command line's), bound to
  /// the values, in the description's order; registers the input files (register_input_file()).
  void add_options(CLI::App &cmd) {
    using commands::OptionKind;
    for (const commands::OptionInfo &o : info_.options) {
      commands::OptionValue &v = values_.at(o.name);
      CLI::Option *opt = nullptr;
      switch (o.kind) {
      case OptionKind::OutputFile:
        opt = add_output_option(cmd, v.text, o.flags, o.help);
        break;
      case OptionKind::InputFile:
        opt = cmd.add_option(o.flags, v.text, o.help);
        if (o.required) opt->required();
        opt->type_name(o.type_name);
        detail::input_files().emplace_back(o.flags, &v.text);
        break;
      case OptionKind::Choice:
        opt = cmd.add_option(o.flags, v.text, o.help)->check(CLI::IsMember(o.choices));
        break;
      case OptionKind::Real:
        opt = cmd.add_option(o.flags, v.real, o.help);
        break;
      case OptionKind::Integer:
        opt = cmd.add_option(o.flags, v.integer, o.help);
        break;
      case OptionKind::Count:
        opt = cmd.add_option(o.flags, v.count, o.help);
        break;
      case OptionKind::Flag:
        opt = cmd.add_flag(o.flags, o.negated ? raw_flags_[o.name] : v.flag, o.help);
        break;
      }
      if (o.kind != OptionKind::InputFile && o.kind != OptionKind::OutputFile && o.kind != OptionKind::Flag) {
        if (o.show_default) opt->capture_default_str();
        if (!o.type_name.empty()) opt->type_name(o.type_name);
      }
      if (!o.allowed.empty()) opt->check(range_validator(o));
      parsed_[o.name] = opt;
    }
  }

  /// After parsing: which options were given, the negated flags' values, the heartbeat period.
  void finish_parsing() {
    for (const auto &entry : parsed_) {
      commands::OptionValue &v = values_.at(entry.first);
      v.given = entry.second->count() > 0;
      const auto raw = raw_flags_.find(entry.first);
      if (raw != raw_flags_.end()) v.flag = !raw->second;
    }
    if (parsed_.count("heartbeat")) detail::g_heartbeat_seconds = values_.real("heartbeat");
  }

private:
  /// A check of an option's range by the command line itself (OptionInfo::allowed): a number in
  /// [min, max], else the option's `allowed` text.
  static CLI::Validator range_validator(const commands::OptionInfo &o) {
    const double lo = o.min, hi = o.max;
    const std::string allowed = o.allowed;
    return CLI::Validator(
        [lo, hi, allowed](std::string &s) {
          double v = 0.0;
          return CLI::detail::lexical_cast(s, v) && std::isfinite(v) && v >= lo && v <= hi ? std::string()
                                                                                           : allowed;
        },
        "", "range");
  }

  const commands::CommandInfo &info_;
  commands::OptionValues values_;
  std::map<std::string, bool> raw_flags_; // a negated flag's state: given or not
  std::map<std::string, CLI::Option *> parsed_;
};

/// Refuses an output that is one of the run's input files (the parameter, experiments, input and
/// log files). \throws BadInput.
inline void refuse_overwriting_inputs(const std::string &path, const char *option) {
  struct stat out {};
  if (path.empty() || ::stat(path.c_str(), &out) != 0) return;
  for (const auto &input : input_files()) {
    struct stat in {};
    if (::stat(input.second.c_str(), &in) == 0 && in.st_dev == out.st_dev && in.st_ino == out.st_ino)
      throw BadInput(std::string(option) + " '" + path + "' is the input file given as " + input.first +
                     " ('" + input.second + "'); refusing to overwrite an input");
  }
}

/// Writes `text` to `path`, or to standard output when `path` is empty. \throws BadInput when the
/// file cannot be opened, std::runtime_error when the write fails.
inline void write_text(const std::string &path, const std::string &text, const char *option) {
  if (path.empty()) {
    std::cout << text << std::flush;
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw BadInput(std::string("cannot open ") + option + " '" + path +
                   "' for writing: " + std::strerror(errno));
  out << text;
  out.flush();
  if (!out) throw std::runtime_error(std::string("cannot write ") + option + " '" + path + "'");
}

/// Adds the subcommand of `info` to `app` with its options; when it is the one parsed, `run`
/// (called with the Invocation) sets exit_code.
template <typename Run>
void add_command(CLI::App &app, const commands::CommandInfo &info, int &exit_code, Run run) {
  auto args = std::make_shared<Invocation>(info);
  CLI::App *cmd = app.add_subcommand(info.name, info.help);
  args->add_options(*cmd);
  cmd->callback([args, run, &exit_code] {
    args->finish_parsing();
    exit_code = run(static_cast<const Invocation &>(*args));
  });
}

/// The options `make()` returns, checked by the command's check(). \throws BadInput naming the
/// option as the command line spells it (bad_option()).
template <typename Make>
auto checked_options(Make make) {
  try {
    auto opt = make();
    commands::check(opt);
    return opt;
  } catch (const commands::OptionError &e) {
    throw bad_option(e);
  }
}

/// The end of every run command, once its inputs are loaded: opens the output (CsvSink, after
/// the inputs were read), shows progress, calls `run(sink, hooks)` (a run::RunResult), reports
/// on standard error and returns the exit status. `starting` names the run in the error for an
/// input the integrator refuses (std::invalid_argument: "cannot start the simulation: ...", exit
/// status 2); nullptr: such an error is not caught here. `more`: a line after the summary unless
/// quiet (e.g. the tracking figures).
template <typename Run>
int run_to_csv(const Invocation &a, const char *starting, Run &&run,
               const std::function<std::string()> &more = {}) {
  CsvSink sink(a.file("output"));
  Progress progress(a.quiet());
  run::RunResult result;
  if (starting == nullptr) {
    result = run(static_cast<run::RowSink &>(sink), progress.hooks());
  } else {
    try {
      result = run(static_cast<run::RowSink &>(sink), progress.hooks());
    } catch (const std::invalid_argument &e) {
      throw BadInput(std::string("cannot start ") + starting + ": " + e.what());
    }
  }
  const int code = report(result, progress, a.quiet());
  if (more && !a.quiet()) std::cerr << more() << '\n';
  return code;
}

} // namespace cli
} // namespace ricimaf
