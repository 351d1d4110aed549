// The phase currents as states (docs/model.md section 15): the public electrical drive case with both
// integrators, the component's Jacobians by finite differences, the energy balance, the `current`
// driver against the ideal drive at a high bandwidth and supply, the `voltage` driver's steady
// current against the phasor formula, the microstep staircase and the clamp's corners.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "reference_support.hpp"
#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/track.hpp"
#include "ricimaf/electrical_drive.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/io/tracking_yaml.hpp"
#include "ricimaf/run/memory_sink.hpp"

using namespace ricimaf;
using ricimaf_test::Table;

namespace {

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

constexpr commands::IntegratorKind kBoth[2] = {commands::IntegratorKind::Rk, commands::IntegratorKind::Ida};

// A motion: from rest, ramp both wheels to `rate` in `ramp` s, then hold, `duration` s in all.
run::Motion ramp_motion(double rate_r, double rate_l, double ramp, double duration, double output_step) {
  run::Motion m;
  m.duration = duration;
  m.output_step = output_step;
  m.wheel_rates = {{0.0, 0.0, 0.0}, {ramp, rate_r, rate_l}, {duration, rate_r, rate_l}};
  return m;
}

double column_max_abs_diff(const Table &a, const Table &b, const std::string &name) {
  const int ja = a.find(name), jb = b.find(name);
  REQUIRE(ja >= 0);
  REQUIRE(jb >= 0);
  REQUIRE(a.rows.size() == b.rows.size());
  double d = 0.0;
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    d = std::max(d, std::fabs(a.rows[i][std::size_t(ja)] - b.rows[i][std::size_t(jb)]));
  return d;
}

} // namespace

TEST_CASE("electrical drive: edrive_current_gentle with both integrators (reference rule)",
          "[electrical][reference]") {
  const std::string base = ricimaf_test::reference_path("edrive_current_gentle");
  const DriveModel model(io::load_params_file(base + ".params.yaml"));
  REQUIRE(model.stepper()->driver == StepperDriver::Current);
  const run::Motion motion = io::load_motion_file(base + ".motion.yaml");
  const Table expected = ricimaf_test::read_csv(base + ".csv");
  const double npw = model.stepper()->rotor_teeth * model.params().motor.gear_ratio;
  for (const auto integrator : kBoth) {
    const DriveRun r = run_drive(model, motion, integrator, 1e-10, 1e-12);
    REQUIRE(r.result.ok());
    const ricimaf_test::Comparison c = ricimaf_test::compare_to_reference(expected, r.table, npw);
    INFO("edrive_current_gentle " << name_of(integrator) << ": " << c.summary());
    std::printf("[electrical] edrive_current_gentle %s: %s\n", name_of(integrator), c.summary().c_str());
    CHECK(c.ok);
    CHECK(r.table.columns == expected.columns); // the docs/files.md column order
    REQUIRE(r.result.electrical.has_value());
  }
}

TEST_CASE("electrical drive: the component's Jacobians equal central differences", "[electrical][jacobian]") {
  // Every entry of d tau / d(q, v), d tau / dz, d f_z / d(q, v) and d f_z / dz against central
  // differences with step h = 1e-6 (relative): the truncation error is O(h^2 f''') ~ 1e-12 of
  // the entries' scale and the rounding O(eps f / h) ~ 1e-10; 1e-6 relative to the largest entry
  // (plus 1e-6 absolute) separates a wrong entry (off by a term, O(1) of it) from both.
  for (const StepperDriver driver : {StepperDriver::Current, StepperDriver::Voltage}) {
    DriveParams p;
    p.stepper->driver = driver;
    p.stepper->supply_voltage = 24.0;
    const DriveModel model(p);
    const StepperPair motors(model);
    const run::Motion motion = ramp_motion(5.0, 3.0, 0.2, 1.0, 0.1);
    const ElectricalStepperDriveTpl<double, std::vector<Breakpoint>> drive(
        motors, *model.stepper(), motion.owned_wheel_rate_profile(), Vector2<double>(0.1, -0.2));
    using Z = ComponentStateTpl<double, electrical_state::COUNT>;
    Vector7<double> q, v;
    q << 0.1, -0.05, 0.3, 0.123, -0.456, 0.2, 1.1;
    v << 0.2, 0.1, 0.4, 4.9, 3.1, -0.3, 2.0;
    Z z = drive.initial_state();
    z[0] += 0.05, z[1] -= 0.2, z[2] += 0.1, z[3] += 0.03;
    z.tail<6>() << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
    const double t = 0.13;
    InputJacobianTpl<double> J;
    Eigen::Matrix<double, 2, electrical_state::COUNT> Jtz;
    Eigen::Matrix<double, electrical_state::COUNT, 14> Jqv;
    Eigen::Matrix<double, electrical_state::COUNT, electrical_state::COUNT> Jzz;
    drive.torque(t, q, v, z, &J, &Jtz);
    drive.state_rate(t, q, v, z, &Jqv, &Jzz);
    const double h = 1e-6;
    double worst = 0.0;
    for (int c = 0; c < 14; ++c) {
      Vector7<double> qp = q, qm = q, vp = v, vm = v;
      const double step = h * std::max(1.0, c < 7 ? std::fabs(q[c]) : std::fabs(v[c - 7]));
      if (c < 7) {
        qp[c] += step, qm[c] -= step;
      } else {
        vp[c - 7] += step, vm[c - 7] -= step;
      }
      const Vector2<double> dt = (drive.torque(t, qp, vp, z) - drive.torque(t, qm, vm, z)) / (2 * step);
      const Z dz = (drive.state_rate(t, qp, vp, z) - drive.state_rate(t, qm, vm, z)) / (2 * step);
      for (int r = 0; r < 2; ++r)
        worst = std::max(worst, std::fabs(dt[r] - J(r, c)) / (1e-6 * (1.0 + J.cwiseAbs().maxCoeff())));
      for (int r = 0; r < electrical_state::COUNT; ++r)
        worst = std::max(worst, std::fabs(dz[r] - Jqv(r, c)) / (1e-6 * (1.0 + Jqv.cwiseAbs().maxCoeff())));
    }
    for (int c = 0; c < electrical_state::COUNT; ++c) {
      Z zp = z, zm = z;
      const double step = h * std::max(1.0, std::fabs(z[c]));
      zp[c] += step, zm[c] -= step;
      const Vector2<double> dt = (drive.torque(t, q, v, zp) - drive.torque(t, q, v, zm)) / (2 * step);
      const Z dz = (drive.state_rate(t, q, v, zp) - drive.state_rate(t, q, v, zm)) / (2 * step);
      for (int r = 0; r < 2; ++r)
        worst = std::max(worst, std::fabs(dt[r] - Jtz(r, c)) / (1e-6 * (1.0 + Jtz.cwiseAbs().maxCoeff())));
      for (int r = 0; r < electrical_state::COUNT; ++r)
        worst = std::max(worst, std::fabs(dz[r] - Jzz(r, c)) / (1e-6 * (1.0 + Jzz.cwiseAbs().maxCoeff())));
    }
    INFO("driver " << driver_name(driver) << ": worst entry / allowance " << worst);
    CHECK(worst < 1.0);
  }
}

TEST_CASE("electrical drive: supply = copper + magnetic change + work along runs, both drivers",
          "[electrical][power]") {
  // The balance is exact for the equations (docs/model.md section 15); the quadratures and the
  // currents are integrated together, so the error left is the integration error of the
  // currents, about rtol of the energies: at rtol 1e-10 it must stay below 1e-8 of the supply
  // energy. A wrong sign of the back-EMF or of the torque would leave an error of the size of
  // the work itself.
  for (const StepperDriver driver : {StepperDriver::Current, StepperDriver::Voltage}) {
    DriveParams p;
    p.stepper->driver = driver;
    const DriveModel model(p);
    const run::Motion motion = ramp_motion(8.0, 5.0, 0.3, 0.5, 0.01);
    for (const auto integrator : kBoth) {
      const DriveRun r = run_drive(model, motion, integrator, 1e-10, 1e-12);
      REQUIRE(r.result.ok());
      REQUIRE(r.result.electrical.has_value());
      for (const auto &m : r.result.electrical->motors) {
        INFO(driver_name(driver) << " " << name_of(integrator) << " " << m.name << ": supply "
                                 << m.supply_energy << " J, copper " << m.copper_loss << " J, work " << m.work
                                 << " J, error " << m.balance_error << " J");
        CHECK(m.supply_energy > 0.0);
        CHECK(m.copper_loss > 0.0);
        CHECK(std::fabs(m.work) > 1e-3 * m.supply_energy); // the rotor did take work
        CHECK(std::fabs(m.balance_error) < 1e-8 * m.supply_energy);
      }
    }
  }
}

TEST_CASE("electrical drive: a fast current loop with a high supply is the ideal drive",
          "[electrical][ideal]") {
  // docs/model.md section 15: the `current` driver's currents follow their references with a lag of
  // about 1/omega_c and a steady back-EMF error of K_m omega_m / (R + omega_c L), so the motion
  // approaches section 13's drive as f_c grows (the supply high enough that the bridge never
  // clamps and the ideal amplitude stays flat). The deviation of the wheel angles falls like
  // 1/f_c: 10x the bandwidth must bring it down by 5x at least, and at 3e5 Hz it is small.
  DriveParams p;
  p.stepper->supply_voltage = 1000.0;
  const DriveModel ideal(p);
  const run::Motion motion = ramp_motion(6.0, 4.0, 0.3, 0.6, 0.01);
  const DriveRun ref = run_drive(ideal, motion, commands::IntegratorKind::Rk, 1e-10, 1e-12);
  REQUIRE(ref.result.ok());
  double dev[2] = {0, 0};
  const double bw[2] = {3e4, 3e5};
  for (int k = 0; k < 2; ++k) {
    DriveParams pe = p;
    pe.stepper->driver = StepperDriver::Current;
    pe.stepper->current_bandwidth = bw[k];
    // IDA: the loop's stiffness (eigenvalue -(R + omega_c L) / L, -1.9e6 1/s at 3e5 Hz) would hold
    // the rk path to steps of ~1e-7 s (docs/performance.md, "Electrical drive")
    const DriveRun r = run_drive(DriveModel(pe), motion, commands::IntegratorKind::Ida, 1e-10, 1e-12);
    REQUIRE(r.result.ok());
    dev[k] = std::max(column_max_abs_diff(r.table, ref.table, "theta_r"),
                      column_max_abs_diff(r.table, ref.table, "theta_l"));
    std::printf(
        "[electrical] current driver at f_c = %g Hz, V_s = 1000 V: max |theta - theta_ideal| = %.3e rad\n",
        bw[k], dev[k]);
  }
  CHECK(dev[1] < dev[0] / 5.0);
  CHECK(dev[1] < 1e-4);
}

TEST_CASE("electrical drive: the voltage driver's steady current is the phasor with back-EMF",
          "[electrical][phasor]") {
  // At a constant command, once the ringing has died out, the voltage drive's currents are a
  // rotating phasor I = (V_a - j K_m omega_m e^{-j delta}) / (R + j omega_e L) in the frame of the
  // table angle (docs/model.md section 15; the reference README's check), with omega_e = N_r omega_m and
  // delta the settled load angle. Its magnitude is compared to the simulated |i| at the last row.
  // Without the detent torque the steady state is exact (the motor is symmetric in the rotating
  // frame); a damping b_m of 0.02 (4x the default) makes the load angle's ringing decay at about
  // b_m N^2 / (2 J) ~ 7 1/s at least, so after 3 s it is below 1e-9 of delta: what is left is the
  // integration error (rtol 1e-10). 1e-6 relative separates a wrong back-EMF term (K_m omega_m is
  // 20 % of V_a at 4 rad/s) or a wrong reactance from both.
  DriveParams p;
  p.stepper->driver = StepperDriver::Voltage;
  p.stepper->detent_torque = 0.0;
  p.stepper->damping = 0.02;
  const DriveModel model(p);
  const double rate = 4.0; // rad/s at the wheels
  const run::Motion motion = ramp_motion(rate, rate, 0.2, 3.0, 0.01);
  const DriveRun r = run_drive(model, motion, commands::IntegratorKind::Rk, 1e-10, 1e-12);
  REQUIRE(r.result.ok());
  const auto &row = r.table.rows.back();
  const double ia = row[std::size_t(r.table.find("current_a_r"))],
               ib = row[std::size_t(r.table.find("current_b_r"))];
  const double delta = row[std::size_t(r.table.find("load_angle_r"))];
  const PhaseElectrics el(*model.stepper(), model.params().motor.gear_ratio);
  const double wm = model.params().motor.gear_ratio * rate, we = el.rotor_teeth() * wm;
  const double va = el.voltage_amplitude(wm);
  // (V_a - j K_m w e^{-j delta}) / (R + j w_e L)
  const double nr = va - el.torque_constant() * wm * std::sin(delta);
  const double ni = -el.torque_constant() * wm * std::cos(delta);
  const double den = el.resistance() * el.resistance() + we * we * el.inductance() * el.inductance();
  const double mag = std::sqrt((nr * nr + ni * ni) / den);
  std::printf("[electrical] voltage drive at 4 rad/s: |i| = %.9f A, phasor %.9f A (delta %.6f rad)\n",
              std::hypot(ia, ib), mag, delta);
  CHECK(std::fabs(std::hypot(ia, ib) - mag) < 1e-6 * mag);
}

TEST_CASE("pullout dynamometer: epullout_voltage by the reference rule", "[electrical][pullout][reference]") {
  // tests/reference/README.md, electrical cases: at each of our grid speeds the dynamometer's
  // torque within 1e-4 (T_ideal(0) + 1e-3 N m) of the reference's row at that speed, the unstable
  // flag equal (a difference excused within 0.5 % of the speed of a point where the reference's
  // flag changes), the onset row's torque within 2e-3 N m (its slip hangs on grazing clamp
  // corners), torque_motor_ideal within 1e-5 (T_ideal(0) + 1e-3), the last row unstable.
  const std::string base = ricimaf_test::reference_path("epullout_voltage");
  const DriveModel model(io::load_params_file(base + ".params.yaml"));
  REQUIRE(model.stepper()->driver == StepperDriver::Voltage);
  const Table expected = ricimaf_test::read_csv(base + ".csv");
  run::MemorySink sink;
  commands::PulloutOptions opt;
  commands::dynamometer_pullout(model, sink, opt);
  const Table actual = table_of(sink.table());
  REQUIRE(actual.columns == expected.columns);
  const StepperMotor motor(*model.stepper(), model.params().motor.gear_ratio);
  const double t_ideal0 = motor.pullout_torque(0.0);
  const double onset = motor.voltage_limit_onset() * 2.0 * motor.rotor_teeth() / 3.14159265358979323846;
  const int fs = 0, tm = 4, ti = 6, un = 7;
  std::vector<double> flag_changes;
  for (std::size_t r = 1; r < expected.rows.size(); ++r)
    if (expected.rows[r][un] != expected.rows[r - 1][un]) flag_changes.push_back(expected.rows[r][fs]);
  std::size_t matched = 0;
  double worst = 0.0;
  for (const auto &row : actual.rows) {
    const auto it =
        std::find_if(expected.rows.begin(), expected.rows.end(), [&](const std::vector<double> &e) {
          return std::fabs(e[fs] - row[fs]) <= 1e-9 * std::max(1.0, e[fs]);
        });
    INFO("speed " << row[fs] << " full steps/s");
    REQUIRE(it != expected.rows.end()); // our grid is the reference's: every speed has its row
    ++matched;
    const std::vector<double> &e = *it;
    bool excused = false;
    for (const double c : flag_changes)
      excused = excused || std::fabs(row[fs] - c) <= 5e-3 * c;
    const bool at_onset = std::fabs(row[fs] - onset) <= 1e-9 * onset;
    const double allow = at_onset ? 2e-3 : 1e-4 * (t_ideal0 + 1e-3);
    INFO("torque " << row[tm] << " expected " << e[tm] << " allowance " << allow);
    if (!excused) {
      CHECK(row[un] == e[un]);
      CHECK(std::fabs(row[tm] - e[tm]) <= allow);
      worst = std::max(worst, std::fabs(row[tm] - e[tm]) / allow);
    }
    CHECK(std::fabs(row[ti] - e[ti]) <= 1e-5 * (t_ideal0 + 1e-3));
  }
  std::printf("[electrical] epullout_voltage: %zu rows matched, worst torque error / allowance %.3g\n",
              matched, worst);
  CHECK(matched == expected.rows.size());
  CHECK(actual.rows.back()[un] == 1.0);
}

TEST_CASE("electrical drive: a microstepped table is a staircase in the voltages, and both integrators agree",
          "[electrical][microsteps]") {
  // docs/model.md section 15: with mu microsteps the table angle is phi_q = D floor(phi_cmd / D + 1/2),
  // D = pi / (2 mu), phi_cmd = N_r N theta_cmd. The voltage driver applies V_a (cos phi_q, sin
  // phi_q): at every row (none falls on a boundary here: checked) the voltage columns must be that
  // staircase of the row's theta_cmd column, to rounding (1e-12 V; a smoothed table would differ
  // by up to V_a D / 2 = 0.2 V at mu = 4). The boundaries are events, so rk and IDA meet the same
  // jumps and agree within the reference rule (1e-5 of the column's largest value) at rtol 1e-10;
  // and the staircase changes the currents measurably against the continuous table.
  DriveParams p;
  p.stepper->driver = StepperDriver::Voltage;
  p.stepper->microsteps = 4;
  const DriveModel model(p);
  const run::Motion motion = ramp_motion(3.0, 2.0, 0.2, 0.5, 0.0037);
  const double per_wheel = model.stepper()->rotor_teeth * model.params().motor.gear_ratio;
  const double D = 3.14159265358979323846 / (2.0 * 4);
  const PhaseElectrics el(*model.stepper(), model.params().motor.gear_ratio);
  DriveRun runs[2];
  for (int k = 0; k < 2; ++k) {
    runs[k] = run_drive(model, motion, kBoth[k], 1e-10, 1e-12);
    REQUIRE(runs[k].result.ok());
  }
  const Table &t = runs[0].table;
  double worst = 0.0;
  int levels_seen = 0;
  double last_level = -1e300;
  for (const auto &row : t.rows) {
    const double time = row[std::size_t(t.find("t"))];
    const double phi = per_wheel * row[std::size_t(t.find("theta_cmd_r"))];
    const double x = phi / D + 0.5;
    REQUIRE(std::fabs(x - std::round(x)) > 1e-6); // not on a boundary
    const double level = std::floor(x);
    if (level != last_level) ++levels_seen, last_level = level;
    const double eta_cmd = time < 0.2 ? 3.0 * time / 0.2 : 3.0; // the motion's right wheel rate [rad/s]
    const double va = el.voltage_amplitude(model.params().motor.gear_ratio * eta_cmd);
    worst = std::max(worst, std::fabs(row[std::size_t(t.find("voltage_a_r"))] - va * std::cos(D * level)));
    worst = std::max(worst, std::fabs(row[std::size_t(t.find("voltage_b_r"))] - va * std::sin(D * level)));
  }
  std::printf("[electrical] microsteps 4: %d table levels on the rows, voltage staircase error %.3g V\n",
              levels_seen, worst);
  CHECK(worst < 1e-12);
  CHECK(levels_seen > 20);
  for (const char *c : {"current_a_r", "current_b_r", "current_a_l", "current_b_l", "theta_r", "theta_l"}) {
    double emax = 0.0;
    const int j = t.find(c);
    for (const auto &row : t.rows)
      emax = std::max(emax, std::fabs(row[std::size_t(j)]));
    const double d = column_max_abs_diff(runs[0].table, runs[1].table, c);
    INFO(c << ": rk - ida " << d);
    CHECK(d <= 1e-5 * std::max(1.0, emax));
  }
  DriveParams pc = p;
  pc.stepper->microsteps = 0;
  const DriveRun smooth = run_drive(DriveModel(pc), motion, commands::IntegratorKind::Rk, 1e-10, 1e-12);
  REQUIRE(smooth.result.ok());
  CHECK(column_max_abs_diff(smooth.table, runs[0].table, "current_a_r") > 1e-2);
}

TEST_CASE("electrical drive: the current bridge clamps at +-V_s and its corners are located",
          "[electrical][clamp]") {
  // A command up to 40 rad/s at the shaft (above the section 13 onset, 35.7 rad/s) drives the
  // chopper's command u = R i* + omega_c L (i* - i) past V_s: the bridge saturates. Where a row's
  // u (recomputed from its currents and table angle) is beyond +-V_s the voltage column must be
  // exactly +-V_s, elsewhere u. The corners are switching functions: rk and IDA, which locate them
  // independently, agree within the reference rule at rtol 1e-10, and the energy balance holds.
  DriveParams p;
  p.stepper->driver = StepperDriver::Current;
  const DriveModel model(p);
  const run::Motion motion = ramp_motion(40.0, 38.0, 0.5, 0.8, 0.001);
  DriveRun runs[2];
  for (int k = 0; k < 2; ++k) {
    runs[k] = run_drive(model, motion, kBoth[k], 1e-10, 1e-12);
    REQUIRE(runs[k].result.ok());
    for (const auto &m : runs[k].result.electrical->motors)
      CHECK(std::fabs(m.balance_error) < 1e-8 * m.supply_energy);
  }
  const Table &t = runs[0].table;
  const PhaseElectrics el(*model.stepper(), model.params().motor.gear_ratio);
  const double per_wheel = model.stepper()->rotor_teeth * model.params().motor.gear_ratio;
  int clamped = 0;
  double worst = 0.0;
  for (const auto &row : t.rows) {
    const double phi = per_wheel * row[std::size_t(t.find("theta_cmd_r"))];
    const PhasePairTpl<double> u = el.chopper_command(
        phi, {row[std::size_t(t.find("current_a_r"))], row[std::size_t(t.find("current_b_r"))]});
    const double va = row[std::size_t(t.find("voltage_a_r"))];
    const double expect = std::max(-el.supply_voltage(), std::min(el.supply_voltage(), u.a));
    if (std::fabs(u.a) > el.supply_voltage()) ++clamped;
    worst = std::max(worst, std::fabs(va - expect));
  }
  std::printf("[electrical] current clamp: phase A of the right motor clamped on %d of %zu rows; |v - "
              "clamp(u)| <= %.3g V\n",
              clamped, t.rows.size(), worst);
  CHECK(clamped > 10);
  CHECK(worst < 1e-9);
  for (const char *c : {"current_a_r", "current_b_r", "voltage_a_r", "theta_r", "theta_l"}) {
    double emax = 0.0;
    const int j = t.find(c);
    for (const auto &row : t.rows)
      emax = std::max(emax, std::fabs(row[std::size_t(j)]));
    const double d = column_max_abs_diff(runs[0].table, runs[1].table, c);
    INFO(c << ": rk - ida " << d);
    CHECK(d <= 1e-5 * std::max(1.0, emax));
  }
}

TEST_CASE("electrical drive: bad stepper keys are refused with the loader's sentences", "[electrical][io]") {
  // the reference case's file (its stepper: section is the last) with the keys appended to it
  std::string good;
  {
    std::ifstream in(ricimaf_test::reference_path("stepper_gentle.params.yaml"));
    good.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    REQUIRE(good.size() > 100);
  }
  const auto parse = [&](const std::string &extra) { return io::parse_params(good + extra, "p.yaml"); };
  const DriveParams ok = parse("");
  REQUIRE(ok.stepper.has_value());
  CHECK(ok.stepper->driver == StepperDriver::Ideal);
  CHECK(ok.stepper->microsteps == 0);
  CHECK(ok.stepper->current_bandwidth == 3000.0);
  CHECK(ok.stepper->voltage_gradient == Approx(0.4 / (std::sqrt(2.0) * 1.7)).epsilon(1e-15)); // K_m
  CHECK(parse("\n  driver: voltage\n  microsteps: 256\n  voltage_gradient: 0\n").stepper->microsteps == 256);
  const auto refused = [&](const std::string &extra, const std::string &words) {
    INFO(extra);
    CHECK_THROWS_WITH(parse(extra), Catch::Contains(words));
  };
  refused("\n  driver: chopper\n",
          "stepper.driver = chopper is not allowed; allowed: one of ideal, current, voltage");
  refused("\n  driver: [current]\n", "stepper.driver");
  refused("\n  microsteps: 257\n",
          "stepper.microsteps = 257 is out of range; allowed: an integer from 0 to 256");
  refused("\n  microsteps: -1\n", "stepper.microsteps = -1 is out of range");
  refused("\n  microsteps: 4.5\n", "stepper.microsteps = 4.5 is not an integer");
  refused("\n  current_bandwidth: 0\n",
          "stepper.current_bandwidth = 0 is out of range; allowed: a finite number > 0");
  refused("\n  current_bandwidth: .inf\n", "stepper.current_bandwidth");
  refused("\n  voltage_gradient: -0.1\n",
          "stepper.voltage_gradient = -0.1 is out of range; allowed: a finite number >= 0");
}

TEST_CASE("track with the currents as states: the electrical columns, and a fast current loop is the ideal "
          "drive",
          "[electrical][track]") {
  // The stepper drive of `track` on a robot whose driver is `current` (docs/model.md sections 14, 15):
  // the closed loop forwards the drive's states. At f_c = 3e4 Hz and V_s = 1000 V the currents
  // follow their references within 1/omega_c, so the pose follows the ideal drive's: the position
  // error of the two runs differs by less than 1e-4 m over 0.5 s of the circle example (the
  // deviation falls as 1/f_c: 6.8e-5 rad of wheel angle at 3e4 Hz in the open-loop test above,
  // times r = 0.04 m, is 3e-6 m; the loop's odometry quantisation is the same in both; 3e5 Hz
  // gave 8.3e-7 m over 1 s, 3e4 Hz 5.1e-6 m over 0.5 s). Both integrators, and the electrical report's
  // balance.
  run::Tracking tr = io::load_tracking_file(std::string(RICIMAF_SOURCE_DIR) +
                                            "/examples/tracking/circle_kanayama_stepper.yaml");
  tr.duration = 0.5; // the start's transient, 0.1 m/s^2 of acceleration and the turn's onset
  DriveParams p;
  p.stepper->supply_voltage = 1000.0;
  const DriveModel ideal(p);
  DriveParams pe = p;
  pe.stepper->driver = StepperDriver::Current;
  pe.stepper->current_bandwidth = 3e4;
  const DriveModel electrical(pe);
  for (const auto integrator : kBoth) {
    commands::TrackOptions opt;
    opt.integrator = integrator;
    opt.tolerances.rtol = 1e-9;
    opt.tolerances.atol = 1e-11;
    run::MemorySink a, b;
    const commands::TrackResult ra = commands::track(ideal, ideal, tr, opt, a);
    const commands::TrackResult rb = commands::track(electrical, electrical, tr, opt, b);
    REQUIRE(ra.ok());
    REQUIRE(rb.ok());
    const Table ta = table_of(a.table()), tb = table_of(b.table());
    CHECK(tb.find("current_a_r") == ta.find("torque_limit_l") + 1); // after the stepper columns
    CHECK(tb.find("voltage_b_l") == tb.find("current_a_r") + 7);
    CHECK(tb.find("x_ref") == tb.find("voltage_b_l") + 1);
    const double dx = std::max(column_max_abs_diff(ta, tb, "x"), column_max_abs_diff(ta, tb, "y"));
    std::printf(
        "[electrical] track, %s: current driver at 3e4 Hz against the ideal drive: max |dx|, |dy| = %.3e m\n",
        name_of(integrator), dx);
    CHECK(dx < 1e-4);
    REQUIRE(rb.run.electrical.has_value());
    for (const auto &m : rb.run.electrical->motors)
      CHECK(std::fabs(m.balance_error) < 1e-7 * m.supply_energy);
  }
}
