// The core's Dormand-Prince 5(4) integrator (rk.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include <ricimaf/rk.hpp>

using ricimaf::DormandPrince;
using ricimaf::RkOptionsTpl;
using ricimaf::RkStatus;
using V2 = Eigen::Matrix<double, 2, 1>;

namespace {
// The harmonic oscillator x'' = -x: x(t) = (cos t, -sin t) from (1, 0).
void oscillator(double, const V2 &x, V2 &dx) {
  dx[0] = x[1];
  dx[1] = -x[0];
}
double error_at(double rtol) {
  DormandPrince<double, 2> rk(RkOptionsTpl<double>{rtol, rtol * 1e-2, 0});
  V2 x(1, 0);
  double t = 0;
  REQUIRE(rk.integrate(oscillator, t, x, 10.0) == RkStatus::Ok);
  REQUIRE(t == 10.0); // lands exactly on the end time
  return std::hypot(x[0] - std::cos(10.0), x[1] + std::sin(10.0));
}
} // namespace

TEST_CASE("Dormand-Prince: the error follows the tolerance", "[rk]") {
  const double e6 = error_at(1e-6), e9 = error_at(1e-9), e12 = error_at(1e-12);
  // global error ~ C tol over 10 s (1.6 periods): within two decades of the tolerance and falling
  CHECK(e6 < 1e-4);
  CHECK(e9 < 1e-7);
  CHECK(e12 < 1e-10);
  CHECK(e9 < e6 / 100);
  CHECK(e12 < e9 / 100);
}

TEST_CASE("Dormand-Prince: a 5th-order method integrates a quartic in t exactly", "[rk]") {
  using V1 = Eigen::Matrix<double, 1, 1>;
  DormandPrince<double, 1> rk(RkOptionsTpl<double>{1e-3, 1e-3, 0});
  V1 x;
  x[0] = 0;
  double t = 0;
  auto f = [](double tt, const V1 &, V1 &dx) { dx[0] = 5 * tt * tt * tt * tt; };
  REQUIRE(rk.integrate(f, t, x, 2.0) == RkStatus::Ok);
  CHECK(x[0] == Approx(32.0).epsilon(1e-13)); // t^5
}

TEST_CASE("Dormand-Prince: step cap and non-finite right-hand sides are reported", "[rk]") {
  DormandPrince<double, 2> rk(RkOptionsTpl<double>{1e-12, 1e-14, 5});
  V2 x(1, 0);
  double t = 0;
  CHECK(rk.integrate(oscillator, t, x, 100.0) == RkStatus::MaxSteps);
  CHECK(t < 100.0);
  CHECK(t > 0.0); // the steps taken are kept
  DormandPrince<double, 2> bad;
  V2 y(1, 0);
  double t2 = 0;
  auto nan_rhs = [](double, const V2 &, V2 &dx) { dx.setConstant(std::nan("")); };
  CHECK(bad.integrate(nan_rhs, t2, y, 1.0) == RkStatus::NonFinite);
  CHECK(y[0] == 1.0); // nothing invented
}

TEST_CASE("Dormand-Prince: the dense output is 4th-order accurate inside the steps", "[rk]") {
  // Free steps over (0, 10) of the oscillator; the dense output at 997 points in between against
  // the exact solution. A wrong continuous-extension coefficient shows up as an O(h^2)-O(h^3)
  // error, orders of magnitude above the step error.
  for (double tol : {1e-6, 1e-9}) {
    DormandPrince<double, 2> rk(RkOptionsTpl<double>{tol, tol * 1e-2, 0, true});
    V2 x(1, 0);
    double t = 0, worst = 0;
    for (int k = 1; k <= 997; ++k) {
      const double tk = 10.0 * k / 997;
      if (t < tk) REQUIRE(rk.integrate(oscillator, t, x, tk, 1e9) == RkStatus::Ok);
      REQUIRE(rk.last_step_start() <= tk);
      const V2 d = rk.dense_output(tk);
      worst = std::max(worst, std::hypot(d[0] - std::cos(tk), d[1] + std::sin(tk)));
    }
    // the step error at the end of the run (error_at) is ~10-100 tol; the interpolant adds ~ the same
    CHECK(worst < 100 * tol);
    // dense output reproduces the step ends exactly
    CHECK((rk.dense_output(t) - x).cwiseAbs().maxCoeff() < 1e-15);
  }
}
