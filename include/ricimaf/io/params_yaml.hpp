/// \file params_yaml.hpp
/// \brief The parameter file (docs/files.md "Parameter file"): YAML sections geometry, inertia,
///        motor, friction with the keys of docs/model.md section 3, and the optional stepper section of
///        docs/model.md section 13. Part of `ricimaf::io`.
///
/// The key names and ranges come from ricimaf::for_each_parameter() and
/// ricimaf::for_each_stepper_parameter(), the lists the core's validate() uses too, so the loader
/// cannot drift from the core.
#pragma once

#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "ricimaf/drive_params.hpp"
#include "ricimaf/io/yaml_number.hpp"

namespace ricimaf {
namespace io {

/// Parameters with the neutral values of docs/model.md section 3 for the optional keys: rotor_inertia
/// 0 [kg m^2], gear_ratio 1, axle_viscous 0 and swivel_viscous 0 [N m s/rad], ground_mu 0.8.
/// (DriveParams{} holds the RICIMAF values instead, whose rotor_inertia is 5.4e-6.) The geometry and
/// inertia members keep the RICIMAF values; a parameter file must give every one of them. No
/// stepper drives (`stepper` empty) until a file has a `stepper:` section.
inline DriveParams neutral_params() {
  DriveParams p;
  p.stepper.reset();
  p.robot.motor.rotor_inertia = 0.0;
  p.robot.motor.gear_ratio = 1.0;
  p.robot.friction.axle_viscous = 0.0;
  p.robot.friction.swivel_viscous = 0.0;
  p.robot.friction.ground_mu = 0.8;
  return p;
}

namespace detail {
/// One parameter of for_each_parameter() or for_each_stepper_parameter(), split into section
/// and name. Exactly one of `value`, `integer` and `driver` is set.
struct ParamSlot {
  std::string section, name, full;
  double *value;
  int *integer;
  Range range;
  bool required; ///< required whenever its section is (geometry, inertia: always; stepper: when present)
  bool seen = false;
  StepperDriver *driver = nullptr; ///< `stepper.driver`, a word of kStepperDriverNames
};

/// "ideal, current, voltage": the words of `stepper.driver`.
inline std::string driver_words() {
  std::string out;
  for (const char *w : kStepperDriverNames)
    out += (out.empty() ? "" : ", ") + std::string(w);
  return out;
}

/// What a slot's value may be, for messages: "a finite number > 0", "an integer >= 1".
inline std::string allowed_text(const ParamSlot &s) {
  if (s.driver != nullptr) return "one of " + driver_words();
  if (s.integer != nullptr)
    return s.range == Range::Microsteps ? std::string(range_text(s.range)) : std::string("an integer >= 1");
  return std::string(range_text(s.range));
}

/// The smallest and largest value of an integer slot.
inline long long integer_min(const ParamSlot &s) {
  return s.range == Range::Microsteps ? 0 : 1;
}
inline long long integer_max(const ParamSlot &s) {
  return s.range == Range::Microsteps ? kMaxMicrosteps : std::numeric_limits<int>::max();
}

/// Whether a parameter of the stepper section has a default (the others are required when the
/// section is there): run_current (rated_current) and docs/model.md section 15's keys.
inline bool stepper_key_optional(const std::string &name) {
  return name == "run_current" || name == "driver" || name == "current_bandwidth" ||
         name == "voltage_gradient" || name == "microsteps";
}

/// The slots of the robot's parameters `p` and of the stepper's `stepper` (whose section a file
/// may leave out), in file order.
inline std::vector<ParamSlot> param_slots(Params &p, Stepper &stepper) {
  std::vector<ParamSlot> slots;
  const auto add = [&](const char *key, double *v, int *n, Range r, StepperDriver *d) {
    const char *dot = std::strchr(key, '.');
    std::string section(key, std::size_t(dot - key));
    const std::string name(dot + 1);
    // stepper.run_current defaults to stepper.rated_current (docs/model.md section 13), the section 15
    // keys to their table's defaults.
    const bool required = section == "geometry" || section == "inertia" ||
                          (section == "stepper" && !stepper_key_optional(name));
    slots.push_back({section, name, std::string(key), v, n, r, required, false, d});
  };
  for_each_parameter(p, [&](const char *key, double &v, Range r) { add(key, &v, nullptr, r, nullptr); });
  // The stepper section has two integer keys (rotor_teeth, Range::Positive: >= 1; microsteps,
  // Range::Microsteps: 0..256) and one word (driver) beside the double ones.
  for_each_stepper_parameter(stepper, [&](const char *key, auto &v, Range r) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same<V, int>::value)
      add(key, nullptr, &v, r, nullptr);
    else if constexpr (std::is_same<V, StepperDriver>::value)
      add(key, nullptr, nullptr, r, &v);
    else
      add(key, &v, nullptr, r, nullptr);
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
///         With a `stepper:` section `stepper` holds the motors' and every stepper key is required
///         but run_current, which defaults to rated_current (docs/model.md section 13); without one
///         `stepper` is empty.
/// 	hrows InputError on text over kMaxInputBytes, malformed YAML (also: nested deeper than the
///         parser's limit, more than one document), a missing geometry/inertia key (or stepper
///         key, when the section is there), an unknown section or key, a key given twice, a value
///         that is not a number (string, sequence, boolean, empty), a non-finite number (.nan,
///         .inf), one outside its docs/files.md / docs/model.md range, or a rotor_teeth that is not
///         written as an integer. The message names the file, line and column, the key
///         ("geometry.wheel_radius"), the value and what is allowed.
inline DriveParams parse_params(const std::string &yaml_text, const std::string &source_name) {
  DriveParams params = neutral_params();
  Stepper stepper; // the stepper section's values, kept when the file has one
  std::vector<detail::ParamSlot> slots = detail::param_slots(params.robot, stepper);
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
      if (slot->driver != nullptr) {
        const YAML::Node &w = entry.second;
        const std::string allowed = detail::allowed_text(*slot);
        const std::string w_at = detail::where(source_name, w);
        if (!w.IsScalar() || w.Scalar().empty())
          throw InputError(w_at + ": " + slot->full + " = " + detail::show(w) + " is " + detail::kind(w) +
                           "; allowed: " + allowed);
        bool found = false;
        for (int k = 0; k < kStepperDriverCount; ++k)
          if (w.Scalar() == kStepperDriverNames[k]) {
            *slot->driver = StepperDriver(k);
            found = true;
          }
        if (!found)
          throw InputError(w_at + ": " + slot->full + " = " + detail::show(w) +
                           " is not allowed; allowed: " + allowed);
        continue;
      }
      if (slot->integer != nullptr) {
        const long long n =
            detail::read_integer(entry.second, source_name, slot->full, detail::allowed_text(*slot));
        const long long lo = detail::integer_min(*slot), hi = detail::integer_max(*slot);
        if (n < lo || n > hi)
          throw InputError(detail::where(source_name, entry.second) + ": " + slot->full + " = " +
                           detail::show(entry.second) +
                           " is out of range; allowed: " + detail::allowed_text(*slot) +
                           (n < lo || slot->range == Range::Microsteps
                                ? std::string()
                                : " (at most " + std::to_string(std::numeric_limits<int>::max()) + ")"));
        *slot->integer = int(n);
        continue;
      }
      const double v = detail::read_finite(entry.second, source_name, slot->full, range_text(slot->range));
      if (!in_range(v, slot->range))
        throw InputError(detail::where(source_name, entry.second) + ": " + slot->full + " = " +
                         detail::show(entry.second) +
                         " is out of range; allowed: " + range_text(slot->range));
      *slot->value = v;
    }
  }
  const bool has_stepper = sections.has("stepper");
  std::string missing;
  for (const auto &s : slots)
    if (s.required && !s.seen && (s.section != "stepper" || has_stepper))
      missing += (missing.empty() ? "" : ", ") + s.full + " (" + detail::allowed_text(s) + ")";
  if (!missing.empty()) throw InputError(source_name + ": missing required key(s): " + missing);
  if (has_stepper) {
    bool run_current_given = false;
    for (const auto &s : slots)
      run_current_given = run_current_given || (s.full == "stepper.run_current" && s.seen);
    if (!run_current_given) stepper.run_current = stepper.rated_current;
    // stepper.voltage_gradient defaults to this motor's K_m = T_hold / (sqrt 2 I_rated) (docs/model.md 15)
    bool gradient_given = false;
    for (const auto &s : slots)
      gradient_given = gradient_given || (s.full == "stepper.voltage_gradient" && s.seen);
    if (!gradient_given) stepper.voltage_gradient = default_voltage_gradient(stepper);
    params.stepper = stepper;
  }
  const ParamCheck check = validate(params); // the core's own check; holds by construction here
  if (!check.ok)
    throw InputError(source_name + ": " + check.key + " out of range: " + range_text(check.allowed));
  return params;
}

/// Loads a parameter file (see parse_params()).
/// \throws InputError also when the file cannot be read.
inline DriveParams load_params_file(const std::string &path) {
  return parse_params(detail::read_text_file(path, "parameter file"), path);
}

} // namespace io
} // namespace ricimaf
