// ricimaf-sim simulate: torques in (scenario file), motion out (docs/files.md).
#include "commands.hpp"

#include "ricimaf/commands/simulate.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

void add_simulate(CLI::App &app, int &exit_code) {
  add_command(app, commands::simulate_command(), exit_code, [](const Invocation &a) {
    commands::SimulateOptions opt = checked_options([&] { return commands::simulate_options(a.values()); });
    const Model model(io::load_params_file(a.file("params")).robot);
    const io::Scenario scenario = io::load_scenario_file(a.input_file());
    opt.tolerances = a.run_tolerances(scenario.duration, scenario.output_step);
    return run_to_csv(a, "the simulation", [&](run::RowSink &sink, const run::RunHooks &hooks) {
      return commands::simulate(model, scenario, opt, sink, hooks);
    });
  });
}

} // namespace cli
} // namespace ricimaf
