// The rows of a run kept in memory (ricimaf/run/memory_sink.hpp): a ColumnTable stores each
// column contiguously whatever the number of rows, MemorySink keeps exactly what the run loop
// hands it (also the rows before a failure). The library commands' rows through it are compared
// with the reference CSVs in test_drive.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "ricimaf/run/loop.hpp"
#include "ricimaf/run/memory_sink.hpp"

using namespace ricimaf;

namespace {

// A runner whose row at time t is known in closed form (x = 2t, y = t^2), failing past `fail_at`.
struct FakeRunner {
  double fail_at = 1e300;
  double now = 0.0;
  long steps_taken = 0;
  bool advance_to(double t) {
    if (t > fail_at) return false;
    now = t;
    ++steps_taken;
    return true;
  }
  std::string failure() const { return "stopped on purpose"; }
  TrajectoryRow row() const {
    TrajectoryRow r;
    r.t = now;
    r.q.setZero();
    r.q[coord::X] = 2.0 * now;
    r.q[coord::Y] = now * now;
    return r;
  }
  long steps() const { return steps_taken; }
};

run::Recorder xy_columns() {
  run::Recorder rec;
  rec.add("t", "s", [](const TrajectoryRow &r) { return r.t; });
  rec.add("x", "m", [](const TrajectoryRow &r) { return r.q[coord::X]; });
  rec.add("y", "m", [](const TrajectoryRow &r) { return r.q[coord::Y]; });
  return rec;
}

} // namespace

TEST_CASE("ColumnTable: columns contiguous, rows kept when it grows, columns by name", "[run][sink]") {
  run::ColumnTable t({{"t", "s"}, {"x", "m"}}, 2);
  CHECK(t.capacity() == 2);
  for (int k = 0; k < 9; ++k) { // past the room for 2 rows: grows to 4, 8, 16
    const double row[2] = {0.5 * k, -1.0 * k * k};
    t.append(row);
  }
  REQUIRE(t.rows() == 9);
  CHECK(t.capacity() >= 9);
  const double *x = t.column("x");
  for (int k = 0; k < 9; ++k) {
    CHECK(t.column(std::size_t(0))[k] == 0.5 * k);
    CHECK(x[k] == -1.0 * k * k);
    CHECK(t.at(std::size_t(k), 1) == -1.0 * k * k);
    CHECK(t.data()[t.capacity() + std::size_t(k)] == x[k]); // column 1 starts at capacity()
  }
  CHECK(t.index("x") == 1);
  CHECK(t.index("y") == -1);
  CHECK(t.names() == std::vector<std::string>{"t", "x"});
  CHECK(t.units() == std::vector<std::string>{"s", "m"});
  try {
    t.column("y");
    FAIL("no exception");
  } catch (const std::out_of_range &e) {
    CHECK(std::string(e.what()) == "ricimaf::run::ColumnTable: no column 'y' (columns: t, x)");
  }
  // reserve never drops rows
  t.reserve(1);
  CHECK(t.rows() == 9);
  CHECK(t.column("x")[8] == -64.0);
}

TEST_CASE("MemorySink keeps every row the run loop hands it, in order", "[run][sink]") {
  FakeRunner runner;
  const run::OutputTimes times(1.0, 0.1);
  const run::Recorder columns = xy_columns();
  const Model model{Params{}};
  run::SummaryBuilder summary(model, "test", false);
  run::MemorySink sink;
  CHECK_FALSE(sink.began());
  const run::RunResult r = run::run_rows(runner, times, columns, sink, summary);
  REQUIRE(r.ok());
  CHECK(sink.began());
  CHECK(sink.finished());
  const run::ColumnTable &t = sink.table();
  REQUIRE(t.rows() == 11);
  CHECK(t.capacity() == 11); // the planned rows, allocated once
  CHECK(t.columns()[1].unit == "m");
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const double time = times.time(k);
    CHECK(t.column("t")[k] == time);
    CHECK(t.column("x")[k] == 2.0 * time);
    CHECK(t.column("y")[k] == time * time);
  }
  // take() moves the rows out and leaves an empty table
  const run::ColumnTable taken = sink.take();
  CHECK(taken.rows() == 11);
  CHECK(sink.table().rows() == 0);
}

TEST_CASE("MemorySink after a solver failure: the rows before it, finished", "[run][sink]") {
  FakeRunner runner;
  runner.fail_at = 0.45;
  const run::OutputTimes times(1.0, 0.1);
  const Model model{Params{}};
  run::SummaryBuilder summary(model, "test", false);
  run::MemorySink sink;
  const run::RunResult r = run::run_rows(runner, times, xy_columns(), sink, summary);
  CHECK(r.status == run::RunStatus::SolverFailure);
  CHECK(r.error == "stopped on purpose");
  CHECK(sink.finished());
  REQUIRE(sink.table().rows() == 5); // t = 0, 0.1, 0.2, 0.3, 0.4
  CHECK(sink.table().column("x")[4] == 2.0 * times.time(4));
}
