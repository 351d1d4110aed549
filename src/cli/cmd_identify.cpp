// ricimaf-sim identify: parameters fitted to logged runs (docs/model.md section 16, docs/files.md
// "Identification: identify"): the fitted parameter file to standard output or --output, the
// report (YAML) to --report, a summary on standard error.
#include "commands.hpp"

#include <iostream>
#include <string>

#include "ricimaf/commands/identify.hpp"
#include "ricimaf/commands/identify_report.hpp"
#include "ricimaf/io/experiments_yaml.hpp"
#include "ricimaf/io/params_text.hpp"
#include "ricimaf/io/params_yaml.hpp"

#include "command_line.hpp"

namespace ricimaf {
namespace cli {

void add_identify(CLI::App &app, int &exit_code) {
  add_command(app, commands::identify_command(), exit_code, [](const Invocation &a) {
    const commands::IdentifyOptions opt =
        checked_options([&] { return commands::identify_options(a.values()); });
    const DriveParams start = io::load_params_file(a.file("params"));
    const auto columns = commands::identify_log_columns();
    io::LogColumnSets sets;
    sets.simulate = columns.first;
    sets.drive = columns.second;
    const run::Experiments setup = io::load_experiments_file(a.input_file(), sets);
    for (const run::Experiment &e : setup.experiments) {
      register_input_file("experiment " + e.name + " input", e.input_path);
      register_input_file("experiment " + e.name + " log", e.log_path);
    }
    refuse_overwriting_inputs(a.file("output"), "--output");
    refuse_overwriting_inputs(a.file("report"), "--report");
    commands::IdentifyResult result;
    try {
      result = commands::identify(start, setup, opt, [&](const commands::IdentifyIteration &it) {
        if (!a.quiet())
          std::cerr << "ricimaf-sim identify: iteration " << it.iteration << ": chi2 " << num(it.chi2)
                    << ", damping " << num(it.lambda) << ", " << it.simulations << " simulations\n";
      });
    } catch (const commands::OptionError &e) {
      throw bad_option(e);
    } catch (const std::invalid_argument &e) {
      throw BadInput(std::string("cannot identify: ") + e.what());
    }
    std::string header =
        "ricimaf-sim identify: the parameters of " + a.file("params") + " with the keys of " +
        a.input_file() + " fitted\n(chi2_reduced " + num(result.chi2_reduced) +
        "; the report: " + (a.file("report").empty() ? std::string("not written") : a.file("report")) + ")";
    write_text(a.file("output"), io::params_text(result.fitted, header), "--output");
    if (!a.file("report").empty())
      write_text(a.file("report"), commands::identify_report_yaml(result), "--report");
    if (!a.quiet()) std::cerr << commands::identify_summary(result);
    return result.converged ? int(kOk) : int(kSolverFailure);
  });
}

} // namespace cli
} // namespace ricimaf
