// The fuzz corpus and the fuzzers' findings replayed through the loaders (docs/reliability.md):
// every file of fuzz/corpus/<target>/ and fuzz/regressions/<target>/ goes through every loader
// (the YAML loaders, the samples CSV, the log CSV), each of which must return a value that holds
// its invariants or throw io::InputError with a proper message (fuzz/loader_checks.hpp, the same
// checks the fuzz targets make). The regressions then have assertions of their own.
#include <catch2/catch.hpp>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "loader_checks.hpp"

using namespace ricimaf;
namespace fs = std::filesystem;

namespace {

const std::string kFuzzDir = std::string(RICIMAF_SOURCE_DIR) + "/fuzz/";

std::string read_bytes(const fs::path &path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<fs::path> files_in(const std::string &dir) {
  std::vector<fs::path> out;
  for (const auto &entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename().string()[0] != '.') out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

// What the three checks say of `text`; an exception other than InputError is a problem too.
std::string check_all(const std::string &text) {
  std::string problems;
  const std::pair<const char *, std::string (*)(const std::string &)> checks[] = {
      {"params", fuzz::check_params},
      {"scenario", fuzz::check_scenario},
      {"motion", fuzz::check_motion},
      {"tracking", fuzz::check_tracking},
      {"log", fuzz::check_log}};
  for (const auto &c : checks) {
    try {
      const std::string p = c.second(text);
      if (!p.empty()) problems += std::string(c.first) + ": " + p + "; ";
    } catch (const std::exception &e) {
      problems += std::string(c.first) + ": escaped " + e.what() + "; ";
    } catch (...) {
      problems += std::string(c.first) + ": escaped a non-std exception; ";
    }
  }
  return problems;
}

// The InputError message of `parse` on the regression file `name` of `target`.
template <typename Parse>
std::string error_of(const std::string &target, const std::string &name, Parse parse) {
  const std::string text = read_bytes(kFuzzDir + "regressions/" + target + "/" + name);
  REQUIRE_FALSE(text.empty());
  try {
    parse(text, "fuzz.yaml");
  } catch (const io::InputError &e) {
    return e.what();
  }
  FAIL("no InputError for " << name);
  return {};
}

bool contains(const std::string &s, const std::string &part) {
  return s.find(part) != std::string::npos;
}

} // namespace

TEST_CASE("every corpus and regression file: each loader returns a valid value or an InputError") {
  for (const std::string kind : {"corpus", "regressions"}) {
    for (const std::string target : {"params", "scenario", "motion", "tracking", "log"}) {
      if (kind == "regressions" && !fs::exists(kFuzzDir + kind + "/" + target)) continue; // no finding yet
      const std::vector<fs::path> files = files_in(kFuzzDir + kind + "/" + target);
      INFO(kind << "/" << target);
      CHECK(files.size() >= (kind == "corpus" ? 10u : 1u));
      for (const fs::path &f : files) {
        INFO(f.filename().string());
        CHECK(check_all(read_bytes(f)) == "");
      }
    }
  }
}

TEST_CASE("the corpus's own files of each kind load without error") {
  // The examples and reference files in the seed corpus are valid inputs of their kind.
  for (const std::string target : {"params", "scenario", "motion", "tracking", "log"}) {
    int loaded = 0;
    for (const fs::path &f : files_in(kFuzzDir + "corpus/" + target)) {
      const std::string name = f.filename().string();
      if (name.rfind("example_", 0) != 0 && name.rfind("reference_", 0) != 0 && name.rfind("data_", 0) != 0)
        continue;
      INFO(name);
      const std::string text = read_bytes(f);
      if (target == "params") CHECK_NOTHROW(io::parse_params(text, name));
      if (target == "scenario") CHECK_NOTHROW(io::parse_scenario(text, name));
      if (target == "motion") CHECK_NOTHROW(io::parse_motion(text, name));
      if (target == "tracking" && f.extension() == ".yaml") CHECK_NOTHROW(io::parse_tracking(text, name));
      if (target == "tracking" && f.extension() == ".csv") CHECK_NOTHROW(io::parse_reference_csv(text, name));
      if (target == "log") CHECK_NOTHROW(io::parse_csv_table(text, name, io::log_columns()));
      ++loaded;
    }
    CHECK(loaded >= 2);
  }
}

// ---------------------------------------------------------------------------------------------
// The hostile-user defects of issue #15, as regression files (each failed before its fix; the
// unit tests of test_io.cpp test the same in more detail).

TEST_CASE("regression: a malformed second document is refused, not ignored") {
  const std::string msg = error_of("scenario", "multi_document_malformed.yaml", io::parse_scenario);
  CHECK(contains(msg, "fuzz.yaml:5:1: a second YAML document starts here"));
  CHECK(contains(error_of("params", "multi_document.yaml", io::parse_params), "a second YAML document"));
  CHECK(
      contains(error_of("motion", "multi_document_empty.yaml", io::parse_motion), "a second YAML document"));
}

TEST_CASE("regression: 1e-400 is 0, 1e400 is too large naming the key") {
  const io::Scenario s =
      io::parse_scenario(read_bytes(kFuzzDir + "regressions/scenario/underflow_1e-400.yaml"), "fuzz.yaml");
  CHECK(s.q0[coord::X] == 0.0);
  CHECK(s.q0[coord::Y] == 0.0);
  CHECK(contains(error_of("scenario", "overflow_1e400.yaml", io::parse_scenario),
                 "initial.x = 1e400 is too large for a double"));
}

TEST_CASE("regression: nesting beyond the parser's limit says so and the limit") {
  for (const std::string &msg : {error_of("scenario", "deep_flow_600.yaml", io::parse_scenario),
                                 error_of("params", "deep_block_600.yaml", io::parse_params)}) {
    CHECK(contains(msg, "nested more than 499 levels deep"));
    CHECK_FALSE(contains(msg, "bad file"));
  }
}

TEST_CASE("regression: output times of a tiny duration and of a step near 1/m") {
  const io::Scenario tiny =
      io::parse_scenario(read_bytes(kFuzzDir + "regressions/scenario/tiny_duration.yaml"), "fuzz.yaml");
  const io::OutputTimes t(tiny.duration, tiny.output_step);
  REQUIRE(t.count() == 2);
  CHECK(t.time(0) == 0.0);
  const io::Scenario near = io::parse_scenario(
      read_bytes(kFuzzDir + "regressions/scenario/step_near_inverse_integer.yaml"), "fuzz.yaml");
  CHECK(fuzz::check_times(near.duration, near.output_step) == "");
  const io::OutputTimes n(near.duration, near.output_step);
  CHECK(n.time(n.count() - 2) < n.time(n.count() - 1));
}

TEST_CASE("regression: row counts above 10^8 are refused with how to split the run") {
  for (const std::string &msg : {error_of("scenario", "rows_over_cap.yaml", io::parse_scenario),
                                 error_of("motion", "rows_over_cap.yaml", io::parse_motion)}) {
    CHECK(contains(msg, "the cap is at most 100000000 (10^8) rows"));
    CHECK(contains(msg, "a larger output_step"));
  }
}

TEST_CASE("regression: a cyclic alias is shown cut, not followed forever") {
  const std::string msg = error_of("scenario", "alias_cycle.yaml", io::parse_scenario);
  CHECK(contains(msg, "duration = [1, [1, [1"));
  CHECK(contains(msg, "... (2 items) is a sequence"));
  CHECK(msg.size() < 300);
}
