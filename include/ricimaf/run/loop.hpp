/// \file loop.hpp
/// \brief The run loop every command shares: one row per output time, computed, recorded by the
///        columns of a Recorder, handed to a sink as it comes, and summarised. Part of
///        `ricimaf::run` (the host layer: core + the standard library).
///
/// A *runner* is what the loop drives: anything with
///
///     bool advance_to(double t);        // integrate to t; false on failure
///     std::string failure() const;      // why it failed (after advance_to returned false)
///     TrajectoryRow row() const;        // the physics at the time reached
///     long steps() const;               // integrator steps so far
///
/// and, for a report that must not depend on the rows, `void observe_steps(StepObserver)` (the
/// integrator's accepted steps: RkRunner here, the IDA runner of commands/)
/// (RkRunner and InverseRunner below; commands/ adds the IDA runner). A *sink* is where the rows
/// go: the CLI's CSV writer, a binding's arrays.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ricimaf/motion.hpp"
#include "ricimaf/run/electrical_report.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/output_times.hpp"
#include "ricimaf/run/recorder.hpp"
#include "ricimaf/run/stepper_report.hpp"
#include "ricimaf/run/summary.hpp"

namespace ricimaf {
namespace run {

/// Where the rows of a run go. begin() comes first (once the run's inputs have been accepted),
/// then one row() per output row, then finish(), also after a solver failure, so the rows
/// computed so far are kept. Any of them may throw (e.g. a write error); the run then ends.
class RowSink {
public:
  virtual ~RowSink() = default;
  /// The columns of every row to come and the number of rows planned.
  virtual void begin(const std::vector<ColumnInfo> &columns, std::size_t planned_rows) = 0;
  /// One row: columns.size() values in the order of the columns.
  virtual void row(const double *values) = 0;
  /// Every row handed over is delivered (written, flushed).
  virtual void finish() = 0;
};

/// Optional callbacks of a run.
struct RunHooks {
  /// After each row, with its time [s] and the run's duration [s] (a progress line).
  std::function<void(double t, double duration)> progress;
  /// Asked before the sink is begun and before each row: true stops the run there, between two
  /// rows (RunStatus::Cancelled), with the rows so far delivered (a signal handler's flag).
  std::function<bool()> cancelled;
};

/// How a run ended.
enum class RunStatus {
  Ok,            ///< every row computed
  SolverFailure, ///< the integrator failed; the rows before the failure were delivered
  Cancelled,     ///< RunHooks::cancelled said stop; the rows before it were delivered
};

/// The outcome of a run: its status, the failure text, the summary of the rows delivered, and
/// the reports of the commands that have one (empty otherwise).
struct RunResult {
  RunStatus status = RunStatus::Ok;            ///< how the run ended
  std::string error;                           ///< why the integrator failed (empty when Ok or Cancelled)
  RunSummary summary;                          ///< the figures of the rows delivered
  std::optional<StepperReport> stepper;        ///< `drive`: the motors' pole slips and margins
  std::optional<TorqueNeedReport> torque_need; ///< `inverse` with a stepper section
  std::optional<ElectricalReport>
      electrical;                 ///< `drive`, `track` with the currents as states (docs/model.md 15)
  std::vector<std::string> notes; ///< how the run differed from what was asked, and why
  /// Whether every row was computed.
  bool ok() const { return status == RunStatus::Ok; }
};

/// The one-line summary of a run with its reports (without the line end).
inline std::string result_text(const RunResult &r) {
  std::string s = summary_text(r.summary);
  if (r.stepper) s += stepper_report_text(*r.stepper);
  if (r.electrical) s += electrical_report_text(*r.electrical);
  if (r.torque_need) s += torque_need_text(*r.torque_need);
  return s;
}

/// Something that watches every row of a run (a command's own report: a stepper's lost steps, a
/// tracking error), called after the row is recorded.
using RowObserver = std::function<void(const TrajectoryRow &)>;

/// Runs `runner` over `times`: for each output time, advance, build the row, record it with
/// `columns` into `sink`, add it to `summary` and show it to each observer; hooks.progress after
/// each row. On a solver failure the rows so far are delivered (sink.finish()) and the result
/// says why. When hooks.cancelled says so, the run stops before the next row (the rows so far
/// delivered) or, before the first, without beginning the sink.
template <typename Runner>
RunResult run_rows(Runner &runner, const OutputTimes &times, const Recorder &columns, RowSink &sink,
                   SummaryBuilder &summary, const RunHooks &hooks = {},
                   const std::vector<RowObserver> &observers = {}) {
  RunResult result;
  if (hooks.cancelled && hooks.cancelled()) {
    result.status = RunStatus::Cancelled;
    result.summary = summary.result(runner.steps());
    return result;
  }
  sink.begin(columns.info(), times.count());
  std::vector<double> values(columns.size());
  const double duration = times.time(times.count() - 1);
  for (std::size_t k = 0; k < times.count(); ++k) {
    const double t = times.time(k);
    if (hooks.cancelled && hooks.cancelled()) {
      result.status = RunStatus::Cancelled;
      break;
    }
    if (!runner.advance_to(t)) {
      result.status = RunStatus::SolverFailure;
      result.error = runner.failure();
      break;
    }
    const TrajectoryRow row = runner.row();
    columns.record(row, values.data());
    sink.row(values.data());
    summary.add(row);
    for (const RowObserver &observe : observers)
      observe(row);
    if (hooks.progress) hooks.progress(t, duration);
  }
  sink.finish();
  result.summary = summary.result(runner.steps());
  return result;
}

/// What a runner reports of each accepted step of its integrator: the step's start and end times
/// [s], and at its end the coordinates q [m, rad] and the wheel rates (thetadot_r, thetadot_l)
/// [rad/s] (run/stepper_report.hpp's StepperMonitor times the pole slips on them).
using StepObserver = std::function<void(double t_start, double t_end, const Vector7<double> &q,
                                        const Vector2<double> &wheel_rates)>;

/// The text of a failed core integration at time t [s].
inline std::string rk_failure(double t, RkStatus status) {
  return "integration failure at t = " + summary_number(t) + " s: " + rk_status_text(status);
}

/// A runner on the core's reduced-ODE simulator (Dormand-Prince, ReducedSimulatorTpl).
template <typename Input>
class RkRunner {
public:
  /// The reduced-ODE simulator of the robot `model` under `input` from q0 [m, rad], eta0 [rad/s].
  RkRunner(const Model &model, Input input, const Vector7<double> &q0, const Vector2<double> &eta0,
           const RkOptionsTpl<double> &opt)
      : sim_(model, std::move(input), q0, eta0, 0.0, opt), max_steps_(opt.max_steps) {}
  RkRunner(const RkRunner &) = delete; // observe_steps() hands the integrator `this`
  RkRunner &operator=(const RkRunner &) = delete;
  /// Integrates to t [s]; false on a failure (the runner concept above).
  bool advance_to(double t) { return sim_.advance_to(t); }
  /// Reports every accepted step of the Dormand-Prince integrator (a step redone shorter at a sign
  /// change of a switching function is reported again from its start).
  void observe_steps(StepObserver observer) {
    observer_ = std::move(observer);
    sim_.observe_steps(observer_ ? &RkRunner::on_step : nullptr, this);
  }
  /// Why the last advance_to() failed.
  std::string failure() const {
    return rk_failure(sim_.time(), sim_.status()) + (max_steps_ > 0 && sim_.status() == RkStatus::MaxSteps
                                                         ? " (max_steps " + std::to_string(max_steps_) + ")"
                                                         : std::string());
  }
  /// The physics at the time reached.
  TrajectoryRow row() const { return sim_.row(); }
  /// The integrator's steps so far.
  long steps() const { return sim_.stats().steps; }
  /// The simulator.
  const ReducedSimulatorTpl<double, Input> &simulator() const { return sim_; }

private:
  static void on_step(void *self, double t_start, double t_end,
                      const typename ReducedSimulatorTpl<double, Input>::State &x) {
    // x = (q, eta, ...): the wheel rates are eta, after the 7 coordinates
    static_cast<RkRunner *>(self)->observer_(t_start, t_end, x.template head<7>(), x.template segment<2>(7));
  }

  ReducedSimulatorTpl<double, Input> sim_;
  long max_steps_;
  StepObserver observer_;
};

/// A runner on the motion integrator with the inverse dynamics at each row (docs/model.md section 11).
class InverseRunner {
public:
  /// The motion integrator of the wheel-rate profile `rates` [rad/s against s] from q0 [m, rad] (inverse
  /// dynamics at each row).
  InverseRunner(const Model &model, Profile rates, const Vector7<double> &q0, const RkOptionsTpl<double> &opt)
      : mi_(model, std::move(rates), q0, 0.0, opt), max_steps_(opt.max_steps) {}
  /// Integrates to t [s]; false on a failure (the runner concept above).
  bool advance_to(double t) {
    target_ = t;
    return mi_.advance_to(t);
  }
  /// Why the last advance_to() failed.
  std::string failure() const {
    return "integration failure at t = " + summary_number(mi_.time()) +
           " s while integrating to t = " + summary_number(target_) + " s: " + rk_status_text(mi_.status()) +
           (max_steps_ > 0 && mi_.status() == RkStatus::MaxSteps
                ? " (max_steps " + std::to_string(max_steps_) + ")"
                : std::string());
  }
  /// The physics at the time reached.
  TrajectoryRow row() const { return mi_.row(); }
  /// The integrator's steps so far.
  long steps() const { return mi_.stats().steps; }
  /// The motion integrator.
  const MotionIntegratorTpl<double, Profile> &integrator() const { return mi_; }

private:
  MotionIntegratorTpl<double, Profile> mi_;
  long max_steps_;
  double target_ = 0.0;
};

} // namespace run
} // namespace ricimaf
