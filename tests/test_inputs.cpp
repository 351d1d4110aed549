// The wheel-torque input abstraction (input.hpp) through both integrators: a state-dependent
// input with its Jacobian against the same physics written as friction.axle_viscous, the input
// Jacobians against central differences (alone and inside the DAE Jacobian), simulators built
// from temporaries (run under AddressSanitizer in CI), and the switching functions located.
// The IDA parts are compiled when ricimaf::ida is built (RICIMAF_TEST_IDA).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <ricimaf/ricimaf.hpp>
#if RICIMAF_TEST_IDA
#include <ricimaf/ida/simulator.hpp>
#endif

using namespace ricimaf;

namespace {

/// Test-only input: the torques of a profile minus a viscous torque c thetadot at each axle, i.e.
/// friction.axle_viscous written as an input that depends on the state (d tau_i / d thetadot_i = -c).
struct ViscousInput {
  static constexpr bool kStateDependent = true;
  static constexpr int kSwitches = 0;
  TorqueProfile profile;
  double c;
  Vector2<double> torque(double t, const Vector7<double> &, const Vector7<double> &v,
                         InputJacobian *J = nullptr) const {
    if (J) {
      J->setZero();
      (*J)(0, NQ + coord::THETA_R) = -c;
      (*J)(1, NQ + coord::THETA_L) = -c;
    }
    return profile.torque(t, v, v) - c * Vector2<double>(v[coord::THETA_R], v[coord::THETA_L]);
  }
  double next_event(double t) const { return profile.next_event(t); }
  void sample(double, const Vector7<double> &, const Vector7<double> &) {}
  void switching(double, const Vector7<double> &, const Vector7<double> &, double *) const {}
};

/// The same input without its Jacobian entries (claims no state dependence): what an integrator
/// whose Newton iteration ignored d tau / d(q, v) would see.
struct ViscousNoJacobian : ViscousInput {
  static constexpr bool kStateDependent = false;
};

const std::vector<Breakpoint> kTorque = {
    {0.0, 0.0, 0.0}, {0.5, 0.05, 0.03}, {1.5, -0.02, 0.04}, {2.0, 0.01, 0.01}};
constexpr double kC = 2e-3; // N m s/rad

Vector7<double> start_q() {
  Vector7<double> q = Vector7<double>::Zero();
  q[coord::SIGMA] = 0.4;
  return q;
}

/// Largest state difference of two runs over the same output times, in the reference rule's
/// units: |a - b| / max(1, |b|) per coordinate and rate.
template <typename SimA, typename SimB>
double worst_difference(SimA &a, SimB &b, double duration, double step) {
  double worst = 0.0;
  for (int k = 0; k * step <= duration + 1e-12; ++k) {
    const double t = k * step;
    REQUIRE(a.advance_to(t));
    REQUIRE(b.advance_to(t));
    const TrajectoryRow ra = a.row(), rb = b.row();
    for (int i = 0; i < NQ; ++i) {
      worst = std::max(worst, std::abs(ra.q[i] - rb.q[i]) / std::max(1.0, std::abs(rb.q[i])));
      worst = std::max(worst, std::abs(ra.qdot[i] - rb.qdot[i]) / std::max(1.0, std::abs(rb.qdot[i])));
    }
  }
  return worst;
}

/// An owning torque input from a copy of the breakpoints.
TorqueProfileTpl<double, std::vector<Breakpoint>> run_profile(const std::vector<Breakpoint> &points) {
  return TorqueProfileTpl<double, std::vector<Breakpoint>>(
      PiecewiseLinearTpl<double, std::vector<Breakpoint>>(points));
}

/// The events of a one-state ODE with a switching function x - 1 (the rk switching test).
struct Kink {
  static constexpr int kSwitches = 1;
  double next(double) const { return std::numeric_limits<double>::infinity(); }
  void at_event(double, const Eigen::Matrix<double, 1, 1> &) const {}
  void switching(double, const Eigen::Matrix<double, 1, 1> &x, double *g) const { g[0] = x[0] - 1.0; }
};

} // namespace

TEST_CASE("a state-dependent input runs through the rk path and matches friction.axle_viscous", "[input]") {
  // Same equations of motion: c_w thetadot in D qdot (docs/model.md section 7) or -c thetadot in tau.
  // Both runs at rtol 1e-11: their difference is integration error, ~1e-10; a sign error in the
  // input (or the friction) gives ~1e-2 over 2.5 s.
  Params with_friction;
  with_friction.friction.axle_viscous = kC;
  const Model friction_model(with_friction), plain_model;
  const RkOptionsTpl<double> tight{1e-11, 1e-13, 0};
  ReducedSimulator reference(friction_model, torque_profile(kTorque.data(), int(kTorque.size())), start_q(),
                             Vector2<double>(2, 1), 0.0, tight);
  ReducedSimulatorTpl<double, ViscousInput> sim(
      plain_model, ViscousInput{torque_profile(kTorque.data(), int(kTorque.size())), kC}, start_q(),
      Vector2<double>(2, 1), 0.0, tight);
  const double worst = worst_difference(sim, reference, 2.5, 0.05);
  INFO("worst difference " << worst);
  CHECK(worst < 1e-8);
  // and it is not trivially equal: without the viscous torque the runs part by far more
  ReducedSimulator no_friction(plain_model, torque_profile(kTorque.data(), int(kTorque.size())), start_q(),
                               Vector2<double>(2, 1), 0.0, tight);
  ReducedSimulator again(friction_model, torque_profile(kTorque.data(), int(kTorque.size())), start_q(),
                         Vector2<double>(2, 1), 0.0, tight);
  CHECK(worst_difference(no_friction, again, 2.5, 0.05) > 1e-4);
#if RICIMAF_TEST_IDA
  // IDA with the input's d tau / d thetadot in its iteration matrix, at rtol 1e-10 against the rk
  // reference above: IDA's own error at that tolerance is ~1e-8 (the reference README: a BDF at
  // rtol 1e-10 reaches 3e-8 on straight_then_turn), so 1e-6, the reference rule, bounds it.
  ida::Options opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  ida::Simulator<ViscousInput> isim(plain_model,
                                    ViscousInput{torque_profile(kTorque.data(), int(kTorque.size())), kC},
                                    start_q(), Vector2<double>(2, 1), 0.0, opt);
  ida::Simulator ifric(friction_model, PiecewiseLinear(kTorque.data(), int(kTorque.size())), start_q(),
                       Vector2<double>(2, 1), 0.0, opt);
  ReducedSimulator ref2(friction_model, torque_profile(kTorque.data(), int(kTorque.size())), start_q(),
                        Vector2<double>(2, 1), 0.0, tight);
  const double ida_worst = worst_difference(isim, ref2, 2.5, 0.05);
  INFO("IDA with the input vs the rk reference: " << ida_worst);
  CHECK(ida_worst < 1e-6);
  // and against IDA with the friction term: the same DAE, written two ways
  ida::Simulator<ViscousInput> isim2(plain_model,
                                     ViscousInput{torque_profile(kTorque.data(), int(kTorque.size())), kC},
                                     start_q(), Vector2<double>(2, 1), 0.0, opt);
  const double ida_same = worst_difference(isim2, ifric, 2.5, 0.05);
  INFO("IDA input vs IDA friction: " << ida_same);
  CHECK(ida_same < 1e-6);
#endif
}

TEST_CASE("input Jacobians against central differences", "[input][jacobian]") {
  // d tau / d(q, v) of the viscous input and of the stepper drive (docs/model.md section 13, through
  // StepperPairTpl), and dae_jacobian_to with an input against central differences of
  // dae_residual with that input. Steps h ~ 1e-6 of the variable's scale: truncation h^2 |f'''|
  // and rounding eps |f| / h both ~1e-10 of the entries; bound 1e-6 relative to the column.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  DriveParams p;
  p.robot.motor.gear_ratio = 3.0; // the onset of the voltage limit at 11.9 rad/s of the wheel
  const DriveModel model(p);
  const std::vector<Breakpoint> rates = {{0.0, 2.0, 1.0}, {0.4, 14.0, 9.0}};
  const StepperDrive drive(StepperPair(model), PiecewiseLinear(rates.data(), int(rates.size())),
                           Vector2<double>(0.1, -0.2));
  const ViscousInput viscous{torque_profile(kTorque.data(), int(kTorque.size())), kC};
  auto check_input = [&](const auto &input, const char *name) {
    for (int trial = 0; trial < 30; ++trial) {
      const double t = 0.5 * (1 + u(rng)) * 0.6;
      Vector7<double> q, v;
      for (int i = 0; i < NQ; ++i) {
        q[i] = u(rng);
        v[i] = 3.0 * u(rng);
      }
      v[coord::THETA_R] = 12.0 + 4.0 * u(rng); // both sides of the onset (11.9 rad/s)
      v[coord::THETA_L] = 8.0 * u(rng);
      InputJacobian J;
      input.torque(t, q, v, &J);
      for (int j = 0; j < 2 * NQ; ++j) {
        const double h = 1e-6;
        Vector7<double> qp = q, qm = q, vp = v, vm = v;
        (j < NQ ? qp[j] : vp[j - NQ]) += h;
        (j < NQ ? qm[j] : vm[j - NQ]) -= h;
        const Vector2<double> fd = (input.torque(t, qp, vp) - input.torque(t, qm, vm)) / (2 * h);
        INFO(name << " trial " << trial << " column " << j << ": " << J.col(j).transpose() << " vs "
                  << fd.transpose());
        CHECK((J.col(j) - fd).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + fd.cwiseAbs().maxCoeff()));
      }
      // inside the DAE Jacobian
      DaeVector<double> y, yd;
      y << q, v, Vector5<double>::Random();
      yd = DaeVector<double>::Random();
      const double cj = 100.0;
      DaeMatrix<double> JD;
      dae_jacobian_to(model, t, y, yd, cj, 0.0, input, JD);
      for (int j = 0; j < NY; ++j) {
        const double h = 1e-6 * (1.0 + std::abs(y[j]));
        DaeVector<double> yp = y, ym = y, dp = yd, dm = yd;
        yp[j] += h;
        ym[j] -= h;
        dp[j] += h;
        dm[j] -= h;
        const DaeVector<double> col =
            (dae_residual(model, t, yp, yd, input) - dae_residual(model, t, ym, yd, input) +
             cj * (dae_residual(model, t, y, dp, input) - dae_residual(model, t, y, dm, input))) /
            (2 * h);
        INFO(name << " trial " << trial << " DAE column " << j);
        CHECK((JD.col(j) - col).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + col.cwiseAbs().maxCoeff()));
      }
    }
  };
  check_input(viscous, "viscous");
  check_input(drive, "stepper drive");
}

TEST_CASE("simulators built from temporaries own what they need", "[input][ownership]") {
  // Before the redesign the simulators kept pointers to their model and profile: built from
  // temporaries they read freed memory (AddressSanitizer: stack-use-after-scope). CI runs this
  // file under ASan; here the runs must also give the same numbers as from named objects.
  Params p;
  p.friction.axle_viscous = 1e-3;
  ReducedSimulatorTpl<double, TorqueProfileTpl<double, std::vector<Breakpoint>>> sim(
      Model(p), run_profile(kTorque), start_q(), Vector2<double>(1, 2), 0.0);
  const Model named_model(p);
  const std::vector<Breakpoint> named_points = kTorque;
  ReducedSimulator named(named_model, torque_profile(named_points.data(), int(named_points.size())),
                         start_q(), Vector2<double>(1, 2), 0.0);
  REQUIRE(sim.advance_to(2.0));
  REQUIRE(named.advance_to(2.0));
  CHECK(sim.state() == named.state()); // the same arithmetic
#if RICIMAF_TEST_IDA
  ida::Simulator<TorqueProfileTpl<double, std::vector<Breakpoint>>> isim(
      Model(p), run_profile(kTorque), start_q(), Vector2<double>(1, 2), 0.0, ida::Options{});
  ida::Simulator inamed(named_model, PiecewiseLinear(named_points.data(), int(named_points.size())),
                        start_q(), Vector2<double>(1, 2), 0.0, ida::Options{});
  REQUIRE(isim.advance_to(2.0));
  REQUIRE(inamed.advance_to(2.0));
  CHECK(isim.y() == inamed.y());
#endif
}

TEST_CASE("the rk integrator stops where a switching function changes sign", "[input][switching]") {
  // x' = 1 while x < 1 and x' = 1 + k (x - 1) beyond (a kink of the right-hand side in the state,
  // like T_0(omega) at the voltage-limit onset): x(t) = t until t = 1, then 1 + (e^(k (t - 1)) - 1) / k.
  const double k = 3.0;
  auto f = [k](double, const Eigen::Matrix<double, 1, 1> &x, Eigen::Matrix<double, 1, 1> &xd) {
    xd[0] = 1.0 + (x[0] > 1.0 ? k * (x[0] - 1.0) : 0.0);
  };
  auto exact = [k](double t) { return t <= 1.0 ? t : 1.0 + (std::exp(k * (t - 1.0)) - 1.0) / k; };
  for (const bool locate : {true, false}) {
    DormandPrince<double, 1> rk(RkOptionsTpl<double>{1e-10, 1e-12, 0});
    Eigen::Matrix<double, 1, 1> x = Eigen::Matrix<double, 1, 1>::Zero();
    double t = 0.0;
    Kink ev;
    if (locate) {
      REQUIRE(detail::integrate_switching(rk, f, ev, t, x, 2.0) == RkStatus::Ok);
    } else {
      REQUIRE(rk.integrate(f, t, x, 2.0) == RkStatus::Ok);
    }
    const double err = std::abs(x[0] - exact(2.0)) / exact(2.0);
    INFO((locate ? "located" : "stepped across") << ": relative error " << err << ", " << rk.stats().steps
                                                 << " steps, " << rk.stats().rejected << " rejected");
    // located: the integration error at rtol 1e-10 (a few 1e-10 over ~30 steps); stepping across
    // the kink the error estimate is of the wrong order there, and the step-size controller
    // pays with rejected steps or error
    if (locate) CHECK(err < 1e-9);
    if (!locate) CHECK(rk.stats().rejected > 0);
  }
}

TEST_CASE("both integrators locate the voltage-limit kinks of a geared stepper drive", "[input][switching]") {
  // N = 3: the onset of the voltage limit is at 11.9 rad/s of the wheel, and the command cruises
  // at 14 rad/s: every wheel crosses it. rk at rtol 1e-10 against rk at 1e-12 (the reference
  // rule's state columns, 1e-6 of max(1, |column|)), and IDA at rtol 1e-10 against the same. The
  // detent torque is off: it would force the wheels at 4 N_r N thetadot ~ 8400 rad/s and make
  // the test slow (docs/performance.md), while the kinks under test are those of T_0.
  DriveParams p;
  p.robot.motor.gear_ratio = 3.0;
  p.stepper->detent_torque = 0.0;
  const DriveModel model(p);
  const std::vector<Breakpoint> rates = {
      {0.0, 0.0, 0.0}, {0.5, 14.0, 12.5}, {2.0, 14.0, 12.5}, {2.4, 4.0, 4.0}};
  auto drive = [&] {
    return StepperDrive(StepperPair(model), PiecewiseLinear(rates.data(), int(rates.size())),
                        Vector2<double>::Zero());
  };
  const Vector7<double> q0 = start_q();
  ReducedSimulatorTpl<double, StepperDrive> fine(model, drive(), q0, Vector2<double>::Zero(), 0.0,
                                                 RkOptionsTpl<double>{1e-12, 1e-14, 0});
  ReducedSimulatorTpl<double, StepperDrive> rk(model, drive(), q0, Vector2<double>::Zero(), 0.0,
                                               RkOptionsTpl<double>{1e-10, 1e-12, 0});
  const double rk_err = worst_difference(rk, fine, 3.0, 0.01);
  INFO("rk at 1e-10 vs 1e-12: " << rk_err);
  CHECK(rk_err < 1e-6);
  CHECK(model.stepper()->supply_voltage > 0.0);
  const StepperMotor motor(*p.stepper, 3.0);
  CHECK(motor.onset_wheel_rate() < 12.5); // the command crosses the onset
#if RICIMAF_TEST_IDA
  ReducedSimulatorTpl<double, StepperDrive> fine2(model, drive(), q0, Vector2<double>::Zero(), 0.0,
                                                  RkOptionsTpl<double>{1e-12, 1e-14, 0});
  ida::Options opt;
  opt.rtol = 1e-10;
  opt.atol = 1e-12;
  ida::Simulator<StepperDrive> ida_sim(model, drive(), q0, Vector2<double>::Zero(), 0.0, opt);
  const double ida_err = worst_difference(ida_sim, fine2, 3.0, 0.01);
  INFO("IDA at 1e-10 vs rk at 1e-12: " << ida_err << ", restarts " << ida_sim.stats().restarts);
  CHECK(ida_err < 1e-6);
  // the restarts: 3 breakpoints and the kinks (each wheel across the onset twice)
  CHECK(ida_sim.stats().restarts >= 3 + 4);
#endif
}
