/// \file csv_table.hpp
/// \brief The one reader of CSV files of named columns (a logged run, a samples reference): a
///        header line naming the columns, then one row of numbers per line, read into a
///        run::ColumnTable with the bad-input rules of the YAML loaders. Part of `ricimaf::io`.
///
/// What a file may hold is the caller's CsvColumns: the columns it knows (name and unit, e.g.
/// run::standard_columns().info()), those it needs, whether another name is an error or skipped,
/// and where inf, -inf and nan are allowed. `t` is always needed and its values must increase
/// strictly. The numbers are read as the CSV writer writes them (io/csv.hpp: shortest round-trip
/// decimals, inf, -inf, nan) and as the YAML loaders read them (detail::parse_number: any decimal
/// notation, .inf, .nan). A UTF-8 byte order mark at the start is skipped; a line may end in
/// "\r\n"; blank lines are skipped; spaces and tabs around a field are ignored. Fields are not
/// quoted (no ricimaf column name needs it).
///
/// Every problem is an InputError naming the file and line, the column, the value as written
/// (cut to 80 bytes) and what is allowed: a file larger than kMaxInputBytes, an empty file, a
/// blank line before the header, a column named twice, an unknown column (unless skipped), a
/// missing column, a row with fewer or more fields than the header, a field that is not a
/// number, a non-finite value where it is not allowed, a time not after the previous row's, a
/// header without rows.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/run/memory_sink.hpp"
#include "ricimaf/run/recorder.hpp"
#include "ricimaf/run/summary.hpp"

namespace ricimaf {
namespace io {

/// What a CSV of named columns may hold (see the file comment).
struct CsvColumns {
  /// The kind of file, for messages: "log", "reference CSV".
  std::string what = "CSV";
  /// The columns a file may have, with their units (a message says "expected a finite number (m)"
  /// where the unit is given). The table's columns carry these units.
  std::vector<run::ColumnInfo> known;
  /// The columns a file must have (t is always needed, whether listed or not).
  std::vector<std::string> required;
  /// A column the header names that is not in `known`: skipped (true) or an InputError (false).
  bool skip_unknown = false;
  /// The columns whose values may be inf, -inf or nan (never t); every other value must be finite.
  std::vector<std::string> non_finite;
  /// The header as messages describe it ("expected a header t,x,y"); empty: the required names,
  /// comma-separated, then ",..." when other columns may follow.
  std::string header;
  /// Optional: called for each row once its numbers are read and its t checked, before it is
  /// kept, with the table of the rows before it, the row's values (in the table's column order)
  /// and "file:line" for a message; it throws InputError to refuse the row (a samples
  /// reference's heading continuity).
  std::function<void(const run::ColumnTable &before, const double *row, const std::string &at)> check_row;
  /// What the message of a text over the input cap suggests (detail::too_large()).
  const char *too_large_hint = detail::kSplitProfileHint;
};

/// A CSV read by parse_csv_table(): the columns kept (in the header's order, unknown ones
/// skipped) and the file line of each row, for the caller's own messages about a row.
struct CsvTable {
  run::ColumnTable table;         ///< the columns read, by name
  std::vector<std::size_t> lines; ///< lines[k]: the line (from 1) of row k
};

namespace detail {

/// Reads one CSV field as a number: put_number()'s inf, -inf, nan (and +inf) or anything
/// parse_number() reads. \return false when it is not a number; `overflow` as parse_number().
inline bool parse_csv_number(const std::string &text, double &out, bool &overflow) {
  overflow = false;
  if (text == "inf" || text == "+inf" || text == "-inf") {
    out = text[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return true;
  }
  if (text == "nan") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  return parse_number(text, out, &overflow);
}

/// The text of the CSV file `path` (read_text_file(), but a directory is "expected a CSV file");
/// `what` names it in messages ("log").
inline std::string read_csv_file(const std::string &path, const std::string &what,
                                 const char *too_large_hint = kSplitProfileHint) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot read " + what + " '" + path + "': it is a directory; expected a CSV file");
  return read_text_file(path, what.c_str(), too_large_hint);
}

/// `names` joined by `sep`.
inline std::string joined(const std::vector<std::string> &names, const char *sep) {
  std::string out;
  for (const std::string &n : names)
    out += (out.empty() ? "" : sep) + n;
  return out;
}

} // namespace detail

/// Parses the text of a CSV of named columns (see the file comment).
/// \param text   the file's text.
/// \param spec   the columns wanted (names, units, which are required).
/// \param source the file name to put in messages.
/// \throws InputError naming source:line, the column, the value and what is allowed.
inline CsvTable parse_csv_table(const std::string &text, const std::string &source, const CsvColumns &spec) {
  const std::string &what = spec.what;
  if (text.size() > kMaxInputBytes)
    throw InputError(detail::too_large(source + ": the " + what, spec.too_large_hint));
  std::vector<std::string> required = spec.required;
  if (std::find(required.begin(), required.end(), "t") == required.end())
    required.insert(required.begin(), "t");
  std::string header_text = spec.header;
  if (header_text.empty()) {
    header_text = detail::joined(required, ",");
    if (spec.skip_unknown || spec.known.size() > required.size()) header_text += ",...";
  }
  const auto known_index = [&](const std::string &name) {
    for (std::size_t k = 0; k < spec.known.size(); ++k)
      if (spec.known[k].name == name) return int(k);
    return -1;
  };
  // A UTF-8 byte order mark (a spreadsheet's "CSV UTF-8" export) is not part of the first name.
  std::size_t pos = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  std::size_t line_no = 0;
  bool have_header = false;
  std::size_t header_fields = 0;
  std::vector<int> field_column; // per header field: its column in the table, or -1 (skipped)
  std::vector<bool> finite_only; // per table column
  int t_column = -1;
  CsvTable out;
  std::vector<std::string> fields;
  std::vector<double> row;
  std::vector<std::size_t> check_order; // the header fields kept, in the order they are checked
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string at = source + ":" + std::to_string(line_no);
    if (line.find_first_not_of(" \t") == std::string::npos) {
      if (!have_header)
        throw InputError(at + ": an empty line where the header (" + header_text + ") should be");
      continue; // blank lines between or after the rows
    }
    fields.clear();
    std::size_t a = 0;
    for (;;) {
      const std::size_t b = line.find(',', a);
      std::string f = line.substr(a, b == std::string::npos ? std::string::npos : b - a);
      const std::size_t f0 = f.find_first_not_of(" \t"), f1 = f.find_last_not_of(" \t");
      fields.push_back(f0 == std::string::npos ? std::string() : f.substr(f0, f1 - f0 + 1));
      if (b == std::string::npos) break;
      a = b + 1;
    }
    if (!have_header) {
      have_header = true;
      header_fields = fields.size();
      {
        // the first name that comes again (a set: a header of 10^5 names costs no 10^10 comparisons)
        std::map<std::string, int> count;
        for (const std::string &f : fields)
          ++count[f];
        for (const std::string &f : fields)
          if (count[f] > 1)
            throw InputError(at + ": the column " + detail::cut(f) + " is named twice in the header");
      }
      std::string missing;
      for (const std::string &r : required)
        if (std::find(fields.begin(), fields.end(), r) == fields.end())
          missing += (missing.empty() ? "" : ", ") + r;
      if (!missing.empty())
        throw InputError(at + ": the header has no column(s) " + missing + "; a " + what + " needs " +
                         detail::joined(required, ", ") + " (header: " + detail::cut(line) + ")");
      std::vector<run::ColumnInfo> columns;
      for (const std::string &name : fields) {
        const int k = known_index(name);
        const bool needed = std::find(required.begin(), required.end(), name) != required.end();
        if (k < 0 && !needed && spec.skip_unknown) {
          field_column.push_back(-1);
          continue;
        }
        if (k < 0 && !needed) {
          std::vector<std::string> names;
          for (const run::ColumnInfo &c : spec.known)
            names.push_back(c.name);
          throw InputError(at + ": unknown column '" + detail::cut(name) +
                           "' in the header; the columns of a " + what + " are " +
                           detail::joined(names, ", "));
        }
        field_column.push_back(int(columns.size()));
        if (name == "t") t_column = int(columns.size());
        columns.push_back({name, k >= 0 ? spec.known[std::size_t(k)].unit : std::string()});
        finite_only.push_back(name == "t" || std::find(spec.non_finite.begin(), spec.non_finite.end(),
                                                       name) == spec.non_finite.end());
      }
      // Room for every row at once: a row is a line of header_fields - 1 commas, a digit at least
      // for each of the w kept columns (a skipped field may be empty) and a line end, so at least
      // header_fields + w >= 2 w bytes; the table (8 w bytes a row) takes at most 4 bytes a byte of
      // text (16 MiB at the size cap), however many blank lines follow.
      const std::size_t rest = text.size() - std::min(pos, text.size()), w = columns.size();
      const std::size_t most_rows = std::min<std::size_t>(
          std::size_t(std::count(text.begin() + std::ptrdiff_t(text.size() - rest), text.end(), '\n')) + 1,
          rest / (header_fields + w) + 1);
      out.table = run::ColumnTable(std::move(columns), most_rows);
      out.lines.reserve(most_rows);
      row.resize(out.table.width());
      // the fields are checked in the order of spec.known (then the header's), so that of two bad
      // values in a row the message names the same one whatever the order of the columns
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (field_column[i] >= 0) check_order.push_back(i);
      std::stable_sort(check_order.begin(), check_order.end(), [&](std::size_t x, std::size_t y) {
        const auto rank = [&](std::size_t i) {
          const int k = known_index(fields[i]);
          return k < 0 ? spec.known.size() : std::size_t(k);
        };
        return rank(x) < rank(y);
      });
      continue;
    }
    if (fields.size() != header_fields)
      throw InputError(at + ": " + std::to_string(fields.size()) + " fields where the header has " +
                       std::to_string(header_fields));
    for (const std::size_t i : check_order) {
      const int c = field_column[i];
      const run::ColumnInfo &col = out.table.columns()[std::size_t(c)];
      const std::string unit = col.unit.empty() ? std::string() : " (" + col.unit + ")";
      const std::string &f = fields[i];
      double x = 0.0;
      bool overflow = false;
      const bool number = detail::parse_csv_number(f, x, overflow);
      if (finite_only[std::size_t(c)]) {
        if (!number || overflow || !std::isfinite(x))
          throw InputError(at + ": column " + col.name + " = '" + detail::cut(f) +
                           "' is not a finite number; expected a finite number" + unit);
      } else if (!number) {
        throw InputError(at + ": column " + col.name + " = '" + detail::cut(f) +
                         "' is not a number; expected a number" + unit + ", or inf, -inf, nan");
      } else if (overflow) {
        throw InputError(at + ": column " + col.name + " = '" + detail::cut(f) +
                         "' is too large for a double (magnitude above 1.8e308); expected a number" + unit +
                         ", or inf, -inf, nan");
      }
      row[std::size_t(c)] = x;
    }
    const std::size_t n = out.table.rows();
    if (n > 0) {
      const double t = row[std::size_t(t_column)], before = out.table.at(n - 1, std::size_t(t_column));
      if (!(t > before))
        throw InputError(at + ": t = " + run::summary_number(t) + " is not after the previous row's t = " +
                         run::summary_number(before) + "; the times must be strictly increasing");
    }
    if (spec.check_row) spec.check_row(out.table, row.data(), at);
    out.table.append(row.data());
    out.lines.push_back(line_no);
  }
  if (!have_header)
    throw InputError(source + ": the " + what + " is empty; expected a header " + header_text);
  if (out.table.rows() == 0) throw InputError(source + ": the " + what + " has a header but no rows");
  return out;
}

/// Reads the CSV file `path` (see parse_csv_table()).
/// \throws InputError also when it is a directory or cannot be read.
inline CsvTable load_csv_table(const std::string &path, const CsvColumns &spec) {
  return parse_csv_table(detail::read_csv_file(path, spec.what), path, spec);
}

/// What a logged run may hold (issue #24, docs/files.md "Identification"): t and any of the
/// trajectory columns `columns` (by default the 29 of simulate and inverse,
/// run::standard_columns()), another name being an error; every value finite.
inline CsvColumns log_columns(std::vector<run::ColumnInfo> columns = run::standard_columns().info()) {
  CsvColumns spec;
  spec.what = "log";
  spec.known = std::move(columns);
  spec.required = {"t"};
  return spec;
}

/// Reads a logged run (load_csv_table() with log_columns(columns)): a header such as "t,x,y,psi",
/// then one row a line.
inline CsvTable load_log(const std::string &path,
                         std::vector<run::ColumnInfo> columns = run::standard_columns().info()) {
  return load_csv_table(path, log_columns(std::move(columns)));
}

} // namespace io
} // namespace ricimaf
