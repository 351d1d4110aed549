// ricimaf-sim: the command line of INTERFACE.md.
//
//   ricimaf-sim simulate --params FILE --scenario FILE [--rtol R] [--atol A] [--output FILE]
//   ricimaf-sim inverse  --params FILE --motion FILE   [--rtol R] [--atol A] [--output FILE]
//
// Exit status: 0 success, 2 bad input (files, YAML, parameters, options), 1 solver failure (the
// rows computed before it are written and flushed first). Rows are written and flushed as they are
// computed; diagnostics go to standard error.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "ricimaf/ida/simulator.hpp"
#include "ricimaf/io/csv.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/motion.hpp"
#include "ricimaf/version.hpp"

#include "row_sink.hpp"
#include "run_report.hpp"

namespace {

using namespace ricimaf;

enum ExitCode : int { kOk = 0, kSolverFailure = 1, kBadInput = 2 };

/// A bad command-line option or input, reported with exit status 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Options shared by both subcommands.
struct Common {
  std::string params_file;
  std::string input_file; // scenario or motion
  std::string output_file;
  double rtol = 1e-8;
  double atol = 1e-10;
  long max_steps = 0;
  bool quiet = false;
};

void check_options(const Common &c) {
  if (!(std::isfinite(c.rtol) && c.rtol > 0.0))
    throw BadInput("--rtol " + cli::num(c.rtol) + ": the relative tolerance must be a finite number > 0");
  if (!(std::isfinite(c.atol) && c.atol > 0.0))
    throw BadInput("--atol " + cli::num(c.atol) + ": the absolute tolerance must be a finite number > 0");
  if (c.max_steps < 0) throw BadInput("--max-steps " + std::to_string(c.max_steps) + ": must be >= 1");
}

using cli::RowSink;

/// Progress on standard error, only when it is a terminal and not --quiet; at most 10 updates/s.
class Progress {
public:
  Progress(bool quiet, double duration) : on_(!quiet && isatty(STDERR_FILENO) != 0), duration_(duration) {}
  void update(double t) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    if (shown_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\r  t = %.4g / %.4g s (%3.0f%%)", t, duration_, 100.0 * t / duration_);
    std::fflush(stderr);
  }
  void clear() {
    if (on_ && shown_) std::fprintf(stderr, "\r%40s\r", "");
    shown_ = false;
  }

private:
  bool on_;
  double duration_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_;
};

/// The loop every command shares (INTERFACE.md): the header, one row per output time, streamed;
/// progress; the end-of-run summary. `advance(t)` integrates to t and returns "" or the failure
/// text; `make_row(t)` gives the row at t; `add_power(report, row)` adds the power-balance entry
/// (simulate) or nothing; `steps()` is the step count so far.
template <typename Advance, typename MakeRow, typename AddPower, typename Steps>
int stream_rows(const Common &c, const char *command, double duration, double output_step, double mu,
                RowSink &sink, Advance &&advance, MakeRow &&make_row_at, AddPower &&add_power,
                Steps &&steps) {
  sink.header();
  const io::OutputTimes times(duration, output_step);
  cli::RunReport report(mu);
  Progress progress(c.quiet, duration);
  for (std::size_t k = 0; k < times.count(); ++k) {
    const double t = times.time(k);
    const std::string failure = advance(t);
    if (!failure.empty()) {
      sink.finish(); // the rows before the failure are out before the message
      progress.clear();
      std::cerr << "ricimaf-sim: error: " << failure << "; " << report.rows() << " rows written\n";
      if (!c.quiet) std::cerr << report.summary(command, steps()) << '\n';
      return kSolverFailure;
    }
    const TrajectoryRow row = make_row_at(t);
    sink.row(row);
    report.add(row);
    add_power(report, row);
    progress.update(t);
  }
  sink.finish(); // every row written and flushed (a write error throws here)
  progress.clear();
  if (!c.quiet) std::cerr << report.summary(command, steps()) << '\n';
  return kOk;
}

/// Options of the core's Dormand-Prince integrator from the command line.
RkOptionsTpl<double> rk_options(const Common &c) {
  RkOptionsTpl<double> opt;
  opt.rtol = c.rtol;
  opt.atol = c.atol;
  opt.max_steps = c.max_steps;
  return opt;
}

/// The power-balance entry of a simulate row: dT/dt - (power in - power dissipated) [W].
void add_power_balance(const Model &model, cli::RunReport &report, const TrajectoryRow &row,
                       const Vector7<double> &qddot) {
  const double p_in = power_input(row.qdot, row.tau);
  report.add_power(
      kinetic_energy_rate(model, row.q, row.qdot, qddot) - (p_in - power_dissipated(model, row.qdot)), p_in);
}

// `simulate --integrator rk`: the reduced 9-state ODE with the core's Dormand-Prince pair; the
// multipliers at each row from the inverse dynamics (MODEL.md section 7).
int run_simulate_rk(const Common &c) {
  const Params params = io::load_params_file(c.params_file);
  const io::Scenario scenario = io::load_scenario_file(c.input_file);
  const Model model(params);
  const PiecewiseLinear torque = scenario.torque_profile();
  RkOptionsTpl<double> opt = rk_options(c);
  opt.dense_output = true; // free steps; rows from the 4th-order continuous extension
  ReducedSimulator sim(model, torque, scenario.q0, scenario.eta0, 0.0, opt);
  const std::unique_ptr<RowSink> sink_owner = RowSink::open<BadInput>(c.output_file);
  RowSink &sink = *sink_owner;
  return stream_rows(
      c, "simulate", scenario.duration, scenario.output_step, params.friction.ground_mu, sink,
      [&](double t) {
        return sim.advance_to(t) ? std::string()
                                 : "integration failure at t = " + cli::num(sim.time()) +
                                       " s: " + rk_status_text(sim.status());
      },
      [&](double) { return sim.row(); },
      [&](cli::RunReport &report, const TrajectoryRow &row) {
        const Vector2<double> eta = sim.eta();
        const Vector7<double> qddot =
            null_space_basis(model, row.q) * sim.etadot() + null_space_basis_dot(model, row.q, eta) * eta;
        add_power_balance(model, report, row, qddot);
      },
      [&] { return sim.stats().steps; });
}

int run_simulate_ida(const Common &c, double alpha, bool interpolate, bool no_projection) {
  if (!(std::isfinite(alpha) && alpha >= 0.0))
    throw BadInput("--alpha " + cli::num(alpha) +
                   ": the Baumgarte damping must be a finite number >= 0 (1/s)");
  const Params params = io::load_params_file(c.params_file);
  const io::Scenario scenario = io::load_scenario_file(c.input_file);
  const Model model(params);
  const PiecewiseLinear torque = scenario.torque_profile();
  ida::Options opt;
  opt.rtol = c.rtol;
  opt.atol = c.atol;
  opt.alpha = alpha;
  opt.max_steps = c.max_steps;
  opt.stop_at_outputs = !interpolate;
  opt.project = !no_projection;

  std::unique_ptr<ida::Simulator> sim;
  try {
    sim = std::make_unique<ida::Simulator>(model, torque, scenario.q0, scenario.eta0, 0.0, opt);
  } catch (const std::invalid_argument &e) {
    throw BadInput(std::string("cannot start the simulation: ") + e.what());
  } catch (const std::exception &e) {
    std::cerr << "ricimaf-sim: error: cannot set up the solver: " << e.what() << '\n';
    return kSolverFailure;
  }
  // the output is opened once everything that can refuse the inputs has accepted them
  const std::unique_ptr<RowSink> sink_owner = RowSink::open<BadInput>(c.output_file);
  RowSink &sink = *sink_owner;
  return stream_rows(
      c, "simulate", scenario.duration, scenario.output_step, params.friction.ground_mu, sink,
      [&](double t) { return sim->advance_to(t) ? std::string() : "solver failure: " + sim->error(); },
      [&](double t) {
        const DaeVector<double> &y = sim->y();
        return make_row(model, t, y.segment<7>(IQ), y.segment<7>(IV), sim->torque(),
                        Vector5<double>(y.segment<5>(ILAMBDA)));
      },
      [&](cli::RunReport &report, const TrajectoryRow &row) {
        add_power_balance(model, report, row, sim->ydot().segment<7>(IV));
      },
      [&] { return sim->stats().steps; });
}

int run_simulate(const Common &c, double alpha, const std::string &integrator, bool interpolate,
                 bool no_projection) {
  check_options(c);
  if (integrator == "rk") {
    if (alpha != 0.0)
      throw BadInput("--alpha applies to --integrator ida only (the rk path has no constraint drift)");
    if (interpolate || no_projection)
      throw BadInput(std::string(interpolate ? "--interpolate" : "--no-projection") +
                     " applies to --integrator ida only (the rk path always interpolates its dense output "
                     "and has no constraint drift)");
    return run_simulate_rk(c);
  }
  return run_simulate_ida(c, alpha, interpolate, no_projection);
}

int run_inverse(const Common &c) {
  check_options(c);
  const Params params = io::load_params_file(c.params_file);
  const io::Motion motion = io::load_motion_file(c.input_file);
  const Model model(params);
  const PiecewiseLinear rates = motion.wheel_rate_profile();
  MotionIntegrator integrator(model, rates, motion.q0, 0.0, rk_options(c));
  const std::unique_ptr<RowSink> sink_owner = RowSink::open<BadInput>(c.output_file);
  RowSink &sink = *sink_owner;
  return stream_rows(
      c, "inverse", motion.duration, motion.output_step, params.friction.ground_mu, sink,
      [&](double t) {
        if (integrator.advance_to(t)) return std::string();
        return "integration failure at t = " + cli::num(integrator.time()) +
               " s while integrating to t = " + cli::num(t) + " s: " + rk_status_text(integrator.status()) +
               (c.max_steps > 0 ? " (--max-steps " + std::to_string(c.max_steps) + ")" : std::string());
      },
      [&](double t) {
        // MODEL.md section 11: at a breakpoint time, the slope of the segment that starts there.
        const Vector7<double> &q = integrator.q();
        const Vector2<double> eta = rates.value(t), etadot = rates.slope(t);
        const InverseResult inv = inverse_dynamics(model, q, eta, etadot);
        return make_row(model, t, q, coordinate_rates(model, q, eta), inv.tau, inv.lambda);
      },
      [](cli::RunReport &, const TrajectoryRow &) {}, [&] { return integrator.stats().steps; });
}

void add_common(CLI::App &cmd, Common &c, const char *input_flag, const char *input_help) {
  cmd.add_option("--params", c.params_file, "parameter file (YAML, MODEL.md section 3 keys)")
      ->required()
      ->type_name("FILE");
  cmd.add_option(input_flag, c.input_file, input_help)->required()->type_name("FILE");
  cmd.add_option("--rtol", c.rtol, "relative tolerance of the integrator (> 0)")
      ->capture_default_str()
      ->type_name("R");
  cmd.add_option("--atol", c.atol, "absolute tolerance of the integrator (> 0)")
      ->capture_default_str()
      ->type_name("A");
  cmd.add_option("--output,-o", c.output_file, "write the CSV to FILE instead of standard output")
      ->type_name("FILE");
  cmd.add_option("--max-steps", c.max_steps,
                 "stop with a solver failure after N integrator steps (0: no cap)")
      ->type_name("N");
  cmd.add_flag("--quiet,-q", c.quiet, "no progress and no summary on standard error");
}

} // namespace

int main(int argc, char **argv) {
  CLI::App app{"ricimaf-sim: dynamics of the RICIMAF differential-drive robot with a caster.\n"
               "Writes the trajectory as CSV (INTERFACE.md columns) to standard output or --output.\n"
               "Exit status: 0 success, 1 solver failure, 2 bad input.",
               "ricimaf-sim"};
  app.set_version_flag("--version", "ricimaf-sim " RICIMAF_VERSION_STRING);
  app.require_subcommand(1);
  app.failure_message([](const CLI::App *, const CLI::Error &e) {
    return std::string("ricimaf-sim: error: ") + e.what() + "\nRun with --help for more information.\n";
  });

  Common sim_opts;
  double alpha = 0.0;
  CLI::App *simulate =
      app.add_subcommand("simulate", "forward dynamics: torques in (scenario file), motion out");
  add_common(*simulate, sim_opts, "--scenario",
             "scenario file (YAML: duration, output_step, initial, torque)");
  std::string integrator = "ida";
  bool interpolate = false, no_projection = false;
  simulate->add_flag("--interpolate", interpolate,
                     "ida: interpolate the rows between free steps instead of ending a step at every "
                     "output time (about 2x faster; rows less consistent, docs/ida.md)");
  simulate->add_flag("--no-projection", no_projection,
                     "ida: integrate the plain index-1 DAE, without projecting the velocities onto the "
                     "constraints after each step (A v then drifts; docs/ida.md)");
  simulate
      ->add_option(
          "--integrator", integrator,
          "ida: SUNDIALS IDA on the 19-unknown DAE (the reference path); rk: Dormand-Prince 5(4) on the "
          "reduced 9-state ODE (faster)")
      ->check(CLI::IsMember({"ida", "rk"}))
      ->capture_default_str();
  simulate->add_option("--alpha", alpha, "Baumgarte damping of the velocity constraint [1/s] (>= 0)")
      ->capture_default_str()
      ->type_name("A");

  Common inv_opts;
  CLI::App *inverse =
      app.add_subcommand("inverse", "inverse dynamics: commanded wheel rates in (motion file), torques out");
  add_common(*inverse, inv_opts, "--motion",
             "motion file (YAML: duration, output_step, initial, wheel_rates)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e); // prints help / version, or the error with a hint
    return code == 0 ? kOk : kBadInput;
  }

  try {
    if (simulate->parsed()) return run_simulate(sim_opts, alpha, integrator, interpolate, no_projection);
    return run_inverse(inv_opts);
  } catch (const io::InputError &e) {
    std::cerr << "ricimaf-sim: error: " << e.what() << '\n';
    return kBadInput;
  } catch (const BadInput &e) {
    std::cerr << "ricimaf-sim: error: " << e.what() << '\n';
    return kBadInput;
  } catch (const std::exception &e) {
    std::cerr << "ricimaf-sim: error: " << e.what() << '\n';
    return kSolverFailure;
  }
}
