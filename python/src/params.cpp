// ricimaf.Params: the robot's parameters by their YAML names (docs/files.md "Parameter file",
// docs/model.md sections 3 and 13). Built from a file, a YAML text or a dict; every value is checked
// with the parameter-file loader's rules and reported with its sentences (without the file
// position, which a dict has not): the key list, the ranges and the required keys are the
// loader's own (io::detail::param_slots, from for_each_parameter and for_each_stepper_parameter).
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "ricimaf/io/csv.hpp"
#include "ricimaf/io/params_yaml.hpp"

#include "common.hpp"

namespace ricimaf_py {
namespace {

namespace iod = ricimaf::io::detail;

/// One parameter: the loader's slot, with its place in a ParamValues as an offset (the slots of
/// any ParamValues object are at the same offsets).
struct Slot {
  std::string full, section, name, allowed;
  std::ptrdiff_t offset;
  bool integer;
  ricimaf::Range range;
  bool required;
  bool driver = false; ///< stepper.driver: a word (ricimaf::kStepperDriverNames)
};

struct SlotTable {
  ParamValues probe;
  std::vector<iod::ParamSlot> loader; ///< the loader's slots (on `probe`), for its name lists
  std::vector<Slot> slots;
  std::string sections; ///< "geometry, inertia, motor, friction, stepper"
  SlotTable() : loader(iod::param_slots(probe.robot, probe.stepper)) {
    const char *base = reinterpret_cast<const char *>(&probe);
    for (const iod::ParamSlot &s : loader) {
      const char *at = s.driver    ? reinterpret_cast<const char *>(s.driver)
                       : s.integer ? reinterpret_cast<const char *>(s.integer)
                                   : reinterpret_cast<const char *>(s.value);
      slots.push_back({s.full, s.section, s.name, iod::allowed_text(s), at - base, s.integer != nullptr,
                       s.range, s.required, s.driver != nullptr});
    }
    sections = iod::list_names(loader, "");
  }
  const Slot *find(const std::string &full) const {
    for (const Slot &s : slots)
      if (s.full == full) return &s;
    return nullptr;
  }
  bool has_section(const std::string &section) const {
    for (const Slot &s : slots)
      if (s.section == section) return true;
    return false;
  }
  std::string keys_of(const std::string &section) const { return iod::list_names(loader, section); }
};

const SlotTable &table() {
  static const SlotTable *t = new SlotTable(); // never destroyed: used until the process ends
  return *t;
}

double &dref(ParamValues &p, const Slot &s) {
  return *reinterpret_cast<double *>(reinterpret_cast<char *>(&p) + s.offset);
}
int &iref(ParamValues &p, const Slot &s) {
  return *reinterpret_cast<int *>(reinterpret_cast<char *>(&p) + s.offset);
}
double dval(const ParamValues &p, const Slot &s) {
  return *reinterpret_cast<const double *>(reinterpret_cast<const char *>(&p) + s.offset);
}
int ival(const ParamValues &p, const Slot &s) {
  return *reinterpret_cast<const int *>(reinterpret_cast<const char *>(&p) + s.offset);
}

ricimaf::StepperDriver &drref(ParamValues &p, const Slot &s) {
  return *reinterpret_cast<ricimaf::StepperDriver *>(reinterpret_cast<char *>(&p) + s.offset);
}
ricimaf::StepperDriver drval(const ParamValues &p, const Slot &s) {
  return *reinterpret_cast<const ricimaf::StepperDriver *>(reinterpret_cast<const char *>(&p) + s.offset);
}

py::object value_of(const ParamValues &p, const Slot &s) {
  if (s.driver) return py::str(ricimaf::driver_name(drval(p, s)));
  if (s.integer) return py::int_(ival(p, s));
  return py::float_(dval(p, s));
}

bool is_stepper(const Slot &s) {
  return s.section == "stepper";
}

/// The loader's message for an unknown "section.name" or section.
std::string unknown_key_message(const std::string &full) {
  const SlotTable &t = table();
  const std::size_t dot = full.find('.');
  if (dot == std::string::npos)
    return "unknown key '" + full +
           "'; a parameter is named section.key (e.g. geometry.wheel_radius), the sections are " + t.sections;
  const std::string section = full.substr(0, dot);
  if (!t.has_section(section)) return "unknown section '" + section + "'; the sections are " + t.sections;
  return "unknown key " + full + "; the keys of " + section + " are " + t.keys_of(section);
}

std::string no_stepper_message(const std::string &full) {
  return full + ": these parameters have no stepper: section (has_stepper is False); set has_stepper = True "
                "first, or give the whole stepper section";
}

/// Sets one parameter from a Python value with the loader's checks and sentences: ValueError for a
/// value out of range, not finite or (rotor_teeth) not an integer; TypeError for what is not a
/// number at all (a str, None, a bool, a list).
void set_slot(ParamValues &p, const Slot &s, py::handle v) {
  if (s.driver) {
    if (!py::isinstance<py::str>(v))
      throw py::type_error(s.full + " = " + show_any(v) + " is a " + type_name(v) + "; expected " +
                           s.allowed);
    const std::string word = py::cast<std::string>(v);
    for (int k = 0; k < ricimaf::kStepperDriverCount; ++k)
      if (word == ricimaf::kStepperDriverNames[k]) {
        drref(p, s) = ricimaf::StepperDriver(k);
        return;
      }
    throw py::value_error(s.full + " = " + word + " is not allowed; allowed: " + s.allowed);
  }
  if (!is_real_number(v))
    throw py::type_error(s.full + " = " + show_any(v) + " is a " + type_name(v) + "; expected " + s.allowed);
  const std::string shown = show_number(v);
  if (s.integer) {
    if (!is_integral_number(v)) {
      // 50.0 or 5e1 in a file is "not an integer" too (io::detail::read_integer)
      throw py::value_error(s.full + " = " + shown + " is not an integer; expected " + s.allowed);
    }
    const py::int_ n(py::reinterpret_borrow<py::object>(v));
    long long value = 0;
    int overflow = 0;
    value = PyLong_AsLongLongAndOverflow(n.ptr(), &overflow);
    if (overflow != 0)
      value = overflow < 0 ? std::numeric_limits<long long>::min() : std::numeric_limits<long long>::max();
    const bool micro = s.range == ricimaf::Range::Microsteps;
    const long long lo = micro ? 0 : 1,
                    hi = micro ? ricimaf::kMaxMicrosteps : std::numeric_limits<int>::max();
    if (value < lo || value > hi)
      throw py::value_error(s.full + " = " + shown + " is out of range; allowed: " + s.allowed +
                            (value < lo || micro
                                 ? std::string()
                                 : " (at most " + std::to_string(std::numeric_limits<int>::max()) + ")"));
    iref(p, s) = int(value);
    return;
  }
  double x = 0.0;
  try {
    x = py::float_(py::reinterpret_borrow<py::object>(v));
  } catch (const py::error_already_set &) { // an int beyond the doubles: 10**400
    x = std::numeric_limits<double>::infinity();
  }
  if (!std::isfinite(x))
    throw py::value_error(s.full + " = " + shown + " is not finite; expected " + s.allowed);
  if (!ricimaf::in_range(x, s.range))
    throw py::value_error(s.full + " = " + shown +
                          " is out of range; allowed: " + ricimaf::range_text(s.range));
  dref(p, s) = x;
}

bool is_mapping(py::handle v) {
  static PyObject *mapping =
      py::object(py::module_::import("collections.abc").attr("Mapping")).release().ptr();
  return py::isinstance(v, py::handle(mapping));
}

std::string key_string(py::handle key) {
  if (!py::isinstance<py::str>(key))
    throw py::type_error("a parameter key must be a str, not " + show_any(key) + " (" + type_name(key) + ")");
  return py::cast<std::string>(key);
}

/// Applies a mapping of parameters to `p`: nested ({"geometry": {"wheel_radius": 0.04}}, as the
/// file) or flat ({"geometry.wheel_radius": 0.04}), or both. `fresh`: the mapping is a whole
/// parameter set (from_dict): `p` starts from the loader's neutral values, the required keys must
/// be there, and the stepper section is there exactly when the mapping has one. Otherwise (update)
/// the keys given change `p` and the others stay.
void apply_mapping(ParamValues &p, py::handle mapping, bool fresh) {
  const SlotTable &t = table();
  if (!is_mapping(mapping))
    throw py::type_error("parameters must be a mapping of the sections " + t.sections +
                         " (or of keys such as "
                         "geometry.wheel_radius), not " +
                         show_any(mapping) + " (" + type_name(mapping) + ")");
  std::vector<bool> seen(t.slots.size(), false);
  bool stepper_given = false;
  const auto set_key = [&](const std::string &full, py::handle value) {
    const Slot *s = t.find(full);
    if (s == nullptr) throw py::value_error(unknown_key_message(full));
    const std::size_t k = std::size_t(s - t.slots.data());
    if (seen[k]) throw py::value_error(full + " is given twice");
    seen[k] = true;
    if (is_stepper(*s)) {
      if (!fresh && !p.has_stepper) throw py::value_error(no_stepper_message(full));
      stepper_given = true;
    }
    set_slot(p, *s, value);
  };
  const py::object items = py::reinterpret_borrow<py::object>(mapping).attr("items")();
  for (const py::handle item : items) {
    const py::tuple kv = py::reinterpret_borrow<py::tuple>(item);
    const std::string key = key_string(kv[0]);
    const py::handle value = kv[1];
    if (key.find('.') != std::string::npos) {
      set_key(key, value);
      continue;
    }
    if (!t.has_section(key))
      throw py::value_error("unknown section '" + key + "'; the sections are " + t.sections);
    if (key == "stepper") {
      if (!fresh && !p.has_stepper) throw py::value_error(no_stepper_message(key));
      stepper_given = true;
    }
    if (value.is_none()) continue; // "motor:" with nothing under it: every key takes its default
    if (!is_mapping(value))
      throw py::type_error("section " + key + " = " + show_any(value) + " is a " + type_name(value) +
                           "; expected a mapping of the keys " + t.keys_of(key));
    const py::object inner = py::reinterpret_borrow<py::object>(value).attr("items")();
    for (const py::handle entry : inner) {
      const py::tuple nv = py::reinterpret_borrow<py::tuple>(entry);
      const std::string name = key_string(nv[0]);
      if (!t.find(key + "." + name))
        throw py::value_error("unknown key " + key + "." + name + "; the keys of " + key + " are " +
                              t.keys_of(key));
      set_key(key + "." + name, nv[1]);
    }
  }
  if (!fresh) return;
  p.has_stepper = stepper_given;
  std::string missing;
  for (std::size_t k = 0; k < t.slots.size(); ++k) {
    const Slot &s = t.slots[k];
    if (s.required && !seen[k] && (!is_stepper(s) || p.has_stepper))
      missing += (missing.empty() ? "" : ", ") + s.full + " (" + s.allowed + ")";
  }
  if (!missing.empty()) throw py::value_error("missing required key(s): " + missing);
  if (p.has_stepper && !seen[std::size_t(t.find("stepper.run_current") - t.slots.data())])
    p.stepper.run_current =
        p.stepper.rated_current; // docs/model.md section 13: run_current defaults to rated_current
  if (p.has_stepper && !seen[std::size_t(t.find("stepper.voltage_gradient") - t.slots.data())])
    p.stepper.voltage_gradient = ricimaf::default_voltage_gradient(p.stepper); // docs/model.md 15: K_m
}

PyParams from_mapping(py::handle mapping) {
  ParamValues p(ricimaf::io::neutral_params());
  apply_mapping(p, mapping, true);
  return PyParams(p);
}

std::vector<const Slot *> present_slots(const ParamValues &p) {
  std::vector<const Slot *> out;
  for (const Slot &s : table().slots)
    if (!is_stepper(s) || p.has_stepper) out.push_back(&s);
  return out;
}

const Slot &lookup(const ParamValues &p, const std::string &key) {
  const Slot *s = table().find(key);
  if (s == nullptr) throw py::key_error(unknown_key_message(key));
  if (is_stepper(*s) && !p.has_stepper) throw py::key_error(no_stepper_message(key));
  return *s;
}

py::dict to_dict(const ParamValues &p) {
  py::dict out;
  for (const Slot *s : present_slots(p)) {
    py::str section(s->section);
    if (!out.contains(section)) out[section] = py::dict();
    py::dict inner = out[section];
    inner[py::str(s->name)] = value_of(p, *s);
  }
  return out;
}

std::string to_yaml(const ParamValues &p) {
  std::string text;
  std::string section;
  for (const Slot *s : present_slots(p)) {
    if (s->section != section) {
      section = s->section;
      text += section + ":\n";
    }
    text += "  " + s->name + ": " +
            (s->driver    ? std::string(ricimaf::driver_name(drval(p, *s)))
             : s->integer ? std::to_string(ival(p, *s))
                          : ricimaf::io::format_number(dval(p, *s))) +
            "\n";
  }
  return text;
}

bool equal(const ParamValues &a, const ParamValues &b) {
  if (a.has_stepper != b.has_stepper) return false;
  for (const Slot &s : table().slots) {
    if (is_stepper(s) && !a.has_stepper) continue;
    if (s.driver    ? drval(a, s) != drval(b, s)
        : s.integer ? ival(a, s) != ival(b, s)
                    : dval(a, s) != dval(b, s))
      return false;
  }
  return true;
}

} // namespace

void bind_params(py::module_ &m) {
  py::class_<PyParams> cls(m, "Params", R"doc(
The robot's parameters (docs/model.md section 3; the optional stepper section, docs/model.md section 13),
in SI units, by the names of the parameter file: ``p["geometry.wheel_radius"]`` [m].

Always valid: building and every change are checked with the parameter-file loader's rules,
and a bad value raises ValueError with the loader's sentence (without the file position), e.g.
``geometry.caster_trail = 0 is out of range; allowed: a finite number > 0``; a value that is not
a number (a str, None, a bool) raises TypeError naming the key.

``Params()`` holds the RICIMAF values (data/params.yaml, stepper included); ``Params(mapping)``
is ``Params.from_dict(mapping)``.
)doc");
  cls.def(py::init<>())
      .def(py::init([](py::handle mapping) { return from_mapping(mapping); }), py::arg("values"),
           "The parameters of a mapping (see from_dict).")
      .def_static("from_dict", &from_mapping, py::arg("values"), R"doc(
Parameters from a mapping shaped like the file, ``{"geometry": {"wheel_radius": 0.04, ...}, ...}``,
or with flat keys ``{"geometry.wheel_radius": 0.04, ...}``. As in a file: every geometry and
inertia key is required, a missing motor or friction key takes its neutral value (rotor_inertia
0 kg m^2, gear_ratio 1, axle_viscous and swivel_viscous 0 N m s/rad, ground_mu 0.8), and a
stepper section, when given, needs every key but run_current (default: rated_current).
)doc")
      .def_static(
          "from_file",
          [](py::handle path) { return PyParams(ricimaf::io::load_params_file(path_text(path))); },
          py::arg("path"),
          "Parameters from a YAML parameter file; ValueError with the loader's message (file:line:col, key, "
          "value, "
          "what is allowed).")
      .def_static(
          "from_yaml",
          [](const std::string &text, const std::string &name) {
            return PyParams(ricimaf::io::parse_params(text, name));
          },
          py::arg("text"), py::arg("name") = "<string>",
          "Parameters from the text of a parameter file (`name` is the file name in messages).")
      .def(
          "__getitem__",
          [](const PyParams &self, const std::string &key) {
            return value_of(self.params, lookup(self.params, key));
          },
          py::arg("key"),
          "The value of a parameter by its file name, e.g. 'geometry.wheel_radius' [SI units].")
      .def(
          "__setitem__",
          [](PyParams &self, const std::string &key, py::handle value) {
            const Slot &s = lookup(self.params, key);
            ParamValues p = self.params;
            set_slot(p, s, value);
            self.assign(p);
          },
          py::arg("key"), py::arg("value"), "Changes one parameter, checked with the loader's rules.")
      .def("__contains__",
           [](const PyParams &self, py::handle key) {
             if (!py::isinstance<py::str>(key)) return false;
             const Slot *s = table().find(py::cast<std::string>(key));
             return s != nullptr && (!is_stepper(*s) || self.params.has_stepper);
           })
      .def("__len__", [](const PyParams &self) { return present_slots(self.params).size(); })
      .def(
          "keys",
          [](const PyParams &self) {
            py::list out;
            for (const Slot *s : present_slots(self.params))
              out.append(py::str(s->full));
            return out;
          },
          "The parameter names in file order ('geometry.wheel_radius', ...; the stepper keys when "
          "has_stepper).")
      .def("__iter__",
           [](const PyParams &self) {
             py::list out;
             for (const Slot *s : present_slots(self.params))
               out.append(py::str(s->full));
             return py::iter(out);
           })
      .def(
          "items",
          [](const PyParams &self) {
            py::list out;
            for (const Slot *s : present_slots(self.params))
              out.append(py::make_tuple(py::str(s->full), value_of(self.params, *s)));
            return out;
          },
          "(name, value) pairs in file order.")
      .def(
          "get",
          [](const PyParams &self, const std::string &key, py::object fallback) -> py::object {
            const Slot *s = table().find(key);
            if (s == nullptr || (is_stepper(*s) && !self.params.has_stepper)) return fallback;
            return value_of(self.params, *s);
          },
          py::arg("key"), py::arg("default") = py::none())
      .def(
          "update",
          [](PyParams &self, py::handle mapping) {
            ParamValues p = self.params;
            apply_mapping(p, mapping, false);
            self.assign(p);
          },
          py::arg("values"),
          "Changes the parameters of a mapping (flat or nested keys), all or none: checked first.")
      .def(
          "replace",
          [](const PyParams &self, py::handle mapping) {
            ParamValues p = self.params;
            apply_mapping(p, mapping, false);
            return PyParams(p);
          },
          py::arg("values"), "A copy with the parameters of a mapping changed (flat or nested keys).")
      .def(
          "to_dict", [](const PyParams &self) { return to_dict(self.params); },
          "The parameters as the file's nested mapping {section: {key: value}}.")
      .def(
          "to_yaml", [](const PyParams &self) { return to_yaml(self.params); },
          "The text of a parameter file with these values (every key, full precision).")
      .def_property(
          "has_stepper", [](const PyParams &self) { return self.params.has_stepper; },
          [](PyParams &self, bool on) {
            ParamValues p = self.params;
            p.has_stepper = on;
            self.assign(p);
          },
          "Whether the parameters have the stepper section (docs/model.md section 13). Setting it True keeps "
          "the "
          "stepper values held (the RICIMAF motor unless changed).")
      .def_property_readonly(
          "total_mass", [](const PyParams &self) { return self.params.robot.total_mass(); },
          "m = m_c + 2 m_w + m_f + m_cw [kg] (docs/model.md section 10).")
      .def("__eq__",
           [](const PyParams &a, py::handle b) {
             if (!py::isinstance<PyParams>(b)) return false;
             return equal(a.params, py::cast<const PyParams &>(b).params);
           })
      .def("__copy__", [](const PyParams &self) { return PyParams(self); })
      .def(
          "__deepcopy__", [](const PyParams &self, py::handle) { return PyParams(self); }, py::arg("memo"))
      .def("copy", [](const PyParams &self) { return PyParams(self); })
      .def("__repr__",
           [](const PyParams &self) {
             std::string r = "ricimaf.Params({";
             bool first = true;
             for (const Slot *s : present_slots(self.params)) {
               r +=
                   (first ? "'" : ", '") + s->full + "': " + std::string(py::repr(value_of(self.params, *s)));
               first = false;
             }
             return r + "})";
           })
      .def(py::pickle(
          [](const PyParams &self) {
            py::list values;
            for (const Slot &s : table().slots)
              values.append(value_of(self.params, s));
            return py::make_tuple(values, self.params.has_stepper);
          },
          [](py::tuple state) {
            if (state.size() != 2) throw py::value_error("ricimaf.Params: bad pickle state");
            ParamValues p;
            const py::list values = state[0];
            const SlotTable &t = table();
            if (values.size() != t.slots.size()) throw py::value_error("ricimaf.Params: bad pickle state");
            for (std::size_t k = 0; k < t.slots.size(); ++k) {
              if (t.slots[k].driver)
                set_slot(p, t.slots[k], values[k]);
              else if (t.slots[k].integer)
                iref(p, t.slots[k]) = py::cast<int>(values[k]);
              else
                dref(p, t.slots[k]) = py::cast<double>(values[k]);
            }
            p.has_stepper = py::cast<bool>(state[1]);
            return PyParams(p); // validated again
          }));
  cls.attr("__hash__") = py::none();
}

} // namespace ricimaf_py
