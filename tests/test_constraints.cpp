// Constraints and caster kinematics (docs/model.md section 5; paper eq. 20-29, 38-49).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "test_support.hpp"

using namespace ricimaf;
using ricimaf_test::max_abs;
using ricimaf_test::RandomStates;

TEMPLATE_TEST_CASE("A(q) S(q) = 0 at random states", "[constraints]", float, double) {
  using S = TestType;
  const S eps = std::numeric_limits<S>::epsilon();
  for (const auto &set : ricimaf_test::parameter_sets<S>()) {
    INFO(set.name);
    const ModelTpl<S> model(set.params);
    RandomStates<S> rs;
    for (int i = 0; i < 300; ++i) {
      const Vector7<S> q = rs.q();
      const Matrix5x7<S> A = constraint_matrix(model, q);
      const Matrix7x2<S> Sm = null_space_basis(model, q);
      // each entry of A S sums <= 7 products of entries bounded by max|A| max|S|
      const double scale = max_abs(A) * max_abs(Sm);
      CHECK(max_abs(Eigen::Matrix<S, 5, 2>(A * Sm)) <= 16 * eps * scale);
      // qdot = S eta is admissible
      const Vector2<S> eta = rs.eta();
      const Vector7<S> qd = coordinate_rates(model, q, eta);
      CHECK(max_abs(Vector7<S>(qd - Sm * eta)) <= 16 * eps * max_abs(Sm) * 30);
      CHECK(max_abs(Vector5<S>(A * qd)) <= 32 * eps * scale * 30);
      // A has full row rank: A A^T is well conditioned (the multipliers are unique)
      const Matrix5<S> AAt = A * A.transpose();
      CHECK(double(AAt.determinant()) > 1e-12);
    }
  }
}

TEST_CASE("A(q) and S(q) with hand values at psi = 0, sigma = 0", "[constraints]") {
  const Model model; // r 0.04, l 0.2, p 0.1, d 0.02, r_c 0.0125
  const Vector7<double> q = Vector7<double>::Zero();
  const Matrix5x7<double> A = constraint_matrix(model, q);
  Matrix5x7<double> expect;
  expect << 0, 1, 0, 0, 0, 0, 0,  //
      1, 0, 0.1, -0.04, 0, 0, 0,  //
      1, 0, -0.1, 0, -0.04, 0, 0, //
      1, 0, 0, 0, 0, 0, -0.0125,  //
      0, 1, 0.1 - 0.02, 0, 0, -0.02, 0;
  CHECK(max_abs(Matrix5x7<double>(A - expect)) < 1e-15);
  // forward motion at sigma = 0: the caster does not swivel and rolls at u / r_c
  const Vector7<double> qd = coordinate_rates(model, q, Vector2<double>(10, 10));
  CHECK(qd[coord::SIGMA] == Approx(0).margin(1e-15));
  CHECK(qd[coord::THETA_C] == Approx(0.4 / 0.0125).epsilon(1e-14));
}

namespace {
// Returns the evaluated matrix (an `auto` Eigen expression would refer to dead temporaries).
template <typename F>
auto central_difference(F f, double h) -> decltype(f(h)) {
  decltype(f(h)) d = (f(h) - f(-h)) / (2 * h);
  return d;
}
} // namespace

TEST_CASE("Adot and Sdot match central finite differences along random motions", "[constraints][fd]") {
  // Central differences with h = 1e-5: truncation h^2/6 |d3A/dt3| ~ 1e-10 * |qdot|^3 and rounding
  // eps / h ~ 2e-11 for entries of size <= 1; |qdot| <= 2, so 1e-8 leaves a margin of 10.
  const double h = 1e-5, tol = 1e-8;
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    INFO(set.name);
    const Model model(set.params);
    RandomStates<double> rs;
    for (int i = 0; i < 50; ++i) {
      const Vector7<double> q = rs.q();
      const Vector7<double> qd = rs.qdot();
      const Matrix5x7<double> fd = central_difference(
          [&](double s) { return Matrix5x7<double>(constraint_matrix(model, Vector7<double>(q + s * qd))); },
          h);
      CHECK(max_abs(Matrix5x7<double>(constraint_matrix_dot(model, q, qd) - fd)) < tol);
      // Adot qdot, the bias term, equals the product
      CHECK(max_abs(Vector5<double>(constraint_bias(model, q, qd) -
                                    constraint_matrix_dot(model, q, qd) * qd)) < 1e-13);
      // Sdot along the admissible motion qdot = S eta
      const Vector2<double> eta = rs.eta(10);
      const Vector7<double> v = coordinate_rates(model, q, eta);
      const Matrix7x2<double> fdS = central_difference(
          [&](double s) { return Matrix7x2<double>(null_space_basis(model, Vector7<double>(q + s * v))); },
          h);
      // |v| reaches ~10 here (caster rates), so the truncation term is ~1e3 larger: tolerance scaled by |v|^3
      const double scale = std::max(1.0, std::pow(max_abs(v), 3));
      CHECK(max_abs(Matrix7x2<double>(null_space_basis_dot(model, q, eta) - fdS)) < tol * scale);
    }
  }
}

TEST_CASE("SinCos::derivative is the n-th derivative of (cos, sin)", "[constraints][fd]") {
  // central differences of derivative(n - 1), h = 1e-5: truncation h^2/6 ~ 2e-11, rounding
  // eps / h ~ 2e-11 (the values are at most 1); order 0 is the value itself
  for (double angle : {-2.0, -0.3, 0.0, 0.4, 1.7, 3.0}) {
    const SinCos<double> sc(angle), sp(angle + 1e-5), sm(angle - 1e-5);
    // (the constructor may use a fused sincos: equal to std::cos, std::sin within an ulp)
    CHECK(std::abs(sc.derivative(0).c - std::cos(angle)) <= 2.3e-16);
    CHECK(std::abs(sc.derivative(0).s - std::sin(angle)) <= 2.3e-16);
    for (int n = 1; n <= 5; ++n) {
      INFO("angle " << angle << ", n = " << n);
      CHECK(std::abs(sc.derivative(n).c - (sp.derivative(n - 1).c - sm.derivative(n - 1).c) / 2e-5) < 1e-9);
      CHECK(std::abs(sc.derivative(n).s - (sp.derivative(n - 1).s - sm.derivative(n - 1).s) / 2e-5) < 1e-9);
    }
  }
}

TEST_CASE("the sigma-derivatives of A_b and S_b match finite differences", "[constraints][fd]") {
  const Model model;
  for (double sigma : {-2.0, -0.3, 0.0, 0.4, 1.7, 3.0}) {
    const double h = 1e-5;
    const Matrix5x7<double> fd1 =
        (body_constraint_matrix(model, sigma + h) - body_constraint_matrix(model, sigma - h)) / (2 * h);
    CHECK(max_abs(Matrix5x7<double>(body_constraint_matrix_dsigma(model, sigma, 1) - fd1)) < 1e-9);
    const Matrix5x7<double> fd2 = (body_constraint_matrix_dsigma(model, sigma + h, 1) -
                                   body_constraint_matrix_dsigma(model, sigma - h, 1)) /
                                  (2 * h);
    CHECK(max_abs(Matrix5x7<double>(body_constraint_matrix_dsigma(model, sigma, 2) - fd2)) < 1e-9);
    const Matrix7x2<double> fdS =
        (body_null_space_basis(model, sigma + h) - body_null_space_basis(model, sigma - h)) / (2 * h);
    CHECK(max_abs(Matrix7x2<double>(body_null_space_basis_dsigma(model, sigma) - fdS)) < 1e-8);
  }
}

TEMPLATE_TEST_CASE("float and double agree", "[constraints][float]", float, double) {
  using S = TestType;
  const Model md;
  const ModelTpl<S> ms(Params{}.template cast<S>());
  RandomStates<double> rs;
  for (int i = 0; i < 50; ++i) {
    const Vector7<double> q = rs.q();
    const Vector2<double> eta = rs.eta();
    const Vector7<double> qd = coordinate_rates(md, q, eta);
    const Vector7<S> qs = coordinate_rates(ms, Vector7<S>(q.cast<S>()), Vector2<S>(eta.cast<S>()));
    // float: inputs rounded to 6e-8 relative, amplified by at most the caster's p/d = 5
    const double tol = 64 * double(std::numeric_limits<S>::epsilon()) * std::max(1.0, max_abs(qd));
    CHECK(max_abs(Vector7<double>(qs.template cast<double>() - qd)) <= tol);
  }
}

namespace {
// sigma(t) under a constant twist, by the core's Dormand-Prince on sigmadot = caster_swivel_rate.
double caster_angle_after(const Model &model, double sigma0, Twist tw, double duration) {
  DormandPrince<double, 1> rk(RkOptionsTpl<double>{1e-10, 1e-12, 0});
  Eigen::Matrix<double, 1, 1> x;
  x[0] = sigma0;
  double t = 0;
  auto f = [&](double, const Eigen::Matrix<double, 1, 1> &s, Eigen::Matrix<double, 1, 1> &ds) {
    ds[0] = caster_swivel_rate(model, s[0], tw);
  };
  REQUIRE(rk.integrate(f, t, x, duration) == RkStatus::Ok);
  return x[0];
}
} // namespace

TEST_CASE("caster: forward motion aligns it, backward motion flips it, spinning settles at cos sigma = d/p",
          "[constraints][caster]") {
  const Model model; // p = 0.1, d = 0.02
  // Forward at 0.4 m/s: sigmadot = -u sin(sigma)/d, sigma = 0 attracts with rate u/d = 20 1/s.
  // From 2.5 rad, 2 s is 40 time constants.
  const double fwd = caster_angle_after(model, 2.5, Twist{0.4, 0.0}, 2.0);
  CHECK(std::abs(fwd) < 1e-8);
  // Backward: sigma = 0 repels (the rate is +|u|/d) and sigma = pi attracts.
  const double back = caster_angle_after(model, 0.01, Twist{-0.4, 0.0}, 3.0);
  CHECK(std::abs(back - M_PI) < 1e-8);
  // Spinning in place (u = 0): sigmadot = omega (p cos(sigma) / d - 1) vanishes where cos sigma = d/p,
  // i.e. where the caster axle n points at O, the centre of rotation, so the caster wheel rolls on
  // a circle about O. For omega > 0, d(sigmadot)/dsigma = -omega p sin(sigma) / d < 0 at
  // sigma = +acos(d/p): that root is stable; for omega < 0 the root at -acos(d/p) is.
  const double eq = std::acos(model.d() / model.p());
  const double spin_pos = caster_angle_after(model, 0.3, Twist{0.0, 2.0}, 10.0);
  CHECK(std::abs(spin_pos - eq) < 1e-8);
  CHECK(std::abs(std::cos(spin_pos) - model.d() / model.p()) < 1e-8);
  const double spin_neg = caster_angle_after(model, 0.3, Twist{0.0, -2.0}, 10.0);
  CHECK(std::abs(spin_neg + eq) < 1e-8);
}

TEST_CASE("admissible_acceleration is S etadot + Sdot eta", "[constraints]") {
  // The body-frame form (constraints.hpp) against the world-frame matrices of docs/model.md section 5
  // (null_space_basis, null_space_basis_dot), which are themselves tested against finite
  // differences above. Entries ~ rates 30 x accelerations 100: agreement to 1e-12 relative.
  RandomStates<double> rs;
  for (const auto &set : ricimaf_test::parameter_sets<double>()) {
    const Model model(set.params);
    for (int k = 0; k < 50; ++k) {
      const Vector7<double> q = rs.q();
      const Vector2<double> eta = rs.eta(), etadot = 100.0 * rs.eta() / 30.0;
      const Vector7<double> expected =
          null_space_basis(model, q) * etadot + null_space_basis_dot(model, q, eta) * eta;
      const Vector7<double> a = admissible_acceleration(model, SinCos<double>(q[coord::SIGMA]),
                                                        SinCos<double>(q[coord::PSI]), eta, etadot);
      INFO(set.name);
      CHECK((a - expected).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + expected.cwiseAbs().maxCoeff()));
    }
  }
}
