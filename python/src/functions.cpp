// The core functions on NumPy arrays: every argument has the function's own trailing shape (q:
// (..., 7), eta: (..., 2), ...) after any leading batch shape; the batch shapes of the arguments
// must be equal, or an argument has none (one value for every element). The loop over the batch
// is here, in C++, with the GIL released; any real dtype is converted to float64 and any layout
// to a C-contiguous copy first.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "ricimaf/commands/bounds.hpp"
#include "ricimaf/commands/drive.hpp"
#include "ricimaf/run/memory_sink.hpp"
#include "ricimaf/constraints.hpp"
#include "ricimaf/dynamics.hpp"
#include "ricimaf/kinematics.hpp"
#include "ricimaf/loads.hpp"
#include "ricimaf/stepper.hpp"

#include "common.hpp"

namespace ricimaf_py {
namespace {

using Shape = std::vector<py::ssize_t>;
using ricimaf::Model;
template <int R, int C>
using RowMajor = Eigen::Matrix<double, R, C, (C == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

std::string shape_text(const Shape &s, bool leading) {
  std::string out = "(";
  if (leading) out += s.empty() ? "..." : "..., ";
  for (std::size_t k = 0; k < s.size(); ++k)
    out += (k ? ", " : "") + std::to_string(s[k]);
  if (!leading && s.size() == 1) out += ",";
  return out + ")";
}

/// The arguments of one vectorised call, converted and checked, and their common batch shape.
class Batch {
public:
  /// Adds an argument with the trailing shape `core` ({} for one number per element).
  Batch &in(py::handle obj, const char *name, Shape core) {
    if (obj.is_none())
      throw py::type_error(std::string(name) + " is None; expected an array of shape " +
                           shape_text(core, true));
    py::array raw = py::array::ensure(obj);
    if (!raw) {
      PyErr_Clear();
      throw py::type_error(std::string(name) + " = " + show_any(obj) +
                           " cannot be read as an array of numbers");
    }
    const char kind = raw.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
      throw py::type_error(std::string(name) + " has dtype " + std::string(py::str(raw.dtype())) +
                           "; expected real numbers (float64 or an integer or float type)");
    Arg a;
    a.array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
    if (!a.array) throw py::error_already_set();
    const py::ssize_t nd = a.array.ndim(), nc = py::ssize_t(core.size());
    bool ok = nd >= nc;
    for (py::ssize_t k = 0; ok && k < nc; ++k)
      ok = a.array.shape(nd - nc + k) == core[std::size_t(k)];
    if (!ok) {
      Shape got(a.array.shape(), a.array.shape() + nd);
      throw py::value_error(std::string(name) + " must have shape " + shape_text(core, true) + "; got " +
                            shape_text(got, false));
    }
    a.batch.assign(a.array.shape(), a.array.shape() + (nd - nc));
    a.name = name;
    a.size = 1;
    for (py::ssize_t c : core)
      a.size *= c;
    a.data = a.array.data();
    args_.push_back(std::move(a));
    return *this;
  }

  /// The common batch shape and size; ValueError when two arguments disagree.
  void finish() {
    const Arg *lead = nullptr;
    for (const Arg &a : args_) {
      if (a.batch.empty()) continue;
      if (lead == nullptr) {
        lead = &a;
        batch_ = a.batch;
      } else if (a.batch != batch_) {
        throw py::value_error(a.name + " has the batch shape " + shape_text(a.batch, false) + " and " +
                              lead->name + " " + shape_text(batch_, false) +
                              "; they must be equal, or one of them a single value without a batch axis");
      }
    }
    n_ = 1;
    for (py::ssize_t b : batch_)
      n_ *= b;
  }

  /// An output of trailing shape `core` for every element.
  py::array_t<double> out(const Shape &core) const {
    Shape s = batch_;
    s.insert(s.end(), core.begin(), core.end());
    return py::array_t<double>(s);
  }
  py::array_t<std::int64_t> out_int(const Shape &core) const {
    Shape s = batch_;
    s.insert(s.end(), core.begin(), core.end());
    return py::array_t<std::int64_t>(s);
  }

  py::ssize_t count() const { return n_; }
  /// Element i of argument k.
  const double *at(std::size_t k, py::ssize_t i) const {
    const Arg &a = args_[k];
    return a.batch.empty() ? a.data : a.data + i * a.size;
  }

private:
  struct Arg {
    py::array_t<double, py::array::c_style | py::array::forcecast> array;
    std::string name;
    Shape batch;
    py::ssize_t size = 1;
    const double *data = nullptr;
  };
  std::vector<Arg> args_;
  Shape batch_;
  py::ssize_t n_ = 1;
};

/// A 0-d result as a Python float, anything else as the array.
py::object result(py::array_t<double> a) {
  if (a.ndim() == 0) return py::float_(*a.data());
  return std::move(a);
}

template <int N>
Eigen::Map<const Eigen::Matrix<double, N, 1>> vec(const double *p) {
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(p);
}

template <int R, int C, typename M>
void store(double *out, const M &m) {
  Eigen::Map<RowMajor<R, C>> target(out);
  target = m;
}

ricimaf::StepperMotor stepper_motor(const PyParams &p) {
  if (!p.params.has_stepper)
    throw py::value_error(
        "these parameters have no stepper: section (docs/model.md section 13); the stepper functions "
        "need it");
  return ricimaf::StepperMotor(p.params.stepper, p.params.robot.motor.gear_ratio);
}

/// Calls f(i, out...) for every element with the GIL released (f touches no Python object).
template <typename F>
void for_each(const Batch &b, F &&f) {
  const py::ssize_t n = b.count();
  py::gil_scoped_release nogil;
  for (py::ssize_t i = 0; i < n; ++i)
    f(i);
}

/// The common case of a core function: r = f(model, the element's arguments as fixed-size
/// vectors), an R x C matrix (a vector when C = 1) stored for every element of the batch. Argument
/// k has the trailing shape (N_k) and is named `args[k].second` in messages.
template <int R, int C, int... N, typename F, std::size_t... K>
void apply_at(double *o, const F &f, const Model &model, const Batch &b, py::ssize_t i,
              std::index_sequence<K...>) {
  store<R, C>(o, f(model, vec<N>(b.at(K, i))...));
}

template <int R, int C, int... N, typename F>
py::object map_batch(const PyParams &p,
                     const std::array<std::pair<py::handle, const char *>, sizeof...(N)> &args, const F &f) {
  const Model model = p.model;
  Batch b;
  const py::ssize_t dims[] = {N...};
  for (std::size_t k = 0; k < args.size(); ++k)
    b.in(args[k].first, args[k].second, {dims[k]});
  b.finish();
  auto out = C == 1 ? b.out({R}) : b.out({R, C});
  double *o = out.mutable_data();
  for_each(b, [&](py::ssize_t i) {
    apply_at<R, C, N...>(o + R * C * i, f, model, b, i, std::make_index_sequence<sizeof...(N)>{});
  });
  return result(out);
}

/// The scalar case: r = f(the element's arguments), one double per element, each argument a
/// scalar array broadcast by the batch rule and named `args[k].second` in messages (the stepper
/// motor's functions).
template <typename F, std::size_t... K>
double call_at(const F &f, const Batch &b, py::ssize_t i, std::index_sequence<K...>) {
  return f(*b.at(K, i)...);
}

template <std::size_t N, typename F>
py::object map_scalar(const std::array<std::pair<py::handle, const char *>, N> &args, const F &f) {
  Batch b;
  for (const auto &a : args)
    b.in(a.first, a.second, {});
  b.finish();
  auto out = b.out({});
  double *o = out.mutable_data();
  for_each(b, [&](py::ssize_t i) { o[i] = call_at(f, b, i, std::make_index_sequence<N>{}); });
  return result(out);
}

// Short docstring pieces.
constexpr const char *kParams = "params: ricimaf.Params. ";
constexpr const char *kQ = "q: (..., 7) coordinates (x, y, psi, theta_r, theta_l, sigma, theta_c) [m, rad]. ";
constexpr const char *kQdot = "qdot: (..., 7) their rates [m/s, rad/s]. ";
constexpr const char *kEta = "eta: (..., 2) wheel rates (dtheta_r, dtheta_l) [rad/s]. ";

std::string doc(std::initializer_list<const char *> parts) {
  std::string d;
  for (const char *p : parts)
    d += p;
  return d;
}

} // namespace

void bind_functions(py::module_ &m) {
  // --- kinematics (docs/model.md section 4) -------------------------------------------------------
  m.def(
      "twist_from_wheel_rates",
      [](const PyParams &p, py::handle eta) {
        const Model model = p.model;
        Batch b;
        b.in(eta, "eta", {2}).finish();
        auto out = b.out({2});
        double *o = out.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          const double *e = b.at(0, i);
          const ricimaf::Twist tw = ricimaf::twist_from_wheel_rates(model, e[0], e[1]);
          o[2 * i] = tw.u;
          o[2 * i + 1] = tw.omega;
        });
        return result(out);
      },
      py::arg("params"), py::arg("eta"),
      doc({"Body twist (u [m/s], omega [rad/s]) of the wheel rates, shape (..., 2): u = r (eta_r + eta_l) / "
           "2, "
           "omega = r (eta_r - eta_l) / l (docs/model.md section 4). ",
           kParams, kEta})
          .c_str());
  m.def(
      "wheel_rates_from_twist",
      [](const PyParams &p, py::handle twist) {
        const Model model = p.model;
        Batch b;
        b.in(twist, "twist", {2}).finish();
        auto out = b.out({2});
        double *o = out.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          const double *t = b.at(0, i);
          store<2, 1>(o + 2 * i, ricimaf::wheel_rates_from_twist(model, ricimaf::Twist{t[0], t[1]}));
        });
        return result(out);
      },
      py::arg("params"), py::arg("twist"),
      doc({"Wheel rates (dtheta_r, dtheta_l) [rad/s] of a body twist, shape (..., 2) (docs/model.md section "
           "4). ",
           kParams, "twist: (..., 2) (u [m/s], omega [rad/s])."})
          .c_str());
  m.def(
      "holonomic_invariant",
      [](const PyParams &p, py::handle q) {
        const Model model = p.model;
        Batch b;
        b.in(q, "q", {7}).finish();
        auto out = b.out({});
        double *o = out.mutable_data();
        for_each(b, [&](py::ssize_t i) { o[i] = ricimaf::holonomic_invariant(model, vec<7>(b.at(0, i))); });
        return result(out);
      },
      py::arg("params"), py::arg("q"),
      doc({"psi - (r/l)(theta_r - theta_l) [rad], constant along every admissible motion (docs/model.md "
           "section 9 "
           "item 17), shape (...). ",
           kParams, kQ})
          .c_str());

  // --- constraints (docs/model.md section 5) ------------------------------------------------------
  m.def(
      "constraint_matrix",
      [](const PyParams &p, py::handle q) {
        return map_batch<5, 7, 7>(p, {{{q, "q"}}}, [](const Model &model, const auto &a0) {
          return ricimaf::constraint_matrix(model, a0);
        });
      },
      py::arg("params"), py::arg("q"),
      doc({"A(q), shape (..., 5, 7): A(q) qdot = 0 on every admissible motion (docs/model.md section 5; "
           "rows: "
           "driven "
           "axle lateral, right rolling, left rolling, caster rolling, caster lateral). ",
           kParams, kQ})
          .c_str());
  m.def(
      "constraint_matrix_dot",
      [](const PyParams &p, py::handle q, py::handle qdot) {
        return map_batch<5, 7, 7, 7>(p, {{{q, "q"}, {qdot, "qdot"}}},
                                     [](const Model &model, const auto &a0, const auto &a1) {
                                       return ricimaf::constraint_matrix_dot(model, a0, a1);
                                     });
      },
      py::arg("params"), py::arg("q"), py::arg("qdot"),
      doc({"dA/dt along a motion with rate qdot, shape (..., 5, 7) [1/s]. ", kParams, kQ, kQdot}).c_str());
  m.def(
      "null_space_basis",
      [](const PyParams &p, py::handle q) {
        return map_batch<7, 2, 7>(p, {{{q, "q"}}}, [](const Model &model, const auto &a0) {
          return ricimaf::null_space_basis(model, a0);
        });
      },
      py::arg("params"), py::arg("q"),
      doc({"S(q), shape (..., 7, 2): qdot = S(q) eta and A(q) S(q) = 0 (docs/model.md section 5). ", kParams,
           kQ})
          .c_str());
  m.def(
      "null_space_basis_dot",
      [](const PyParams &p, py::handle q, py::handle eta) {
        return map_batch<7, 2, 7, 2>(p, {{{q, "q"}, {eta, "eta"}}},
                                     [](const Model &model, const auto &a0, const auto &a1) {
                                       return ricimaf::null_space_basis_dot(model, a0, a1);
                                     });
      },
      py::arg("params"), py::arg("q"), py::arg("eta"),
      doc({"dS/dt along the motion qdot = S(q) eta, shape (..., 7, 2) [1/s]. ", kParams, kQ, kEta}).c_str());
  m.def(
      "coordinate_rates",
      [](const PyParams &p, py::handle q, py::handle eta) {
        return map_batch<7, 1, 7, 2>(p, {{{q, "q"}, {eta, "eta"}}},
                                     [](const Model &model, const auto &a0, const auto &a1) {
                                       return ricimaf::coordinate_rates(model, a0, a1);
                                     });
      },
      py::arg("params"), py::arg("q"), py::arg("eta"),
      doc({"qdot = S(q) eta [m/s, rad/s], shape (..., 7). ", kParams, kQ, kEta}).c_str());

  // --- dynamics (docs/model.md sections 6-7) ------------------------------------------------------
  m.def(
      "mass_matrix",
      [](const PyParams &p, py::handle q) {
        return map_batch<7, 7, 7>(p, {{{q, "q"}}}, [](const Model &model, const auto &a0) {
          return ricimaf::mass_matrix(model, a0);
        });
      },
      py::arg("params"), py::arg("q"),
      doc({"M(q) = d2T/dqdot2 [kg, kg m, kg m^2], shape (..., 7, 7) (docs/model.md section 7). ", kParams,
           kQ})
          .c_str());
  m.def(
      "bias_forces",
      [](const PyParams &p, py::handle q, py::handle qdot) {
        return map_batch<7, 1, 7, 7>(p, {{{q, "q"}, {qdot, "qdot"}}},
                                     [](const Model &model, const auto &a0, const auto &a1) {
                                       return ricimaf::bias_forces(model, a0, a1);
                                     });
      },
      py::arg("params"), py::arg("q"), py::arg("qdot"),
      doc({"c(q, qdot) = Mdot qdot - dT/dq [N, N m], shape (..., 7) (docs/model.md section 7). ", kParams, kQ,
           kQdot})
          .c_str());
  m.def(
      "kinetic_energy",
      [](const PyParams &p, py::handle q, py::handle qdot) {
        const Model model = p.model;
        Batch b;
        b.in(q, "q", {7}).in(qdot, "qdot", {7}).finish();
        auto out = b.out({});
        double *o = out.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          o[i] = ricimaf::kinetic_energy(model, vec<7>(b.at(0, i)), vec<7>(b.at(1, i)));
        });
        return result(out);
      },
      py::arg("params"), py::arg("q"), py::arg("qdot"),
      doc({"T = 1/2 qdot^T M(q) qdot [J], shape (...). ", kParams, kQ, kQdot}).c_str());
  m.def(
      "reduced_dynamics",
      [](const PyParams &p, py::handle q, py::handle eta, py::handle tau) {
        const Model model = p.model;
        Batch b;
        b.in(q, "q", {7}).in(eta, "eta", {2}).in(tau, "tau", {2}).finish();
        auto out = b.out({2});
        double *o = out.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          const ricimaf::Vector2<double> t = vec<2>(b.at(2, i));
          store<2, 1>(o + 2 * i, ricimaf::reduced_dynamics(model, vec<7>(b.at(0, i)), vec<2>(b.at(1, i)), t));
        });
        return result(out);
      },
      py::arg("params"), py::arg("q"), py::arg("eta"), py::arg("tau"),
      doc({"Wheel accelerations etadot [rad/s^2] under the torques tau, shape (..., 2): (S^T M S) etadot + "
           "S^T (M Sdot eta + c + D S eta) = tau (docs/model.md section 7; only sigma of q is used). ",
           kParams, kQ, kEta, "tau: (..., 2) wheel torques (tau_r, tau_l) [N m]."})
          .c_str());
  m.def(
      "forward_dynamics",
      [](const PyParams &p, py::handle q, py::handle qdot, py::handle tau) {
        const Model model = p.model;
        Batch b;
        b.in(q, "q", {7}).in(qdot, "qdot", {7}).in(tau, "tau", {2}).finish();
        auto qdd = b.out({7}), lam = b.out({5});
        double *o1 = qdd.mutable_data(), *o2 = lam.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          const ricimaf::Vector2<double> t = vec<2>(b.at(2, i));
          const ricimaf::ForwardResult r =
              ricimaf::forward_dynamics_kkt(model, vec<7>(b.at(0, i)), vec<7>(b.at(1, i)), t);
          store<7, 1>(o1 + 7 * i, r.qddot);
          store<5, 1>(o2 + 5 * i, r.lambda);
        });
        return py::make_tuple(result(qdd), result(lam));
      },
      py::arg("params"), py::arg("q"), py::arg("qdot"), py::arg("tau"),
      doc({"Forward dynamics by the KKT system (docs/model.md section 7): (qddot (..., 7) [m/s^2, rad/s^2], "
           "lambda "
           "(..., 5) [N]). qdot must satisfy A(q) qdot = 0. ",
           kParams, kQ, kQdot, "tau: (..., 2) [N m]."})
          .c_str());
  m.def(
      "inverse_dynamics",
      [](const PyParams &p, py::handle q, py::handle eta, py::handle etadot) {
        const Model model = p.model;
        Batch b;
        b.in(q, "q", {7}).in(eta, "eta", {2}).in(etadot, "etadot", {2}).finish();
        auto tau = b.out({2}), lam = b.out({5});
        double *o1 = tau.mutable_data(), *o2 = lam.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          const ricimaf::InverseResult r =
              ricimaf::inverse_dynamics(model, vec<7>(b.at(0, i)), vec<2>(b.at(1, i)), vec<2>(b.at(2, i)));
          store<2, 1>(o1 + 2 * i, r.tau);
          store<5, 1>(o2 + 5 * i, r.lambda);
        });
        return py::make_tuple(result(tau), result(lam));
      },
      py::arg("params"), py::arg("q"), py::arg("eta"), py::arg("etadot"),
      doc({"Inverse dynamics (docs/model.md section 7): the torques tau (..., 2) [N m] the motion (q, eta, "
           "etadot) "
           "needs and the floor forces lambda (..., 5) [N] (lat, r, l, caster_roll, caster_lat). ",
           kParams, kQ, kEta, "etadot: (..., 2) wheel accelerations [rad/s^2]."})
          .c_str());

  // --- loads (docs/model.md section 10) -----------------------------------------------------------
  m.def(
      "contact_loads",
      [](const PyParams &p, py::handle q, py::handle lam) {
        const Model model = p.model;
        Batch b;
        b.in(q, "q", {7}).in(lam, "lam", {5}).finish();
        auto normal = b.out({3}), grip = b.out({3});
        double *o1 = normal.mutable_data(), *o2 = grip.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          const ricimaf::ContactLoads l =
              ricimaf::contact_loads(model, b.at(0, i)[ricimaf::coord::SIGMA], vec<5>(b.at(1, i)));
          o1[3 * i] = l.normal_r;
          o1[3 * i + 1] = l.normal_l;
          o1[3 * i + 2] = l.normal_caster;
          o2[3 * i] = l.grip_r;
          o2[3 * i + 1] = l.grip_l;
          o2[3 * i + 2] = l.grip_caster;
        });
        return py::make_tuple(result(normal), result(grip));
      },
      py::arg("params"), py::arg("q"), py::arg("lam"),
      doc({"Normal loads (..., 3) [N] and grips (..., 3) [1] of the right wheel, left wheel and caster "
           "(docs/model.md section 10): grip = |tangential force| / N, inf where N <= 0, NaN where the "
           "contacts "
           "are "
           "collinear. ",
           kParams, kQ, "lam: (..., 5) the multipliers [N]."})
          .c_str());

  // --- the stepper motor law (docs/model.md section 13) -------------------------------------------
  m.def(
      "stepper_wheel_torque",
      [](const PyParams &p, py::handle theta_cmd, py::handle theta, py::handle thetadot,
         bool derivatives) -> py::object {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        Batch b;
        b.in(theta_cmd, "theta_cmd", {}).in(theta, "theta", {}).in(thetadot, "thetadot", {}).finish();
        auto tau = b.out({}), d1 = b.out({}), d2 = b.out({}), d3 = b.out({});
        double *o = tau.mutable_data(), *o1 = d1.mutable_data(), *o2 = d2.mutable_data(),
               *o3 = d3.mutable_data();
        for_each(b, [&](py::ssize_t i) {
          o[i] = derivatives
                     ? motor.wheel_torque(*b.at(0, i), *b.at(1, i), *b.at(2, i), o1 + i, o2 + i, o3 + i)
                     : motor.wheel_torque(*b.at(0, i), *b.at(1, i), *b.at(2, i));
        });
        if (!derivatives) return result(tau);
        return py::make_tuple(result(tau), result(d1), result(d2), result(d3));
      },
      py::arg("params"), py::arg("theta_cmd"), py::arg("theta"), py::arg("thetadot"),
      py::arg("derivatives") = false,
      R"doc(The stepper's wheel-axle torque (docs/model.md section 13) [N m], shape (...):
tau = N [T_0(N thetadot) sin(N_r N (theta_cmd - theta)) - T_d sin(4 N_r N theta) - b_m N thetadot].
params: ricimaf.Params with a stepper section. theta_cmd: commanded wheel angle [rad]; theta:
wheel angle [rad]; thetadot: wheel rate [rad/s] (each (...), broadcast as the batch rule says).
derivatives=True: (tau, dtau/dtheta [N m/rad], dtau/dthetadot [N m s/rad], dtau/dtheta_cmd [N m/rad]).)doc");
  m.def(
      "stepper_motor_torque",
      [](const PyParams &p, py::handle delta, py::handle theta_m, py::handle omega_m) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        return map_scalar<3>({{{delta, "delta"}, {theta_m, "theta_m"}, {omega_m, "omega_m"}}},
                             [&](double d, double th, double om) { return motor.motor_torque(d, th, om); });
      },
      py::arg("params"), py::arg("delta"), py::arg("theta_m"), py::arg("omega_m"),
      "The motor shaft torque T_m = T_0(omega_m) sin(delta) - T_d sin(4 N_r theta_m) - b_m omega_m [N m] "
      "(docs/model.md section 13). delta: load angle [electrical rad]; theta_m: shaft angle [rad]; omega_m: "
      "shaft "
      "speed [rad/s].");
  m.def(
      "stepper_amplitude",
      [](const PyParams &p, py::handle omega_m) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        return map_scalar<1>({{{omega_m, "omega_m"}}}, [&](double om) { return motor.amplitude(om); });
      },
      py::arg("params"), py::arg("omega_m"),
      "The voltage-limited torque amplitude T_0(omega_m) [N m] at the shaft speed omega_m [rad/s] "
      "(docs/model.md "
      "section 13, 'Voltage limit').");
  m.def(
      "stepper_pullout_torque",
      [](const PyParams &p, py::handle omega_m) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        return map_scalar<1>({{{omega_m, "omega_m"}}}, [&](double om) { return motor.pullout_torque(om); });
      },
      py::arg("params"), py::arg("omega_m"),
      "Pull-out torque T_0(omega_m) - b_m |omega_m| [N m] at the shaft speed omega_m [rad/s].");
  m.def(
      "stepper_wheel_torque_limit",
      [](const PyParams &p, py::handle thetadot) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        return map_scalar<1>({{{thetadot, "thetadot"}}},
                             [&](double w) { return motor.wheel_torque_limit(w); });
      },
      py::arg("params"), py::arg("thetadot"),
      "The torque amplitude at the wheel N T_0(N thetadot) [N m] (the torque_limit column) at the wheel rate "
      "thetadot [rad/s].");
  m.def(
      "stepper_load_angle",
      [](const PyParams &p, py::handle theta_cmd, py::handle theta) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        return map_scalar<2>({{{theta_cmd, "theta_cmd"}, {theta, "theta"}}},
                             [&](double cmd, double th) { return motor.load_angle(cmd, th); });
      },
      py::arg("params"), py::arg("theta_cmd"), py::arg("theta"),
      "Load angle delta = N_r N (theta_cmd - theta) [electrical rad], not wrapped; theta_cmd, theta [rad].");
  m.def(
      "stepper_steady_torque_margin",
      [](const PyParams &p, py::handle tau, py::handle thetadot) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        return map_scalar<2>({{{tau, "tau"}, {thetadot, "thetadot"}}},
                             [&](double t, double w) { return motor.steady_torque_margin(t, w); });
      },
      py::arg("params"), py::arg("tau"), py::arg("thetadot"),
      "Torque margin [1] at which the motor would give the wheel torque tau [N m] at the wheel rate thetadot "
      "[rad/s]: 1 - |tau / N + b_m omega_m| / T_0(omega_m); < 0: it cannot (it would lose steps); -inf where "
      "T_0 = 0.");
  m.def(
      "stepper_lost_steps",
      [](py::handle delta) -> py::object {
        Batch b;
        b.in(delta, "delta", {}).finish();
        auto out = b.out_int({});
        std::int64_t *o = out.mutable_data();
        for_each(b, [&](py::ssize_t i) { o[i] = ricimaf::StepperMotor::lost_steps(*b.at(0, i)); });
        if (out.ndim() == 0) return py::int_(*o);
        return std::move(out);
      },
      py::arg("delta"),
      "Full steps lost at the load angle delta [electrical rad]: 4 round(delta / (2 pi)), signed like delta "
      "(int64); +-8e18 (the largest count, StepperMotor::kMaxLostSteps) from |delta| = 2 pi 2e18 on and for "
      "+-inf; ValueError for NaN.");
  m.def(
      "stepper_torque_margin",
      [](py::handle delta) {
        return map_scalar<1>({{{delta, "delta"}}},
                             [](double d) { return ricimaf::StepperMotor::torque_margin(d); });
      },
      py::arg("delta"), "Torque margin 1 - |sin delta| [1] at the load angle delta [electrical rad].");
  m.def(
      "stepper_constants",
      [](const PyParams &p) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        py::dict d;
        d["torque_constant"] = motor.torque_constant();
        d["peak_current"] = motor.peak_current();
        d["standstill_amplitude"] = motor.standstill_amplitude();
        d["voltage_limit_onset"] = motor.voltage_limit_onset();
        d["amplitude_zero_speed"] = motor.amplitude_zero_speed();
        d["pullout_zero_speed"] = motor.pullout_zero_speed();
        return d;
      },
      py::arg("params"),
      "The motor's constants (docs/model.md section 13): torque_constant K_m [N m/A], peak_current I [A], "
      "standstill_amplitude T_0(0) [N m], and the shaft speeds [rad/s] voltage_limit_onset, "
      "amplitude_zero_speed "
      "(V_s / K_m) and pullout_zero_speed.");
  m.def(
      "pullout_curve",
      [](const PyParams &p, long long intervals) {
        const ricimaf::StepperMotor motor = stepper_motor(p);
        // the bound of ricimaf-sim pullout --intervals (10^9 asked for six 7.45 GiB columns)
        ricimaf::commands::check_pullout_intervals(intervals); // OptionError: a ValueError
        const char *names[6] = {"full_steps_per_s", "motor_rev_per_s", "wheel_rate",
                                "robot_speed",      "torque_motor",    "torque_wheel"};
        std::vector<py::array_t<double>> cols;
        for (int k = 0; k < 6; ++k)
          cols.emplace_back(py::ssize_t(intervals + 1));
        std::vector<double *> w;
        for (auto &c : cols)
          w.push_back(c.mutable_data());
        std::size_t i = 0;
        ricimaf::for_each_pullout_row(motor, p.params.robot.geometry.wheel_radius, int(intervals),
                                      [&](const ricimaf::PullOutRowTpl<double> &r) {
                                        const double v[6] = {r.full_steps_per_s, r.motor_rev_per_s,
                                                             r.wheel_rate,       r.robot_speed,
                                                             r.torque_motor,     r.torque_wheel};
                                        for (int k = 0; k < 6; ++k)
                                          w[std::size_t(k)][i] = v[k];
                                        ++i;
                                      });
        py::dict d;
        for (int k = 0; k < 6; ++k)
          d[names[k]] = cols[std::size_t(k)];
        return d;
      },
      py::arg("params"), py::arg("intervals") = 100,
      "The pull-out curve (docs/files.md `pullout`), intervals + 1 speeds from 0 to where it reaches 0 "
      "(intervals from 2 to 10^6, as ricimaf-sim pullout's): a dict of "
      "arrays full_steps_per_s [1/s], motor_rev_per_s [rev/s], wheel_rate [rad/s], robot_speed [m/s], "
      "torque_motor [N m], torque_wheel [N m].");
  m.def(
      "dynamometer_curve",
      [](const PyParams &p, double load_inertia, double acceleration, double speed_step) {
        stepper_motor(p); // ValueError without a stepper section
        if (p.params.stepper.driver == ricimaf::StepperDriver::Ideal)
          throw py::value_error(
              "dynamometer_curve needs stepper.driver current or voltage (docs/model.md section 15); "
              "the ideal driver's curve is pullout_curve()");
        namespace cmd = ricimaf::commands;
        cmd::PulloutOptions opt;
        opt.load_inertia = load_inertia;
        opt.acceleration = acceleration;
        opt.speed_step = speed_step;
        cmd::check(opt); // OptionError (a ValueError): the bounds of ricimaf-sim pullout's options
        ricimaf::run::MemorySink sink;
        {
          py::gil_scoped_release release;
          cmd::dynamometer_pullout(p.model, sink, opt);
        }
        const ricimaf::run::ColumnTable &t = sink.table();
        py::dict d;
        for (std::size_t j = 0; j < t.width(); ++j) {
          py::array_t<double> col(py::ssize_t(t.rows()));
          double *w = col.mutable_data();
          for (std::size_t r = 0; r < t.rows(); ++r)
            w[r] = t.at(r, j);
          d[py::str(t.names()[j])] = col;
        }
        return d;
      },
      py::arg("params"), py::arg("load_inertia") = 0.0, py::arg("acceleration") = 2000.0,
      py::arg("speed_step") = 50.0,
      "The pull-out curve of a current or voltage driver on the simulated dynamometer (docs/model.md section "
      "15, "
      "ricimaf-sim pullout with such a driver): load_inertia J_L [kg m^2] and acceleration [rad/s^2] at the "
      "shaft, the grid every speed_step full steps/s with the section 13 onset and end speed, up to the "
      "first "
      "unstable speed. A dict of arrays: the columns of pullout_curve, torque_motor_ideal [N m] and unstable "
      "(1 where the motor slipped before the brake).");
}

} // namespace ricimaf_py
