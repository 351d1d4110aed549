// ricimaf._core: the compiled part of the Python package ricimaf (python/ricimaf/__init__.py
// re-exports it with the pure-Python parts: results, sweeps, Dask).
#include <cmath>
#include <cstdio>
#include <string>

#include <pybind11/pybind11.h>

#include "ricimaf/io/yaml_number.hpp"
#include "ricimaf/layout.hpp"
#include "ricimaf/version.hpp"

#include "common.hpp"

namespace ricimaf_py {

std::string strip_source(const std::string &message, const std::string &source) {
  if (message.compare(0, source.size(), source) != 0) return message;
  std::size_t k = source.size();
  // ":line:col"
  for (int part = 0; part < 2 && k < message.size() && message[k] == ':'; ++part) {
    std::size_t j = k + 1;
    while (j < message.size() && message[j] >= '0' && message[j] <= '9')
      ++j;
    if (j == k + 1) break;
    k = j;
  }
  if (message.compare(k, 2, ": ") == 0) return message.substr(k + 2);
  return message;
}

bool is_integral_number(py::handle value) {
  if (PyBool_Check(value.ptr())) return false;
  // held for the life of the process (a static py::object would be released after finalisation)
  static PyObject *integral = py::object(py::module_::import("numbers").attr("Integral")).release().ptr();
  return py::isinstance(value, py::handle(integral));
}

bool is_real_number(py::handle value) {
  if (PyBool_Check(value.ptr())) return false;
  if (PyFloat_Check(value.ptr()) || PyLong_Check(value.ptr())) return true;
  static PyObject *real = py::object(py::module_::import("numbers").attr("Real")).release().ptr();
  return py::isinstance(value, py::handle(real));
}

std::string show_number(py::handle value) {
  if (is_integral_number(value)) return py::str(py::int_(py::reinterpret_borrow<py::object>(value)));
  double v = 0.0;
  try {
    v = py::float_(py::reinterpret_borrow<py::object>(value));
  } catch (const py::error_already_set &) {
    return show_any(value);
  }
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v < 0 ? "-.inf" : ".inf";
  return py::repr(py::float_(v));
}

std::string show_any(py::handle value) {
  std::string r = py::repr(value);
  if (r.size() > 60) r = r.substr(0, 57) + "...";
  return r;
}

std::string type_name(py::handle value) {
  return Py_TYPE(value.ptr())->tp_name;
}

namespace {
/// The names of `list` as a tuple; each name's unit into `units`.
template <std::size_t N>
py::tuple layout_names(const ricimaf::layout::Quantity (&list)[N], py::dict &units) {
  py::tuple out(N);
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = py::str(list[i].name);
    units[py::str(list[i].name)] = py::str(list[i].unit);
  }
  return out;
}
template <std::size_t N>
py::tuple layout_names(const char *const (&list)[N]) {
  py::tuple out(N);
  for (std::size_t i = 0; i < N; ++i)
    out[i] = py::str(list[i]);
  return out;
}
} // namespace

void bind_layout(py::module_ &m) {
  namespace layout = ricimaf::layout;
  py::dict units;
  m.attr("COORDINATES") = layout_names(layout::coordinates, units);
  m.attr("RATES") = layout_names(layout::rates, units);
  m.attr("TORQUES") = layout_names(layout::torques, units);
  m.attr("MULTIPLIERS") = layout_names(layout::multipliers, units);
  m.attr("NORMAL_LOADS") = layout_names(layout::normal_loads, units);
  m.attr("GRIPS") = layout_names(layout::grips, units);
  m.attr("WHEELS") = layout_names(layout::wheels);
  m.attr("CONTACTS") = layout_names(layout::contacts);
  m.attr("UNITS") = units;
}

/// identify(): python/src/identify.cpp (docs/model.md section 16).
void bind_identify(py::module_ &m);
/// export_robot(): python/src/export.cpp (docs/export.md).
void bind_export(py::module_ &m);

/// plan(): python/src/plan.cpp (docs/model.md section 17).
void bind_plan(py::module_ &m);

} // namespace ricimaf_py

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "ricimaf._core: the compiled binding of the ricimaf C++ library (use the package ricimaf)";
  m.attr("__version__") = RICIMAF_VERSION_STRING;
#if PYBIND11_VERSION_HEX < 0x020C0000
  // pybind11 before 2.12 (Debian 12 has 2.10) reads arrays with NumPy 1.x's ABI: refuse NumPy 2
  // here rather than misread its arrays (`pip install .` builds with pybind11 >= 2.12)
  {
    const std::string numpy = py::str(py::module_::import("numpy").attr("__version__"));
    if (numpy.compare(0, 2, "1.") != 0)
      throw py::import_error(
          "ricimaf._core was built with pybind11 " + std::to_string(PYBIND11_VERSION_MAJOR) + "." +
          std::to_string(PYBIND11_VERSION_MINOR) + ", which supports NumPy 1.x only, and NumPy " + numpy +
          " is installed: build it with pybind11 >= 2.12 (pip install ., "
          "docs/python.md) or use NumPy 1.x");
  }
#endif
  // A problem with an input (file or dict): ValueError, as the command line's exit status 2.
  // OptionError and InvalidParameter derive from std::invalid_argument, which pybind11 already
  // raises as ValueError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ricimaf::io::InputError &e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  ricimaf_py::bind_layout(m);
  ricimaf_py::bind_params(m);
  ricimaf_py::bind_inputs(m);
  ricimaf_py::bind_tracking(m);
  ricimaf_py::bind_functions(m);
  ricimaf_py::bind_runs(m);
  ricimaf_py::bind_identify(m);
  ricimaf_py::bind_plan(m);
  ricimaf_py::bind_export(m);
}
