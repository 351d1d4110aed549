// ricimaf::ida::Simulator against the independent reference trajectories (tests/reference/) and
// against the physics it must respect: the constraints, the power balance, the reduced dynamics.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include <sunlinsol/sunlinsol_dense.h>

#include "ida_cases.hpp"
#include "reference_support.hpp"
#include "test_support.hpp"
#include "ricimaf/ida/simulator.hpp"

using namespace ricimaf;
using namespace ricimaf_test;

namespace {

ida::Options tolerances(double rtol, double atol) {
  ida::Options o;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

Comparison compare_case(const Scenario &s, const ida::Options &opt, Run *out = nullptr) {
  const Model model;
  Run run = run_scenario(s, model, opt);
  INFO(s.name << ": " << run.error);
  REQUIRE(run.ok);
  const Comparison c =
      compare_to_reference(read_csv(reference_path(s.name + ".csv")), table_from_rows(run.rows));
  if (out) *out = run;
  return c;
}

/// Largest |T(t) - T(0) - W(t) + Q(t)| over the rows, and the largest of |T|, |W|, Q, where W is
/// the work of the torques and Q the heat of viscous friction. W and Q are integrated over the
/// output grid by the trapezoid rule with the end correction h^2/12 (P'(a) - P'(b)) (the cubic
/// Hermite rule, error h^5/720 |P''''| per interval). The correction needs P' = tau' thetadot +
/// tau thetaddot, which the simulator gives exactly enough through ydot; the torque is linear
/// between breakpoints, so tau' is the slope of the segment containing the interval's midpoint.
/// With h = 0.01 s this leaves a quadrature error ~1e-14 of the work, far below the bound tested.
struct Balance {
  double worst = 0.0, scale = 0.0;
};
Balance power_balance(const Model &model, const Scenario &s, const Run &run) {
  const PiecewiseLinear torque(s.torque.data(), int(s.torque.size()));
  auto power = [&](std::size_t i, const Vector2<double> &slope, double &p_in, double &dp_in, double &p_d,
                   double &dp_d) {
    const TrajectoryRow &r = run.rows[i];
    const DaeVector<double> &yd = run.ydot[i];
    const double wr = r.qdot[coord::THETA_R], wl = r.qdot[coord::THETA_L], sd = r.qdot[coord::SIGMA];
    const double ar = yd[IV + coord::THETA_R], al = yd[IV + coord::THETA_L], as = yd[IV + coord::SIGMA];
    p_in = r.tau[0] * wr + r.tau[1] * wl;
    dp_in = slope[0] * wr + slope[1] * wl + r.tau[0] * ar + r.tau[1] * al;
    p_d = model.c_w() * (wr * wr + wl * wl) + model.c_s() * sd * sd;
    dp_d = 2.0 * (model.c_w() * (wr * ar + wl * al) + model.c_s() * sd * as);
  };
  Balance b;
  double work = 0.0, heat = 0.0;
  const double T0 = run.rows[0].kinetic_energy;
  for (std::size_t i = 0; i + 1 < run.rows.size(); ++i) {
    const double ta = run.rows[i].t, tb = run.rows[i + 1].t, h = tb - ta;
    const Vector2<double> slope = torque.slope(0.5 * (ta + tb));
    double pa, dpa, qa, dqa, pb, dpb, qb, dqb;
    power(i, slope, pa, dpa, qa, dqa);
    power(i + 1, slope, pb, dpb, qb, dqb);
    work += 0.5 * h * (pa + pb) + h * h / 12.0 * (dpa - dpb);
    heat += 0.5 * h * (qa + qb) + h * h / 12.0 * (dqa - dqb);
    const double T = run.rows[i + 1].kinetic_energy;
    b.worst = std::max(b.worst, std::fabs(T - T0 - work + heat));
    b.scale = std::max({b.scale, std::fabs(T), std::fabs(work), heat});
  }
  return b;
}

} // namespace

namespace {
/// The IDA setup with SUNDIALS' own serial vector operations and dense linear solver, against
/// which the fixed-size ones of the default setup are checked.
struct SundialsOwnSetup : ida::DefaultSetup {
  static void install_vector_ops(N_Vector) {}
  static SUNLinearSolver linear_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
    return SUNLinSol_Dense(y, A, ctx);
  }
};
} // namespace

namespace {
/// The velocity projection is built unless SUNDIALS lacks the internals it writes (sundials.hpp,
/// RICIMAF_IDA_PROJECTION). Without it, the tests of the projection check instead that the
/// default is the plain DAE and that asking for the projection is refused with the reason.
bool projection_built() {
  if (ida::kProjectionAvailable) return true;
  WARN("this build has no velocity projection: " << ida::projection_unavailable_reason());
  CHECK_FALSE(ida::Options{}.project);
  ida::Options opt;
  opt.project = true;
  const Model model;
  const std::vector<Breakpoint> points = {{0.0, 0.01, 0.01}};
  CHECK_THROWS_WITH(ida::Simulator<>(model, torque_profile(points.data(), 1), Vector7<double>::Zero(),
                                     Vector2<double>::Zero(), 0.0, opt),
                    Catch::Contains("Options::project is not available in this build"));
  return false;
}
} // namespace

TEST_CASE("simulate reference cases reproduced at rtol 1e-10, atol 1e-12", "[ida][reference]") {
  // The README's rule is what a correct BDF integration reaches at these tolerances; measured
  // here (docs/ida.md): worst 2.5e-4 (straight_then_turn) and 0.006 (reverse_flip) of the allowance.
  for (const Scenario &s : {straight_then_turn(), reverse_flip()}) {
    const Comparison c = compare_case(s, tolerances(1e-10, 1e-12));
    WARN(s.name << " at rtol 1e-10: " << c.summary());
    CHECK(c.ok);
  }
}

TEST_CASE("the error against the reference falls with the tolerance", "[ida][reference]") {
  // BDF's global error is roughly proportional to the tolerance; a factor 100 in rtol and atol
  // must buy at least a factor 10 in the worst ratio to the README's allowance (measured with
  // the defaults, projection and rows at step ends: 3.4, 0.038, 2.5e-4 on straight_then_turn and
  // 15.5, 0.19, 0.006 on reverse_flip; docs/ida.md has the other modes).
  for (const Scenario &s : {straight_then_turn(), reverse_flip()}) {
    double previous = std::numeric_limits<double>::infinity();
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      const Comparison c = compare_case(s, tolerances(rtol, rtol * 1e-2));
      WARN(s.name << " at rtol " << rtol << ": " << c.summary());
      CHECK(c.worst_ratio < previous / 10.0);
      previous = c.worst_ratio;
    }
    CHECK(previous <= 1.0);
  }
}

TEST_CASE("constraint residual and power balance at the default tolerances", "[ida][physics]") {
  // The DAE of docs/model.md section 8 enforces d/dt (A v) = 0, not A v = 0; Options::project (the
  // default) projects v onto S(q) eta after every step and at every interpolated output.
  // Requirement (issue #4): |A v| < 1e-9 m/s on every row at the default tolerances.
  if (!projection_built()) return;
  const Model model;
  for (const Scenario &s : {straight_then_turn(), reverse_flip()}) {
    const Table expected = read_csv(reference_path(s.name + ".csv"));
    const Run run = run_scenario(s, model, ida::Options{});
    INFO(s.name << ": " << run.error);
    REQUIRE(run.ok);
    double residual = 0.0;
    for (const TrajectoryRow &r : run.rows)
      residual = std::max(residual, r.constraint_residual);
    const Balance b = power_balance(model, s, run);
    const Comparison c = compare_to_reference(expected, table_from_rows(run.rows));
    WARN(s.name << " at the default tolerances: max |A v| = " << residual << " m/s, power balance error "
                << b.worst << " J of " << b.scale << " J, reference ratio " << c.worst_ratio);
    CHECK(residual < 1e-9);
    // Power balance: the energy error of the integration is of the order of rtol times the
    // energy (measured in docs/ida.md); 1e-7 of the largest energy or work allows 10 rtol.
    CHECK(b.worst <= 1e-7 * b.scale);

    // Counter-checks, so that the bound above is the projection's doing: the plain DAE drifts
    // (measured 2.1e-8 and 7.2e-7 m/s) and is less accurate against the reference (ratio 0.17
    // and 3.7 against 0.07 and 0.54 projected: the drift is error in the dependent rates).
    ida::Options plain;
    plain.project = false;
    const Run unprojected = run_scenario(s, model, plain);
    REQUIRE(unprojected.ok);
    double drift = 0.0;
    for (const TrajectoryRow &r : unprojected.rows)
      drift = std::max(drift, r.constraint_residual);
    const Comparison cu = compare_to_reference(expected, table_from_rows(unprojected.rows));
    WARN(s.name << " without the projection: max |A v| = " << drift << " m/s, reference ratio "
                << cu.worst_ratio);
    CHECK(drift > 1e-9);
    CHECK(c.worst_ratio < cu.worst_ratio);
  }
}

TEST_CASE("power balance with viscous friction", "[ida][physics]") {
  // The dissipation term of docs/model.md section 7 (c_w on the wheels, c_s on the swivel).
  Params p;
  p.friction.axle_viscous = 2e-4;
  p.friction.swivel_viscous = 1e-5;
  const Model model(p);
  // A finer output grid here: the swivel heat c_s sigmadot^2 has a spike at the caster flip
  // (sigmadot ~ 25 rad/s relaxing at u/d ~ 100 1/s), too fast for the quadrature on 0.01 s
  // (measured 6.8e-7 of the scale on reverse_flip); 1 ms resolves it.
  for (Scenario s : {straight_then_turn(), reverse_flip()}) {
    s.output_step = 0.001;
    const Run run = run_scenario(s, model, ida::Options{});
    INFO(s.name << ": " << run.error);
    REQUIRE(run.ok);
    const Balance b = power_balance(model, s, run);
    WARN(s.name << " with friction: power balance error " << b.worst << " J of " << b.scale << " J");
    // Measured at the default tolerances: 3e-9 (straight_then_turn) and 3.3e-7 (reverse_flip) of
    // the scale; at rtol 1e-10 4e-11 and 5.7e-9, so this is the integration error (the yaw-round
    // of reverse_flip with the swivel friction), not the quadrature. Bound 1e-6: 3x the measured.
    CHECK(b.worst <= 1e-6 * b.scale);
  }
}

TEST_CASE("the accelerations agree with the reduced dynamics", "[ida][physics]") {
  // Along the solution, vdot (IDA's) against qddot = S etadot + Sdot eta with etadot from
  // reduced_dynamics() at the same state: a second route through the equations of motion.
  // Both use the same q and eta, so the difference is IDA's error in vdot plus the drift of v
  // off S(q) eta: at rtol 1e-10 measured below 1e-6 of the largest acceleration (docs/ida.md);
  // bound 1e-5 of max(1, largest |qddot|) per row.
  const Model model;
  for (const Scenario &s : {straight_then_turn(), reverse_flip()}) {
    const Run run = run_scenario(s, model, tolerances(1e-10, 1e-12));
    REQUIRE(run.ok);
    double amax = 1.0, worst = 0.0;
    std::vector<Vector7<double>> expected;
    for (const TrajectoryRow &r : run.rows) {
      const Vector2<double> eta(r.qdot[coord::THETA_R], r.qdot[coord::THETA_L]);
      const Vector2<double> etadot = reduced_dynamics(model, r.q, eta, r.tau);
      const Vector7<double> qdd =
          null_space_basis(model, r.q) * etadot + null_space_basis_dot(model, r.q, eta) * eta;
      expected.push_back(qdd);
      amax = std::max(amax, qdd.cwiseAbs().maxCoeff());
    }
    for (std::size_t i = 0; i < run.rows.size(); ++i)
      worst = std::max(worst, (run.ydot[i].segment<7>(IV) - expected[i]).cwiseAbs().maxCoeff());
    WARN(s.name << ": max |vdot - (S etadot + Sdot eta)| = " << worst << " of max |qddot| " << amax);
    CHECK(worst <= 1e-5 * amax);
  }
}

TEST_CASE("a one-hour run at 10 s outputs keeps the constraints", "[ida][long]") {
  // Torques 0.03 / 0.02 N m against axle friction 2e-3 N m s/rad: the wheel rates settle near
  // 15 and 10 rad/s, a steady circle, after ~30 s. One call of advance_to per 10 s covers
  // thousands of steps (no per-call step limit), and memory stays constant: the simulator keeps
  // no history. Without the projection the drift of A v grows without bound (measured 2.3e-5 m/s
  // after an hour, docs/ida.md); with it (the default) every step ends on the constraint
  // manifold. Requirement (issue #4): below 1e-9 m/s at the default tolerances.
  if (!projection_built()) return;
  Params p;
  p.friction.axle_viscous = 2e-3;
  const Model model(p);
  const std::vector<Breakpoint> points = {{0.0, 0.0, 0.0}, {1.0, 0.03, 0.02}};
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::SIGMA] = 0.2;
  ida::Simulator<> sim(model, torque_profile(points.data(), int(points.size())), q0, Vector2<double>::Zero(),
                       0.0, ida::Options{});
  double worst = 0.0;
  for (int k = 1; k <= 360; ++k) {
    REQUIRE(sim.advance_to(10.0 * k));
    const DaeVector<double> &y = sim.y();
    const double r = (constraint_matrix(model, y.segment<7>(IQ)) * y.segment<7>(IV)).norm();
    worst = std::max(worst, r);
  }
  CHECK(sim.time() == 3600.0);
  WARN("3600 s: max |A v| = " << worst << " m/s at 10 s outputs, " << sim.stats().steps << " steps");
  CHECK(worst < 1e-9);
  // Still moving on the circle (not stalled by a failure): wheel rates near tau / c_w minus the
  // share the turn costs.
  CHECK(sim.y()[IV + coord::THETA_R] > 5.0);
}

TEST_CASE("a step cap makes advance_to fail with a message naming the time", "[ida][errors]") {
  const Model model;
  const Scenario s = straight_then_turn();
  ida::Options opt;
  opt.max_steps = 200;
  ida::Simulator<> sim(model, torque_profile(s.torque.data(), int(s.torque.size())), s.q0, s.eta0, 0.0, opt);
  CHECK_FALSE(sim.advance_to(6.0));
  INFO(sim.error());
  CHECK(sim.error().find("t = ") != std::string::npos);
  CHECK(sim.error().find("max_steps") != std::string::npos);
  CHECK(sim.time() < 6.0);
  CHECK(sim.stats().steps <= 200);
  CHECK_FALSE(sim.advance_to(6.0)); // stays failed
}

TEST_CASE("a run far from t = 0 starts and restarts although IDA's own first step is below t's resolution",
          "[ida][errors]") {
  // Found by the soak (scripts/soak.sh): at t = 8.4e6 s a restart at a torque breakpoint with
  // wheel rates of 16 rad/s failed. IDA's first step, 0.5 / ||dy/dt|| in its error weights
  // (~3e-12 s at rtol 1e-8, atol 1e-10), is below the spacing of doubles there (1.9e-9 s); the
  // integrator then starts from 16 of those spacings (backward-Euler error (h^2/2)|q''| ~ 1e-14,
  // far inside the tolerance) instead of failing as if the input were out of scale.
  const Model model;
  const double t0 = 8.4e6;
  const std::vector<Breakpoint> torque = {{t0, 0.02, 0.01}, {t0 + 0.5, 0.02, 0.01}, {t0 + 0.6, -0.01, 0.02}};
  Vector7<double> q0 = Vector7<double>::Zero();
  const Vector2<double> eta0(16.0, 15.0);
  ida::Simulator<> sim(model, torque_profile(torque.data(), int(torque.size())), q0, eta0, t0,
                       ida::Options{});
  INFO(sim.error());
  REQUIRE(sim.advance_to(t0 + 1.0)); // a start, then the restarts at t0 + 0.5 and t0 + 0.6
  CHECK(sim.stats().restarts >= 2);
  // the same motion from t = 0: the same state to the integration error
  std::vector<Breakpoint> shifted = torque;
  for (Breakpoint &b : shifted)
    b.t -= t0;
  ida::Simulator<> ref(model, torque_profile(shifted.data(), int(shifted.size())), q0, eta0, 0.0,
                       ida::Options{});
  REQUIRE(ref.advance_to(1.0));
  // 1e-6 m: the default tolerances' error over 1 s (rtol 1e-8 of ~16 m travelled, and the
  // profile's breakpoints resolved only to t's spacing of 1.9e-9 s at 16 rad/s x 0.03 m)
  CHECK(std::abs(sim.y()[coord::X] - ref.y()[coord::X]) < 1e-6);
  CHECK(std::abs(sim.y()[coord::PSI] - ref.y()[coord::PSI]) < 1e-6);
}

TEST_CASE("bad options and inputs are rejected", "[ida][errors]") {
  const Model model;
  const std::vector<Breakpoint> points = {{0.0, 0.01, 0.01}};
  const TorqueProfile torque = torque_profile(points.data(), 1);
  const Vector7<double> q0 = Vector7<double>::Zero();
  const Vector2<double> eta0 = Vector2<double>::Zero();
  ida::Options bad;
  bad.rtol = 0.0;
  CHECK_THROWS_AS(ida::Simulator<>(model, torque, q0, eta0, 0.0, bad), std::invalid_argument);
  bad = ida::Options{};
  bad.alpha = -1.0;
  CHECK_THROWS_AS(ida::Simulator<>(model, torque, q0, eta0, 0.0, bad), std::invalid_argument);
  bad = ida::Options{};
  bad.max_steps = -1;
  CHECK_THROWS_AS(ida::Simulator<>(model, torque, q0, eta0, 0.0, bad), std::invalid_argument);
  Vector7<double> qnan = q0;
  qnan[0] = std::nan("");
  CHECK_THROWS_AS(ida::Simulator<>(model, torque, qnan, eta0, 0.0, ida::Options{}), std::invalid_argument);
  ida::Simulator<> sim(model, torque, q0, eta0, 0.0, ida::Options{});
  REQUIRE(sim.advance_to(0.5));
  CHECK(sim.advance_to(0.5)); // same time: nothing to do
  CHECK_FALSE(sim.advance_to(0.25));
  CHECK(sim.error().find("advance_to") != std::string::npos);
}

TEST_CASE("the structured linear solver solves the iteration matrix", "[ida][solver]") {
  // StructuredSolver eliminates the q rows (cj I, -I, 0) and factors the 12x12 rest. Against
  // Eigen's full-pivoting LU on dae_jacobian() at random states and step sizes (cj = 1/h-like, 10 to
  // 1e8). Both are backward stable: the residual |J x - b| is bounded by a few eps |J| |x|, and
  // x agrees to cond(J) eps; the bound 1e-8 relative allows cond(J) up to ~1e7.
  auto check_solver = [](auto solver, const char *name) {
    RandomStates<double> rs;
    for (const NamedParams<double> &set : parameter_sets<double>()) {
      const Model model(set.params);
      for (int k = 0; k < 50; ++k) {
        const Vector7<double> q = rs.q();
        DaeVector<double> y, ydot;
        y << q, coordinate_rates(model, q, rs.eta()), Vector5<double>::Random();
        ydot << rs.qdot(), rs.qdot(20.0), Vector5<double>::Zero();
        const double cj = std::pow(10.0, rs.uniform(1.0, 8.0));
        const DaeMatrix<double> J = dae_jacobian(model, y, ydot, cj);
        REQUIRE(solver.factor(J.data()) == ricimaf::ida::detail::kLinSolSuccess);
        DaeVector<double> b = DaeVector<double>::Random(), x;
        solver.solve(b.data(), x.data());
        const DaeVector<double> expected = J.fullPivLu().solve(b);
        INFO(name << ", " << set.name << ", cj " << cj);
        CHECK((J * x - b).norm() <= 1e-12 * J.norm() * x.norm());
        CHECK((x - expected).norm() <= 1e-8 * expected.norm());
        solver.solve(b.data(), b.data()); // in place (IDA may pass x == b)
        CHECK((b - x).norm() == 0.0);
      }
    }
    // A zero pivot is IDA's recoverable failure, not a division by zero.
    const DaeMatrix<double> zero = DaeMatrix<double>::Zero();
    CHECK(solver.factor(zero.data()) == SUNLS_LUFACT_FAIL);
  };
  check_solver(ida::detail::StructuredSolver{}, "StructuredSolver");
}

TEST_CASE("the structured linear solver with a stepper drive's wheel-angle columns", "[ida][solver]") {
  // With the stepper drive (docs/model.md section 13) the iteration matrix gains d tau / d theta in the
  // q columns theta_r, theta_l of the v rows (beside psi and sigma): the solver must take them.
  // Against Eigen's full-pivoting LU as above, same bounds.
  DriveParams p;
  p.robot.motor.gear_ratio = 3.0;
  const DriveModel model(p);
  const std::vector<Breakpoint> rates = {{0.0, 2.0, 1.0}, {0.4, 14.0, 9.0}};
  const StepperDrive drive(StepperPair(model), PiecewiseLinear(rates.data(), int(rates.size())),
                           Vector2<double>(0.1, -0.2));
  RandomStates<double> rs;
  ida::detail::StructuredSolver solver;
  for (int k = 0; k < 50; ++k) {
    const Vector7<double> q = rs.q();
    DaeVector<double> y, ydot;
    y << q, coordinate_rates(model, q, rs.eta()), Vector5<double>::Random();
    ydot << rs.qdot(), rs.qdot(20.0), Vector5<double>::Zero();
    const double cj = std::pow(10.0, rs.uniform(1.0, 8.0));
    DaeMatrix<double> J;
    dae_jacobian_to(model, 0.2, y, ydot, cj, 0.0, drive, J);
    const DaeMatrix<double> plain = dae_jacobian(model, y, ydot, cj);
    REQUIRE((J - plain).col(IQ + coord::THETA_R).cwiseAbs().maxCoeff() > 0.0); // the columns are there
    REQUIRE(solver.factor(J.data()) == ida::detail::kLinSolSuccess);
    DaeVector<double> b = DaeVector<double>::Random(), x;
    solver.solve(b.data(), x.data());
    const DaeVector<double> expected = J.fullPivLu().solve(b);
    INFO("cj " << cj);
    CHECK((J * x - b).norm() <= 1e-12 * J.norm() * x.norm());
    CHECK((x - expected).norm() <= 1e-8 * expected.norm());
  }
}

TEST_CASE("the fixed-size linear solver and vector operations match SUNDIALS' own", "[ida][solver]") {
  // Same equations, same algorithms (LU with row pivoting; the same vector formulas).
  const Model model;
  const Scenario s = straight_then_turn();
  const TorqueProfile torque = torque_profile(s.torque.data(), int(s.torque.size()));
  auto run = [&](bool fast, bool project) {
    ida::Options opt;
    opt.project = project;
    auto go = [&](auto &sim) {
      REQUIRE(sim.advance_to(s.duration));
      return std::make_pair(DaeVector<double>(sim.y()), sim.stats().steps);
    };
    if (fast) {
      ida::detail::Integrator<TorqueProfile> sim(model, torque, s.q0, s.eta0, 0.0, opt);
      return go(sim);
    }
    ida::detail::Integrator<TorqueProfile, SundialsOwnSetup> sim(model, torque, s.q0, s.eta0, 0.0, opt);
    return go(sim);
  };
  auto compare = [](const std::pair<DaeVector<double>, long> &ours,
                    const std::pair<DaeVector<double>, long> &theirs, double rel, long steps) {
    INFO("steps " << ours.second << " vs " << theirs.second);
    const double pos = std::max(1.0, ours.first.segment<2>(IQ).cwiseAbs().maxCoeff());
    const double rate = std::max(1.0, ours.first.segment<7>(IV).cwiseAbs().maxCoeff());
    CHECK(std::abs(ours.first[coord::X] - theirs.first[coord::X]) < rel * pos);
    CHECK(std::abs(ours.first[coord::Y] - theirs.first[coord::Y]) < rel * pos);
    CHECK((ours.first.segment<7>(IV) - theirs.first.segment<7>(IV)).cwiseAbs().maxCoeff() < rel * rate);
    CHECK(std::abs(ours.second - theirs.second) <= steps);
  };
  SECTION("the plain DAE (IDA_NORMAL): the same run") {
    // The runs differ only in the order of rounding, ~1e-16 relative per operation (measured:
    // bitwise equal); bounds of 1e-10 relative to each quantity's size (positions ~10 m, wheel
    // rates ~90 rad/s), far below the integration error at rtol 1e-8, and the same steps.
    compare(run(true, false), run(false, false), 1e-10, 0);
  }
  SECTION("with the velocity projection (IDA_ONE_STEP): the same solution within the tolerance") {
    // Stepping one step at a time, IDA evaluates y(t_n) through N_VLinearCombination, which the
    // fixed-size version sums in another order: 1e-16 differences that the dynamics amplify
    // (measured with outputs every 1 ms: same steps, 1.6e-10 apart by t = 5 s) until one
    // step-size decision flips (783 vs 793 steps). From then on the runs differ by the
    // integration error: at rtol 1e-8 the reference error on this case is 7e-8 relative
    // (test above), so 1e-6 relative and 3 % of the steps bound a correct fast path.
    if (!projection_built()) return;
    const auto ours = run(true, true);
    compare(ours, run(false, true), 1e-6, ours.second * 3 / 100);
  }
}
