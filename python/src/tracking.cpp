// ricimaf.Tracking: the input of `track` (docs/files.md "Closed-loop tracking"). Read from a
// tracking file, its YAML text, or a dict shaped like it, which is written out as YAML and read by
// the file loader itself (io::parse_tracking, io::read_tracking_files): the same rules, the same
// sentences, without the file position for a dict. The files it names (a samples CSV, the
// controller's parameter file) are read when it is built, so a prepared run touches no file.
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/schema.hpp"
#include "ricimaf/io/tracking_yaml.hpp"
#include "ricimaf/io/yaml_number.hpp"

#include "common.hpp"

namespace ricimaf_py {
namespace {

using ricimaf::io::InputError;

/// Parses `text` as a tracking file named `name` (relative paths from `base_dir`) and reads the
/// files it names. `from_mapping`: the messages lose the (meaningless) position in the YAML text.
/// base_dir is made absolute first (from the working directory now), and with it the samples
/// file and controller.params: a Tracking means the same files after a chdir, on a Dask worker
/// that starts elsewhere, and in Tracking.from_dict(t.to_dict(), base_dir=t.base_dir).
std::shared_ptr<PyTracking> build(const std::string &text, const std::string &name,
                                  const std::string &relative_base_dir, bool from_mapping) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(relative_base_dir, ec);
  if (ec)
    throw py::value_error("base_dir = '" + relative_base_dir + "': cannot be made absolute: " + ec.message());
  std::string base_dir = absolute.lexically_normal().string();
  if (base_dir.size() > 1 && base_dir.back() == '/') base_dir.pop_back(); // "/run/." normalises to "/run/"
  auto t = std::make_shared<PyTracking>();
  try {
    t->value = ricimaf::io::parse_tracking(text, name, base_dir);
    ricimaf::io::read_tracking_files(t->value, name);
    if (!t->value.controller_params_file.empty())
      t->controller =
          std::make_shared<const PyParams>(ricimaf::io::load_params_file(t->value.controller_params_file));
  } catch (const InputError &e) {
    if (from_mapping) throw py::value_error(strip_source(e.what(), name));
    throw py::value_error(e.what());
  }
  t->text = text;
  t->name = name;
  t->base_dir = base_dir;
  return t;
}

/// A YAML scalar as Python reads it back: quoted text as str; plain null, true/false as None and
/// bool; a decimal integer as int; any other number as the loader reads it
/// (io::detail::parse_number: .inf, .nan, hex, ...) as float; else str.
py::object scalar_value(const YAML::Node &n) {
  const std::string s = n.Scalar();
  if (n.Tag() == "!") return py::str(s);
  if (s == "~" || s == "null" || s == "Null" || s == "NULL" || s.empty()) return py::none();
  if (s == "true" || s == "True" || s == "TRUE") return py::bool_(true);
  if (s == "false" || s == "False" || s == "FALSE") return py::bool_(false);
  char *end = nullptr;
  errno = 0;
  const long long i = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() && *end == '\0' && errno == 0) return py::int_(i);
  double d = 0.0;
  if (ricimaf::io::detail::parse_number(s, d)) return py::float_(d);
  return py::str(s);
}

py::object node_value(const YAML::Node &n) {
  if (n.IsMap()) {
    py::dict d;
    for (const auto &kv : n)
      d[py::str(kv.first.Scalar())] = node_value(kv.second);
    return std::move(d);
  }
  if (n.IsSequence()) {
    py::list l;
    for (const auto &item : n)
      l.append(node_value(item));
    return std::move(l);
  }
  if (n.IsScalar()) return scalar_value(n);
  return py::none();
}

const char *drive_name(const ricimaf::tracking::DriveSettingsTpl<double> &d) {
  return ricimaf::tracking::choice_name(d);
}

const char *reference_name(ricimaf::tracking::ReferenceKind k) {
  switch (k) {
  case ricimaf::tracking::ReferenceKind::Lemniscate:
    return "lemniscate";
  case ricimaf::tracking::ReferenceKind::Samples:
    return "samples";
  default:
    return "circle";
  }
}

/// {gain: value} of the outer loop a tracking input holds (the names of its registry entry).
py::dict outer_gains(const ricimaf::tracking::OuterLoopSettingsTpl<double> &outer) {
  py::dict d;
  ricimaf::tracking::visit_choice(outer, [&](const auto &loop) {
    std::decay_t<decltype(loop)>::for_each_setting(
        loop, [&](const ricimaf::tracking::Setting &s, double value) { d[py::str(s.name)] = value; });
  });
  return d;
}

/// {outer loop: {gain: {"unit", "range", "default"}}}, from the registry (tracking/outer_loops.hpp).
py::dict outer_loops() {
  using Loops = ricimaf::tracking::OuterLoopSettingsTpl<double>;
  py::dict out;
  ricimaf::tracking::for_each_alternative<Loops>([&](auto tag) {
    using A = typename decltype(tag)::type;
    const A defaults{};
    py::dict gains;
    A::for_each_setting(defaults, [&](const ricimaf::tracking::Setting &s, double value) {
      py::dict g;
      g["unit"] = s.unit;
      g["range"] = ricimaf::tracking::bound_text(s.bound);
      g["default"] = value;
      gains[py::str(s.name)] = g;
    });
    out[py::str(A::kName)] = gains;
  });
  return out;
}

} // namespace

void bind_tracking(py::module_ &m) {
  m.def("outer_loops", &outer_loops,
        "The outer loops a tracking input may name (controller.outer), each with its gains: "
        "{name: {gain: {\"unit\", \"range\", \"default\"}}}, from the C++ registry "
        "(tracking/outer_loops.hpp).");
  py::class_<PyTracking, std::shared_ptr<PyTracking>> cls(m, "Tracking", R"doc(
A `track` input (docs/files.md "Closed-loop tracking"; docs/model.md section 14): the reference, the
controller (outer loop, gains, period, limits, sensing) and the drive. Immutable.

Built from a tracking file (``Tracking.from_file``), its YAML text (``Tracking.from_yaml``) or a
dict shaped like the file (``Tracking.from_dict``), each checked by the file loader's rules
(ValueError with its message, naming the key). Relative paths in it (a samples reference's CSV,
``controller.params``) are taken from the file's directory, or from ``base_dir``; those files are
read when the Tracking is built. ``to_dict()`` gives the file's keys back, so that a sweep can
change one (``Tracking.from_dict(d, base_dir=t.base_dir)``).
)doc");
  const auto from_dict = [](py::handle values, py::handle base_dir) {
    if (!is_mapping(values))
      throw py::type_error("a tracking input must be a mapping (duration, output_step, initial, reference, "
                           "controller, drive), not " +
                           show_any(values) + " (" + type_name(values) + ")");
    std::string text;
    emit_yaml(text, values, "", true);
    return build(text, "tracking", base_dir.is_none() ? std::string(".") : path_text(base_dir), true);
  };
  cls.def_static(
         "from_dict", from_dict, py::arg("values"), py::arg("base_dir") = py::none(),
         "A tracking input from a mapping with the file's keys; relative paths from base_dir (default: "
         "the working directory), which is made absolute.")
      .def_static(
          "from_file",
          [](py::handle path) {
            const std::string p = path_text(path);
            std::string text;
            try {
              text = ricimaf::io::detail::read_text_file(p, "tracking file");
            } catch (const InputError &e) {
              throw py::value_error(e.what());
            }
            const std::string dir = std::filesystem::path(p).parent_path().string();
            return build(text, p, dir.empty() ? std::string(".") : dir, false);
          },
          py::arg("path"), "A tracking input from a YAML file; ValueError with the loader's message.")
      .def_static(
          "from_yaml",
          [](const std::string &text, const std::string &name, py::handle base_dir) {
            return build(text, name, base_dir.is_none() ? std::string(".") : path_text(base_dir), false);
          },
          py::arg("text"), py::arg("name") = "<string>", py::arg("base_dir") = py::none(),
          "A tracking input from the text of a tracking file; relative paths from base_dir (default: the "
          "working directory).")
      .def_property_readonly(
          "duration", [](const PyTracking &t) { return t.value.duration; }, "[s]")
      .def_property_readonly(
          "output_step", [](const PyTracking &t) { return t.value.output_step; }, "[s]")
      .def_property_readonly(
          "q0", [](const PyTracking &t) { return vector_array(t.value.q0.data(), 7); },
          "The robot's q(0) = (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad], a copy.")
      .def_property_readonly(
          "eta0", [](const PyTracking &t) { return vector_array(t.value.eta0.data(), 2); },
          "The robot's wheel rates at t = 0 [rad/s], a copy.")
      .def_property_readonly(
          "times", [](const PyTracking &t) { return output_times(t.value.duration, t.value.output_step); },
          "The output times [s].")
      .def_property_readonly(
          "drive", [](const PyTracking &t) { return drive_name(t.value.drive); },
          "\"stepper\" or \"torque\".")
      .def_property_readonly(
          "reference", [](const PyTracking &t) { return reference_name(t.value.reference_kind); },
          "\"circle\", \"lemniscate\" or \"samples\".")
      .def_property_readonly(
          "period", [](const PyTracking &t) { return t.value.controller.period; }, "The control period [s].")
      .def_property_readonly(
          "outer",
          [](const PyTracking &t) { return ricimaf::tracking::choice_name(t.value.controller.outer); },
          "The outer loop (controller.outer): one of the keys of ricimaf.outer_loops().")
      .def_property_readonly(
          "gains", [](const PyTracking &t) { return outer_gains(t.value.controller.outer); },
          "The outer loop's gains {name: value}, the defaults filled in (ricimaf.outer_loops()).")
      .def_property_readonly(
          "controller_params",
          [](const PyTracking &t) -> py::object {
            if (!t.controller) return py::none();
            return py::cast(PyParams(*t.controller));
          },
          "The controller's own parameters (controller.params, a copy), or None: the controller uses the "
          "robot's.")
      .def_property_readonly(
          "base_dir", [](const PyTracking &t) { return t.base_dir; },
          "The directory relative paths in it are taken from, absolute (made so from the working "
          "directory when the Tracking was built).")
      .def(
          "to_dict",
          [](const PyTracking &t) {
            try {
              return node_value(YAML::Load(t.text));
            } catch (const YAML::Exception &e) {
              throw py::value_error(std::string("ricimaf.Tracking: its text no longer parses: ") + e.what());
            }
          },
          "The input as a mapping with the file's keys (from_dict reads it back; pass base_dir for relative "
          "paths).")
      .def("__repr__",
           [](const PyTracking &t) {
             return "ricimaf.Tracking(" + std::string(reference_name(t.value.reference_kind)) + ", " +
                    drive_name(t.value.drive) +
                    " drive, duration=" + std::string(py::repr(py::float_(t.value.duration))) +
                    ", period=" + std::string(py::repr(py::float_(t.value.controller.period))) + ")";
           })
      .def(py::pickle(
          [](const PyTracking &t) {
            py::list samples;
            for (const auto &s : t.value.samples)
              samples.append(py::make_tuple(s.t, s.x, s.y, s.psi, s.v, s.omega));
            py::object controller = t.controller ? py::cast(PyParams(*t.controller)) : py::none();
            return py::make_tuple(t.text, t.name, t.base_dir, samples, controller);
          },
          [](py::tuple state) {
            if (state.size() != 5) throw py::value_error("ricimaf.Tracking: bad pickle state");
            // the files it named were read when it was built: their contents come with the state
            auto t = std::make_shared<PyTracking>();
            t->text = py::cast<std::string>(state[0]);
            t->name = py::cast<std::string>(state[1]);
            t->base_dir = py::cast<std::string>(state[2]);
            try {
              t->value = ricimaf::io::parse_tracking(t->text, t->name, t->base_dir);
            } catch (const InputError &e) {
              throw py::value_error(e.what());
            }
            for (const py::handle item : py::reinterpret_borrow<py::list>(state[3])) {
              const auto v = py::cast<std::vector<double>>(item);
              if (v.size() != 6) throw py::value_error("ricimaf.Tracking: bad pickle state");
              t->value.samples.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
            }
            if (!state[4].is_none())
              t->controller = std::make_shared<const PyParams>(py::cast<PyParams>(state[4]));
            return t;
          }));
}

} // namespace ricimaf_py
