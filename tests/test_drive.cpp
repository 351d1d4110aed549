// The stepper drive (MODEL.md section 13): the `drive` cases of tests/reference/ through the
// library command with both integrators, and the physics the issue asks for: the energy balance
// with the motor work and the damping, the ringing of the load angle, a gentle command followed
// with the torques `inverse` computes, a hard command losing steps in multiples of 4.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference_support.hpp"
#include "table_sink.hpp"
#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

using namespace ricimaf;
using ricimaf_test::Table;
using ricimaf_test::TableSink;

namespace {

struct DriveRun {
  run::RunResult result;
  Table table;
};

DriveRun run_drive(const Model &model, const run::Motion &motion, commands::IntegratorKind integrator,
                   double rtol, double atol) {
  commands::DriveOptions opt;
  opt.tolerances.rtol = rtol;
  opt.tolerances.atol = atol;
  opt.integrator = integrator;
  TableSink sink;
  DriveRun r;
  r.result = commands::drive(model, motion, opt, sink);
  r.table = sink.table;
  return r;
}

const char *name_of(commands::IntegratorKind k) {
  return k == commands::IntegratorKind::Rk ? "rk" : "ida";
}

} // namespace

TEST_CASE("drive reproduces the stepper reference cases with both integrators", "[drive][reference]") {
  // The reference README's rule at rtol 1e-10 / atol 1e-12 (what it asks for: "Run the drive
  // cases at rtol 1e-10 or tighter"). N_r N for the load-angle rule from the parameter file.
  for (const char *name : {"stepper_gentle", "stepper_stall"}) {
    const std::string base = ricimaf_test::reference_path(name);
    const Model model(io::load_params_file(base + ".params.yaml"));
    const run::Motion motion = io::load_motion_file(base + ".motion.yaml");
    const Table expected = ricimaf_test::read_csv(base + ".csv");
    const double npw = model.params().stepper.rotor_teeth * model.params().motor.gear_ratio;
    for (const auto integrator : {commands::IntegratorKind::Rk, commands::IntegratorKind::Ida}) {
      const DriveRun r = run_drive(model, motion, integrator, 1e-10, 1e-12);
      REQUIRE(r.result.ok());
      const ricimaf_test::Comparison c = ricimaf_test::compare_to_reference(expected, r.table, npw);
      INFO(name << " " << name_of(integrator) << ": " << c.summary());
      CHECK(c.ok);
      CHECK(r.table.columns == expected.columns); // the INTERFACE.md column order
    }
  }
}

TEST_CASE("stepper_stall: the right motor loses steps in multiples of 4 and the report says so", "[drive]") {
  // Reference README: the right motor's load angle passes pi at t = 0.04654 s and it has lost 88
  // steps by 0.5 s; the left keeps synchronism, largest |delta| 1.172 rad at 0.04 s.
  const std::string base = ricimaf_test::reference_path("stepper_stall");
  const Model model(io::load_params_file(base + ".params.yaml"));
  const run::Motion motion = io::load_motion_file(base + ".motion.yaml");
  for (const auto integrator : {commands::IntegratorKind::Rk, commands::IntegratorKind::Ida}) {
    INFO(name_of(integrator));
    const DriveRun r = run_drive(model, motion, integrator, 1e-10, 1e-12);
    REQUIRE(r.result.ok());
    REQUIRE(r.result.stepper);
    const run::MotorReport &right = r.result.stepper->motors[0], &left = r.result.stepper->motors[1];
    CHECK(right.slipped);
    // the slip is timed on a cubic through the rows at 0.04 and 0.05 s; the reference locates it
    // by events: a cubic over 10 ms of a load angle that moves ~1 rad/ms is good to a few 1e-5 s
    CHECK(std::abs(right.first_slip - 0.04654) < 1e-4);
    CHECK(right.lost_steps == 88);
    CHECK_FALSE(left.slipped);
    CHECK(left.lost_steps == 0);
    CHECK(std::abs(left.max_abs_load_angle - 1.172) < 1e-3);
    CHECK(std::abs(left.max_abs_load_angle_time - 0.04) < 1e-12);
    const int jr = r.table.column("lost_steps_r"), jl = r.table.column("lost_steps_l");
    for (const auto &row : r.table.rows) {
      CHECK(std::fmod(row[std::size_t(jr)], 4.0) == 0.0);
      CHECK(row[std::size_t(jl)] == 0.0);
    }
    const std::string text = run::result_text(r.result);
    CHECK(text.find("right motor first pole slip at t = 0.0465") != std::string::npos);
    CHECK(text.find("88 steps lost") != std::string::npos);
    CHECK(text.find("left motor no pole slip, 0 steps lost") != std::string::npos);
  }
}
