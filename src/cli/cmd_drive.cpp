// ricimaf-sim drive: the motion file's wheel rates as the steppers' step-rate command, motion out
// (MODEL.md section 13, INTERFACE.md "Stepper drives").
#include "commands.hpp"

#include "ricimaf/commands/drive.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

#include "common.hpp"
#include "csv_sink.hpp"

namespace ricimaf {
namespace cli {
namespace {

struct DriveArgs {
  Common common;
  std::string integrator = "ida";
};

int run_drive(const DriveArgs &a) {
  commands::DriveOptions opt;
  opt.tolerances = a.common.tolerances;
  opt.integrator = a.integrator == "rk" ? commands::IntegratorKind::Rk : commands::IntegratorKind::Ida;
  try {
    commands::check(opt.tolerances);
  } catch (const commands::OptionError &e) {
    throw bad_option(e);
  }
  const DriveModel model(load_stepper_params(a.common.params_file, "drive"));
  const io::Motion motion = io::load_motion_file(a.common.input_file);
  opt.tolerances = a.common.run_tolerances(motion.duration, motion.output_step);
  CsvSink sink(a.common.output_file);
  Progress progress(a.common.quiet);
  run::RunResult result;
  try {
    result = commands::drive(model, motion, opt, sink, progress.hooks());
  } catch (const std::invalid_argument &e) {
    throw BadInput(std::string("cannot start the drive: ") + e.what());
  }
  return report(result, progress, a.common.quiet);
}

} // namespace

void add_drive(CLI::App &app, int &exit_code) {
  auto args = std::make_shared<DriveArgs>();
  CLI::App *cmd = app.add_subcommand(
      "drive", "stepper drives: the motion's wheel rates as step-rate command (motion file), motion out");
  add_common(*cmd, args->common, "--motion",
             "motion file (YAML: duration, output_step, initial, wheel_rates): the step-rate command");
  cmd->add_option("--integrator", args->integrator,
                  "ida: SUNDIALS IDA on the 19-unknown DAE; rk: Dormand-Prince 5(4) on the reduced ODE")
      ->check(CLI::IsMember({"ida", "rk"}))
      ->capture_default_str();
  cmd->callback([args, &exit_code] { exit_code = run_drive(*args); });
}

} // namespace cli
} // namespace ricimaf
