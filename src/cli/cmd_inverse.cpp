// ricimaf-sim inverse: commanded wheel rates in (motion file), torques and floor forces out
// (docs/model.md section 11, docs/files.md).
#include "commands.hpp"

#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

void add_inverse(CLI::App &app, int &exit_code) {
  add_command(app, commands::inverse_command(), exit_code, [](const Invocation &a) {
    commands::InverseOptions opt = checked_options([&] { return commands::inverse_options(a.values()); });
    const DriveModel model(io::load_params_file(a.file("params")));
    const io::Motion motion = io::load_motion_file(a.input_file());
    opt.tolerances = a.run_tolerances(motion.duration, motion.output_step);
    return run_to_csv(a, nullptr, [&](run::RowSink &sink, const run::RunHooks &hooks) {
      return commands::inverse(model, motion, opt, sink, hooks);
    });
  });
}

} // namespace cli
} // namespace ricimaf
