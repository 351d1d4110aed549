// docs/files.md's column tables ("Trajectory CSV") against the commands: every command, in each
// of its configurations, hands its sink exactly the documented columns (names and units, in
// order). Each run stops before its first row (RunHooks::cancelled once the sink has begun; the
// pull-out curves by a throwing sink), so no integration is paid for.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <ricimaf/commands/drive.hpp>
#include <ricimaf/commands/inverse.hpp>
#include <ricimaf/commands/simulate.hpp>
#include <ricimaf/commands/track.hpp>
#include <ricimaf/io/scenario_yaml.hpp>
#include <ricimaf/io/tracking_yaml.hpp>

using namespace ricimaf;

namespace {

using Columns = std::vector<run::ColumnInfo>;

std::string page() {
  std::ifstream in(std::string(RICIMAF_SOURCE_DIR) + "/docs/files.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trim(const std::string &s) {
  const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/// The (column, unit) rows of the section `### <title>...` (up to the next heading).
Columns documented(const std::string &title) {
  const std::string text = page();
  const std::size_t start = text.find("\n### " + title);
  INFO("docs/files.md has no section '### " << title << "'");
  REQUIRE(start != std::string::npos);
  const std::size_t end = text.find("\n#", start + 5);
  std::istringstream in(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
  Columns rows;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t a = 1;
    for (std::size_t b; (b = line.find('|', a)) != std::string::npos && cells.size() < 2; a = b + 1)
      cells.push_back(trim(line.substr(a, b - a)));
    REQUIRE(cells.size() == 2);
    rows.push_back({cells[0].substr(1, cells[0].size() - 2), cells[1]});
  }
  REQUIRE_FALSE(rows.empty());
  return rows;
}

Columns operator+(Columns a, const Columns &b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::string text_of(const Columns &c) {
  std::string out;
  for (const run::ColumnInfo &i : c)
    out += (out.empty() ? "" : ", ") + i.name + " [" + i.unit + "]";
  return out;
}

/// A sink that keeps the columns it is begun with; `stop_at_begin`: then throws (for the commands
/// without hooks).
struct ColumnSink : run::RowSink {
  struct Stop {};
  Columns columns;
  bool stop_at_begin = false;
  void begin(const Columns &c, std::size_t) override {
    columns = c;
    if (stop_at_begin) throw Stop{};
  }
  void row(const double *) override {}
  void finish() override {}
};

/// Hooks that stop a run once its sink has begun (before the first row).
run::RunHooks stop_after_begin(const ColumnSink &sink) {
  run::RunHooks h;
  h.cancelled = [&sink] { return !sink.columns.empty(); };
  return h;
}

void check_columns(const std::string &what, const Columns &given, const Columns &doc) {
  INFO(what << ":\n  the command writes: " << text_of(given) << "\n  docs/files.md says: " << text_of(doc));
  CHECK(given.size() == doc.size());
  for (std::size_t i = 0; i < std::min(given.size(), doc.size()); ++i) {
    INFO("column " << i + 1);
    CHECK(given[i].name == doc[i].name);
    CHECK(given[i].unit == doc[i].unit);
  }
}

const char *const kMotion = "duration: 0.1\noutput_step: 0.1\nwheel_rates: [[0, 1, 1], [0.1, 2, 1]]\n";

DriveModel robot_with(StepperDriver driver) {
  DriveParams p;
  p.stepper->driver = driver;
  return DriveModel(p);
}

Columns tracked(const DriveModel &robot, const std::string &drive) {
  const io::Tracking tr = io::parse_tracking("duration: 0.1\noutput_step: 0.1\n"
                                             "reference: {kind: circle, size: 1.0, rate: 0.3}\n"
                                             "controller: {outer: kanayama}\n"
                                             "drive: {kind: " +
                                                 drive + "}\n",
                                             "t.yaml");
  ColumnSink sink;
  commands::track(robot, Model(robot), tr, commands::TrackOptions{}, sink, stop_after_begin(sink));
  return sink.columns;
}

} // namespace

TEST_CASE("docs/files.md: the columns of simulate, inverse and drive are the documented ones") {
  const Columns fixed = documented("Fixed columns"), loads = documented("Load columns");
  const Columns stepper = documented("Stepper drives"), limits = documented("Torque-limit columns");
  const Columns electrical = documented("Electrical drives");
  REQUIRE(fixed.size() == 23); // the fixed part other tools read
  {
    const io::Scenario s =
        io::parse_scenario("duration: 0.1\noutput_step: 0.1\ntorque: [[0, 0.01, 0.01]]\n", "s.yaml");
    ColumnSink sink;
    commands::simulate(Model(), s, commands::SimulateOptions{}, sink, stop_after_begin(sink));
    check_columns("simulate", sink.columns, fixed + loads);
  }
  const io::Motion motion = io::parse_motion(kMotion, "m.yaml");
  {
    DriveParams p;
    p.stepper.reset();
    ColumnSink sink;
    commands::inverse(DriveModel(p), motion, commands::InverseOptions{}, sink, stop_after_begin(sink));
    check_columns("inverse without a stepper: section", sink.columns, fixed + loads);
  }
  {
    ColumnSink sink;
    commands::inverse(DriveModel(), motion, commands::InverseOptions{}, sink, stop_after_begin(sink));
    check_columns("inverse with a stepper: section", sink.columns, fixed + loads + limits);
  }
  {
    ColumnSink sink;
    commands::drive(DriveModel(), motion, commands::DriveOptions{}, sink, stop_after_begin(sink));
    check_columns("drive", sink.columns, fixed + loads + stepper);
  }
  for (const StepperDriver d : {StepperDriver::Current, StepperDriver::Voltage}) {
    ColumnSink sink;
    commands::drive(robot_with(d), motion, commands::DriveOptions{}, sink, stop_after_begin(sink));
    check_columns(std::string("drive, stepper.driver ") + driver_name(d), sink.columns,
                  fixed + loads + stepper + electrical);
  }
}

TEST_CASE("docs/files.md: the columns of track and pullout are the documented ones") {
  const Columns fixed = documented("Fixed columns"), loads = documented("Load columns");
  const Columns stepper = documented("Stepper drives"), electrical = documented("Electrical drives");
  const Columns tracking = documented("Closed-loop tracking");
  check_columns("track, torque drive", tracked(DriveModel(), "torque"), fixed + loads + tracking);
  check_columns("track, stepper drive", tracked(DriveModel(), "stepper"), fixed + loads + stepper + tracking);
  check_columns("track, stepper drive, current driver",
                tracked(robot_with(StepperDriver::Current), "stepper"),
                fixed + loads + stepper + electrical + tracking);

  const Columns curve = documented("Pull-out curve");
  REQUIRE(curve.size() == 8); // the ideal curve's six, then the dynamometer's two
  ColumnSink ideal;
  ideal.stop_at_begin = true;
  CHECK_THROWS_AS(commands::pullout(DriveModel(), ideal), ColumnSink::Stop);
  check_columns("pullout, ideal driver", ideal.columns, Columns(curve.begin(), curve.begin() + 6));
  ColumnSink dynamometer;
  dynamometer.stop_at_begin = true;
  CHECK_THROWS_AS(commands::dynamometer_pullout(robot_with(StepperDriver::Voltage), dynamometer,
                                                commands::PulloutOptions{}),
                  ColumnSink::Stop);
  check_columns("pullout, voltage driver (the dynamometer)", dynamometer.columns, curve);
}
