// ricimaf-sim export: the robot of a parameter file as a URDF or an MJCF model (docs/export.md,
// ricimaf/io/robot_export.hpp) to standard output or --output.
#include "commands.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/robot_export.hpp"

#include "common.hpp"

namespace ricimaf {
namespace cli {

namespace {

struct ExportArgs {
  std::string params, format, output;
};

/// Writes `text` to `path` (standard output when empty), refusing to overwrite the parameter
/// file. \throws BadInput when the file cannot be opened or is the input, std::runtime_error when
/// a write fails.
void write_model(const ExportArgs &a, const std::string &text) {
  if (a.output.empty()) {
    std::cout << text << std::flush;
    if (!std::cout) throw std::runtime_error("cannot write to standard output");
    return;
  }
  struct stat in {
  }, out{};
  if (::stat(a.params.c_str(), &in) == 0 && ::stat(a.output.c_str(), &out) == 0 && in.st_dev == out.st_dev &&
      in.st_ino == out.st_ino)
    throw BadInput("--output '" + a.output +
                   "' is the parameter file given as --params; refusing to overwrite an input");
  std::ofstream file(a.output, std::ios::binary | std::ios::trunc);
  if (!file) throw BadInput("cannot open --output '" + a.output + "' for writing: " + std::strerror(errno));
  file << text;
  file.flush();
  if (!file) throw std::runtime_error("cannot write --output '" + a.output + "'");
}

} // namespace

void add_export(CLI::App &app, int &exit_code) {
  auto a = std::make_shared<ExportArgs>();
  CLI::App *cmd = app.add_subcommand(
      "export", "the robot of a parameter file as a URDF or MJCF (MuJoCo) model: bodies, joints named as "
                "the coordinates, masses, inertias (docs/export.md)");
  cmd->add_option("--params", a->params, "parameter file (YAML, docs/model.md section 3 keys)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--format", a->format, "urdf: ROS's robot description; mjcf: MuJoCo's model")
      ->required()
      ->check(CLI::IsMember({"urdf", "mjcf"}))
      ->type_name("urdf|mjcf");
  cmd->add_option("--output,-o", a->output, "write the model to FILE instead of standard output")
      ->type_name("FILE");
  cmd->callback([a, &exit_code] {
    const DriveParams params = io::load_params_file(a->params);
    write_model(*a, io::export_robot(params, io::robot_format(a->format), a->params));
    exit_code = kOk;
  });
}

} // namespace cli
} // namespace ricimaf
