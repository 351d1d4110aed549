// The DAE of docs/model.md section 8 (dae.hpp): the analytic iteration matrix dF/dy + cj dF/dydot
// against central differences of dae_residual(), and consistent initial values.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "ricimaf/ricimaf.hpp"

using namespace ricimaf;

namespace {

struct Case {
  std::string name;
  Params params;
  double alpha; ///< Baumgarte damping [1/s]
};

std::vector<Case> cases() {
  std::vector<Case> c;
  c.push_back({"RICIMAF defaults", Params{}, 0.0});
  Params rear;
  rear.geometry.caster_pivot_offset = -0.08; // rear caster, p < 0
  rear.geometry.com_offset = -0.03;          // centre of mass behind the axle
  c.push_back({"rear caster, negative com_offset, alpha 5", rear, 5.0});
  Params odd;
  odd.geometry.caster_trail = 0.09; // large trail
  odd.friction.axle_viscous = 0.01;
  odd.friction.swivel_viscous = 0.002;
  odd.motor.gear_ratio = 19.0;
  c.push_back({"large trail, frictions, geared, alpha 50", odd, 50.0});
  Params massless;
  massless.inertia.fork_mass = massless.inertia.fork_yaw_inertia = 0.0;
  massless.inertia.caster_wheel_mass = massless.inertia.caster_wheel_spin_inertia = 0.0;
  massless.inertia.caster_wheel_yaw_inertia = 0.0;
  massless.friction.swivel_viscous = 0.001;
  c.push_back({"massless caster", massless, 1.0});
  return c;
}

/// A random DAE point: every unknown and rate independent (the Jacobian must hold off the
/// constraint manifold too, since Newton iterates live there). Magnitudes of a fast RICIMAF run:
/// angles to +-10 rad, rates to +-20, accelerations to +-50, floor forces to +-20 N.
void random_point(std::mt19937 &rng, DaeVector<double> &y, DaeVector<double> &yd, Vector2<double> &tau) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < NQ; ++i)
    y[IQ + i] = 10.0 * u(rng);
  for (int i = 0; i < NQ; ++i)
    y[IV + i] = 20.0 * u(rng);
  for (int i = 0; i < NC; ++i)
    y[ILAMBDA + i] = 20.0 * u(rng);
  for (int i = 0; i < NQ; ++i)
    yd[IQ + i] = 20.0 * u(rng);
  for (int i = 0; i < NQ; ++i)
    yd[IV + i] = 50.0 * u(rng);
  for (int i = 0; i < NC; ++i)
    yd[ILAMBDA + i] = u(rng); // does not enter F
  tau << 0.1 * u(rng), 0.1 * u(rng);
}

} // namespace

TEST_CASE("dae_jacobian equals central differences of dae_residual", "[dae]") {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> logcj(0.0, 5.0);
  for (const Case &c : cases()) {
    const Model model(c.params);
    double worst = 0.0;
    for (int trial = 0; trial < 40; ++trial) {
      DaeVector<double> y, yd;
      Vector2<double> tau;
      random_point(rng, y, yd, tau);
      const double cj = std::pow(10.0, logcj(rng)); // IDA's cj = alpha_s / h: 1 .. 1e5 1/s
      const DaeMatrix<double> J = dae_jacobian(model, y, yd, cj, c.alpha);
      const DaeMatrix<double> J0 = dae_jacobian(model, y, yd, 0.0, c.alpha);      // dF/dy
      const DaeMatrix<double> Jd = dae_jacobian(model, y, yd, 1.0, c.alpha) - J0; // dF/dydot
      // Central differences, column by column, of F in y and, separately, in ydot (so that cj
      // does not amplify the differencing error). Step h_j = 3e-5 max(1, |y_j|): F is a
      // trigonometric polynomial in psi, sigma and at most quadratic in the rates, with |F| and
      // its third derivatives up to ~1e3 at these magnitudes, so the truncation error is
      // h^2/6 |F'''| ~ 1e-7 and the rounding error eps |F| / h ~ 1e-8, the sum smallest near this
      // step (with y and ydot differenced together, the worst relative column error was 1.6e-7 at
      // h = 1e-4, 4e-8 at 3e-5, 1.1e-7 at 1e-5; separately, 1.5e-8 at 3e-5). Bound: 5e-7 of (1 + the column's
      // largest entry); a wrong entry (sign, factor, missing term) errs by the size of the entry itself.
      // dF/dydot is linear in ydot, so its differences are exact up to rounding.
      DaeMatrix<double> J0fd, Jdfd;
      for (int j = 0; j < NY; ++j) {
        const double hy = 3e-5 * std::fmax(1.0, std::fabs(y[j]));
        const double hp = 3e-5 * std::fmax(1.0, std::fabs(yd[j]));
        DaeVector<double> yp = y, ym = y, dp = yd, dm = yd;
        yp[j] += hy;
        ym[j] -= hy;
        dp[j] += hp;
        dm[j] -= hp;
        J0fd.col(j) =
            (dae_residual(model, yp, yd, tau, c.alpha) - dae_residual(model, ym, yd, tau, c.alpha)) /
            (2.0 * hy);
        Jdfd.col(j) = (dae_residual(model, y, dp, tau, c.alpha) - dae_residual(model, y, dm, tau, c.alpha)) /
                      (2.0 * hp);
      }
      for (int j = 0; j < NY; ++j) {
        const double e0 =
            (J0.col(j) - J0fd.col(j)).cwiseAbs().maxCoeff() / (1.0 + J0fd.col(j).cwiseAbs().maxCoeff());
        const double ed =
            (Jd.col(j) - Jdfd.col(j)).cwiseAbs().maxCoeff() / (1.0 + Jdfd.col(j).cwiseAbs().maxCoeff());
        worst = std::fmax(worst, std::fmax(e0, ed));
        INFO(c.name << ", trial " << trial << ", column " << j << ": relative errors dF/dy " << e0
                    << ", dF/dydot " << ed);
        REQUIRE(e0 <= 5e-7);
        REQUIRE(ed <= 5e-7);
      }
      // What IDA receives is dF/dy + cj dF/dydot (rounding of entries up to cj |M| ~ 1e5).
      REQUIRE((J - (J0 + cj * Jd)).cwiseAbs().maxCoeff() <= 1e-10 * (1.0 + J.cwiseAbs().maxCoeff()));
    }
    WARN(c.name << ": worst relative column error " << worst);
    CHECK(worst <= 5e-7);
  }
}

TEST_CASE("dae_consistent_initial satisfies F = 0 and A v = 0", "[dae]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const Case &c : cases()) {
    const Model model(c.params);
    for (int trial = 0; trial < 40; ++trial) {
      Vector7<double> q;
      for (int i = 0; i < NQ; ++i)
        q[i] = 10.0 * u(rng);
      const Vector2<double> eta(30.0 * u(rng), 30.0 * u(rng));
      const Vector2<double> tau(0.1 * u(rng), 0.1 * u(rng));
      const DaeInitialTpl<double> init = dae_consistent_initial(model, q, eta, tau);
      const DaeVector<double> F = dae_residual(model, init.y, init.ydot, tau, c.alpha);
      // The KKT solve is exact up to rounding: the largest terms of F are the products of M
      // (entries ~1) with accelerations ~1e3 and c ~ m v^2 / d ~ 1e3 (rates up to 30 rad/s, a trail
      // of 2 cm), so rounding leaves ~1e3 * eps * cond(KKT ~ 1e4) ~ 1e-9: bound 1e-8 (units of
      // each row: m/s, N or N m, m/s^2).
      INFO(c.name << ", trial " << trial << ": |F| = " << F.cwiseAbs().maxCoeff());
      CHECK(F.segment<NQ>(IQ).cwiseAbs().maxCoeff() == 0.0); // qdot = v by construction
      CHECK(F.cwiseAbs().maxCoeff() <= 1e-8);
      const Vector5<double> Av = constraint_matrix(model, q) * init.y.segment<NQ>(IV);
      // v = S(q) eta: A S = 0 up to rounding of entries ~ rates 30 x lengths 1: ~1e-14 m/s.
      CHECK(Av.cwiseAbs().maxCoeff() <= 1e-12);
      CHECK(init.y.segment<NU>(IV + coord::THETA_R).isApprox(eta, 0.0));
    }
  }
}

TEST_CASE("dae_jacobian_to writes every entry of the matrix it is given", "[dae]") {
  // The IDA wrapper skips IDA's zeroing of its matrix before each Jacobian call, so the in-place
  // form must write all 361 entries: a matrix full of NaN before the call must come out equal
  // (exactly: the same arithmetic) to dae_jacobian(), into a plain matrix and into a Map.
  std::mt19937 rng(7);
  for (const Case &c : cases()) {
    const Model model(c.params);
    for (int trial = 0; trial < 5; ++trial) {
      DaeVector<double> y, yd;
      Vector2<double> tau;
      random_point(rng, y, yd, tau);
      const DaeMatrix<double> expected = dae_jacobian(model, y, yd, 250.0, c.alpha);
      DaeMatrix<double> J = DaeMatrix<double>::Constant(std::numeric_limits<double>::quiet_NaN());
      dae_jacobian_to(model, y, yd, 250.0, c.alpha, J);
      CHECK(J.allFinite());
      CHECK(J == expected);
      double storage[NY * NY];
      std::fill(storage, storage + NY * NY, std::numeric_limits<double>::quiet_NaN());
      Eigen::Map<DaeMatrix<double>> M(storage);
      dae_jacobian_to(model, y, yd, 250.0, c.alpha, M);
      CHECK(M.allFinite());
      CHECK(M == expected);
    }
  }
}
