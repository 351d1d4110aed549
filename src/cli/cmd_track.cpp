// ricimaf-sim track: closed-loop tracking of a reference trajectory (MODEL.md section 14,
// INTERFACE.md "Closed-loop tracking").
#include "commands.hpp"

#include "ricimaf/commands/track.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/tracking_yaml.hpp"

#include "common.hpp"
#include "csv_sink.hpp"

namespace ricimaf {
namespace cli {
namespace {

struct TrackArgs {
  Common common;
  std::string integrator = "ida";
};

int run_track(const TrackArgs &a) {
  commands::TrackOptions opt;
  opt.tolerances = a.common.tolerances;
  opt.integrator = a.integrator == "rk" ? commands::IntegratorKind::Rk : commands::IntegratorKind::Ida;
  try {
    commands::check(opt);
  } catch (const commands::OptionError &e) {
    throw bad_option(e);
  }
  const Model robot(io::load_params_file(a.common.params_file));
  const io::Tracking tracking = io::load_tracking_file(a.common.input_file);
  const Model controller = tracking.controller_params_file.empty()
                               ? robot
                               : Model(io::load_params_file(tracking.controller_params_file));
  // the files the tracking file names are inputs too: --output must not be one of them
  if (!tracking.controller_params_file.empty())
    register_input_file(a.common.input_file + ": controller.params", tracking.controller_params_file);
  if (!tracking.samples_file.empty())
    register_input_file(a.common.input_file + ": reference.file", tracking.samples_file);
  // every control sample is a stop of the integrator: the default budget counts them
  opt.tolerances =
      a.common.run_tolerances(tracking.duration, tracking.output_step, tracking.controller.period);
  if (tracking.drive == run::DriveKind::Stepper && !robot.params().has_stepper)
    throw BadInput(a.common.params_file + ": the tracking file " + a.common.input_file +
                   " has drive.kind stepper, which needs the robot's stepper: section (MODEL.md section 13); "
                   "this parameter file has none");
  CsvSink sink(a.common.output_file);
  Progress progress(a.common.quiet);
  commands::TrackResult result;
  try {
    result = commands::track(robot, controller, tracking, opt, sink, progress.hooks());
  } catch (const std::invalid_argument &e) {
    throw BadInput(std::string("cannot start the tracking run: ") + e.what());
  }
  const int code = report(result.run, progress, a.common.quiet);
  if (!a.common.quiet) std::cerr << commands::tracking_text(result.tracking) << '\n';
  return code;
}

} // namespace

void add_track(CLI::App &app, int &exit_code) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App *cmd = app.add_subcommand(
      "track",
      "closed-loop tracking: a controller follows a reference (tracking file), motion and errors out");
  add_common(*cmd, args->common, "--tracking",
             "tracking file (YAML: duration, output_step, initial, reference, controller, drive)");
  cmd->add_option("--integrator", args->integrator,
                  "ida: SUNDIALS IDA on the 19-unknown DAE (the reference path); rk: Dormand-Prince 5(4) on "
                  "the reduced 9-state ODE (faster)")
      ->check(CLI::IsMember({"ida", "rk"}))
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run_track(*args); });
}

} // namespace cli
} // namespace ricimaf
