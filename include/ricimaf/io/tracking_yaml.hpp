/// \file tracking_yaml.hpp
/// \brief The tracking file of `ricimaf-sim track` (docs/files.md "Closed-loop tracking"), read into
///        run::Tracking, and the CSV of a samples reference (columns t, x, y, psi, v, omega).
///        Part of `ricimaf::io`.
///
/// Every key is checked as in the other loaders: an unknown key, a key given twice, a value of the
/// wrong kind, a number out of its range, and a combination that cannot work (the commanded step
/// counts with a torque drive, a circle's start_phase on another reference, a samples file on a
/// circle or a lemniscate, a sampled inner loop that is unstable at its period, a samples file that
/// does not cover the run, ...) are an InputError naming the file, line and column, the key, the
/// value and what is allowed. drive.kv, the torque drive's gain, is checked and left unused with a
/// stepper drive: docs/files.md's example tracking file writes it there.
///
/// Relative paths in a tracking file (reference.file, controller.params) are taken relative to the
/// directory of the tracking file (so an experiment and its data can move together and run from
/// any working directory); parse_tracking() resolves them against the directory it is given and
/// reads no other file, load_tracking_file() also reads the samples CSV and checks that the
/// controller's parameter file exists.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "ricimaf/io/csv_table.hpp"
#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/io/schema.hpp"
#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/layout.hpp"
#include "ricimaf/run/summary.hpp"
#include "ricimaf/run/tracking_input.hpp"

namespace ricimaf {
namespace io {

using Tracking = run::Tracking; ///< run::Tracking, under io:: for the loaders' callers

/// Upper bound on the control periods of a tracking run, duration / period: 10^8 (every period is
/// an event of the integration; 10^8 of them is a day of the fastest run measured).
constexpr double kMaxControlPeriods = 1e8;

namespace detail {

/// A word (an enum value) of a tracking file: a plain or quoted scalar that must be one of `words`
/// (comma-separated in messages).
inline std::string read_word(const YAML::Node &node, const std::string &source, const std::string &key,
                             const std::vector<std::string> &words) {
  const std::string allowed = join_words(words);
  const std::string at = where(source, node);
  if (!node.IsDefined() || node.IsNull())
    throw InputError(at + ": " + key + " has no value; allowed: " + allowed);
  if (!node.IsScalar())
    throw InputError(at + ": " + key + " = " + show(node) + " is " + kind(node) + "; allowed: " + allowed);
  for (const std::string &w : words)
    if (node.Scalar() == w) return w;
  throw InputError(at + ": " + key + " = " + show(node) + " is not allowed; allowed: " + allowed);
}

/// The word of a choice of the core (tracking/choice.hpp), one of its alternatives' names.
template <typename Variant>
std::string read_choice_word(const YAML::Node &node, const std::string &source, const std::string &key) {
  return read_word(node, source, key, choice_words<Variant>());
}

/// A YAML boolean (true/True/TRUE, false/False/FALSE: the core schema), unquoted.
inline bool read_bool(const YAML::Node &node, const std::string &source, const std::string &key) {
  const std::string at = where(source, node);
  const char *allowed = "true or false";
  if (!node.IsDefined() || node.IsNull())
    throw InputError(at + ": " + key + " has no value; allowed: " + allowed);
  if (!node.IsScalar() || node.Tag() == "!")
    throw InputError(at + ": " + key + " = " + show(node) + " is " + kind(node) + "; allowed: " + allowed);
  const std::string &s = node.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  throw InputError(at + ": " + key + " = " + show(node) + " is not a boolean; allowed: " + allowed);
}

/// A finite number in a range: `positive` > 0, else any finite value (`nonzero` excludes 0).
inline double read_number(const YAML::Node &node, const std::string &source, const std::string &key,
                          const std::string &allowed, bool positive, bool nonzero = false) {
  const double v = read_finite(node, source, key, allowed);
  if ((positive && !(v > 0.0)) || (nonzero && v == 0.0))
    throw InputError(where(source, node) + ": " + key + " = " + show(node) +
                     " is out of range; allowed: " + allowed);
  return v;
}

/// A text (a path): a plain or quoted non-empty scalar.
inline std::string read_text(const YAML::Node &node, const std::string &source, const std::string &key,
                             const std::string &allowed) {
  const std::string at = where(source, node);
  if (!node.IsDefined() || node.IsNull())
    throw InputError(at + ": " + key + " has no value; expected " + allowed);
  if (!node.IsScalar() || node.Scalar().empty())
    throw InputError(at + ": " + key + " = " + show(node) + " is " +
                     (node.IsScalar() ? "empty" : kind(node)) + "; expected " + allowed);
  return node.Scalar();
}

/// The mapping of the section `name` (a mapping, or empty for a section whose keys all default).
inline void require_map(const YAML::Node &node, const std::string &source, const std::string &name,
                        const std::string &keys, bool may_be_empty) {
  if (node.IsNull() && may_be_empty) return;
  if (!node.IsMap())
    throw InputError(where(source, node) + ": " + name + " = " + show(node) + " is " + kind(node) +
                     "; expected a mapping of the keys " + keys);
}

/// Calls f(name, full_key, position, value) for each entry of the mapping `map`, after checking that
/// the key is a plain name given once (`seen`); `prefix` is the dotted section ("controller.").
template <typename F>
void for_each_entry(const YAML::Node &map, const std::string &source, const std::string &prefix, KeySet &seen,
                    F &&f) {
  for (const auto &entry : map) {
    const std::string name = key_text(entry.first, source);
    const std::string at = where(source, entry.first);
    seen.add(name, prefix + name, at);
    f(name, prefix + name, at, entry.second);
  }
}

/// `path` resolved against the directory `base` when it is relative (and base is not empty).
inline std::string resolve_path(const std::string &path, const std::string &base) {
  const std::filesystem::path p(path);
  if (p.is_absolute() || base.empty()) return path;
  return (std::filesystem::path(base) / p).lexically_normal().string();
}

/// Reads a `reference:` mapping (docs/model.md section 14, docs/files.md "Closed-loop tracking": kind,
/// centre, size, rate, start_phase, file, reverse) into `tr`'s reference_kind, circle,
/// lemniscate, samples_file and reverse: shared by the tracking file and the path file of `plan`.
/// A samples file is resolved against `base_dir` but not read. \throws InputError.
template <typename Out>
void read_reference(const YAML::Node &reference, const std::string &source, const std::string &base_dir,
                    Out &tr) {
  using detail::KeySet;
  using detail::show;
  using detail::where;
  const std::string keys = "kind, centre, size, rate, start_phase (circle), file (samples), reverse";
  detail::require_map(reference, source, "reference", keys, false);
  KeySet k;
  YAML::Node kind_node, centre, size, rate, phase, file;
  const auto read_key = [&](const std::string &name, const std::string &full, const std::string &at,
                            const YAML::Node &value) {
    if (name == "kind")
      kind_node = value;
    else if (name == "centre")
      centre = value;
    else if (name == "size")
      size = value;
    else if (name == "rate")
      rate = value;
    else if (name == "start_phase")
      phase = value;
    else if (name == "file")
      file = value;
    else if (name == "reverse")
      tr.reverse = detail::read_bool(value, source, full);
    else
      throw detail::unknown_key(at, full, "reference", keys);
  };
  detail::for_each_entry(reference, source, "reference.", k, read_key);
  if (!k.has("kind"))
    throw InputError(where(source, reference) +
                     ": reference has no kind; allowed: circle | lemniscate | samples");
  const std::string kind =
      detail::read_word(kind_node, source, "reference.kind", {"circle", "lemniscate", "samples"});
  const auto refuse = [&](const YAML::Node &n, const char *name, const char *why) {
    if (k.has(name))
      throw InputError(where(source, n) + ": reference." + name + " = " + show(n) + " does not apply to " +
                       "reference.kind " + kind + " (" + why + "); remove it");
  };
  if (kind == "samples") {
    tr.reference_kind = tracking::ReferenceKind::Samples;
    refuse(centre, "centre", "the samples give the path");
    refuse(size, "size", "the samples give the path");
    refuse(rate, "rate", "the samples give the timing");
    refuse(phase, "start_phase", "a circle's key");
    if (!k.has("file"))
      throw InputError(where(source, reference) +
                       ": reference.kind samples needs reference.file, a CSV with the columns t, x, y, psi, "
                       "v, omega");
    tr.samples_file = detail::resolve_path(
        detail::read_text(file, source, "reference.file", "the path of a CSV (t, x, y, psi, v, omega)"),
        base_dir);
  } else {
    refuse(file, "file", "a samples reference's key");
    if (kind == "lemniscate")
      refuse(phase, "start_phase", "a circle's key; the lemniscate starts at its centre");
    double cx = 0.0, cy = 0.0;
    if (k.has("centre")) {
      if (!centre.IsSequence() || centre.size() != 2)
        throw InputError(where(source, centre) + ": reference.centre = " + show(centre) +
                         " is not a point; expected [x, y] in metres");
      cx = detail::read_finite(centre[0], source, "reference.centre x", "a finite number (m)");
      cy = detail::read_finite(centre[1], source, "reference.centre y", "a finite number (m)");
    }
    const char *size_text =
        kind == "circle" ? "the radius R, a finite number > 0 (m)" : "the size a, a finite number > 0 (m)";
    if (!k.has("size"))
      throw InputError(where(source, reference) + ": reference.kind " + kind + " needs reference.size, " +
                       size_text);
    if (!k.has("rate"))
      throw InputError(where(source, reference) + ": reference.kind " + kind +
                       " needs reference.rate, a finite number != 0 (rad/s, signed)");
    const double a = detail::read_number(size, source, "reference.size", size_text, true);
    const double w = detail::read_number(rate, source, "reference.rate",
                                         "a finite number != 0 (rad/s, signed)", false, true);
    if (kind == "circle") {
      tr.reference_kind = tracking::ReferenceKind::Circle;
      tr.circle = {cx, cy, a, w,
                   k.has("start_phase")
                       ? detail::read_finite(phase, source, "reference.start_phase", "a finite number (rad)")
                       : 0.0};
    } else {
      tr.reference_kind = tracking::ReferenceKind::Lemniscate;
      tr.lemniscate = {cx, cy, a, w};
    }
  }
}

} // namespace detail

/// Parses the text of a tracking file (docs/files.md "Closed-loop tracking").
/// \param text     the file's text.
/// \param source   the file name to put in messages.
/// \param base_dir the directory relative paths are resolved against (the tracking file's; empty:
///                 the paths are kept as written).
/// \return the experiment; a samples reference has samples_file set and no samples (the caller
///         reads them: load_tracking_file()).
/// \throws InputError as described in the file comment, and the errors of detail::load_document.
inline Tracking parse_tracking(const std::string &text, const std::string &source,
                               const std::string &base_dir = "") {
  using detail::KeySet;
  using detail::show;
  using detail::where;
  const std::string top_keys = "duration, output_step, initial, reference, controller, drive";
  const YAML::Node root = detail::load_document(text, source, "tracking file");
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source + ": the tracking file is empty; expected the keys " + top_keys);
  if (!root.IsMap())
    throw InputError(where(source, root) + ": a tracking file is a mapping of the keys " + top_keys +
                     ", not " + detail::kind(root));
  Tracking tr;
  KeySet seen;
  YAML::Node reference, controller, drive;
  for (const auto &entry : root) {
    const std::string key = detail::key_text(entry.first, source);
    const std::string at = where(source, entry.first);
    const YAML::Node &value = entry.second;
    if (key == "duration" || key == "output_step") {
      seen.add(key, key, at);
      (key == "duration" ? tr.duration : tr.output_step) =
          detail::read_number(value, source, key, "a finite number > 0 (seconds)", true);
    } else if (key == "initial") {
      seen.add(key, key, at);
      detail::read_initial(value, source, false, tr.q0, tr.eta0);
    } else if (key == "reference" || key == "controller" || key == "drive") {
      seen.add(key, key, at);
      (key == "reference" ? reference : key == "controller" ? controller : drive) = value;
    } else {
      throw detail::unknown_key(at, key, "a tracking file", top_keys);
    }
  }
  const std::string missing =
      detail::missing_keys(seen, {"duration", "output_step", "reference", "controller", "drive"});
  if (!missing.empty())
    throw InputError(source + ": missing required key(s): " + missing +
                     " (duration and output_step: a finite number > 0 in seconds; reference, controller, "
                     "drive: mappings, see docs/files.md)");

  // --- reference ---------------------------------------------------------------------------
  detail::read_reference(reference, source, base_dir, tr);

  // --- controller --------------------------------------------------------------------------
  std::string pose_at, counts_at;
  YAML::Node max_rate_node;
  {
    const std::string keys = "outer, gains, period, max_wheel_rate, max_wheel_accel, pose, encoder_counts, "
                             "caster, params";
    detail::require_map(controller, source, "controller", keys, false);
    KeySet k;
    YAML::Node outer, gains;
    const auto read_key = [&](const std::string &name, const std::string &full, const std::string &at,
                              const YAML::Node &value) {
      const YAML::Node &v = value;
      if (name == "outer") {
        outer = v;
      } else if (name == "gains") {
        gains = v;
      } else if (name == "period") {
        tr.controller.period = detail::read_number(v, source, full, "a finite number > 0 (seconds)", true);
      } else if (name == "max_wheel_rate") {
        tr.controller.limits.max_rate =
            detail::read_number(v, source, full, "a finite number > 0 (rad/s)", true);
        max_rate_node = v;
      } else if (name == "max_wheel_accel") {
        tr.controller.limits.max_accel =
            detail::read_number(v, source, full, "a finite number > 0 (rad/s^2)", true);
      } else if (name == "pose") {
        const std::string p = detail::read_word(v, source, full, {"odometry", "steps", "true"});
        tr.sensing.pose = p == "odometry" ? tracking::PoseSensing::Odometry
                          : p == "steps"  ? tracking::PoseSensing::Steps
                                          : tracking::PoseSensing::True;
        pose_at = where(source, v);
      } else if (name == "encoder_counts") {
        const char *allowed = "an integer >= 0 (counts per motor revolution; 0: exact angles)";
        const long long n = detail::read_integer(v, source, full, allowed);
        if (n < 0 || n > std::numeric_limits<std::int32_t>::max())
          throw InputError(where(source, v) + ": " + full + " = " + show(v) +
                           " is out of range; allowed: " + allowed + (n < 0 ? "" : " (at most 2147483647)"));
        tr.sensing.counts_per_rev = std::int32_t(n);
        counts_at = where(source, v);
      } else if (name == "caster") {
        tr.sensing.caster = detail::read_word(v, source, full, {"tracked", "true"}) == "tracked"
                                ? tracking::CasterSensing::Tracked
                                : tracking::CasterSensing::True;
      } else if (name == "params") {
        tr.controller_params_file = detail::resolve_path(
            detail::read_text(v, source, full, "the path of a parameter file"), base_dir);
      } else {
        throw detail::unknown_key(at, full, "controller", keys);
      }
    };
    detail::for_each_entry(controller, source, "controller.", k, read_key);
    using OuterLoops = tracking::OuterLoopSettingsTpl<double>;
    if (!k.has("outer"))
      throw InputError(where(source, controller) +
                       ": controller has no outer loop; controller.outer allowed: " +
                       detail::join_words(detail::choice_words<OuterLoops>()));
    // the outer loop (a name of the registry, tracking/outer_loops.hpp) with its default gains,
    // then the gains given
    const std::string word = detail::read_choice_word<OuterLoops>(outer, source, "controller.outer");
    tracking::select_choice(tr.controller.outer, word.c_str());
    const std::string gain_keys = detail::setting_names(tr.controller.outer);
    if (k.has("gains")) {
      detail::require_map(gains, source, "controller.gains", gain_keys, true);
      KeySet g;
      const auto read_key = [&](const std::string &name, const std::string &full, const std::string &at,
                                const YAML::Node &value) {
        if (!detail::read_choice_setting(tr.controller.outer, name, value, source, full))
          throw InputError(at + ": unknown key " + detail::cut(full) + " for controller.outer " + word +
                           "; its gains are " + gain_keys);
      };
      detail::for_each_entry(gains, source, "controller.gains.", g, read_key);
    }
  }

  // --- drive --------------------------------------------------------------------------------
  {
    using Drives = tracking::DriveSettingsTpl<double>;
    const std::string keys = "kind, " + detail::all_setting_keys<Drives>();
    detail::require_map(drive, source, "drive", keys, false);
    KeySet k;
    YAML::Node kind_node;
    std::vector<std::pair<std::string, YAML::Node>> settings; // in file order
    const auto read_key = [&](const std::string &name, const std::string &full, const std::string &at,
                              const YAML::Node &value) {
      if (name == "kind")
        kind_node = value;
      else if (detail::any_has_setting<Drives>(name))
        settings.emplace_back(name, value);
      else
        throw detail::unknown_key(at, full, "drive", keys);
    };
    detail::for_each_entry(drive, source, "drive.", k, read_key);
    if (!k.has("kind"))
      throw InputError(where(source, drive) +
                       ": drive has no kind; allowed: " + detail::join_words(detail::choice_words<Drives>()));
    const std::string word = detail::read_choice_word<Drives>(kind_node, source, "drive.kind");
    tracking::select_choice(tr.drive, word.c_str());
    // A setting of another drive is checked and not used: docs/files.md's own example writes
    // drive.kv, the torque drive's gain, beside drive.kind stepper.
    for (const auto &s : settings)
      if (!detail::read_choice_setting(tr.drive, s.first, s.second, source, "drive." + s.first))
        detail::check_any_setting<Drives>(s.first, s.second, source, "drive." + s.first);
    if (!tracking::steps_commanded(tr.drive) && tr.sensing.pose == tracking::PoseSensing::Steps)
      throw InputError(pose_at +
                       ": controller.pose = steps (the commanded step counts) needs drive.kind stepper; "
                       "with drive.kind " +
                       word + " allowed: odometry | true");
    if (const auto *torque = std::get_if<tracking::TorqueDriveSettingsTpl<double>>(&tr.drive)) {
      const double kv = torque->kv;
      if (kv * tr.controller.period >= 2.0) {
        YAML::Node kv_node = drive;
        for (const auto &s : settings)
          if (s.first == "kv") kv_node = s.second;
        throw InputError(
            where(source, kv_node) + ": drive.kv = " + run::summary_number(kv) + " with controller.period " +
            run::summary_number(tr.controller.period) +
            " s gives kv * period = " + run::summary_number(kv * tr.controller.period) +
            ": the sampled inner loop e_{k+1} = (1 - kv T) e_k is unstable; allowed: kv * period < 2 "
            "(<= 1 for no overshoot)");
      }
    }
  }

  // --- what the parts must agree on ---------------------------------------------------------
  const double periods = tr.duration / tr.controller.period;
  if (!(periods <= kMaxControlPeriods))
    throw InputError(source + ": duration / controller.period = " + run::summary_number(periods) +
                     " control periods; the cap is 100000000 (10^8): use a longer period or a shorter run");
  const double ratio = tr.duration / tr.output_step;
  if (!(ratio <= kMaxOutputRows))
    throw InputError(source + ": duration / output_step asks for about " + run::summary_number(ratio) +
                     " rows; the cap is at most 100000000 (10^8) rows: use a larger output_step");
  const double peak = std::max(std::fabs(tr.eta0[0]), std::fabs(tr.eta0[1]));
  if (peak > tr.controller.limits.max_rate)
    throw InputError(
        where(source, max_rate_node) + ": controller.max_wheel_rate = " + show(max_rate_node) +
        " is below the initial wheel rate " + run::summary_number(peak) +
        " rad/s (initial.dtheta_r, initial.dtheta_l); allowed: at least the initial wheel rates");
  return tr;
}

/// What a reference CSV over the input cap can do instead.
inline constexpr const char *kReferenceTooLargeHint =
    "a reference is interpolated linearly between its samples, so a coarser sampling of it (about "
    "60 000 rows of 70 bytes fit) or a shorter run is the way";

/// Parses a samples reference CSV: a header line naming the columns, then one row of numbers per
/// line. The columns t, x, y, psi, v, omega must be there (in any order; other columns are
/// ignored, so a ricimaf-sim trajectory CSV is a valid reference); t strictly increasing, every
/// number finite, psi continuous (consecutive rows differ by less than pi: write the heading
/// unwrapped). At least one row; a UTF-8 byte order mark is skipped. Read by parse_csv_table()
/// (csv_table.hpp), with the check of psi's continuity row by row.
/// \throws InputError naming source:line, the column, the value and what is allowed.
inline std::vector<tracking::ReferenceSample> parse_reference_csv(const std::string &text,
                                                                  const std::string &source) {
  CsvColumns spec;
  spec.what = "reference CSV";
  spec.header = "t,x,y,psi,v,omega";
  for (const char *name : {"t", "x", "y", "psi", "v", "omega"}) {
    spec.known.push_back({name, ""});
    spec.required.push_back(name);
  }
  spec.skip_unknown = true;
  spec.too_large_hint = kReferenceTooLargeHint;
  spec.check_row = [](const run::ColumnTable &before, const double *row, const std::string &at) {
    const std::size_t psi = std::size_t(before.index("psi")), n = before.rows();
    if (n > 0 && !(std::fabs(row[psi] - before.at(n - 1, psi)) < tracking::pi<double>()))
      throw InputError(at + ": psi = " + run::summary_number(row[psi]) + " jumps by " +
                       run::summary_number(row[psi] - before.at(n - 1, psi)) +
                       " rad from the previous row; allowed: less than pi from row to row (write the heading "
                       "unwrapped: it is interpolated linearly)");
  };
  const run::ColumnTable table = parse_csv_table(text, source, spec).table;
  std::size_t c[6];
  for (std::size_t k = 0; k < 6; ++k)
    c[k] = std::size_t(table.index(spec.required[k]));
  std::vector<tracking::ReferenceSample> rows;
  rows.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r)
    rows.push_back({table.at(r, c[0]), table.at(r, c[1]), table.at(r, c[2]), table.at(r, c[3]),
                    table.at(r, c[4]), table.at(r, c[5])});
  return rows;
}

/// Loads a samples reference CSV (see parse_reference_csv()); \throws InputError also when it
/// cannot be read.
inline std::vector<tracking::ReferenceSample> load_reference_csv(const std::string &path) {
  return parse_reference_csv(detail::read_csv_file(path, "reference CSV", kReferenceTooLargeHint), path);
}

/// What parse_tracking() leaves to the files a tracking file names (`source`: the tracking file,
/// for messages): reads a samples reference's CSV (which must cover [0, duration]) into
/// tr.samples and checks that the controller's parameter file exists.
/// \throws InputError for those files.
inline void read_tracking_files(Tracking &tr, const std::string &source) {
  std::error_code ec;
  if (!tr.controller_params_file.empty() && !std::filesystem::exists(tr.controller_params_file, ec))
    throw InputError(source + ": controller.params names '" + tr.controller_params_file +
                     "', which does not exist (a relative path is taken from the tracking file's directory)");
  if (tr.reference_kind == tracking::ReferenceKind::Samples) {
    tr.samples = load_reference_csv(tr.samples_file);
    const double first = tr.samples.front().t, last = tr.samples.back().t;
    if (first > 0.0 || last < tr.duration)
      throw InputError(tr.samples_file + ": the samples run from t = " + run::summary_number(first) + " to " +
                       run::summary_number(last) + " s; the tracking run " + source +
                       " needs them from t <= 0 to t >= " + "duration = " + run::summary_number(tr.duration) +
                       " s");
  }
}

/// Loads a tracking file (see parse_tracking()), resolving its relative paths against its own
/// directory, then read_tracking_files().
/// \throws InputError for everything parse_tracking() and read_tracking_files() refuse.
inline Tracking load_tracking_file(const std::string &path) {
  const std::string text = detail::read_text_file(path, "tracking file");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  Tracking tr = parse_tracking(text, path, dir.empty() ? std::string(".") : dir);
  read_tracking_files(tr, path);
  return tr;
}

} // namespace io
} // namespace ricimaf
