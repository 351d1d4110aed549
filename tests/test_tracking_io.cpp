// The tracking file of `ricimaf-sim track` and the samples reference CSV (ricimaf/io/tracking_yaml.hpp):
// docs/files.md's example reads back with its values, omitted keys take their documented defaults,
// and every kind of bad input (an unknown key, a wrong kind, a value out of range, a combination
// that cannot work, a samples file that does not cover the run) is an InputError that names the
// file with line and column, the key, the value and what is allowed.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <variant>

#include "ricimaf/io/tracking_yaml.hpp"

using namespace ricimaf;
using namespace ricimaf::io;

namespace {

// docs/files.md's example tracking file, as written there.
const std::string kExample = R"(duration: 20.0
output_step: 0.01
initial: {x: 0.0, y: -0.05, psi: 0.1, sigma: 0.0}   # the robot's start, off the reference
reference:
  kind: lemniscate            # circle | lemniscate | samples
  centre: [0.0, 0.0]
  size: 1.0                   # circle: radius; lemniscate: a
  rate: 0.3                   # rad/s, signed
  # start_phase: 0.0          # circle only
  # file: plan.csv            # samples only: columns t,x,y,psi,v,omega
  reverse: false
controller:
  outer: kanayama             # kanayama | lookahead
  gains: {kx: 10.0, ky: 64.0, ktheta: 16.0}   # lookahead: {distance: 0.05, k: 5.0}
  period: 0.001               # s
  max_wheel_rate: 25.0        # rad/s
  max_wheel_accel: 100.0      # rad/s^2
  pose: odometry              # odometry (wheel encoders) | steps (commanded step counts, stepper drive only) | true
  encoder_counts: 4096        # per motor revolution; 0 = exact angles
  caster: tracked             # tracked | true
  params: data/params.yaml    # the controller's model (default: the robot's --params)
drive:
  kind: stepper               # stepper | torque
  kv: 50.0                    # torque drive: inner-loop gain [1/s]
)";

bool contains(const std::string &s, const std::string &part) {
  return s.find(part) != std::string::npos;
}

/// kExample with the first line that starts with `start` (after indentation) replaced by
/// `line` (an empty `line` removes it).
std::string with(const std::string &start, const std::string &line, const std::string &text = kExample) {
  std::string out;
  std::size_t pos = 0;
  bool done = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    const std::string l = text.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t first = l.find_first_not_of(' ');
    if (!done && first != std::string::npos && l.compare(first, start.size(), start) == 0) {
      if (!line.empty()) out += line + "\n";
      done = true;
    } else {
      out += l + "\n";
    }
  }
  REQUIRE(done);
  return out;
}

std::string error_of(const std::string &text) {
  try {
    parse_tracking(text, "exp.yaml", "/base");
  } catch (const InputError &e) {
    return e.what();
  }
  FAIL("no InputError for:\n" << text);
  return {};
}

/// The torque-drive version of the example (its drive.kv applies then).
std::string torque_example() {
  return with("kind: stepper", "  kind: torque");
}

} // namespace

TEST_CASE("docs/files.md shows the example as written here", "[tracking][io]") {
  std::ifstream in(std::string(RICIMAF_SOURCE_DIR) + "/docs/files.md");
  std::stringstream page;
  page << in.rdbuf();
  CHECK(page.str().find("```yaml\n" + kExample + "```\n") != std::string::npos);
}

TEST_CASE("docs/files.md's example reads back with its values", "[tracking][io]") {
  const Tracking t = parse_tracking(kExample, "exp.yaml", "/base");
  CHECK(t.duration == 20.0);
  CHECK(t.output_step == 0.01);
  CHECK(t.q0[coord::Y] == -0.05);
  CHECK(t.q0[coord::PSI] == 0.1);
  CHECK(t.reference_kind == tracking::ReferenceKind::Lemniscate);
  CHECK(t.lemniscate.size == 1.0);
  CHECK(t.lemniscate.rate == 0.3);
  CHECK_FALSE(t.reverse);
  REQUIRE(std::holds_alternative<tracking::KanayamaGainsTpl<double>>(t.controller.outer));
  CHECK(std::get<tracking::KanayamaGainsTpl<double>>(t.controller.outer).kx == 10.0);
  CHECK(std::get<tracking::KanayamaGainsTpl<double>>(t.controller.outer).ky == 64.0);
  CHECK(std::get<tracking::KanayamaGainsTpl<double>>(t.controller.outer).ktheta == 16.0);
  CHECK(t.controller.period == 0.001);
  CHECK(t.controller.limits.max_rate == 25.0);
  CHECK(t.controller.limits.max_accel == 100.0);
  CHECK(t.sensing.pose == tracking::PoseSensing::Odometry);
  CHECK(t.sensing.counts_per_rev == 4096);
  CHECK(t.sensing.caster == tracking::CasterSensing::Tracked);
  CHECK(t.controller_params_file == "/base/data/params.yaml"); // relative to the tracking file's directory
  CHECK(std::holds_alternative<tracking::StepperDriveSettingsTpl<double>>(
      t.drive)); // its kv: checked, not used
  CHECK(contains(error_of(with("kv:", "  kv: -50.0")), "exp.yaml:24:7: drive.kv = -50.0 is out of range"));
  const Tracking q = parse_tracking(torque_example(), "exp.yaml", "/base");
  REQUIRE(std::holds_alternative<tracking::TorqueDriveSettingsTpl<double>>(q.drive));
  CHECK(std::get<tracking::TorqueDriveSettingsTpl<double>>(q.drive).kv == 50.0);
}

TEST_CASE("omitted keys take their defaults", "[tracking][io]") {
  const Tracking t =
      parse_tracking("duration: 5\noutput_step: 0.1\nreference: {kind: circle, size: 0.5, rate: -0.2}\n"
                     "controller: {outer: lookahead}\ndrive: {kind: torque}\n",
                     "min.yaml");
  CHECK(t.q0.isZero());
  CHECK(t.eta0.isZero());
  CHECK(t.circle.cx == 0.0);
  CHECK(t.circle.start_phase == 0.0);
  CHECK(t.circle.rate == -0.2);
  REQUIRE(std::holds_alternative<tracking::LookaheadGainsTpl<double>>(t.controller.outer));
  CHECK(std::get<tracking::LookaheadGainsTpl<double>>(t.controller.outer).distance == 0.05);
  CHECK(std::get<tracking::LookaheadGainsTpl<double>>(t.controller.outer).k == 5.0);
  CHECK(t.controller.period == 1e-3);
  CHECK(std::isinf(t.controller.limits.max_rate)); // no limit
  CHECK(std::isinf(t.controller.limits.max_accel));
  CHECK(t.sensing.pose == tracking::PoseSensing::Odometry);
  CHECK(t.sensing.counts_per_rev == 4096);
  CHECK(t.sensing.caster == tracking::CasterSensing::Tracked);
  CHECK(t.controller_params_file.empty());
  REQUIRE(std::holds_alternative<tracking::TorqueDriveSettingsTpl<double>>(t.drive));
  CHECK(std::get<tracking::TorqueDriveSettingsTpl<double>>(t.drive).kv == 50.0);
}

TEST_CASE("unknown keys are refused, naming the keys allowed there", "[tracking][io]") {
  const std::string ex = torque_example();
  CHECK(contains(error_of("speed: 1\n" + ex),
                 "exp.yaml:1:1: unknown key speed; the keys of a tracking file are"));
  CHECK(contains(error_of(with("reverse: false", "  reversed: false", ex)),
                 "exp.yaml:11:3: unknown key reference.reversed; the keys of reference are kind, centre"));
  CHECK(contains(error_of(with("caster: tracked", "  castor: tracked", ex)),
                 "exp.yaml:20:3: unknown key controller.castor; the keys of controller are outer, gains"));
  CHECK(contains(error_of(with("kv: 50.0", "  gain: 50.0", ex)),
                 "unknown key drive.gain; the keys of drive are kind, kv"));
  CHECK(contains(error_of(with("initial:", "initial: {x: 0.0, z: 1.0}", ex)),
                 "unknown key initial.z; the keys of initial are x, y, psi, theta_r"));
  // a gain of the other outer loop
  const std::string msg = error_of(with("gains:", "  gains: {kx: 10.0, distance: 0.05}", ex));
  CHECK(contains(msg, "exp.yaml:14:"));
  CHECK(contains(
      msg,
      "unknown key controller.gains.distance for controller.outer kanayama; its gains are kx, ky, ktheta"));
}

TEST_CASE("values of the wrong kind and words not in the list are refused", "[tracking][io]") {
  const std::string ex = torque_example();
  CHECK(contains(
      error_of(with("kind: lemniscate", "  kind: spiral", ex)),
      "exp.yaml:5:9: reference.kind = spiral is not allowed; allowed: circle | lemniscate | samples"));
  CHECK(contains(error_of(with("outer:", "  outer: [kanayama]", ex)),
                 "controller.outer = [kanayama] is a sequence; allowed: kanayama | lookahead"));
  CHECK(contains(error_of(with("pose:", "  pose: encoders", ex)),
                 "controller.pose = encoders is not allowed; allowed: odometry | steps | true"));
  CHECK(contains(error_of(with("caster:", "  caster: measured", ex)), "allowed: tracked | true"));
  CHECK(contains(error_of(with("kind: torque", "  kind: servo", ex)),
                 "drive.kind = servo is not allowed; allowed: stepper | torque"));
  CHECK(contains(error_of(with("reverse:", "  reverse: maybe", ex)),
                 "reference.reverse = maybe is not a boolean; allowed: true or false"));
  CHECK(contains(error_of(with("size:", "  size: \"1.0\"", ex)),
                 "reference.size = \"1.0\" is a quoted string"));
  CHECK(contains(error_of(with("centre:", "  centre: [0.0]", ex)),
                 "reference.centre = [0.0] is not a point; expected [x, y]"));
  CHECK(contains(error_of(with("encoder_counts:", "  encoder_counts: 4096.5", ex)),
                 "controller.encoder_counts = 4096.5 is not an integer; expected an integer >= 0"));
  CHECK(contains(error_of(with("gains:", "  gains: 10", ex)),
                 "controller.gains = 10 is a scalar; expected a mapping of the keys kx, ky, ktheta"));
  CHECK(contains(error_of(with("period:", "  period: .nan", ex)), "controller.period = .nan is not finite"));
  CHECK(contains(error_of(with("params:", "  params: [a, b]", ex)),
                 "controller.params = [a, b] is a sequence; expected the path"));
}

TEST_CASE("numbers out of their range are refused", "[tracking][io]") {
  const std::string ex = torque_example();
  struct Case {
    const char *start, *line, *message;
  };
  const Case cases[] = {
      {"duration:", "duration: 0", "duration = 0 is out of range; allowed: a finite number > 0 (seconds)"},
      {"size:", "  size: -1.0",
       "reference.size = -1.0 is out of range; allowed: the size a, a finite number > 0 (m)"},
      {"rate:", "  rate: 0",
       "reference.rate = 0 is out of range; allowed: a finite number != 0 (rad/s, signed)"},
      {"period:", "  period: -0.001",
       "controller.period = -0.001 is out of range; allowed: a finite number > 0"},
      {"max_wheel_rate:", "  max_wheel_rate: 0", "controller.max_wheel_rate = 0 is out of range"},
      {"max_wheel_accel:", "  max_wheel_accel: -5", "controller.max_wheel_accel = -5 is out of range"},
      {"encoder_counts:", "  encoder_counts: -1",
       "controller.encoder_counts = -1 is out of range; allowed: an integer >= 0"},
      {"encoder_counts:", "  encoder_counts: 9999999999", "(at most 2147483647)"},
      {"gains:", "  gains: {kx: 10.0, ky: 0, ktheta: 16.0}",
       "controller.gains.ky = 0 is out of range; allowed: a finite number > 0 (1/m^2)"},
      {"kv:", "  kv: 0", "drive.kv = 0 is out of range; allowed: a finite number > 0 (1/s)"},
  };
  for (const Case &c : cases) {
    const std::string msg = error_of(with(c.start, c.line, ex));
    INFO(msg);
    CHECK(contains(msg, c.message));
    CHECK(contains(msg, "exp.yaml:")); // with line and column
  }
  // the look-ahead distance may be negative (a point behind the axle) but not zero
  const std::string la =
      with("gains:", "  gains: {distance: 0, k: 5.0}", with("outer:", "  outer: lookahead", ex));
  CHECK(
      contains(error_of(la), "controller.gains.distance = 0 is out of range; allowed: a finite number != 0"));
  const Tracking t = parse_tracking(
      with("gains:", "  gains: {distance: -0.05}", with("outer:", "  outer: lookahead", ex)), "exp.yaml");
  CHECK(std::get<tracking::LookaheadGainsTpl<double>>(t.controller.outer).distance == -0.05);
}

TEST_CASE("combinations that cannot work are refused, naming both sides", "[tracking][io]") {
  const std::string ex = torque_example();
  // the commanded step counts exist only for a stepper drive
  CHECK(contains(
      error_of(with("pose:", "  pose: steps", ex)),
      "exp.yaml:18:9: controller.pose = steps (the commanded step counts) needs drive.kind stepper"));
  // a circle's start phase on a lemniscate; a samples file on a closed-form reference; a size on samples
  CHECK(contains(error_of(with("reverse:", "  start_phase: 0.5", ex)),
                 "reference.start_phase = 0.5 does not apply to reference.kind lemniscate"));
  CHECK(contains(error_of(with("reverse:", "  file: plan.csv", ex)),
                 "reference.file = plan.csv does not apply to reference.kind lemniscate"));
  const std::string samples = with("kind: lemniscate", "  kind: samples", ex);
  CHECK(
      contains(error_of(samples), "reference.centre = [0.0, 0.0] does not apply to reference.kind samples"));
  CHECK(
      contains(error_of(with("centre:", "", with("size:", "", with("rate:", "", samples)))),
               "reference.kind samples needs reference.file, a CSV with the columns t, x, y, psi, v, omega"));
  CHECK(contains(error_of(with("size:", "", ex)), "reference.kind lemniscate needs reference.size"));
  // a sampled inner loop that is unstable: kv T >= 2
  CHECK(contains(
      error_of(with("kv:", "  kv: 2000", ex)),
      "drive.kv = 2000 with controller.period 0.001 s gives kv * period = 2: the sampled inner loop"));
  // a start faster than the wheel-rate limit
  CHECK(contains(error_of(with("initial:", "initial: {dtheta_r: 30.0}", ex)),
                 "controller.max_wheel_rate = 25.0 is below the initial wheel rate 30 rad/s"));
  // missing sections and keys
  CHECK(contains(error_of(with("drive:", "", with("kind: torque", "", with("kv:", "", ex)))),
                 "missing required key(s): drive"));
  CHECK(contains(error_of(with("outer:", "", ex)), "controller has no outer loop"));
  CHECK(
      contains(error_of(with("duration:", "duration: 1e300", ex)), "control periods; the cap is 100000000"));
  CHECK(contains(error_of("duration: 1\nduration: 2\n"), "duration is given twice"));
  CHECK(contains(error_of("[1, 2]"), "a tracking file is a mapping of the keys"));
  CHECK(contains(error_of(""), "exp.yaml: the tracking file is empty"));
}

TEST_CASE("samples reference CSV: columns by name, every row checked", "[tracking][io]") {
  const std::string good = "t,x,y,psi,v,omega,extra\n0,0,0,0.1,0.2,0,5\n1,0.2,0.05,0.3,0.2,0.1,5\r\n\n";
  const std::vector<tracking::ReferenceSample> rows = parse_reference_csv(good, "plan.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].t == 1.0);
  CHECK(rows[1].psi == 0.3);
  CHECK(rows[1].omega == 0.1);
  // a ricimaf-sim trajectory's columns in another order are fine too
  const auto other = parse_reference_csv("omega,v,psi,y,x,t\n0,1,2,3,4,5\n", "o.csv");
  CHECK(other[0].t == 5.0);
  CHECK(other[0].x == 4.0);
  const auto error = [](const std::string &text) {
    try {
      parse_reference_csv(text, "plan.csv");
    } catch (const InputError &e) {
      return std::string(e.what());
    }
    FAIL("no InputError");
    return std::string();
  };
  CHECK(contains(error("t,x,y,psi,v\n0,0,0,0,0\n"), "plan.csv:1: the header has no column(s) omega"));
  CHECK(contains(error("t,x,y,psi,v,omega,t\n"), "plan.csv:1: the column t is named twice"));
  CHECK(contains(error("t,x,y,psi,v,omega\n0,0,0,0,0\n"), "plan.csv:2: 5 fields where the header has 6"));
  CHECK(contains(error("t,x,y,psi,v,omega\n0,0,0,abc,0,0\n"),
                 "plan.csv:2: column psi = 'abc' is not a finite number"));
  CHECK(contains(error("t,x,y,psi,v,omega\n0,0,0,0,0,inf\n"), "column omega = 'inf' is not a finite number"));
  CHECK(contains(error("t,x,y,psi,v,omega\n1,0,0,0,0,0\n1,0,0,0,0,0\n"),
                 "plan.csv:3: t = 1 is not after the previous row's t = 1"));
  CHECK(contains(error("t,x,y,psi,v,omega\n0,0,0,3.0,0,0\n1,0,0,-3.0,0,0\n"),
                 "plan.csv:3: psi = -3 jumps by -6 rad from the previous row; allowed: less than pi"));
  CHECK(contains(error(""), "plan.csv: the reference CSV is empty"));
  CHECK(contains(error("t,x,y,psi,v,omega\n"), "has a header but no rows"));
}

TEST_CASE("samples reference CSV: a BOM, a directory and an endless file get messages that fit them",
          "[tracking][io]") {
  // Issue 22 item 9: a UTF-8 byte order mark before the header was refused as "no column(s) t"
  // (the BOM invisible in the message), a directory was "expected a YAML file", /dev/zero got a
  // hint about splitting a profile into several runs.
  const std::string bom = "\xEF\xBB\xBF";
  const auto rows = parse_reference_csv(bom + "t,x,y,psi,v,omega\n0,0,0,0,0.1,0\n1,0.1,0,0,0.1,0\n", "b.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].x == 0.1);
  // a BOM anywhere else is not taken for one: the first column's name is not t
  try {
    parse_reference_csv("x,\xEF\xBB\xBFt,y,psi,v,omega\n", "b.csv");
    FAIL("no InputError");
  } catch (const InputError &e) {
    CHECK(contains(e.what(), "the header has no column(s) t"));
  }
  const auto load_error = [](const std::string &path) {
    try {
      load_reference_csv(path);
    } catch (const InputError &e) {
      return std::string(e.what());
    }
    FAIL("no InputError");
    return std::string();
  };
  const std::string dir = load_error(std::filesystem::temp_directory_path().string());
  // the one CSV reader's message (io/csv_table.hpp, read_csv_file), naming the reference CSV
  CHECK(contains(dir, "cannot read reference CSV '"));
  CHECK(contains(dir, "it is a directory; expected a CSV file"));
  CHECK_FALSE(contains(dir, "YAML"));
  const std::string zero = load_error("/dev/zero");
  CHECK(contains(zero, "reference CSV '/dev/zero' is larger than 4 MiB"));
  CHECK_FALSE(contains(zero, "profile"));
  CHECK(contains(zero, "interpolated linearly"));
}

TEST_CASE("load_tracking_file: paths from the file's directory, the samples cover the run, the params exist",
          "[tracking][io]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "ricimaf_test_tracking_io";
  fs::create_directories(dir / "sub");
  const auto write = [](const fs::path &p, const std::string &text) {
    std::ofstream(p, std::ios::binary) << text;
  };
  write(dir / "sub" / "plan.csv", "t,x,y,psi,v,omega\n-1,0,0,0,0.1,0\n0,0,0,0,0.1,0\n2.5,0.25,0,0,0.1,0\n");
  write(dir / "robot.yaml", "geometry: {}\n");
  const std::string head =
      "duration: 2.0\noutput_step: 0.01\ncontroller: {outer: kanayama, params: ../robot.yaml}\n"
      "drive: {kind: torque}\n";
  write(dir / "sub" / "run.yaml", head + "reference: {kind: samples, file: plan.csv}\n");
  const Tracking t = load_tracking_file((dir / "sub" / "run.yaml").string());
  CHECK(t.samples.size() == 3);
  CHECK(fs::equivalent(t.controller_params_file, dir / "robot.yaml"));
  CHECK(fs::equivalent(t.samples_file, dir / "sub" / "plan.csv"));
  CHECK(t.reference().at(1.25).x == Approx(0.125));
  // the samples must cover [0, duration]
  write(dir / "sub" / "long.yaml", "duration: 3.0\noutput_step: 0.01\ncontroller: {outer: kanayama}\n"
                                   "drive: {kind: torque}\nreference: {kind: samples, file: plan.csv}\n");
  try {
    load_tracking_file((dir / "sub" / "long.yaml").string());
    FAIL("no InputError");
  } catch (const InputError &e) {
    CHECK(contains(e.what(), "plan.csv: the samples run from t = -1 to 2.5 s; the tracking run"));
    CHECK(contains(e.what(), "needs them from t <= 0 to t >= duration = 3 s"));
  }
  // a controller parameter file that is not there
  write(dir / "sub" / "nop.yaml",
        "duration: 1.0\noutput_step: 0.01\ncontroller: {outer: kanayama, params: nope.yaml}\n"
        "drive: {kind: torque}\nreference: {kind: circle, size: 1, rate: 1}\n");
  try {
    load_tracking_file((dir / "sub" / "nop.yaml").string());
    FAIL("no InputError");
  } catch (const InputError &e) {
    CHECK(contains(e.what(), "controller.params names '"));
    CHECK(contains(
        e.what(),
        "nope.yaml', which does not exist (a relative path is taken from the tracking file's directory)"));
  }
  fs::remove_all(dir);
}
