// The commands of ricimaf/commands/ (simulate, inverse, drive, track) run from Python: a *job* is a command
// with its model, input and options copied into C++ values (prepared while the GIL is held); executing it
// touches no Python object, so it runs with the GIL released, alone (execute) or with others on a pool of
// threads (execute_all). Its rows go into a ColumnSink (a run::MemorySink), a column-major buffer sized at
// begin() for the planned rows, which NumPy then views without a copy.
//
// Adding a command: a prepare_<command> function below that turns the options' values (its
// description, ricimaf/commands/command.hpp) into its options, checks them and captures the call in
// a Job; its line in python_commands(); its public function in ricimaf/_commands.py.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "ricimaf/commands/bounds.hpp"
#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/commands/report.hpp"
#include "ricimaf/commands/simulate.hpp"
#include "ricimaf/commands/track.hpp"
#include "ricimaf/io/csv.hpp"
#include "ricimaf/run/loop.hpp"
#include "ricimaf/run/memory_sink.hpp"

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

using ricimaf::run::ColumnTable;

/// The run::MemorySink (ricimaf/run/memory_sink.hpp) of a Python run: a column-major buffer
/// allocated once, at begin(), for the rows the run plans, which NumPy then views without a copy.
/// A run that plans more output than ricimaf-sim allows (commands::kMaxOutputBytes of CSV) is
/// refused there, as the command line refuses it.
class ColumnSink : public ricimaf::run::MemorySink {
public:
  void begin(const std::vector<ColumnInfo> &columns, std::size_t planned_rows) override {
    std::size_t header = 0;
    for (const auto &c : columns)
      header += c.name.size() + (header > 0 ? 1 : 0);
    const std::string excess = ricimaf::commands::planned_output_excess(
        header, columns.size(), ricimaf::io::csv_row_chars(columns.size()), planned_rows);
    if (!excess.empty()) throw std::invalid_argument(excess);
    MemorySink::begin(columns, planned_rows);
  }
  /// The rows, moved out to the heap (a NumPy capsule owns them).
  std::unique_ptr<ColumnTable> take_table() { return std::make_unique<ColumnTable>(take()); }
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
    o.table = sink.take_table();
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

// --- the reports as Python values, field by field (ricimaf/commands/report.hpp) ---------------

/// The kind of a report field's value, as the Python dataclasses annotate it (report_fields()).
template <typename T>
const char *kind_of(const T &) {
  return std::is_same<T, bool>::value           ? "bool"
         : std::is_integral<T>::value           ? "int"
         : std::is_floating_point<T>::value     ? "float"
         : std::is_same<T, const char *>::value ? "str"
                                                : "?";
}
const char *kind_of(const std::optional<double> &) {
  return "Optional[float]";
}
template <typename T, std::size_t N>
const char *kind_of(const std::array<T, N> &) {
  return "tuple";
}

/// Any field, to tell a report (a type with for_each_field()) from a value.
struct AnyField {
  template <typename V>
  void operator()(const char *, const char *, const V &) const {}
};

/// A field's value as Python has it: bool, int, float, str.
template <typename T,
          typename = std::enable_if_t<std::is_arithmetic<T>::value || std::is_same<T, const char *>::value>>
py::object to_py(const T &v) {
  return py::cast(v);
}
/// An empty optional as None.
py::object to_py(const std::optional<double> &v) {
  return v ? py::object(py::float_(*v)) : py::none();
}
/// A report as a dict of its fields (for_each_field()).
template <typename Report>
auto to_py(const Report &report)
    -> decltype(ricimaf::commands::for_each_field(report, AnyField()), py::dict());
/// The two or three reports of an array (contacts, motors) as a list.
template <typename T, std::size_t N>
py::list to_py(const std::array<T, N> &items) {
  py::list list;
  for (const T &item : items)
    list.append(to_py(item));
  return list;
}
template <typename Report>
auto to_py(const Report &report)
    -> decltype(ricimaf::commands::for_each_field(report, AnyField()), py::dict()) {
  py::dict d;
  ricimaf::commands::for_each_field(
      report, [&d](const char *name, const char *, const auto &value) { d[name] = to_py(value); });
  return d;
}

/// The fields of a report as (name, unit, kind) tuples.
template <typename Report>
py::list fields_of(const Report &report = Report()) {
  py::list fields;
  ricimaf::commands::for_each_field(report, [&fields](const char *name, const char *unit, const auto &value) {
    fields.append(py::make_tuple(name, unit, kind_of(value)));
  });
  return fields;
}

/// The summary of a run with the command's own reports (stepper, torque need, tracking) and the
/// text ricimaf-sim prints on standard error (result_text, then track's tracking line).
py::dict result_dict(const Ran &ran) {
  const RunResult &r = ran.run;
  py::dict d = to_py(r.summary);
  d["stepper"] = r.stepper ? py::object(to_py(*r.stepper)) : py::none();
  d["torque_need"] = r.torque_need ? py::object(to_py(*r.torque_need)) : py::none();
  d["electrical"] = r.electrical ? py::object(to_py(*r.electrical)) : py::none();
  d["tracking"] = ran.tracking ? py::object(to_py(*ran.tracking)) : py::none();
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
  const auto cols = py::ssize_t(t->width());
  const auto rows = py::ssize_t(t->rows());
  const auto stride = py::ssize_t(sizeof(double));
  py::array_t<double> values({rows, cols}, {stride, stride * py::ssize_t(t->capacity())}, t->data(), owner);
  const bool ok = o.result.run.ok();
  return py::make_tuple(o.command, tuple_of(t->names()), tuple_of(t->units()), values, result_dict(o.result),
                        ok, ok ? py::none() : py::object(py::str(o.result.run.error)), py::none(),
                        py::none());
}

// --- the commands' descriptions and their jobs -------------------------------------------------

namespace cmd = ricimaf::commands;

/// A command's job from its parameters, its input (a Python object of the input's class) and its
/// options' values (command.hpp): the options checked, then the input.
using Prepare = Job (*)(const PyParams &, py::handle, const cmd::OptionValues &);

/// `input` as the input class T (a TypeError naming the input when it is None).
template <typename T>
std::shared_ptr<T> input_as(py::handle input, const std::string &name) {
  if (input.is_none()) throw py::type_error(name + " is None");
  return py::cast<std::shared_ptr<T>>(input);
}

/// What the default step budget of a run counts (commands::default_step_budget()): its duration
/// [s], its rows every output_step [s] and, for `track`, the control period [s] (0: none).
struct Span {
  double duration = 0.0, output_step = 0.0, period = 0.0;
};
Span span_of(const PyScenario &s) {
  return {s.value.duration, s.value.output_step, 0.0};
}
Span span_of(const PyMotion &m) {
  return {m.value.duration, m.value.output_step, 0.0};
}
Span span_of(const PyTracking &t) {
  return {t.value.duration, t.value.output_step, t.value.controller.period};
}

/// The other stops of the integrator that the budget counts as control periods: a motion's
/// microstep boundaries (commands::microstep_events(), as ricimaf-sim drive counts them).
double extra_events(const ricimaf::DriveModel &model, const PyMotion &m) {
  return cmd::microstep_events(model, m.value);
}
template <typename Input>
double extra_events(const ricimaf::DriveModel &, const Input &) {
  return 0.0;
}

/// The job of the command `info` that runs `command(model, input, opt, sink, hooks)` on the input
/// as its class Input (the options checked by the caller). max_steps not given (Python's None):
/// the default step budget of ricimaf-sim for this input (commands/bounds.hpp), which the job
/// keeps for the message of a run that uses it up.
template <typename Input, typename Options, typename Command>
Job make_job(const cmd::CommandInfo &info, const ricimaf::DriveModel &model, py::handle input,
             const cmd::OptionValues &v, Options opt, Command command) {
  const std::shared_ptr<Input> in = input_as<Input>(input, info.input);
  Job job{info.name, {}};
  if (!v.given("max_steps")) {
    const Span span = span_of(*in);
    const double samples =
        (span.period > 0.0 ? std::floor(span.duration / span.period) : 0.0) + extra_events(model, *in);
    opt.tolerances.max_steps = cmd::default_step_budget(
        span.duration, ricimaf::run::OutputTimes(span.duration, span.output_step).count(), samples);
    job.default_budget = opt.tolerances.max_steps;
    job.duration = span.duration;
    job.period = span.period;
  }
  job.body = [model, in, opt, command](RowSink &sink, const RunHooks &hooks) {
    return Ran(command(model, *in, opt, sink, hooks));
  };
  return job;
}

Job prepare_simulate(const PyParams &p, py::handle input, const cmd::OptionValues &v) {
  const cmd::SimulateOptions opt = cmd::simulate_options(v);
  cmd::check(opt); // OptionError: ValueError now, before any run
  return make_job<PyScenario>(
      cmd::simulate_command(), p.model, input, v, opt,
      [](const ricimaf::DriveModel &m, const PyScenario &s, const cmd::SimulateOptions &o, RowSink &sink,
         const RunHooks &hooks) { return cmd::simulate(m, s.value, o, sink, hooks); });
}

Job prepare_inverse(const PyParams &p, py::handle input, const cmd::OptionValues &v) {
  const cmd::InverseOptions opt = cmd::inverse_options(v);
  cmd::check(opt);
  return make_job<PyMotion>(cmd::inverse_command(), p.model, input, v, opt,
                            [](const ricimaf::DriveModel &m, const PyMotion &mo, const cmd::InverseOptions &o,
                               RowSink &sink,
                               const RunHooks &hooks) { return cmd::inverse(m, mo.value, o, sink, hooks); });
}

Job prepare_drive(const PyParams &p, py::handle input, const cmd::OptionValues &v) {
  const cmd::DriveOptions opt = cmd::drive_options(v);
  cmd::check(opt);
  cmd::require_stepper(p.model, "drive"); // ValueError now, before any run
  return make_job<PyMotion>(cmd::drive_command(), p.model, input, v, opt,
                            [](const ricimaf::DriveModel &m, const PyMotion &mo, const cmd::DriveOptions &o,
                               RowSink &sink,
                               const RunHooks &hooks) { return cmd::drive(m, mo.value, o, sink, hooks); });
}

Job prepare_track(const PyParams &p, py::handle input, const cmd::OptionValues &v) {
  const cmd::TrackOptions opt = cmd::track_options(v);
  cmd::check(opt);
  return make_job<PyTracking>(cmd::track_command(), p.model, input, v, opt,
                              [](const ricimaf::DriveModel &robot, const PyTracking &t,
                                 const cmd::TrackOptions &o, RowSink &sink, const RunHooks &hooks) {
                                const ricimaf::Model &controller = t.controller ? t.controller->model : robot;
                                cmd::TrackResult r = cmd::track(robot, controller, t.value, o, sink, hooks);
                                return Ran(std::move(r.run), r.tracking);
                              });
}

/// The commands Python runs: each one's description and job (adding a command: a line here).
struct PythonCommand {
  const cmd::CommandInfo &info;
  Prepare prepare;
};
const std::vector<PythonCommand> &python_commands() {
  static const std::vector<PythonCommand> commands{{cmd::simulate_command(), prepare_simulate},
                                                   {cmd::inverse_command(), prepare_inverse},
                                                   {cmd::drive_command(), prepare_drive},
                                                   {cmd::track_command(), prepare_track}};
  return commands;
}

/// The descriptions of all the commands (ricimaf/commands/), pullout too: the command line's
/// options too (scope "cli"), so that docs and tests see one list.
const std::vector<const cmd::CommandInfo *> &all_commands() {
  static const std::vector<const cmd::CommandInfo *> all{&cmd::simulate_command(), &cmd::inverse_command(),
                                                         &cmd::drive_command(), &cmd::pullout_command(),
                                                         &cmd::track_command()};
  return all;
}

/// The name of an option kind in the descriptions Python reads (in the order of cmd::OptionKind).
const char *kind_name(cmd::OptionKind k) {
  static const char *const names[] = {"input_file", "output_file", "choice", "real",
                                      "integer",    "count",       "flag"};
  return names[int(k)];
}

/// An option's default as a Python value of its kind (files, and an option whose default the run
/// computes: None).
py::object default_of(const cmd::OptionInfo &o) {
  if (o.run_default) return py::none();
  switch (o.kind) {
  case cmd::OptionKind::Real:
    return py::float_(o.default_value);
  case cmd::OptionKind::Integer:
  case cmd::OptionKind::Count:
    return py::int_(long(o.default_value));
  case cmd::OptionKind::Flag:
    return py::bool_(o.default_value != 0.0);
  case cmd::OptionKind::Choice:
    return py::str(o.default_text);
  default:
    return py::none();
  }
}

py::dict describe(const cmd::CommandInfo &info) {
  py::list options;
  for (const cmd::OptionInfo &o : info.options) {
    py::dict d;
    d["name"] = o.name;
    d["kind"] = kind_name(o.kind);
    d["scope"] = o.scope == cmd::OptionScope::Cli ? "cli" : "everywhere";
    d["flags"] = o.flags;
    d["unit"] = o.unit;
    d["help"] = o.help;
    d["default"] = default_of(o);
    d["min"] = o.min;
    d["max"] = o.max;
    d["choices"] = o.choices;
    d["negated"] = o.negated;
    d["show_default"] = o.show_default;
    options.append(d);
  }
  py::list reports;
  for (cmd::Report r : info.reports)
    reports.append(cmd::report_name(r));
  py::dict d;
  d["name"] = info.name;
  d["help"] = info.help;
  d["input"] = info.input;
  d["python"] = info.python;
  d["options"] = options;
  d["reports"] = reports;
  return d;
}

/// The job of `command` (ricimaf._core.prepare): the options by name (their kinds checked by
/// ricimaf/_commands.py) set over the description's defaults; None for an option whose default
/// the run computes (max_steps) is as good as not given.
Job prepare(const std::string &command, const PyParams &p, py::handle input, const py::dict &options) {
  for (const PythonCommand &c : python_commands()) {
    if (c.info.name != command) continue;
    cmd::OptionValues v(c.info);
    for (const auto &item : options) {
      const std::string name = py::str(item.first);
      const cmd::OptionInfo *o = nullptr;
      for (const cmd::OptionInfo &candidate : c.info.options)
        if (candidate.name == name && candidate.scope == cmd::OptionScope::Everywhere &&
            candidate.kind != cmd::OptionKind::InputFile)
          o = &candidate;
      if (!o) throw py::type_error(command + "() got an unexpected keyword argument '" + name + "'");
      if (o->run_default && item.second.is_none()) continue; // None: the run's own (the step budget)
      cmd::OptionValue &value = v.at(name);
      value.given = true;
      switch (o->kind) {
      case cmd::OptionKind::Real:
        value.real = py::cast<double>(item.second);
        break;
      case cmd::OptionKind::Integer:
        value.integer = py::cast<long>(item.second);
        break;
      case cmd::OptionKind::Count:
        value.count = py::cast<int>(item.second);
        break;
      case cmd::OptionKind::Flag:
        value.flag = py::cast<bool>(item.second);
        break;
      default:
        value.text = py::cast<std::string>(item.second);
        break;
      }
    }
    return c.prepare(p, input, v);
  }
  std::string names;
  for (const PythonCommand &c : python_commands())
    names += (names.empty() ? "" : ", ") + c.info.name;
  throw py::value_error("command = '" + command + "': the commands are " + names);
}

} // namespace

void bind_runs(py::module_ &m) {
  py::class_<Job>(m, "Job",
                  "A command with its model, input and options, ready to run (ricimaf._core.execute).")
      .def_property_readonly("command", [](const Job &j) { return j.command; });

  m.def("prepare", &prepare, py::arg("command"), py::arg("params"), py::arg("input"), py::arg("options"),
        "A job of `command` with its options by name (checked now: ValueError naming the option, TypeError "
        "for one the command does not have). Use ricimaf.simulate, ricimaf.inverse, ...");
  m.def(
      "commands",
      [] {
        py::dict d;
        for (const cmd::CommandInfo *info : all_commands())
          d[py::str(info->name)] = describe(*info);
        return d;
      },
      "The descriptions of the commands (ricimaf/commands/command.hpp): options with kind, default, bounds, "
      "unit, help and scope; the reports besides the base summary.");
  m.def(
      "report_fields",
      [] {
        py::dict d;
        d["summary"] = fields_of<ricimaf::run::RunSummary>();
        d["contact"] = fields_of<ricimaf::run::ContactSummary>();
        d["stepper"] = fields_of<ricimaf::run::StepperReport>();
        d["motor"] = fields_of<ricimaf::run::MotorReport>();
        d["torque_need"] = fields_of<ricimaf::run::TorqueNeedReport>();
        d["torque_need_motor"] = fields_of<ricimaf::run::TorqueNeedReport::Motor>();
        d["electrical"] = fields_of<ricimaf::run::ElectricalReport>();
        d["electrical_motor"] = fields_of<ricimaf::run::ElectricalMotorReport>();
        d["tracking"] = fields_of<cmd::TrackingReport>();
        return d;
      },
      "The fields (name, unit, kind) of each report of a run's summary (ricimaf/commands/report.hpp).");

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
            if (retain) kept.push_back(sink.take_table());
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
