// ricimaf-sim pullout: the pull-out curve of the motors and their driver (MODEL.md section 13,
// INTERFACE.md "Stepper drives").
#include "commands.hpp"

#include <cmath>

#include "ricimaf/commands/drive.hpp"
#include "ricimaf/io/params_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

void add_pullout(CLI::App &app, int &exit_code) {
  add_command(app, commands::pullout_command(), exit_code, [](const Invocation &a) {
    const int intervals = a.values().count("intervals");
    try {
      commands::check_pullout_intervals(intervals); // the Python binding's bound too
    } catch (const commands::OptionError &e) {
      throw bad_option(e);
    }
    const DriveModel model(load_stepper_params(a.file("params"), "pullout"));
    CsvSink sink(a.file("output"));
    commands::pullout(model, sink, intervals);
    if (!a.quiet()) {
      const StepperMotor motor(*model.stepper(), model.params().motor.gear_ratio);
      const double steps_per_rad = 2.0 * motor.rotor_teeth() / 3.14159265358979323846;
      const double onset = motor.voltage_limit_onset(), end = motor.pullout_zero_speed();
      std::cerr << "ricimaf-sim pullout: " << intervals + 1 << " rows from 0 to " << num(end * steps_per_rad)
                << " full steps/s (" << num(end / motor.gear_ratio()) << " rad/s at the wheel, "
                << num(model.r() * end / motor.gear_ratio()) << " m/s); holding torque amplitude "
                << num(motor.standstill_amplitude()) << " N m at the shaft; voltage limit from "
                << num(onset * steps_per_rad) << " full steps/s (" << num(onset / motor.gear_ratio())
                << " rad/s at the wheel, " << num(model.r() * onset / motor.gear_ratio()) << " m/s); supply "
                << num(model.stepper()->supply_voltage) << " V\n";
    }
    return int(kOk);
  });
}

} // namespace cli
} // namespace ricimaf
