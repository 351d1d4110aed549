// Tests of ricimaf::io: parameter, scenario and motion files, output times and the CSV format.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "ricimaf/io/csv.hpp"
#include "ricimaf/run/recorder.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

using namespace ricimaf;
using namespace ricimaf::io;

namespace {

// Every geometry and inertia key with the docs/model.md value, and nothing else.
const std::string kRequired = R"(geometry:
  wheel_radius: 0.04
  track_width: 0.20
  com_offset: 0.02
  caster_pivot_offset: 0.10
  caster_trail: 0.02
  caster_wheel_radius: 0.0125
  com_height: 0.05
inertia:
  chassis_mass: 1.5
  chassis_yaw_inertia: 0.012
  wheel_mass: 0.06
  wheel_spin_inertia: 4.8e-5
  wheel_yaw_inertia: 2.5e-5
  fork_mass: 0.01
  fork_yaw_inertia: 1.0e-6
  caster_wheel_mass: 0.015
  caster_wheel_spin_inertia: 1.17e-6
  caster_wheel_yaw_inertia: 5.9e-7
)";

// kRequired with the line "  <name>: ..." of `key` ("section.name") replaced by `line`.
std::string with_line(const std::string &key, const std::string &line) {
  const std::string name = key.substr(key.find('.') + 1);
  std::istringstream in(kRequired);
  std::string out, l;
  bool replaced = false;
  while (std::getline(in, l)) {
    if (l.rfind("  " + name + ":", 0) == 0) {
      out += line + "\n";
      replaced = true;
    } else {
      out += l + "\n";
    }
  }
  REQUIRE(replaced);
  return out;
}

// The message of the InputError `f` throws (fails the test when nothing is thrown).
template <typename F>
std::string error_of(F &&f) {
  try {
    f();
  } catch (const InputError &e) {
    return e.what();
  }
  FAIL("no InputError thrown");
  return {};
}

bool contains(const std::string &s, const std::string &part) {
  return s.find(part) != std::string::npos;
}

std::string params_error(const std::string &text) {
  return error_of([&] { parse_params(text, "robot.yaml"); });
}

void check_model_values(const Params &p) {
  CHECK(p.geometry.wheel_radius == 0.04);
  CHECK(p.geometry.track_width == 0.20);
  CHECK(p.geometry.com_offset == 0.02);
  CHECK(p.geometry.caster_pivot_offset == 0.10);
  CHECK(p.geometry.caster_trail == 0.02);
  CHECK(p.geometry.caster_wheel_radius == 0.0125);
  CHECK(p.geometry.com_height == 0.05);
  CHECK(p.inertia.chassis_mass == 1.5);
  CHECK(p.inertia.chassis_yaw_inertia == 0.012);
  CHECK(p.inertia.wheel_mass == 0.06);
  CHECK(p.inertia.wheel_spin_inertia == 4.8e-5);
  CHECK(p.inertia.wheel_yaw_inertia == 2.5e-5);
  CHECK(p.inertia.fork_mass == 0.01);
  CHECK(p.inertia.fork_yaw_inertia == 1.0e-6);
  CHECK(p.inertia.caster_wheel_mass == 0.015);
  CHECK(p.inertia.caster_wheel_spin_inertia == 1.17e-6);
  CHECK(p.inertia.caster_wheel_yaw_inertia == 5.9e-7);
}

void check_full_model_values(const Params &p) {
  check_model_values(p);
  CHECK(p.motor.rotor_inertia == 5.4e-6);
  CHECK(p.motor.gear_ratio == 1.0);
  CHECK(p.friction.axle_viscous == 0.0);
  CHECK(p.friction.swivel_viscous == 0.0);
  CHECK(p.friction.ground_mu == 0.8);
}

bool file_exists(const std::string &path) {
  return std::ifstream(path).good();
}

} // namespace

TEST_CASE("a parameter file with only the required keys takes the neutral optional values") {
  const Params p = parse_params(kRequired, "robot.yaml").robot;
  check_model_values(p);
  CHECK(p.motor.rotor_inertia == 0.0); // neutral, not the RICIMAF 5.4e-6 of Params{}
  CHECK(p.motor.gear_ratio == 1.0);
  CHECK(p.friction.axle_viscous == 0.0);
  CHECK(p.friction.swivel_viscous == 0.0);
  CHECK(p.friction.ground_mu == 0.8);
  CHECK(Params{}.motor.rotor_inertia != p.motor.rotor_inertia);
}

TEST_CASE("optional keys are read when given; empty optional sections are allowed") {
  const Params p = parse_params(kRequired + "motor:\n  gear_ratio: 19.2\n  rotor_inertia: 3e-06\n"
                                            "friction:\n  ground_mu: 0.5\n  axle_viscous: 1e-4\n",
                                "robot.yaml")
                       .robot;
  CHECK(p.motor.gear_ratio == 19.2);
  CHECK(p.motor.rotor_inertia == 3e-6);
  CHECK(p.friction.ground_mu == 0.5);
  CHECK(p.friction.axle_viscous == 1e-4);
  CHECK(p.friction.swivel_viscous == 0.0);
  const Params q = parse_params(kRequired + "motor:\nfriction:\n", "robot.yaml").robot;
  CHECK(q.motor.rotor_inertia == 0.0);
}

TEST_CASE("data/params.yaml holds the docs/model.md values") {
  check_full_model_values(load_params_file(std::string(RICIMAF_SOURCE_DIR) + "/data/params.yaml").robot);
}

TEST_CASE("the reference cases' parameter file loads with the docs/model.md values") {
  std::string path = std::string(RICIMAF_SOURCE_DIR) + "/tests/reference/params_default.yaml";
  if (!file_exists(path)) {
    WARN("no params_default.yaml found; skipped");
    return;
  }
  check_full_model_values(load_params_file(path).robot);
}

TEST_CASE("numbers in any YAML notation") {
  const std::vector<std::pair<std::string, double>> forms = {
      {"3e-06", 3e-6}, {"3.0e-06", 3e-6}, {"0.000003", 3e-6}, {"3E-6", 3e-6}, {"+3e-6", 3e-6},   {".5", 0.5},
      {"1", 1.0},      {"2.", 2.0},       {"1e2", 100.0},     {"0x10", 16.0}, {"!!float 7", 7.0}};
  for (const auto &f : forms) {
    INFO(f.first);
    const Params p = parse_params(with_line("inertia.wheel_spin_inertia", "  wheel_spin_inertia: " + f.first),
                                  "robot.yaml")
                         .robot;
    CHECK(p.inertia.wheel_spin_inertia == f.second);
  }
  // Offsets may be negative (a rear caster).
  const Params rear =
      parse_params(with_line("geometry.caster_pivot_offset", "  caster_pivot_offset: -0.1"), "robot.yaml")
          .robot;
  CHECK(rear.geometry.caster_pivot_offset == -0.1);
}

TEST_CASE("a missing required key is named with its range") {
  for (const std::string key : {"geometry.wheel_radius", "geometry.com_height", "inertia.chassis_mass",
                                "inertia.caster_wheel_yaw_inertia"}) {
    INFO(key);
    const std::string msg = params_error(with_line(key, "  # removed"));
    CHECK(contains(msg, "robot.yaml"));
    CHECK(contains(msg, "missing"));
    CHECK(contains(msg, key));
    CHECK(contains(msg, "a finite number"));
  }
  const std::string msg = params_error("motor:\n  gear_ratio: 2\n");
  CHECK(contains(msg, "geometry.wheel_radius (a finite number > 0)"));
  CHECK(contains(msg, "inertia.wheel_mass (a finite number >= 0)"));
}

TEST_CASE("unknown keys and sections are rejected, naming the known ones") {
  std::string msg = params_error(kRequired + "motor:\n  gear_ration: 2\n");
  CHECK(contains(msg, "unknown key motor.gear_ration"));
  CHECK(contains(msg, "rotor_inertia, gear_ratio"));
  CHECK(contains(msg, "robot.yaml:21:3"));
  msg = params_error(kRequired + "battery:\n  voltage: 12\n");
  CHECK(contains(msg, "unknown section 'battery'"));
  CHECK(contains(msg, "geometry, inertia, motor, friction"));
  msg = params_error(kRequired + "motor:\n  gear_ratio: 2\n  gear_ratio: 3\n");
  CHECK(contains(msg, "motor.gear_ratio is given twice"));
}

TEST_CASE("values of the wrong type are rejected") {
  const std::string key = "geometry.wheel_radius";
  struct Case {
    std::string line, expect;
  };
  const std::vector<Case> cases = {
      {"  wheel_radius: \"0.04\"", "is a quoted string"}, {"  wheel_radius: four", "is not a number"},
      {"  wheel_radius: [0.04, 0.05]", "is a sequence"},  {"  wheel_radius: {a: 1}", "is a mapping"},
      {"  wheel_radius: true", "is not a number"},        {"  wheel_radius:", "has no value"},
      {"  wheel_radius: 0.04m", "is not a number"},       {"  wheel_radius: inf", "is not a number"}};
  for (const Case &c : cases) {
    INFO(c.line);
    const std::string msg = params_error(with_line(key, c.line));
    CHECK(contains(msg, key));
    CHECK(contains(msg, c.expect));
    CHECK(contains(msg, "a finite number > 0"));
  }
  CHECK(contains(params_error("geometry: 3\n"), "section geometry = 3 is a scalar"));
  CHECK(contains(params_error("- 1\n- 2\n"), "not a sequence"));
  CHECK(contains(params_error(""), "empty"));
}

TEST_CASE("non-finite values are rejected") {
  for (const std::string v : {".nan", ".NaN", ".inf", "-.inf", "+.Inf"}) {
    INFO(v);
    const std::string msg = params_error(with_line("inertia.chassis_mass", "  chassis_mass: " + v));
    CHECK(contains(msg, "inertia.chassis_mass = " + v + " is not finite"));
    CHECK(contains(msg, "a finite number > 0"));
  }
  const std::string msg = params_error(with_line("geometry.com_offset", "  com_offset: .nan"));
  CHECK(contains(msg, "geometry.com_offset = .nan is not finite; expected a finite number"));
}

TEST_CASE("values out of their docs/files.md range are rejected") {
  struct Case {
    std::string key, value, allowed;
  };
  const std::vector<Case> cases = {
      {"geometry.wheel_radius", "0", "> 0"},          {"geometry.track_width", "-0.2", "> 0"},
      {"geometry.caster_trail", "0.0", "> 0"},        {"geometry.caster_wheel_radius", "-1e-3", "> 0"},
      {"geometry.com_height", "-0.01", ">= 0"},       {"inertia.chassis_mass", "0", "> 0"},
      {"inertia.chassis_yaw_inertia", "0", "> 0"},    {"inertia.wheel_mass", "-0.06", ">= 0"},
      {"inertia.caster_wheel_mass", "-1e-9", ">= 0"}, {"inertia.fork_yaw_inertia", "-1e-6", ">= 0"}};
  for (const Case &c : cases) {
    INFO(c.key);
    const std::string name = c.key.substr(c.key.find('.') + 1);
    const std::string msg = params_error(with_line(c.key, "  " + name + ": " + c.value));
    CHECK(contains(msg, c.key + " = " + c.value + " is out of range"));
    CHECK(contains(msg, "allowed: a finite number " + c.allowed));
  }
  CHECK(contains(params_error(kRequired + "motor:\n  gear_ratio: 0\n"),
                 "motor.gear_ratio = 0 is out of range; allowed: a finite number > 0"));
  CHECK(contains(params_error(kRequired + "friction:\n  ground_mu: -0.1\n"),
                 "friction.ground_mu = -0.1 is out of range; allowed: a finite number >= 0"));
  CHECK(contains(params_error(kRequired + "friction:\n  swivel_viscous: -1\n"), "friction.swivel_viscous"));
  // A massless caster, as the paper assumes, is allowed.
  const Params p =
      parse_params(with_line("inertia.caster_wheel_mass", "  caster_wheel_mass: 0"), "robot.yaml").robot;
  CHECK(p.inertia.caster_wheel_mass == 0.0);
}

TEST_CASE("malformed YAML and unreadable files") {
  const std::string msg = params_error("geometry:\n  wheel_radius: [0.04\n");
  CHECK(contains(msg, "robot.yaml"));
  CHECK(contains(msg, "malformed YAML"));
  const std::string missing = error_of([] { load_params_file("/nonexistent/robot.yaml"); });
  CHECK(contains(missing, "cannot open parameter file '/nonexistent/robot.yaml'"));
}

// ---------------------------------------------------------------------------------------------
// The stepper: section (docs/model.md section 13)

namespace {

// The RICIMAF stepper section (docs/model.md section 13's table), every key given.
const std::string kStepper = R"(stepper:
  rotor_teeth: 50
  holding_torque: 0.40
  rated_current: 1.7
  phase_resistance: 1.5
  phase_inductance: 2.8e-3
  detent_torque: 0.015
  damping: 5.0e-3
  run_current: 1.2
  supply_voltage: 12.0
)";

// The stepper keys with the text of their allowed values (docs/model.md section 13), as the loader must
// write it; written out here, not taken from the code's list.
const std::vector<std::pair<std::string, std::string>> kStepperKeys = {
    {"rotor_teeth", "an integer >= 1"},          {"holding_torque", "a finite number > 0"},
    {"rated_current", "a finite number > 0"},    {"phase_resistance", "a finite number > 0"},
    {"phase_inductance", "a finite number > 0"}, {"detent_torque", "a finite number >= 0"},
    {"damping", "a finite number >= 0"},         {"run_current", "a finite number > 0"},
    {"supply_voltage", "a finite number > 0"}};

// kRequired plus kStepper with the line of stepper key `name` replaced by `line`.
std::string with_stepper_line(const std::string &name, const std::string &line) {
  std::istringstream in(kStepper);
  std::string out, l;
  bool replaced = false;
  while (std::getline(in, l)) {
    if (l.rfind("  " + name + ":", 0) == 0) {
      out += line + "\n";
      replaced = true;
    } else {
      out += l + "\n";
    }
  }
  REQUIRE(replaced);
  return kRequired + out;
}

void check_stepper_values(const DriveParams &p) {
  REQUIRE(p.stepper.has_value());
  const Stepper &s = *p.stepper;
  CHECK(s.rotor_teeth == 50);
  CHECK(s.holding_torque == 0.40);
  CHECK(s.rated_current == 1.7);
  CHECK(s.phase_resistance == 1.5);
  CHECK(s.phase_inductance == 2.8e-3);
  CHECK(s.detent_torque == 0.015);
  CHECK(s.damping == 5.0e-3);
  CHECK(s.run_current == 1.2);
  CHECK(s.supply_voltage == 12.0);
}

} // namespace

TEST_CASE("stepper: the section loads; without it there are no stepper drives") {
  check_stepper_values(parse_params(kRequired + kStepper, "robot.yaml"));
  CHECK_FALSE(parse_params(kRequired, "robot.yaml").stepper.has_value());
  // run_current may be left out: the driver then runs at the rated current
  const DriveParams p = parse_params(with_stepper_line("run_current", "  # none"), "robot.yaml");
  REQUIRE(p.stepper.has_value());
  CHECK(p.stepper->run_current == 1.7);
  const DriveParams q =
      parse_params(with_stepper_line("rated_current", "  rated_current: 2.5"), "robot.yaml");
  CHECK(q.stepper->run_current == 1.2); // given: kept
  CHECK(validate(p).ok);
}

TEST_CASE("stepper: data/params.yaml holds the docs/model.md section 13 values") {
  const DriveParams p = load_params_file(std::string(RICIMAF_SOURCE_DIR) + "/data/params.yaml");
  check_full_model_values(p.robot);
  check_stepper_values(p);
}

TEST_CASE("stepper: the drive reference cases' parameter files load with the expected values") {
  int found = 0;
  for (const std::string name : {"stepper_gentle.params.yaml", "stepper_stall.params.yaml"}) {
    std::string path = std::string(RICIMAF_SOURCE_DIR) + "/tests/reference/" + name;
    if (!file_exists(path)) {
      WARN("no " << name << " found; skipped");
      continue;
    }
    ++found;
    INFO(path);
    const DriveParams p = load_params_file(path);
    check_full_model_values(p.robot);
    check_stepper_values(p);
  }
  if (found == 0) WARN("no drive reference parameter file found");
}

TEST_CASE("stepper: every key but run_current is required when the section is there") {
  for (const auto &k : kStepperKeys) {
    if (k.first == "run_current") continue;
    INFO(k.first);
    const std::string msg = params_error(with_stepper_line(k.first, "  # removed"));
    CHECK(contains(msg, "robot.yaml: missing required key(s): stepper." + k.first + " (" + k.second + ")"));
  }
  // an empty section names all eight
  const std::string msg = params_error(kRequired + "stepper:\n");
  for (const auto &k : kStepperKeys) {
    INFO(k.first);
    CHECK(contains(msg, "stepper." + k.first) == (k.first != "run_current"));
  }
}

TEST_CASE("stepper: values of the wrong type are rejected, naming the key") {
  struct Form {
    std::string value, expect;
  };
  const std::vector<Form> forms = {
      {"\"1\"", "is a quoted string"}, {"[1, 2]", "is a sequence"}, {"{a: 1}", "is a mapping"},
      {"true", "is not a number"},     {"", "has no value"},        {"12V", "is not a number"}};
  for (const auto &k : kStepperKeys) {
    for (const Form &f : forms) {
      INFO(k.first << ": " << f.value);
      const std::string msg = params_error(with_stepper_line(k.first, "  " + k.first + ": " + f.value));
      CHECK(contains(msg, "stepper." + k.first));
      CHECK(contains(msg, f.expect));
      CHECK(contains(msg, k.second));
      CHECK(contains(msg, "robot.yaml:"));
    }
  }
}

TEST_CASE("stepper: non-finite values are rejected, naming the key") {
  for (const auto &k : kStepperKeys) {
    for (const std::string v : {".nan", ".inf", "-.inf", "1e999"}) {
      INFO(k.first << ": " << v);
      const std::string msg = params_error(with_stepper_line(k.first, "  " + k.first + ": " + v));
      // rotor_teeth is an integer: a non-finite value is not one; 1e999 overflows a double
      const std::string expect = k.first == "rotor_teeth" ? " is not an integer"
                                 : v == "1e999" ? " is too large for a double (magnitude above 1.8e308)"
                                                : " is not finite";
      CHECK(contains(msg, "stepper." + k.first + " = " + v + expect + "; expected " + k.second));
    }
  }
}

TEST_CASE("stepper: values out of their docs/model.md range are rejected, naming the key") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"rotor_teeth", "0"},        {"rotor_teeth", "-50"},      {"holding_torque", "0"},
      {"holding_torque", "-0.4"},  {"rated_current", "0"},      {"phase_resistance", "-1.5"},
      {"phase_inductance", "0.0"}, {"detent_torque", "-0.015"}, {"damping", "-1e-9"},
      {"run_current", "0"},        {"supply_voltage", "-12"}};
  for (const auto &c : cases) {
    std::string allowed;
    for (const auto &k : kStepperKeys)
      if (k.first == c.first) allowed = k.second;
    INFO(c.first << ": " << c.second);
    const std::string msg = params_error(with_stepper_line(c.first, "  " + c.first + ": " + c.second));
    CHECK(contains(msg, "stepper." + c.first + " = " + c.second + " is out of range; allowed: " + allowed));
  }
  // zero detent torque and damping are allowed
  const DriveParams p = parse_params(with_stepper_line("damping", "  damping: 0"), "robot.yaml");
  CHECK(p.stepper->damping == 0.0);
}

TEST_CASE("stepper: rotor_teeth must be written as an integer") {
  for (const std::string v : {"50.5", "50.0", "5e1", "50.", "!!float 50"}) {
    INFO(v);
    const std::string msg = params_error(with_stepper_line("rotor_teeth", "  rotor_teeth: " + v));
    CHECK(contains(msg, "stepper.rotor_teeth = "));
    CHECK(contains(msg, " is not an integer; expected an integer >= 1"));
  }
  CHECK(contains(params_error(with_stepper_line("rotor_teeth", "  rotor_teeth: \"50\"")),
                 "is a quoted string"));
  CHECK(contains(params_error(with_stepper_line("rotor_teeth", "  rotor_teeth: fifty")), "is not a number"));
  CHECK(contains(
      params_error(with_stepper_line("rotor_teeth", "  rotor_teeth: 99999999999")),
      "stepper.rotor_teeth = 99999999999 is out of range; allowed: an integer >= 1 (at most 2147483647)"));
  CHECK(contains(params_error(with_stepper_line("rotor_teeth", "  rotor_teeth: 99999999999999999999999")),
                 "is out of range"));
  // integer notations YAML's core schema knows
  for (const auto &f : std::vector<std::pair<std::string, int>>{
           {"50", 50}, {"+50", 50}, {"0x32", 50}, {"0o62", 50}, {"!!int 50", 50}, {"1", 1}, {"200", 200}}) {
    INFO(f.first);
    CHECK(parse_params(with_stepper_line("rotor_teeth", "  rotor_teeth: " + f.first), "robot.yaml")
              .stepper->rotor_teeth == f.second);
  }
}

TEST_CASE("stepper: unknown stepper keys are rejected, naming the known ones") {
  const std::string msg = params_error(kRequired + kStepper + "  rotor_teth: 50\n");
  CHECK(contains(msg, "unknown key stepper.rotor_teth"));
  CHECK(contains(msg, "rotor_teeth, holding_torque, rated_current, phase_resistance, phase_inductance, "
                      "detent_torque, damping, run_current, supply_voltage"));
  CHECK(contains(params_error(kRequired + kStepper + "  damping: 1e-3\n"), "stepper.damping is given twice"));
  CHECK(contains(params_error(kRequired + "stepper: 3\n"), "section stepper = 3 is a scalar"));
  CHECK(contains(params_error(kRequired + "battery:\n  v: 1\n"),
                 "geometry, inertia, motor, friction, stepper"));
}

// ---------------------------------------------------------------------------------------------
// Scenario and motion files

namespace {
const std::string kScenario = R"(duration: 10.0
output_step: 0.01
initial:
  x: 1.0
  y: -2.0
  psi: 0.5
  theta_r: 3.0
  theta_l: 4.0
  sigma: 0.3
  theta_c: 7.0
  dtheta_r: 10.0
  dtheta_l: 9e0
torque:
  - [0.0, 0.02, 0.02]
  - [5.0, 0.02, -0.01]
)";

const std::string kMotion = R"(duration: 6.0
output_step: 0.01
initial:
  sigma: 0.3
wheel_rates:
  - [0.0, 0.0, 0.0]
  - [1.0, 10.0, 10.0]
)";

std::string scenario_error(const std::string &text) {
  return error_of([&] { parse_scenario(text, "run.yaml"); });
}
std::string motion_error(const std::string &text) {
  return error_of([&] { parse_motion(text, "move.yaml"); });
}
} // namespace

TEST_CASE("a scenario file loads") {
  const Scenario s = parse_scenario(kScenario, "run.yaml");
  CHECK(s.duration == 10.0);
  CHECK(s.output_step == 0.01);
  CHECK(s.q0[coord::X] == 1.0);
  CHECK(s.q0[coord::Y] == -2.0);
  CHECK(s.q0[coord::PSI] == 0.5);
  CHECK(s.q0[coord::THETA_R] == 3.0);
  CHECK(s.q0[coord::THETA_L] == 4.0);
  CHECK(s.q0[coord::SIGMA] == 0.3);
  CHECK(s.q0[coord::THETA_C] == 7.0);
  CHECK(s.eta0[0] == 10.0);
  CHECK(s.eta0[1] == 9.0);
  REQUIRE(s.torque.size() == 2);
  CHECK(s.torque[1].t == 5.0);
  CHECK(s.torque[1].right == 0.02);
  CHECK(s.torque[1].left == -0.01);
  const PiecewiseLinear prof = s.torque_profile();
  CHECK(prof.value(2.5)[1] == Approx(0.005));
  // initial may be omitted: all zero.
  const Scenario z = parse_scenario("duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, 1]\n", "run.yaml");
  CHECK(z.q0.isZero(0.0));
  CHECK(z.eta0.isZero(0.0));
}

TEST_CASE("a motion file loads") {
  const Motion m = parse_motion(kMotion, "move.yaml");
  CHECK(m.duration == 6.0);
  CHECK(m.q0[coord::SIGMA] == 0.3);
  REQUIRE(m.wheel_rates.size() == 2);
  CHECK(m.wheel_rates[1].right == 10.0);
  CHECK(m.wheel_rate_profile().slope(0.5)[0] == Approx(10.0));
}

TEST_CASE("the reference scenario and motion files load") {
  std::string dir = std::string(RICIMAF_SOURCE_DIR) + "/tests/reference/";
  if (!file_exists(dir + "straight_then_turn.scenario.yaml")) {
    WARN("no reference files found; skipped");
    return;
  }
  const Scenario s = load_scenario_file(dir + "straight_then_turn.scenario.yaml");
  CHECK(s.torque.size() == 5);
  CHECK(s.q0[coord::SIGMA] == 0.3);
  const Scenario r = load_scenario_file(dir + "reverse_flip.scenario.yaml");
  CHECK(r.eta0[0] == 10.0);
  const Motion m = load_motion_file(dir + "trapezoid_turn.motion.yaml");
  CHECK(m.wheel_rates.size() == 6);
  CHECK(m.duration == 5.5);
}

TEST_CASE("bad scenario files are rejected with a clear message") {
  struct Case {
    std::string text, expect;
  };
  const std::string tq = "torque:\n  - [0, 1, 1]\n";
  const std::vector<Case> cases = {
      {"output_step: 0.1\n" + tq, "missing required key(s): duration"},
      {"duration: 1\n" + tq, "missing required key(s): output_step"},
      {"duration: 1\noutput_step: 0.1\n", "missing required key(s): torque"},
      {"duration: 0\noutput_step: 0.1\n" + tq, "duration = 0 is out of range; allowed: a finite number > 0"},
      {"duration: -1\noutput_step: 0.1\n" + tq, "duration = -1 is out of range"},
      {"duration: 1\noutput_step: 0\n" + tq, "output_step = 0 is out of range; allowed: a finite number > 0"},
      {"duration: .inf\noutput_step: 0.1\n" + tq, "duration = .inf is not finite"},
      {"duration: ten\noutput_step: 0.1\n" + tq, "duration = ten is not a number"},
      {"duration: [1]\noutput_step: 0.1\n" + tq, "duration = [1] is a sequence"},
      {"duration: 1\noutput_step: 0.1\nspeed: 3\n" + tq, "unknown key speed"},
      {"duration: 1\noutput_step: 0.1\ninitial:\n  z: 1\n" + tq, "unknown key initial.z"},
      {"duration: 1\noutput_step: 0.1\ninitial:\n  sigma: .nan\n" + tq, "initial.sigma = .nan is not finite"},
      {"duration: 1\noutput_step: 0.1\ninitial:\n  sigma: abc\n" + tq, "initial.sigma = abc is not a number"},
      {"duration: 1\noutput_step: 0.1\ninitial: 3\n" + tq, "initial = 3 is a scalar"},
      {"duration: 1\noutput_step: 0.1\ntorque: []\n", "torque is empty"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n", "torque has no breakpoints"},
      {"duration: 1\noutput_step: 0.1\ntorque: 0.5\n", "torque = 0.5 is a scalar"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1]\n", "torque[0] = [0, 1] is not a breakpoint"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, 1, 1]\n", "a list of 3 numbers [t, tau_r, tau_l]"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - 0\n", "torque[0] = 0 is not a breakpoint"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, x, 1]\n", "torque[0] tau_r = x is not a number"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, .inf]\n", "torque[0] tau_l = .inf is not finite"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, 1]\n  - [0, 2, 2]\n", "strictly increasing"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [1, 1, 1]\n  - [0.5, 2, 2]\n",
       "torque[1] t = 0.5 is not after torque[0] t = 1"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates:\n  - [0, 1, 1]\n", "belongs in a motion file"},
      {"duration: 1\nduration: 2\noutput_step: 0.1\n" + tq, "duration is given twice"},
      {"duration: 1e3\noutput_step: 1e-9\n" + tq, "the cap is at most 100000000 (10^8) rows"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, 1\n", "malformed YAML"},
  };
  for (const Case &c : cases) {
    INFO(c.text);
    const std::string msg = scenario_error(c.text);
    CHECK(contains(msg, "run.yaml"));
    CHECK(contains(msg, c.expect));
  }
  // Breakpoint times name their neighbour; tau limits are not this loader's business.
  CHECK_NOTHROW(parse_scenario("duration: 1\noutput_step: 0.1\ntorque:\n  - [-1, 5, -5]\n", "run.yaml"));
}

TEST_CASE("bad motion files are rejected with a clear message") {
  struct Case {
    std::string text, expect;
  };
  const std::string wr = "wheel_rates:\n  - [0, 1, 1]\n";
  const std::vector<Case> cases = {
      {"duration: 1\noutput_step: 0.1\ninitial:\n  dtheta_r: 1\n" + wr,
       "initial.dtheta_r is not allowed in a motion file: the wheel_rates profile gives the wheel rates"},
      {"duration: 1\noutput_step: 0.1\ninitial:\n  dtheta_l: 1\n" + wr, "initial.dtheta_l is not allowed"},
      {"duration: 1\noutput_step: 0.1\n", "missing required key(s): wheel_rates"},
      {"duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, 1]\n", "belongs in a scenario file"},
      {"duration: 1\noutput_step: -0.1\n" + wr, "output_step = -0.1 is out of range"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates:\n  - [0, 1]\n", "[t, dtheta_r, dtheta_l]"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates:\n  - [0, 1, 1]\n  - [0, 1, 1]\n", "strictly increasing"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates:\n  - [0, 1, .nan]\n", "wheel_rates[0] dtheta_l = .nan"},
      {"duration: 1\noutput_step: 0.1\nwheel_rates: []\n", "wheel_rates is empty"},
  };
  for (const Case &c : cases) {
    INFO(c.text);
    const std::string msg = motion_error(c.text);
    CHECK(contains(msg, "move.yaml"));
    CHECK(contains(msg, c.expect));
  }
}

TEST_CASE("output times: duration a multiple of the step") {
  const OutputTimes a(6.0, 0.01);
  REQUIRE(a.count() == 601);
  CHECK(a.time(0) == 0.0);
  CHECK(a.time(57) == 0.57); // k / 100, the double nearest the decimal, not 57 * 0.01
  CHECK(a.time(230) == 2.3);
  CHECK(a.time(600) == 6.0);
  const OutputTimes b(0.3, 0.1); // 0.3 / 0.1 = 2.9999999999999996 in floating point
  REQUIRE(b.count() == 4);
  CHECK(b.time(3) == 0.3);
  const OutputTimes c(1.0, 0.25);
  REQUIRE(c.count() == 5);
  CHECK(c.time(2) == 0.5);
  const OutputTimes d(7.5, 2.5); // step > 1
  REQUIRE(d.count() == 4);
  CHECK(d.time(1) == 2.5);
  CHECK(d.time(3) == 7.5);
  const OutputTimes e(0.5, 1.0); // a single interval longer than the run
  REQUIRE(e.count() == 2);
  CHECK(e.time(1) == 0.5);
}

TEST_CASE("output times: duration not a multiple of the step") {
  const OutputTimes a(1.0, 0.3);
  REQUIRE(a.count() == 5); // 0, 0.3, 0.6, 0.9, then 1.0
  CHECK(a.time(1) == 0.3);
  CHECK(a.time(3) == Approx(0.9).epsilon(1e-15));
  CHECK(a.time(4) == 1.0);
  const OutputTimes b(0.105, 0.01);
  REQUIRE(b.count() == 12);
  CHECK(b.time(10) == 0.1);
  CHECK(b.time(11) == 0.105);
  // Strictly increasing in every case.
  for (const OutputTimes &g : {a, b, OutputTimes(6.0, 0.01), OutputTimes(10.000001, 0.01)}) {
    for (std::size_t k = 1; k < g.count(); ++k)
      CHECK(g.time(k) > g.time(k - 1));
  }
  CHECK(OutputTimes(10.000001, 0.01).count() == 1002);
}

// ---------------------------------------------------------------------------------------------
// CSV

TEST_CASE("CSV header: the fixed columns then the load columns") {
  const std::string h = run::standard_columns().header();
  CHECK(h.rfind("t,x,y,psi,theta_r,theta_l,sigma,theta_c,dtheta_r,dtheta_l,dsigma,dtheta_c,v,omega,"
                "tau_r,tau_l,lambda_lat,lambda_r,lambda_l,lambda_caster_roll,lambda_caster_lat,"
                "kinetic_energy,constraint_residual,",
                0) == 0);
  CHECK(h.size() > 6);
  CHECK(h.substr(h.find("constraint_residual,") + 20) ==
        "normal_r,normal_l,normal_caster,grip_r,grip_l,grip_caster");
  std::size_t commas = 0;
  for (char ch : h)
    commas += ch == ',';
  CHECK(int(commas) + 1 == 29);
  CHECK(run::standard_columns().size() == 29);
}

TEST_CASE("CSV numbers: shortest round-trip form, inf and nan spelled out") {
  CHECK(format_number(0.01) == "0.01");
  CHECK(format_number(1e-5) == "1e-05");
  CHECK(format_number(0.0) == "0");
  CHECK(format_number(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(format_number(-std::numeric_limits<double>::infinity()) == "-inf");
  CHECK(format_number(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_number(-std::numeric_limits<double>::quiet_NaN()) == "nan");
  const std::vector<double> values = {0.1 + 0.2,          1.0 / 3.0,
                                      290.59204339656475, -2.2250738585072014e-308,
                                      4.9e-324,           1.7976931348623157e308,
                                      6.02214076e23,      -0.0,
                                      123456789.0};
  for (double v : values) {
    const std::string s = format_number(v);
    INFO(s);
    CHECK(std::strtod(s.c_str(), nullptr) == v);
    CHECK(std::signbit(std::strtod(s.c_str(), nullptr)) == std::signbit(v));
  }
}

TEST_CASE("CSV row: every column in order and reads back exactly") {
  const Model model;
  Vector7<double> q, qdot;
  q << 1.0 / 3.0, -2.5, 0.7, 12.25, 11.0, 0.3, 40.0;
  qdot << 0.1, 0.2, 0.05, 10.0 / 3.0, 9.5, -0.01, 21.0;
  const Vector2<double> tau(0.02, -0.01);
  Vector5<double> lambda;
  lambda << 0.5, 0.7, 0.72, -0.006, 4e-5;
  const TrajectoryRow row = make_row(model, 0.57, q, qdot, Vector7<double>::Zero(), tau, lambda);
  const run::Recorder rec = run::standard_columns();
  std::vector<double> values(rec.size());
  rec.record(row, values.data());
  const std::string line = csv_line(values.data(), values.size());
  CHECK(line.find('\n') == std::string::npos);
  std::vector<double> cols;
  std::size_t pos = 0;
  while (pos <= line.size()) {
    const std::size_t next = std::min(line.find(',', pos), line.size());
    cols.push_back(std::strtod(line.substr(pos, next - pos).c_str(), nullptr));
    pos = next + 1;
  }
  REQUIRE(cols.size() == 29);
  const std::vector<double> expected = {row.t,
                                        q[0],
                                        q[1],
                                        q[2],
                                        q[3],
                                        q[4],
                                        q[5],
                                        q[6],
                                        qdot[3],
                                        qdot[4],
                                        qdot[5],
                                        qdot[6],
                                        row.u,
                                        row.omega,
                                        tau[0],
                                        tau[1],
                                        lambda[0],
                                        lambda[1],
                                        lambda[2],
                                        lambda[3],
                                        lambda[4],
                                        row.kinetic_energy,
                                        row.constraint_residual,
                                        row.loads.normal_r,
                                        row.loads.normal_l,
                                        row.loads.normal_caster,
                                        row.loads.grip_r,
                                        row.loads.grip_l,
                                        row.loads.grip_caster};
  for (int i = 0; i < 29; ++i) {
    INFO("column " << i);
    CHECK(cols[std::size_t(i)] == expected[std::size_t(i)]);
  }
  CHECK(row.kinetic_energy > 0.0);
}

TEST_CASE("CSV row: lifted contacts write inf, indeterminate loads nan") {
  TrajectoryRow row;
  row.loads.grip_l = std::numeric_limits<double>::infinity();
  row.loads.normal_caster = std::numeric_limits<double>::quiet_NaN();
  const run::Recorder rec = run::standard_columns();
  std::vector<double> values(rec.size());
  rec.record(row, values.data());
  const std::string line = csv_line(values.data(), values.size());
  CHECK(contains(line, ",nan,"));
  CHECK(line.substr(line.size() - 6) == ",inf,0");
}

// ---------------------------------------------------------------------------------------------
// Hostile input (issue #15): files that are not files, sizes, depth, documents, number ranges,
// long values in messages, row counts. Each case failed before its fix.

namespace {
// A scenario that loads, with `extra` lines in front.
std::string valid_scenario(const std::string &extra = "") {
  return extra + "duration: 1\noutput_step: 0.1\ntorque:\n  - [0, 1, 1]\n";
}

// A fresh file in the temporary directory holding `text`; removed when the object goes.
struct TempFile {
  std::string path;
  TempFile(const std::string &name, const std::string &text)
      : path((std::filesystem::temp_directory_path() / ("ricimaf_test_io_" + name)).string()) {
    std::ofstream(path, std::ios::binary) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
};
} // namespace

TEST_CASE("a directory given as an input file is an InputError naming it") {
  const std::string dir = std::string(RICIMAF_SOURCE_DIR) + "/tests";
  for (const std::string &msg :
       {error_of([&] { load_params_file(dir); }), error_of([&] { load_scenario_file(dir); }),
        error_of([&] { load_motion_file(dir); })}) {
    INFO(msg);
    CHECK(contains(msg, "'" + dir + "'"));
    CHECK(contains(msg, "is a directory"));
  }
  CHECK(contains(error_of([&] { load_motion_file(dir); }), "motion file"));
}

TEST_CASE("an input above the size cap is refused after reading at most cap + 1 bytes") {
  CHECK(kMaxInputBytes == 4u * 1024u * 1024u);
  // An endless input: refused at once instead of growing memory without bound.
  const std::string zero = error_of([] { load_scenario_file("/dev/zero"); });
  CHECK(contains(zero, "scenario file '/dev/zero'"));
  CHECK(contains(zero, "larger than 4 MiB (4194304 bytes)"));
  // One byte over the cap, as a file and as text; exactly the cap loads.
  const std::string body = valid_scenario();
  const std::string pad(kMaxInputBytes - body.size() - 1, ' ');
  const std::string at_cap = body + "#" + pad;
  REQUIRE(at_cap.size() == kMaxInputBytes);
  CHECK(parse_scenario(at_cap, "run.yaml").duration == 1.0);
  const TempFile over("over_cap.yaml", at_cap + " ");
  CHECK(contains(error_of([&] { load_scenario_file(over.path); }), "larger than 4 MiB"));
  const std::string text_msg = scenario_error(at_cap + " ");
  CHECK(contains(text_msg, "run.yaml"));
  CHECK(contains(text_msg, "larger than 4 MiB"));
  CHECK(contains(params_error(std::string(kMaxInputBytes + 1, '#')), "parameter file is larger than 4 MiB"));
}

TEST_CASE("a file with more than one YAML document is refused, naming where the second starts") {
  // The second document is malformed: it used to be ignored without being read.
  std::string msg = scenario_error(valid_scenario() + "---\n[[[ bad\n");
  CHECK(contains(msg, "run.yaml:5:1"));
  CHECK(contains(msg, "a second YAML document"));
  CHECK(contains(msg, "a scenario file holds one"));
  msg = motion_error("duration: 1\noutput_step: 0.1\nwheel_rates: [[0, 1, 1]]\n---\nduration: 2\n");
  CHECK(contains(msg, "move.yaml:4:1"));
  CHECK(contains(msg, "a second YAML document"));
  CHECK(contains(params_error(kRequired + "---\n"), "a second YAML document"));
  // An explicit start of the one document and an explicit end are fine.
  CHECK(parse_scenario("---\n" + valid_scenario() + "...\n", "run.yaml").output_step == 0.1);
}

TEST_CASE("nesting deeper than the parser's limit is a clear error, without a stack overflow") {
  const std::vector<std::string> deep = {
      "duration: " + std::string(100000, '['),
      "duration: " + std::string(600, '[') + std::string(600, ']') + "\n",
      [] {
        std::string s = "duration: ";
        for (int i = 0; i < 100000; ++i)
          s += "{a: ";
        return s;
      }(),
      [] {
        std::string s;
        for (int i = 0; i < 1500; ++i)
          s += std::string(std::size_t(i), ' ') + "a:\n";
        return s;
      }(),
  };
  for (const std::string &text : deep) {
    const std::string msg = scenario_error(text);
    INFO(msg.substr(0, 200));
    CHECK(contains(msg, "run.yaml:"));
    CHECK(contains(msg, "nested more than 499 levels deep"));
    CHECK_FALSE(contains(msg, "bad file"));
  }
  // 498 levels inside the top-level mapping are still parsed (and then rejected for their type).
  const std::string ok_depth = "duration: " + std::string(498, '[') + std::string(498, ']') + "\n";
  CHECK(contains(scenario_error(ok_depth), "duration = [[["));
}

TEST_CASE("a number that underflows is the nearest double, 0; one that overflows names the key") {
  const Scenario s =
      parse_scenario(valid_scenario("initial: {x: 1e-400, y: -1e-400, psi: 2.5e-324}\n"), "run.yaml");
  CHECK(s.q0[coord::X] == 0.0);
  CHECK(s.q0[coord::Y] == 0.0);
  CHECK(s.q0[coord::PSI] == 4.9406564584124654e-324); // the smallest subnormal, as strtod gives
  // Zero where > 0 is required is then out of range, named with the value as written.
  CHECK(contains(params_error(with_line("geometry.wheel_radius", "  wheel_radius: 1e-400")),
                 "geometry.wheel_radius = 1e-400 is out of range; allowed: a finite number > 0"));
  for (const std::string v : {"1e400", "-1e400", "1.7976931348623159e308", "0.0001e99999999999999999999"}) {
    INFO(v);
    const std::string msg = scenario_error(valid_scenario("initial: {sigma: " + v + "}\n"));
    CHECK(contains(msg, "run.yaml:1:"));
    CHECK(contains(msg, "initial.sigma = " + v + " is too large for a double (magnitude above 1.8e308)"));
  }
  CHECK(contains(params_error(with_line("inertia.chassis_mass", "  chassis_mass: 1e999")),
                 "inertia.chassis_mass = 1e999 is too large for a double"));
  // Integers in hex beyond 64 bits are numbers too.
  CHECK(parse_scenario(valid_scenario("initial: {x: 0x10000000000000000}\n"), "run.yaml").q0[coord::X] ==
        18446744073709551616.0);
}

TEST_CASE("a long value or key is cut in messages, with its length") {
  const std::string big(200000, 'x');
  std::string msg = scenario_error("duration: " + big + "\noutput_step: 0.1\ntorque: [[0, 1, 1]]\n");
  CHECK(msg.size() < 300);
  CHECK(contains(msg, "duration = xxxxxxxx"));
  CHECK(contains(msg, "... (200000 bytes) is not a number"));
  // A key longer than 1024 characters is an explicit key (? key : value) in YAML.
  msg = scenario_error(valid_scenario("? " + big + "\n: 1\n"));
  CHECK(msg.size() < 300);
  CHECK(contains(msg, "unknown key xxxx"));
  CHECK(contains(msg, "... (200000 bytes)"));
  msg = params_error(kRequired + "motor:\n  ? " + big + "\n  : 1\n");
  CHECK(msg.size() < 400);
  CHECK(contains(msg, "... (200000 bytes)"));
  msg = params_error("? " + big + "\n: {a: 1}\n");
  CHECK(msg.size() < 300);
  CHECK(contains(msg, "unknown section 'xxx"));
  // A sequence of 100001 numbers as a value.
  std::string seq = "[1";
  for (int i = 0; i < 100000; ++i)
    seq += ", 1";
  msg = scenario_error("duration: " + seq + "]\noutput_step: 0.1\ntorque: [[0, 1, 1]]\n");
  CHECK(msg.size() < 300);
  CHECK(contains(msg, "duration = [1, 1, 1"));
  CHECK(contains(msg, "(100001 items) is a sequence"));
}

TEST_CASE("more rows than the cap of 10^8 are refused up front with how to split the run") {
  CHECK(kMaxOutputRows == 1e8);
  // 2e8 rows (the old cap of 1e9 let it through).
  std::string msg = scenario_error("duration: 2e5\noutput_step: 1e-3\ntorque: [[0, 1, 1]]\n");
  CHECK(contains(msg, "run.yaml"));
  CHECK(contains(msg, "duration / output_step asks for 200000001 rows"));
  CHECK(contains(msg, "at most 100000000 (10^8)"));
  CHECK(contains(msg, "a larger output_step"));
  CHECK(contains(msg, "several shorter runs, each starting from the final state of the one before"));
  msg = motion_error("duration: 1e300\noutput_step: 1e-300\nwheel_rates: [[0, 1, 1]]\n");
  CHECK_FALSE(contains(msg, "inf")); // no overflowed count printed
  CHECK(contains(msg, "at most 100000000 (10^8)"));
  // Exactly 10^8 rows are allowed; one more is not.
  CHECK_NOTHROW(parse_scenario("duration: 99999.999\noutput_step: 1e-3\ntorque: [[0, 1, 1]]\n", "run.yaml"));
  CHECK(contains(scenario_error("duration: 100000\noutput_step: 1e-3\ntorque: [[0, 1, 1]]\n"),
                 "asks for 100000001 rows"));
}

TEST_CASE("output times: a duration far below the step still has its t = 0 row") {
  for (const auto &c : {std::pair<double, double>{1e-10, 1.0}, {1e-12, 0.01}, {5e-10, 1.0}}) {
    const OutputTimes g(c.first, c.second);
    INFO(c.first << " " << c.second);
    REQUIRE(g.count() == 2);
    CHECK(g.time(0) == 0.0);
    CHECK(g.time(1) == c.first);
  }
}

TEST_CASE("output times: strictly increasing and ending at the duration for a step near 1/m") {
  // step is within the 1e-9 tolerance of 1/100, so t_k was k / 100, which overtook the duration
  // just before the last row: ..., 99999.99, 100000, 99999.99996.
  const double step = 0.01 * (1 - 0.9e-9);
  const double duration = (1e7 + 0.005) * step;
  const OutputTimes g(duration, step);
  REQUIRE(g.count() > 3);
  CHECK(g.time(0) == 0.0);
  CHECK(g.time(g.count() - 1) == duration);
  for (std::size_t k = g.count() - 4; k + 1 < g.count(); ++k)
    CHECK(g.time(k) < g.time(k + 1));
  CHECK(g.time(g.count() - 2) <= duration);
}
