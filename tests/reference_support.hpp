/// \file reference_support.hpp
/// \brief Test support: read the reference CSVs of tests/reference/ and compare computed rows
///        with them by the rule of tests/reference/README.md, "Tolerance to expect".
///
/// General on purpose (simulate and inverse cases, the library and the CLI): a table is a header
/// plus rows of numbers; computed rows come either as such a table (e.g. a CSV the CLI wrote) or as
/// ricimaf::TrajectoryRow values turned into one by table_from_rows().
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "ricimaf/trajectory.hpp"

namespace ricimaf_test {

/// A CSV: column names and rows of numbers (`inf`, `-inf`, `nan` allowed).
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  /// Index of a column, or -1.
  int find(const std::string &name) const {
    for (std::size_t j = 0; j < columns.size(); ++j)
      if (columns[j] == name) return int(j);
    return -1;
  }
  /// Index of a column; throws if there is none.
  int column(const std::string &name) const {
    const int j = find(name);
    if (j < 0) throw std::runtime_error("no column '" + name + "'");
    return j;
  }
  double at(std::size_t row, const std::string &name) const {
    return rows.at(row).at(std::size_t(column(name)));
  }
};

/// A number as written by Python's repr, C's printf or the CLI: also `inf`, `-inf`, `nan`.
inline double parse_number(const std::string &text) {
  std::string s;
  for (char c : text)
    if (c != ' ' && c != '\t' && c != '\r') s += c;
  if (s == "inf" || s == "+inf" || s == "Infinity") return std::numeric_limits<double>::infinity();
  if (s == "-inf" || s == "-Infinity") return -std::numeric_limits<double>::infinity();
  if (s == "nan" || s == "NaN" || s == "-nan") return std::numeric_limits<double>::quiet_NaN();
  char *end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) throw std::runtime_error("not a number: '" + text + "'");
  return v;
}

/// Parses CSV text: one header line, then rows with as many fields.
inline Table parse_csv(std::istream &in, const std::string &what = "CSV") {
  Table t;
  std::string line;
  auto split = [](const std::string &l) {
    std::vector<std::string> f;
    std::stringstream ss(l);
    std::string item;
    while (std::getline(ss, item, ','))
      f.push_back(item);
    if (!l.empty() && l.back() == ',') f.emplace_back();
    return f;
  };
  if (!std::getline(in, line)) throw std::runtime_error(what + ": empty");
  for (std::string &name : split(line)) {
    std::string n;
    for (char c : name)
      if (c != ' ' && c != '\r') n += c;
    t.columns.push_back(n);
  }
  std::size_t lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != t.columns.size())
      throw std::runtime_error(what + ": line " + std::to_string(lineno) + " has " +
                               std::to_string(f.size()) + " fields, the header " +
                               std::to_string(t.columns.size()));
    std::vector<double> row;
    row.reserve(f.size());
    for (const std::string &x : f)
      row.push_back(parse_number(x));
    t.rows.push_back(std::move(row));
  }
  return t;
}

inline Table read_csv(const std::string &path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return parse_csv(in, path);
}

/// Path of a file in tests/reference/ of the source tree (RICIMAF_SOURCE_DIR is set by the
/// test helper in tests/CMakeLists.txt).
inline std::string reference_path(const std::string &file) {
  return std::string(RICIMAF_SOURCE_DIR) + "/tests/reference/" + file;
}

/// The docs/files.md columns: the 23 fixed ones, then the 6 load columns (the names of the
/// coordinates, rates, torques, multipliers and contacts from the robot's layout).
inline const std::vector<std::string> &trajectory_columns() {
  static const std::vector<std::string> cols = [] {
    namespace layout = ricimaf::layout;
    std::vector<std::string> c = {"t"};
    for (const auto &q : layout::coordinates)
      c.push_back(q.name);
    for (const auto &r : layout::rates)
      c.push_back(r.name);
    c.insert(c.end(), {"v", "omega"});
    for (const auto &t : layout::torques)
      c.push_back(t.name);
    for (const auto &m : layout::multipliers)
      c.push_back(m.name);
    c.insert(c.end(), {"kinetic_energy", "constraint_residual"});
    for (const auto &n : layout::normal_loads)
      c.push_back(n.name);
    for (const auto &g : layout::grips)
      c.push_back(g.name);
    return c;
  }();
  return cols;
}

/// One ricimaf::TrajectoryRow as values in trajectory_columns() order.
inline std::vector<double> row_values(const ricimaf::TrajectoryRow &r) {
  std::vector<double> v;
  v.reserve(29);
  v.push_back(r.t);
  for (int i = 0; i < 7; ++i)
    v.push_back(r.q[i]);
  for (int i = 3; i < 7; ++i)
    v.push_back(r.qdot[i]); // dtheta_r, dtheta_l, dsigma, dtheta_c
  v.push_back(r.u);
  v.push_back(r.omega);
  v.push_back(r.tau[0]);
  v.push_back(r.tau[1]);
  for (int i = 0; i < 5; ++i)
    v.push_back(r.lambda[i]);
  v.push_back(r.kinetic_energy);
  v.push_back(r.constraint_residual);
  v.push_back(r.loads.normal_r);
  v.push_back(r.loads.normal_l);
  v.push_back(r.loads.normal_caster);
  v.push_back(r.loads.grip_r);
  v.push_back(r.loads.grip_l);
  v.push_back(r.loads.grip_caster);
  return v;
}

/// Computed rows as a table with the docs/files.md header.
inline Table table_from_rows(const std::vector<ricimaf::TrajectoryRow> &rows) {
  Table t;
  t.columns = trajectory_columns();
  for (const auto &r : rows)
    t.rows.push_back(row_values(r));
  return t;
}

/// Result of compare_to_reference(): pass/fail, and the worst entry relative to its allowance.
struct Comparison {
  bool ok = true;
  double worst_ratio = 0.0; ///< max over compared entries of |actual - expected| / allowance (inf: mismatch)
  std::string worst_column;
  std::size_t worst_row = 0;
  double worst_t = 0.0, worst_actual = 0.0, worst_expected = 0.0, worst_allowance = 0.0;
  std::string problem; ///< a structural problem (missing column, row count, times), empty if none
  /// One line for a test log.
  std::string summary() const {
    char buf[512];
    if (!problem.empty()) return "comparison impossible: " + problem;
    std::snprintf(
        buf, sizeof buf,
        "%s: worst %s at row %zu (t = %.6g s): actual %.17g, expected %.17g, allowance %.3g, ratio %.3g",
        ok ? "PASS" : "FAIL", worst_column.c_str(), worst_row, worst_t, worst_actual, worst_expected,
        worst_allowance, worst_ratio);
    return buf;
  }
};

/// The rule of tests/reference/README.md "Tolerance to expect", at every row, for every column of
/// `expected` the rule covers (constraint_residual and unknown columns are not compared):
/// - states `x`..`dtheta_c`, `v`, `omega`: |a - e| <= 1e-6 max(1, max_rows |e|);
/// - `lambda_*`: |a - e| <= 1e-5 (max_rows |e| + 1e-3 N);
/// - `kinetic_energy`: |a - e| <= 1e-6 max_rows |e|;
/// - `tau_*`: |a - e| <= 1e-6 N m;
/// - `normal_*`: |a - e| <= 1e-6 m g, m g = normal_r + normal_l + normal_caster of the first row;
/// - `grip_*`: where both are finite, |a - e| <= 1e-5 (max finite |e| + 1e-3) + |e| 1e-6 m g / N
///   (N: that contact's expected normal load); inf must meet inf, a finite value a finite one.
/// - the stepper columns of `drive` (when `expected` has them): `theta_cmd_*` by the state rule;
///   `load_angle_*` by the wheel angle's rule carried through delta = N_r N (theta_cmd - theta),
///   |a - e| <= 1e-6 N_r N max(1, max |e| of theta and of theta_cmd on that side), with
///   `electrical_per_wheel` = N_r N; `lost_steps_*` exactly (a row whose expected load angle is
///   within the load-angle allowance of an odd multiple of pi is excused); `torque_limit_*` by the
///   lambda rule.
/// - the electrical columns (docs/model.md section 15) `current_*`, `voltage_*`: |a - e| <= 1e-5 max(1,
///   max_rows |e|) (tests/reference/README.md, electrical cases).
/// A NaN on one side only, or a non-finite value in a column that must be finite, is a mismatch.
/// The times must agree to 1e-9 s and the row counts exactly.
inline Comparison
compare_to_reference(const Table &expected, const Table &actual,
                     double electrical_per_wheel = std::numeric_limits<double>::quiet_NaN()) {
  Comparison c;
  auto structural = [&](const std::string &p) {
    c.ok = false;
    c.worst_ratio = std::numeric_limits<double>::infinity();
    c.problem = p;
    return c;
  };
  if (expected.rows.size() != actual.rows.size())
    return structural("row counts differ: expected " + std::to_string(expected.rows.size()) + ", actual " +
                      std::to_string(actual.rows.size()));
  const int et = expected.find("t"), at = actual.find("t");
  if (et < 0 || at < 0) return structural("no column 't'");
  for (std::size_t i = 0; i < expected.rows.size(); ++i)
    if (!(std::fabs(expected.rows[i][std::size_t(et)] - actual.rows[i][std::size_t(at)]) <= 1e-9))
      return structural("the time of row " + std::to_string(i) + " differs");

  // the state columns: the coordinates and their rates (the robot's layout), the body twist
  auto is_state = [](const std::string &n) {
    return ricimaf::layout::coordinate_index(n) >= 0 ||
           ricimaf::layout::index_of(ricimaf::layout::rates, n) >= 0 || n == "v" || n == "omega";
  };
  auto starts = [](const std::string &n, const char *p) { return n.rfind(p, 0) == 0; };

  double mg = std::numeric_limits<double>::quiet_NaN();
  const int enr = expected.find("normal_r"), enl = expected.find("normal_l"),
            enc = expected.find("normal_caster");
  if (enr >= 0 && enl >= 0 && enc >= 0 && !expected.rows.empty())
    mg = expected.rows[0][std::size_t(enr)] + expected.rows[0][std::size_t(enl)] +
         expected.rows[0][std::size_t(enc)];

  auto consider = [&](const std::string &col, std::size_t i, double a, double e, double allowance) {
    double ratio;
    if (std::isnan(a) && std::isnan(e))
      ratio = 0.0;
    else if (std::isinf(e) || std::isinf(a))
      ratio = (a == e) ? 0.0 : std::numeric_limits<double>::infinity();
    else if (std::isnan(a) || std::isnan(e))
      ratio = std::numeric_limits<double>::infinity();
    else
      ratio = std::fabs(a - e) / allowance;
    if (ratio > c.worst_ratio || c.worst_column.empty()) {
      c.worst_ratio = ratio;
      c.worst_column = col;
      c.worst_row = i;
      c.worst_t = expected.rows[i][std::size_t(et)];
      c.worst_actual = a;
      c.worst_expected = e;
      c.worst_allowance = allowance;
    }
  };

  // the largest finite |expected| of a column (0 when it has none)
  auto column_max = [&](int j) {
    double m = 0.0;
    for (const auto &row : expected.rows)
      if (std::isfinite(row[std::size_t(j)])) m = std::fmax(m, std::fabs(row[std::size_t(j)]));
    return m;
  };
  for (std::size_t j = 0; j < expected.columns.size(); ++j) {
    const std::string &name = expected.columns[j];
    const bool load_angle = starts(name, "load_angle_"), lost = starts(name, "lost_steps_");
    if (load_angle || lost) {
      if (!std::isfinite(electrical_per_wheel))
        return structural("'" + name + "' needs N_r N (compare_to_reference's electrical_per_wheel)");
      const std::string side = name.substr(name.size() - 2); // "_r" or "_l"
      const int jth = expected.find("theta" + side), jcmd = expected.find("theta_cmd" + side),
                jdelta = expected.find("load_angle" + side);
      if (jth < 0 || jcmd < 0 || jdelta < 0) return structural("'" + name + "' without its angles");
      const int ja = actual.find(name);
      if (ja < 0) return structural("the computed rows have no column '" + name + "'");
      const double delta_allow =
          1e-6 * electrical_per_wheel * std::fmax(1.0, std::fmax(column_max(jth), column_max(jcmd)));
      for (std::size_t i = 0; i < expected.rows.size(); ++i) {
        const double e = expected.rows[i][j], a = actual.rows[i][std::size_t(ja)];
        if (load_angle) {
          consider(name, i, a, e, delta_allow);
          continue;
        }
        const double d = expected.rows[i][std::size_t(jdelta)], pi = 3.14159265358979323846;
        const double odd = (2.0 * std::floor(d / (2.0 * pi)) + 1.0) * pi; // the odd multiple of pi nearest d
        if (std::fabs(d - odd) <= delta_allow) continue;                  // where the rounding may flip
        consider(name, i, a, e, std::numeric_limits<double>::min());      // exact
      }
      continue;
    }
    const bool grip = starts(name, "grip_");
    const bool limit = starts(name, "torque_limit_"), cmd = starts(name, "theta_cmd_");
    const bool phase = starts(name, "current_") || starts(name, "voltage_"); // docs/model.md section 15
    if (!(is_state(name) || starts(name, "lambda_") || name == "kinetic_energy" || starts(name, "tau_") ||
          starts(name, "normal_") || grip || limit || cmd || phase))
      continue;
    const int ja = actual.find(name);
    if (ja < 0) return structural("the computed rows have no column '" + name + "'");
    double emax = 0.0; // largest finite |expected| in the column
    for (const auto &row : expected.rows)
      if (std::isfinite(row[j])) emax = std::fmax(emax, std::fabs(row[j]));
    int jn = -1; // for grip_*: the matching normal_* column of the expected table
    if (grip) {
      jn = expected.find("normal_" + name.substr(5));
      if (jn < 0 || !std::isfinite(mg)) return structural("'" + name + "' without normal loads to scale it");
    }
    for (std::size_t i = 0; i < expected.rows.size(); ++i) {
      const double e = expected.rows[i][j], a = actual.rows[i][std::size_t(ja)];
      double allow;
      if (is_state(name) || cmd)
        allow = 1e-6 * std::fmax(1.0, emax);
      else if (phase) // the electrical cases' rule: 1e-5 of the column's largest |value| (at least 1)
        allow = 1e-5 * std::fmax(1.0, emax);
      else if (starts(name, "lambda_") || limit)
        allow = 1e-5 * (emax + 1e-3);
      else if (name == "kinetic_energy")
        allow = 1e-6 * emax;
      else if (starts(name, "tau_"))
        allow = 1e-6;
      else if (starts(name, "normal_"))
        allow = 1e-6 * mg;
      else
        allow =
            1e-5 * (emax + 1e-3) + std::fabs(e) * 1e-6 * mg / std::fabs(expected.rows[i][std::size_t(jn)]);
      if (!(allow > 0.0)) allow = std::numeric_limits<double>::min(); // e.g. T = 0 on every row: exact
      consider(name, i, a, e, allow);
    }
  }
  c.ok = c.worst_ratio <= 1.0;
  return c;
}

} // namespace ricimaf_test
