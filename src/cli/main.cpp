// ricimaf-sim: the command line of INTERFACE.md. This file only wires the subcommands
// (cmd_*.cpp) together and maps errors to exit codes:
//
//   0 success, 2 bad input (files, YAML, parameters, options), 1 solver failure (the rows
//   computed before it are written and flushed first). Rows are written and flushed as they are
//   computed; diagnostics go to standard error.
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/version.hpp"

#include "commands.hpp"
#include "common.hpp"

int main(int argc, char **argv) {
  using namespace ricimaf;
  CLI::App app{"ricimaf-sim: dynamics of the RICIMAF differential-drive robot with a caster.\n"
               "Writes the trajectory as CSV (INTERFACE.md columns) to standard output or --output.\n"
               "Exit status: 0 success, 1 solver failure, 2 bad input.",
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
  try {
    app.parse(argc, argv); // runs the chosen subcommand's callback
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e); // prints help / version, or the error with a hint
    return code == 0 ? cli::kOk : cli::kBadInput;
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
