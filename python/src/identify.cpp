// ricimaf._core.identify: the parameter fit of docs/model.md section 16 (ricimaf/commands/identify.hpp)
// from Python, with the experiments file read by the command line's loader
// (ricimaf/io/experiments_yaml.hpp) and the integration run with the GIL released. The result is a
// dict that python/ricimaf/_identify.py turns into an IdentifyResult.
#include <limits>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "ricimaf/commands/identify.hpp"
#include "ricimaf/commands/identify_report.hpp"
#include "ricimaf/io/experiments_yaml.hpp"

#include "common.hpp"

namespace ricimaf_py {

namespace {

namespace cmd = ricimaf::commands;

py::array_t<double> matrix(const Eigen::MatrixXd &m) {
  py::array_t<double> out({py::ssize_t(m.rows()), py::ssize_t(m.cols())});
  auto a = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      a(i, j) = m(i, j);
  return out;
}

py::dict result_dict(const cmd::IdentifyResult &r) {
  py::dict out;
  out["fitted"] = py::cast(PyParams(r.fitted));
  py::list keys;
  py::dict estimate, std_error, start, scale, bounds;
  for (std::size_t i = 0; i < r.keys.size(); ++i) {
    const py::str k(r.keys[i]);
    keys.append(k);
    estimate[k] = r.estimate[i];
    std_error[k] = r.std_error[i];
    start[k] = r.start[i];
    scale[k] = r.scale[i];
    bounds[k] = py::make_tuple(r.lower[i], r.upper[i]);
  }
  out["keys"] = keys;
  out["estimate"] = estimate;
  out["std_error"] = std_error;
  out["start"] = start;
  out["scale"] = scale;
  out["bounds"] = bounds;
  out["correlation"] = matrix(r.correlation);
  out["chi2_reduced"] = r.chi2_reduced;
  out["chi2"] = r.chi2;
  out["chi2_start"] = r.chi2_start;
  out["observations"] = r.observations;
  py::list sv;
  for (double v : r.singular_values)
    sv.append(v);
  out["singular_values"] = sv;
  out["singular_directions"] = matrix(r.singular_directions);
  py::list unresolved, at_bound;
  for (const std::string &u : r.unresolved)
    unresolved.append(py::str(u));
  for (const std::string &b : r.at_bound)
    at_bound.append(py::str(b));
  out["unresolved"] = unresolved;
  out["at_bound"] = at_bound;
  py::dict experiments;
  for (const cmd::ExperimentFit &e : r.experiments) {
    py::dict f;
    f["holdout"] = e.holdout;
    f["observations"] = e.observations;
    f["rms_before"] = e.rms_before;
    f["rms_after"] = e.rms_after;
    experiments[py::str(e.name)] = f;
  }
  out["experiments"] = experiments;
  out["iterations"] = r.iterations;
  out["simulations"] = r.simulations;
  out["seconds"] = r.seconds;
  out["converged"] = r.converged;
  out["stop_reason"] = r.stop_reason;
  out["report_yaml"] = cmd::identify_report_yaml(r);
  out["summary"] = cmd::identify_summary(r);
  return out;
}

} // namespace

void bind_identify(py::module_ &m) {
  const cmd::IdentifyOptions d;
  m.def(
      "identify",
      [](const PyParams &params, const std::string &experiments, double rtol, double atol,
         const std::string &integrator, int max_iterations, double step) {
        cmd::IdentifyOptions opt;
        opt.tolerances.rtol = rtol;
        opt.tolerances.atol = atol;
        if (integrator == "rk")
          opt.integrator = cmd::IntegratorKind::Rk;
        else if (integrator == "ida")
          opt.integrator = cmd::IntegratorKind::Ida;
        else
          throw cmd::OptionError("integrator", "'" + integrator + "'", "must be 'rk' or 'ida'");
        opt.max_iterations = max_iterations;
        opt.step = step;
        cmd::check(opt);
        const auto columns = cmd::identify_log_columns();
        ricimaf::io::LogColumnSets sets;
        sets.simulate = columns.first;
        sets.drive = columns.second;
        const ricimaf::run::Experiments setup = ricimaf::io::load_experiments_file(experiments, sets);
        const ricimaf::DriveParams start = params.params.drive();
        cmd::IdentifyResult r;
        {
          py::gil_scoped_release release;
          r = cmd::identify(start, setup, opt);
        }
        return result_dict(r);
      },
      py::arg("params"), py::arg("experiments"), py::arg("rtol") = d.tolerances.rtol,
      py::arg("atol") = d.tolerances.atol, py::arg("integrator") = "rk",
      py::arg("max_iterations") = d.max_iterations, py::arg("step") = d.step,
      R"doc(
Fits the keys of an experiments file's ``fit`` to its logged runs from ``params`` (docs/model.md
section 16; the command line's ``ricimaf-sim identify``). Returns a dict of the report's figures
(``ricimaf.identify`` wraps it in an IdentifyResult). A bad file raises ValueError with the
loader's message (file:line:col, key, value, what is allowed).
)doc");
}

} // namespace ricimaf_py
