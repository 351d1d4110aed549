/// \file params_yaml.hpp
/// \brief The parameter file (INTERFACE.md "Parameter file"): YAML sections geometry, inertia,
///        motor, friction with the keys of MODEL.md section 3. Part of `ricimaf::io`.
///
/// The key names and ranges come from ricimaf::for_each_parameter(), the single list the core's
/// validate() uses too, so the loader cannot drift from the core.
#pragma once

#include <cstring>
#include <string>
#include <vector>

#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/params.hpp"

namespace ricimaf {
namespace io {

/// Parameters with the neutral values of MODEL.md section 3 for the optional keys: rotor_inertia
/// 0 [kg m^2], gear_ratio 1, axle_viscous 0 and swivel_viscous 0 [N m s/rad], ground_mu 0.8.
/// (Params{} holds the RICIMAF values instead, whose rotor_inertia is 5.4e-6.) The geometry and
/// inertia members keep the RICIMAF values; a parameter file must give every one of them.
inline Params neutral_params() {
  Params p;
  p.motor.rotor_inertia = 0.0;
  p.motor.gear_ratio = 1.0;
  p.friction.axle_viscous = 0.0;
  p.friction.swivel_viscous = 0.0;
  p.friction.ground_mu = 0.8;
  return p;
}

namespace detail {
/// One parameter of for_each_parameter(), split into section and name.
struct ParamSlot {
  std::string section, name, full;
  double *value;
  Range range;
  bool required;
  bool seen = false;
};

inline std::vector<ParamSlot> param_slots(Params &p) {
  std::vector<ParamSlot> slots;
  for_each_parameter(p, [&](const char *key, double &v, Range r) {
    const char *dot = std::strchr(key, '.');
    std::string section(key, std::size_t(dot - key));
    const bool required = section == "geometry" || section == "inertia";
    slots.push_back({section, std::string(dot + 1), std::string(key), &v, r, required});
  });
  return slots;
}

/// "wheel_radius, track_width, ..." for the keys of one section (or the sections themselves).
inline std::string list_names(const std::vector<ParamSlot> &slots, const std::string &section) {
  std::string out;
  std::string last_section;
  for (const ParamSlot &s : slots) {
    const std::string &name = section.empty() ? s.section : s.name;
    if (!section.empty() && s.section != section) continue;
    if (section.empty() && s.section == last_section) continue;
    last_section = s.section;
    out += (out.empty() ? "" : ", ") + name;
  }
  return out;
}
} // namespace detail

/// Parses a parameter file's text.
/// \param yaml_text   the YAML document.
/// \param source_name the file name to put in messages.
/// \return the parameters; a missing motor/friction key takes its neutral value (neutral_params()).
/// \throws InputError on text over kMaxInputBytes, malformed YAML (also: nested deeper than the
///         parser's limit, more than one document), a missing geometry/inertia key, an unknown section or
///         key, a key given twice, a value that is not a number (string, sequence, boolean, empty), a
///         non-finite number (.nan, .inf) or one outside its INTERFACE.md range. The message names
///         the file, line and column, the key ("geometry.wheel_radius"), the value and what is allowed.
inline Params parse_params(const std::string &yaml_text, const std::string &source_name) {
  Params params = neutral_params();
  std::vector<detail::ParamSlot> slots = detail::param_slots(params);
  const YAML::Node root = detail::load_document(yaml_text, source_name, "parameter file");
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source_name + ": the parameter file is empty; expected the sections " +
                     detail::list_names(slots, ""));
  if (!root.IsMap())
    throw InputError(detail::where(source_name, root) + ": a parameter file is a mapping of the sections " +
                     detail::list_names(slots, "") + ", not " + detail::kind(root));
  detail::KeySet sections;
  for (const auto &sec : root) {
    const std::string section = detail::key_text(sec.first, source_name);
    const std::string at = detail::where(source_name, sec.first);
    bool known = false;
    for (const auto &s : slots)
      known = known || s.section == section;
    if (!known)
      throw InputError(at + ": unknown section '" + detail::cut(section) + "'; the sections are " +
                       detail::list_names(slots, ""));
    sections.add(section, section, at);
    const YAML::Node &body = sec.second;
    if (body.IsNull()) continue; // "motor:" with nothing under it: every key takes its default
    if (!body.IsMap())
      throw InputError(detail::where(source_name, body) + ": section " + section + " = " +
                       detail::show(body) + " is " + detail::kind(body) +
                       "; expected a mapping of the keys " + detail::list_names(slots, section));
    for (const auto &entry : body) {
      const std::string name = detail::key_text(entry.first, source_name);
      const std::string key_at = detail::where(source_name, entry.first);
      detail::ParamSlot *slot = nullptr;
      for (auto &s : slots)
        if (s.section == section && s.name == name) slot = &s;
      if (slot == nullptr)
        throw InputError(key_at + ": unknown key " + section + "." + detail::cut(name) + "; the keys of " +
                         section + " are " + detail::list_names(slots, section));
      if (slot->seen) throw InputError(key_at + ": " + slot->full + " is given twice");
      slot->seen = true;
      const double v = detail::read_finite(entry.second, source_name, slot->full, range_text(slot->range));
      if (!in_range(v, slot->range))
        throw InputError(detail::where(source_name, entry.second) + ": " + slot->full + " = " +
                         detail::show(entry.second) +
                         " is out of range; allowed: " + range_text(slot->range));
      *slot->value = v;
    }
  }
  std::string missing;
  for (const auto &s : slots)
    if (s.required && !s.seen)
      missing += (missing.empty() ? "" : ", ") + s.full + " (" + range_text(s.range) + ")";
  if (!missing.empty()) throw InputError(source_name + ": missing required key(s): " + missing);
  const ParamCheck check = validate(params); // the core's own check; holds by construction here
  if (!check.ok)
    throw InputError(source_name + ": " + check.key + " out of range: " + range_text(check.allowed));
  return params;
}

/// Loads a parameter file (see parse_params()).
/// \throws InputError also when the file cannot be read.
inline Params load_params_file(const std::string &path) {
  return parse_params(detail::read_text_file(path, "parameter file"), path);
}

} // namespace io
} // namespace ricimaf
