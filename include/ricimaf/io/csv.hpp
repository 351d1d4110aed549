/// \file csv.hpp
/// \brief The trajectory CSV of docs/files.md: numbers in the shortest form that reads back to the
///        same double, and rows of them (the columns come from a run::Recorder, whose header() is
///        the CSV header). Part of `ricimaf::io`.
#pragma once

#include <charconv>
#include <cstring>
#include <cmath>
#include <cstddef>
#include <string>

namespace ricimaf {
namespace io {

/// Longest text of one number: the shortest round-trip form of a double has at most 24
/// characters ("-2.2250738585072014e-308").
constexpr int kNumberChars = 24;
/// Room for one CSV row of `columns` numbers: every number, a comma each and the line end.
constexpr std::size_t csv_row_chars(std::size_t columns) {
  return columns * (kNumberChars + 1) + 1;
}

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

/// Writes the `n` values at `p`, comma-separated, without the line end; `p` must have room for
/// csv_row_chars(n) characters. \return the end of the text.
inline char *put_csv_values(char *p, const double *values, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) *p++ = ',';
    p = put_number(p, values[k]);
  }
  return p;
}

/// One CSV line of `n` values, without the line end.
inline std::string csv_line(const double *values, std::size_t n) {
  std::string line(csv_row_chars(n), '\0');
  line.resize(std::size_t(put_csv_values(&line[0], values, n) - line.data()));
  return line;
}

} // namespace io
} // namespace ricimaf
