// ricimaf-sim pullout: the pull-out curve of the motors and their driver (docs/model.md section 13,
// docs/files.md "Stepper drives").
#include "commands.hpp"

#include <cmath>

#include "ricimaf/commands/drive.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/run/memory_sink.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

namespace {

/// `pullout` with a current or voltage driver: the dynamometer of docs/model.md section 15, a progress
/// line (speed against the section 13 end speed), the curve's summary: the speeds it covers, the
/// largest pull-out torque, where the flag says unstable (the end, and any band before it).
int dynamometer(const Invocation &a, const DriveModel &model, int intervals) {
  commands::PulloutOptions opt;
  opt.intervals = intervals;
  opt.load_inertia = a.values().real("load_inertia");
  opt.acceleration = a.values().real("acceleration");
  opt.speed_step = a.values().real("speed_step");
  try {
    commands::check(opt); // the Python binding's bounds too
  } catch (const commands::OptionError &e) {
    throw bad_option(e);
  }
  const StepperMotor motor(*model.stepper(), model.params().motor.gear_ratio);
  const double steps_per_rad = 2.0 * motor.rotor_teeth() / 3.14159265358979323846;
  const double end = motor.pullout_zero_speed() * steps_per_rad;
  run::MemorySink kept; // the rows again, for the summary
  CsvSink csv(a.file("output"));
  struct Both : run::RowSink {
    run::RowSink &x, &y;
    Both(run::RowSink &a1, run::RowSink &b1) : x(a1), y(b1) {}
    void begin(const std::vector<run::ColumnInfo> &c, std::size_t n) override {
      x.begin(c, n);
      y.begin(c, n);
    }
    void row(const double *v) override {
      x.row(v);
      y.row(v);
    }
    void finish() override {
      x.finish();
      y.finish();
    }
  } sink(csv, kept);
  Progress progress(a.quiet());
  const run::RunHooks hooks = progress.hooks();
  bool stopped = false;
  commands::dynamometer_pullout(model, sink, opt, [&](long, double speed) {
    if (hooks.progress) hooks.progress(speed, end);
    stopped = hooks.cancelled && hooks.cancelled();
    return !stopped;
  });
  progress.clear();
  if (!a.quiet()) {
    const run::ColumnTable &t = kept.table();
    double best = 0.0, best_at = 0.0;
    std::string bands;
    bool in_band = false;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const double fs = t.at(r, 0), tm = t.at(r, 4);
      const bool unstable = t.at(r, 7) != 0.0;
      if (tm > best) best = tm, best_at = fs;
      if (unstable && !in_band) bands += (bands.empty() ? "" : ", ") + num(fs);
      if (!unstable && in_band) bands += " to " + num(fs);
      in_band = unstable;
    }
    std::cerr << "ricimaf-sim pullout (dynamometer, " << driver_name(model.stepper()->driver)
              << " driver): " << t.rows() << " rows from 0 to " << num(t.rows() ? t.at(t.rows() - 1, 0) : 0.0)
              << " full steps/s; largest pull-out torque " << num(best) << " N m at " << num(best_at)
              << " full steps/s; unstable from " << (bands.empty() ? std::string("none") : bands)
              << " full steps/s; the section 13 curve ends at " << num(end) << " full steps/s; load inertia "
              << num(opt.load_inertia) << " kg m^2, acceleration " << num(opt.acceleration) << " rad/s^2\n";
  }
  if (stopped) return 128 + stop_signal(); // the rows so far are written; main() ends by the signal
  return int(kOk);
}

} // namespace

void add_pullout(CLI::App &app, int &exit_code) {
  add_command(app, commands::pullout_command(), exit_code, [](const Invocation &a) {
    const int intervals = a.values().count("intervals");
    try {
      commands::check_pullout_intervals(intervals); // the Python binding's bound too
    } catch (const commands::OptionError &e) {
      throw bad_option(e);
    }
    const DriveModel model(load_stepper_params(a.file("params"), "pullout"));
    if (model.stepper()->driver != StepperDriver::Ideal) return dynamometer(a, model, intervals);
    CsvSink sink(a.file("output"));
    commands::pullout(model, sink, intervals);
    if (!a.quiet()) {
      const StepperMotor motor(*model.stepper(), model.params().motor.gear_ratio);
      const double steps_per_rad = 2.0 * motor.rotor_teeth() / 3.14159265358979323846;
      const double onset = motor.voltage_limit_onset(), end = motor.pullout_zero_speed();
      // What sets the top speed: within the voltage limit's onset the curve ends where the damping
      // estimate b_m omega_m uses up the whole (flat) amplitude, T_0 / b_m (docs/stepper.md); then
      // the onset is beyond the curve and not one of its rows.
      const bool damping_end = !(onset < end);
      std::cerr << "ricimaf-sim pullout: " << intervals + 1 << " rows from 0 to " << num(end * steps_per_rad)
                << " full steps/s (" << num(end / motor.gear_ratio()) << " rad/s at the wheel, "
                << num(model.r() * end / motor.gear_ratio()) << " m/s); holding torque amplitude "
                << num(motor.standstill_amplitude()) << " N m at the shaft; "
                << (damping_end ? "voltage limit beyond the curve's end, from " : "voltage limit from ")
                << num(onset * steps_per_rad) << " full steps/s (" << num(onset / motor.gear_ratio())
                << " rad/s at the wheel, " << num(model.r() * onset / motor.gear_ratio()) << " m/s)"
                << (damping_end
                        ? ": the top speed is set by the damping estimate, where b_m omega_m = T_0 (b_m " +
                              num(model.stepper()->damping) + " N m s/rad)"
                        : std::string())
                << "; supply " << num(model.stepper()->supply_voltage) << " V\n";
    }
    return int(kOk);
  });
}

} // namespace cli
} // namespace ricimaf
