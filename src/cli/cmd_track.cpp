// ricimaf-sim track: closed-loop tracking of a reference trajectory (docs/model.md section 14,
// docs/files.md "Closed-loop tracking").
#include "commands.hpp"

#include "ricimaf/commands/track.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/tracking_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

void add_track(CLI::App &app, int &exit_code) {
  add_command(app, commands::track_command(), exit_code, [](const Invocation &a) {
    commands::TrackOptions opt = checked_options([&] { return commands::track_options(a.values()); });
    const std::string &params_file = a.file("params"), &tracking_file = a.input_file();
    const DriveModel robot(io::load_params_file(params_file));
    const io::Tracking tracking = io::load_tracking_file(tracking_file);
    const Model controller = tracking.controller_params_file.empty()
                                 ? Model(robot)
                                 : Model(io::load_params_file(tracking.controller_params_file).robot);
    // the files the tracking file names are inputs too: --output must not be one of them
    if (!tracking.controller_params_file.empty())
      register_input_file(tracking_file + ": controller.params", tracking.controller_params_file);
    if (!tracking.samples_file.empty())
      register_input_file(tracking_file + ": reference.file", tracking.samples_file);
    // every control sample is a stop of the integrator: the default budget counts them
    opt.tolerances = a.run_tolerances(tracking.duration, tracking.output_step, tracking.controller.period);
    if (tracking::steps_commanded(tracking.drive) && !robot.stepper().has_value())
      throw BadInput(
          params_file + ": the tracking file " + tracking_file +
          " has drive.kind stepper, which needs the robot's stepper: section (docs/model.md section 13); "
          "this parameter file has none");
    commands::TrackingReport figures;
    return run_to_csv(
        a, "the tracking run",
        [&](run::RowSink &sink, const run::RunHooks &hooks) {
          commands::TrackResult r = commands::track(robot, controller, tracking, opt, sink, hooks);
          figures = r.tracking;
          return r.run;
        },
        [&figures] { return commands::tracking_text(figures); });
  });
}

} // namespace cli
} // namespace ricimaf
