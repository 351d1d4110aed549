// ricimaf-bench csv: what the writer threads of ricimaf-sim's CSV sink (src/cli/csv_sink.hpp) gain.
// A long run (the input's profile repeated --laps times) through the library command into the
// CLI's own CsvSink, writing to a file and to a pipe read by another process, with two writer
// threads (ricimaf-sim's choice on two or more cores), one, and none (each 64-row chunk formatted
// and written by the thread that integrates). The modes are interleaved, run by run; wall time
// (steady_clock), the process's CPU time (all its threads) and the integrating thread's own CPU
// time (its critical path: on an idle machine with a core per thread the run cannot end sooner)
// from the sink's construction to its finish(), median (and fastest wall) of --repeat runs.
// docs/performance.md has the figures.
#pragma once

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <ricimaf/commands/drive.hpp>
#include <ricimaf/commands/simulate.hpp>
#include <ricimaf/io/params_yaml.hpp>
#include <ricimaf/io/scenario_yaml.hpp>

#include "../src/cli/csv_sink.hpp"

namespace ricimaf_bench {

struct CsvBenchArgs {
  std::string params_file, scenario_file, motion_file, integrator = "rk", dir = "/tmp";
  int laps = 10, repeat = 11;
};

/// `bps` (a profile over [0, duration]) repeated `laps` times: lap k shifted by k duration, a
/// breakpoint dropped where it would not come after the one before (lap k's t = 0 at lap k-1's end).
inline std::vector<ricimaf::Breakpoint> repeated(const std::vector<ricimaf::Breakpoint> &bps, double duration,
                                                 int laps) {
  std::vector<ricimaf::Breakpoint> out;
  for (int k = 0; k < laps; ++k)
    for (ricimaf::Breakpoint b : bps) {
      b.t += k * duration;
      if (out.empty() || b.t > out.back().t) out.push_back(b);
    }
  return out;
}

/// CPU time [s] of the whole process (all its threads) or of the calling thread.
inline double cpu_seconds(clockid_t clock = CLOCK_PROCESS_CPUTIME_ID) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct CsvTiming {
  std::vector<double> wall_ms, cpu_ms, run_thread_ms;
  long rows = 0;
};

/// One run into a CsvSink on `path` with `writers` threads; appends its times to `timing`.
template <typename Run>
void csv_run(const std::string &path, int writers, Run &&run, CsvTiming &timing) {
  const double c0 = cpu_seconds(), t0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
  const auto w0 = std::chrono::steady_clock::now();
  ricimaf::cli::CsvSink sink(path, writers);
  const ricimaf::run::RunResult r = run(sink);
  sink.finish();
  const double wall =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
  const double cpu = 1e3 * (cpu_seconds() - c0), own = 1e3 * (cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - t0);
  if (!r.ok()) throw std::runtime_error("the run failed: " + r.error);
  timing.wall_ms.push_back(wall);
  timing.cpu_ms.push_back(cpu);
  timing.run_thread_ms.push_back(own);
  timing.rows = sink.rows_written();
}

/// The same, into a pipe whose reading end another process drains (as `ricimaf-sim ... | reader`).
template <typename Run>
void csv_run_pipe(int writers, Run &&run, CsvTiming &timing) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe() failed");
  const pid_t child = ::fork();
  if (child < 0) throw std::runtime_error("fork() failed");
  if (child == 0) {
    ::close(fds[1]);
    static char buffer[1 << 16];
    while (::read(fds[0], buffer, sizeof buffer) > 0) {
    }
    ::_exit(0);
  }
  ::close(fds[0]);
  try {
    csv_run("/dev/fd/" + std::to_string(fds[1]), writers, run, timing);
  } catch (...) {
    ::close(fds[1]);
    ::waitpid(child, nullptr, 0);
    throw;
  }
  ::close(fds[1]);
  ::waitpid(child, nullptr, 0);
}

inline double median_ms(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

inline int csv_bench(const CsvBenchArgs &a) {
  using namespace ricimaf;
  std::signal(SIGPIPE, SIG_IGN); // as ricimaf-sim: a closed reader is EPIPE
  const DriveModel model(io::load_params_file(a.params_file));
  const int laps = std::max(a.laps, 1);
  commands::IntegratorKind kind =
      a.integrator == "ida" ? commands::IntegratorKind::Ida : commands::IntegratorKind::Rk;
  io::Scenario scenario;
  io::Motion motion;
  const bool drive = !a.motion_file.empty();
  double duration = 0.0;
  if (drive) {
    motion = io::load_motion_file(a.motion_file);
    motion.wheel_rates = repeated(motion.wheel_rates, motion.duration, laps);
    motion.duration *= laps;
    duration = motion.duration;
  } else {
    scenario = io::load_scenario_file(a.scenario_file);
    scenario.torque = repeated(scenario.torque, scenario.duration, laps);
    scenario.duration *= laps;
    duration = scenario.duration;
  }
  const auto run = [&](run::RowSink &sink) {
    if (drive) {
      commands::DriveOptions opt;
      opt.integrator = kind;
      return commands::drive(model, motion, opt, sink);
    }
    commands::SimulateOptions opt;
    opt.integrator = kind;
    return commands::simulate(model, scenario, opt, sink);
  };
  // the run alone, rows discarded: what the integration costs without any CSV
  struct Discard : run::RowSink {
    void begin(const std::vector<run::ColumnInfo> &, std::size_t) override {}
    void row(const double *) override {}
    void finish() override {}
  };
  std::vector<double> bare_wall, bare_cpu;
  const std::string file = a.dir + "/ricimaf-bench-csv.csv";
  const int modes[3] = {2, 1, 0};
  CsvTiming to_file[3], to_pipe[3];
  std::string first_text;
  for (int r = 0; r < std::max(a.repeat, 1); ++r) {
    {
      const double c0 = cpu_seconds();
      const auto w0 = std::chrono::steady_clock::now();
      Discard d;
      run(d);
      bare_wall.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count());
      bare_cpu.push_back(1e3 * (cpu_seconds() - c0));
    }
    for (int m = 0; m < 3; ++m) {
      csv_run(file, modes[m], run, to_file[m]);
      // every mode writes the same bytes (outside the timed part)
      std::ifstream in(file, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (m == 0 && r == 0) first_text = text;
      if (text != first_text)
        throw std::runtime_error("the CSV written with " + std::to_string(modes[m]) +
                                 " writer threads differs from the first run's");
      csv_run_pipe(modes[m], run, to_pipe[m]);
    }
  }
  std::remove(file.c_str());
  std::printf("%s %s, %d laps: %.0f s, %ld rows; median of %d runs, modes interleaved\n\n",
              drive ? "drive" : "simulate", a.integrator.c_str(), laps, duration, to_file[0].rows,
              std::max(a.repeat, 1));
  std::printf(
      "| output | writer | wall, median [ms] | wall, fastest [ms] | CPU, median [ms] | CPU of the run's "
      "thread, median [ms] |\n|---|---|---|---|---|---|\n");
  std::printf("| none (rows discarded) | - | %.1f | %.1f | %.1f | %.1f |\n", median_ms(bare_wall),
              *std::min_element(bare_wall.begin(), bare_wall.end()), median_ms(bare_cpu),
              median_ms(bare_cpu));
  const char *names[3] = {"2 writer threads", "1 writer thread", "none: whole chunks in the run's thread"};
  for (int o = 0; o < 2; ++o)
    for (int m = 0; m < 3; ++m) {
      const CsvTiming &t = o == 0 ? to_file[m] : to_pipe[m];
      std::printf("| %s | %s | %.1f | %.1f | %.1f | %.1f |\n", o == 0 ? "file" : "pipe", names[m],
                  median_ms(t.wall_ms), *std::min_element(t.wall_ms.begin(), t.wall_ms.end()),
                  median_ms(t.cpu_ms), median_ms(t.run_thread_ms));
    }
  return 0;
}

} // namespace ricimaf_bench
