// ricimaf.Scenario and ricimaf.Motion: the inputs of `simulate` and `inverse` (docs/files.md
// "Scenario file", "Motion file"). A dict is written out as a YAML document and read by the file
// loader itself (io::parse_scenario, io::parse_motion), so it is checked by the same rules and
// reported with the same sentences; only the file position is left out of the message.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/run/output_times.hpp"

#include "common.hpp"

namespace ricimaf_py {

bool is_mapping(py::handle v) {
  static PyObject *mapping =
      py::object(py::module_::import("collections.abc").attr("Mapping")).release().ptr();
  return py::isinstance(v, py::handle(mapping));
}

namespace {

std::string yaml_quoted(const std::string &s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

} // namespace

void emit_yaml(std::string &out, py::handle v, const std::string &path, bool text, int depth) {
  if (depth > 8) throw py::type_error(path + " is nested too deeply for an input file");
  if (v.is_none()) {
    out += "null";
    return;
  }
  if (text && PyBool_Check(v.ptr())) {
    out += v.ptr() == Py_True ? "true" : "false";
    return;
  }
  if (text && py::isinstance<py::str>(v)) {
    out += yaml_quoted(py::cast<std::string>(v));
    return;
  }
  if (is_real_number(v)) {
    out += show_number(v);
    return;
  }
  if (is_mapping(v)) {
    out += "{";
    bool first = true;
    for (const py::handle item : py::reinterpret_borrow<py::object>(v).attr("items")()) {
      const py::tuple kv = py::reinterpret_borrow<py::tuple>(item);
      if (!py::isinstance<py::str>(kv[0]))
        throw py::type_error((path.empty() ? std::string("a") : path + ": a") + " key must be a str, not " +
                             show_any(kv[0]) + " (" + type_name(kv[0]) + ")");
      const std::string key = py::cast<std::string>(kv[0]);
      out += (first ? "" : ", ") + yaml_quoted(key) + ": ";
      first = false;
      emit_yaml(out, kv[1], path.empty() ? key : path + "." + key, text, depth + 1);
    }
    out += "}";
    return;
  }
  if (py::isinstance<py::array>(v)) {
    const py::array a = py::reinterpret_borrow<py::array>(v);
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
      throw py::type_error(path + " is an array of dtype " + std::string(py::str(a.dtype())) +
                           "; expected real numbers");
    emit_yaml(out, a.attr("tolist")(), path, text, depth);
    return;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    out += "[";
    std::size_t i = 0;
    for (const py::handle item : v) {
      out += i == 0 ? "" : ", ";
      emit_yaml(out, item, path + "[" + std::to_string(i) + "]", text, depth + 1);
      ++i;
    }
    out += "]";
    return;
  }
  throw py::type_error(path + " = " + show_any(v) + " is a " + type_name(v) +
                       (text ? "; expected a number, a str, a bool, a list or a mapping"
                             : "; expected a number, a list or a mapping"));
}

std::string path_text(py::handle path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

py::array_t<double> vector_array(const double *v, py::ssize_t n) {
  py::array_t<double> a(n);
  std::copy(v, v + n, a.mutable_data());
  return a;
}

py::array_t<double> output_times(double duration, double step) {
  const ricimaf::run::OutputTimes times(duration, step);
  py::array_t<double> a(py::ssize_t(times.count()));
  double *w = a.mutable_data();
  for (std::size_t k = 0; k < times.count(); ++k)
    w[k] = times.time(k);
  return a;
}

namespace {

/// Runs a loader on a dict written as YAML: its InputError as ValueError without the position.
template <typename Loader>
auto load_mapping(py::handle mapping, const char *what, const char *source, Loader &&load) {
  if (!is_mapping(mapping))
    throw py::type_error(std::string("a ") + what +
                         " must be a mapping (duration, output_step, initial, ...), not " +
                         show_any(mapping) + " (" + type_name(mapping) + ")");
  std::string text;
  emit_yaml(text, mapping, "", false);
  try {
    return load(text, std::string(source));
  } catch (const ricimaf::io::InputError &e) {
    throw py::value_error(strip_source(e.what(), source));
  }
}

py::array_t<double> breakpoint_array(const std::vector<ricimaf::Breakpoint> &bps) {
  py::array_t<double> a({py::ssize_t(bps.size()), py::ssize_t(3)});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < bps.size(); ++i) {
    w(py::ssize_t(i), 0) = bps[i].t;
    w(py::ssize_t(i), 1) = bps[i].right;
    w(py::ssize_t(i), 2) = bps[i].left;
  }
  return a;
}

py::list breakpoint_list(const std::vector<ricimaf::Breakpoint> &bps) {
  py::list out;
  for (const ricimaf::Breakpoint &b : bps)
    out.append(py::make_tuple(b.t, b.right, b.left));
  return out;
}

std::vector<ricimaf::Breakpoint> breakpoints_from(py::handle list) {
  std::vector<ricimaf::Breakpoint> out;
  for (const py::handle item : list) {
    const py::tuple b = py::cast<py::tuple>(item);
    out.push_back({py::cast<double>(b[0]), py::cast<double>(b[1]), py::cast<double>(b[2])});
  }
  return out;
}

py::dict initial_dict(const ricimaf::Vector7<double> &q0, const ricimaf::Vector2<double> *eta0) {
  py::dict d;
  for (int i = 0; i < ricimaf::NQ; ++i)
    d[ricimaf::layout::coordinates[i].name] = q0[i];
  if (eta0 != nullptr) {
    d["dtheta_r"] = (*eta0)[0];
    d["dtheta_l"] = (*eta0)[1];
  }
  return d;
}

} // namespace

void bind_inputs(py::module_ &m) {
  using ricimaf::run::Motion;
  using ricimaf::run::Scenario;

  py::class_<PyScenario, std::shared_ptr<PyScenario>> sc(m, "Scenario", R"doc(
A `simulate` input (docs/files.md "Scenario file"): torques in. Immutable.

duration [s] and output_step [s] (rows at t = 0, output_step, ..., duration); the initial state
q(0) = (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad] and wheel rates (dtheta_r,
dtheta_l)(0) [rad/s] (keys of ``initial``, each 0 when left out); the torque breakpoints
[t, tau_r, tau_l] in s and N m, strictly increasing t, linear between them and held outside.

Built from a file (``Scenario.from_file``), a YAML text, a dict shaped like the file
(``Scenario.from_dict``), or ``Scenario(duration, output_step, torque, initial=None)``; checked
by the file loader's rules (ValueError with its sentence, without the file position; TypeError
for a value that is not a number, a list or a mapping).
)doc");
  const auto scenario_from_dict = [](py::handle d) {
    auto s = std::make_shared<PyScenario>();
    s->value = load_mapping(d, "scenario", "scenario", ricimaf::io::parse_scenario);
    return s;
  };
  sc.def(py::init([scenario_from_dict](py::handle duration, py::handle output_step, py::handle torque,
                                       py::handle initial) {
           py::dict d;
           d["duration"] = duration;
           d["output_step"] = output_step;
           if (!initial.is_none()) d["initial"] = initial;
           d["torque"] = torque;
           return scenario_from_dict(d);
         }),
         py::arg("duration"), py::arg("output_step"), py::arg("torque"), py::arg("initial") = py::none(),
         "duration [s], output_step [s], torque: breakpoints [[t, tau_r, tau_l], ...] [s, N m], initial: a "
         "mapping "
         "of x, y, psi, theta_r, theta_l, sigma, theta_c [m, rad], dtheta_r, dtheta_l [rad/s].")
      .def_static("from_dict", scenario_from_dict, py::arg("values"),
                  "A scenario from a mapping with the file's keys (duration, output_step, initial, torque).")
      .def_static(
          "from_file",
          [](py::handle path) {
            auto s = std::make_shared<PyScenario>();
            s->value = ricimaf::io::load_scenario_file(path_text(path));
            return s;
          },
          py::arg("path"), "A scenario from a YAML file; ValueError with the loader's message.")
      .def_static(
          "from_yaml",
          [](const std::string &text, const std::string &name) {
            auto s = std::make_shared<PyScenario>();
            s->value = ricimaf::io::parse_scenario(text, name);
            return s;
          },
          py::arg("text"), py::arg("name") = "<string>", "A scenario from the text of a scenario file.")
      .def_property_readonly(
          "duration", [](const PyScenario &s) { return s.value.duration; }, "[s]")
      .def_property_readonly(
          "output_step", [](const PyScenario &s) { return s.value.output_step; }, "[s]")
      .def_property_readonly(
          "q0", [](const PyScenario &s) { return vector_array(s.value.q0.data(), 7); },
          "q(0) = (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad], a copy.")
      .def_property_readonly(
          "eta0", [](const PyScenario &s) { return vector_array(s.value.eta0.data(), 2); },
          "(dtheta_r, dtheta_l)(0) [rad/s], a copy.")
      .def_property_readonly(
          "torque", [](const PyScenario &s) { return breakpoint_array(s.value.torque); },
          "The breakpoints as an (n, 3) array of [t, tau_r, tau_l] [s, N m], a copy.")
      .def_property_readonly(
          "times", [](const PyScenario &s) { return output_times(s.value.duration, s.value.output_step); },
          "The output times [s] (docs/files.md: k output_step while <= duration, and duration).")
      .def(
          "to_dict",
          [](const PyScenario &s) {
            py::dict d;
            d["duration"] = s.value.duration;
            d["output_step"] = s.value.output_step;
            d["initial"] = initial_dict(s.value.q0, &s.value.eta0);
            d["torque"] = breakpoint_list(s.value.torque);
            return d;
          },
          "The scenario as a mapping with the file's keys (from_dict reads it back).")
      .def("__repr__",
           [](const PyScenario &s) {
             return "ricimaf.Scenario(duration=" + std::string(py::repr(py::float_(s.value.duration))) +
                    ", output_step=" + std::string(py::repr(py::float_(s.value.output_step))) + ", " +
                    std::to_string(s.value.torque.size()) + " torque breakpoints)";
           })
      .def(py::pickle(
          [](const PyScenario &s) {
            return py::make_tuple(s.value.duration, s.value.output_step,
                                  std::vector<double>(s.value.q0.data(), s.value.q0.data() + 7),
                                  std::vector<double>(s.value.eta0.data(), s.value.eta0.data() + 2),
                                  breakpoint_list(s.value.torque));
          },
          [](py::tuple t) {
            auto s = std::make_shared<PyScenario>();
            s->value.duration = py::cast<double>(t[0]);
            s->value.output_step = py::cast<double>(t[1]);
            const auto q0 = py::cast<std::vector<double>>(t[2]);
            const auto eta0 = py::cast<std::vector<double>>(t[3]);
            if (q0.size() != 7 || eta0.size() != 2)
              throw py::value_error("ricimaf.Scenario: bad pickle state");
            for (int i = 0; i < 7; ++i)
              s->value.q0[i] = q0[std::size_t(i)];
            s->value.eta0 = {eta0[0], eta0[1]};
            s->value.torque = breakpoints_from(t[4]);
            return s;
          }));

  py::class_<PyMotion, std::shared_ptr<PyMotion>> mo(m, "Motion", R"doc(
An `inverse` input (docs/files.md "Motion file"): commanded wheel rates in. Immutable.

duration [s], output_step [s]; the initial configuration (``initial``: x, y, psi, theta_r,
theta_l, sigma, theta_c [m, rad], each 0 when left out; no wheel rates: the profile gives them);
the wheel-rate breakpoints [t, dtheta_r, dtheta_l] in s and rad/s, strictly increasing t.
Built and checked as Scenario.
)doc");
  const auto motion_from_dict = [](py::handle d) {
    auto s = std::make_shared<PyMotion>();
    s->value = load_mapping(d, "motion", "motion", ricimaf::io::parse_motion);
    return s;
  };
  mo.def(py::init([motion_from_dict](py::handle duration, py::handle output_step, py::handle wheel_rates,
                                     py::handle initial) {
           py::dict d;
           d["duration"] = duration;
           d["output_step"] = output_step;
           if (!initial.is_none()) d["initial"] = initial;
           d["wheel_rates"] = wheel_rates;
           return motion_from_dict(d);
         }),
         py::arg("duration"), py::arg("output_step"), py::arg("wheel_rates"), py::arg("initial") = py::none(),
         "duration [s], output_step [s], wheel_rates: breakpoints [[t, dtheta_r, dtheta_l], ...] [s, rad/s], "
         "initial: a mapping of x, y, psi, theta_r, theta_l, sigma, theta_c [m, rad].")
      .def_static(
          "from_dict", motion_from_dict, py::arg("values"),
          "A motion from a mapping with the file's keys (duration, output_step, initial, wheel_rates).")
      .def_static(
          "from_file",
          [](py::handle path) {
            auto s = std::make_shared<PyMotion>();
            s->value = ricimaf::io::load_motion_file(path_text(path));
            return s;
          },
          py::arg("path"), "A motion from a YAML file; ValueError with the loader's message.")
      .def_static(
          "from_yaml",
          [](const std::string &text, const std::string &name) {
            auto s = std::make_shared<PyMotion>();
            s->value = ricimaf::io::parse_motion(text, name);
            return s;
          },
          py::arg("text"), py::arg("name") = "<string>", "A motion from the text of a motion file.")
      .def_property_readonly(
          "duration", [](const PyMotion &s) { return s.value.duration; }, "[s]")
      .def_property_readonly(
          "output_step", [](const PyMotion &s) { return s.value.output_step; }, "[s]")
      .def_property_readonly(
          "q0", [](const PyMotion &s) { return vector_array(s.value.q0.data(), 7); },
          "q(0) = (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad], a copy.")
      .def_property_readonly(
          "wheel_rates", [](const PyMotion &s) { return breakpoint_array(s.value.wheel_rates); },
          "The breakpoints as an (n, 3) array of [t, dtheta_r, dtheta_l] [s, rad/s], a copy.")
      .def_property_readonly(
          "times", [](const PyMotion &s) { return output_times(s.value.duration, s.value.output_step); },
          "The output times [s].")
      .def(
          "to_dict",
          [](const PyMotion &s) {
            py::dict d;
            d["duration"] = s.value.duration;
            d["output_step"] = s.value.output_step;
            d["initial"] = initial_dict(s.value.q0, nullptr);
            d["wheel_rates"] = breakpoint_list(s.value.wheel_rates);
            return d;
          },
          "The motion as a mapping with the file's keys (from_dict reads it back).")
      .def("__repr__",
           [](const PyMotion &s) {
             return "ricimaf.Motion(duration=" + std::string(py::repr(py::float_(s.value.duration))) +
                    ", output_step=" + std::string(py::repr(py::float_(s.value.output_step))) + ", " +
                    std::to_string(s.value.wheel_rates.size()) + " wheel-rate breakpoints)";
           })
      .def(py::pickle(
          [](const PyMotion &s) {
            return py::make_tuple(s.value.duration, s.value.output_step,
                                  std::vector<double>(s.value.q0.data(), s.value.q0.data() + 7),
                                  breakpoint_list(s.value.wheel_rates));
          },
          [](py::tuple t) {
            auto s = std::make_shared<PyMotion>();
            s->value.duration = py::cast<double>(t[0]);
            s->value.output_step = py::cast<double>(t[1]);
            const auto q0 = py::cast<std::vector<double>>(t[2]);
            if (q0.size() != 7) throw py::value_error("ricimaf.Motion: bad pickle state");
            for (int i = 0; i < 7; ++i)
              s->value.q0[i] = q0[std::size_t(i)];
            s->value.wheel_rates = breakpoints_from(t[3]);
            return s;
          }));
}

} // namespace ricimaf_py
