/// \file loader_checks.hpp
/// \brief What a loader may do with any input, checked for the fuzz targets (fuzz/fuzz_*.cpp) and
///        the regression replay test (tests/test_fuzz_regressions.cpp): return a value that holds
///        its documented invariants, or throw io::InputError with a one-line message that names the
///        file and is of bounded length. Anything else escaping (another exception) is left to the
///        caller: the fuzzer reports it as a crash, the replay test as a failure.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include "ricimaf/io/csv_table.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/io/tracking_yaml.hpp"

namespace ricimaf {
namespace fuzz {

/// The file name the checks give the loaders.
inline const char *source_name() {
  return "fuzz.yaml";
}

/// Longest message an InputError may have: the longest fixed text (the parameter keys listed) plus
/// a few values cut to io::detail::kShownBytes.
constexpr std::size_t kMaxMessageBytes = 1500;

/// "" when `e`'s message starts with the file name, is one line and at most kMaxMessageBytes long.
inline std::string check_message(const io::InputError &e) {
  const std::string msg = e.what();
  if (msg.rfind(source_name(), 0) != 0)
    return "InputError not starting with the file name: " + msg.substr(0, 200);
  if (msg.find('\n') != std::string::npos)
    return "InputError message of more than one line: " + msg.substr(0, 200);
  if (msg.size() > kMaxMessageBytes)
    return "InputError message of " + std::to_string(msg.size()) + " bytes: " + msg.substr(0, 200);
  return "";
}

/// "" when the breakpoints are non-empty, finite and strictly increasing in t.
inline std::string check_breakpoints(const std::vector<Breakpoint> &bps) {
  if (bps.empty()) return "no breakpoints returned";
  for (std::size_t i = 0; i < bps.size(); ++i) {
    if (!std::isfinite(bps[i].t) || !std::isfinite(bps[i].right) || !std::isfinite(bps[i].left))
      return "a non-finite breakpoint returned, index " + std::to_string(i);
    if (i > 0 && !(bps[i].t > bps[i - 1].t)) return "breakpoint times not increasing at " + std::to_string(i);
  }
  const PiecewiseLinear profile(bps.data(), int(bps.size()));
  for (const double t : {bps.front().t - 1.0, bps.front().t, bps.back().t, bps.back().t + 1.0})
    if (!profile.value(t).allFinite() || !profile.slope(t).allFinite()) return "a non-finite profile value";
  return "";
}

/// "" when duration and output_step are finite and > 0 and the output times are within
/// io::kMaxOutputRows, start at 0, end at the duration and increase strictly (the first and last
/// 64 rows are checked).
inline std::string check_times(double duration, double step) {
  if (!(std::isfinite(duration) && duration > 0.0)) return "duration not finite and > 0";
  if (!(std::isfinite(step) && step > 0.0)) return "output_step not finite and > 0";
  if (!(duration / step <= io::kMaxOutputRows)) return "duration / output_step above the row cap";
  const io::OutputTimes times(duration, step);
  const std::size_t n = times.count();
  if (n < 2 || double(n) > io::kMaxOutputRows) return "row count " + std::to_string(n) + " out of [2, cap]";
  if (times.time(0) != 0.0) return "first row not at t = 0";
  if (times.time(n - 1) != duration) return "last row not at t = duration";
  for (std::size_t k = 1; k < n; k = (k == 64 && n > 128) ? n - 64 : k + 1)
    if (!(times.time(k) > times.time(k - 1)))
      return "output times not increasing at row " + std::to_string(k);
  return "";
}

/// Runs `text` through io::parse_params and checks the outcome.
inline std::string check_params(const std::string &text) {
  try {
    const DriveParams p = io::parse_params(text, source_name());
    const ParamCheck c = validate(p);
    if (!c.ok) return std::string("parse_params returned parameters validate() rejects: ") + c.key;
  } catch (const io::InputError &e) {
    return check_message(e);
  }
  return "";
}

/// Runs `text` through io::parse_scenario and checks the outcome.
inline std::string check_scenario(const std::string &text) {
  try {
    const io::Scenario s = io::parse_scenario(text, source_name());
    if (!s.q0.allFinite() || !s.eta0.allFinite()) return "a non-finite initial value returned";
    const std::string bp = check_breakpoints(s.torque);
    return bp.empty() ? check_times(s.duration, s.output_step) : bp;
  } catch (const io::InputError &e) {
    return check_message(e);
  }
}

/// Runs `text` through io::parse_motion and checks the outcome.
inline std::string check_motion(const std::string &text) {
  try {
    const io::Motion m = io::parse_motion(text, source_name());
    if (!m.q0.allFinite()) return "a non-finite initial value returned";
    const std::string bp = check_breakpoints(m.wheel_rates);
    return bp.empty() ? check_times(m.duration, m.output_step) : bp;
  } catch (const io::InputError &e) {
    return check_message(e);
  }
}

/// Runs `text` through io::parse_tracking (no directory: it reads no other file) and checks the
/// outcome: what the loader promises of a tracking run (times, period and gains in range, no
/// commanded step counts without a stepper drive, a stable sampled inner loop, a finite reference).
inline std::string check_tracking_file(const std::string &text) {
  try {
    const io::Tracking t = io::parse_tracking(text, source_name());
    if (!t.q0.allFinite() || !t.eta0.allFinite()) return "a non-finite initial value returned";
    const std::string times = check_times(t.duration, t.output_step);
    if (!times.empty()) return times;
    const tracking::ControllerSettingsTpl<double> &c = t.controller;
    if (!(std::isfinite(c.period) && c.period > 0.0)) return "period not finite and > 0";
    if (!(t.duration / c.period <= io::kMaxControlPeriods)) return "control periods above the cap";
    if (!(c.limits.max_rate > 0.0) || !(c.limits.max_accel > 0.0)) return "a limit not > 0";
    if (!tracking::settings_in_range(c.outer)) return "an outer-loop gain out of its range";
    if (t.sensing.counts_per_rev < 0) return "negative encoder counts";
    if (!tracking::settings_in_range(t.drive)) return "a drive setting out of its range";
    if (!tracking::steps_commanded(t.drive) && t.sensing.pose == tracking::PoseSensing::Steps)
      return "step-count sensing with a torque drive";
    if (const auto *torque = std::get_if<tracking::TorqueDriveSettingsTpl<double>>(&t.drive))
      if (!(torque->kv * c.period < 2.0)) return "an unstable sampled inner loop accepted";
    if (t.reference_kind == tracking::ReferenceKind::Samples) {
      if (t.samples_file.empty()) return "a samples reference without a file";
    } else {
      const tracking::Reference ref = t.reference();
      for (const double time : {0.0, 0.5 * t.duration, t.duration}) {
        const tracking::ReferenceState r = ref.at(time);
        if (!(std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.psi) && std::isfinite(r.v) &&
              std::isfinite(r.omega)))
          return "a non-finite reference state";
      }
    }
  } catch (const io::InputError &e) {
    return check_message(e);
  }
  return "";
}

/// Runs `text` through io::parse_reference_csv and checks the outcome: at least one row, finite,
/// strictly increasing t, psi continuous from row to row.
inline std::string check_reference_csv(const std::string &text) {
  try {
    const std::vector<tracking::ReferenceSample> rows = io::parse_reference_csv(text, source_name());
    if (rows.empty()) return "no rows returned";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const tracking::ReferenceSample &r = rows[i];
      if (!(std::isfinite(r.t) && std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.psi) &&
            std::isfinite(r.v) && std::isfinite(r.omega)))
        return "a non-finite row returned, index " + std::to_string(i);
      if (i > 0 && !(r.t > rows[i - 1].t)) return "times not increasing at " + std::to_string(i);
      if (i > 0 && !(std::abs(r.psi - rows[i - 1].psi) < 3.14159265358979323846))
        return "a psi jump of pi or more accepted at " + std::to_string(i);
    }
  } catch (const io::InputError &e) {
    return check_message(e);
  }
  return "";
}

/// Both tracking inputs on the same bytes: the tracking file and the samples CSV.
inline std::string check_tracking(const std::string &text) {
  const std::string file = check_tracking_file(text);
  if (!file.empty()) return "tracking file: " + file;
  const std::string csv = check_reference_csv(text);
  return csv.empty() ? "" : "reference CSV: " + csv;
}

/// "" when `log` holds what io::parse_csv_table promises for `spec`: at least one row, a t column,
/// only known columns (unless skipped: then the known and required ones), finite values where
/// non-finite ones are not allowed, strictly increasing t, and a line for each row, increasing.
inline std::string check_csv_table(const io::CsvTable &log, const io::CsvColumns &spec) {
  const run::ColumnTable &t = log.table;
  if (t.rows() == 0) return "no rows returned";
  if (log.lines.size() != t.rows()) return "not one line number a row";
  const int time = t.index("t");
  if (time < 0) return "no t column returned";
  for (std::size_t j = 0; j < t.width(); ++j) {
    const std::string &name = t.columns()[j].name;
    bool known = name == "t";
    for (const run::ColumnInfo &c : spec.known)
      known = known || c.name == name;
    for (const std::string &r : spec.required)
      known = known || r == name;
    if (!known) return "an unknown column returned: " + name.substr(0, 80);
    bool may_be_non_finite = false;
    for (const std::string &n : spec.non_finite)
      may_be_non_finite = may_be_non_finite || (n == name && name != "t");
    for (std::size_t r = 0; r < t.rows(); ++r)
      if (!may_be_non_finite && !std::isfinite(t.at(r, j)))
        return "a non-finite value returned in " + name.substr(0, 80) + ", row " + std::to_string(r);
  }
  for (std::size_t r = 1; r < t.rows(); ++r) {
    if (!(t.at(r, std::size_t(time)) > t.at(r - 1, std::size_t(time))))
      return "times not increasing at " + std::to_string(r);
    if (!(log.lines[r] > log.lines[r - 1])) return "line numbers not increasing at " + std::to_string(r);
  }
  return "";
}

/// Runs `text` through io::parse_csv_table as a log (io::log_columns(): an unknown column is an
/// error, every value finite) and with another caller's rules (unknown columns skipped, x and y
/// needed, inf, -inf and nan allowed in the grip columns), and checks the outcomes.
inline std::string check_log(const std::string &text) {
  io::CsvColumns lenient = io::log_columns();
  lenient.skip_unknown = true;
  lenient.required = {"x", "y"};
  lenient.non_finite = {"grip_r", "grip_l", "grip_caster", "t"};
  for (const io::CsvColumns &spec : {io::log_columns(), lenient}) {
    try {
      const std::string problem = check_csv_table(io::parse_csv_table(text, source_name(), spec), spec);
      if (!problem.empty()) return (spec.skip_unknown ? "lenient: " : "log: ") + problem;
    } catch (const io::InputError &e) {
      const std::string problem = check_message(e);
      if (!problem.empty()) return problem;
    }
  }
  return "";
}

} // namespace fuzz
} // namespace ricimaf
