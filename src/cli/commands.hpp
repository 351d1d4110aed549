// ricimaf-sim: the subcommands, one file each (cmd_*.cpp). Each adds itself to the application
// and sets exit_code from its callback.
#pragma once

#include <CLI/CLI.hpp>

namespace ricimaf {
namespace cli {

void add_simulate(CLI::App &app, int &exit_code);
void add_inverse(CLI::App &app, int &exit_code);
void add_drive(CLI::App &app, int &exit_code);
void add_pullout(CLI::App &app, int &exit_code);
void add_track(CLI::App &app, int &exit_code);
void add_identify(CLI::App &app, int &exit_code);
void add_plan(CLI::App &app, int &exit_code);
void add_export(CLI::App &app, int &exit_code);

} // namespace cli
} // namespace ricimaf
