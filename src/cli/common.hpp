// ricimaf-sim: what the subcommands share: exit codes, the bad-input error, the step budget,
// the signals that stop a run, the progress line and heartbeat, and the end-of-run report (the
// options from the commands' descriptions and the run sequence: command_line.hpp). Files,
// terminals, signals and exit codes live only in src/cli/; the commands themselves are library
// functions (ricimaf/commands/). The bounds and behaviours here are those of docs/reliability.md.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include "ricimaf/commands/bounds.hpp"
#include "ricimaf/commands/options.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/run/loop.hpp"
#include "ricimaf/run/output_times.hpp"

namespace ricimaf {
namespace cli {

/// Exit statuses (docs/files.md), and 128 + the signal number after SIGINT, SIGTERM or SIGHUP
/// (the process ends by the signal itself, so a shell reports 130, 143, 129), and kOutputClosed
/// when the reader of standard output or of a FIFO went away while SIGPIPE was ignored (with
/// SIGPIPE's default action the process ends by SIGPIPE: the same 141 to a shell).
enum ExitCode : int { kOk = 0, kSolverFailure = 1, kBadInput = 2, kOutputClosed = 128 + SIGPIPE };

/// A bad command-line option or input, reported with exit status 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Formats a number for messages (6 significant digits).
inline std::string num(double v) {
  return run::summary_number(v);
}

// --- the process's one run: signals, inputs, step budget, heartbeat ----------------------------

namespace detail {
/// The first of SIGINT, SIGTERM, SIGHUP received while rows may be in flight (0: none).
inline std::atomic<int> g_stop_signal{0};
/// Set once the output is open (CsvSink::begin): from then on a signal stops the run between two
/// rows instead of ending the process at once.
inline std::atomic<bool> g_rows_in_flight{false};

extern "C" inline void on_stop_signal(int sig) {
  // Nothing written yet, or a second signal: the signal's default action, now.
  if (!g_rows_in_flight.load() || g_stop_signal.load() != 0) {
    ::signal(sig, SIG_DFL);
    ::raise(sig); // delivered when this handler returns (the signal is blocked meanwhile)
    return;
  }
  g_stop_signal.store(sig);
}

inline const int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

/// The input files of the run that the output must not overwrite: (option, path) pairs whose
/// paths are read when the output is opened (an empty path: not given).
inline std::vector<std::pair<std::string, const std::string *>> &input_files() {
  static std::vector<std::pair<std::string, const std::string *>> files;
  return files;
}
inline std::vector<std::pair<std::string, std::string>> &extra_input_files() {
  static std::vector<std::pair<std::string, std::string>> files;
  return files;
}

/// The default step budget in force for this run (0: --max-steps was given, or none yet), and the
/// run's duration [s] and control period [s] (0: not `track`) for the message of a run that uses it up.
inline long g_default_step_budget = 0;
inline double g_budget_duration = 0.0, g_budget_period = 0.0;
/// Seconds between heartbeat lines on standard error when it is not a terminal (0: none).
inline double g_heartbeat_seconds = 60.0;
} // namespace detail

/// Installs the handlers of SIGINT, SIGTERM and SIGHUP (each unless it was ignored when the
/// program started, as under nohup or in a shell's background job: it stays ignored), and ignores
/// SIGXFSZ, so that a file-size limit is a write error (EFBIG) reported with the rows kept rather
/// than a kill in the middle of a row. SIGPIPE keeps its disposition (default: a closed reader
/// ends the process at once, quietly).
inline void install_signal_handlers() {
  for (int sig : detail::kStopSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    struct sigaction sa {};
    sa.sa_handler = detail::on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART; // a write or a wait in progress goes on; the loop checks the flag
    ::sigaction(sig, &sa, nullptr);
  }
  ::signal(SIGXFSZ, SIG_IGN);
}

/// The stop signal received (0: none).
inline int stop_signal() {
  return detail::g_stop_signal.load();
}

/// From now on a stop signal ends the run between two rows (the output is open).
inline void rows_in_flight() {
  detail::g_rows_in_flight.store(true);
}

/// Ends the process by the stop signal received, after everything is written: the signal's
/// default action, so that the parent sees how the process ended (a shell: 128 + the number;
/// a shell script stops at an interrupted command). Does nothing without a signal.
inline void end_by_stop_signal() {
  const int sig = stop_signal();
  if (sig == 0) return;
  std::cerr.flush();
  ::signal(sig, SIG_DFL);
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  ::pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
}

/// The name of a stop signal.
inline const char *signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : "a signal";
}

/// Blocks the stop signals in the calling thread while it lives (threads started meanwhile
/// inherit the mask), so that the handler runs in the main thread and the writer threads' system
/// calls are never interrupted.
class BlockStopSignals {
public:
  BlockStopSignals() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : detail::kStopSignals)
      sigaddset(&set, sig);
    ::pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~BlockStopSignals() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  BlockStopSignals(const BlockStopSignals &) = delete;
  BlockStopSignals &operator=(const BlockStopSignals &) = delete;

private:
  sigset_t old_;
};

/// Names an input file of the run (`what`: the option, "--params", or where a file named it) that
/// the output must not be. The input-file options of the descriptions are registered
/// already; a command whose input file names further files registers those.
inline void register_input_file(std::string what, std::string path) {
  detail::extra_input_files().emplace_back(std::move(what), std::move(path));
}

/// The input files of the run: (option or origin, path), the paths given.
inline std::vector<std::pair<std::string, std::string>> input_files() {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto &f : detail::input_files())
    if (!f.second->empty()) files.emplace_back(f.first, *f.second);
  for (const auto &f : detail::extra_input_files())
    files.push_back(f);
  return files;
}

// --- options -------------------------------------------------------------------------------

/// Adds --output (-o) to `cmd` (or the output option `flags` with `help`): a file name, never
/// empty (standard output when --output is not given).
inline CLI::Option *
add_output_option(CLI::App &cmd, std::string &path, const std::string &flags = "--output,-o",
                  const std::string &help = "write the CSV to FILE instead of standard output") {
  return cmd.add_option(flags, path, help)
      ->type_name("FILE")
      ->check(CLI::Validator(
          [](std::string &s) {
            return s.empty()
                       ? std::string("an empty file name; leave --output out to write to standard output")
                       : std::string();
          },
          "", "nonempty"));
}

/// The command-line spelling of a library option name: "max_steps" -> "--max-steps".
inline std::string flag_of(const std::string &option) {
  std::string f = "--" + option;
  for (char &ch : f)
    if (ch == '_') ch = '-';
  return f;
}

/// A commands::OptionError as the command line says it: "--rtol 0: ...".
inline BadInput bad_option(const commands::OptionError &e) {
  return BadInput(flag_of(e.option()) + " " + e.value() + ": " + e.allowed());
}

/// Loads a parameter file that must have a stepper: section (`drive`, `pullout`).
/// \throws io::InputError as the loader does, and BadInput naming the file when the section is missing.
inline DriveParams load_stepper_params(const std::string &path, const char *command) {
  const DriveParams p = io::load_params_file(path);
  if (!p.stepper.has_value())
    throw BadInput(
        path + ": no stepper: section; ricimaf-sim " + command +
        " needs one (docs/model.md section 13: rotor_teeth, holding_torque, rated_current, "
        "phase_resistance, phase_inductance, detent_torque, damping, run_current, supply_voltage)");
  return p;
}

// --- progress ------------------------------------------------------------------------------

/// The longest heartbeat period kept as one [s] (about 31.7 years): longer ones never come.
constexpr double kHeartbeatHorizon = 1e9;

/// Progress on standard error unless --quiet: on a terminal a line redrawn at most 10 times a
/// second; otherwise (a log file, a pipe) a heartbeat line every --heartbeat seconds (60 by
/// default) from a thread of its own, so that a run that is slow between two rows still shows its
/// last row and the time it has taken. hooks() also carry the stop signals (stop_signal()).
class Progress {
public:
  explicit Progress(bool quiet)
      : on_(!quiet && isatty(STDERR_FILENO) != 0),
        heartbeat_(!quiet && !on_ && detail::g_heartbeat_seconds > 0.0) {
    if (heartbeat_) {
      BlockStopSignals block;
      thread_ = std::thread([this] { heartbeat_loop(); });
    }
  }
  ~Progress() { clear(); }
  Progress(const Progress &) = delete;
  Progress &operator=(const Progress &) = delete;

  void update(double t, double duration) {
    rows_.fetch_add(1, std::memory_order_relaxed);
    t_.store(t, std::memory_order_relaxed);
    duration_.store(duration, std::memory_order_relaxed);
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\r  t = %.4g / %.4g s (%3.0f%%)", t, duration, 100.0 * t / duration);
    std::fflush(stderr);
  }
  /// Removes the terminal line and stops the heartbeat (before the report).
  void clear() {
    if (on_ && shown_) std::fprintf(stderr, "\r%40s\r", "");
    shown_ = false;
    if (thread_.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
      }
      wake_.notify_all();
      thread_.join();
    }
  }
  /// The hooks of a run: this line or heartbeat, and a stop signal as the cancellation.
  run::RunHooks hooks() {
    run::RunHooks h;
    if (on_ || heartbeat_) h.progress = [this](double t, double duration) { update(t, duration); };
    h.cancelled = [] { return stop_signal() != 0; };
    return h;
  }

private:
  void heartbeat_loop() {
    const auto start = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mutex_);
    // The period in the clock's integer ticks (nanoseconds, int64: 9.2e9 s at most) would overflow
    // from ~9.2e9 s on and wrap to a deadline in the past, a line at every turn of the loop. A
    // period beyond kHeartbeatHorizon is no heartbeat within any run: wait for the end only.
    if (detail::g_heartbeat_seconds > kHeartbeatHorizon) {
      wake_.wait(lock, [this] { return stop_; });
      return;
    }
    const auto every = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(detail::g_heartbeat_seconds));
    for (auto next = start + every;; next += every) {
      if (wake_.wait_until(lock, next, [this] { return stop_; })) return;
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const long rows = rows_.load(std::memory_order_relaxed);
      const double t = t_.load(std::memory_order_relaxed), d = duration_.load(std::memory_order_relaxed);
      char line[200];
      if (rows == 0)
        std::snprintf(line, sizeof line, "ricimaf-sim: running for %.3g s, no row yet\n", elapsed);
      else
        std::snprintf(line, sizeof line,
                      "ricimaf-sim: running for %.3g s: t = %.6g of %.6g s (%.1f%%), %ld rows\n", elapsed, t,
                      d, 100.0 * t / d, rows);
      std::fputs(line, stderr);
      std::fflush(stderr);
    }
  }

  bool on_, heartbeat_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_;
  std::atomic<long> rows_{0};
  std::atomic<double> t_{0.0}, duration_{0.0};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

// --- the report ----------------------------------------------------------------------------

/// Reports a finished run on standard error (a failure or the stop signal, then the summary
/// unless quiet) and returns its exit status (128 + the signal after a stop signal: main() then
/// ends the process by it, end_by_stop_signal()).
inline int report(const run::RunResult &result, Progress &progress, bool quiet) {
  progress.clear();
  const long rows = result.summary.rows;
  const std::string count = std::to_string(rows) + " rows"; // as the summary counts them
  const std::string span = rows > 0 ? " (to t = " + num(result.summary.t_end) + " s)" : std::string();
  if (result.status == run::RunStatus::SolverFailure) {
    const std::string hint = commands::step_budget_hint(result.error, detail::g_default_step_budget,
                                                        detail::g_budget_duration, detail::g_budget_period,
                                                        "--max-steps N raises it, --max-steps 0 removes it");
    std::cerr << "ricimaf-sim: error: " << result.error << hint << "; " << count << " written" << span
              << "\n";
  }
  if (const int sig = stop_signal()) {
    if (result.status == run::RunStatus::Cancelled)
      std::cerr << "ricimaf-sim: interrupted by " << signal_name(sig) << ": stopped after " << count << span
                << ", all written whole and flushed\n";
    else
      std::cerr << "ricimaf-sim: interrupted by " << signal_name(sig) << " at the end of the run: " << count
                << span << " written whole and flushed\n";
  }
  if (!quiet) {
    for (const std::string &note : result.notes)
      std::cerr << "ricimaf-sim: note: " << note << '\n';
    std::cerr << run::result_text(result) << '\n';
  }
  if (const int sig = stop_signal()) return 128 + sig;
  return result.ok() ? kOk : kSolverFailure;
}

} // namespace cli
} // namespace ricimaf
