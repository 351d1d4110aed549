// ricimaf-sim plan: the fastest motion along a path that the motors and the floor allow (docs/model.md
// section 17, docs/files.md "Planning: plan"): the motion file to standard output or --output, the
// summary (time, binding constraint of each stretch) on standard error.
#include "commands.hpp"

#include <iostream>
#include <stdexcept>
#include <string>

#include "ricimaf/commands/plan.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/path_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

void add_plan(CLI::App &app, int &exit_code) {
  add_command(app, commands::plan_command(), exit_code, [](const Invocation &a) {
    const commands::PlanOptions opt = checked_options([&] { return commands::plan_options(a.values()); });
    const DriveModel model(io::load_params_file(a.file("params")));
    const run::PathSpec spec = io::load_path_file(a.input_file());
    if (!spec.samples_file.empty()) register_input_file("reference.file", spec.samples_file);
    refuse_overwriting_inputs(a.file("output"), "--output");
    commands::PlanOutput out;
    try {
      out = commands::plan_path(model, spec, opt);
    } catch (const commands::OptionError &e) {
      throw bad_option(e);
    } catch (const plan::Infeasible &e) {
      std::cerr << "ricimaf-sim plan: infeasible: " << e.what() << '\n';
      return int(kSolverFailure);
    } catch (const std::invalid_argument &e) {
      throw BadInput(a.input_file() + ": cannot plan: " + e.what());
    }
    write_text(a.file("output"), commands::plan_motion_yaml(out, opt.output_step), "--output");
    if (!a.quiet()) std::cerr << commands::plan_summary(out);
    return int(kOk);
  });
}

} // namespace cli
} // namespace ricimaf
