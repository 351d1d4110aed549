// ricimaf-sim simulate: torques in (scenario file), motion out (INTERFACE.md).
#include "commands.hpp"

#include "ricimaf/commands/simulate.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

#include "common.hpp"
#include "csv_sink.hpp"

namespace ricimaf {
namespace cli {
namespace {

struct SimulateArgs {
  Common common;
  std::string integrator = "ida";
  double alpha = 0.0;
  bool interpolate = false, no_projection = false;
};

int run_simulate(const SimulateArgs &a) {
  commands::SimulateOptions opt;
  opt.tolerances = a.common.tolerances;
  opt.integrator = a.integrator == "rk" ? commands::IntegratorKind::Rk : commands::IntegratorKind::Ida;
  opt.alpha = a.alpha;
  opt.interpolate = a.interpolate;
  opt.project = !a.no_projection;
  try {
    commands::check(opt);
  } catch (const commands::OptionError &e) {
    throw bad_option(e);
  }
  const Model model(io::load_params_file(a.common.params_file).robot);
  const io::Scenario scenario = io::load_scenario_file(a.common.input_file);
  opt.tolerances = a.common.run_tolerances(scenario.duration, scenario.output_step);
  CsvSink sink(a.common.output_file);
  Progress progress(a.common.quiet);
  run::RunResult result;
  try {
    result = commands::simulate(model, scenario, opt, sink, progress.hooks());
  } catch (const std::invalid_argument &e) {
    throw BadInput(std::string("cannot start the simulation: ") + e.what());
  }
  return report(result, progress, a.common.quiet);
}

} // namespace

void add_simulate(CLI::App &app, int &exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App *cmd = app.add_subcommand("simulate", "forward dynamics: torques in (scenario file), motion out");
  add_common(*cmd, args->common, "--scenario",
             "scenario file (YAML: duration, output_step, initial, torque)");
  cmd->add_flag("--interpolate", args->interpolate,
                "ida: interpolate the rows between free steps instead of ending a step at every "
                "output time (about 2x faster; rows less consistent, docs/ida.md)");
  cmd->add_flag("--no-projection", args->no_projection,
                "ida: integrate the plain index-1 DAE, without projecting the velocities onto the "
                "constraints after each step (A v then drifts; docs/ida.md)");
  cmd->add_option("--integrator", args->integrator,
                  "ida: SUNDIALS IDA on the 19-unknown DAE (the reference path); rk: Dormand-Prince 5(4) on "
                  "the reduced 9-state ODE (faster)")
      ->check(CLI::IsMember({"ida", "rk"}))
      ->capture_default_str();
  cmd->add_option("--alpha", args->alpha, "Baumgarte damping of the velocity constraint [1/s] (0 to 1e6)")
      ->capture_default_str()
      ->type_name("A");
  cmd->callback([args, &exit_code] { exit_code = run_simulate(*args); });
}

} // namespace cli
} // namespace ricimaf
