// Kinematics (docs/model.md section 4; paper eq. 1-15): wheel rates <-> twist, J(psi) and J+, eq. (15),
// exact-arc odometry, and the paper-convention mapping of docs/model.md section 2.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "test_support.hpp"

using namespace ricimaf;
using ricimaf_test::RandomStates;

TEMPLATE_TEST_CASE("inverse kinematics after forward kinematics is the identity", "[kinematics]", float,
                   double) {
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon();
  for (const auto &set : ricimaf_test::parameter_sets<S>()) {
    const ModelTpl<S> model(set.params);
    RandomStates<S> rs;
    for (int i = 0; i < 200; ++i) {
      const Vector2<S> eta = rs.eta();
      const Vector2<S> back = wheel_rates_from_twist(model, twist_from_wheel_rates(model, eta));
      // a handful of roundings on numbers of size |eta| <= 30 rad/s
      CHECK(ricimaf_test::max_abs(back - eta) <= 16 * eps * 30);
      TwistTpl<S> tw{S(rs.uniform(-1.5, 1.5)), S(rs.uniform(-8, 8))};
      const TwistTpl<S> tw2 = twist_from_wheel_rates(model, wheel_rates_from_twist(model, tw));
      CHECK(std::abs(tw2.u - tw.u) <= 64 * eps * 2);
      CHECK(std::abs(tw2.omega - tw.omega) <= 64 * eps * 10);
    }
  }
}

TEST_CASE("twist formulas of docs/model.md section 4 with hand values", "[kinematics]") {
  const Model model; // r = 0.04 m, l = 0.2 m
  const Twist tw = twist_from_wheel_rates(model, 10.0, 5.0);
  CHECK(tw.u == Approx(0.04 * 15 / 2).epsilon(1e-15));      // 0.3 m/s
  CHECK(tw.omega == Approx(0.04 * 5 / 0.2).epsilon(1e-15)); // 1.0 rad/s, left turn
  const Vector2<double> eta = wheel_rates_from_twist(model, Twist{0.3, 1.0});
  CHECK(eta[0] == Approx(10.0).epsilon(1e-15));
  CHECK(eta[1] == Approx(5.0).epsilon(1e-15));
}

TEMPLATE_TEST_CASE("J+ J = I and J+ is the least-squares inverse", "[kinematics]", float, double) {
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon();
  RandomStates<S> rs;
  for (int i = 0; i < 200; ++i) {
    const S psi = S(rs.uniform(-7, 7));
    const Matrix3x2<S> J = pose_rate_jacobian(psi);
    CHECK(ricimaf_test::max_abs(Matrix2<S>(pose_rate_jacobian_pinv(psi) * J) - Matrix2<S>::Identity()) <=
          4 * eps);
    // A pose rate with a lateral (slipping) part: J+ returns the twist that minimises |J t - pdot|,
    // i.e. the residual is orthogonal to the columns of J.
    Vector3<S> pdot(S(rs.uniform(-1, 1)), S(rs.uniform(-1, 1)), S(rs.uniform(-2, 2)));
    const TwistTpl<S> t = twist_from_pose_rate(psi, pdot);
    const Vector3<S> res = pdot - J * Vector2<S>(t.u, t.omega);
    CHECK(ricimaf_test::max_abs(Vector2<S>(J.transpose() * res)) <= 8 * eps * 2);
    // and the residual is exactly the lateral velocity -xdot sin psi + ydot cos psi
    const S lateral = -pdot[0] * std::sin(psi) + pdot[1] * std::cos(psi);
    CHECK(std::abs(res.norm() - std::abs(lateral)) <= 16 * eps * 2);
  }
}

// Paper eq. (5), (6), (9) and (15) under the docs/model.md section 2 mapping: tests/test_paper_mapping.cpp.

namespace {
// The pose after dt with a constant twist by a fine RK4 integration of xdot = u cos psi,
// ydot = u sin psi, psidot = omega (long double, 20000 steps: error ~ (omega dt / n)^4, far below 1e-15).
Pose integrate_pose_rk4(Pose p0, Twist tw, double dt) {
  const int n = 20000;
  long double x = p0.x, y = p0.y, psi = p0.psi;
  const long double h = (long double)dt / n;
  for (int i = 0; i < n; ++i) {
    auto fx = [&](long double ps) { return (long double)tw.u * std::cos(ps); };
    auto fy = [&](long double ps) { return (long double)tw.u * std::sin(ps); };
    const long double p1 = psi, p2 = psi + h / 2 * tw.omega, p4 = psi + h * tw.omega;
    x += h / 6 * (fx(p1) + 4 * fx(p2) + fx(p4));
    y += h / 6 * (fy(p1) + 4 * fy(p2) + fy(p4));
    psi = p4;
  }
  return {double(x), double(y), double(psi)};
}
} // namespace

TEST_CASE("exact-arc odometry agrees with a fine integration of the pose equations",
          "[kinematics][odometry]") {
  RandomStates<double> rs;
  for (int i = 0; i < 20; ++i) {
    const Pose p0{rs.uniform(-1, 1), rs.uniform(-1, 1), rs.uniform(-4, 4)};
    const Twist tw{rs.uniform(-1, 1), rs.uniform(-6, 6)};
    const double dt = rs.uniform(0.01, 2.0);
    const Pose exact = integrate_arc(p0, tw, dt);
    const Pose fine = integrate_pose_rk4(p0, tw, dt);
    // both are accurate to rounding; 1e-12 m allows the accumulated rounding of 20000 steps
    CHECK(std::abs(exact.x - fine.x) < 1e-12);
    CHECK(std::abs(exact.y - fine.y) < 1e-12);
    CHECK(std::abs(exact.psi - fine.psi) < 1e-12);
  }
}

TEMPLATE_TEST_CASE("exact-arc odometry at omega = 0 and omega = 1e-12", "[kinematics][odometry]", float,
                   double) {
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon();
  const PoseTpl<S> p0{S(0.5), S(-0.25), S(0.7)};
  for (S omega : {S(0), S(1e-12), S(-1e-12), S(1e-7), S(2e-3)}) {
    const TwistTpl<S> tw{S(0.8), omega};
    const S dt = S(0.5);
    const PoseTpl<S> p = integrate_arc(p0, tw, dt);
    REQUIRE(std::isfinite(p.x));
    REQUIRE(std::isfinite(p.y));
    // Reference in long double from the closed form of the arc, with the chord written as
    // 2 (u/omega) sin(omega dt / 2) (no division trouble in long double for these omegas except 0).
    const long double th = (long double)omega * dt, mid = p0.psi + th / 2;
    const long double chord = omega == 0 ? (long double)tw.u * dt : 2.0L * tw.u / omega * std::sin(th / 2);
    const long double xr = p0.x + chord * std::cos(mid), yr = p0.y + chord * std::sin(mid);
    // a few roundings of numbers of size ~1
    CHECK(std::abs(double(p.x - S(xr))) <= 8 * eps);
    CHECK(std::abs(double(p.y - S(yr))) <= 8 * eps);
    CHECK(std::abs(double(p.psi - S(p0.psi + th))) <= 4 * eps);
  }
}

TEST_CASE("odometry_step from wheel increments equals the arc of the matching twist",
          "[kinematics][odometry]") {
  const Model model;
  const Pose p0{0, 0, 0};
  // a full circle: right wheel travels more; after the increments that turn by 2 pi the robot is back
  const double turn = 2 * M_PI, travel = 1.0; // rad, m
  const Vector2<double> d = wheel_rates_from_twist(model, Twist{travel, turn});
  const Pose p = odometry_step(model, p0, d[0], d[1]);
  CHECK(std::abs(p.x) < 1e-15);
  CHECK(std::abs(p.y) < 1e-15);
  CHECK(p.psi == Approx(turn).epsilon(1e-15));
}
