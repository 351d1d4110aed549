/// \file drive.hpp
/// \brief `drive`: the motion file's wheel rates sent to the two steppers as their step-rate
///        command, the robot integrated with the motor torques (docs/model.md section 13,
///        docs/files.md "Stepper drives"), with either integrator. The command as a library
///        function: the CLI and the Python binding both call it.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/commands/bounds.hpp"
#include "ricimaf/commands/command.hpp"
#include "ricimaf/commands/options.hpp"
#include "ricimaf/commands/runner.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/loop.hpp"
#include "ricimaf/run/stepper_report.hpp"
#include "ricimaf/electrical_drive.hpp"
#include "ricimaf/stepper_drive.hpp"
#include "ricimaf/stepper_dynamometer.hpp"

namespace ricimaf {
namespace commands {

/// The stepper drive of a motion, owning its command profile.
using OwnedStepperDrive = StepperDriveTpl<double, std::vector<Breakpoint>>;

/// The electrical stepper drive of a motion (docs/model.md section 15), owning its command profile.
using OwnedElectricalDrive = ElectricalStepperDriveTpl<double, std::vector<Breakpoint>>;

/// The settings of `drive`.
struct DriveOptions {
  Tolerances tolerances; ///< rtol, atol, step cap
  /// IDA on the DAE or the core's Dormand-Prince on the reduced ODE.
  IntegratorKind integrator = IntegratorKind::Ida;
};

/// The description of `drive` (command.hpp): the options of every run command and the
/// integrator; the stepper report.
inline const CommandInfo &drive_command() {
  static const CommandInfo info = run_command(
      "drive", "stepper drives: the motion's wheel rates as step-rate command (motion file), motion out",
      "motion", "motion file (YAML: duration, output_step, initial, wheel_rates): the step-rate command",
      {integrator_option(
          "ida: SUNDIALS IDA on the 19-unknown DAE; rk: Dormand-Prince 5(4) on the reduced ODE")},
      {Report::Stepper, Report::Electrical});
  return info;
}

/// The options of `drive` given in `v` (unchecked: check()).
/// \throws OptionError for an integrator other than ida and rk.
inline DriveOptions drive_options(const OptionValues &v) {
  return integrated_options<DriveOptions>(v);
}

/// \throws OptionError for bad tolerances.
inline void check(const DriveOptions &opt) {
  check(opt.tolerances);
}

/// The description of `pullout` (command.hpp): the command line's only (Python has
/// ricimaf.pullout_curve()).
inline const CommandInfo &pullout_command() {
  static const CommandInfo info = [] {
    CommandInfo c;
    c.name = "pullout";
    c.help = "stepper drives: the pull-out curve of the motors and driver";
    c.python = false;
    c.options.push_back(params_option("parameter file (YAML) with a stepper: section"));
    c.options.push_back(output_option());
    OptionInfo intervals =
        real_option("intervals", "N", "1", 200, double(kMinPulloutIntervals), double(kMaxPulloutIntervals),
                    "speed intervals of the grid (rows = intervals + 1)");
    intervals.kind = OptionKind::Count;
    intervals.help += " (the ideal driver's curve)";
    c.options.push_back(intervals);
    c.options.push_back(
        real_option("load_inertia", "J", "kg m^2", 0.0, 0.0, kMaxDynamometerInertia,
                    "dynamometer (current/voltage driver): load inertia at the shaft, beside the "
                    "rotor's (docs/model.md section 15)"));
    c.options.push_back(real_option(
        "acceleration", "A", "rad/s^2", 2000.0, kMinDynamometerAcceleration, kMaxDynamometerAcceleration,
        "dynamometer: the command's acceleration from rest to each speed, at the shaft"));
    c.options.push_back(real_option(
        "speed_step", "S", "full steps/s", 50.0, kMinDynamometerSpeedStep, kMaxDynamometerSpeedStep,
        "dynamometer: the grid's spacing (the section 13 onset and end speed are added)"));
    c.options.push_back(quiet_option("no summary on standard error"));
    return c;
  }();
  return info;
}

/// The microstep boundaries a motion's command crosses (docs/model.md section 15: with
/// `stepper.microsteps` mu > 0 every boundary of the table is an event of the integration, a stop
/// and restart): per motor, N_r N (integral of |eta_cmd| over [0, duration]) / D + 1, D = pi / (2
/// mu), summed over both; 0 for the ideal driver or the continuous table. The default step budget
/// counts them as control periods (bounds.hpp): at mu = 256 and 10 rad/s at the wheel that is 1.6e5
/// events a second.
inline double microstep_events(const DriveModel &model, const run::Motion &motion) {
  if (!model.stepper().has_value() || model.stepper()->driver == StepperDriver::Ideal ||
      model.stepper()->microsteps == 0)
    return 0.0;
  const double per_wheel = model.stepper()->rotor_teeth * model.params().motor.gear_ratio;
  const double D = 3.14159265358979323846 / (2.0 * model.stepper()->microsteps);
  double travel = 0.0; // integral of |eta_r| + |eta_l| [rad]
  const std::vector<Breakpoint> &w = motion.wheel_rates;
  const auto piece = [](double a, double b, double dt) { // integral of |linear from a to b| over dt
    const double fa = std::fabs(a), fb = std::fabs(b);
    if (a * b >= 0.0) return 0.5 * (fa + fb) * dt;
    return 0.5 * (a * a + b * b) / (fa + fb) * dt;
  };
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    const double t1 = std::min(w[k + 1].t, motion.duration);
    if (t1 <= w[k].t) break;
    travel += piece(w[k].right, w[k + 1].right, t1 - w[k].t) + piece(w[k].left, w[k + 1].left, t1 - w[k].t);
  }
  if (!w.empty() && w.back().t < motion.duration)
    travel += (std::fabs(w.back().right) + std::fabs(w.back().left)) * (motion.duration - w.back().t);
  return per_wheel * travel / D + 2.0 * double(w.size() + 1);
}

/// \throws std::invalid_argument unless the model has a stepper section (docs/model.md section 13).
inline void require_stepper(const DriveModel &model, const char *command) {
  if (!model.stepper().has_value())
    throw std::invalid_argument(
        std::string(command) +
        " needs the stepper: section of the parameter file (docs/model.md section 13)");
}

/// The open-loop drive of `motion` for `model`'s motors: the command is the motion's wheel-rate
/// profile, theta_cmd(0) the motion's initial wheel angles.
inline OwnedStepperDrive stepper_drive(const DriveModel &model, const run::Motion &motion) {
  return OwnedStepperDrive(StepperPair(model), motion.owned_wheel_rate_profile(),
                           Vector2<double>(motion.q0[coord::THETA_R], motion.q0[coord::THETA_L]));
}

/// `drive` with the phase currents as states (docs/model.md section 15: `stepper.driver` current or
/// voltage): the columns of the ideal drive (torque_limit = N K_m |i|), then the 8 electrical
/// columns; the stepper report as for the ideal drive, and the electrical report (result.electrical).
inline run::RunResult electrical_drive(const DriveModel &model, const run::Motion &motion,
                                       const DriveOptions &opt, run::RowSink &sink,
                                       const run::RunHooks &hooks = {}) {
  const run::OutputTimes times(motion.duration, motion.output_step);
  const StepperPair motors(model);
  const OwnedElectricalDrive input(motors, *model.stepper(), motion.owned_wheel_rate_profile(),
                                   Vector2<double>(motion.q0[coord::THETA_R], motion.q0[coord::THETA_L]));
  const Vector2<double> eta0 = input.eta_cmd(0.0);
  run::SummaryBuilder summary(model, "drive", true);
  const Integration how =
      integration(opt.integrator, rk_options(opt.tolerances, false), opt.tolerances, 0.0, true, true);
  run::RunResult result = with_runner(model, input, motion.q0, eta0, how, [&](auto &runner) {
    const OwnedElectricalDrive &drv = runner.simulator().input();
    run::Recorder columns = run::standard_columns();
    const run::CommandAngles theta_cmd = [&drv](double t) { return drv.theta_cmd(t); };
    const run::CommandRates eta_cmd = [&drv](double t) { return drv.eta_cmd(t); };
    run::add_stepper_columns(columns, theta_cmd, drv.motors(),
                             [&drv](const TrajectoryRow &r) { return run::current_torque_limit(drv, r); });
    run::add_electrical_columns(columns, drv);
    run::StepperMonitor monitor(theta_cmd, eta_cmd, drv.motors());
    run::ElectricalMonitor<OwnedElectricalDrive> electrical(drv);
    runner.observe_steps([&monitor](double ta, double tb, const Vector7<double> &q,
                                    const Vector2<double> &w) { monitor.add_step(ta, tb, q, w); });
    run::RunResult r = run::run_rows(runner, times, columns, sink, summary, hooks,
                                     {[&monitor](const TrajectoryRow &row) { monitor.add(row); },
                                      [&electrical](const TrajectoryRow &row) { electrical.add(row); }});
    r.stepper = monitor.result();
    r.electrical = electrical.result();
    return r;
  });
  result.notes = how.notes;
  return result;
}

/// Runs `motion` as the steppers' step-rate command (docs/model.md section 13): the robot starts at
/// the motion's pose and angles with the wheel rates of the command at t = 0 (load angle 0). The
/// standard columns, then the stepper columns (docs/files.md), into `sink`; the power balance is
/// checked on every row (the motors' torques include their damping). Rows are step ends with both
/// integrators (the kinks of the voltage limit are located: they are switching functions). The
/// motors' report (result.stepper) follows the integrator's steps (run::StepperMonitor), so it does
/// not depend on the motion's output_step.
/// \throws OptionError for bad options, std::invalid_argument without a stepper section or for
///         inputs the integrator refuses, both before anything reaches the sink; what the sink throws.
inline run::RunResult drive(const DriveModel &model, const run::Motion &motion, const DriveOptions &opt,
                            run::RowSink &sink, const run::RunHooks &hooks = {}) {
  check(opt);
  require_stepper(model, "drive");
  if (model.stepper()->driver != StepperDriver::Ideal)
    return electrical_drive(model, motion, opt, sink, hooks);
  const run::OutputTimes times(motion.duration, motion.output_step);
  const OwnedStepperDrive input = stepper_drive(model, motion);
  const Vector2<double> eta0 = input.eta_cmd(0.0);
  run::SummaryBuilder summary(model, "drive", true);
  const Integration how =
      integration(opt.integrator, rk_options(opt.tolerances, false), opt.tolerances, 0.0, true, true);
  run::RunResult result = with_runner(model, input, motion.q0, eta0, how, [&](auto &runner) {
    const OwnedStepperDrive &drv = runner.simulator().input();
    run::Recorder columns = run::standard_columns();
    const run::CommandAngles theta_cmd = [&drv](double t) { return drv.theta_cmd(t); };
    const run::CommandRates eta_cmd = [&drv](double t) { return drv.eta_cmd(t); };
    run::add_stepper_columns(columns, theta_cmd, drv.motors());
    run::StepperMonitor monitor(theta_cmd, eta_cmd, drv.motors());
    // the pole slips, the largest |delta| and the margins on the integrator's steps, not the rows
    runner.observe_steps([&monitor](double ta, double tb, const Vector7<double> &q,
                                    const Vector2<double> &w) { monitor.add_step(ta, tb, q, w); });
    run::RunResult r = run::run_rows(runner, times, columns, sink, summary, hooks,
                                     {[&monitor](const TrajectoryRow &row) { monitor.add(row); }});
    r.stepper = monitor.result();
    return r;
  });
  result.notes = how.notes;
  return result;
}

/// The dynamometer settings of `pullout` (docs/model.md section 15), at the shaft.
struct PulloutOptions {
  int intervals = 200;        ///< the ideal curve's speed intervals
  double load_inertia = 0.0;  ///< J_L [kg m^2]
  double acceleration = 2000; ///< alpha_p [rad/s^2]
  double speed_step = 50.0;   ///< the dynamometer grid's spacing [full steps/s]
};

/// \throws OptionError for a dynamometer setting out of its range (bounds.hpp): the load inertia
///         0 to 1 kg m^2, the acceleration 1 to 10^7 rad/s^2, the grid 1 to 10^4 full steps/s.
inline void check(const PulloutOptions &opt) {
  check_pullout_intervals(opt.intervals);
  const auto bounded = [](const char *name, double v, double lo, double hi, const char *unit) {
    if (!(v >= lo && v <= hi))
      throw OptionError(name, run::summary_number(v),
                        "must be from " + run::summary_number(lo) + " to " + run::summary_number(hi) + " " +
                            unit);
  };
  bounded("load_inertia", opt.load_inertia, 0.0, kMaxDynamometerInertia, "kg m^2");
  bounded("acceleration", opt.acceleration, kMinDynamometerAcceleration, kMaxDynamometerAcceleration,
          "rad/s^2");
  bounded("speed_step", opt.speed_step, kMinDynamometerSpeedStep, kMaxDynamometerSpeedStep, "full steps/s");
}

/// `pullout` with a current or voltage driver: the dynamometer of docs/model.md section 15 at every
/// speed of for_each_dynamometer_row()'s grid, the columns of the ideal curve plus
/// torque_motor_ideal, unstable. `progress(row, speed)` after each row, if given.
/// 	hrows std::runtime_error when a speed's run fails or ends without a slip (the rows so far
///         are delivered).
inline void dynamometer_pullout(const DriveModel &model, run::RowSink &sink, const PulloutOptions &opt,
                                const std::function<bool(long, double)> &progress = {}) {
  check(opt);
  const StepperPair motors(model);
  const PhaseElectrics el(*model.stepper(), 1.0);
  DynamometerTpl<double> d;
  d.load_inertia = opt.load_inertia;
  d.acceleration = opt.acceleration;
  const double end =
      motors.motor().pullout_zero_speed() * 2.0 * model.stepper()->rotor_teeth / 3.14159265358979323846;
  // rows up to the speed where no current is left even on the clamp's diagonal: sqrt 2 V_s / K_m
  const double top = 1.5 * model.stepper()->supply_voltage / el.torque_constant() * 2.0 *
                     model.stepper()->rotor_teeth / 3.14159265358979323846;
  const long max_rows = long(std::ceil(std::max(top, end) / opt.speed_step)) + 4;
  sink.begin({{"full_steps_per_s", "1/s"},
              {"motor_rev_per_s", "1/s"},
              {"wheel_rate", "rad/s"},
              {"robot_speed", "m/s"},
              {"torque_motor", "N m"},
              {"torque_wheel", "N m"},
              {"torque_motor_ideal", "N m"},
              {"unstable", "1"}},
             std::size_t(std::ceil(end / opt.speed_step)) + 3);
  std::string failure;
  for_each_dynamometer_row(
      motors.motor(), el, model.params().motor.rotor_inertia, model.r(), d, opt.speed_step, max_rows,
      [&](const DynamometerRowTpl<double> &row) {
        const double v[8] = {row.curve.full_steps_per_s, row.curve.motor_rev_per_s, row.curve.wheel_rate,
                             row.curve.robot_speed,      row.curve.torque_motor,    row.curve.torque_wheel,
                             row.torque_motor_ideal,     row.unstable ? 1.0 : 0.0};
        if (row.run.status == DynamometerStatus::Failed || row.run.status == DynamometerStatus::NoSlip) {
          failure = "the dynamometer run at " + run::summary_number(row.curve.full_steps_per_s) +
                    " full steps/s " +
                    (row.run.status == DynamometerStatus::Failed
                         ? std::string("failed (integrator step cap or a non-finite state)")
                         : std::string("ended without a pole slip"));
          return false;
        }
        sink.row(v);
        return !progress || progress(0, row.curve.full_steps_per_s);
      });
  sink.finish();
  if (!failure.empty()) throw std::runtime_error(failure);
}

/// `pullout`: the pull-out curve of the motor and driver (docs/files.md): one row per speed from 0
/// to where the pull-out torque T_0 - b_m omega_m reaches 0, on a grid that includes the onset of
/// the voltage limit (StepperMotorTpl, for_each_pullout_row()), `intervals` rows in all plus one.
inline void pullout(const DriveModel &model, run::RowSink &sink, int intervals = 200) {
  require_stepper(model, "pullout");
  if (model.stepper()->driver != StepperDriver::Ideal) {
    PulloutOptions opt;
    opt.intervals = intervals;
    dynamometer_pullout(model, sink, opt);
    return;
  }
  const StepperPair motors(model);
  sink.begin({{"full_steps_per_s", "1/s"},
              {"motor_rev_per_s", "1/s"},
              {"wheel_rate", "rad/s"},
              {"robot_speed", "m/s"},
              {"torque_motor", "N m"},
              {"torque_wheel", "N m"}},
             std::size_t(intervals) + 1);
  for_each_pullout_row(motors.motor(), model.r(), intervals, [&sink](const PullOutRowTpl<double> &row) {
    const double v[6] = {row.full_steps_per_s, row.motor_rev_per_s, row.wheel_rate,
                         row.robot_speed,      row.torque_motor,    row.torque_wheel};
    sink.row(v);
  });
  sink.finish();
}

} // namespace commands
} // namespace ricimaf
