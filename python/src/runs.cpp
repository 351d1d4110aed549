// The commands of ricimaf/commands/ (simulate, inverse, drive, track) run from Python: a *job* is a command
// with its model, input and options copied into C++ values (prepared while the GIL is held); executing it
// touches no Python object, so it runs with the GIL released, alone (execute) or with others on a pool of
// threads (execute_all). Its rows go into a ColumnSink, a column-major buffer sized at begin() for the
// planned rows, which NumPy then views without a copy.
//
// Adding a command: a prepare_<command> function below that checks the options and
// captures the call in a Job, and its entry in ricimaf/_commands.py.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "ricimaf/commands/bounds.hpp"
#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/commands/simulate.hpp"
#include "ricimaf/commands/track.hpp"
#include "ricimaf/io/csv.hpp"
#include "ricimaf/run/loop.hpp"

#include "common.hpp"

namespace ricimaf_py {
namespace {

using ricimaf::run::ColumnInfo;
using ricimaf::run::RowSink;
using ricimaf::run::RunHooks;
using ricimaf::run::RunResult;

// --- Ctrl-C --------------------------------------------------------------------------------------
// Python's SIGINT handler only sets a flag that the interpreter checks between bytecodes, and a run
// holds no bytecode: it checks itself, between two rows, at most every kSignalCheck, on the main
// thread (the only one Python runs signal handlers on), with the GIL taken for the check. A signal
// seen there stops every run of the process (g_stop: the native pool's other workers and the
// threads pool's), between two rows; Python then raises ricimaf.Interrupted with the rows so far.

/// Set by a signal seen in a run, or by _stop_runs(); cleared by _clear_stop() when a call starts.
std::atomic<bool> g_stop{false};
/// The thread that imported the module: Python's main thread.
std::thread::id g_main_thread;
/// How often the main thread's run looks for a signal: 20 GIL round trips a second at most.
constexpr std::chrono::milliseconds kSignalCheck{50};

/// The hooks of a run from Python: stop on g_stop, and on the main thread look for a signal.
RunHooks interrupt_hooks() {
  RunHooks h;
  h.cancelled = [last = std::chrono::steady_clock::time_point()]() mutable {
    if (g_stop.load(std::memory_order_relaxed)) return true;
    if (std::this_thread::get_id() != g_main_thread) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < kSignalCheck) return false;
    last = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    PyErr_Clear(); // the handler's KeyboardInterrupt: raised as ricimaf.Interrupted, with the rows
    g_stop.store(true);
    return true;
  };
  return h;
}

/// The rows of a run, column by column: column j is data[j * capacity .. j * capacity + rows).
struct ColumnTable {
  std::vector<std::string> names, units;
  std::unique_ptr<double[]> data;
  std::size_t capacity = 0, rows = 0;
};

/// A RowSink into a ColumnTable: the buffer is allocated once, at begin(), for the rows the run
/// plans (not zeroed: every entry handed out is written first); a run that delivers more rows than
/// it planned (none does) gets the buffer doubled. A run that plans more output than ricimaf-sim
/// allows (commands::kMaxOutputBytes of CSV) is refused there, as the command line refuses it.
class ColumnSink : public RowSink {
public:
  void begin(const std::vector<ColumnInfo> &columns, std::size_t planned_rows) override {
    std::size_t header = 0;
    for (const auto &c : columns)
      header += c.name.size() + (header > 0 ? 1 : 0);
    const std::string excess = ricimaf::commands::planned_output_excess(
        header, columns.size(), ricimaf::io::csv_row_chars(columns.size()), planned_rows);
    if (!excess.empty()) throw std::invalid_argument(excess);
    table_ = std::make_unique<ColumnTable>();
    for (const auto &c : columns) {
      table_->names.push_back(c.name);
      table_->units.push_back(c.unit);
    }
    reserve(std::max<std::size_t>(planned_rows, 1));
  }
  void row(const double *values) override {
    ColumnTable &t = *table_;
    if (t.rows == t.capacity) reserve(2 * t.capacity);
    const std::size_t n = t.names.size(), cap = t.capacity, r = t.rows;
    double *d = t.data.get();
    for (std::size_t j = 0; j < n; ++j)
      d[j * cap + r] = values[j];
    ++t.rows;
  }
  void finish() override {}
  std::unique_ptr<ColumnTable> take() { return std::move(table_); }

private:
  void reserve(std::size_t capacity) {
    ColumnTable &t = *table_;
    const std::size_t n = t.names.size();
    std::unique_ptr<double[]> grown(new double[std::max<std::size_t>(n, 1) * capacity]);
    for (std::size_t j = 0; j < n; ++j)
      std::copy(t.data.get() + j * t.capacity, t.data.get() + j * t.capacity + t.rows,
                grown.get() + j * capacity);
    t.data = std::move(grown);
    t.capacity = capacity;
  }
  std::unique_ptr<ColumnTable> table_;
};

/// A sink that keeps nothing (benchmarks: the command's own cost).
class DiscardSink : public RowSink {
public:
  void begin(const std::vector<ColumnInfo> &, std::size_t) override {}
  void row(const double *) override {}
  void finish() override {}
};

/// What a job's run gives besides its rows: the run's result, and for `track` its tracking figures.
struct Ran {
  Ran() = default;
  Ran(RunResult r) : run(std::move(r)) {} // NOLINT: every command but track gives just this
  Ran(RunResult r, const ricimaf::commands::TrackingReport &t) : run(std::move(r)), tracking(t) {}
  RunResult run;
  std::optional<ricimaf::commands::TrackingReport> tracking;
};

/// A command ready to run: everything it needs as C++ values, and the default step budget in
/// force (0: max_steps was given) with the run's duration and control period, for the message of a
/// run that uses it up.
struct Job {
  std::string command;
  std::function<Ran(RowSink &, const RunHooks &)> body;
  long default_budget = 0;
  double duration = 0.0, period = 0.0;
};

/// What executing a job gave: the rows and the run's result, or the error that stopped it
/// before it started (kind: the Python exception's name).
struct Outcome {
  bool started = false; ///< false: the pool stopped (Ctrl-C) before this job began
  std::string command;
  std::unique_ptr<ColumnTable> table;
  Ran result;
  std::string error_kind, error_message;
};

Outcome execute_job(const Job &job) noexcept {
  Outcome o;
  o.started = true;
  o.command = job.command;
  try {
    ColumnSink sink;
    o.result = job.body(sink, interrupt_hooks());
    o.table = sink.take();
    o.result.run.error +=
        ricimaf::commands::step_budget_hint(o.result.run.error, job.default_budget, job.duration, job.period,
                                            "max_steps=N raises it, max_steps=0 removes it");
  } catch (const std::invalid_argument &e) { // options, or inputs the integrator refuses
    o.error_kind = "ValueError";
    o.error_message = e.what();
  } catch (const std::bad_alloc &) {
    o.error_kind = "MemoryError";
    o.error_message = "out of memory for the rows of the run";
  } catch (const std::exception &e) {
    o.error_kind = "RuntimeError";
    o.error_message = e.what();
  } catch (...) {
    o.error_kind = "RuntimeError";
    o.error_message = "unknown C++ exception";
  }
  return o;
}

py::dict contact_dict(const ricimaf::run::ContactSummary &c) {
  py::dict d;
  d["name"] = c.name;
  d["slipped"] = c.slipped;
  d["first_slip"] = c.first_slip;
  d["max_grip"] = c.max_grip;
  d["max_grip_time"] = c.max_grip_time;
  d["lifted_rows"] = c.lifted_rows;
  d["lift_spans"] = c.lift_spans;
  d["first_lift"] = c.first_lift;
  d["first_lift_last"] = c.first_lift_last;
  return d;
}

py::dict summary_dict(const ricimaf::run::RunSummary &s) {
  py::dict d;
  d["command"] = s.command;
  d["rows"] = s.rows;
  d["t_end"] = s.t_end;
  d["steps"] = s.steps;
  d["max_constraint_residual"] = s.max_constraint_residual;
  d["max_holonomic_drift"] = s.max_holonomic_drift;
  d["max_power_error"] = s.has_power_balance ? py::object(py::float_(s.max_power_error)) : py::none();
  d["max_power"] = s.has_power_balance ? py::object(py::float_(s.max_power)) : py::none();
  d["mu"] = s.mu;
  py::list contacts;
  for (const auto &c : s.contacts)
    contacts.append(contact_dict(c));
  d["contacts"] = contacts;
  d["indeterminate_rows"] = s.indeterminate_rows;
  d["first_indeterminate"] = s.first_indeterminate;
  return d;
}

py::dict stepper_dict(const ricimaf::run::StepperReport &s) {
  py::list motors;
  for (const auto &m : s.motors) {
    py::dict d;
    d["name"] = m.name;
    d["slipped"] = m.slipped;
    d["first_slip"] = m.slipped ? py::object(py::float_(m.first_slip)) : py::none();
    d["lost_steps"] = m.lost_steps;
    d["max_abs_load_angle"] = m.max_abs_load_angle;
    d["max_abs_load_angle_time"] = m.max_abs_load_angle_time;
    d["min_torque_margin"] = m.min_torque_margin;
    d["min_torque_margin_time"] = m.min_torque_margin_time;
    motors.append(d);
  }
  return py::dict(py::arg("motors") = motors);
}

py::dict torque_need_dict(const ricimaf::run::TorqueNeedReport &s) {
  py::list motors;
  for (const auto &m : s.motors) {
    py::dict d;
    d["name"] = m.name;
    d["rows_over"] = m.rows_over;
    d["first_over"] = m.first_over;
    d["rows_sudden"] = m.rows_sudden;
    d["first_sudden"] = m.first_sudden;
    d["rows_low"] = m.rows_low;
    d["first_low"] = m.first_low;
    d["min_margin"] = m.min_margin;
    d["min_margin_time"] = m.min_margin_time;
    motors.append(d);
  }
  return py::dict(py::arg("motors") = motors);
}

py::dict tracking_dict(const ricimaf::commands::TrackingReport &t) {
  py::dict d;
  d["rows"] = t.rows;
  d["rms_position_error"] = t.rms_position_error;
  d["max_position_error"] = t.max_position_error;
  d["max_position_time"] = t.max_position_time;
  d["rms_heading_error"] = t.rms_heading_error;
  d["max_heading_error"] = t.max_heading_error;
  d["max_heading_time"] = t.max_heading_time;
  d["final_position_error"] = t.final_position_error;
  d["final_heading_error"] = t.final_heading_error;
  d["periods"] = t.periods;
  d["limited_periods"] = t.limited_periods;
  d["rate_limited"] = t.rate_limited;
  d["accel_limited"] = t.accel_limited;
  d["torque_sq"] = t.torque_sq;
  return d;
}

/// The summary of a run with the command's own reports (stepper, torque need, tracking) and the
/// text ricimaf-sim prints on standard error (result_text, then track's tracking line).
py::dict result_dict(const Ran &ran) {
  const RunResult &r = ran.run;
  py::dict d = summary_dict(r.summary);
  d["stepper"] = r.stepper ? py::object(stepper_dict(*r.stepper)) : py::none();
  d["torque_need"] = r.torque_need ? py::object(torque_need_dict(*r.torque_need)) : py::none();
  d["tracking"] = ran.tracking ? py::object(tracking_dict(*ran.tracking)) : py::none();
  std::string text = ricimaf::run::result_text(r);
  if (ran.tracking) text += "\n" + ricimaf::commands::tracking_text(*ran.tracking);
  d["text"] = text;
  d["interrupted"] = r.status == ricimaf::run::RunStatus::Cancelled;
  return d;
}

/// The outcome as Python values: (command, names, units, values, summary, ok, error, error_kind,
/// error_message). values is a (rows, columns) float64 view of the column buffer (each column
/// contiguous), owned by a capsule: no copy. With an error_kind nothing ran; None for a job the
/// pool never started (stopped by Ctrl-C first).
py::object to_python(Outcome &&o) {
  if (!o.started) return py::none();
  if (!o.error_kind.empty())
    return py::make_tuple(o.command, py::none(), py::none(), py::none(), py::none(), false, py::none(),
                          o.error_kind, o.error_message);
  ColumnTable *t = o.table.release();
  // The column names and units as Python tuples, made once per column set (every simulate run has
  // the same 29 columns): the result's name index is then shared too (ricimaf/_results.py).
  static std::vector<std::pair<std::vector<std::string>, py::tuple>> *names_cache =
      new std::vector<std::pair<std::vector<std::string>, py::tuple>>();
  const auto tuple_of = [](const std::vector<std::string> &strings) {
    for (const auto &entry : *names_cache)
      if (entry.first == strings) return entry.second;
    py::tuple tuple(strings.size());
    for (std::size_t k = 0; k < strings.size(); ++k)
      tuple[k] = py::str(strings[k]);
    if (names_cache->size() < 64) names_cache->emplace_back(strings, tuple);
    return tuple;
  };
  py::capsule owner(t, [](void *p) { delete static_cast<ColumnTable *>(p); });
  const auto cols = py::ssize_t(t->names.size());
  const auto rows = py::ssize_t(t->rows);
  const auto stride = py::ssize_t(sizeof(double));
  py::array_t<double> values({rows, cols}, {stride, stride * py::ssize_t(t->capacity)}, t->data.get(), owner);
  const bool ok = o.result.run.ok();
  return py::make_tuple(o.command, tuple_of(t->names), tuple_of(t->units), values, result_dict(o.result), ok,
                        ok ? py::none() : py::object(py::str(o.result.run.error)), py::none(), py::none());
}

/// The tolerances of a run of `duration` [s] with rows every `output_step` [s] and `samples`
/// control periods: max_steps as given, or (None) the default step budget of ricimaf-sim
/// (commands::default_step_budget), which `job` records for the message of a run that uses it up.
ricimaf::commands::Tolerances tolerances(double rtol, double atol, std::optional<long> max_steps, Job &job,
                                         double duration, double output_step, double period = 0.0) {
  ricimaf::commands::Tolerances t;
  t.rtol = rtol;
  t.atol = atol;
  t.max_steps = max_steps ? *max_steps : 0;
  if (!max_steps) {
    const double samples = period > 0.0 ? std::floor(duration / period) : 0.0;
    t.max_steps = ricimaf::commands::default_step_budget(
        duration, ricimaf::run::OutputTimes(duration, output_step).count(), samples);
    job.default_budget = t.max_steps;
    job.duration = duration;
    job.period = period;
  }
  return t;
}

ricimaf::commands::IntegratorKind integrator_kind(const std::string &integrator) {
  if (integrator == "ida") return ricimaf::commands::IntegratorKind::Ida;
  if (integrator == "rk") return ricimaf::commands::IntegratorKind::Rk;
  throw ricimaf::commands::OptionError("integrator", "'" + integrator + "'", "must be 'ida' or 'rk'");
}

Job prepare_simulate(const PyParams &p, std::shared_ptr<PyScenario> scenario, const std::string &integrator,
                     double rtol, double atol, std::optional<long> max_steps, double alpha, bool interpolate,
                     bool project) {
  if (!scenario) throw py::type_error("scenario is None");
  Job job{"simulate", {}};
  ricimaf::commands::SimulateOptions opt;
  opt.tolerances =
      tolerances(rtol, atol, max_steps, job, scenario->value.duration, scenario->value.output_step);
  opt.integrator = integrator_kind(integrator);
  opt.alpha = alpha;
  opt.interpolate = interpolate;
  opt.project = project;
  ricimaf::commands::check(opt); // OptionError: ValueError now, before any run
  const ricimaf::Model model = p.model;
  job.body = [model, scenario, opt](RowSink &sink, const RunHooks &hooks) {
    return ricimaf::commands::simulate(model, scenario->value, opt, sink, hooks);
  };
  return job;
}

Job prepare_inverse(const PyParams &p, std::shared_ptr<PyMotion> motion, double rtol, double atol,
                    std::optional<long> max_steps) {
  if (!motion) throw py::type_error("motion is None");
  Job job{"inverse", {}};
  ricimaf::commands::InverseOptions opt;
  opt.tolerances = tolerances(rtol, atol, max_steps, job, motion->value.duration, motion->value.output_step);
  ricimaf::commands::check(opt.tolerances);
  const ricimaf::Model model = p.model;
  job.body = [model, motion, opt](RowSink &sink, const RunHooks &hooks) {
    return ricimaf::commands::inverse(model, motion->value, opt, sink, hooks);
  };
  return job;
}

Job prepare_drive(const PyParams &p, std::shared_ptr<PyMotion> motion, const std::string &integrator,
                  double rtol, double atol, std::optional<long> max_steps) {
  if (!motion) throw py::type_error("motion is None");
  Job job{"drive", {}};
  ricimaf::commands::DriveOptions opt;
  opt.tolerances = tolerances(rtol, atol, max_steps, job, motion->value.duration, motion->value.output_step);
  opt.integrator = integrator_kind(integrator);
  ricimaf::commands::check(opt.tolerances);
  ricimaf::commands::require_stepper(p.model, "drive"); // ValueError now, before any run
  const ricimaf::Model model = p.model;
  job.body = [model, motion, opt](RowSink &sink, const RunHooks &hooks) {
    return ricimaf::commands::drive(model, motion->value, opt, sink, hooks);
  };
  return job;
}

Job prepare_track(const PyParams &p, std::shared_ptr<PyTracking> tracking, const std::string &integrator,
                  double rtol, double atol, std::optional<long> max_steps) {
  if (!tracking) throw py::type_error("tracking is None");
  Job job{"track", {}};
  ricimaf::commands::TrackOptions opt;
  const ricimaf::run::Tracking &tr = tracking->value;
  opt.tolerances = tolerances(rtol, atol, max_steps, job, tr.duration, tr.output_step, tr.controller.period);
  opt.integrator = integrator_kind(integrator);
  ricimaf::commands::check(opt);
  const ricimaf::Model robot = p.model;
  job.body = [robot, tracking, opt](RowSink &sink, const RunHooks &hooks) {
    const ricimaf::Model &controller = tracking->controller ? tracking->controller->model : robot;
    ricimaf::commands::TrackResult r =
        ricimaf::commands::track(robot, controller, tracking->value, opt, sink, hooks);
    return Ran(std::move(r.run), r.tracking);
  };
  return job;
}

} // namespace

void bind_runs(py::module_ &m) {
  py::class_<Job>(m, "Job",
                  "A command with its model, input and options, ready to run (ricimaf._core.execute).")
      .def_property_readonly("command", [](const Job &j) { return j.command; });

  m.def("prepare_simulate", &prepare_simulate, py::arg("params"), py::arg("scenario"), py::arg("integrator"),
        py::arg("rtol"), py::arg("atol"), py::arg("max_steps"), py::arg("alpha"), py::arg("interpolate"),
        py::arg("project"),
        "A simulate job (the options checked now: ValueError naming the option). Use ricimaf.simulate.");
  m.def("prepare_inverse", &prepare_inverse, py::arg("params"), py::arg("motion"), py::arg("rtol"),
        py::arg("atol"), py::arg("max_steps"),
        "An inverse job (the options checked now). Use ricimaf.inverse.");

  m.def("prepare_drive", &prepare_drive, py::arg("params"), py::arg("motion"), py::arg("integrator"),
        py::arg("rtol"), py::arg("atol"), py::arg("max_steps"),
        "A drive job (the options and the stepper section checked now). Use ricimaf.drive.");

  m.def("prepare_track", &prepare_track, py::arg("params"), py::arg("tracking"), py::arg("integrator"),
        py::arg("rtol"), py::arg("atol"), py::arg("max_steps"),
        "A track job (the options checked now; a stepper drive without a stepper section is that run's "
        "ValueError). Use ricimaf.track.");

  m.def(
      "execute",
      [](const Job &job) {
        Outcome o;
        {
          py::gil_scoped_release nogil;
          o = execute_job(job);
        }
        return to_python(std::move(o));
      },
      py::arg("job"),
      "Runs a job with the GIL released; returns (command, names, units, values, summary, ok, error, "
      "error_kind, "
      "error_message).");

  m.def(
      "execute_all",
      [](const std::vector<const Job *> &jobs, long long workers) {
        if (workers < 1) throw py::value_error("workers = " + std::to_string(workers) + ": must be >= 1");
        // pybind11 passes a None item as a null pointer (the list keeps the Jobs alive meanwhile)
        for (std::size_t k = 0; k < jobs.size(); ++k)
          if (!jobs[k])
            throw py::type_error("jobs[" + std::to_string(k) + "] is None: every item must be a Job");
        std::vector<Outcome> outcomes(jobs.size());
        {
          py::gil_scoped_release nogil;
          std::atomic<std::size_t> next{0};
          // after a stop (Ctrl-C) no job starts; the ones running stop between two rows
          const auto work = [&] {
            for (std::size_t k = next++; k < jobs.size() && !g_stop.load(); k = next++)
              outcomes[k] = execute_job(*jobs[k]);
          };
          const std::size_t n = std::min<std::size_t>(std::size_t(workers), jobs.size());
          std::vector<std::thread> pool;
          try {
            for (std::size_t i = 1; i < n; ++i)
              pool.emplace_back(work);
          } catch (...) { // no more threads: the ones started and this one do the work
          }
          work();
          for (std::thread &t : pool)
            t.join();
        }
        py::list out;
        for (Outcome &o : outcomes)
          out.append(to_python(std::move(o)));
        return out;
      },
      py::arg("jobs"), py::arg("workers"),
      "Runs jobs on `workers` C++ threads (at most one a job) with the GIL released; the outcomes in input "
      "order (as execute), None for a job not started because Ctrl-C stopped the pool.");

  g_main_thread = std::this_thread::get_id();
  m.def(
      "_clear_stop", [] { g_stop.store(false); },
      "Forgets an earlier stop (Ctrl-C): called when a run or a sweep starts.");
  m.def(
      "_stop_runs", [] { g_stop.store(true); },
      "Stops every run in progress between two rows (the threads pool after Ctrl-C).");
  m.def(
      "_stopped", [] { return g_stop.load(); }, "Whether a stop (Ctrl-C) happened since _clear_stop().");

  m.def(
      "_time_job",
      [](const Job &job, int repeat, bool keep_rows, bool retain) {
        std::vector<double> seconds;
        std::vector<std::unique_ptr<ColumnTable>> kept; // retain: every run's rows, as a sweep keeps them
        py::gil_scoped_release nogil;
        for (int i = 0; i < repeat; ++i) {
          const auto a = std::chrono::steady_clock::now();
          if (keep_rows) {
            ColumnSink sink;
            job.body(sink, {});
            if (retain) kept.push_back(sink.take());
          } else {
            DiscardSink sink;
            job.body(sink, {});
          }
          seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
        }
        return seconds;
      },
      py::arg("job"), py::arg("repeat"), py::arg("keep_rows"), py::arg("retain") = false,
      "Benchmarks: the wall time [s] of each of `repeat` runs of the job in C++ alone, the rows kept in a "
      "column buffer or discarded; retain: every run's buffer kept to the end (fresh memory for each run, as "
      "in a sweep keeps its results) rather than freed and reused.");
}

} // namespace ricimaf_py
