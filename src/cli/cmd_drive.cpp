// ricimaf-sim drive: the motion file's wheel rates as the steppers' step-rate command, motion out
// (docs/model.md section 13, docs/files.md "Stepper drives").
#include "commands.hpp"

#include "ricimaf/commands/drive.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

void add_drive(CLI::App &app, int &exit_code) {
  add_command(app, commands::drive_command(), exit_code, [](const Invocation &a) {
    commands::DriveOptions opt = checked_options([&] { return commands::drive_options(a.values()); });
    const DriveModel model(load_stepper_params(a.file("params"), "drive"));
    const io::Motion motion = io::load_motion_file(a.input_file());
    opt.tolerances =
        a.run_tolerances(motion.duration, motion.output_step, 0.0, commands::microstep_events(model, motion));
    return run_to_csv(a, "the drive", [&](run::RowSink &sink, const run::RunHooks &hooks) {
      return commands::drive(model, motion, opt, sink, hooks);
    });
  });
}

} // namespace cli
} // namespace ricimaf
