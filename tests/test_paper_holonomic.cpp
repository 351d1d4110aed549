// The holonomic invariant psi - (r/l)(theta_r - theta_l) of the paper's eq. (24) (docs/model.md
// section 9 item 17; kinematics.hpp::holonomic_invariant): its rate against the rolling rows of
// A(q), and its drift along a reduced-ODE run (ReducedSimulator) and an IDA run
// (ida::Simulator, only when ricimaf::ida is built: RICIMAF_TEST_IDA).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "test_support.hpp"

#if RICIMAF_TEST_IDA
#include "ricimaf/ida/simulator.hpp"
#endif

using namespace ricimaf;
using ricimaf_test::RandomStates;

TEMPLATE_TEST_CASE("holonomic_invariant: psi - (r/l)(theta_r - theta_l), with a hand value",
                   "[paper][holonomic]", float, double) {
  using S = TestType;
  const ModelTpl<S> model; // r = 0.04 m, l = 0.2 m: r/l = 0.2
  Vector7<S> q = Vector7<S>::Zero();
  q[coord::PSI] = S(0.3);
  q[coord::THETA_R] = S(2.0);
  q[coord::THETA_L] = S(1.0);
  q[coord::X] = S(5); // x, y, sigma and theta_c do not enter
  q[coord::SIGMA] = S(1);
  q[coord::THETA_C] = S(7);
  // 0.3 - 0.2 (2 - 1) = 0.1, within a few roundings of numbers <= 2
  CHECK(std::abs(holonomic_invariant(model, q) - S(0.1)) <= 8 * std::numeric_limits<S>::epsilon());
}

TEMPLATE_TEST_CASE("holonomic_invariant: its rate is (row 2 - row 3)/l of A(q) qdot, zero on S(q) eta",
                   "[paper][holonomic]", float, double) {
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon();
  for (const auto &set : ricimaf_test::parameter_sets<S>()) {
    const ParamsTpl<S> &p = set.params;
    const ModelTpl<S> model(p);
    const S l = p.geometry.track_width;
    RandomStates<S> rs;
    for (int i = 0; i < 200; ++i) {
      const Vector7<S> q = rs.q();
      // The invariant is linear in q, so the central difference has no truncation error at any
      // step; what is left is rounding: each evaluation is within ~4 eps of |psi| + |theta_r| +
      // |theta_l| (<= 12 + the step's displacement) and the difference divides it by 2 dt.
      const S dt = S(0.05);
      auto rate = [&](const Vector7<S> &qdot) {
        const Vector7<S> qp = q + dt * qdot, qm = q - dt * qdot;
        return (holonomic_invariant(model, qp) - holonomic_invariant(model, qm)) / (S(2) * dt);
      };
      auto bound = [&](const Vector7<S> &qdot) {
        const S size = std::abs(q[coord::PSI]) + std::abs(q[coord::THETA_R]) + std::abs(q[coord::THETA_L]) +
                       dt * (std::abs(qdot[coord::PSI]) + std::abs(qdot[coord::THETA_R]) +
                             std::abs(qdot[coord::THETA_L]));
        return 16 * eps * size / dt;
      };
      // Along the admissible motion qdot = S(q) eta: constant.
      const Vector7<S> qdot = coordinate_rates(model, q, rs.eta());
      CHECK(std::abs(rate(qdot)) <= bound(qdot));
      // Along any rate, slipping or not: (A qdot)_2 - (A qdot)_3 = l omega - r (thetadot_r -
      // thetadot_l) = l times the rate (docs/model.md section 5 rows 2, 3). A rate error in the
      // invariant's r/l, or in its sign, shows here.
      const Vector7<S> any = rs.qdot(10.0);
      const Vector5<S> rows = constraint_matrix(model, q) * any;
      const S expected = (rows[RIGHT_ROLL] - rows[LEFT_ROLL]) / l;
      // the rows' rounding: terms up to ~ (l/2 + r) |qdot| <= 10 m/s each, a few eps each
      CHECK(std::abs(rate(any) - expected) <= bound(any) + 16 * eps * 10 / l);
    }
  }
}

namespace {

/// A torque-driven run that turns both ways, brakes and reverses (the caster flips), from a
/// pose whose wheel angles are not zero, so the invariant is not 0 at t = 0.
struct Case {
  Vector7<double> q0;
  Vector2<double> eta0{8.0, 12.0};
  std::vector<Breakpoint> torque = {
      {0.0, 0.02, -0.01}, {1.0, 0.03, 0.01}, {2.0, -0.04, -0.02}, {3.5, -0.02, -0.04}, {5.0, 0.0, 0.01}};
  double duration = 5.0, output_step = 0.01;
  Case() { q0 << 0.1, -0.2, 0.3, 1.0, -2.0, 0.2, 0.5; }
};

/// The largest |h(q(t)) - h(q(0))| over the output times, the largest |psi|, |theta_r|,
/// |theta_l| met (the size of the numbers h is computed from), and the steps taken.
struct Drift {
  double worst = 0.0, size = 0.0;
  long steps = 0;
  Vector7<double> q_end = Vector7<double>::Zero(); ///< q at the last output time
};

template <typename Advance, typename Coordinates>
Drift measure(const Model &model, const Case &c, Advance &&advance, Coordinates &&coordinates) {
  Drift d;
  const double h0 = holonomic_invariant(model, coordinates());
  const int n = int(std::lround(c.duration / c.output_step));
  for (int k = 1; k <= n; ++k) {
    REQUIRE(advance(k * c.output_step));
    const Vector7<double> q = coordinates();
    d.worst = std::max(d.worst, std::abs(holonomic_invariant(model, q) - h0));
    d.size =
        std::max({d.size, std::abs(q[coord::PSI]), std::abs(q[coord::THETA_R]), std::abs(q[coord::THETA_L])});
    d.q_end = q;
  }
  return d;
}

// The two runs: the only places in this file that construct a simulator. The reduced ODE steps
// freely (dense output at the output times), so at a loose tolerance it takes few, long steps
// and carries a real integration error.
Drift reduced_run(const Model &model, const Case &c, double rtol, double atol) {
  const PiecewiseLinear torque(c.torque.data(), int(c.torque.size()));
  ReducedSimulator sim(model, torque, c.q0, c.eta0, 0.0, RkOptionsTpl<double>{rtol, atol, 0, true});
  Drift d = measure(
      model, c, [&](double t) { return sim.advance_to(t); }, [&] { return sim.q(); });
  d.steps = sim.stats().steps;
  return d;
}

#if RICIMAF_TEST_IDA
// project: the velocity projection, where this build has it (ida::kProjectionAvailable)
Drift ida_run(const Model &model, const Case &c, double rtol, double atol,
              bool project = ida::kProjectionAvailable) {
  const PiecewiseLinear torque(c.torque.data(), int(c.torque.size()));
  ida::Options opt;
  opt.rtol = rtol;
  opt.atol = atol;
  opt.project = project;
  ida::Simulator sim(model, torque, c.q0, c.eta0, 0.0, opt);
  Drift d = measure(
      model, c, [&](double t) { return sim.advance_to(t); },
      [&] { return Vector7<double>(sim.y().segment<NQ>(IQ)); });
  d.steps = sim.stats().steps;
  return d;
}
#endif

} // namespace

TEST_CASE("the holonomic invariant holds to rounding along reduced-ODE and IDA runs, at any tolerance",
          "[paper][holonomic][runs]") {
  // Why rounding, and not the integration error, bounds the drift: h(q) = psi - (r/l)(theta_r -
  // theta_l) is linear in q with constant coefficients, and h(qdot) = 0 is linear in the rates.
  // - Reduced ODE (Dormand-Prince): every stage rate satisfies h(qdot) = 0 up to one rounding,
  //   and the step and its dense output are linear combinations of stage rates.
  // - IDA: the predictor extrapolates a history on which h(q) = h0 and h(v) = 0; the F_q rows
  //   (qdot - v) and the difference of the two rolling rows of F_lambda, l (h(vdot) + alpha h(v)),
  //   are linear with constant coefficients, and so are those rows of the analytic iteration
  //   matrix, so every Newton correction has h(dv) = 0 and then h(dq) = 0; the projection and the
  //   restarts set v = S(q) eta, h(v) = 0.
  // So in exact arithmetic the drift is 0 whatever rtol is. Each accepted step adds an increment
  // to psi, theta_r and theta_l, one rounding of at most eps/2 |value| each; with the weights
  // (1, r/l, r/l) that is (1 + 2 r/l) eps/2 size <= eps size. The increments' own rounding and
  // IDA's predictor (a sum over up to 6 history arrays) add at most 3 eps size more: 4 eps size a
  // step, accumulating linearly in the worst case over the steps, plus the interpolation at an
  // output and the evaluation of h (8 eps size, not accumulating). Measured: 1e-14, at rtol 1e-4
  // and 1e-8 alike, 3-4 orders below this bound; a relative error of 1e-9 in r/l alone would
  // give 5e-8 here.
  const double eps = std::numeric_limits<double>::epsilon();
  const Model model;
  const Case c;
  const Drift ref = reduced_run(model, c, 1e-12, 1e-14); // for the integration error of psi
  auto check = [&](const char *what, double rtol, const Drift &d) {
    INFO(what << " at rtol " << rtol << ": drift " << d.worst << " rad over " << d.steps
              << " steps, |psi|, |theta| <= " << d.size << " rad");
    REQUIRE(d.size > 40.0); // the run turns the wheels far: the rounding is that of numbers ~47 rad
    CHECK(d.worst <= (4.0 * double(d.steps) + 8.0) * eps * d.size);
    if (rtol >= 1e-4) {
      // The same run's psi is off by its integration error, which is far above the drift: the
      // invariant does not hold because the run is accurate (measured: 8e-4 rad rk, 3e-4 IDA).
      CHECK(std::abs(d.q_end[coord::PSI] - ref.q_end[coord::PSI]) >
            1e3 * (4.0 * double(d.steps) + 8.0) * eps * d.size);
    }
  };
  for (double rtol : {1e-4, 1e-8}) {
    check("reduced ODE", rtol, reduced_run(model, c, rtol, rtol * 1e-2));
#if RICIMAF_TEST_IDA
    check("IDA", rtol, ida_run(model, c, rtol, rtol * 1e-2));
#endif
  }
#if RICIMAF_TEST_IDA
  // Nor is the velocity projection what keeps it: the plain DAE of docs/model.md section 8, whose
  // A v drifts (docs/ida.md), keeps h just as well.
  check("IDA without projection", 1e-8, ida_run(model, c, 1e-8, 1e-10, false));
#endif
}
