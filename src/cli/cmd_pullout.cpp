// ricimaf-sim pullout: the pull-out curve of the motors and their driver (MODEL.md section 13,
// INTERFACE.md "Stepper drives").
#include "commands.hpp"

#include <cmath>

#include "ricimaf/commands/drive.hpp"
#include "ricimaf/io/params_yaml.hpp"

#include "common.hpp"
#include "csv_sink.hpp"

namespace ricimaf {
namespace cli {
namespace {

struct PulloutArgs {
  std::string params_file, output_file;
  int intervals = 200;
  bool quiet = false;
};

int run_pullout(const PulloutArgs &a) {
  try {
    commands::check_pullout_intervals(a.intervals); // the Python binding's bound too
  } catch (const commands::OptionError &e) {
    throw bad_option(e);
  }
  const Model model(load_stepper_params(a.params_file, "pullout"));
  CsvSink sink(a.output_file);
  commands::pullout(model, sink, a.intervals);
  if (!a.quiet) {
    const StepperMotor motor(model.params().stepper, model.params().motor.gear_ratio);
    const double steps_per_rad = 2.0 * motor.rotor_teeth() / 3.14159265358979323846;
    const double onset = motor.voltage_limit_onset(), end = motor.pullout_zero_speed();
    std::cerr << "ricimaf-sim pullout: " << a.intervals + 1 << " rows from 0 to " << num(end * steps_per_rad)
              << " full steps/s (" << num(end / motor.gear_ratio()) << " rad/s at the wheel, "
              << num(model.r() * end / motor.gear_ratio()) << " m/s); holding torque amplitude "
              << num(motor.standstill_amplitude()) << " N m at the shaft; voltage limit from "
              << num(onset * steps_per_rad) << " full steps/s (" << num(onset / motor.gear_ratio())
              << " rad/s at the wheel, " << num(model.r() * onset / motor.gear_ratio()) << " m/s); supply "
              << num(model.params().stepper.supply_voltage) << " V\n";
  }
  return kOk;
}

} // namespace

void add_pullout(CLI::App &app, int &exit_code) {
  auto args = std::make_shared<PulloutArgs>();
  CLI::App *cmd =
      app.add_subcommand("pullout", "stepper drives: the pull-out curve of the motors and driver");
  cmd->add_option("--params", args->params_file, "parameter file (YAML) with a stepper: section")
      ->required()
      ->type_name("FILE");
  add_output_option(*cmd, args->output_file);
  detail::input_files().emplace_back("--params", &args->params_file);
  cmd->add_option("--intervals", args->intervals, "speed intervals of the grid (rows = intervals + 1)")
      ->capture_default_str()
      ->type_name("N");
  cmd->add_flag("--quiet,-q", args->quiet, "no summary on standard error");
  cmd->callback([args, &exit_code] { exit_code = run_pullout(*args); });
}

} // namespace cli
} // namespace ricimaf
