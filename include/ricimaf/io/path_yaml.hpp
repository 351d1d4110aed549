/// \file path_yaml.hpp
/// \brief The path file of `ricimaf-sim plan` (docs/files.md "Planning: plan", docs/model.md section
///        17), read into run::PathSpec: `reference:` as in the tracking file (its rate gives only
///        the direction round; a samples file is read for its x, y), `limits:` and `laps:`. Part
///        of `ricimaf::io`.
///
/// Every key is checked as in the other loaders: an unknown key, a key given twice, a value of the
/// wrong kind or out of its range (limits <= 0, reserves outside [0, 1), laps <= 0 or laps with a
/// samples path) are an InputError naming the file, line and column, the key, the value and what
/// is allowed. A relative samples file is taken from the path file's directory. What the geometry
/// itself must satisfy (no cusp, no repeated point, a positive length) is checked where the path
/// is built (plan/path.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ricimaf/io/csv_table.hpp"
#include "ricimaf/io/tracking_yaml.hpp"
#include "ricimaf/run/path_input.hpp"

namespace ricimaf {
namespace io {

/// The limits keys of a path file, in docs/files.md's order.
inline constexpr const char *kPathLimitKeys = "max_wheel_rate, max_wheel_accel, torque_reserve, grip_reserve";

/// Parses the text of a path file. A samples path has samples_file set and no samples
/// (load_path_file() reads them).
/// \param text     the file's text.
/// \param source   the file name for messages.
/// \param base_dir the directory a relative samples file is resolved against (empty: kept as written).
/// \throws InputError.
inline run::PathSpec parse_path(const std::string &text, const std::string &source,
                                const std::string &base_dir = "") {
  using detail::KeySet;
  using detail::where;
  const std::string top_keys = "reference, limits, laps";
  const YAML::Node root = detail::load_document(text, source, "path file");
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source + ": the path file is empty; expected the keys " + top_keys);
  if (!root.IsMap())
    throw InputError(where(source, root) + ": a path file is a mapping of the keys " + top_keys + ", not " +
                     detail::kind(root));
  run::PathSpec spec;
  KeySet seen;
  YAML::Node reference, limits, laps;
  for (const auto &entry : root) {
    const std::string key = detail::key_text(entry.first, source);
    const std::string at = where(source, entry.first);
    if (key == "reference" || key == "limits" || key == "laps") {
      seen.add(key, key, at);
      (key == "reference" ? reference : key == "limits" ? limits : laps) = entry.second;
    } else {
      throw detail::unknown_key(at, key, "a path file", top_keys);
    }
  }
  const std::string missing = detail::missing_keys(seen, {"reference", "limits"});
  if (!missing.empty())
    throw InputError(source + ": missing required key(s): " + missing +
                     " (reference: a mapping as in a tracking file; limits: a mapping of " + kPathLimitKeys +
                     ")");
  detail::read_reference(reference, source, base_dir, spec);
  {
    detail::require_map(limits, source, "limits", kPathLimitKeys, false);
    KeySet k;
    detail::for_each_entry(
        limits, source, "limits.", k,
        [&](const std::string &name, const std::string &full, const std::string &at, const YAML::Node &v) {
          if (name == "max_wheel_rate")
            spec.max_wheel_rate = detail::read_number(v, source, full, "a finite number > 0 (rad/s)", true);
          else if (name == "max_wheel_accel")
            spec.max_wheel_accel =
                detail::read_number(v, source, full, "a finite number > 0 (rad/s^2)", true);
          else if (name == "torque_reserve" || name == "grip_reserve") {
            const double r = detail::read_number(v, source, full, "a number in [0, 1)", false);
            if (!(r >= 0.0 && r < 1.0))
              throw InputError(
                  where(source, v) + ": " + full + " = " + detail::show(v) +
                  " is out of range; allowed: a number in [0, 1) (the fraction of the bound kept "
                  "in reserve)");
            (name == "torque_reserve" ? spec.torque_reserve : spec.grip_reserve) = r;
          } else
            throw detail::unknown_key(at, full, "limits", kPathLimitKeys);
        });
    const std::string lmissing =
        detail::missing_keys(k, {"max_wheel_rate", "max_wheel_accel", "torque_reserve", "grip_reserve"});
    if (!lmissing.empty())
      throw InputError(
          where(source, limits) + ": limits misses " + lmissing +
          " (max_wheel_rate in rad/s and max_wheel_accel in rad/s^2: > 0; the reserves: in [0, 1))");
  }
  if (seen.has("laps")) {
    if (spec.reference_kind == tracking::ReferenceKind::Samples)
      throw InputError(where(source, laps) + ": laps = " + detail::show(laps) +
                       " does not apply to a samples path (its file's path is driven once); remove it");
    spec.laps =
        detail::read_number(laps, source, "laps", "a finite number > 0 and at most 1000 (times round)", true);
    if (spec.laps > 1000.0)
      throw InputError(where(source, laps) + ": laps = " + detail::show(laps) +
                       " is out of range; allowed: a number > 0 and at most 1000 (times round)");
  }
  return spec;
}

/// The points of a samples path: a CSV with a header naming at least t, x and y (other columns,
/// such as a reference's psi, v, omega or a trajectory's, are ignored), t strictly increasing.
/// \throws InputError naming file:line, the column, the value and what is allowed.
inline std::vector<tracking::ReferenceSample> load_path_samples(const std::string &path) {
  CsvColumns spec;
  spec.what = "path samples CSV";
  spec.header = "t,x,y,...";
  for (const char *name : {"t", "x", "y"}) {
    spec.known.push_back({name, ""});
    spec.required.push_back(name);
  }
  spec.skip_unknown = true;
  spec.too_large_hint = kReferenceTooLargeHint;
  const run::ColumnTable table = load_csv_table(path, spec).table;
  const std::size_t ct = std::size_t(table.index("t")), cx = std::size_t(table.index("x")),
                    cy = std::size_t(table.index("y"));
  std::vector<tracking::ReferenceSample> rows;
  rows.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r)
    rows.push_back({table.at(r, ct), table.at(r, cx), table.at(r, cy), 0.0, 0.0, 0.0});
  return rows;
}

/// Loads a path file (parse_path(), relative paths from its directory) and a samples path's CSV.
/// \throws InputError.
inline run::PathSpec load_path_file(const std::string &path) {
  const std::string text = detail::read_text_file(path, "path file");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  run::PathSpec spec = parse_path(text, path, dir.empty() ? std::string(".") : dir);
  if (spec.reference_kind == tracking::ReferenceKind::Samples)
    spec.samples = load_path_samples(spec.samples_file);
  return spec;
}

} // namespace io
} // namespace ricimaf
