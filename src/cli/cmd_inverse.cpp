// ricimaf-sim inverse: commanded wheel rates in (motion file), torques and floor forces out
// (MODEL.md section 11, INTERFACE.md).
#include "commands.hpp"

#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"

#include "common.hpp"
#include "csv_sink.hpp"

namespace ricimaf {
namespace cli {
namespace {

int run_inverse(const Common &c) {
  commands::InverseOptions opt;
  opt.tolerances = c.tolerances;
  try {
    commands::check(opt.tolerances);
  } catch (const commands::OptionError &e) {
    throw bad_option(e);
  }
  const DriveModel model(io::load_params_file(c.params_file));
  const io::Motion motion = io::load_motion_file(c.input_file);
  opt.tolerances = c.run_tolerances(motion.duration, motion.output_step);
  CsvSink sink(c.output_file);
  Progress progress(c.quiet);
  return report(commands::inverse(model, motion, opt, sink, progress.hooks()), progress, c.quiet);
}

} // namespace

void add_inverse(CLI::App &app, int &exit_code) {
  auto args = std::make_shared<Common>();
  CLI::App *cmd =
      app.add_subcommand("inverse", "inverse dynamics: commanded wheel rates in (motion file), torques out");
  add_common(*cmd, *args, "--motion", "motion file (YAML: duration, output_step, initial, wheel_rates)");
  cmd->callback([args, &exit_code] { exit_code = run_inverse(*args); });
}

} // namespace cli
} // namespace ricimaf
