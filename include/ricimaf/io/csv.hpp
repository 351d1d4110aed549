/// \file csv.hpp
/// \brief The trajectory CSV of INTERFACE.md: the header and one line per TrajectoryRow, numbers
///        in the shortest form that reads back to the same double. Part of `ricimaf::io`.
#pragma once

#include <charconv>
#include <cmath>
#include <ostream>
#include <string>

#include "ricimaf/trajectory.hpp"

namespace ricimaf {
namespace io {

/// Number of columns: the 23 fixed ones of INTERFACE.md and the 6 load columns.
constexpr int kCsvColumns = 29;

/// The header line (without the line end): the 23 fixed INTERFACE.md columns, then
/// normal_r, normal_l, normal_caster, grip_r, grip_l, grip_caster.
inline const char *csv_header() {
  return "t,x,y,psi,theta_r,theta_l,sigma,theta_c,"
         "dtheta_r,dtheta_l,dsigma,dtheta_c,v,omega,tau_r,tau_l,"
         "lambda_lat,lambda_r,lambda_l,lambda_caster_roll,lambda_caster_lat,"
         "kinetic_energy,constraint_residual,"
         "normal_r,normal_l,normal_caster,grip_r,grip_l,grip_caster";
}

/// Appends `v` to `out` in the shortest decimal form that strtod reads back to exactly `v`
/// (std::to_chars, locale-independent): 0.01, 1e-05, 290.59204339656475. Non-finite values are
/// written inf, -inf and nan (never -nan), as the reference CSVs and Python's float() read them.
inline void append_number(std::string &out, double v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char buf[32]; // the longest shortest form, "-2.2250738585072014e-308", is 24 characters
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// `v` formatted as append_number() does.
inline std::string format_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

/// One CSV line for `row`, in header order, without the line end.
inline std::string csv_line(const TrajectoryRow &row) {
  std::string s;
  s.reserve(kCsvColumns * 24);
  auto put = [&s](double v) {
    if (!s.empty()) s += ',';
    append_number(s, v);
  };
  put(row.t);
  for (int i = 0; i < NQ; ++i)
    put(row.q[i]);
  for (int i = THETA_R; i < NQ; ++i)
    put(row.qdot[i]); // dtheta_r, dtheta_l, dsigma, dtheta_c
  put(row.u);
  put(row.omega);
  put(row.tau[0]);
  put(row.tau[1]);
  for (int i = 0; i < NC; ++i)
    put(row.lambda[i]);
  put(row.kinetic_energy);
  put(row.constraint_residual);
  put(row.loads.normal_r);
  put(row.loads.normal_l);
  put(row.loads.normal_caster);
  put(row.loads.grip_r);
  put(row.loads.grip_l);
  put(row.loads.grip_caster);
  return s;
}

/// Writes the header line and '\n' to `os`.
inline void write_csv_header(std::ostream &os) {
  os << csv_header() << '\n';
}

/// Writes one row and '\n' to `os` (no flush: flushing each row is the caller's choice).
inline void write_csv_row(std::ostream &os, const TrajectoryRow &row) {
  const std::string line = csv_line(row);
  os.write(line.data(), std::streamsize(line.size()));
  os.put('\n');
}

} // namespace io
} // namespace ricimaf
