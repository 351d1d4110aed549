// ricimaf-sim: the command line of docs/files.md. This file only wires the subcommands
// (cmd_*.cpp) together and maps errors to exit codes:
//
//   0 success, 2 bad input (files, YAML, parameters, options, an output that cannot be opened),
//   1 solver failure or a write error part-way (the rows computed before it are written and
//   flushed first, whole). SIGINT, SIGTERM, SIGHUP stop a run between two rows, write and flush
//   the rows so far, and end the process by the signal (a shell: 130, 143, 129); a closed reader
//   ends it quietly (141). Rows are written as they are computed; diagnostics go to standard
//   error. docs/reliability.md.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/version.hpp"

#include "commands.hpp"
#include "common.hpp"
#include "csv_sink.hpp"

namespace {

int run(int argc, char **argv) {
  using namespace ricimaf;
  CLI::App app{"ricimaf-sim: dynamics of the RICIMAF differential-drive robot with a caster.\n"
               "Writes the trajectory as CSV (docs/files.md columns) to standard output or --output.\n"
               "Exit status: 0 success, 1 solver failure or write error, 2 bad input; after SIGINT, SIGTERM\n"
               "or SIGHUP the rows so far are written whole and the process ends by the signal.",
               "ricimaf-sim"};
  app.set_version_flag("--version", "ricimaf-sim " RICIMAF_VERSION_STRING);
  app.require_subcommand(1);
  app.failure_message([](const CLI::App *, const CLI::Error &e) {
    return std::string("ricimaf-sim: error: ") + e.what() + "\nRun with --help for more information.\n";
  });
  int exit_code = cli::kOk;
  cli::add_simulate(app, exit_code);
  cli::add_inverse(app, exit_code);
  cli::add_drive(app, exit_code);
  cli::add_pullout(app, exit_code);
  cli::add_track(app, exit_code);
  cli::add_identify(app, exit_code);
  cli::add_plan(app, exit_code);
  cli::add_export(app, exit_code);
  try {
    app.parse(argc, argv); // runs the chosen subcommand's callback
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e); // prints help / version, or the error with a hint
    return code == 0 ? cli::kOk : cli::kBadInput;
  } catch (const cli::OutputClosed &) {
    return cli::kOutputClosed; // the reader went away: nothing to say, nobody to say it to
  } catch (const io::InputError &e) {
    std::cerr << "ricimaf-sim: error: " << e.what() << '\n';
    return cli::kBadInput;
  } catch (const cli::BadInput &e) {
    std::cerr << "ricimaf-sim: error: " << e.what() << '\n';
    return cli::kBadInput;
  } catch (const std::exception &e) {
    std::cerr << "ricimaf-sim: error: " << e.what() << '\n';
    return cli::kSolverFailure;
  }
  return exit_code;
}

} // namespace

int main(int argc, char **argv) {
  ricimaf::cli::install_signal_handlers();
  const int code = run(argc, argv);
  ricimaf::cli::end_by_stop_signal(); // after everything is written and reported
  return code;
}
