/// \file identify_report.hpp
/// \brief The report of `identify` as YAML (docs/files.md "Identification: identify", docs/model.md
///        section 16), and its human-readable summary (part of `ricimaf::commands`: text only, no
///        YAML library).
///
/// Layout: `parameters` (per fitted key: estimate, std_error, start, scale, bounds), then
/// `correlation` (rows in the order of `fit`), `chi2_reduced`, `singular_values`, `unresolved`,
/// `at_bound`, `experiments` (per experiment: holdout, observations, rms_before, rms_after), the
/// same figures also as the flat maps `estimates`, `std_errors`, `rms_before`, `rms_after` (the
/// layout of the reference answers, EXPECTED.yaml), and the fit's cost (iterations, simulations,
/// seconds). An infinite standard error (a key the data cannot determine) is `.inf`, a correlation
/// with such a key `.nan`.
#pragma once

#include <charconv>
#include <cmath>
#include <sstream>
#include <string>

#include "ricimaf/commands/identify.hpp"

namespace ricimaf {
namespace commands {

namespace detail {
/// A number as YAML reads it back: the shortest round-trip decimal, .inf, -.inf, .nan.
inline std::string yaml_number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}
/// A string as a double-quoted YAML scalar.
inline std::string yaml_quoted(const std::string &s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
inline std::string yaml_list(const std::vector<double> &v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    out += (i ? ", " : "") + yaml_number(v[i]);
  return out + "]";
}
} // namespace detail

/// The report of `r` as a YAML document.
inline std::string identify_report_yaml(const IdentifyResult &r) {
  using detail::yaml_number;
  std::string y = "# ricimaf-sim identify: the fit's report (docs/model.md section 16)\n";
  y += "fit: [";
  for (std::size_t i = 0; i < r.keys.size(); ++i)
    y += (i ? ", " : "") + r.keys[i];
  y += "]\nparameters:\n";
  for (std::size_t i = 0; i < r.keys.size(); ++i)
    y += "  " + r.keys[i] + ": {estimate: " + yaml_number(r.estimate[i]) +
         ", std_error: " + yaml_number(r.std_error[i]) + ", start: " + yaml_number(r.start[i]) +
         ", scale: " + yaml_number(r.scale[i]) + ", bounds: " + detail::yaml_list({r.lower[i], r.upper[i]}) +
         "}\n";
  y += "correlation:\n";
  for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
    std::vector<double> row;
    for (Eigen::Index j = 0; j < r.correlation.cols(); ++j)
      row.push_back(r.correlation(i, j));
    y += "  - " + detail::yaml_list(row) + "\n";
  }
  y += "chi2_reduced: " + yaml_number(r.chi2_reduced) + "\n";
  y += "chi2: " + yaml_number(r.chi2) + "\n";
  y += "chi2_start: " + yaml_number(r.chi2_start) + "\n";
  y += "observations: " + std::to_string(r.observations) + "\n";
  y += "singular_values: " + detail::yaml_list(r.singular_values) + "\n";
  y += "singular_values_note: of the weighted Jacobian d r / d (p / scale), descending\n";
  y += "singular_directions:   # column k of V: the direction of singular value k, in p / scale\n";
  for (Eigen::Index i = 0; i < r.singular_directions.rows(); ++i) {
    std::vector<double> row;
    for (Eigen::Index j = 0; j < r.singular_directions.cols(); ++j)
      row.push_back(r.singular_directions(i, j));
    y += "  - " + detail::yaml_list(row) + "\n";
  }
  y += "unresolved:";
  if (r.unresolved.empty()) y += " []";
  y += "\n";
  for (const std::string &u : r.unresolved)
    y += "  - " + detail::yaml_quoted(u) + "\n";
  y += "at_bound: [";
  for (std::size_t i = 0; i < r.at_bound.size(); ++i)
    y += (i ? ", " : "") + r.at_bound[i];
  y += "]\nexperiments:\n";
  for (const ExperimentFit &e : r.experiments)
    y += "  " + e.name + ": {holdout: " + (e.holdout ? "true" : "false") +
         ", observations: " + std::to_string(e.observations) + ", rms_before: " + yaml_number(e.rms_before) +
         ", rms_after: " + yaml_number(e.rms_after) + "}\n";
  const auto flat = [&](const char *name, auto value) {
    y += std::string(name) + ": {";
    for (std::size_t i = 0; i < r.keys.size(); ++i)
      y += (i ? ", " : "") + r.keys[i] + ": " + yaml_number(value(i));
    y += "}\n";
  };
  flat("estimates", [&](std::size_t i) { return r.estimate[i]; });
  flat("std_errors", [&](std::size_t i) { return r.std_error[i]; });
  for (const char *which : {"rms_before", "rms_after"}) {
    y += std::string(which) + ": {";
    for (std::size_t k = 0; k < r.experiments.size(); ++k)
      y += (k ? ", " : "") + r.experiments[k].name + ": " +
           yaml_number(std::string(which) == "rms_before" ? r.experiments[k].rms_before
                                                          : r.experiments[k].rms_after);
    y += "}\n";
  }
  y += "holdout: [";
  bool first = true;
  for (const ExperimentFit &e : r.experiments)
    if (e.holdout) y += (first ? "" : ", ") + e.name, first = false;
  y += "]\n";
  y += "iterations: " + std::to_string(r.iterations) + "\n";
  y += "simulations: " + std::to_string(r.simulations) + "\n";
  y += "seconds: " + yaml_number(r.seconds) + "\n";
  y += std::string("converged: ") + (r.converged ? "true" : "false") + "\n";
  y += "stop_reason: " + detail::yaml_quoted(r.stop_reason) + "\n";
  return y;
}

/// The human-readable summary of `r` (several lines, each ending in a line end).
inline std::string identify_summary(const IdentifyResult &r) {
  std::ostringstream s;
  s.precision(6);
  s << "ricimaf-sim identify: " << (r.converged ? "converged" : "NOT converged") << " after " << r.iterations
    << " iterations, " << r.simulations << " simulations, " << r.seconds << " s (" << r.stop_reason << ")\n";
  s << "  chi2_reduced " << r.chi2_reduced << " (chi2 " << r.chi2 << " over " << r.observations
    << " residuals; at the start " << r.chi2_start << ")\n";
  for (std::size_t i = 0; i < r.keys.size(); ++i) {
    s << "  " << r.keys[i] << " = " << r.estimate[i] << " +- ";
    if (std::isinf(r.std_error[i]))
      s << "inf (unresolved)";
    else
      s << r.std_error[i];
    s << "  (start " << r.start[i] << ")\n";
  }
  s << "  singular values:";
  for (double v : r.singular_values)
    s << " " << v;
  s << "\n  unresolved: " << (r.unresolved.empty() ? "none" : "");
  for (std::size_t i = 0; i < r.unresolved.size(); ++i)
    s << (i ? "; " : "") << r.unresolved[i];
  s << "\n  at bound: " << (r.at_bound.empty() ? "none" : "");
  for (std::size_t i = 0; i < r.at_bound.size(); ++i)
    s << (i ? ", " : "") << r.at_bound[i];
  s << "\n";
  for (const ExperimentFit &e : r.experiments)
    s << "  " << e.name << (e.holdout ? " (held out)" : "") << ": rms " << e.rms_before << " -> "
      << e.rms_after << " (" << e.observations << " residuals)\n";
  return s.str();
}

} // namespace commands
} // namespace ricimaf
