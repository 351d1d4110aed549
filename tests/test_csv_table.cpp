// The CSV reader of named columns (ricimaf/io/csv_table.hpp), as the identification of issue #24
// reads a logged run with it: the logs of the public dataset, every reference CSV read alike by
// the test support's own strtod reader, the writer's numbers read back bit for bit, and every bad
// input refused with the file, the line, the column, the value and what is allowed.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "reference_support.hpp"
#include "ricimaf/io/csv.hpp"
#include "ricimaf/io/csv_table.hpp"

using namespace ricimaf;
using namespace ricimaf::io;

namespace {

bool contains(const std::string &s, const std::string &part) {
  return s.find(part) != std::string::npos;
}

// The InputError of parse_csv_table(text, "run.csv", spec) (a failed test when there is none).
std::string error_of(const std::string &text, const CsvColumns &spec = log_columns()) {
  try {
    parse_csv_table(text, "run.csv", spec);
  } catch (const InputError &e) {
    return e.what();
  }
  FAIL("no InputError for: " << text.substr(0, 200));
  return {};
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

TEST_CASE("a log: columns by name with their units, rows and their lines", "[io][csv]") {
  // a byte order mark, CRLF line ends, spaces around fields, a blank line, t not first
  const std::string text = "\xEF\xBB\xBFx, t ,psi\r\n0.5,0,1e-3\r\n\r\n -0.25 ,0.02,2.5E-1\r\n";
  const CsvTable log = parse_csv_table(text, "run.csv", log_columns());
  const run::ColumnTable &t = log.table;
  REQUIRE(t.width() == 3);
  REQUIRE(t.rows() == 2);
  CHECK(t.columns()[0].name == "x");
  CHECK(t.columns()[0].unit == "m");
  CHECK(t.columns()[1].unit == "s");
  CHECK(t.columns()[2].unit == "rad");
  CHECK(t.column("t")[1] == 0.02);
  CHECK(t.column("x")[1] == -0.25);
  CHECK(t.column("psi")[0] == 1e-3);
  CHECK(t.column("psi")[1] == 0.25);
  CHECK(log.lines == std::vector<std::size_t>{2, 4});
}

TEST_CASE("the public identification logs read as the test support's strtod reads them", "[io][csv]") {
  // a copy of tests/reference/ident/torque_pose/runs/spin.csv in the seed corpus of the log target
  const std::string path = std::string(RICIMAF_SOURCE_DIR) + "/fuzz/corpus/log/reference_ident_spin.csv";
  const CsvTable log = load_log(path);
  const ricimaf_test::Table expected = ricimaf_test::read_csv(path);
  REQUIRE(log.table.names() == expected.columns);
  REQUIRE(log.table.rows() == expected.rows.size());
  REQUIRE(log.table.rows() == 201); // 4 s at 50 Hz, both ends
  for (std::size_t r = 0; r < expected.rows.size(); ++r)
    for (std::size_t j = 0; j < expected.columns.size(); ++j)
      CHECK(same_bits(log.table.at(r, j), expected.rows[r][j]));
  CHECK(log.table.column("t")[200] == 4.0);
}

TEST_CASE("every reference CSV reads as the test support's strtod reads it", "[io][csv]") {
  // 29 or 37 columns, inf in some grip columns (allowed here for every column but t)
  for (const char *name : {"hard_stop", "reverse_flip", "stepper_gentle", "stepper_stall",
                           "straight_then_turn", "trapezoid_turn"}) {
    INFO(name);
    const std::string path = ricimaf_test::reference_path(std::string(name) + ".csv");
    const ricimaf_test::Table expected = ricimaf_test::read_csv(path);
    CsvColumns spec;
    spec.what = "reference";
    for (const std::string &c : expected.columns) {
      spec.known.push_back({c, ""});
      if (c != "t") spec.non_finite.push_back(c);
    }
    const run::ColumnTable t = load_csv_table(path, spec).table;
    REQUIRE(t.rows() == expected.rows.size());
    std::size_t mismatches = 0;
    for (std::size_t r = 0; r < t.rows(); ++r)
      for (std::size_t j = 0; j < t.width(); ++j)
        if (!same_bits(t.at(r, j), expected.rows[r][j]) &&
            !(std::isnan(t.at(r, j)) && std::isnan(expected.rows[r][j])))
          ++mismatches;
    CHECK(mismatches == 0);
  }
}

TEST_CASE("the CSV writer's numbers read back bit for bit", "[io][csv]") {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> values = {0.1,
                                      -0.0,
                                      1e-300,
                                      5e-324,
                                      1.7976931348623157e308,
                                      -2.2250738585072014e-308,
                                      1.0 / 3,
                                      290.59204339656475,
                                      1e22,
                                      inf,
                                      -inf,
                                      std::nan("")};
  std::string text = "t,grip_r\n";
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double row[2] = {double(k), values[k]};
    text += csv_line(row, 2) + "\n";
  }
  CsvColumns spec = log_columns();
  spec.non_finite = {"grip_r"};
  const run::ColumnTable t = parse_csv_table(text, "run.csv", spec).table;
  REQUIRE(t.rows() == values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    INFO(format_number(values[k]));
    CHECK((same_bits(t.at(k, 1), values[k]) || (std::isnan(values[k]) && std::isnan(t.at(k, 1)))));
  }
}

TEST_CASE("a log's bad input: the file, the line, the column, the value and what is allowed", "[io][csv]") {
  // the header
  CHECK(error_of("t,x,t\n0,0,0\n") == "run.csv:1: the column t is named twice in the header");
  CHECK(error_of("x,y\n0,0\n") == "run.csv:1: the header has no column(s) t; a log needs t (header: x,y)");
  const std::string unknown = error_of("t,x,speed\n0,0,0\n");
  CHECK(contains(unknown,
                 "run.csv:1: unknown column 'speed' in the header; the columns of a log are t, x, y, psi, "
                 "theta_r,"));
  CHECK(contains(unknown, ", grip_caster"));
  CHECK(error_of("") == "run.csv: the log is empty; expected a header t,...");
  CHECK(error_of("\nt,x\n") == "run.csv:1: an empty line where the header (t,...) should be");
  CHECK(error_of("t,x\n\n \n") == "run.csv: the log has a header but no rows");
  // the rows
  CHECK(error_of("t,x\n0,0\n0.1\n") == "run.csv:3: 1 fields where the header has 2");
  CHECK(error_of("t,x\n0,0,0\n") == "run.csv:2: 3 fields where the header has 2");
  CHECK(error_of("t,x\n0,abc\n") ==
        "run.csv:2: column x = 'abc' is not a finite number; expected a finite number (m)");
  CHECK(error_of("t,x\n0,\n") ==
        "run.csv:2: column x = '' is not a finite number; expected a finite number (m)");
  CHECK(error_of("t,psi\n0,nan\n") ==
        "run.csv:2: column psi = 'nan' is not a finite number; expected a finite number (rad)");
  CHECK(error_of("t,x\n0,-inf\n") ==
        "run.csv:2: column x = '-inf' is not a finite number; expected a finite number (m)");
  CHECK(error_of("t,x\n0,1e400\n") ==
        "run.csv:2: column x = '1e400' is not a finite number; expected a finite number (m)");
  CHECK(error_of("t,x\ninf,0\n") ==
        "run.csv:2: column t = 'inf' is not a finite number; expected a finite number (s)");
  CHECK(
      error_of("t,x\n0,0\n0.02,0\n0.02,0\n") ==
      "run.csv:4: t = 0.02 is not after the previous row's t = 0.02; the times must be strictly increasing");
  CHECK(error_of("t,x\n0,0\n-0.02,0\n") ==
        "run.csv:3: t = -0.02 is not after the previous row's t = 0; the times must be strictly increasing");
  // a value is shown cut, control characters escaped
  const std::string long_value = error_of("t,x\n0," + std::string(500, '7') + "z\n");
  CHECK(contains(long_value, "column x = '7777"));
  CHECK(contains(long_value, "... (501 bytes)' is not a finite number"));
  CHECK(contains(error_of("t,x\n0,\x1b[31m\n"), "column x = '\\x1b[31m' is not a finite number"));
  // where a column allows them, inf, -inf and nan are numbers; a word or 1e400 still is not
  CsvColumns spec = log_columns();
  spec.non_finite = {"grip_r"};
  const run::ColumnTable t =
      parse_csv_table("t,grip_r\n0,inf\n1,nan\n2,-inf\n3,.inf\n", "run.csv", spec).table;
  CHECK(std::isinf(t.at(0, 1)));
  CHECK(std::isnan(t.at(1, 1)));
  CHECK(t.at(2, 1) < 0);
  CHECK(std::isinf(t.at(3, 1)));
  CHECK(error_of("t,grip_r\n0,many\n", spec) ==
        "run.csv:2: column grip_r = 'many' is not a number; expected a number (1), or inf, -inf, nan");
  CHECK(error_of("t,grip_r\n0,-1e999\n", spec) ==
        "run.csv:2: column grip_r = '-1e999' is too large for a double (magnitude above 1.8e308); expected a "
        "number (1), or inf, -inf, nan");
  // columns a caller needs besides t, and another caller's column list
  CsvColumns needs = log_columns();
  needs.required = {"x", "y"};
  CHECK(error_of("t,x\n0,0\n", needs) ==
        "run.csv:1: the header has no column(s) y; a log needs t, x, y (header: t,x)");
  CHECK(contains(error_of("t,x,load_angle_r\n0,0,0\n"), "unknown column 'load_angle_r'"));
  run::Recorder drive = run::standard_columns();
  drive.add("load_angle_r", "rad", [](const TrajectoryRow &) { return 0.0; });
  const run::ColumnTable d =
      parse_csv_table("t,x,load_angle_r\n0,0,0.5\n", "run.csv", log_columns(drive.info())).table;
  CHECK(d.columns()[2].unit == "rad");
  CHECK(d.column("load_angle_r")[0] == 0.5);
}

TEST_CASE("a log file: a directory, a missing file, the size cap", "[io][csv]") {
  const std::string dir = std::string(RICIMAF_SOURCE_DIR) + "/tests";
  try {
    load_log(dir);
    FAIL("no InputError");
  } catch (const InputError &e) {
    CHECK(std::string(e.what()) == "cannot read log '" + dir + "': it is a directory; expected a CSV file");
  }
  try {
    load_log(dir + "/no_such_log.csv");
    FAIL("no InputError");
  } catch (const InputError &e) {
    CHECK(std::string(e.what()) ==
          "cannot open log '" + dir + "/no_such_log.csv': No such file or directory");
  }
  try {
    load_log("/dev/zero");
    FAIL("no InputError");
  } catch (const InputError &e) {
    CHECK(contains(e.what(), "log '/dev/zero' is larger than 4 MiB (4194304 bytes)"));
  }
  // exactly the cap reads, a byte more is refused before anything is parsed
  std::string at_cap = "t,x\n";
  for (long k = 0; at_cap.size() + 32 < kMaxInputBytes; ++k)
    at_cap += std::to_string(k) + ",0.25\n";
  at_cap += std::string(kMaxInputBytes - at_cap.size(), '\n');
  REQUIRE(at_cap.size() == kMaxInputBytes);
  const run::ColumnTable t = parse_csv_table(at_cap, "run.csv", log_columns()).table;
  CHECK(t.rows() > 300000);
  CHECK(t.column("x")[t.rows() - 1] == 0.25);
  CHECK(contains(error_of(at_cap + "\n"), "run.csv: the log is larger than 4 MiB (4194304 bytes)"));
  // the table is sized once from the text: a row of 2 numbers needs at least 4 bytes, so 4 MiB of
  // blank lines after a header reserve at most 2^20 rows (16 MiB), not a row a line (64 MiB)
  const std::string blank = "t,x\n0,0\n" + std::string(kMaxInputBytes - 8, '\n');
  const run::ColumnTable b = parse_csv_table(blank, "run.csv", log_columns()).table;
  CHECK(b.rows() == 1);
  CHECK(b.capacity() <= kMaxInputBytes / 4 + 1);
}

TEST_CASE("a header of many names is checked in a time proportional to its size", "[io][csv]") {
  // 200 000 distinct names: a pairwise check of the names twice would take 2e10 comparisons
  std::string header = "t";
  for (int k = 0; k < 200000; ++k)
    header += ",c" + std::to_string(k);
  CsvColumns spec = log_columns();
  spec.skip_unknown = true;
  const run::ColumnTable t =
      parse_csv_table(header + "\n" + std::string("0") + std::string(200000, ',') + "\n", "run.csv", spec)
          .table;
  CHECK(t.width() == 1);
  CHECK(t.rows() == 1);
}
