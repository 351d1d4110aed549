// ricimaf._core.plan: the time-optimal motion along a path of docs/model.md section 17
// (ricimaf/commands/plan.hpp) from Python, the path file read by the command line's loader
// (ricimaf/io/path_yaml.hpp) and the plan made with the GIL released. The result is a dict that
// python/ricimaf/_plan.py turns into a PlanResult.
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "ricimaf/commands/plan.hpp"
#include "ricimaf/io/path_yaml.hpp"

#include "common.hpp"

namespace ricimaf_py {

namespace {

namespace cmd = ricimaf::commands;
namespace plan = ricimaf::plan;

py::dict result_dict(const cmd::PlanOutput &out, double output_step) {
  const plan::PlanResult &r = out.result;
  py::dict d;
  d["duration"] = r.duration;
  d["length"] = r.length;
  d["reverse"] = r.reverse;
  d["torque_constrained"] = out.torque_constrained;
  d["grip_constrained"] = r.constraints.grip;
  d["ringing_rate_min"] = r.ringing_rate_min;
  py::dict lim;
  lim["max_wheel_rate"] = out.limits.max_wheel_rate;
  lim["max_wheel_accel"] = out.limits.max_wheel_accel;
  lim["torque_reserve"] = out.limits.torque_reserve;
  lim["grip_reserve"] = out.limits.grip_reserve;
  d["limits"] = lim;
  d["grip_bound"] = (1.0 - out.limits.grip_reserve) * out.mu;
  py::list relaxed;
  for (double s : r.ringing_relaxed_at)
    relaxed.append(s);
  d["ringing_relaxed_at"] = relaxed;
  py::list stretches;
  for (const plan::Stretch &st : r.stretches) {
    py::dict e;
    e["bound"] = plan::bound_name(st.bound);
    e["s0"] = st.s0;
    e["s1"] = st.s1;
    e["t0"] = st.t0;
    e["t1"] = st.t1;
    stretches.append(e);
  }
  d["stretches"] = stretches;
  const std::size_t n = r.points.size();
  const auto column = [&](auto get) {
    py::array_t<double> a(static_cast<py::ssize_t>(n));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < n; ++k)
      m(py::ssize_t(k)) = get(r.points[k]);
    return a;
  };
  py::dict pts;
  pts["s"] = column([](const plan::PlanPoint &p) { return p.s; });
  pts["t"] = column([](const plan::PlanPoint &p) { return p.t; });
  pts["x"] = column([](const plan::PlanPoint &p) { return p.x; });
  pts["y"] = column([](const plan::PlanPoint &p) { return p.y; });
  pts["psi"] = column([](const plan::PlanPoint &p) { return p.psi; });
  pts["sigma"] = column([](const plan::PlanPoint &p) { return p.sigma; });
  pts["sdot"] = column([](const plan::PlanPoint &p) { return p.sdot; });
  pts["sddot"] = column([](const plan::PlanPoint &p) { return p.sddot; });
  pts["dtheta_r"] = column([](const plan::PlanPoint &p) { return p.eta[0]; });
  pts["dtheta_l"] = column([](const plan::PlanPoint &p) { return p.eta[1]; });
  pts["ddtheta_r"] = column([](const plan::PlanPoint &p) { return p.etadot[0]; });
  pts["ddtheta_l"] = column([](const plan::PlanPoint &p) { return p.etadot[1]; });
  pts["tau_r"] = column([](const plan::PlanPoint &p) { return p.tau[0]; });
  pts["tau_l"] = column([](const plan::PlanPoint &p) { return p.tau[1]; });
  pts["load_r"] = column([](const plan::PlanPoint &p) { return p.load[0]; });
  pts["load_l"] = column([](const plan::PlanPoint &p) { return p.load[1]; });
  pts["max_grip"] = column([](const plan::PlanPoint &p) { return p.max_grip; });
  const char *limits[5] = {"limit_wheel_rate", "limit_wheel_accel", "limit_torque", "limit_all",
                           "limit_grip"};
  for (int i = 0; i < 5; ++i)
    pts[limits[i]] = column([i](const plan::PlanPoint &p) { return p.sdot_limit[i]; });
  py::list bounds;
  for (const plan::PlanPoint &p : r.points)
    bounds.append(plan::bound_name(p.bound));
  pts["bound"] = bounds;
  d["points"] = pts;
  d["motion_yaml"] = cmd::plan_motion_yaml(out, output_step);
  d["summary"] = cmd::plan_summary(out);
  return d;
}

} // namespace

void bind_plan(py::module_ &m) {
  py::register_exception<plan::Infeasible>(m, "PlanInfeasible", PyExc_RuntimeError);
  const cmd::PlanOptions d;
  m.def(
      "plan",
      [](const PyParams &params, const std::string &path, int intervals, const std::string &constraints,
         double output_step) {
        cmd::PlanOptions opt;
        opt.intervals = intervals;
        opt.constraints = constraints;
        opt.output_step = output_step;
        cmd::check(opt);
        const ricimaf::run::PathSpec spec = ricimaf::io::load_path_file(path);
        cmd::PlanOutput out;
        {
          py::gil_scoped_release release;
          out = cmd::plan_path(params.model, spec, opt);
        }
        return result_dict(out, output_step);
      },
      py::arg("params"), py::arg("path"), py::arg("intervals") = d.intervals,
      py::arg("constraints") = d.constraints, py::arg("output_step") = d.output_step,
      R"doc(
Plans the fastest motion along the path of a path file (docs/model.md section 17; the command line's
``ricimaf-sim plan``). Returns a dict (``ricimaf.plan`` wraps it in a PlanResult). A bad file
or option raises ValueError with the loader's message; a start the limits do not allow raises
ricimaf.PlanInfeasible (a RuntimeError) naming the binding constraint.
)doc");
}

} // namespace ricimaf_py
