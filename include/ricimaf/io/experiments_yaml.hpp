/// \file experiments_yaml.hpp
/// \brief The experiments file of `identify` (docs/files.md "Identification: identify", docs/model.md
///        section 16): the keys to fit, their bounds, and the experiments with their inputs, logs and
///        noise, read into the plain values of ricimaf/run/experiments.hpp with every input and log
///        loaded and checked. Part of `ricimaf::io`.
///
/// Every problem is an InputError naming file:line:col (the experiments file's, the log's line, or
/// the input file's own message), the key, the value and what is allowed.
#pragma once

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/drive_params.hpp"
#include "ricimaf/io/csv.hpp"
#include "ricimaf/io/csv_table.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/io/schema.hpp"
#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/run/experiments.hpp"
#include "ricimaf/run/recorder.hpp"

namespace ricimaf {
namespace io {

/// The columns a log may have, per command (t besides): by default the 29 columns of `simulate`
/// (run::standard_columns()) for both; `identify` passes the stepper columns for `drive` too
/// (commands::identify_log_columns()).
struct LogColumnSets {
  /// The columns a `simulate` experiment's log may have.
  std::vector<run::ColumnInfo> simulate = run::standard_columns().info();
  /// The columns a `drive` experiment's log may have.
  std::vector<run::ColumnInfo> drive = run::standard_columns().info();
};

namespace detail {

/// "geometry.wheel_radius, ..." of the keys `fit` may name: every real-valued key of the
/// parameter file (robot and stepper; not the integers rotor_teeth and microsteps, nor driver).
inline std::vector<ParamSlot> fittable_slots(DriveParams &probe, Stepper &probe_stepper) {
  std::vector<ParamSlot> out;
  for (ParamSlot &s : param_slots(probe.robot, probe_stepper))
    if (s.value != nullptr) out.push_back(s);
  return out;
}

inline std::string fittable_names(const std::vector<ParamSlot> &slots) {
  std::string out;
  for (const ParamSlot &s : slots)
    out += (out.empty() ? "" : ", ") + s.full;
  return out;
}

/// The default bounds of a key: its range (Positive: (0, inf), NonNegative: [0, inf), Finite:
/// (-inf, inf)).
inline run::FittedKey default_bounds(const ParamSlot &s) {
  run::FittedKey k;
  k.key = s.full;
  if (s.range == Range::Positive || s.range == Range::NonNegative) k.lower = 0.0;
  k.lower_open = s.range == Range::Positive;
  return k;
}

/// A path of the experiments file, relative to its directory unless absolute.
inline std::string relative_to(const std::string &base_dir, const std::string &path) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / p).string();
}

/// A plain non-empty string value (a name, a path).
inline std::string read_name(const YAML::Node &node, const std::string &source, const std::string &key,
                             const std::string &allowed) {
  if (!node.IsScalar() || node.Scalar().empty())
    throw InputError(where(source, node) + ": " + key + " = " + show(node) + " is " + kind(node) +
                     "; expected " + allowed);
  return node.Scalar();
}

/// The keys of an experiment entry.
constexpr const char *kExperimentKeys = "name, command, input, log, sigma, holdout";

/// Reads one entry of `experiments:` and loads its input and log.
inline run::Experiment read_experiment(const YAML::Node &entry, const std::string &source,
                                       const std::string &prefix, const std::string &base_dir,
                                       const LogColumnSets &columns) {
  if (!entry.IsMap())
    throw InputError(where(source, entry) + ": " + prefix + " = " + show(entry) + " is " + kind(entry) +
                     "; expected a mapping of the keys " + kExperimentKeys);
  run::Experiment e;
  KeySet seen;
  YAML::Node sigma_node, input_node;
  for (const auto &kv : entry) {
    const std::string key = key_text(kv.first, source);
    const std::string at = where(source, kv.first);
    const std::string full = prefix + "." + key;
    const YAML::Node &value = kv.second;
    if (key == "name") {
      seen.add(key, full, at);
      e.name = read_name(value, source, full, "a name (a non-empty string)");
    } else if (key == "command") {
      seen.add(key, full, at);
      const std::string word = read_name(value, source, full, "simulate or drive");
      if (word == "simulate")
        e.command = run::ExperimentCommand::Simulate;
      else if (word == "drive")
        e.command = run::ExperimentCommand::Drive;
      else
        throw InputError(where(source, value) + ": " + full + " = " + show(value) +
                         " is not allowed; allowed: simulate (a scenario file: torques in) or drive (a "
                         "motion file: the steppers' step-rate command)");
    } else if (key == "input") {
      seen.add(key, full, at);
      input_node = value;
      e.input_path =
          relative_to(base_dir, read_name(value, source, full, "a file name (scenario or motion)"));
    } else if (key == "log") {
      seen.add(key, full, at);
      e.log_path = relative_to(base_dir, read_name(value, source, full, "a file name (a CSV log)"));
    } else if (key == "sigma") {
      seen.add(key, full, at);
      sigma_node = value;
    } else if (key == "holdout") {
      seen.add(key, full, at);
      bool h = false;
      if (!value.IsScalar() || !YAML::convert<bool>::decode(value, h))
        throw InputError(where(source, value) + ": " + full + " = " + show(value) + " is " + kind(value) +
                         "; allowed: true (predicted, not fitted) or false");
      e.holdout = h;
    } else {
      throw unknown_key(at, full, "an experiment", kExperimentKeys);
    }
  }
  const std::string missing = missing_keys(seen, {"name", "command", "input", "log", "sigma"});
  if (!missing.empty())
    throw InputError(where(source, entry) + ": " + prefix + " lacks the required key(s) " + missing +
                     " (the keys of an experiment are " + kExperimentKeys + "; holdout is optional)");
  // the input, by its own loader (its messages name its file)
  double duration = 0.0;
  try {
    if (e.command == run::ExperimentCommand::Simulate) {
      e.scenario = load_scenario_file(e.input_path);
      duration = e.scenario.duration;
    } else {
      e.motion = load_motion_file(e.input_path);
      duration = e.motion.duration;
    }
  } catch (const InputError &err) {
    throw InputError(std::string(err.what()) + " (" + where(source, input_node) + ": " + prefix +
                     ".input of a " + run::experiment_command_name(e.command) + " experiment: a " +
                     (e.command == run::ExperimentCommand::Simulate ? "scenario" : "motion") + " file)");
  }
  // sigma: a mapping of log columns to numbers > 0
  const std::string sigma_key = prefix + ".sigma";
  if (!sigma_node.IsMap() || sigma_node.size() == 0)
    throw InputError(where(source, sigma_node) + ": " + sigma_key + " = " + show(sigma_node) + " is " +
                     kind(sigma_node) +
                     "; expected a mapping of at least one logged column to its noise standard deviation "
                     "(a finite number > 0, in the column's unit), e.g. {x: 0.002, psi: 0.01}");
  const std::vector<run::ColumnInfo> &known =
      e.command == run::ExperimentCommand::Simulate ? columns.simulate : columns.drive;
  std::vector<YAML::Node> sigma_keys;
  KeySet seen_sigma;
  for (const auto &kv : sigma_node) {
    const std::string name = key_text(kv.first, source);
    const std::string at = where(source, kv.first);
    const std::string full = sigma_key + "." + name;
    bool is_known = false;
    std::string unit;
    for (const run::ColumnInfo &c : known)
      if (c.name == name && name != "t") is_known = true, unit = c.unit;
    if (!is_known) {
      std::string names;
      for (const run::ColumnInfo &c : known)
        if (c.name != "t") names += (names.empty() ? "" : ", ") + c.name;
      throw InputError(at + ": " + full + ": " + cut(name) + " is not a trajectory column of `" +
                       run::experiment_command_name(e.command) + "`; allowed: " + names);
    }
    seen_sigma.add(name, full, at);
    const std::string allowed = "a finite number > 0 (the noise standard deviation, " + unit + ")";
    const double s = read_finite(kv.second, source, full, allowed);
    if (!(s > 0.0))
      throw InputError(where(source, kv.second) + ": " + full + " = " + show(kv.second) +
                       " is out of range; allowed: " + allowed);
    e.used.push_back({name, s});
    sigma_keys.push_back(kv.first);
  }
  // the log: t and trajectory columns only
  CsvTable log = load_log(e.log_path, known);
  for (std::size_t k = 0; k < e.used.size(); ++k)
    if (log.table.index(e.used[k].name) < 0)
      throw InputError(where(source, sigma_keys[k]) + ": " + sigma_key + "." + e.used[k].name + ": the log " +
                       e.log_path + " has no column " + e.used[k].name +
                       " (its columns: " + joined(log.table.names(), ", ") + ")");
  const double *t = log.table.column("t");
  // OutputTimes' tolerance: a time within 1e-9 of an output step of the duration is at the duration
  const double slack =
      run::OutputTimes::kRelTol *
      (e.command == run::ExperimentCommand::Simulate ? e.scenario.output_step : e.motion.output_step);
  for (std::size_t r = 0; r < log.table.rows(); ++r) {
    if (t[r] < 0.0 || t[r] > duration + slack)
      throw InputError(e.log_path + ":" + std::to_string(log.lines[r]) + ": t = " + format_number(t[r]) +
                       " is outside the input's duration; allowed: 0 <= t <= " + format_number(duration) +
                       " s (duration of " + e.input_path + ", " + prefix + ")");
  }
  e.log = std::move(log.table);
  return e;
}

} // namespace detail

/// The keys of an experiments file.
constexpr const char *kExperimentsFileKeys = "fit, bounds, scales, experiments";

/// Parses an experiments file's text (docs/files.md "Identification: identify") and loads every
/// experiment's input (detail: load_scenario_file, load_motion_file) and log (load_log with the
/// columns `columns` of its command). Relative paths are taken from `base_dir`.
/// \throws InputError for malformed YAML, an unknown or repeated key, a `fit` that is not a
///         non-empty list of distinct real-valued parameter-file keys, a bound that is not
///         [lower, upper] with lower < upper inside the key's range or names a key not fitted, a
///         scale that is not > 0, no experiment or none that is fitted, an experiment without
///         name, command, input, log or sigma, two experiments of one name, a command other than
///         simulate and drive, a sigma column that is not a trajectory column of the command or not
///         in the log, a sigma <= 0, a log column that is not a trajectory column, log times not
///         strictly increasing or outside [0, duration] of the input; and every error of the
///         input's and log's loaders.
inline run::Experiments parse_experiments(const std::string &text, const std::string &source,
                                          const std::string &base_dir,
                                          const LogColumnSets &columns = LogColumnSets()) {
  const YAML::Node root = detail::load_document(text, source, "experiments file");
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source + ": the experiments file is empty; expected the keys " + kExperimentsFileKeys);
  if (!root.IsMap())
    throw InputError(detail::where(source, root) + ": an experiments file is a mapping of the keys " +
                     kExperimentsFileKeys + ", not " + detail::kind(root));
  DriveParams probe;
  Stepper probe_stepper;
  const std::vector<detail::ParamSlot> slots = detail::fittable_slots(probe, probe_stepper);
  run::Experiments out;
  detail::KeySet seen;
  YAML::Node bounds, scales, experiments;
  for (const auto &kv : root) {
    const std::string key = detail::key_text(kv.first, source);
    const std::string at = detail::where(source, kv.first);
    if (key == "fit") {
      seen.add(key, key, at);
      const YAML::Node &v = kv.second;
      if (!v.IsSequence() || v.size() == 0)
        throw InputError(detail::where(source, v) + ": fit = " + detail::show(v) + " is " + detail::kind(v) +
                         "; expected a non-empty list of parameter-file keys, e.g. [inertia.chassis_mass]");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string fkey = "fit[" + std::to_string(i) + "]";
        const std::string name = detail::read_name(v[i], source, fkey, "a parameter-file key");
        const detail::ParamSlot *slot = nullptr;
        for (const detail::ParamSlot &s : slots)
          if (s.full == name) slot = &s;
        if (slot == nullptr)
          throw InputError(
              detail::where(source, v[i]) + ": " + fkey + " = " + detail::show(v[i]) +
              " is not a real-valued key of the parameter file; allowed: " + detail::fittable_names(slots));
        for (const run::FittedKey &k : out.fit)
          if (k.key == name)
            throw InputError(detail::where(source, v[i]) + ": " + fkey + " = " + name +
                             " is listed twice; each key is fitted once");
        out.fit.push_back(detail::default_bounds(*slot));
      }
    } else if (key == "bounds") {
      seen.add(key, key, at);
      bounds = kv.second;
    } else if (key == "scales") {
      seen.add(key, key, at);
      scales = kv.second;
    } else if (key == "experiments") {
      seen.add(key, key, at);
      experiments = kv.second;
    } else {
      throw detail::unknown_key(at, key, "an experiments file", kExperimentsFileKeys);
    }
  }
  const std::string missing = detail::missing_keys(seen, {"fit", "experiments"});
  if (!missing.empty())
    throw InputError(source + ": missing required key(s): " + missing +
                     " (fit: a list of parameter-file keys; experiments: a list of experiments)");
  const auto fitted = [&](const YAML::Node &k, const std::string &what) -> run::FittedKey & {
    const std::string name = detail::key_text(k, source);
    for (run::FittedKey &f : out.fit)
      if (f.key == name) return f;
    std::string names;
    for (const run::FittedKey &f : out.fit)
      names += (names.empty() ? "" : ", ") + f.key;
    throw InputError(detail::where(source, k) + ": " + what + "." + detail::cut(name) +
                     ": not a fitted key; allowed: the keys of fit (" + names + ")");
  };
  if (bounds.IsDefined() && !bounds.IsNull()) {
    if (!bounds.IsMap())
      throw InputError(detail::where(source, bounds) + ": bounds = " + detail::show(bounds) + " is " +
                       detail::kind(bounds) + "; expected a mapping of fitted keys to [lower, upper]");
    detail::KeySet seen_bounds;
    for (const auto &kv : bounds) {
      run::FittedKey &f = fitted(kv.first, "bounds");
      const std::string full = "bounds." + f.key;
      seen_bounds.add(f.key, full, detail::where(source, kv.first));
      const YAML::Node &v = kv.second;
      const bool open_zero = f.lower_open;
      const std::string allowed = std::string("[lower, upper], lower < upper, within the key's range (") +
                                  (f.lower == 0.0 ? (open_zero ? "> 0" : ">= 0") : "any number") +
                                  "; .inf allowed)";
      if (!v.IsSequence() || v.size() != 2)
        throw InputError(detail::where(source, v) + ": " + full + " = " + detail::show(v) + " is " +
                         detail::kind(v) + "; expected " + allowed);
      double lu[2];
      for (int j = 0; j < 2; ++j) {
        double x = 0.0;
        detail::check_number_node(v[j], source, full, allowed);
        const std::string &w = v[j].Scalar();
        const bool inf = w == ".inf" || w == "+.inf" || w == ".Inf" || w == "+.Inf";
        const bool minus_inf = w == "-.inf" || w == "-.Inf";
        if (inf || minus_inf)
          x = (inf ? 1.0 : -1.0) * std::numeric_limits<double>::infinity();
        else
          x = detail::read_finite(v[j], source, full, allowed);
        lu[j] = x;
      }
      if (!(lu[0] < lu[1]) || lu[0] < f.lower)
        throw InputError(detail::where(source, v) + ": " + full + " = " + detail::show(v) +
                         " is out of range; allowed: " + allowed);
      f.lower_open = open_zero && lu[0] == 0.0;
      f.lower = lu[0];
      f.upper = lu[1];
    }
  }
  if (scales.IsDefined() && !scales.IsNull()) {
    if (!scales.IsMap())
      throw InputError(detail::where(source, scales) + ": scales = " + detail::show(scales) + " is " +
                       detail::kind(scales) + "; expected a mapping of fitted keys to numbers > 0");
    detail::KeySet seen_scales;
    for (const auto &kv : scales) {
      run::FittedKey &f = fitted(kv.first, "scales");
      const std::string full = "scales." + f.key;
      seen_scales.add(f.key, full, detail::where(source, kv.first));
      const std::string allowed = "a finite number > 0 (in the key's unit)";
      const double s = detail::read_finite(kv.second, source, full, allowed);
      if (!(s > 0.0))
        throw InputError(detail::where(source, kv.second) + ": " + full + " = " + detail::show(kv.second) +
                         " is out of range; allowed: " + allowed);
      f.scale = s;
    }
  }
  if (!experiments.IsSequence() || experiments.size() == 0)
    throw InputError(detail::where(source, experiments) + ": experiments = " + detail::show(experiments) +
                     " is " + detail::kind(experiments) + "; expected a non-empty list of experiments (" +
                     detail::kExperimentKeys + ")");
  bool any_fitted = false;
  for (std::size_t i = 0; i < experiments.size(); ++i) {
    const std::string prefix = "experiments[" + std::to_string(i) + "]";
    run::Experiment e = detail::read_experiment(experiments[i], source, prefix, base_dir, columns);
    for (const run::Experiment &other : out.experiments)
      if (other.name == e.name)
        throw InputError(detail::where(source, experiments[i]["name"]) + ": " + prefix + ".name = " + e.name +
                         " is the name of an earlier experiment; names must be distinct");
    any_fitted = any_fitted || !e.holdout;
    out.experiments.push_back(std::move(e));
  }
  if (!any_fitted)
    throw InputError(detail::where(source, experiments) +
                     ": every experiment is a holdout; at least one must be fitted (holdout: false)");
  return out;
}

/// Loads an experiments file (see parse_experiments()); relative paths from its directory.
/// \throws InputError also when it cannot be read.
inline run::Experiments load_experiments_file(const std::string &path,
                                              const LogColumnSets &columns = LogColumnSets()) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_experiments(detail::read_text_file(path, "experiments file"), path, dir, columns);
}

} // namespace io
} // namespace ricimaf
