/// \file track.hpp
/// \brief `track`: closed-loop tracking of a reference trajectory (docs/model.md section 14,
///        docs/files.md "Closed-loop tracking"), with either drive and either integrator. The
///        command as a library function: the CLI and a binding both call it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/commands/command.hpp"
#include "ricimaf/commands/options.hpp"
#include "ricimaf/commands/report.hpp"
#include "ricimaf/commands/runner.hpp"
#include "ricimaf/run/loop.hpp"
#include "ricimaf/run/stepper_report.hpp"
#include "ricimaf/run/tracking_input.hpp"
#include "ricimaf/run/electrical_report.hpp"
#include "ricimaf/tracking/closed_loop.hpp"
#include "ricimaf/tracking/electrical_step_rate.hpp"

namespace ricimaf {
namespace commands {

/// The settings of `track`.
struct TrackOptions {
  Tolerances tolerances; ///< rtol, atol, step cap
  /// IDA on the DAE or the core's Dormand-Prince on the reduced ODE.
  IntegratorKind integrator = IntegratorKind::Ida;
  /// The start of the late window of the tracking report [s] (`--from`): the errors over the rows
  /// with t >= window_from, apart from the start transient that dominates the whole run's RMS.
  /// NaN (the default): half the run's duration.
  double window_from = std::numeric_limits<double>::quiet_NaN();
  /// A controller outside the simulator in the loop (processor in the loop, `--pil`; empty: none).
  tracking::ExternalControllerTpl<double> external;
};

/// The tracking figures of a run (docs/model.md section 14, "Reported per run"), of the robot's true
/// pose against the reference over the output rows.
struct TrackingReport {
  long rows = 0;                   ///< rows of the run
  double rms_position_error = 0.0; ///< RMS over the rows of |p_d - p| [m]
  double max_position_error = 0.0; ///< largest |p_d - p| [m]
  double max_position_time = 0.0;  ///< its row [s]
  double rms_heading_error = 0.0;  ///< RMS of |e_psi| [rad]
  double max_heading_error = 0.0;  ///< largest |e_psi| [rad]
  double max_heading_time = 0.0;   ///< [s]
  ///@{
  /// the position and heading errors on the last row [m, rad]
  double final_position_error = 0.0, final_heading_error = 0.0;
  ///@}
  long periods = 0;         ///< control periods (commands issued)
  long limited_periods = 0; ///< with a limit active
  ///@{
  /// periods with the wheel-rate limit, with the acceleration limit active
  long rate_limited = 0, accel_limited = 0;
  ///@}
  double torque_sq = 0.0; ///< integral of tau^T tau over the run [N^2 m^2 s]
  /// The late window (TrackOptions::window_from): the same errors over the rows with t >= window_from.
  double window_from = 0.0;               ///< its start [s]
  long window_rows = 0;                   ///< rows in it
  double window_rms_position_error = 0.0; ///< RMS of |p_d - p| over it [m]
  double window_max_position_error = 0.0; ///< largest |p_d - p| in it [m]
  double window_rms_heading_error = 0.0;  ///< RMS of |e_psi| over it [rad]
  double window_max_heading_error = 0.0;  ///< largest |e_psi| in it [rad]
};

/// The fields of the tracking report (report.hpp), in the order of TrackingReport.
template <typename F>
void for_each_field(const TrackingReport &r, F &&f) {
  f("rows", "1", r.rows);
  f("rms_position_error", "m", r.rms_position_error);
  f("max_position_error", "m", r.max_position_error);
  f("max_position_time", "s", r.max_position_time);
  f("rms_heading_error", "rad", r.rms_heading_error);
  f("max_heading_error", "rad", r.max_heading_error);
  f("max_heading_time", "s", r.max_heading_time);
  f("final_position_error", "m", r.final_position_error);
  f("final_heading_error", "rad", r.final_heading_error);
  f("periods", "1", r.periods);
  f("limited_periods", "1", r.limited_periods);
  f("rate_limited", "1", r.rate_limited);
  f("accel_limited", "1", r.accel_limited);
  f("torque_sq", "N^2 m^2 s", r.torque_sq);
  f("window_from", "s", r.window_from);
  f("window_rows", "1", r.window_rows);
  f("window_rms_position_error", "m", r.window_rms_position_error);
  f("window_max_position_error", "m", r.window_max_position_error);
  f("window_rms_heading_error", "rad", r.window_rms_heading_error);
  f("window_max_heading_error", "rad", r.window_max_heading_error);
}

/// The outcome of `track`: the run (status, base summary; with a stepper drive run.stepper, the
/// motors' pole slips, lost steps and margins as `drive` reports them) and the tracking figures.
struct TrackResult {
  run::RunResult run;      ///< the run's status, summary and reports
  TrackingReport tracking; ///< the tracking figures
  /// Whether the run completed.
  bool ok() const { return run.ok(); }
};

/// The tracking report as the command line prints it after the base summary (no line end).
inline std::string tracking_text(const TrackingReport &r) {
  const auto num = run::summary_number;
  std::string out = "ricimaf-sim track: position error RMS " + num(r.rms_position_error) + " m, max " +
                    num(r.max_position_error) + " m at t = " + num(r.max_position_time) + " s, final " +
                    num(r.final_position_error) + " m; heading error RMS " + num(r.rms_heading_error) +
                    " rad, max " + num(r.max_heading_error) + " rad at t = " + num(r.max_heading_time) +
                    " s, final " + num(r.final_heading_error) + " rad; limits active in " +
                    std::to_string(r.limited_periods) + " of " + std::to_string(r.periods) + " periods (" +
                    num(r.periods > 0 ? 100.0 * double(r.limited_periods) / double(r.periods) : 0.0) +
                    " %; wheel rate " + std::to_string(r.rate_limited) + ", acceleration " +
                    std::to_string(r.accel_limited) + "); integral of tau^T tau " + num(r.torque_sq) +
                    " N^2 m^2 s";
  out += "; from t = " + num(r.window_from) + " s (" + std::to_string(r.window_rows) +
         " rows): position error RMS " + num(r.window_rms_position_error) + " m, max " +
         num(r.window_max_position_error) + " m; heading error RMS " + num(r.window_rms_heading_error) +
         " rad, max " + num(r.window_max_heading_error) + " rad";
  return out;
}

/// --from T (Python's window_from): the start of the tracking report's late window; default half
/// the run (computed by the run: Python's None).
inline OptionInfo window_option() {
  OptionInfo o = real_option("window_from", "T", "s", 0.0, 0.0, std::numeric_limits<double>::infinity(),
                             "the tracking report's late window: its errors over the rows with t >= T, "
                             "apart from the start transient (default: half the duration)");
  o.flags = "--from,--window-from"; // the second as the library's messages name it (window_from)
  o.run_default = true;
  o.show_default = false;
  return o;
}

/// --pil CMD (the command line only): the processor in the loop, a program that talks the line
/// protocol of examples/firmware/qemu/pil_main.cpp on its standard input and output (the firmware
/// on the emulated board, or its host build); docs/firmware.md.
inline OptionInfo pil_option() {
  OptionInfo o =
      file_option("pil", OptionKind::InputFile,
                  "processor in the loop: run the shell command CMD (e.g. qemu-system-arm with the "
                  "firmware, docs/firmware.md) as the controller, encoder counts to its standard "
                  "input and wheel-rate set-points from its standard output each period");
  o.type_name = "CMD";
  o.required = false;
  o.scope = OptionScope::Cli;
  return o;
}

/// The description of `track` (command.hpp): the options of every run command and the
/// integrator; the tracking report, and with a stepper drive the stepper report.
inline const CommandInfo &track_command() {
  static const CommandInfo info = run_command(
      "track",
      "closed-loop tracking: a controller follows a reference (tracking file), motion and errors out",
      "tracking", "tracking file (YAML: duration, output_step, initial, reference, controller, drive)",
      {integrator_option(kIntegratorHelp), window_option(), pil_option()},
      {Report::Tracking, Report::Stepper, Report::Electrical});
  return info;
}

/// The options of `track` given in `v` (unchecked: check()).
/// \throws OptionError for an integrator other than ida and rk.
inline TrackOptions track_options(const OptionValues &v) {
  TrackOptions opt = integrated_options<TrackOptions>(v);
  if (v.given("window_from")) opt.window_from = v.real("window_from");
  return opt;
}

/// \throws OptionError for bad tolerances or a window start that is not a number >= 0 (NaN: the default).
inline void check(const TrackOptions &opt) {
  check(opt.tolerances);
  if (!std::isnan(opt.window_from) && !(opt.window_from >= 0.0 && std::isfinite(opt.window_from)))
    throw OptionError("window_from", run::summary_number(opt.window_from),
                      "must be a number of seconds >= 0 (the start of the late window)");
}

/// The core integrator's options for `track`: free steps with dense output, and the step size
/// kept at the samples (RkOptionsTpl::keep_step_at_events; a sample every period, docs/tracking.md).
inline RkOptionsTpl<double> track_rk_options(const Tolerances &tol) {
  RkOptionsTpl<double> rk = rk_options(tol, true);
  rk.keep_step_at_events = true;
  return rk;
}

/// IDA's options for `track`: rows at step ends, the velocity projection, a torque drive's step
/// history rebuilt at each sample (ida::Options::rebuild_history_at_events, the default), and
/// the first step after a restart estimated (ida::Options::estimate_restart_step: where the
/// rebuild cannot be made, docs/tracking.md).
inline ida::Options track_ida_options(const Tolerances &tol) {
  ida::Options o;
  o.rtol = tol.rtol;
  o.atol = tol.atol;
  o.max_steps = tol.max_steps;
  o.estimate_restart_step = true;
  return o;
}

namespace detail {

/// What the track columns of one row share, computed once per row (the recorder asks each column in
/// turn, in row order): the reference and the errors, the commanded angles and the load angles.
/// Measured (2026-12-15, 3 x 20 runs of `ricimaf-sim track --integrator rk -q -o /dev/null` on
/// lemniscate_kanayama_stepper.yaml): 39-43 ms a process with it, 42-49 ms recomputing per
/// column, so about 8 % of the whole command.
struct TrackRowCache {
  double t = std::numeric_limits<double>::quiet_NaN();
  tracking::ReferenceState reference;
  tracking::TrackingErrorTpl<double> error;
  Vector2<double> theta_cmd = Vector2<double>::Zero(), load_angle = Vector2<double>::Zero();
};

/// The columns of `track` after the fixed and load columns: the stepper columns (a stepper drive),
/// the tracking columns of docs/files.md, then the controller's estimates and whether a limit is
/// active. `loop` is the simulator's input (it outlives the recorder's use).
template <typename Loop>
void add_track_columns(run::Recorder &rec, const Loop *loop) {
  using namespace tracking;
  const Reference ref = loop->reference();
  const auto cache = std::make_shared<TrackRowCache>();
  // the shared values of row r (recomputed when the row changes)
  const auto at = [loop, ref, cache](const TrajectoryRow &r) -> const TrackRowCache & {
    if (!(cache->t == r.t)) {
      cache->t = r.t;
      cache->reference = ref.at(r.t);
      cache->error = tracking_error(cache->reference, Pose{r.q[coord::X], r.q[coord::Y], r.q[coord::PSI]});
      if constexpr (Loop::kStepperDrive) {
        cache->theta_cmd = loop->drive().theta_cmd(r.t);
        cache->load_angle = loop->drive().motors().load_angle(cache->theta_cmd, r.q);
      }
    }
    return *cache;
  };
  if constexpr (Loop::kStepperDrive) { // the stepper drive (docs/files.md "drive" columns)
    const StepperPair *m = &loop->drive().motors();
    rec.add("theta_cmd_r", "rad", [at](const TrajectoryRow &r) { return at(r).theta_cmd[0]; });
    rec.add("theta_cmd_l", "rad", [at](const TrajectoryRow &r) { return at(r).theta_cmd[1]; });
    rec.add("load_angle_r", "rad", [at](const TrajectoryRow &r) { return at(r).load_angle[0]; });
    rec.add("load_angle_l", "rad", [at](const TrajectoryRow &r) { return at(r).load_angle[1]; });
    for (int i = 0; i < 2; ++i)
      rec.add(i == 0 ? "lost_steps_r" : "lost_steps_l", "1", [at, i](const TrajectoryRow &r) {
        const double delta = at(r).load_angle[i];
        return std::isnan(delta) ? delta : double(StepperMotor::lost_steps(delta));
      });
    if constexpr (Loop::kStates > 0) { // the currents as states (docs/model.md section 15): N K_m |i|
      const auto *d = &loop->drive();
      rec.add("torque_limit_r", "N m",
              [d](const TrajectoryRow &r) { return run::current_torque_limit(*d, r)[0]; });
      rec.add("torque_limit_l", "N m",
              [d](const TrajectoryRow &r) { return run::current_torque_limit(*d, r)[1]; });
      run::add_electrical_columns(rec, loop->drive());
    } else {
      rec.add("torque_limit_r", "N m", [m](const TrajectoryRow &r) { return m->torque_limit(r.qdot)[0]; });
      rec.add("torque_limit_l", "N m", [m](const TrajectoryRow &r) { return m->torque_limit(r.qdot)[1]; });
    }
  }
  rec.add("x_ref", "m", [at](const TrajectoryRow &r) { return at(r).reference.x; });
  rec.add("y_ref", "m", [at](const TrajectoryRow &r) { return at(r).reference.y; });
  rec.add("psi_ref", "rad", [at](const TrajectoryRow &r) { return at(r).reference.psi; });
  rec.add("e_x", "m", [at](const TrajectoryRow &r) { return at(r).error.x; });
  rec.add("e_y", "m", [at](const TrajectoryRow &r) { return at(r).error.y; });
  rec.add("e_psi", "rad", [at](const TrajectoryRow &r) { return at(r).error.psi; });
  rec.add("dtheta_cmd_r", "rad/s", [loop](const TrajectoryRow &r) { return loop->eta_cmd(r.t)[0]; });
  rec.add("dtheta_cmd_l", "rad/s", [loop](const TrajectoryRow &r) { return loop->eta_cmd(r.t)[1]; });
  rec.add("x_est", "m", [loop](const TrajectoryRow &) { return loop->estimate().pose.x; });
  rec.add("y_est", "m", [loop](const TrajectoryRow &) { return loop->estimate().pose.y; });
  rec.add("psi_est", "rad", [loop](const TrajectoryRow &) { return loop->estimate().pose.psi; });
  rec.add("sigma_est", "rad", [loop](const TrajectoryRow &) { return loop->estimate().sigma; });
  rec.add("limit_active", "1",
          [loop](const TrajectoryRow &) { return loop->command().rates.active() ? 1.0 : 0.0; });
}

/// Runs the loop of `runner` (whose simulator's input is the closed loop) over the rows of `tr`.
template <typename Runner>
TrackResult run_track(Runner &runner, const Model &robot, const run::Tracking &tr, double window_from,
                      run::RowSink &sink, const run::RunHooks &hooks) {
  const auto &loop = runner.simulator().input();
  using Loop = std::decay_t<decltype(loop)>;
  const run::OutputTimes times(tr.duration, tr.output_step);
  run::Recorder columns = run::standard_columns();
  add_track_columns(columns, &loop);
  run::SummaryBuilder summary(robot, "track", false);

  TrackResult result;
  TrackingReport &rep = result.tracking;
  double sum_p2 = 0.0, sum_h2 = 0.0, window_p2 = 0.0, window_h2 = 0.0;
  rep.window_from = std::isnan(window_from) ? 0.5 * tr.duration : window_from;
  // a stepper drive: the motors' report of `drive` (on the integrator's steps; lost steps at the rows)
  std::unique_ptr<run::StepperMonitor> steps;
  if constexpr (Loop::kStepperDrive) {
    steps = std::make_unique<run::StepperMonitor>([&loop](double t) { return loop.drive().theta_cmd(t); },
                                                  [&loop](double t) { return loop.drive().eta_cmd(t); },
                                                  loop.drive().motors());
    run::StepperMonitor *monitor = steps.get();
    runner.observe_steps([monitor](double ta, double tb, const Vector7<double> &q, const Vector2<double> &w) {
      monitor->add_step(ta, tb, q, w);
    });
  }
  // the currents as states: the electrical report of `drive`
  std::unique_ptr<run::ElectricalMonitor<typename Loop::DriveType>> electrical;
  if constexpr (Loop::kStates > 0)
    electrical = std::make_unique<run::ElectricalMonitor<typename Loop::DriveType>>(loop.drive());
  const tracking::Reference ref = loop.reference();
  double last_t = 0.0;
  Vector2<double> last_tau = Vector2<double>::Zero();
  const auto observe = [&](const TrajectoryRow &row) {
    const tracking::ReferenceState d = ref.at(row.t);
    const double ep = std::hypot(d.x - row.q[coord::X], d.y - row.q[coord::Y]);
    const double eh = std::fabs(tracking::wrap_to_half_open(d.psi - row.q[coord::PSI]));
    ++rep.rows;
    sum_p2 += ep * ep;
    sum_h2 += eh * eh;
    if (ep > rep.max_position_error || rep.rows == 1) {
      rep.max_position_error = ep;
      rep.max_position_time = row.t;
    }
    if (eh > rep.max_heading_error || rep.rows == 1) {
      rep.max_heading_error = eh;
      rep.max_heading_time = row.t;
    }
    rep.final_position_error = ep;
    rep.final_heading_error = eh;
    if (row.t >= rep.window_from) {
      ++rep.window_rows;
      window_p2 += ep * ep;
      window_h2 += eh * eh;
      rep.window_max_position_error = std::max(rep.window_max_position_error, ep);
      rep.window_max_heading_error = std::max(rep.window_max_heading_error, eh);
    }
    if constexpr (Loop::kStepperDrive) steps->add(row);
    if constexpr (Loop::kStates > 0) electrical->add(row);
    last_t = row.t;
    last_tau = row.tau;
  };
  result.run = run::run_rows(runner, times, columns, sink, summary, hooks, {observe});
  if (rep.rows > 0) {
    rep.rms_position_error = std::sqrt(sum_p2 / double(rep.rows));
    rep.rms_heading_error = std::sqrt(sum_h2 / double(rep.rows));
  }
  if (rep.window_rows > 0) {
    rep.window_rms_position_error = std::sqrt(window_p2 / double(rep.window_rows));
    rep.window_rms_heading_error = std::sqrt(window_h2 / double(rep.window_rows));
  } else { // a window after the last row: no figures, rather than zeros
    rep.window_rms_position_error = rep.window_max_position_error = std::numeric_limits<double>::quiet_NaN();
    rep.window_rms_heading_error = rep.window_max_heading_error = std::numeric_limits<double>::quiet_NaN();
  }
  const tracking::LoopTotalsTpl<double> &tot = loop.totals();
  rep.periods = tot.commands;
  rep.limited_periods = tot.limited_periods;
  rep.rate_limited = tot.rate_limited;
  rep.accel_limited = tot.accel_limited;
  if (rep.rows > 0 && tot.commands > 0 && !(tot.last_sample < last_t)) {
    // a sample on the last row: its command would act after the run, so it is not a period of it
    const tracking::LimitedRatesTpl<double> &last = loop.command().rates;
    --rep.periods;
    rep.limited_periods -= last.active() ? 1 : 0;
    rep.rate_limited -= last.rate_scale < 1.0 ? 1 : 0;
    rep.accel_limited -= last.accel_scale < 1.0 ? 1 : 0;
  }
  // the periods sampled, and the tail from the last sample to the last row with its torque
  rep.torque_sq =
      tot.torque_sq + (last_t > tot.last_sample ? (last_t - tot.last_sample) * last_tau.squaredNorm() : 0.0);
  if (steps) result.run.stepper = steps->result();
  if (electrical) result.run.electrical = electrical->result();
  return result;
}

/// The runner of either integrator on a closed loop.
template <typename Loop>
TrackResult track_with(const Model &robot, Loop loop, const run::Tracking &tr, const TrackOptions &opt,
                       run::RowSink &sink, const run::RunHooks &hooks) {
  Integration how;
  how.integrator = opt.integrator;
  how.rk = track_rk_options(opt.tolerances);
  how.ida = track_ida_options(opt.tolerances);
  return with_runner(robot, std::move(loop), tr.q0, tr.eta0, how, [&](auto &runner) {
    return run_track(runner, robot, tr, opt.window_from, sink, hooks);
  });
}

} // namespace detail

/// Builds the closed loop of `tr` (docs/model.md section 14) and calls `f(loop)` with it: a
/// tracking::StepperLoop for a stepper drive (the robot's motors, the step rate ramping when the
/// acceleration is limited), a tracking::TorqueLoop for a torque drive. The loop's reference views
/// tr's samples (tr must outlive what f does with it).
/// \throws std::invalid_argument when the robot has no stepper parameters for a stepper drive, or
///         for PoseSensing::Steps with a torque drive.
template <typename F>
auto with_closed_loop(const DriveModel &robot, const Model &controller, const run::Tracking &tr, F &&f) {
  const tracking::Reference ref = tr.reference();
  // the drive of the registry (tracking/drives.hpp) builds its loop
  return tracking::visit_choice(tr.drive, [&](const auto &drive) {
    using Drive = typename std::decay_t<decltype(drive)>::Drive;
    if constexpr (Drive::kSteps) {
      if (!robot.stepper().has_value())
        throw std::invalid_argument(
            "the stepper drive needs the robot's stepper motors: its parameter file has no "
            "stepper: section (docs/model.md section 13)");
    } else {
      if (tr.sensing.pose == tracking::PoseSensing::Steps)
        throw std::invalid_argument(
            "pose sensing 'steps' (the commanded step counts) needs the stepper drive");
    }
    if constexpr (Drive::kSteps) {
      // a robot whose drivers have dynamics (docs/model.md section 15): the currents as states
      if (robot.stepper()->driver != StepperDriver::Ideal) {
        const auto loop_with = [&](auto stepped) {
          using E = tracking::ElectricalStepRateDriveTpl<double, decltype(stepped)::value>;
          E d(StepperPair(robot), *robot.stepper(), std::isfinite(tr.controller.limits.max_accel));
          d.set_start_angles(Vector2<double>(tr.q0[coord::THETA_R], tr.q0[coord::THETA_L]));
          return f(tracking::ClosedLoopTpl<double, E>(controller, ref, tr.controller, tr.sensing, d));
        };
        if (robot.stepper()->microsteps > 0) return loop_with(std::true_type());
        return loop_with(std::false_type());
      }
    }
    return f(tracking::ClosedLoopTpl<double, Drive>(controller, ref, tr.controller, tr.sensing,
                                                    drive.make(robot, tr.controller)));
  });
}

/// Runs a tracking experiment (docs/model.md section 14): the robot `robot` driven by the closed loop
/// whose controller uses the model `controller` (the robot's own, or one that differs from it: the
/// robustness question), with the drive, sensing and reference of `tr`. Writes the standard
/// columns, the stepper columns (stepper drive), the tracking columns of docs/files.md and the
/// estimates into `sink`.
/// \throws OptionError for bad options; std::invalid_argument when the robot has no stepper
///         parameters for a stepper drive, for PoseSensing::Steps with a torque drive, or for
///         inputs the integrator refuses, all before anything reaches the sink; what the sink throws.
inline TrackResult track(const DriveModel &robot, const Model &controller, const run::Tracking &tr,
                         const TrackOptions &opt, run::RowSink &sink, const run::RunHooks &hooks = {}) {
  check(opt);
  return with_closed_loop(robot, controller, tr, [&](auto loop) {
    loop.set_external_controller(opt.external);
    return detail::track_with(robot, std::move(loop), tr, opt, sink, hooks);
  });
}

} // namespace commands
} // namespace ricimaf
