// ricimaf-bench: the figures of docs/performance.md.
//
//   ricimaf-bench percall [--repeat N]
//   ricimaf-bench simulate --params FILE --scenario FILE [--rtol R] [--atol A]
//                          [--integrator ida|rk] [--repeat N] [--interpolate]
//   ricimaf-bench work-precision --params FILE --scenario FILE [--repeat N]
//   ricimaf-bench drive --params FILE --motion FILE [--rtol R] [--atol A] [--integrator ida|rk]
//                       [--repeat N]
//   ricimaf-bench track --params FILE --tracking FILE [--rtol R] [--atol A] [--integrator ida|rk]
//                       [--repeat N] [--exact-angles] [--ida-own-restart-step]
//   ricimaf-bench csv --params FILE (--scenario FILE | --motion FILE) [--laps N] [--integrator ida|rk]
//                     [--repeat N] [--dir DIR]
//
// Times are medians over N repeats of wall-clock time (std::chrono::steady_clock); percall also
// prints the fastest batch. No I/O in the timed part; the output rows (multipliers, loads) are
// still computed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <ricimaf/commands/drive.hpp>
#include <ricimaf/commands/track.hpp>
#include <ricimaf/ida/simulator.hpp>
#include <ricimaf/io/params_yaml.hpp>
#include <ricimaf/io/scenario_yaml.hpp>
#include <ricimaf/io/tracking_yaml.hpp>
#include <ricimaf/ricimaf.hpp>

#include "csv_bench.hpp"

using namespace ricimaf;
using Clock = std::chrono::steady_clock;

namespace {

// Keeps a value alive without letting the compiler see through it.
template <typename T>
inline void keep(const T &v) {
  asm volatile("" : : "g"(&v) : "memory");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// ns per call of f, median of `repeat` batches of `inner` calls.
/// Median and fastest batch [ns per call]. On a shared machine the noise only ever adds time, so
/// the fastest batch is the figure least disturbed by other jobs; the median is the typical one.
struct PerCall {
  double median_ns, fastest_ns;
};

template <typename F>
PerCall ns_per_call(F &&f, int repeat, int inner = 20000) {
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r) {
    const auto a = Clock::now();
    for (int i = 0; i < inner; ++i)
      f(i);
    const auto b = Clock::now();
    t.push_back(std::chrono::duration<double, std::nano>(b - a).count() / inner);
  }
  return {median(t), *std::min_element(t.begin(), t.end())};
}

template <typename S>
void percall(int repeat) {
  const ModelTpl<S> model;
  Vector7<S> q;
  q << S(0.1), S(0.2), S(0.3), S(1), S(2), S(0.25), S(3);
  volatile double jitter = 1e-9;
  const Vector2<S> eta(S(12), S(9)), tau(S(0.02), S(0.01)), etadot(S(3), S(-2));
  const Vector7<S> qd = coordinate_rates(model, q, eta);
  const DaeInitialTpl<S> init = dae_consistent_initial(model, q, eta, tau);
  const char *name = sizeof(S) == 4 ? "float" : "double";
  auto row = [&](const char *what, PerCall ns) {
    std::printf("| %-36s | %-6s | %8.1f | %8.1f |\n", what, name, ns.median_ns, ns.fastest_ns);
  };
  auto jq = [&](int i) {
    Vector7<S> qq = q;
    qq[coord::SIGMA] += S(jitter * i);
    return qq;
  };
  row("twist_from_wheel_rates",
      ns_per_call([&](int i) { keep(twist_from_wheel_rates(model, S(eta[0] + jitter * i), eta[1])); },
                  repeat));
  row("wheel_rates_from_twist",
      ns_per_call(
          [&](int i) {
            keep(wheel_rates_from_twist(model, TwistTpl<S>{S(0.4 + jitter * i), S(1)}));
          },
          repeat));
  row("integrate_arc (odometry step)",
      ns_per_call(
          [&](int i) {
            keep(integrate_arc(PoseTpl<S>{}, TwistTpl<S>{S(0.4), S(1 + jitter * i)}, S(0.01)));
          },
          repeat));
  row("constraint_matrix A(q)", ns_per_call([&](int i) { keep(constraint_matrix(model, jq(i))); }, repeat));
  row("null_space_basis S(q)", ns_per_call([&](int i) { keep(null_space_basis(model, jq(i))); }, repeat));
  row("caster rates (swivel + wheel)",
      ns_per_call(
          [&](int i) {
            const TwistTpl<S> tw{S(0.4), S(1)};
            const S sg = S(0.25 + jitter * i);
            keep(caster_swivel_rate(model, sg, tw) + caster_wheel_rate(model, sg, tw));
          },
          repeat));
  row("mass_matrix M(q)", ns_per_call([&](int i) { keep(mass_matrix(model, jq(i))); }, repeat));
  row("bias_forces c(q, qdot)", ns_per_call([&](int i) { keep(bias_forces(model, jq(i), qd)); }, repeat));
  row("forward_dynamics_kkt (12x12 LU)",
      ns_per_call([&](int i) { keep(forward_dynamics_kkt(model, jq(i), qd, tau)); }, repeat));
  row("reduced_dynamics",
      ns_per_call([&](int i) { keep(reduced_dynamics(model, S(0.25 + jitter * i), eta, tau)); }, repeat));
  row("reduced ODE right-hand side (9 states)", ns_per_call(
                                                    [&](int i) {
                                                      Eigen::Matrix<S, 9, 1> x;
                                                      x << jq(i), eta;
                                                      keep(reduced_ode_rate(model, x, tau));
                                                    },
                                                    repeat));
  row("inverse_dynamics",
      ns_per_call([&](int i) { keep(inverse_dynamics(model, S(0.25 + jitter * i), eta, etadot)); }, repeat));
  row("contact_loads",
      ns_per_call([&](int i) { keep(contact_loads(model, S(0.25 + jitter * i), init.y.template tail<5>())); },
                  repeat));
  row("dae_residual (19)", ns_per_call(
                               [&](int i) {
                                 DaeVector<S> y = init.y;
                                 y[coord::SIGMA] += S(jitter * i);
                                 keep(dae_residual(model, y, init.ydot, tau));
                               },
                               repeat));
  const StepperMotorTpl<S> motor(StepperTpl<S>{}, S(1));
  row("stepper wheel_torque (with T_0)",
      ns_per_call([&](int i) { keep(motor.wheel_torque(S(1.0 + jitter * i), S(0.99), S(12))); }, repeat));
  row("stepper wheel_torque, T_0 voltage-limited",
      ns_per_call([&](int i) { keep(motor.wheel_torque(S(1.0 + jitter * i), S(0.99), S(50))); }, repeat));
  row("stepper wheel_torque with its partials",
      ns_per_call(
          [&](int i) {
            S a, b, c;
            keep(motor.wheel_torque(S(1.0 + jitter * i), S(0.99), S(50), &a, &b, &c));
            keep(a + b + c);
          },
          repeat));
  DaeMatrix<S> J; // written in place, as into IDA's matrix
  row("dae_jacobian (19x19)", ns_per_call(
                                  [&](int i) {
                                    DaeVector<S> y = init.y;
                                    y[coord::SIGMA] += S(jitter * i);
                                    dae_jacobian_to(model, y, init.ydot, S(1000), S(0), J);
                                    keep(J);
                                  },
                                  repeat, 5000));
}

struct RunResult {
  double ms = 0;         ///< one run, or the median of run_median()'s runs
  double fastest_ms = 0; ///< run_median(): the fastest run (the least disturbed by other jobs)
  long steps = 0, residual_evals = 0, jacobian_evals = 0;
  Vector7<double> q_final = Vector7<double>::Zero();
  bool ok = true;
  std::string error;
};

// Advances `sim` through every output time, computing each row (and what `extra` adds of it);
// r.ok and r.error say whether it got through.
template <typename Sim, typename Failure, typename Extra>
double compute_rows(Sim &sim, const io::OutputTimes &times, RunResult &r, Failure &&failure, Extra &&extra) {
  double sink = 0;
  for (std::size_t k = 0; k < times.count(); ++k) {
    if (!sim.advance_to(times.time(k))) {
      r.ok = false;
      r.error = failure();
      break;
    }
    const TrajectoryRow row = sim.row();
    sink += row.loads.normal_r + extra(row);
  }
  return sink;
}

// One whole simulation: every output row computed (multipliers and loads), nothing written.
// interpolate: IDA's outputs interpolated instead of step ends (ida::Options::stop_at_outputs = false)
RunResult run_once(const Model &model, const io::Scenario &sc, const std::string &integrator, double rtol,
                   double atol, bool interpolate = false) {
  const TorqueProfile torque = sc.torque_profile();
  const io::OutputTimes times(sc.duration, sc.output_step);
  RunResult r;
  double sink = 0;
  const auto a = Clock::now();
  if (integrator == "ida") {
    ida::Options opt;
    opt.rtol = rtol;
    opt.atol = atol;
    opt.stop_at_outputs = !interpolate;
    ida::Simulator<> sim(model, torque, sc.q0, sc.eta0, 0.0, opt);
    sink = compute_rows(
        sim, times, r, [&] { return sim.error(); }, [](const TrajectoryRow &) { return 0.0; });
    r.q_final = sim.y().segment<7>(IQ);
    const ida::Stats st = sim.stats();
    r.steps = st.steps;
    r.residual_evals = st.residual_evals;
    r.jacobian_evals = st.jacobian_evals;
  } else {
    // dense output: free steps, rows from the continuous extension (as ricimaf-sim --integrator rk)
    ReducedSimulator sim(model, torque, sc.q0, sc.eta0, 0.0, RkOptionsTpl<double>{rtol, atol, 0, true});
    sink = compute_rows(
        sim, times, r, [&] { return std::string(rk_status_text(sim.status())); },
        [](const TrajectoryRow &) { return 0.0; });
    r.q_final = sim.q();
    r.steps = sim.stats().steps;
    r.residual_evals = sim.stats().rhs_evals;
  }
  const auto b = Clock::now();
  keep(sink);
  r.ms = std::chrono::duration<double, std::milli>(b - a).count();
  return r;
}

// One whole stepper drive (docs/model.md section 13): every output row computed (multipliers, loads,
// the commanded angles and load angles of the stepper columns), nothing written.
// With a current or voltage driver (docs/model.md section 15) the drive with the phase currents as
// states (commands::OwnedElectricalDrive), as ricimaf-sim drive runs it.
template <typename Drive>
RunResult run_drive_input(const DriveModel &model, const io::Motion &mo, const Drive &drive,
                          const std::string &integrator, double rtol, double atol);

RunResult run_drive_once(const DriveModel &model, const io::Motion &mo, const std::string &integrator,
                         double rtol, double atol) {
  if (model.stepper()->driver != StepperDriver::Ideal)
    return run_drive_input(
        model, mo,
        commands::OwnedElectricalDrive(StepperPair(model), *model.stepper(), mo.owned_wheel_rate_profile(),
                                       Vector2<double>(mo.q0[coord::THETA_R], mo.q0[coord::THETA_L])),
        integrator, rtol, atol);
  return run_drive_input(model, mo, commands::stepper_drive(model, mo), integrator, rtol, atol);
}

template <typename Drive>
RunResult run_drive_input(const DriveModel &model, const io::Motion &mo, const Drive &drive,
                          const std::string &integrator, double rtol, double atol) {
  const io::OutputTimes times(mo.duration, mo.output_step);
  RunResult r;
  double sink = 0;
  const Vector2<double> eta0 = drive.eta_cmd(0.0);
  auto rows = [&](auto &sim, auto failure) {
    sink = compute_rows(sim, times, r, failure, [&sim](const TrajectoryRow &row) {
      return sim.input().motors().load_angle(sim.input().theta_cmd(row.t), row.q)[0];
    });
  };
  const auto a = Clock::now();
  if (integrator == "ida") {
    ida::Options opt;
    opt.rtol = rtol;
    opt.atol = atol;
    ida::Simulator<Drive> sim(model, drive, mo.q0, eta0, 0.0, opt);
    rows(sim, [&] { return sim.error(); });
    r.q_final = sim.y().template segment<7>(IQ);
    r.steps = sim.stats().steps;
    r.residual_evals = sim.stats().residual_evals;
    r.jacobian_evals = sim.stats().jacobian_evals;
  } else {
    ReducedSimulatorTpl<double, Drive> sim(model, drive, mo.q0, eta0, 0.0,
                                           RkOptionsTpl<double>{rtol, atol, 0, false});
    rows(sim, [&] { return std::string(rk_status_text(sim.status())); });
    r.q_final = sim.q();
    r.steps = sim.stats().steps;
    r.residual_evals = sim.stats().rhs_evals;
  }
  const auto b = Clock::now();
  keep(sink);
  r.ms = std::chrono::duration<double, std::milli>(b - a).count();
  return r;
}

template <typename Run>
RunResult median_of(int repeat, Run &&run) {
  std::vector<double> t;
  RunResult last;
  for (int i = 0; i < repeat; ++i) {
    last = run();
    t.push_back(last.ms);
  }
  last.ms = median(t);
  last.fastest_ms = *std::min_element(t.begin(), t.end());
  return last;
}

RunResult run_median(const Model &model, const io::Scenario &sc, const std::string &integrator, double rtol,
                     double atol, int repeat, bool interpolate = false) {
  return median_of(repeat, [&] { return run_once(model, sc, integrator, rtol, atol, interpolate); });
}

double position_error(const RunResult &a, const RunResult &ref) {
  return std::hypot(a.q_final[coord::X] - ref.q_final[coord::X], a.q_final[coord::Y] - ref.q_final[coord::Y]);
}

/// One closed-loop run of a tracking file (ricimaf-sim track's loop, its integrator options):
/// every output row computed (multipliers, loads), the tracking error over the rows, no I/O.
struct TrackRun {
  double ms = 0, fastest_ms = 0;
  long steps = 0, restarts = 0, rebuilds = 0, samples = 0;
  double max_error_late = 0; ///< largest |p_d - p| over the second half of the run [m]
  double final_error = 0;    ///< |p_d - p| on the last row [m]
  Vector7<double> q_final = Vector7<double>::Zero();
  bool ok = true;
  std::string error;
};

template <typename Sim, typename Loop>
void rows_of(Sim &sim, const Loop &loop, const io::Tracking &tr, TrackRun &r) {
  const io::OutputTimes times(tr.duration, tr.output_step);
  const tracking::Reference ref = loop.reference();
  double sink = 0;
  for (std::size_t k = 0; k < times.count(); ++k) {
    if (!sim.advance_to(times.time(k))) {
      r.ok = false;
      return;
    }
    const TrajectoryRow row = sim.row();
    sink += row.loads.normal_r;
    const tracking::ReferenceState d = ref.at(row.t);
    const double e = std::hypot(d.x - row.q[0], d.y - row.q[1]);
    if (row.t >= tr.duration / 2) r.max_error_late = std::max(r.max_error_late, e);
    r.final_error = e;
    r.q_final = row.q;
  }
  keep(sink);
}

TrackRun track_once(const DriveModel &robot, const Model &controller, const io::Tracking &tr,
                    const std::string &integrator, double rtol, double atol, bool estimate_restart = true,
                    bool rebuild = true) {
  commands::Tolerances tol;
  tol.rtol = rtol;
  tol.atol = atol;
  TrackRun r;
  const auto a = Clock::now();
  commands::with_closed_loop(robot, controller, tr, [&](auto loop) {
    using Loop = decltype(loop);
    if (integrator == "ida") {
      ida::Options opt = commands::track_ida_options(tol);
      opt.estimate_restart_step = estimate_restart;
      opt.rebuild_history_at_events = rebuild;
      ida::Simulator<Loop> sim(robot, loop, tr.q0, tr.eta0, 0.0, opt);
      rows_of(sim, sim.input(), tr, r);
      if (!r.ok) r.error = sim.error();
      r.steps = sim.stats().steps;
      r.restarts = sim.stats().restarts;
      r.rebuilds = sim.stats().history_rebuilds;
      r.samples = sim.input().totals().commands;
    } else {
      ReducedSimulatorTpl<double, Loop> sim(robot, loop, tr.q0, tr.eta0, 0.0,
                                            commands::track_rk_options(tol));
      rows_of(sim, sim.input(), tr, r);
      if (!r.ok) r.error = rk_status_text(sim.status());
      r.steps = sim.stats().steps;
      r.samples = sim.input().totals().commands;
    }
    return 0;
  });
  r.ms = std::chrono::duration<double, std::milli>(Clock::now() - a).count();
  return r;
}

} // namespace

int main(int argc, char **argv) {
  CLI::App app{"ricimaf-bench: per-call costs and whole-simulation timings of ricimaf"};
  app.require_subcommand(1);
  int repeat = 15;
  std::string params_file, scenario_file, motion_file, integrator = "ida";
  double rtol = 1e-8, atol = 1e-10;
  auto *pc = app.add_subcommand("percall", "ns per call of the core functions, float and double");
  pc->add_option("--repeat", repeat, "batches (median)");
  auto *sim = app.add_subcommand("simulate", "integrate a scenario N times; print median time and work");
  auto *wp = app.add_subcommand("work-precision", "both integrators at rtol 1e-4 .. 1e-10 (atol = rtol/100)");
  for (auto *s : {sim, wp}) {
    s->add_option("--params", params_file, "parameter file")->required()->check(CLI::ExistingFile);
    s->add_option("--scenario", scenario_file, "scenario file")->required()->check(CLI::ExistingFile);
    s->add_option("--repeat", repeat, "runs (median)");
  }
  auto *drv =
      app.add_subcommand("drive", "run a motion as the steppers' command N times; median time and work");
  drv->add_option("--params", params_file, "parameter file with a stepper: section")
      ->required()
      ->check(CLI::ExistingFile);
  drv->add_option("--motion", motion_file, "motion file (the step-rate command)")
      ->required()
      ->check(CLI::ExistingFile);
  drv->add_option("--repeat", repeat, "runs (median)");
  for (auto *s : {sim, drv}) {
    s->add_option("--rtol", rtol, "relative tolerance");
    s->add_option("--atol", atol, "absolute tolerance");
    s->add_option("--integrator", integrator, "ida or rk")->check(CLI::IsMember({"ida", "rk"}));
  }
  bool interpolate = false;
  sim->add_flag(
      "--interpolate", interpolate,
      "ida: outputs interpolated from IDA's polynomial instead of step ends (as ricimaf-sim --interpolate)");
  auto *trk = app.add_subcommand("track", "run a tracking file's closed loop N times (ricimaf-sim track's "
                                          "integrator settings); print median time, work and tracking error");
  std::string tracking_file;
  trk->add_option("--params", params_file, "parameter file")->required()->check(CLI::ExistingFile);
  trk->add_option("--tracking", tracking_file, "tracking file")->required()->check(CLI::ExistingFile);
  trk->add_option("--repeat", repeat, "runs (median)");
  trk->add_option("--rtol", rtol, "relative tolerance");
  trk->add_option("--atol", atol, "absolute tolerance");
  trk->add_option("--integrator", integrator, "ida or rk")->check(CLI::IsMember({"ida", "rk"}));
  bool exact_angles = false, ida_own_restart = false, ida_restart = false;
  trk->add_flag(
      "--exact-angles", exact_angles,
      "the odometry reads exact angles (encoder_counts 0), so that runs can be compared to their tolerance");
  trk->add_flag("--ida-own-restart-step", ida_own_restart,
                "ida: IDA's own first step after a restart instead of ricimaf-sim track's estimate");
  trk->add_flag("--ida-restart", ida_restart,
                "ida: restart at every sample of a torque drive instead of rebuilding the step history "
                "(ida::Options::rebuild_history_at_events = false)");
  ricimaf_bench::CsvBenchArgs csv_args;
  auto *csv =
      app.add_subcommand("csv", "a long run writing ricimaf-sim's CSV to a file and to a pipe, with 2, 1 "
                                "and no writer threads; median wall and CPU time");
  csv->add_option("--params", csv_args.params_file, "parameter file")->required()->check(CLI::ExistingFile);
  auto *csv_sc = csv->add_option("--scenario", csv_args.scenario_file, "scenario file (simulate)")
                     ->check(CLI::ExistingFile);
  csv->add_option("--motion", csv_args.motion_file,
                  "motion file (drive; the parameters need a stepper: section)")
      ->check(CLI::ExistingFile)
      ->excludes(csv_sc);
  csv->add_option("--laps", csv_args.laps, "the input's profile repeated N times: a run N times as long")
      ->capture_default_str();
  csv->add_option("--integrator", csv_args.integrator, "ida or rk")
      ->check(CLI::IsMember({"ida", "rk"}))
      ->capture_default_str();
  csv->add_option("--repeat", csv_args.repeat, "runs of each mode (median)")->capture_default_str();
  csv->add_option("--dir", csv_args.dir, "directory of the output file")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  repeat = std::max(repeat, 1);

  if (csv->parsed()) {
    if (csv_args.scenario_file.empty() == csv_args.motion_file.empty()) {
      std::fprintf(stderr, "ricimaf-bench csv: give --scenario or --motion\n");
      return 2;
    }
    try {
      return ricimaf_bench::csv_bench(csv_args);
    } catch (const std::exception &e) {
      std::fprintf(stderr, "ricimaf-bench: %s\n", e.what());
      return 2;
    }
  }

  if (pc->parsed()) {
    std::printf("| function | scalar | ns/call, median | ns/call, fastest batch |\n|---|---|---|---|\n");
    percall<double>(repeat);
    percall<float>(repeat);
    return 0;
  }
  if (drv->parsed()) {
    try {
      const DriveModel model(io::load_params_file(params_file));
      const io::Motion mo = io::load_motion_file(motion_file);
      if (!model.stepper().has_value()) throw std::invalid_argument(params_file + ": no stepper: section");
      const RunResult best = run_drive_once(model, mo, "rk", 1e-12, 1e-14);
      const RunResult r =
          median_of(repeat, [&] { return run_drive_once(model, mo, integrator, rtol, atol); });
      if (!r.ok) {
        std::fprintf(stderr, "ricimaf-bench: solver failed: %s\n", r.error.c_str());
        return 1;
      }
      std::printf("integration_ms_median: %.4f\nsteps: %ld\nresidual_evals: %ld\njacobian_evals: %ld\n"
                  "final_position_error_m: %.3e\nintegration_ms_fastest: %.4f\n",
                  r.ms, r.steps, r.residual_evals, r.jacobian_evals, position_error(r, best), r.fastest_ms);
      return 0;
    } catch (const std::exception &e) {
      std::fprintf(stderr, "ricimaf-bench: %s\n", e.what());
      return 2;
    }
  }
  if (trk->parsed()) {
    try {
      const DriveModel robot(io::load_params_file(params_file));
      io::Tracking tr = io::load_tracking_file(tracking_file);
      if (exact_angles) tr.sensing.counts_per_rev = 0;
      const Model controller = tr.controller_params_file.empty()
                                   ? Model(robot)
                                   : Model(io::load_params_file(tr.controller_params_file).robot);
      // the reference run: the core's integrator at rtol 1e-11 (with encoder counts the runs depend
      // discontinuously on the state where a count flips, so the two agree to about a count:
      // --exact-angles for comparisons at the tolerance)
      const TrackRun best = track_once(robot, controller, tr, "rk", 1e-11, 1e-13);
      std::vector<double> t;
      TrackRun r;
      for (int i = 0; i < repeat; ++i) {
        r = track_once(robot, controller, tr, integrator, rtol, atol, !ida_own_restart, !ida_restart);
        if (!r.ok) {
          std::fprintf(stderr, "ricimaf-bench: solver failed: %s\n", r.error.c_str());
          return 1;
        }
        t.push_back(r.ms);
      }
      std::printf("integration_ms_median: %.4f\nintegration_ms_fastest: %.4f\nsteps: %ld\nrestarts: %ld\n"
                  "history_rebuilds: %ld\nsamples: %ld\nsteps_per_sample: "
                  "%.2f\nmax_tracking_error_second_half_m: %.3e\n"
                  "final_tracking_error_m: %.3e\nfinal_position_difference_to_rk_1e-11_m: %.3e\n",
                  median(t), *std::min_element(t.begin(), t.end()), r.steps, r.restarts, r.rebuilds,
                  r.samples, double(r.steps) / double(std::max(1L, r.samples)), r.max_error_late,
                  r.final_error, std::hypot(r.q_final[0] - best.q_final[0], r.q_final[1] - best.q_final[1]));
    } catch (const std::exception &e) {
      std::fprintf(stderr, "ricimaf-bench: %s\n", e.what());
      return 2;
    }
    return 0;
  }
  try {
    const Model model(io::load_params_file(params_file).robot);
    const io::Scenario sc = io::load_scenario_file(scenario_file);
    // the most accurate run: the rk path at rtol 1e-12
    const RunResult best = run_once(model, sc, "rk", 1e-12, 1e-14);
    if (sim->parsed()) {
      const RunResult r = run_median(model, sc, integrator, rtol, atol, repeat, interpolate);
      if (!r.ok) {
        std::fprintf(stderr, "ricimaf-bench: solver failed: %s\n", r.error.c_str());
        return 1;
      }
      std::printf("integration_ms_median: %.4f\nsteps: %ld\nresidual_evals: %ld\njacobian_evals: %ld\n"
                  "final_position_error_m: %.3e\nintegration_ms_fastest: %.4f\n",
                  r.ms, r.steps, r.residual_evals, r.jacobian_evals, position_error(r, best), r.fastest_ms);
      return 0;
    }
    std::printf("| integrator | rtol | time [ms] | steps | rhs/residual evals | Jacobian evals | final "
                "position error [m] | final heading error [rad] |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    struct Path {
      const char *integrator, *label;
      bool interpolate;
    };
    for (const Path &path :
         {Path{"ida", "ida", false}, Path{"ida", "ida --interpolate", true}, Path{"rk", "rk", false}})
      for (double rt : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
        const char *integ = path.label;
        const RunResult r = run_median(model, sc, path.integrator, rt, rt / 100, repeat, path.interpolate);
        if (!r.ok) {
          std::printf("| %s | %.0e | failed: %s |||||\n", integ, rt, r.error.c_str());
          continue;
        }
        std::printf("| %s | %.0e | %.3f | %ld | %ld | %ld | %.2e | %.2e |\n", integ, rt, r.ms, r.steps,
                    r.residual_evals, r.jacobian_evals, position_error(r, best),
                    std::abs(r.q_final[coord::PSI] - best.q_final[coord::PSI]));
      }
  } catch (const std::exception &e) {
    std::fprintf(stderr, "ricimaf-bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
