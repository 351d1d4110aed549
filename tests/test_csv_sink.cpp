// ricimaf-sim's CSV sink (src/cli/csv_sink.hpp) in-process, with two writer threads (the CLI's
// choice), one, and none (each chunk written by the calling thread, the mode ricimaf-bench csv
// compares them with): the same bytes in every mode, an old longer file replaced exactly, a full
// device and a closed pipe reported with the rows kept. test_cli_faults covers the binary's faults.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "../src/cli/csv_sink.hpp"
#include "ricimaf/io/csv.hpp"

using ricimaf::cli::CsvSink;

namespace {

const std::vector<ricimaf::run::ColumnInfo> kColumns = {{"t", "s"}, {"x", "m"}, {"grip_r", "1"}};

// Row k of the test table: values of every kind the writer formats.
std::vector<double> row_of(int k) {
  return {0.01 * k, -1.0 / (k + 3), k % 7 == 0 ? std::numeric_limits<double>::infinity() : 1e-300 * k};
}

// What the sink must write for `rows` rows (the header, then csv_line of each row).
std::string expected_text(int rows) {
  std::string s = "t,x,grip_r\n";
  for (int k = 0; k < rows; ++k) {
    const std::vector<double> r = row_of(k);
    s += ricimaf::io::csv_line(r.data(), r.size()) + "\n";
  }
  return s;
}

void write_rows(CsvSink &sink, int rows) {
  sink.begin(kColumns, std::size_t(rows));
  for (int k = 0; k < rows; ++k)
    sink.row(row_of(k).data());
  sink.finish();
}

std::string read_file(const std::string &path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace

TEST_CASE("CsvSink: the same bytes with 2, 1 and no writer threads", "[cli][sink]") {
  const std::string path = (std::filesystem::temp_directory_path() / "ricimaf_test_csv_sink.csv").string();
  for (const int writers : {2, 1, 0}) {
    INFO("writers " << writers);
    // an old, longer file is replaced exactly
    std::ofstream(path, std::ios::binary) << std::string(200000, 'z');
    CsvSink sink(path, writers);
    write_rows(sink, 1000); // 15 chunks of 64 rows and a partial one
    CHECK(sink.rows_written() == 1000);
    CHECK(read_file(path) == expected_text(1000));
  }
  std::remove(path.c_str());
}

TEST_CASE("CsvSink: a full device is an OutputError naming what was kept", "[cli][sink]") {
  for (const int writers : {2, 0}) {
    INFO("writers " << writers);
    CsvSink sink("/dev/full", writers);
    std::string error;
    try {
      write_rows(sink, 200);
    } catch (const ricimaf::cli::OutputError &e) {
      error = e.what();
    }
    CHECK(error ==
          "writing the output file '/dev/full' failed: No space left on device; nothing was written");
  }
}

TEST_CASE("CsvSink: a reader that went away is OutputClosed", "[cli][sink]") {
  std::signal(SIGPIPE, SIG_IGN); // as ricimaf-sim: EPIPE instead of the signal
  for (const int writers : {2, 0}) {
    INFO("writers " << writers);
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    bool closed = false;
    {
      // opened while the reading end is open (a pipe opened by name waits for a reader), then closed
      CsvSink sink("/dev/fd/" + std::to_string(fds[1]), writers);
      sink.begin(kColumns, 200);
      ::close(fds[0]);
      try {
        for (int k = 0; k < 200; ++k)
          sink.row(row_of(k).data());
        sink.finish();
      } catch (const ricimaf::cli::OutputClosed &e) {
        closed = std::string(e.what()).find("the reader went away (EPIPE)") != std::string::npos;
      }
    }
    ::close(fds[1]);
    CHECK(closed);
  }
}
