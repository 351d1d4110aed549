/// \file scenario_yaml.hpp
/// \brief Scenario files (torques in, for `simulate`) and motion files (wheel rates in, for
///        `inverse`), docs/files.md, read into the plain values of ricimaf/run/inputs.hpp. Part of
///        `ricimaf::io`.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "ricimaf/io/schema.hpp"
#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/layout.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/output_times.hpp"

namespace ricimaf {
namespace io {

/// The plain values the loaders fill (ricimaf/run/): a scenario, a motion, the output times.
using Scenario = run::Scenario;
using Motion = run::Motion;           ///< run::Motion, under io:: for the loaders' callers
using OutputTimes = run::OutputTimes; ///< run::OutputTimes, under io:: for the loaders' callers

/// Upper bound on the number of output rows a scenario or motion file may ask for: 10^8
/// (docs/reliability.md). At about 500 bytes of CSV a row that is already 50 GB of output, and a
/// typo such as output_step 1e-9 would otherwise ask for an unbounded amount. A longer run can use
/// a larger output_step or be split into shorter runs, each from the final state of the one before.
constexpr double kMaxOutputRows = 1e8;

namespace detail {

/// The parts common to scenario and motion files.
struct TimedInput {
  double duration = 0.0, output_step = 0.0;
  Vector7<double> q0 = Vector7<double>::Zero();
  Vector2<double> eta0 = Vector2<double>::Zero();
  std::vector<Breakpoint> profile;
};

/// Reads a breakpoint list: a non-empty sequence of [t, right, left], strictly increasing t.
inline std::vector<Breakpoint> read_breakpoints(const YAML::Node &node, const std::string &source,
                                                const std::string &key, const char *right, const char *left) {
  const std::string form = std::string("[t, ") + right + ", " + left + "]";
  const std::string at = where(source, node);
  if (!node.IsDefined() || node.IsNull())
    throw InputError(at + ": " + key + " has no breakpoints; expected a list of at least one " + form);
  if (!node.IsSequence())
    throw InputError(at + ": " + key + " = " + show(node) + " is " + kind(node) +
                     "; expected a list of breakpoints " + form);
  if (node.size() == 0)
    throw InputError(at + ": " + key + " is empty; expected at least one breakpoint " + form);
  std::vector<Breakpoint> out;
  const char *names[3] = {"t", right, left};
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node bp = node[i];
    const std::string bkey = key + "[" + std::to_string(i) + "]";
    if (!bp.IsSequence() || bp.size() != 3)
      throw InputError(where(source, bp) + ": " + bkey + " = " + show(bp) +
                       " is not a breakpoint; expected a list of 3 numbers " + form +
                       (bp.IsSequence() ? " (it has " + std::to_string(bp.size()) + ")" : std::string()));
    double v[3];
    for (std::size_t j = 0; j < 3; ++j)
      v[j] = read_finite(bp[j], source, bkey + " " + names[j], "a finite number");
    if (!out.empty() && !(v[0] > out.back().t))
      throw InputError(where(source, bp[0]) + ": " + bkey + " t = " + show(bp[0]) + " is not after " + key +
                       "[" + std::to_string(i - 1) + "] t = " + show(node[i - 1][0]) +
                       "; breakpoint times must be strictly increasing");
    out.push_back({v[0], v[1], v[2]});
  }
  return out;
}

/// The `initial:` block of a scenario, motion or tracking file, read once for all three: a mapping
/// of the coordinates x, y, psi, theta_r, theta_l, sigma, theta_c [m, rad] and, unless `motion`,
/// the wheel rates dtheta_r, dtheta_l [rad/s], each a finite number, each 0 when left out (also
/// for an empty `initial:`). Sets q0 and eta0. \throws InputError for a value that is not a
/// mapping, an unknown key, a key given twice, a value that is not a finite number, and (motion
/// files) a wheel rate, which the profile gives.
inline void read_initial(const YAML::Node &value, const std::string &source, bool motion, Vector7<double> &q0,
                         Vector2<double> &eta0) {
  const std::string initial_keys = motion ? "x, y, psi, theta_r, theta_l, sigma, theta_c"
                                          : "x, y, psi, theta_r, theta_l, sigma, theta_c, dtheta_r, dtheta_l";
  if (value.IsNull()) return; // "initial:" with nothing: all zero
  if (!value.IsMap())
    throw InputError(where(source, value) + ": initial = " + show(value) + " is " + kind(value) +
                     "; expected a mapping of the keys " + initial_keys);
  KeySet seen_initial;
  for (const auto &init : value) {
    const std::string name = key_text(init.first, source);
    const std::string iat = where(source, init.first);
    const std::string full = "initial." + name;
    const int index = layout::coordinate_index(name);
    const bool rate = name == "dtheta_r" || name == "dtheta_l";
    if (rate && motion)
      throw InputError(iat + ": " + full +
                       " is not allowed in a motion file: the wheel_rates profile gives the wheel "
                       "rates (at t = 0 they are its first value); remove it");
    if (index < 0 && !rate) throw unknown_key(iat, full, "initial", initial_keys);
    seen_initial.add(name, full, iat);
    const double v = read_finite(init.second, source, full, "a finite number");
    if (index >= 0)
      q0[index] = v;
    else
      eta0[name == "dtheta_r" ? 0 : 1] = v;
  }
}

/// Reads a scenario (`motion` false) or a motion (`motion` true) file.
inline TimedInput parse_timed(const std::string &text, const std::string &source, bool motion) {
  const char *what = motion ? "motion file" : "scenario file";
  const char *profile_key = motion ? "wheel_rates" : "torque";
  const char *other_key = motion ? "torque" : "wheel_rates";
  const char *right = motion ? "dtheta_r" : "tau_r";
  const char *left = motion ? "dtheta_l" : "tau_l";
  const std::string keys = std::string("duration, output_step, initial, ") + profile_key;

  const YAML::Node root = load_document(text, source, what);
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source + ": the " + what + " is empty; expected the keys " + keys);
  if (!root.IsMap())
    throw InputError(where(source, root) + ": a " + what + " is a mapping of the keys " + keys + ", not " +
                     kind(root));
  TimedInput in;
  KeySet seen;
  for (const auto &entry : root) {
    const std::string key = key_text(entry.first, source);
    const std::string at = where(source, entry.first);
    const YAML::Node &value = entry.second;
    if (key == "duration" || key == "output_step") {
      seen.add(key, key, at);
      const double v = read_finite(value, source, key, "a finite number > 0 (seconds)");
      if (!(v > 0.0))
        throw InputError(where(source, value) + ": " + key + " = " + show(value) +
                         " is out of range; allowed: a finite number > 0 (seconds)");
      (key == "duration" ? in.duration : in.output_step) = v;
    } else if (key == profile_key) {
      seen.add(key, key, at);
      in.profile = read_breakpoints(value, source, key, right, left);
    } else if (key == "initial") {
      seen.add(key, key, at);
      read_initial(value, source, motion, in.q0, in.eta0);
    } else if (key == other_key) {
      throw InputError(at + ": unknown key " + key + " in a " + what + " (" + key + " belongs in a " +
                       (motion ? "scenario file, for `simulate`" : "motion file, for `inverse`") +
                       "); the keys are " + keys);
    } else {
      throw unknown_key(at, key, std::string("a ") + what, keys);
    }
  }
  const std::string missing = missing_keys(seen, {"duration", "output_step", profile_key});
  if (!missing.empty())
    throw InputError(source + ": missing required key(s): " + missing +
                     " (duration and output_step: " + "a finite number > 0 in seconds; " + profile_key +
                     ": a list of at least one [t, " + right + ", " + left + "])");
  const double ratio = in.duration / in.output_step;
  const double rows = ratio <= kMaxOutputRows ? double(OutputTimes(in.duration, in.output_step).count())
                                              : std::floor(ratio) + 1.0;
  if (rows > kMaxOutputRows) {
    std::ostringstream count;
    if (rows < 1e15)
      count << std::fixed << std::setprecision(0) << rows;
    else if (std::isfinite(rows))
      count << "about " << std::setprecision(3) << rows;
    else
      count << "more than 1e308";
    throw InputError(source + ": duration / output_step asks for " + count.str() +
                     " rows; the cap is at most 100000000 (10^8) rows: use a larger output_step, or "
                     "several shorter runs, each starting from the final state of the one before");
  }
  return in;
}

} // namespace detail

/// Parses a scenario file's text (docs/files.md "Scenario file").
/// \throws InputError on malformed YAML, an unknown key, a key given twice, a value of the wrong type,
///         a non-finite number, a non-positive duration or output_step, a missing duration,
///         output_step or torque, an empty torque list, a breakpoint that is not a list of 3 numbers,
///         breakpoint times that are not strictly increasing, or more output rows than
///         kMaxOutputRows. Messages name file:line:col and key. Also the errors of
///         detail::load_document (size, depth, a second document).
inline Scenario parse_scenario(const std::string &yaml_text, const std::string &source_name) {
  detail::TimedInput in = detail::parse_timed(yaml_text, source_name, false);
  Scenario s;
  s.duration = in.duration;
  s.output_step = in.output_step;
  s.q0 = in.q0;
  s.eta0 = in.eta0;
  s.torque = std::move(in.profile);
  return s;
}

/// Loads a scenario file (see parse_scenario()); \throws InputError also when it cannot be read.
inline Scenario load_scenario_file(const std::string &path) {
  return parse_scenario(detail::read_text_file(path, "scenario file"), path);
}

/// Parses a motion file's text (docs/files.md "Motion file"); the same checks as parse_scenario()
/// with wheel_rates for torque, and initial.dtheta_r / initial.dtheta_l are rejected (the profile
/// gives the wheel rates).
inline Motion parse_motion(const std::string &yaml_text, const std::string &source_name) {
  detail::TimedInput in = detail::parse_timed(yaml_text, source_name, true);
  Motion m;
  m.duration = in.duration;
  m.output_step = in.output_step;
  m.q0 = in.q0;
  m.wheel_rates = std::move(in.profile);
  return m;
}

/// Loads a motion file (see parse_motion()); \throws InputError also when it cannot be read.
inline Motion load_motion_file(const std::string &path) {
  return parse_motion(detail::read_text_file(path, "motion file"), path);
}

} // namespace io
} // namespace ricimaf
