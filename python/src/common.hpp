// ricimaf._core: what the binding's translation units share. The module is thin: parameters and
// inputs (params.cpp, inputs.cpp), the core functions on NumPy arrays (functions.cpp), and the
// commands of ricimaf/commands/ run into a column buffer with the GIL released (runs.cpp).
#pragma once

#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "ricimaf/drive_params.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/tracking_input.hpp"

namespace ricimaf_py {

namespace py = pybind11;

/// The values a ricimaf.Params holds: the robot's, and the stepper section's even while the
/// section is switched off (`has_stepper` False), so that switching it on again brings them back
/// (the Python API's has_stepper). Default: the RICIMAF values with the stepper section.
struct ParamValues {
  ricimaf::Params robot;
  ricimaf::Stepper stepper;
  bool has_stepper = true;
  ParamValues() = default;
  explicit ParamValues(const ricimaf::DriveParams &p)
      : robot(p.robot), stepper(p.stepper.has_value() ? *p.stepper : ricimaf::Stepper{}),
        has_stepper(p.stepper.has_value()) {}
  /// The parameters as the library takes them (the stepper only when the section is on).
  ricimaf::DriveParams drive() const {
    ricimaf::DriveParams p;
    p.robot = robot;
    if (has_stepper)
      p.stepper = stepper;
    else
      p.stepper.reset();
    return p;
  }
};

/// ricimaf.Params: the parameters as the YAML file names them, always valid (every change is
/// checked with the loader's rules before it is made), and the model built from them.
struct PyParams {
  ParamValues params;
  ricimaf::DriveModel model;
  PyParams() = default;
  explicit PyParams(const ParamValues &p) : params(p), model(p.drive()) {}
  explicit PyParams(const ricimaf::DriveParams &p) : PyParams(ParamValues(p)) {}
  /// Replaces the parameters (validated by the DriveModelTpl constructor: InvalidParameter).
  void assign(const ParamValues &p) {
    model = ricimaf::DriveModel(p.drive());
    params = p;
  }
};

/// ricimaf.Scenario and ricimaf.Motion: immutable once built, held by shared_ptr so that a
/// prepared run keeps its input without touching Python objects while it integrates.
struct PyScenario {
  ricimaf::run::Scenario value;
};
struct PyMotion {
  ricimaf::run::Motion value;
};

/// ricimaf.Tracking: a `track` input (the tracking file), immutable; `controller` holds the
/// controller's own parameters when the file names them (controller.params), loaded when built.
struct PyTracking {
  ricimaf::run::Tracking value;
  std::shared_ptr<const PyParams> controller;
  std::string text, name, base_dir; ///< the YAML it was read from, for pickling and to_dict()
};

/// Whether a Python object is a collections.abc.Mapping.
bool is_mapping(py::handle value);

/// Appends a Python value to `out` as YAML flow text, for the file loaders to read: mappings,
/// sequences (lists, tuples, arrays), numbers (their repr: the loader then shows them as they
/// were given), None (null), and with `text` also str (quoted) and bool. Anything else is a
/// TypeError naming where it is (`path`, e.g. "controller.gains").
void emit_yaml(std::string &out, py::handle value, const std::string &path, bool text, int depth = 0);

/// os.fspath(path) as a std::string.
std::string path_text(py::handle path);

/// A 1-D float64 array, a copy of v[0..n).
py::array_t<double> vector_array(const double *v, py::ssize_t n);

/// The output times of a run [s] (run::OutputTimes).
py::array_t<double> output_times(double duration, double step);

/// The loader's message without its "source:line:col: " (or "source: ") prefix: what a dict-built
/// input reports, since it has no file position.
std::string strip_source(const std::string &message, const std::string &source);

/// How a value is shown in messages: a Python int as str(), a float as repr() (its shortest
/// round-trip form), non-finite floats as YAML writes them (.nan, .inf, -.inf), as the loader
/// shows the text of a file.
std::string show_number(py::handle value);
/// repr(value), cut to 60 characters, for wrong-kind messages.
std::string show_any(py::handle value);
/// The Python type name of a value ("str", "NoneType").
std::string type_name(py::handle value);
/// Whether a value is a real number for the parameters and inputs: an int or float (NumPy's
/// too), not a bool.
bool is_real_number(py::handle value);
bool is_integral_number(py::handle value);

void bind_layout(py::module_ &m);
void bind_params(py::module_ &m);
void bind_inputs(py::module_ &m);
void bind_functions(py::module_ &m);
void bind_tracking(py::module_ &m);
void bind_runs(py::module_ &m);

} // namespace ricimaf_py
