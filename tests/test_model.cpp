// ModelTpl: immutable, validating on construction with the parameter file's sentence, a status
// (no exception) for firmware through create(), and its cached constants consistent with the
// parameters they come from.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include <ricimaf/ricimaf.hpp>

using namespace ricimaf;

// The cache cannot be written from outside: params() and every constant are read-only.
static_assert(!std::is_assignable<decltype((std::declval<const Model &>().params().geometry.wheel_radius)),
                                  double>::value,
              "ModelTpl::params() must be read-only");
static_assert(std::is_same<decltype(std::declval<Model>().r()), double>::value, "r() returns a value");

TEST_CASE("a model validates its parameters with the loader's sentence", "[model]") {
  Params p;
  p.geometry.caster_trail = 0.0; // d > 0: 1/d would be inf
  try {
    const Model m(p);
    FAIL("no exception for caster_trail = 0");
  } catch (const InvalidParameter &e) {
    // io::parse_params says "geometry.caster_trail = 0 is out of range; allowed: a finite number > 0"
    CHECK(std::string(e.what()) == "geometry.caster_trail = 0 is out of range; allowed: a finite number > 0");
  }
  Params nan_mass;
  nan_mass.inertia.chassis_mass = std::nan("");
  CHECK_THROWS_AS(Model(nan_mass), InvalidParameter);
  CHECK_THROWS_AS(Model(nan_mass), std::invalid_argument); // what bindings map to ValueError
  DriveParams bad_stepper;
  bad_stepper.stepper->supply_voltage = -12.0;
  CHECK_THROWS_WITH(DriveModel(bad_stepper),
                    "stepper.supply_voltage = -12 is out of range; allowed: a finite number > 0");
  CHECK_THROWS_AS(DriveModel(bad_stepper), InvalidParameter);
  bad_stepper.robot.geometry.caster_trail = 0.0; // the robot's keys are checked first
  CHECK_THROWS_WITH(DriveModel(bad_stepper), Catch::Contains("geometry.caster_trail"));
  bad_stepper.robot.geometry.caster_trail = 0.02;
  bad_stepper.stepper.reset(); // a section that is not there is not checked
  CHECK_NOTHROW(DriveModel(bad_stepper));
  CHECK_FALSE(DriveModel(bad_stepper).stepper().has_value());
  CHECK(DriveModel().stepper().has_value()); // the RICIMAF robot has its motors
}

TEST_CASE("create() reports a status and leaves the model unchanged on failure", "[model]") {
  Model m; // RICIMAF values
  Params p;
  p.geometry.wheel_radius = -0.04;
  const ParamCheck bad = Model::create(p, m);
  CHECK_FALSE(bad.ok);
  CHECK(std::strcmp(bad.key, "geometry.wheel_radius") == 0);
  CHECK(bad.value == -0.04);
  CHECK(m.r() == 0.04); // unchanged
  p.geometry.wheel_radius = 0.05;
  CHECK(Model::create(p, m).ok);
  CHECK(m.r() == 0.05);
  CHECK(m.params().geometry.wheel_radius == 0.05);
}

TEST_CASE("the cached constants follow the parameters (docs/model.md sections 3 and 6)", "[model]") {
  Params p;
  p.geometry.wheel_radius = 0.05;
  p.geometry.track_width = 0.25;
  p.geometry.caster_trail = 0.03;
  p.motor.gear_ratio = 4.0;
  p.friction.axle_viscous = 1e-3;
  const Model m(p);
  CHECK(m.r() == 0.05);
  CHECK(m.half_r() == 0.025);
  CHECK(m.r_over_l() == Approx(0.2).epsilon(1e-15));
  CHECK(m.inv_d() == Approx(1.0 / 0.03).epsilon(1e-15));
  CHECK(m.j_wheel() == Approx(p.inertia.wheel_spin_inertia + 16.0 * p.motor.rotor_inertia).epsilon(1e-15));
  CHECK(m.c_w() == 1e-3);
  CHECK(m.mass() == Approx(p.inertia.chassis_mass + 2 * p.inertia.wheel_mass + p.inertia.fork_mass +
                           p.inertia.caster_wheel_mass)
                        .epsilon(1e-15));
  // the float model of the same parameters
  const Modelf mf = m.cast<float>();
  CHECK(mf.r() == 0.05f);
  CHECK(mf.params().motor.gear_ratio == 4.0f);
}

TEST_CASE("a drive model holds the validated stepper section beside the robot (docs/model.md section 13)",
          "[model]") {
  DriveModel m; // RICIMAF values, motors included
  DriveParams p;
  p.stepper->rotor_teeth = 0; // N_r >= 1
  const ParamCheck bad = DriveModel::create(p, m);
  CHECK_FALSE(bad.ok);
  CHECK(std::strcmp(bad.key, "stepper.rotor_teeth") == 0);
  REQUIRE(m.stepper().has_value());
  CHECK(m.stepper()->rotor_teeth == 50); // unchanged
  p.stepper->rotor_teeth = 200;
  p.robot.geometry.wheel_radius = 0.05;
  REQUIRE(DriveModel::create(p, m).ok);
  CHECK(m.stepper()->rotor_teeth == 200);
  CHECK(m.r() == 0.05);
  p.stepper.reset();
  REQUIRE(DriveModel::create(p, m).ok);
  CHECK_FALSE(m.stepper().has_value());
  CHECK_FALSE(m.drive_params().stepper.has_value());
  // the float model keeps the robot and whether there are motors
  p.stepper = Stepper{};
  const DriveModelf mf = DriveModel(p).cast<float>();
  CHECK(mf.r() == 0.05f);
  REQUIRE(mf.stepper().has_value());
  CHECK(mf.stepper()->supply_voltage == 12.0f);
  // a DriveModel is the robot's Model to every physics function
  const Model &robot = mf.cast<double>();
  CHECK(robot.params().geometry.wheel_radius == Approx(0.05).epsilon(1e-7)); // a float's rounding
}

TEST_CASE("a float validation keeps the offending value in float (no double arithmetic on an FPv4-SP), read "
          "as a double",
          "[model]") {
  Paramsf p;
  p.geometry.caster_trail = -0.02f;
  const ParamCheck c = validate(p);
  CHECK_FALSE(c.ok);
  CHECK(std::strcmp(c.key, "geometry.caster_trail") == 0);
  CHECK(double(c.value) == double(-0.02f)); // exactly the float's value, not -0.02
  CHECK(std::string(describe(c).text) ==
        "geometry.caster_trail = -0.019999999552965164 is out of range; allowed: a finite number > 0");
  // an integer key keeps an int; a non-finite float is refused as before
  Stepperf s;
  s.rotor_teeth = -3;
  CHECK(double(validate(s).value) == -3.0);
  s.rotor_teeth = 50;
  s.damping = std::numeric_limits<float>::quiet_NaN();
  CHECK(std::strcmp(validate(s).key, "stepper.damping") == 0);
  CHECK(std::isnan(double(validate(s).value)));
}
