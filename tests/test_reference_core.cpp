// The four public reference cases (tests/reference/, computed independently of this project)
// reproduced by the core's own integration paths, with no SUNDIALS and no YAML:
// - simulate cases: the reduced 9-state ODE (ReducedSimulator, Dormand-Prince), multipliers
//   from the inverse dynamics at each output row;
// - inverse cases (docs/model.md section 11): q from qdot = S(q) eta(t) (MotionIntegrator), tau and
//   lambda from inverse_dynamics with etadot the slope of the segment that starts at the row time.
// The cases are transcribed by hand from tests/reference/*.yaml.
#include <catch2/catch.hpp>

#include <vector>

#include "output_times.hpp"
#include "reference_support.hpp"
#include <ricimaf/ricimaf.hpp>

using namespace ricimaf;

namespace {
struct Case {
  const char *name;
  double duration, step;
  double sigma0;
  Vector2<double> eta0; // simulate cases only
  std::vector<Breakpoint> profile;
};

using ricimaf_test::output_times;

// tests/reference/*.scenario.yaml, written out (this test uses the core alone, no YAML loader)
Case straight_then_turn() {
  return {"straight_then_turn",
          6.0,
          0.01,
          0.3,
          {0, 0},
          {{0, 0, 0}, {1, 0.03, 0.03}, {3, 0.03, 0.03}, {3.1, 0.03, 0}, {6, 0.03, 0}}};
}
Case reverse_flip() {
  return {"reverse_flip", 4.0, 0.01, 0.1, {10, 10}, {{0, -0.04, -0.04}}};
}

// Tolerances: rtol 1e-11 / atol 1e-13 leave the integration error (~1e-10 in sigma, amplified
// ~200x in dsigma by the caster's relaxation rate u/d) two decades below the reference rule.
const RkOptionsTpl<double> tight{1e-11, 1e-13, 0};

std::vector<TrajectoryRow> run_simulate(const Model &model, const Case &c, bool dense = false) {
  const PiecewiseLinear torque(c.profile.data(), int(c.profile.size()));
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::SIGMA] = c.sigma0;
  RkOptionsTpl<double> opt = tight;
  opt.dense_output = dense;
  ReducedSimulator sim(model, torque, q0, c.eta0, 0.0, opt);
  std::vector<TrajectoryRow> rows;
  for (double t : output_times(c.duration, c.step)) {
    REQUIRE(sim.advance_to(t));
    rows.push_back(sim.row()); // lambda from the inverse dynamics at the current etadot
  }
  return rows;
}

std::vector<TrajectoryRow> run_inverse(const Model &model, const Case &c) {
  const PiecewiseLinear rates(c.profile.data(), int(c.profile.size()));
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::SIGMA] = c.sigma0;
  MotionIntegrator mi(model, rates, q0, 0.0, tight);
  std::vector<TrajectoryRow> rows;
  for (double t : output_times(c.duration, c.step)) {
    REQUIRE(mi.advance_to(t));
    rows.push_back(mi.row()); // tau, lambda from the inverse dynamics with the profile's slope at t
  }
  return rows;
}

void check_case(const std::vector<TrajectoryRow> &rows, const char *name) {
  const ricimaf_test::Table expected =
      ricimaf_test::read_csv(ricimaf_test::reference_path(std::string(name) + ".csv"));
  const ricimaf_test::Comparison cmp =
      ricimaf_test::compare_to_reference(expected, ricimaf_test::table_from_rows(rows));
  INFO(cmp.summary());
  CHECK(cmp.problem.empty());
  CHECK(cmp.ok);
  // the rows are steps of the integrator, not interpolations: the worst entry is far inside the rule
  CHECK(cmp.worst_ratio < 0.1);
}
} // namespace

TEST_CASE("reference straight_then_turn by the reduced ODE (rk path)", "[reference][rk]") {
  const Model model;
  const Case c = straight_then_turn();
  check_case(run_simulate(model, c), c.name);
}

TEST_CASE("reference reverse_flip by the reduced ODE (rk path)", "[reference][rk]") {
  const Model model;
  const Case c = reverse_flip();
  check_case(run_simulate(model, c), c.name);
}

TEST_CASE("reference cases by the reduced ODE with dense output (rows interpolated)", "[reference][rk]") {
  // The 4th-order continuous extension between free steps: at rtol 1e-11 its error stays far
  // inside the rule, like the steps themselves.
  const Model model;
  for (const Case &c : {straight_then_turn(), reverse_flip()})
    check_case(run_simulate(model, c, true), c.name);
}

TEST_CASE("reference trapezoid_turn by the motion integrator and the inverse dynamics",
          "[reference][inverse]") {
  const Model model;
  const Case c{"trapezoid_turn",
               5.5,
               0.01,
               0.3,
               {0, 0},
               {{0, 0, 0}, {0.6, 12, 12}, {2.0, 12, 12}, {2.3, 15, 9}, {4.0, 15, 9}, {4.8, 0, 0}}};
  check_case(run_inverse(model, c), c.name);
}

TEST_CASE("reference hard_stop by the motion integrator and the inverse dynamics", "[reference][inverse]") {
  const Model model;
  const Case c{"hard_stop", 2.5, 0.01, 0.1, {0, 0}, {{0, 0, 0}, {0.3, 25, 25}, {1.5, 25, 25}, {1.65, 0, 0}}};
  const std::vector<TrajectoryRow> rows = run_inverse(model, c);
  check_case(rows, c.name);
  // slip is predicted from t = 1.50 s (the stop), not before: grip > mu = 0.8 on the driven wheels
  double first_slip = -1;
  for (const auto &r : rows)
    if (first_slip < 0 && r.loads.normal_r > 0 && r.loads.grip_r > model.params().friction.ground_mu)
      first_slip = r.t;
  CHECK(first_slip == Approx(1.50).margin(1e-9));
}
