// Normal loads and grip (docs/model.md section 10).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "test_support.hpp"

using namespace ricimaf;
using ricimaf_test::RandomStates;

TEST_CASE("at rest the loads are the static distribution, computed by hand for RICIMAF", "[loads]") {
  const Model model;
  // sigma = 0: caster contact at x_c = p - d = 0.08 m on the centre line. Mass centre (docs/model.md s. 10):
  // x_G = (m_c a + m_f p + m_cw (p - d)) / m = (1.5*0.02 + 0.01*0.1 + 0.015*0.08) / 1.645 m.
  const double m = 1.5 + 2 * 0.06 + 0.01 + 0.015, g = 9.80665;
  const double xg = (1.5 * 0.02 + 0.01 * 0.1 + 0.015 * 0.08) / m;
  const double Nc = xg * m * g / 0.08; // moments about the axle
  const double Nw = (m * g - Nc) / 2;  // the wheels share the rest equally (symmetric layout)
  const ContactLoads L = contact_loads(model, 0.0, Vector5<double>::Zero());
  REQUIRE(L.determinate);
  CHECK(L.normal_caster == Approx(Nc).epsilon(1e-14));
  CHECK(L.normal_r == Approx(Nw).epsilon(1e-14));
  CHECK(L.normal_l == Approx(Nw).epsilon(1e-14));
  CHECK(Nc == Approx(3.947).margin(5e-4)); // the reference README's cruise value
  CHECK(L.grip_r == 0.0);
  CHECK(L.grip_caster == 0.0);
  // constant velocity in a straight line needs no floor force: the same loads
  Vector7<double> q = Vector7<double>::Zero();
  const InverseResult inv = inverse_dynamics(model, q, Vector2<double>(20, 20), Vector2<double>(0, 0));
  CHECK(inv.lambda.cwiseAbs().maxCoeff() < 1e-15);
  const ContactLoads L2 = contact_loads(model, 0.0, inv.lambda);
  CHECK(L2.normal_caster == Approx(Nc).epsilon(1e-14));
}

TEST_CASE("the loads always sum to m g and satisfy the moment equations", "[loads]") {
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int k = 0; k < 100; ++k) {
      const Vector7<double> q = rs.q();
      const InverseResult inv = inverse_dynamics(model, q, rs.eta(20), rs.eta(40));
      const ContactLoads L = contact_loads(model, q[coord::SIGMA], inv.lambda);
      if (!L.determinate) continue;
      const double W = model.mass() * gravity<double>();
      CHECK(L.normal_r + L.normal_l + L.normal_caster == Approx(W).epsilon(1e-12));
      const Vector2<double> G = mass_centre(model, q[coord::SIGMA]),
                            C = caster_contact(model, q[coord::SIGMA]);
      const Vector2<double> F = floor_force(q[coord::SIGMA], inv.lambda);
      const double h = model.params().geometry.com_height, hl = model.l() / 2;
      const double mx = L.normal_r * (0 - G[0]) + L.normal_l * (0 - G[0]) + L.normal_caster * (C[0] - G[0]);
      const double my =
          L.normal_r * (-hl - G[1]) + L.normal_l * (hl - G[1]) + L.normal_caster * (C[1] - G[1]);
      const double scale = W * (std::abs(model.p()) + model.d() + model.l()) + h * F.norm();
      CHECK(std::abs(mx + h * F[0]) < 1e-12 * scale);
      CHECK(std::abs(my + h * F[1]) < 1e-12 * scale);
    }
  }
}

TEST_CASE("F from the multipliers is m a_G (momentum balance)", "[loads]") {
  // a_G by central differences of the mass centre's world position along the motion.
  const Model model;
  RandomStates<double> rs;
  for (int k = 0; k < 20; ++k) {
    const Vector7<double> q = rs.q();
    const Vector2<double> eta = rs.eta(15), etadot = rs.eta(30);
    const InverseResult inv = inverse_dynamics(model, q, eta, etadot);
    auto G_world = [&](double s) {
      // second-order Taylor path q(s), with qdot = S eta and qddot = S etadot + Sdot eta
      const Vector7<double> qd = coordinate_rates(model, q, eta);
      const Vector7<double> qdd =
          null_space_basis(model, q) * etadot + null_space_basis_dot(model, q, eta) * eta;
      const Vector7<double> qs = q + s * qd + 0.5 * s * s * qdd;
      const Vector2<double> gb = mass_centre(model, qs[coord::SIGMA]);
      const double c = std::cos(qs[coord::PSI]), sn = std::sin(qs[coord::PSI]);
      return Vector2<double>(qs[coord::X] + c * gb[0] - sn * gb[1], qs[coord::Y] + sn * gb[0] + c * gb[1]);
    };
    const double h = 1e-4; // truncation h^2 x'''' ~ 1e-8 * 1e3, rounding eps / h^2 ~ 2e-8 m/s^2
    const Vector2<double> aw = (G_world(h) - 2 * G_world(0) + G_world(-h)) / (h * h);
    const double c = std::cos(q[coord::PSI]), sn = std::sin(q[coord::PSI]);
    const Vector2<double> ab(c * aw[0] + sn * aw[1], -sn * aw[0] + c * aw[1]);
    const Vector2<double> F = floor_force(q[coord::SIGMA], inv.lambda);
    CHECK((F - model.mass() * ab).norm() < 1e-4 * std::max(1.0, F.norm()));
  }
}

TEST_CASE("forward acceleration moves load to the rear; a left turn loads the right wheel", "[loads]") {
  const Model model;
  const Vector7<double> q = Vector7<double>::Zero();
  const ContactLoads rest = contact_loads(model, 0.0, Vector5<double>::Zero());
  const InverseResult acc = inverse_dynamics(model, q, Vector2<double>(0, 0), Vector2<double>(50, 50));
  const ContactLoads La = contact_loads(model, 0.0, acc.lambda);
  CHECK(La.normal_caster < rest.normal_caster); // the caster is in front (p > 0)
  CHECK(La.normal_r > rest.normal_r);
  // braking does the opposite
  const InverseResult brk = inverse_dynamics(model, q, Vector2<double>(20, 20), Vector2<double>(-50, -50));
  CHECK(contact_loads(model, 0.0, brk.lambda).normal_caster > rest.normal_caster);
  // a steady left turn (omega > 0) at the caster's equilibrium angle for that turn
  const Vector2<double> eta(15, 9);
  const Twist tw = twist_from_wheel_rates(model, eta);
  double sigma = 0; // find sigmadot(sigma) = 0 near 0 by Newton on the swivel equation
  for (int i = 0; i < 50; ++i) {
    const double f = caster_swivel_rate(model, sigma, tw), h = 1e-7;
    sigma -=
        f / ((caster_swivel_rate(model, sigma + h, tw) - caster_swivel_rate(model, sigma - h, tw)) / (2 * h));
  }
  Vector7<double> qs = Vector7<double>::Zero();
  qs[coord::SIGMA] = sigma;
  const InverseResult turn = inverse_dynamics(model, qs, eta, Vector2<double>(0, 0));
  const ContactLoads Lt = contact_loads(model, sigma, turn.lambda);
  CHECK(turn.lambda[LATERAL] > 0); // centripetal, towards the left
  CHECK(Lt.normal_r > Lt.normal_l);
  // the trapezoid_turn reference: sigma = 0.19645 and N = (6.250, 5.925, 3.958) N in this turn
  CHECK(sigma == Approx(0.19645).margin(1e-5));
  CHECK(Lt.normal_r == Approx(6.250).margin(1e-3));
  CHECK(Lt.normal_l == Approx(5.925).margin(1e-3));
  CHECK(Lt.normal_caster == Approx(3.958).margin(1e-3));
}

TEST_CASE("collinear contacts give NaN loads, not invented numbers; a lifted contact needs infinite grip",
          "[loads]") {
  Params prm;
  prm.geometry.caster_pivot_offset = 0.02; // p = d: at sigma = 0 the caster contact is on the axle
  const Model model(prm);
  const ContactLoads L = contact_loads(model, 0.0, Vector5<double>::Zero());
  CHECK_FALSE(L.determinate);
  CHECK(std::isnan(L.normal_r));
  CHECK(std::isnan(L.grip_caster));
  // slightly off the line the loads are determinate again
  CHECK(contact_loads(model, 0.1, Vector5<double>::Zero()).determinate);
  // A tall robot in a fast left turn: the inner (left) wheel lifts.
  Params tall;
  tall.geometry.com_height = 0.5;
  const Model mt(tall);
  const Vector2<double> eta(40, 10);
  const Twist tw = twist_from_wheel_rates(mt, eta);
  Vector7<double> q = Vector7<double>::Zero();
  q[coord::SIGMA] = std::atan2(mt.p() * tw.omega, tw.u) -
                    std::asin(mt.d() * tw.omega / std::hypot(tw.u, mt.p() * tw.omega));
  REQUIRE(std::abs(caster_swivel_rate(mt, q[coord::SIGMA], tw)) < 1e-9); // the caster's steady angle
  const InverseResult inv = inverse_dynamics(mt, q, eta, Vector2<double>(0, 0));
  const ContactLoads Lt = contact_loads(mt, q[coord::SIGMA], inv.lambda);
  CHECK(Lt.normal_l < 0);
  CHECK(std::isinf(Lt.grip_l));
  CHECK(std::isfinite(Lt.grip_r));
  CHECK(Lt.grip_r > 0);
}
