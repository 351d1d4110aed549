// Round trip (docs/model.md sections 7 and 11): the torques the inverse dynamics reports along a
// commanded motion, fed back as a torque profile to the forward dynamics, reproduce the motion.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <ricimaf/ricimaf.hpp>

using namespace ricimaf;

TEST_CASE("inverse then forward dynamics reproduces the commanded motion", "[roundtrip]") {
  const Model model;
  // trapezoid_turn (tests/reference/trapezoid_turn.motion.yaml): ramps, cruise, a left turn, a stop
  const std::vector<Breakpoint> rates_bp = {{0, 0, 0},    {0.6, 12, 12}, {2.0, 12, 12},
                                            {2.3, 15, 9}, {4.0, 15, 9},  {4.8, 0, 0}};
  const PiecewiseLinear rates(rates_bp.data(), int(rates_bp.size()));
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::SIGMA] = 0.3;
  const double T = 5.5;
  const RkOptionsTpl<double> tight{1e-11, 1e-13, 0};

  // Sample tau(t) every h inside each segment. tau jumps where etadot does (at the breakpoints), so
  // each segment also gets a sample eps before its end, evaluated with that segment's slope: the
  // piecewise-linear torque profile then crosses each jump within eps.
  const double h = 1e-3, eps = 1e-9;
  std::vector<double> grid;
  std::vector<double> ends = {0.0};
  for (const auto &b : rates_bp)
    if (b.t > 0) ends.push_back(b.t);
  ends.push_back(T);
  for (std::size_t k = 0; k + 1 < ends.size(); ++k) {
    const double a = ends[k], b = ends[k + 1];
    const int n = int(std::ceil((b - a) / h - 1e-9));
    for (int i = 0; i < n; ++i)
      grid.push_back(a + (b - a) * i / n);
    grid.push_back(b - eps);
  }
  grid.push_back(T);
  MotionIntegrator motion(model, rates, q0, 0.0, tight);
  std::vector<Breakpoint> torque_bp;
  std::vector<Vector7<double>> q_cmd;
  for (double t : grid) {
    REQUIRE(motion.advance_to(t));
    const InverseResult inv = inverse_dynamics(model, motion.q(), rates.value(t), rates.slope(t));
    torque_bp.push_back({t, inv.tau[0], inv.tau[1]});
    q_cmd.push_back(motion.q());
  }
  // The sampling error: linear interpolation of a smooth tau on an interval h errs by at most
  // h^2/8 max|tau''|; estimate max|tau''| from second differences of the samples inside segments.
  double tau2 = 0;
  for (std::size_t i = 1; i + 1 < torque_bp.size(); ++i) {
    const double h1 = torque_bp[i].t - torque_bp[i - 1].t, h2 = torque_bp[i + 1].t - torque_bp[i].t;
    if (std::abs(h1 - h2) > 1e-12) continue; // across a segment end
    for (int w = 0; w < 2; ++w) {
      auto v = [&](std::size_t j) { return w ? torque_bp[j].left : torque_bp[j].right; };
      tau2 = std::max(tau2, std::abs(v(i + 1) - 2 * v(i) + v(i - 1)) / (h1 * h1));
    }
  }
  // A torque error dtau gives a wheel-rate error of at most about dtau T / H_min, H = S^T M S the
  // reduced inertia (its smallest eigenvalue, at sigma = 0; the caster's share is tiny).
  const Matrix7x2<double> Sb = body_null_space_basis(model, 0.0);
  const Matrix2<double> H = Sb.transpose() * body_mass_matrix(model, 0.0) * Sb;
  const double Hmin =
      0.5 * (H.trace() - std::sqrt((H(0, 0) - H(1, 1)) * (H(0, 0) - H(1, 1)) + 4 * H(0, 1) * H(0, 1)));
  const double dtau = h * h / 8 * tau2;
  const double eta_tol = 10 * dtau * T / Hmin; // factor 10: the error also feeds back through sigma
  INFO("max |tau''| = " << tau2 << " N m/s^2, eta tolerance " << eta_tol << " rad/s");
  REQUIRE(eta_tol < 1e-2); // the bound is meaningful: 1e-2 rad/s is 0.1 % of the cruise rate

  const PiecewiseLinear torque(torque_bp.data(), int(torque_bp.size()));
  ReducedSimulator sim(model, torque, q0, rates.value(0.0), 0.0, tight);
  double worst_eta = 0, worst_pos = 0;
  for (std::size_t i = 0; i < grid.size(); i += 10) {
    REQUIRE(sim.advance_to(grid[i]));
    worst_eta = std::max(worst_eta, (sim.eta() - rates.value(grid[i])).cwiseAbs().maxCoeff());
    worst_pos = std::max(worst_pos, std::hypot(sim.q()[coord::X] - q_cmd[i][coord::X],
                                               sim.q()[coord::Y] - q_cmd[i][coord::Y]));
  }
  INFO("worst wheel-rate error " << worst_eta << " rad/s, position error " << worst_pos << " m");
  CHECK(worst_eta < eta_tol);
  CHECK(worst_pos < eta_tol * model.r() * T); // position error: the integral of r * eta error
}
