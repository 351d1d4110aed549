// Components with continuous states of their own (component.hpp) through both integrators: a
// test-only first-order torque lag per wheel, T_a dtau/dt = tau_cmd - tau (two states), whose
// command is a torque profile with a speed feedback, tau_cmd = tau_ref(t) - k_v thetadot (so the
// states' rate depends on the robot's state and the Jacobian has every kind of block).
//
// - rk over 9 + 2 states and IDA over 19 + 2 unknowns against the same physics written by hand as
//   one 11-state ODE and integrated by a fixed-step classical RK4 (another method, another code
//   path: a check that fails when the concatenation, the states' rate or their coupling is wrong);
// - the component's own Jacobians and the augmented DAE Jacobian against central differences;
// - a stateless input gives the same numbers through the adapters as before (NZ = 0 costs nothing).
// The IDA parts are compiled when ricimaf::ida is built (RICIMAF_TEST_IDA).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <ricimaf/ricimaf.hpp>
#include <ricimaf/run/recorder.hpp>
#if RICIMAF_TEST_IDA
#include <ricimaf/ida/simulator.hpp>
#endif

using namespace ricimaf;

namespace {

using OwnedProfile = TorqueProfileTpl<double, std::vector<Breakpoint>>;
using Z2 = ComponentStateTpl<double, 2>;

/// Test-only component: a first-order lag of time constant T_a [s] between the commanded and
/// the applied wheel torque, T_a dtau/dt = tau_cmd - tau, with tau_cmd = tau_ref(t) - k_v thetadot
/// per wheel [N m]. Its two states are the applied torques (tau_r, tau_l) [N m].
struct TorqueLag {
  static constexpr bool kStateDependent = true;
  static constexpr int kSwitches = 0;
  static constexpr int kStates = 2;

  OwnedProfile reference;
  double lag = 0.05;  ///< T_a [s]
  double kv = 4e-3;   ///< k_v [N m s/rad]
  Z2 z0 = Z2::Zero(); ///< torques at the start [N m]

  Vector2<double> torque(double, const Vector7<double> &, const Vector7<double> &, const Z2 &z,
                         InputJacobian *J = nullptr, Eigen::Matrix<double, 2, 2> *Jz = nullptr) const {
    if (J) J->setZero();
    if (Jz) Jz->setIdentity();
    return z;
  }
  Z2 state_rate(double t, const Vector7<double> &q, const Vector7<double> &v, const Z2 &z,
                Eigen::Matrix<double, 2, 14> *Jqv = nullptr,
                Eigen::Matrix<double, 2, 2> *Jz = nullptr) const {
    const Vector2<double> cmd =
        reference.torque(t, q, v) - kv * Vector2<double>(v[coord::THETA_R], v[coord::THETA_L]);
    if (Jqv) {
      Jqv->setZero();
      (*Jqv)(0, NQ + coord::THETA_R) = -kv / lag;
      (*Jqv)(1, NQ + coord::THETA_L) = -kv / lag;
    }
    if (Jz) *Jz = -Eigen::Matrix<double, 2, 2>::Identity() / lag;
    return (cmd - z) / lag;
  }
  Z2 initial_state() const { return z0; }
  double next_event(double t) const { return reference.next_event(t); }
  void sample(double, const Vector7<double> &, const Vector7<double> &, const Z2 &) {}
  void switching(double, const Vector7<double> &, const Vector7<double> &, const Z2 &, double *) const {}
};

const std::vector<Breakpoint> kReference = {
    {0.0, 0.04, 0.04}, {0.5, 0.06, 0.01}, {1.5, -0.03, 0.05}, {2.0, 0.01, 0.01}};

TorqueLag make_lag() {
  TorqueLag lag;
  lag.reference = OwnedProfile(PiecewiseLinearTpl<double, std::vector<Breakpoint>>(kReference));
  lag.z0 = Z2(0.01, -0.005);
  return lag;
}

Vector7<double> start_q() {
  Vector7<double> q = Vector7<double>::Zero();
  q[coord::SIGMA] = 0.4;
  return q;
}
const Vector2<double> kEta0(2.0, 1.0);

using X11 = Eigen::Matrix<double, 11, 1>;

/// The same physics written by hand: x = (q, eta, tau), 11 states.
X11 by_hand_rate(const Model &model, double t, const X11 &x) {
  const Vector7<double> q = x.head<7>();
  const Vector2<double> eta = x.segment<2>(7), tau = x.tail<2>();
  const double ref_r = PiecewiseLinearTpl<double, std::vector<Breakpoint>>(kReference).value(t)[0];
  const double ref_l = PiecewiseLinearTpl<double, std::vector<Breakpoint>>(kReference).value(t)[1];
  const double lag = 0.05, kv = 4e-3;
  X11 xd;
  xd.head<7>() = coordinate_rates(model, q, eta);
  xd.segment<2>(7) = reduced_dynamics(model, double(q[coord::SIGMA]), eta, tau);
  xd[9] = (ref_r - kv * eta[0] - tau[0]) / lag;
  xd[10] = (ref_l - kv * eta[1] - tau[1]) / lag;
  return xd;
}

/// Classical RK4 with a fixed step h that divides every breakpoint time (0.5 s), so that no step
/// straddles a kink of tau_ref: the reference solution at multiples of `every` steps.
std::vector<X11> by_hand_solution(const Model &model, double h, int steps, int every) {
  X11 x;
  x << start_q(), kEta0, 0.01, -0.005;
  std::vector<X11> out{x};
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    const X11 k1 = by_hand_rate(model, t, x);
    const X11 k2 = by_hand_rate(model, t + 0.5 * h, x + 0.5 * h * k1);
    const X11 k3 = by_hand_rate(model, t + 0.5 * h, x + 0.5 * h * k2);
    const X11 k4 = by_hand_rate(model, t + h, x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if ((k + 1) % every == 0) out.push_back(x);
  }
  return out;
}

/// The largest difference of a run's rows (q, eta and the states) from the by-hand solution, in
/// the reference rule's units |a - b| / max(1, |b|).
template <typename Sim>
double worst_against_by_hand(Sim &sim, const std::vector<X11> &ref, double step) {
  double worst = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    REQUIRE(sim.advance_to(double(k) * step));
    const TrajectoryRow row = sim.row();
    REQUIRE(row.z.size() == 2);
    X11 got;
    got << row.q, row.qdot[coord::THETA_R], row.qdot[coord::THETA_L], row.z;
    for (int i = 0; i < 11; ++i)
      worst = std::max(worst, std::abs(got[i] - ref[k][i]) / std::max(1.0, std::abs(ref[k][i])));
    // the torques applied are the lag's states
    CHECK(row.tau[0] == row.z[0]);
    CHECK(row.tau[1] == row.z[1]);
  }
  return worst;
}

} // namespace

TEST_CASE("input_states reads kStates; a stateless input has none", "[component]") {
  STATIC_REQUIRE(input_states<TorqueLag>::value == 2);
  STATIC_REQUIRE(input_states<TorqueProfile>::value == 0);
  STATIC_REQUIRE(ReducedSimulatorTpl<double, TorqueLag>::State::RowsAtCompileTime == 11);
  STATIC_REQUIRE(ReducedSimulatorTpl<double, TorqueProfile>::State::RowsAtCompileTime == 9);
}

TEST_CASE("the torque lag's Jacobians against central differences", "[component]") {
  const TorqueLag lag = make_lag();
  Vector7<double> q = start_q(), v;
  v << 0.1, -0.05, 0.3, 2.0, 1.0, 0.2, -0.7;
  const Z2 z(0.02, -0.01);
  const double t = 0.8;
  Eigen::Matrix<double, 2, 14> Jqv;
  Eigen::Matrix<double, 2, 2> Jz;
  component::state_rate(lag, t, q, v, z, &Jqv, &Jz);
  // f_z is affine in (v, z): central differences are exact but for rounding (|f| ~ 1 / T_a, h 1e-6)
  const double h = 1e-6;
  for (int j = 0; j < 14; ++j) {
    Vector7<double> qp = q, qm = q, vp = v, vm = v;
    (j < 7 ? qp[j] : vp[j - 7]) += h;
    (j < 7 ? qm[j] : vm[j - 7]) -= h;
    const Z2 fd =
        (component::state_rate(lag, t, qp, vp, z) - component::state_rate(lag, t, qm, vm, z)) / (2 * h);
    CHECK((Jqv.col(j) - fd).cwiseAbs().maxCoeff() < 1e-8);
  }
  for (int j = 0; j < 2; ++j) {
    Z2 zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    const Z2 fd =
        (component::state_rate(lag, t, q, v, zp) - component::state_rate(lag, t, q, v, zm)) / (2 * h);
    CHECK((Jz.col(j) - fd).cwiseAbs().maxCoeff() < 1e-8);
  }
}

TEST_CASE("rk: the torque lag over 9 + 2 states against the same physics by hand", "[component]") {
  const Model model;
  // RK4 at h = 2.5e-4 s: its global error is ~(h / T)^4 times a small constant for the fastest
  // time scale T = T_a = 0.05 s, (5e-3)^4 ~ 6e-10 at the most; measured against rk at rtol
  // 1e-11: 3.9e-12 (so the reference is better than that estimate).
  const std::vector<X11> ref = by_hand_solution(model, 2.5e-4, 10000, 200); // 2.5 s, rows every 0.05 s
  RkOptionsTpl<double> opt;
  opt.rtol = 1e-11;
  opt.atol = 1e-13;
  opt.dense_output = true;
  ReducedSimulatorTpl<double, TorqueLag> sim(model, make_lag(), start_q(), kEta0, 0.0, opt);
  // rk at rtol 1e-11 (global error ~10-100 rtol on these runs) against RK4 (below 6e-10): 1e-9
  // bounds both; driving the robot without the lag changes the states by more than 1e-3 (the
  // "lag matters" case below), a wrong coupling by as much
  const double worst = worst_against_by_hand(sim, ref, 0.05);
  INFO("rk against the by-hand ODE: " << worst);
  CHECK(worst < 1e-9);
}

TEST_CASE("the lag matters: without it the run is far from the by-hand solution", "[component]") {
  // The check above can fail: the same robot driven by tau_ref directly (no lag, no feedback)
  // differs from the lagged solution by far more than the bound.
  const Model model;
  const std::vector<X11> ref = by_hand_solution(model, 2.5e-4, 10000, 200);
  RkOptionsTpl<double> opt;
  opt.rtol = 1e-11;
  opt.atol = 1e-13;
  ReducedSimulatorTpl<double, OwnedProfile> direct(model, make_lag().reference, start_q(), kEta0, 0.0, opt);
  double worst = 0.0;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    REQUIRE(direct.advance_to(double(k) * 0.05));
    for (int i = 0; i < 7; ++i)
      worst = std::max(worst, std::abs(direct.q()[i] - ref[k][i]) / std::max(1.0, std::abs(ref[k][i])));
  }
  CHECK(worst > 1e-3);
}

TEST_CASE("a stateless input through the adapters is the input itself", "[component]") {
  const Model model;
  const TorqueLag lag = make_lag();
  Eigen::Matrix<double, 9, 1> x;
  x << start_q(), kEta0;
  const Eigen::Matrix<double, 9, 1> a = augmented_ode_rate(model, 0.7, x, lag.reference);
  const Eigen::Matrix<double, 9, 1> b = reduced_ode_rate(model, 0.7, x, lag.reference);
  CHECK(a == b); // the same arithmetic: byte-identical results for inputs without states
  ReducedSimulatorTpl<double, OwnedProfile> sim(model, lag.reference, start_q(), kEta0, 0.0);
  REQUIRE(sim.advance_to(1.0));
  CHECK(sim.row().z.size() == 0);
}

TEST_CASE("recorder columns read the states of a row", "[component]") {
  const Model model;
  ReducedSimulatorTpl<double, TorqueLag> sim(model, make_lag(), start_q(), kEta0, 0.0);
  REQUIRE(sim.advance_to(0.3));
  run::Recorder rec;
  rec.add(run::state_column("tau_applied_r", "N m", 0)).add(run::state_column("tau_applied_l", "N m", 1));
  double out[2];
  rec.record(sim.row(), out);
  CHECK(out[0] == sim.z()[0]);
  CHECK(out[1] == sim.z()[1]);
  CHECK(sim.z()[0] != 0.01); // moved from the initial state
  // a column for a state the row does not have is an error naming it
  run::Recorder wrong;
  wrong.add(run::state_column("current_a_r", "A", 2));
  CHECK_THROWS_WITH(wrong.record(sim.row(), out),
                    Catch::Contains("column 'current_a_r'") && Catch::Contains("the row has 2 states"));
  CHECK_THROWS_AS(run::state_column("x", "1", kMaxComponentStates), std::invalid_argument);
}

#if RICIMAF_TEST_IDA
TEST_CASE("IDA: the torque lag over 19 + 2 unknowns against the same physics by hand", "[component][ida]") {
  const Model model;
  const std::vector<X11> ref = by_hand_solution(model, 2.5e-4, 10000, 200);
  ida::Options opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  ida::Simulator<TorqueLag> sim(model, make_lag(), start_q(), kEta0, 0.0, opt);
  STATIC_REQUIRE(ida::Simulator<TorqueLag>::YVector::RowsAtCompileTime == 21);
  // IDA's BDF is far less accurate per tolerance than Dormand-Prince here: at rtol 1e-10 its
  // global error reaches 3e-8 on straight_then_turn (test_inputs); 1e-7 bounds that with a
  // factor 3 (measured here: 6.0e-10 in 1414 steps)
  const double worst = worst_against_by_hand(sim, ref, 0.05);
  INFO("IDA against the by-hand ODE: " << worst << " in " << sim.stats().steps << " steps");
  CHECK(worst < 1e-7);
  // the constraints hold on every row (projection): A v at roundoff
  CHECK(sim.row().constraint_residual < 1e-12);
}

TEST_CASE("IDA: the augmented Jacobian against central differences of the residual", "[component][ida]") {
  // The iteration matrix IDA gets (dF/dy + cj dF/dydot, 21 x 21) is the one the library hands it
  // through the Jacobian callback; here it is rebuilt from the residual by central differences at a
  // state that is not consistent (every term counts) and compared entry by entry.
  const Model model;
  using Integ = ida::detail::Integrator<TorqueLag>;
  using Y = Integ::YVector;
  using JM = Integ::YMatrix;
  const TorqueLag lag = make_lag();
  Y y, yd;
  y << start_q(), 0.1, 0.02, 0.3, 2.0, 1.0, 0.2, -0.7, 0.5, -0.3, 0.2, 0.1, -0.4, 0.02, -0.01;
  yd << 0.1, 0.02, 0.3, 2.0, 1.0, 0.2, -0.7, 0.3, -0.2, 0.5, 4.0, -2.0, 1.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0,
      0.7, -0.2;
  const double t = 0.8, cj = 250.0;
  ida::Options opt;
  opt.alpha = 0.5; // the Baumgarte terms of F_lambda enter too
  const Integ integ(model, lag, start_q(), kEta0, 0.0, opt);
  // the residual as IDA's callback computes it
  const auto F = [&](const Y &yy, const Y &yy_dot) {
    Y r;
    integ.residual_to(t, yy, yy_dot, r);
    return r;
  };
  JM fd;
  const double h = 1e-6;
  for (int j = 0; j < 21; ++j) {
    Y yp = y, ym = y, ydp = yd, ydm = yd;
    yp[j] += h;
    ym[j] -= h;
    ydp[j] += h;
    ydm[j] -= h;
    fd.col(j) = (F(yp, yd) - F(ym, yd)) / (2 * h) + cj * (F(y, ydp) - F(y, ydm)) / (2 * h);
  }
  // the library's matrix, as IDA's Jacobian callback computes it
  JM J;
  J.setConstant(12345.0); // every entry must be written
  integ.iteration_matrix_to(t, y, yd, cj, J);
  const double scale = fd.cwiseAbs().maxCoeff();
  INFO("largest |J - FD| " << (J - fd).cwiseAbs().maxCoeff() << " of " << scale);
  // central differences of a smooth residual with h = 1e-6: error ~h^2 |F'''| + eps |F| / h,
  // ~1e-10 of the entries' scale (~cj M ~ 1e2): 1e-6 of the scale is far above both and far
  // below any missing or wrong block (entries ~1e-2 to 1e2)
  CHECK((J - fd).cwiseAbs().maxCoeff() <= 1e-6 * scale);
}
#endif
