/// \file csv.hpp
/// \brief The trajectory CSV of INTERFACE.md: the header and one line per TrajectoryRow, numbers
///        in the shortest form that reads back to the same double. Part of `ricimaf::io`.
#pragma once

#include <charconv>
#include <cstring>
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

/// Longest text of one number: the shortest round-trip form of a double has at most 24
/// characters ("-2.2250738585072014e-308").
constexpr int kNumberChars = 24;
/// Room for one CSV row: every number, a comma each and the line end.
constexpr int kCsvRowChars = kCsvColumns * (kNumberChars + 1) + 1;

/// Writes `v` at `p` in the shortest decimal form that strtod reads back to exactly `v`
/// (std::to_chars, locale-independent): 0.01, 1e-05, 290.59204339656475. Non-finite values are
/// written inf, -inf and nan (never -nan), as the reference CSVs and Python's float() read them.
/// \return the end of the text; at most kNumberChars characters are written.
inline char *put_number(char *p, double v) {
  if (std::isnan(v)) {
    std::memcpy(p, "nan", 3);
    return p + 3;
  }
  if (std::isinf(v)) {
    if (v < 0) *p++ = '-';
    std::memcpy(p, "inf", 3);
    return p + 3;
  }
  return std::to_chars(p, p + kNumberChars, v).ptr;
}

/// Appends `v` to `out` as put_number() writes it.
inline void append_number(std::string &out, double v) {
  char buf[kNumberChars];
  out.append(buf, put_number(buf, v));
}

/// `v` formatted as put_number() does.
inline std::string format_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

/// Writes `row` at `p` in header order, comma-separated, without the line end; `p` must have room
/// for kCsvRowChars characters. \return the end of the text.
inline char *put_csv_row(char *p, const TrajectoryRow &row) {
  char *const start = p;
  auto put = [&p, start](double v) {
    if (p != start) *p++ = ',';
    p = put_number(p, v);
  };
  put(row.t);
  for (int i = 0; i < NQ; ++i)
    put(row.q[i]);
  for (int i = coord::THETA_R; i < NQ; ++i)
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
  return p;
}

/// One CSV line for `row`, in header order, without the line end.
inline std::string csv_line(const TrajectoryRow &row) {
  char buf[kCsvRowChars];
  return std::string(buf, put_csv_row(buf, row));
}

/// Writes the header line and '\n' to `os`.
inline void write_csv_header(std::ostream &os) {
  os << csv_header() << '\n';
}

/// Writes one row and '\n' to `os` in one call, from a stack buffer (no flush: flushing is the
/// caller's choice).
inline void write_csv_row(std::ostream &os, const TrajectoryRow &row) {
  char buf[kCsvRowChars];
  char *end = put_csv_row(buf, row);
  *end++ = '\n';
  os.write(buf, std::streamsize(end - buf));
}

} // namespace io
} // namespace ricimaf
