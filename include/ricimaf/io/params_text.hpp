/// \file params_text.hpp
/// \brief A parameter file written back (docs/files.md "Parameter file"): every key of the robot's
///        sections and, when there is one, the stepper section, in the loader's order (the slots
///        of io::detail::param_slots()), numbers in the shortest form that reads back to the same
///        double. What `identify` writes as its fitted parameters. Part of `ricimaf::io`.
#pragma once

#include <string>

#include "ricimaf/drive_params.hpp"
#include "ricimaf/io/csv.hpp"
#include "ricimaf/io/params_yaml.hpp"

namespace ricimaf {
namespace io {

/// The parameter file of `params` (parse_params() reads it back to the same values); `header`
/// is written first as comment lines (each line prefixed with "# ").
inline std::string params_text(const DriveParams &params, const std::string &header = "") {
  DriveParams p = params;
  Stepper scratch;
  std::vector<detail::ParamSlot> slots = detail::param_slots(p.robot, p.stepper ? *p.stepper : scratch);
  std::string text;
  std::size_t a = 0;
  while (a < header.size()) {
    std::size_t b = header.find('\n', a);
    if (b == std::string::npos) b = header.size();
    text += "# " + header.substr(a, b - a) + "\n";
    a = b + 1;
  }
  std::string section;
  for (const detail::ParamSlot &s : slots) {
    if (s.section == "stepper" && !p.stepper) continue;
    if (s.section != section) {
      section = s.section;
      text += section + ":\n";
    }
    text += "  " + s.name + ": " +
            (s.driver    ? std::string(driver_name(*s.driver))
             : s.integer ? std::to_string(*s.integer)
                         : format_number(*s.value)) +
            "\n";
  }
  return text;
}

} // namespace io
} // namespace ricimaf
