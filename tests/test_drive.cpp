// The stepper drive (docs/model.md section 13): the `drive` cases of tests/reference/ through the
// library command with both integrators, and the physics the issue asks for: the energy balance
// with the motor work and the damping, the ringing of the load angle, a gentle command followed
// with the torques `inverse` computes, a hard command losing steps in multiples of 4.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "reference_support.hpp"
#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/run/memory_sink.hpp"

using namespace ricimaf;
using ricimaf_test::Table;

namespace {

// The rows a MemorySink kept, as the test support's row-major Table (for compare_to_reference).
Table table_of(const run::ColumnTable &t) {
  Table out;
  out.columns = t.names();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    out.rows.emplace_back(t.width());
    for (std::size_t j = 0; j < t.width(); ++j)
      out.rows.back()[j] = t.at(r, j);
  }
  return out;
}

struct DriveRun {
  run::RunResult result;
  Table table;
};

DriveRun run_drive(const DriveModel &model, const run::Motion &motion, commands::IntegratorKind integrator,
                   double rtol, double atol) {
  commands::DriveOptions opt;
  opt.tolerances.rtol = rtol;
  opt.tolerances.atol = atol;
  opt.integrator = integrator;
  run::MemorySink sink;
  DriveRun r;
  r.result = commands::drive(model, motion, opt, sink);
  r.table = table_of(sink.table());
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
    const DriveModel model(io::load_params_file(base + ".params.yaml"));
    const run::Motion motion = io::load_motion_file(base + ".motion.yaml");
    const Table expected = ricimaf_test::read_csv(base + ".csv");
    const double npw = model.stepper()->rotor_teeth * model.params().motor.gear_ratio;
    for (const auto integrator : {commands::IntegratorKind::Rk, commands::IntegratorKind::Ida}) {
      const DriveRun r = run_drive(model, motion, integrator, 1e-10, 1e-12);
      REQUIRE(r.result.ok());
      const ricimaf_test::Comparison c = ricimaf_test::compare_to_reference(expected, r.table, npw);
      INFO(name << " " << name_of(integrator) << ": " << c.summary());
      CHECK(c.ok);
      CHECK(r.table.columns == expected.columns); // the docs/files.md column order
    }
  }
}

TEST_CASE("stepper_stall: the right motor loses steps in multiples of 4 and the report says so", "[drive]") {
  // Reference README: the right motor's load angle passes pi at t = 0.04654 s and it has lost 88
  // steps by 0.5 s; the left keeps synchronism, largest |delta| 1.172 rad at 0.04 s.
  const std::string base = ricimaf_test::reference_path("stepper_stall");
  const DriveModel model(io::load_params_file(base + ".params.yaml"));
  const run::Motion motion = io::load_motion_file(base + ".motion.yaml");
  for (const auto integrator : {commands::IntegratorKind::Rk, commands::IntegratorKind::Ida}) {
    INFO(name_of(integrator));
    const DriveRun r = run_drive(model, motion, integrator, 1e-10, 1e-12);
    REQUIRE(r.result.ok());
    REQUIRE(r.result.stepper);
    const run::MotorReport &right = r.result.stepper->motors[0], &left = r.result.stepper->motors[1];
    CHECK(right.pole_slip);
    // the slip is timed on a cubic through the rows at 0.04 and 0.05 s; the reference locates it
    // by events: a cubic over 10 ms of a load angle that moves ~1 rad/ms is good to a few 1e-5 s
    CHECK(std::abs(right.first_pole_slip - 0.04654) < 1e-4);
    CHECK(right.lost_steps == 88);
    CHECK_FALSE(left.pole_slip);
    CHECK(left.lost_steps == 0);
    // The reference README's "largest |delta| 1.172 rad at 0.04 s" is its largest row (rows every
    // 0.01 s); the swing peaks between the 0.03 and 0.04 s rows, which the report now sees on the
    // integrator's steps (1.2043 rad at 0.03596 s; the largest row was the report before issue 22).
    CHECK(left.max_abs_load_angle > 1.172 + 1e-3);
    CHECK(left.max_abs_load_angle < 1.25);
    CHECK(left.max_abs_load_angle_time > 0.03);
    CHECK(left.max_abs_load_angle_time < 0.04);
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

TEST_CASE("inverse with steppers: the torque limits and the steps that would throw a rotor out", "[drive]") {
  // The equal-area criterion from rest allows a sudden load of sin(delta) where
  // 1 + cos(delta) = sin(delta) (pi - delta): solved here by bisection (about 0.7246 of T_0).
  double lo = 0.1, hi = 1.5;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (1 + std::cos(mid) - std::sin(mid) * (3.14159265358979323846 - mid) > 0 ? lo : hi) = mid;
  }
  const double critical = std::sin(lo);
  CHECK(std::abs(critical - 0.7246) < 1e-3);
  CHECK(run::TorqueNeedMonitor::holds_step(0.0, std::asin(critical - 1e-6)));
  CHECK_FALSE(run::TorqueNeedMonitor::holds_step(0.0, std::asin(critical + 1e-6)));
  CHECK(run::TorqueNeedMonitor::holds_step(1.0, 0.2)); // unloading swings back, far from -pi
  CHECK(run::TorqueNeedMonitor::holds_step(-0.3, -0.5));

  // stepper_stall's command as a motion: the drive reference says the right motor slips at once
  // and the left keeps synchronism; inverse's report must say the same of the torques it needs.
  const std::string base = ricimaf_test::reference_path("stepper_stall");
  const DriveModel model(io::load_params_file(base + ".params.yaml"));
  const run::Motion motion = io::load_motion_file(base + ".motion.yaml");
  run::MemorySink sink;
  const run::RunResult r = commands::inverse(model, motion, commands::InverseOptions{}, sink);
  REQUIRE(r.ok());
  REQUIRE(r.torque_need);
  const auto &right = r.torque_need->motors[0], &left = r.torque_need->motors[1];
  CHECK(right.rows_sudden + right.rows_over > 0);
  CHECK(right.first_sudden == 0.0);
  CHECK(left.rows_sudden + left.rows_over == 0);
  // its steady margin stays positive (0.126): only the reserve flags the ramp's rows, the
  // holding left motor (0.424) is never flagged
  CHECK(right.rows_low > 0);
  CHECK(left.rows_low == 0);
  CHECK(std::abs(right.min_margin - 0.126) < 1e-3);
  // torque_limit = N T_0(N thetadot): the standstill amplitude T_hold I_run / I_rated below the onset
  CHECK(sink.table().width() == 31);
  CHECK(std::abs(sink.table().column("torque_limit_r")[0] - 0.40 * 1.2 / 1.7) < 1e-15);
}

TEST_CASE("drive: the energy balance with the motor work, the detent and the damping", "[drive][power]") {
  // d/dt (T + E_detent) = P_em - P_damp per motor, with (docs/model.md section 13, tau = N T_m):
  //   P_em = N T_0 sin(delta) thetadot, P_damp = N^2 b_m thetadot^2 (+ c_w thetadot^2 at the axle),
  //   E_detent = -(T_d / (4 N_r)) cos(4 N_r N theta) (the potential of -T_d sin(4 N_r theta_m)).
  // Integrated with Simpson's rule over rows 0.1 ms apart: the fastest term of P is the detent's,
  // at 4 N_r N thetadot <= 1500 rad/s, so h omega = 0.15 and Simpson's error (h omega)^4 / 180 =
  // 3e-6 of a ripple that itself integrates to ~0 over a period (measured: 1.7e-9 J at h = 0.5
  // ms, shrinking as h^4). The integration at rtol 1e-10 leaves ~1e-10 relative in T. Both
  // bounded by 1e-8 of max T.
  DriveParams dp = io::load_params_file(ricimaf_test::reference_path("stepper_gentle.params.yaml"));
  dp.robot.friction.axle_viscous = 1e-4;
  const DriveModel model(dp);
  const Params &p = dp.robot;
  const Stepper &st = *dp.stepper;
  run::Motion motion;
  motion.duration = 1.0;
  motion.output_step = 1e-4;
  motion.q0[coord::SIGMA] = 0.2;
  motion.wheel_rates = {{0.0, 0.0, 0.0}, {0.3, 7.5, 6.0}, {0.6, 7.5, 7.5}};
  for (const auto integrator : {commands::IntegratorKind::Rk, commands::IntegratorKind::Ida}) {
    INFO(name_of(integrator));
    const DriveRun r = run_drive(model, motion, integrator, 1e-10, 1e-12);
    REQUIRE(r.result.ok());
    const Table &t = r.table;
    const StepperMotor motor(st, p.motor.gear_ratio);
    const double N = p.motor.gear_ratio, Nr = st.rotor_teeth, Td = st.detent_torque;
    const double bm = st.damping, cw = p.friction.axle_viscous;
    auto energy = [&](std::size_t i) {
      double e = t.rows[i][std::size_t(t.column("kinetic_energy"))];
      for (const char *th : {"theta_r", "theta_l"})
        e -= Td / (4 * Nr) * std::cos(4 * Nr * N * t.rows[i][std::size_t(t.column(th))]);
      return e;
    };
    auto power = [&](std::size_t i) {
      double pw = 0;
      const char *side[2][3] = {{"dtheta_r", "load_angle_r", "theta_r"},
                                {"dtheta_l", "load_angle_l", "theta_l"}};
      for (auto &sd : side) {
        const double w = t.rows[i][std::size_t(t.column(sd[0]))], d = t.rows[i][std::size_t(t.column(sd[1]))];
        pw += N * motor.amplitude(N * w) * std::sin(d) * w - (N * N * bm + cw) * w * w;
      }
      return pw;
    };
    double work = 0, worst = 0, tmax = 0;
    const double e0 = energy(0);
    for (std::size_t i = 2; i < t.rows.size(); i += 2) {
      const double h = t.rows[i][0] - t.rows[i - 2][0];
      work += h / 6 * (power(i - 2) + 4 * power(i - 1) + power(i));
      worst = std::max(worst, std::abs(energy(i) - e0 - work));
      tmax = std::max(tmax, t.rows[i][std::size_t(t.column("kinetic_energy"))]);
    }
    INFO("worst |E - E0 - W| = " << worst << " J, max T = " << tmax << " J");
    CHECK(worst <= 1e-8 * tmax);
    // the summary's row-by-row dT/dt = tau . thetadot - qdot^T D qdot: exact for the rk rows (their
    // qddot comes from the dynamics), to the accuracy of IDA's derivative estimate for the IDA rows
    // (the BDF interpolant's: measured 1e-7 of the power at rtol 1e-10 on the reference cases)
    const double rel = integrator == commands::IntegratorKind::Rk ? 1e-9 : 1e-6;
    CHECK(r.result.summary.max_power_error <= rel * r.result.summary.max_power);
  }
}

TEST_CASE("drive: the load angle rings at sqrt(N_r N^2 T_0 cos(delta) / J_eff), damped by b_m", "[drive]") {
  // A straight run at a constant command (the command steps from rest to 5 rad/s: the rotors
  // start at the command's rate, so only the damping torque's load angle is missing and the
  // angle rings about delta_0 = asin(N^2 b_m thetadot / (N T_0))). For a straight symmetric run
  // the kinetic energy is (1/2) (m r^2 + 2 J + J_c r^2 / r_c^2) thetadot^2 (J = J_w + N^2 J_m, the
  // caster wheel rolling at u / r_c), so J_eff = m r^2 / 2 + J + J_c r^2 / (2 r_c^2) per wheel.
  // The linearised oscillator J_eff x'' + c x' + k x = 0 with k = N_r N^2 T_0 cos(delta_0),
  // c = N^2 b_m: damped frequency sqrt(k / J_eff - (c / (2 J_eff))^2). The detent torque is set
  // to 0 here: it forces the load angle at 4 N_r N thetadot (1000 rad/s at 5 rad/s of the
  // shaft), a ripple whose zero crossings would be counted instead of the free oscillation's
  // (with it, N = 3 gave 887 rad/s for 298). Measured from the zero crossings of delta - delta_0
  // over 1 s: within 0.5 % (crossings located to ~1e-5 s on 0.2 ms rows, over 16-47 periods).
  DriveParams dp = io::load_params_file(ricimaf_test::reference_path("stepper_gentle.params.yaml"));
  dp.stepper->detent_torque = 0.0;
  const Params &p = dp.robot;
  const Stepper &st = *dp.stepper;
  for (const double N : {1.0, 3.0}) {
    dp.robot.motor.gear_ratio = N;
    const DriveModel model(dp);
    const StepperMotor motor(st, N);
    run::Motion motion;
    motion.duration = 1.0;
    motion.output_step = 2e-4;
    const double rate = 5.0 / N;
    motion.wheel_rates = {{0.0, rate, rate}};
    const DriveRun r = run_drive(model, motion, commands::IntegratorKind::Rk, 1e-10, 1e-12);
    REQUIRE(r.result.ok());
    const auto &in = p.inertia;
    const double m = p.total_mass(), rr = p.geometry.wheel_radius, rc = p.geometry.caster_wheel_radius;
    const double J = in.wheel_spin_inertia + N * N * p.motor.rotor_inertia;
    const double Jeff = m * rr * rr / 2 + J + in.caster_wheel_spin_inertia * rr * rr / (2 * rc * rc);
    const double T0 = motor.amplitude(N * rate), Nr = st.rotor_teeth, bm = st.damping;
    const double d0 = std::asin(N * bm * N * rate / (N * T0));
    const double k = Nr * N * N * T0 * std::cos(d0), c = N * N * bm;
    const double expected = std::sqrt(k / Jeff - (c / (2 * Jeff)) * (c / (2 * Jeff)));
    const int jd = r.table.column("load_angle_r");
    std::vector<double> crossings;
    for (std::size_t i = 1; i < r.table.rows.size(); ++i) {
      const double a = r.table.rows[i - 1][std::size_t(jd)] - d0, b = r.table.rows[i][std::size_t(jd)] - d0;
      if ((a < 0) != (b < 0)) {
        const double ta = r.table.rows[i - 1][0], tb = r.table.rows[i][0];
        crossings.push_back(ta + (tb - ta) * a / (a - b));
      }
    }
    REQUIRE(crossings.size() > 10);
    const double period = 2 * (crossings.back() - crossings.front()) / double(crossings.size() - 1);
    const double measured = 2 * 3.14159265358979323846 / period;
    INFO("N = " << N << ": measured " << measured << " rad/s, expected " << expected << " rad/s");
    CHECK(std::abs(measured / expected - 1) < 5e-3);
  }
}

TEST_CASE("drive: a gentle command is followed and needs the torques inverse computes", "[drive]") {
  // stepper_gentle's command: |delta| < pi/2 and no step lost on every row; in the last cruise
  // and the final rest, where the ringing has decayed (time constant 2 J_eff / (N^2 b_m) ~ 0.55 s),
  // the wheel torques the motors give approach those inverse says the motion needs.
  const std::string base = ricimaf_test::reference_path("stepper_gentle");
  const DriveModel model(io::load_params_file(base + ".params.yaml"));
  const run::Motion motion = io::load_motion_file(base + ".motion.yaml");
  const DriveRun d = run_drive(model, motion, commands::IntegratorKind::Rk, 1e-10, 1e-12);
  REQUIRE(d.result.ok());
  run::MemorySink inv;
  REQUIRE(commands::inverse(model, motion, commands::InverseOptions{{1e-10, 1e-12, 0}}, inv).ok());
  const Table &t = d.table;
  for (const auto &row : t.rows) {
    CHECK(std::abs(row[std::size_t(t.column("load_angle_r"))]) < 3.14159265358979323846 / 2);
    CHECK(std::abs(row[std::size_t(t.column("load_angle_l"))]) < 3.14159265358979323846 / 2);
    CHECK(row[std::size_t(t.column("lost_steps_r"))] == 0.0);
    CHECK(row[std::size_t(t.column("lost_steps_l"))] == 0.0);
  }
  // The wheel torque of a motor is N (T_0 sin delta - b_m omega_m) - N T_d sin(4 N_r N theta): the
  // detent part is a ripple at 4 N_r N thetadot (~1800 rad/s in the turn) of amplitude N T_d =
  // 0.015 N m that the robot's inertia takes (its mean over a step is 0; inverse knows nothing of
  // it): what the motion needs is the rest. At the end of the turn's hold (2.89 s, 1 s after its
  // ramp) the ringing has decayed by e^(-1/0.55); its torque, J_eff omega_n^2 x for the
  // remaining x ~ 1e-4 rad of wheel angle, is below 1e-3 N m, and the ripple the detent leaves in
  // delta (~2e-4 rad) contributes T_0 2e-4 ~ 6e-5 N m.
  const double N = model.params().motor.gear_ratio, Nr = model.stepper()->rotor_teeth;
  const double Td = model.stepper()->detent_torque;
  const std::size_t i = std::size_t(std::lround(2.89 / motion.output_step));
  const char *cols[2][2] = {{"tau_r", "theta_r"}, {"tau_l", "theta_l"}};
  for (auto &c : cols) {
    const double theta = t.rows[i][std::size_t(t.column(c[1]))];
    const double a = t.rows[i][std::size_t(t.column(c[0]))] + N * Td * std::sin(4 * Nr * N * theta);
    const double e = inv.table().column(c[0])[i];
    INFO(c[0] << " at 2.89 s: drive without the detent ripple " << a << ", inverse " << e);
    CHECK(std::abs(a - e) < 1e-3);
  }
  // At rest (inverse: tau = 0) the detent is no ripple: it holds each rotor off the commanded
  // angle (the README's final load angles) and the rotor rings about that equilibrium, ~1e-3 N m
  // 1.8 s after the stop. Over the last second (at least 16 periods of the ringing) its mean is
  // below amplitude / (2 pi f T) ~ 3e-3 / 100 = 3e-5 N m: the mean wheel torque is 0 to 1e-4.
  for (auto &c : cols) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = std::size_t(std::lround(5.0 / motion.output_step)); k < t.rows.size(); ++k, ++n)
      sum += t.rows[k][std::size_t(t.column(c[0]))];
    INFO(c[0] << ": mean over the last second at rest " << sum / n << " N m");
    CHECK(std::abs(sum / n) < 1e-4);
  }
}

TEST_CASE("the motors' report comes from the integrator's steps: coarse rows give the same figures",
          "[drive]") {
  // Issue 22 item 4: stepper_lost_steps with output_step 0.1 reported the right motor's first
  // pole slip at 0.05462 s against 0.05595 s at 0.001 (1.3 ms early: a cubic through rows 0.1 s
  // apart), "min torque margin 1 at 0 s" for a motor that lost 228 steps (its rows missed the
  // swing; 0.009 at 0.005, 2.5e-5 at 0.001), and the left motor's largest |delta| 0.347 rad
  // against 0.988. Now the report follows the integrator's steps, whatever the rows.
  const DriveModel model(
      io::load_params_file(ricimaf_test::reference_path("stepper_stall") + ".params.yaml"));
  run::Motion motion =
      io::load_motion_file(std::string(RICIMAF_SOURCE_DIR) + "/examples/motions/stepper_lost_steps.yaml");
  for (const auto integrator : {commands::IntegratorKind::Rk, commands::IntegratorKind::Ida}) {
    INFO(name_of(integrator));
    std::vector<run::StepperReport> reports;
    for (const double step : {0.1, 0.005, 0.001}) {
      motion.output_step = step;
      const DriveRun r = run_drive(model, motion, integrator, 1e-8, 1e-10);
      REQUIRE(r.result.ok());
      REQUIRE(r.result.stepper);
      reports.push_back(*r.result.stepper);
    }
    const run::MotorReport &right = reports[0].motors[0], &left = reports[0].motors[1];
    // the slipping motor: |delta| passed pi/2 before pi, so no margin was left before the slip
    CHECK(right.pole_slip);
    CHECK(right.lost_steps == 228);
    CHECK(right.min_torque_margin == 0.0);
    CHECK(right.min_torque_margin_time < right.first_pole_slip);
    CHECK_FALSE(left.pole_slip);
    for (std::size_t k = 1; k < reports.size(); ++k) {
      const run::MotorReport &r = reports[k].motors[0], &l = reports[k].motors[1];
      INFO("rows every " << (k == 1 ? 0.005 : 0.001) << " s against 0.1 s");
      // Both runs integrate the same ODE at rtol 1e-8 on different step sequences (rk and IDA
      // stop at every row), so their states differ by ~1e-8 relative: ~1e-6 electrical rad of
      // delta near the slip, where delta moves at ~200 rad/s: ~1e-8 s. The cubic between steps of
      // ~1e-4 s there errs by h^4 |delta''''| / 384 < 1e-7 rad. 1e-6 s is 100 times that, and the
      // row-based slip time was 1.3e-3 s off.
      CHECK(std::abs(r.first_pole_slip - right.first_pole_slip) < 1e-6);
      CHECK(std::abs(r.min_torque_margin_time - right.min_torque_margin_time) < 1e-6);
      CHECK(r.min_torque_margin == 0.0);
      // the left motor's extremes: its largest |delta| (0.988 rad) is a maximum of the ringing, where
      // delta' = 0 and a time error dt changes it by |delta''| dt^2 / 2; the value to 1e-6 rad, the
      // time to the resolution the flat top allows (sqrt(2e-6 / |delta''| ~ 4e4 rad/s^2) ~ 1e-5 s)
      CHECK(std::abs(l.max_abs_load_angle - left.max_abs_load_angle) < 1e-6);
      CHECK(std::abs(l.max_abs_load_angle_time - left.max_abs_load_angle_time) < 2e-5);
      CHECK(std::abs(l.min_torque_margin - left.min_torque_margin) < 1e-6);
      CHECK(r.max_abs_load_angle == Approx(right.max_abs_load_angle).epsilon(1e-6));
    }
    // Against rows 1e-5 s apart, independent of the steps (the rows' own load angles): the largest
    // |delta_l| of the rows is below the report's by at most |delta''| (dt / 2)^2 / 2 with
    // |delta''| < 4e4 rad/s^2 (the 16 Hz ringing of ~1 rad: (2 pi 16)^2 = 1e4), < 5e-7 rad; the
    // first row past pi on the right is within 1e-5 s after the reported slip.
    motion.output_step = 1e-5;
    const DriveRun fine = run_drive(model, motion, integrator, 1e-8, 1e-10);
    REQUIRE(fine.result.ok());
    const int jr = fine.table.column("load_angle_r"), jl = fine.table.column("load_angle_l"),
              jt = fine.table.column("t");
    double rows_max_l = 0.0, first_row_past_pi = -1.0;
    for (const auto &row : fine.table.rows) {
      rows_max_l = std::max(rows_max_l, std::abs(row[std::size_t(jl)]));
      if (first_row_past_pi < 0.0 && std::abs(row[std::size_t(jr)]) > 3.14159265358979323846)
        first_row_past_pi = row[std::size_t(jt)];
    }
    // the fine run's rows are its step ends, so its report is at least their largest; the coarse
    // run's report differs from the fine run's by their integration errors, as above
    REQUIRE(fine.result.stepper);
    const run::MotorReport &fr = fine.result.stepper->motors[0], &fl = fine.result.stepper->motors[1];
    CHECK(fl.max_abs_load_angle >= rows_max_l);
    CHECK(fl.max_abs_load_angle - rows_max_l < 5e-7);
    CHECK(std::abs(fl.max_abs_load_angle - left.max_abs_load_angle) < 1e-6);
    CHECK(first_row_past_pi >= fr.first_pole_slip);
    CHECK(first_row_past_pi - fr.first_pole_slip <= 1e-5 + 1e-9);
    CHECK(std::abs(fr.first_pole_slip - right.first_pole_slip) < 1e-6);
  }
}
