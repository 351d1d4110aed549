// The firmware controller (examples/firmware/motor_controller.hpp) in float against the double
// core: wheel rates, odometry, caster tracking and feed-forward torques, each within a tolerance
// derived from the float unit roundoff u = 2^-24 and the operation count of the computation; and
// the odometry drift over 10^6 encoder periods along a circle against the exact double arc; and the
// firmware example's tracking code (main.cpp's settings, float) in the loop of the simulated robot.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "motor_controller.hpp"
#include <ricimaf/ricimaf.hpp>

namespace {

using ricimaf::firmware::ControllerConfigTpl;
using ricimaf::firmware::MotorControllerTpl;

/// Unit roundoff of float: every correctly rounded float operation has relative error <= u.
const double u = std::numeric_limits<float>::epsilon() / 2; // 2^-24 = 6.0e-8
const double pi = 3.14159265358979323846;

/// The difference of two angles, in [-pi, pi].
double angle_diff(double a, double b) {
  return std::remainder(a - b, 2 * pi);
}

ControllerConfigTpl<float> config_f(std::int32_t cpr = 4096, float period = 1e-3f) {
  ControllerConfigTpl<float> c;
  c.counts_per_rev = cpr;
  c.period = period;
  return c;
}
ControllerConfigTpl<double> config_d(std::int32_t cpr = 4096, double period = 1e-3) {
  ControllerConfigTpl<double> c;
  c.counts_per_rev = cpr;
  c.period = period;
  return c;
}

/// Wheel turn per count in double, from the double parameters (the reference).
double rad_per_count_d(std::int32_t cpr, double gear) {
  return 2 * pi / (double(cpr) * gear);
}

} // namespace

TEST_CASE("firmware: wheel rates of a commanded twist match the double core", "[firmware]") {
  const MotorControllerTpl<float> ctl(config_f());
  const ricimaf::Model md;
  const double r = md.r(), l = md.l();
  for (float v : {-0.8f, -0.1f, 0.0f, 0.05f, 0.37f, 1.2f}) {
    for (float w : {-6.0f, -0.7f, 0.0f, 1e-4f, 0.9f, 4.5f}) {
      const ricimaf::Twistf tf{v, w};
      const ricimaf::Twist td{double(v), double(w)}; // the same numbers, exactly
      const ricimaf::Vector2<float> ef = ctl.wheel_rates(tf);
      const ricimaf::Vector2<double> ed = ricimaf::wheel_rates_from_twist(md, td);
      // (u +- omega l/2) / r: l and r carry one rounding each as float parameters, then omega l,
      // /2 (exact), the sum and the division: at most 5 roundings of magnitude
      // (|u| + |omega| l/2) / r; 8u leaves a margin.
      const double tol = 8 * u * (std::abs(double(v)) + std::abs(double(w)) * l / 2) / r;
      INFO("u = " << v << ", omega = " << w);
      CHECK(std::abs(double(ef[0]) - ed[0]) <= tol);
      CHECK(std::abs(double(ef[1]) - ed[1]) <= tol);
    }
  }
}

TEST_CASE("firmware: one odometry period is the double exact arc", "[firmware]") {
  const std::int32_t cpr = 4096;
  const ricimaf::Model md;
  const double k = rad_per_count_d(cpr, md.params().motor.gear_ratio);
  const std::int32_t cases[][2] = {{5, 3}, {3, 5}, {40, 40}, {-7, -7}, {12, -12}, {0, 1}, {-250, 90}, {0, 0}};
  for (const auto &c : cases) {
    MotorControllerTpl<float> ctl(config_f(cpr));
    ricimaf::Posef start;
    start.x = 0.25f;
    start.y = -1.5f;
    start.psi = 2.0f;
    ctl.reset(start, 0.0f);
    // reset() rounds the heading to whole counts: start the reference where the controller starts.
    const double psi0 = double(ctl.heading());
    ctl.update(c[0], c[1]);
    const ricimaf::Pose pd =
        ricimaf::odometry_step(md, ricimaf::Pose{double(start.x), double(start.y), psi0}, c[0] * k, c[1] * k);
    const ricimaf::Posef pf = ctl.pose();
    // Displacement ds = r (n_r + n_l) k / 2: the float chain (k = 2 pi / (cpr N), n k, the twist,
    // sinc, sin/cos of the mid heading, the product) has about 10 roundings of relative size u and
    // two libm calls of 1-2 ulp; the heading psi0 + dpsi sits at |psi| <= pi, so its rounding is
    // u pi. The position also carries one rounding of |x|, |y| in the sum.
    const double ds = std::abs(md.half_r() * (c[0] + c[1]) * k);
    const double dpsi = std::abs(md.r_over_l() * (c[0] - c[1]) * k);
    const double tol_xy = 16 * u * ds + ds * 4 * u * pi + 2 * u * 1.5;
    const double tol_psi = 8 * u * (dpsi + pi);
    INFO("counts " << c[0] << ", " << c[1]);
    CHECK(std::abs(double(pf.x) - pd.x) <= tol_xy);
    CHECK(std::abs(double(pf.y) - pd.y) <= tol_xy);
    CHECK(std::abs(angle_diff(double(pf.psi), pd.psi)) <= tol_psi);
    CHECK(ctl.counts_right() == c[0]);
    CHECK(ctl.counts_left() == c[1]);
  }
}

TEST_CASE("firmware: odometry drift over 10^6 periods along a circle", "[firmware]") {
  // 5 and 3 counts per period on a 4096-count encoder: a circle of radius
  // R = (l/2) (5 + 3) / (5 - 3) = 0.4 m, 2 heading counts per period. Constant increments compose
  // exactly into one arc, so after n periods the exact pose is (R sin psi, R (1 - cos psi), psi)
  // with psi = 2 n (r/l) k, in double from the double parameters.
  const std::int32_t cpr = 4096, nr = 5, nl = 3;
  const long periods = 1000000;
  const ricimaf::Model md;
  const double k = rad_per_count_d(cpr, md.params().motor.gear_ratio);
  const double R = md.l() / 2 * (nr + nl) / (nr - nl);

  MotorControllerTpl<float> ctl(config_f(cpr));
  // The naive float odometry for comparison: the core's odometry_step() with psi summed in float.
  const ricimaf::Modelf mf;
  const float kf = ctl.rad_per_count();
  ricimaf::Posef naive;
  for (long n = 0; n < periods; ++n) {
    ctl.update(nr, nl);
    naive = ricimaf::odometry_step(mf, naive, float(nr) * kf, float(nl) * kf);
  }
  const double psi = 2.0 * double(periods) * md.r_over_l() * k; // 614 rad, 98 turns
  const double x = R * std::sin(psi), y = R * (1 - std::cos(psi));
  const ricimaf::Posef pf = ctl.pose();
  const double err_psi = std::abs(angle_diff(double(pf.psi), psi));
  const double err_pos = std::hypot(double(pf.x) - x, double(pf.y) - y);
  const double naive_psi = std::abs(angle_diff(double(naive.psi), psi));
  const double naive_pos = std::hypot(double(naive.x) - x, double(naive.y) - y);
  std::printf(
      "[firmware] drift after %ld periods (psi = %.1f rad, path %.1f m): controller |dpsi| = %.3g rad, "
      "|dpos| = %.3g m; naive float |dpsi| = %.3g rad, |dpos| = %.3g m\n",
      periods, psi, R * psi, err_psi, err_pos, naive_psi, naive_pos);

  // The heading is one product D (r/l) k of the exact integer D: its error is the float
  // representation of the constant, (r, l, 2 pi, cpr N, the division and the product: <= 6
  // roundings, 6u relative), times |psi|, plus the wrap into [-pi, pi] (2u pi). Position: the
  // circle is the heading error swung at radius R, plus a per-period chord error of O(u) of each
  // 0.1 mm chord, which adds up to at most 16u per unit of path if every period erred the same
  // way, plus the Kahan sum's O(u |x|).
  const double tol_psi = 6 * u * psi + 2 * u * pi;
  const double tol_pos = R * tol_psi + 16 * u * R * psi + 4 * u * R;
  CHECK(err_psi <= tol_psi);
  CHECK(err_pos <= tol_pos);
  // The integer heading and the compensated sum are what keep the drift bounded: the naive float
  // accumulation, with the same core arc formula, is far worse.
  CHECK(err_pos < naive_pos / 10);
}

namespace {

/// The first-order error bounds of the caster tracking (both tests below). Over one period with
/// the twist `tw`, L = (|u| + |p omega|) / d bounds |f'| of the swivel equation sigmadot =
/// f(sigma), and |f| <= L + |omega|.
struct CasterBounds {
  double L, rate;
  CasterBounds(const ricimaf::Model &md, const ricimaf::Twist &tw)
      : L((std::abs(tw.u) + std::abs(md.p() * tw.omega)) / md.d()), rate(L + std::abs(tw.omega)) {}
  /// Float rounding added in one period of T [s]: the 4 evaluations of caster_swivel_rate (about
  /// 8 operations and a sin/cos each) and the RK4 combination (6) make the increment's relative
  /// error <= 45 u; the float parameters (p, d, r, l, 2 pi / counts) perturb f by <= 8 u
  /// relative; the Kahan sum adds O(u^2) of sigma plus the evaluation at the rounded sigma, <=
  /// u pi T L. 64 u on the increment T |f| covers the first three.
  double rounding(double T) const { return 64 * u * T * rate + u * pi * T * L; }
  /// RK4 truncation in one period split into n substeps h = T/n: the local error of RK4 is
  /// <= h^5 max|sigma^(5)| / 20 with |sigma^(k)| <= L^(k-1) (L + |omega|) for this f (every
  /// derivative of f in sigma is bounded by L).
  double truncation(double T, int n) const {
    const double h = T / n;
    return n * std::pow(h, 5) * std::pow(L, 4) * rate / 20;
  }
  /// Growth of an error e over the period (linearised, from the reference sigma): f' at sigma,
  /// plus what f' can change by within the period (|f''| <= L, |dsigma| <= T rate) and from the
  /// error itself (L e).
  double growth(const ricimaf::Model &md, const ricimaf::Twist &tw, double sigma, double T, double e) const {
    const double fp = (-tw.u * std::cos(sigma) - md.p() * tw.omega * std::sin(sigma)) / md.d();
    return std::exp(T * (fp + L * T * rate + L * e));
  }
};

} // namespace

TEST_CASE("firmware: one caster period, float against double", "[firmware]") {
  // From the same (float) sigma, one period of the float controller against the double one: the
  // rounding of a single period, without propagation.
  const ricimaf::Model md;
  const std::int32_t cpr = 4096;
  const double T = 1e-3, k = rad_per_count_d(cpr, md.params().motor.gear_ratio);
  const std::int32_t counts[][2] = {{6, 6}, {9, 4}, {5, -5}, {-6, -4}, {-10, -10}, {20, 2}, {0, 0}, {1, 0}};
  for (const auto &c : counts) {
    const ricimaf::Twist tw = ricimaf::twist_from_wheel_rates(md, c[0] * k / T, c[1] * k / T);
    const CasterBounds bound(md, tw);
    for (float sigma : {0.0f, 1e-3f, 0.7f, -1.9f, 3.1f, -3.14159f, 3.14159f}) {
      MotorControllerTpl<float> cf(config_f(cpr, float(T)));
      MotorControllerTpl<double> cd(config_d(cpr, T));
      cf.reset(ricimaf::Posef{}, sigma);
      cd.reset(ricimaf::Pose{}, double(sigma));
      cf.update(c[0], c[1]);
      cd.update(c[0], c[1]);
      // plus the rounding of the result to float, u |sigma| <= u pi
      const double tol = bound.rounding(T) + u * pi;
      INFO("counts " << c[0] << ", " << c[1] << ", sigma " << sigma);
      CHECK(std::abs(angle_diff(double(cf.caster_angle()), cd.caster_angle())) <= tol);
    }
  }
}

TEST_CASE("firmware: caster tracking along a drive", "[firmware]") {
  // A drive that makes the caster swing: forward, a left turn, a spin on the spot, reverse in a
  // turn (the caster swings round to near pi), forward again (it swings back), a right turn.
  // Counts per 1 ms period on a 4096-count encoder; at r = 4 cm, 10 counts/period is 0.61 m/s.
  struct Leg {
    int periods;
    std::int32_t nr, nl;
  };
  const Leg legs[] = {{500, 6, 6}, {800, 9, 4}, {600, 5, -5}, {1500, -6, -4}, {1000, 8, 8}, {400, 2, 10}};
  const std::int32_t cpr = 4096;
  const double T = 1e-3;
  const ricimaf::Model md;
  const double k = rad_per_count_d(cpr, md.params().motor.gear_ratio);

  MotorControllerTpl<float> cf(config_f(cpr, float(T)));
  MotorControllerTpl<double> cd(config_d(cpr, T));
  const double sigma0 = 1.0; // an arbitrary start: the caster is not aligned at power-up
  cf.reset(ricimaf::Posef{}, float(sigma0));
  cd.reset(ricimaf::Pose{}, sigma0);
  double sigma_ref = sigma0; // converged reference: RK4 with 256 substeps per period, double
  // Running bounds: e_{n+1} <= growth_n e_n + local_n, for the truncation of the controller's
  // scheme (double controller against the reference) and for float rounding (float controller
  // against the double controller).
  double bound_trunc = 0, bound_round = 0;
  double max_trunc = 0, max_round = 0, max_ratio_trunc = 0, max_ratio_round = 0, sigma_range = 0;
  int max_substeps = 0, periods = 0;
  for (const Leg &leg : legs) {
    const ricimaf::Twist tw = ricimaf::twist_from_wheel_rates(md, leg.nr * k / T, leg.nl * k / T);
    const CasterBounds bound(md, tw);
    for (int n = 0; n < leg.periods; ++n, ++periods) {
      const double sigma_start = cd.caster_angle();
      cf.update(leg.nr, leg.nl);
      cd.update(leg.nr, leg.nl);
      bound_trunc = bound.growth(md, tw, sigma_ref, T, bound_trunc) * bound_trunc +
                    bound.truncation(T, cd.last_caster_substeps()) + 1e-15;
      bound_round = bound.growth(md, tw, sigma_start, T, bound_round) * bound_round + bound.rounding(T);
      const int m = 256;
      const double h = T / m;
      for (int i = 0; i < m; ++i) {
        const double k1 = ricimaf::caster_swivel_rate(md, sigma_ref, tw);
        const double k2 = ricimaf::caster_swivel_rate(md, sigma_ref + h / 2 * k1, tw);
        const double k3 = ricimaf::caster_swivel_rate(md, sigma_ref + h / 2 * k2, tw);
        const double k4 = ricimaf::caster_swivel_rate(md, sigma_ref + h * k3, tw);
        sigma_ref += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      const double trunc = std::abs(angle_diff(cd.caster_angle(), sigma_ref));
      const double round = std::abs(angle_diff(double(cf.caster_angle()), cd.caster_angle()));
      INFO("period " << periods << ", sigma " << cd.caster_angle());
      REQUIRE(trunc <= bound_trunc);
      REQUIRE(round <= bound_round + u * pi); // plus the float output's rounding
      max_trunc = std::max(max_trunc, trunc);
      max_round = std::max(max_round, round);
      max_ratio_trunc = std::max(max_ratio_trunc, trunc / bound_trunc);
      max_ratio_round = std::max(max_ratio_round, round / (bound_round + u * pi));
      sigma_range = std::max(sigma_range, std::abs(cd.caster_angle()));
      max_substeps = std::max(max_substeps, cf.last_caster_substeps());
    }
  }
  std::printf("[firmware] caster tracking over %d ms: RK4 truncation <= %.3g rad (<= %.2g of its bound), "
              "float vs double <= %.3g rad (<= %.2g of its bound), |sigma| up to %.3f, substeps <= %d\n",
              periods, max_trunc, max_ratio_trunc, max_round, max_ratio_round, sigma_range, max_substeps);
  // The comparison covered the swing to the rear, not just a settled caster.
  CHECK(sigma_range > 2.8);
}

TEST_CASE("firmware: caster substeps grow with the stiffness of the swivel equation", "[firmware]") {
  // A long period (10 ms) and a fast drive: T L = 10 ms * 1.5 m/s / 2 cm = 0.75 needs 8 substeps.
  MotorControllerTpl<float> ctl(config_f(4096, 1e-2f));
  ctl.update(0, 0);
  CHECK(ctl.last_caster_substeps() == 1);
  ctl.update(245, 245); // 245 counts of 1.53 mrad in 10 ms at r = 4 cm: u = 1.50 m/s
  CHECK(ctl.last_caster_substeps() == 8);
  ctl.update(20, 20); // u = 0.123 m/s: T L = 0.061
  CHECK(ctl.last_caster_substeps() == 1);
}

TEST_CASE("firmware: feed-forward torques match the double inverse dynamics", "[firmware]") {
  MotorControllerTpl<float> ctl(config_f());
  const ricimaf::Model md;
  const float sigmas[] = {0.0f, 0.4f, -1.3f, 2.9f, 3.14159f};
  const float rates[][2] = {{10.0f, 10.0f}, {15.0f, -3.0f}, {-8.0f, -12.5f}, {0.0f, 0.0f}, {2.0f, 25.0f}};
  const float accels[][2] = {{0.0f, 0.0f}, {30.0f, 30.0f}, {-50.0f, 20.0f}};
  double worst_ratio = 0;
  for (float sigma : sigmas) {
    ctl.reset(ricimaf::Posef{}, sigma);
    for (const auto &e : rates) {
      for (const auto &a : accels) {
        const ricimaf::Vector2<float> ef(e[0], e[1]), af(a[0], a[1]);
        const ricimaf::Vector2<double> ed = ef.cast<double>(), ad = af.cast<double>();
        const ricimaf::firmware::FeedForwardTpl<float> ff = ctl.feed_forward(ef, af);
        const double s = double(ctl.caster_angle());
        const ricimaf::InverseResultTpl<double> inv = ricimaf::inverse_dynamics(md, s, ed, ad);

        // A running-error bound (Higham): tau = S_b^T (M_b nudot + g + D nu). Each term of the
        // sums is a product of at most one entry of S_b (or dS_b), one of M_b (or dM_b/dsigma)
        // and at most two velocity components or one acceleration, so the magnitude to weigh
        // the roundings with is |S_b|^T (|M_b| |nudot| + 4 (|M_b| + |dM_b|) |nu| max|nu|); the
        // longest chain of operations (S_b eta, dS_b eta, M_b nudot, the bias, S_b^T f, with the
        // float parameters and sin/cos) is below 64.
        const ricimaf::Matrix7x2<double> Sb = ricimaf::body_null_space_basis(md, s);
        const ricimaf::Matrix7<double> Mb = ricimaf::body_mass_matrix(md, s);
        const ricimaf::Matrix7<double> Mb1 = ricimaf::body_mass_matrix(md, s, 1);
        const ricimaf::Vector7<double> nu = Sb * ed;
        const ricimaf::Vector7<double> nudot =
            Sb.cwiseAbs() * ad.cwiseAbs() +
            std::abs(nu[ricimaf::coord::SIGMA]) *
                (ricimaf::body_null_space_basis_dsigma(md, s).cwiseAbs() * ed.cwiseAbs());
        const ricimaf::Vector7<double> mag = Mb.cwiseAbs() * nudot + 4 * (Mb.cwiseAbs() + Mb1.cwiseAbs()) *
                                                                         nu.cwiseAbs() *
                                                                         nu.cwiseAbs().maxCoeff();
        const ricimaf::Vector2<double> scale = Sb.cwiseAbs().transpose() * mag;
        INFO("sigma " << sigma << ", eta (" << e[0] << ", " << e[1] << "), etadot (" << a[0] << ", " << a[1]
                      << ")");
        for (int j = 0; j < 2; ++j) {
          const double tol = 64 * u * scale[j] + std::numeric_limits<float>::min();
          const double err = std::abs(double(ff.wheel_torque[j]) - inv.tau[j]);
          CHECK(err <= tol);
          worst_ratio = std::max(worst_ratio, err / tol);
          // tau / N: one more rounding (N = 1 by default, so also try the definition directly).
          CHECK(std::abs(double(ff.motor_torque[j]) - inv.tau[j] / md.params().motor.gear_ratio) <=
                tol + u * std::abs(inv.tau[j]));
        }
      }
    }
  }
  std::printf("[firmware] feed-forward: largest error / tolerance %.3g\n", worst_ratio);
}

TEST_CASE("firmware: motor torque is the wheel torque over the gear ratio", "[firmware]") {
  ControllerConfigTpl<float> c = config_f();
  c.params.robot.motor.gear_ratio = 19.2f; // a geared motor; J_m N^2 enters the wheel inertia
  MotorControllerTpl<float> ctl(c);
  ricimaf::Params pd;
  pd.motor.gear_ratio = double(19.2f);
  const ricimaf::Model md(pd);
  // wheel turn per count shrinks by N: 2 pi / (4096 * 19.2)
  CHECK(std::abs(double(ctl.rad_per_count()) - 2 * pi / (4096 * double(19.2f))) <=
        4 * u * double(ctl.rad_per_count()));
  const ricimaf::Vector2<float> e(12.0f, 9.0f), a(40.0f, -10.0f);
  const ricimaf::firmware::FeedForwardTpl<float> ff = ctl.feed_forward(e, a);
  const ricimaf::InverseResultTpl<double> inv =
      ricimaf::inverse_dynamics(md, 0.0, e.cast<double>(), a.cast<double>());
  for (int j = 0; j < 2; ++j) {
    // The wheel torques here are dominated by the rotor, (J_w + N^2 J_m) etadot (+ the chassis):
    // a few dozen roundings of relative u on a sum without cancellation.
    CHECK(std::abs(double(ff.wheel_torque[j]) - inv.tau[j]) <= 64 * u * std::abs(inv.tau[j]));
    CHECK(std::abs(double(ff.motor_torque[j]) - inv.tau[j] / pd.motor.gear_ratio) <=
          66 * u * std::abs(inv.tau[j] / pd.motor.gear_ratio));
  }
}

TEST_CASE("firmware: heading wrap keeps large angles accurate", "[firmware]") {
  // wrap_angle at 1000 turns: the split 2 pi keeps the error at the rounding of the input.
  for (double turns : {0.0, 1.0, -3.0, 17.0, 1000.0, -1000.0}) {
    for (double frac : {0.0, 0.5, -2.5, 3.1}) {
      const float a = float(turns * 2 * pi + frac);
      const double want = std::remainder(double(a), 2 * pi);
      const double got = double(ricimaf::firmware::wrap_angle(a));
      INFO("angle " << a);
      // one rounding of |a| * u in n * 2pi_lo and two of pi in the subtraction
      CHECK(std::abs(got - want) <= 2 * u * std::abs(double(a)) * 0.01 + 4 * u * pi);
      CHECK(std::abs(got) <= pi + 1e-6);
    }
  }
}

namespace {

/// Twist and twist rate of the wheel rates `rate` and accelerations `accel` (the map is linear),
/// in float from the float model, as the controller's caller would form them.
ricimaf::Twistf twist_of(const ricimaf::Modelf &mf, float a, float b) {
  return ricimaf::twist_from_wheel_rates(mf, a, b);
}

} // namespace

TEST_CASE("firmware: the stepper torque check passes a gentle ramp and scales one the motors cannot give",
          "[firmware][stepper]") {
  // The two reference drive ramps from rest (tests/reference/README.md): stepper_gentle, 12.5
  // rad/s^2 on both wheels at sigma 0.3 (no step lost), and stepper_stall, 160 / 100 rad/s^2 at
  // sigma 0.1 (the right motor slips at 0.047 s). At rest the inverse dynamics has no velocity
  // terms, tau = H(sigma) etadot, so the scale the right motor allows is, by hand,
  // k = (1 - m) T_0 N / |tau_j(1)|, the smallest over the wheels.
  const ricimaf::DriveModel md;
  const ricimaf::Modelf mf;
  const ricimaf::StepperMotor motor_d(*md.stepper(), md.params().motor.gear_ratio);
  const double m_min = double(ricimaf::firmware::ControllerConfigf{}.min_torque_margin);
  CHECK(m_min == Approx(0.3));
  const double t0 = motor_d.amplitude(0.0), N = md.params().motor.gear_ratio;
  struct Ramp {
    const char *name;
    float sigma, ar, al;
    bool limited;
  };
  for (const Ramp &c : {Ramp{"stepper_gentle", 0.3f, 12.5f, 12.5f, false},
                        Ramp{"stepper_stall", 0.1f, 160.0f, 100.0f, true}}) {
    MotorControllerTpl<float> ctl(config_f());
    ctl.reset(ricimaf::Posef{}, c.sigma);
    const ricimaf::firmware::SetpointTpl<float> sp =
        ctl.setpoint(twist_of(mf, 0, 0), twist_of(mf, c.ar, c.al));
    const ricimaf::InverseResultTpl<double> full =
        ricimaf::inverse_dynamics(md, double(c.sigma), ricimaf::Vector2<double>::Zero(),
                                  ricimaf::Vector2<double>(double(c.ar), double(c.al)));
    const double k_hand =
        std::min(1.0, (1 - m_min) * t0 * N / std::max(std::abs(full.tau[0]), std::abs(full.tau[1])));
    INFO(c.name << ": scale " << sp.accel_scale << " (by hand " << k_hand << "), margins "
                << sp.torque_margin[0] << ", " << sp.torque_margin[1]);
    CHECK(sp.torque_ok);
    // The float torques carry the feed-forward's rounding (64u of |tau|, the test above) and T_0
    // its 32u: the scale and the margins a few dozen u of their size.
    CHECK(std::abs(double(sp.accel_scale) - k_hand) <= 128 * u * k_hand);
    CHECK((sp.accel_scale < 1.0f) == c.limited);
    for (int j = 0; j < 2; ++j) {
      const double requested = j == 0 ? c.ar : c.al;
      const double tau = k_hand * full.tau[j]; // the torque of the scaled ramp
      CHECK(std::abs(double(sp.wheel_accel[j]) - double(sp.accel_scale) * requested) <= 4 * u * requested);
      CHECK(std::abs(double(sp.torque.wheel_torque[j]) - tau) <= 160 * u * std::abs(full.tau[j]));
      // the margin of that torque at rest: 1 - |tau| / (N T_0)
      CHECK(std::abs(double(sp.torque_margin[j]) - (1 - std::abs(tau) / (N * t0))) <= 160 * u);
      CHECK(double(sp.torque_margin[j]) >= m_min - 160 * u);
    }
    if (c.limited) { // the binding motor is the right one, at the margin asked for
      CHECK(std::abs(double(sp.torque_margin[0]) - m_min) <= 160 * u);
      CHECK(sp.torque_margin[1] > sp.torque_margin[0]);
    }
  }
  // With the threshold at 0 the check lets through what the motor can give at all: the stall ramp
  // (margins 0.24 and 0.49 at rest) is then not limited.
  ControllerConfigTpl<float> lenient = config_f();
  lenient.min_torque_margin = 0.0f;
  MotorControllerTpl<float> ctl(lenient);
  ctl.reset(ricimaf::Posef{}, 0.1f);
  const ricimaf::firmware::SetpointTpl<float> sp = ctl.setpoint(twist_of(mf, 0, 0), twist_of(mf, 160, 100));
  CHECK(sp.accel_scale == 1.0f);
  CHECK(std::abs(double(sp.torque_margin[0]) - 0.241) < 1e-3); // the figure of the reference's right motor
}

TEST_CASE("firmware: a wheel rate the motors cannot hold is flagged; braking is allowed",
          "[firmware][stepper]") {
  // At 40 rad/s (past the onset, 35.7) the motor's own damping takes b_m 40 = 0.2 N m of
  // T_0(40) = 0.241: a margin of 0.17, below 0.3, whatever the acceleration (unless it brakes).
  // At 45 rad/s it is past the pull-out speed (43.1 rad/s): no margin at all.
  const ricimaf::Modelf mf;
  MotorControllerTpl<float> ctl(config_f());
  const ricimaf::StepperMotor motor_d;
  for (float rate : {40.0f, 45.0f}) {
    for (float accel : {0.0f, 10.0f}) {
      const ricimaf::firmware::SetpointTpl<float> sp =
          ctl.setpoint(twist_of(mf, rate, rate), twist_of(mf, accel, accel));
      INFO("rate " << rate << ", accel " << accel);
      CHECK_FALSE(sp.torque_ok);
      CHECK(sp.accel_scale == 0.0f);
      CHECK(sp.wheel_accel.isZero());
      // the margin of holding the rate: 1 - b_m omega / T_0 (at rest on the caster's axis the bias
      // torque of a straight run is 0, as c_w = 0)
      const double want = 1 - 5e-3 * rate / motor_d.amplitude(double(rate));
      CHECK(std::abs(double(sp.torque_margin[0]) - want) <= 64 * u);
      CHECK(sp.torque_margin[0] < 0.3f);
    }
  }
  // Braking at 40 rad/s: the deceleration's torque opposes the damping's, so the motor needs less.
  // The limit (1 - 0.3) T_0 = 0.169 N m against b_m 40 = 0.2 needs a braking torque of at least
  // 0.031 N m: J_eff = 1.375e-3 kg m^2 per wheel (the reference README) makes that 23 rad/s^2.
  // 20 rad/s^2 is not enough (flagged), 60 is (passed as requested).
  CHECK_FALSE(ctl.setpoint(twist_of(mf, 40, 40), twist_of(mf, -20, -20)).torque_ok);
  const ricimaf::firmware::SetpointTpl<float> brake =
      ctl.setpoint(twist_of(mf, 40, 40), twist_of(mf, -60, -60));
  CHECK(brake.torque_ok);
  CHECK(brake.accel_scale == 1.0f);
  CHECK(brake.torque_margin.minCoeff() >= 0.3f);
}

TEST_CASE("firmware: without stepper parameters the set-point is not limited", "[firmware][stepper]") {
  ControllerConfigTpl<float> c = config_f();
  c.params.stepper.reset();
  const MotorControllerTpl<float> ctl(c);
  const ricimaf::Modelf mf;
  const ricimaf::firmware::SetpointTpl<float> sp = ctl.setpoint(twist_of(mf, 0, 0), twist_of(mf, 500, 400));
  CHECK(sp.accel_scale == 1.0f);
  CHECK(sp.torque_ok);
  CHECK(sp.torque_margin[0] == std::numeric_limits<float>::infinity());
  const ricimaf::firmware::FeedForwardTpl<float> ff = ctl.feed_forward(sp.wheel_rate, sp.wheel_accel);
  CHECK(sp.torque.wheel_torque == ff.wheel_torque);
}

TEST_CASE("firmware: the acceleration scale at speed leaves room for the motors' damping",
          "[firmware][stepper]") {
  // At 30 rad/s straight (below the onset: T_0 = 0.2824 N m) the damping takes b_m 30 = 0.15 N m
  // of it; a 100 rad/s^2 ramp needs about J_eff 100 = 0.14 N m more, past (1 - 0.3) T_0 = 0.198.
  // By hand, with tau(k) = tau_hold + k (tau_full - tau_hold) from the double inverse dynamics,
  // the largest k has tau(k) / N + b_m omega_m = (1 - m) T_0 on the binding wheel.
  const ricimaf::Model md;
  const ricimaf::Modelf mf;
  const ricimaf::StepperMotor motor_d;
  const double rate = 30, accel = 100, b = 5e-3, m_min = 0.3;
  const ricimaf::Vector2<double> eta(rate, rate);
  const ricimaf::InverseResultTpl<double> hold =
      ricimaf::inverse_dynamics(md, 0.0, eta, ricimaf::Vector2<double>::Zero());
  const ricimaf::InverseResultTpl<double> full =
      ricimaf::inverse_dynamics(md, 0.0, eta, ricimaf::Vector2<double>(accel, accel));
  double k_hand = 1;
  for (int j = 0; j < 2; ++j)
    k_hand = std::min(k_hand, ((1 - m_min) * motor_d.amplitude(rate) - hold.tau[j] - b * rate) /
                                  (full.tau[j] - hold.tau[j]));
  MotorControllerTpl<float> ctl(config_f());
  const ricimaf::firmware::SetpointTpl<float> sp = ctl.setpoint(twist_of(mf, 30, 30), twist_of(mf, 100, 100));
  INFO("scale " << sp.accel_scale << ", by hand " << k_hand);
  CHECK(k_hand > 0.2);
  CHECK(k_hand < 0.5);
  CHECK(sp.torque_ok);
  // k = (limit - c) / d with c = b_m omega + hold ~ 0.15, d ~ 0.14: the float rounding of c and
  // the limit (~32u of 0.2 each) over d, and of d itself (64u): ~128u relative to k.
  CHECK(std::abs(double(sp.accel_scale) - k_hand) <= 128 * u * (1 + 0.4 / (k_hand * 0.14)) * k_hand);
  CHECK(std::abs(double(sp.torque_margin.minCoeff()) - m_min) <= 160 * u);
}

namespace {

/// The firmware example's per-period code in the loop of a simulated robot: at every 1 ms sample
/// the double plant's wheel angles are read as 4096-count encoder totals, the increments go into
/// the float MotorControllerTpl (the core's odometry and caster tracking), the float tracking
/// controller (the core's Kanayama loop and limits) turns a float lemniscate and that pose into a
/// wheel-rate command, and the double stepper drive runs it as the coming period's step rate
/// (ramping, as the acceleration is limited). An input of ricimaf/input.hpp, as closed_loop.hpp's.
class FirmwareInTheLoop {
public:
  static constexpr bool kStateDependent = true;
  static constexpr int kSwitches = ricimaf::StepperPair::kSwitches;
  static constexpr bool kContinuousAtEvents = true;

  FirmwareInTheLoop(const ricimaf::DriveModel &robot,
                    const ricimaf::tracking::ControllerSettingsTpl<float> &s)
      : controller_(config_f()), tracker_(controller_.model(), s),
        reference_(ricimaf::tracking::Referencef::lemniscate({0.0f, 0.0f, 1.0f, 0.3f})),
        drive_(ricimaf::StepperPair(robot), true) {}

  ricimaf::Vector2<double> torque(double t, const ricimaf::Vector7<double> &q,
                                  const ricimaf::Vector7<double> &v,
                                  ricimaf::InputJacobian *J = nullptr) const {
    return drive_.torque(t, q, v, J);
  }
  double next_event(double t) const { return (std::floor(t / 1e-3 + 1e-9) + 1) * 1e-3; }
  void switching(double, const ricimaf::Vector7<double> &, const ricimaf::Vector7<double> &v,
                 double *g) const {
    drive_.switching(v, g);
  }
  void sample(double t, const ricimaf::Vector7<double> &q, const ricimaf::Vector7<double> &v) {
    const double k = 2 * pi / 4096; // wheel turn per count (N = 1)
    const std::int32_t nr = std::int32_t(std::floor(q[ricimaf::coord::THETA_R] / k));
    const std::int32_t nl = std::int32_t(std::floor(q[ricimaf::coord::THETA_L] / k));
    if (!started_) {
      started_ = true;
      controller_.reset(ricimaf::Posef{float(q[0]), float(q[1]), float(q[2])},
                        float(q[ricimaf::coord::SIGMA]));
      drive_.start(t, ricimaf::Vector2<double>(q[3], q[4]), ricimaf::Vector2<double>(v[3], v[4]));
    } else {
      controller_.update(nr - nr_, nl - nl_);
    }
    nr_ = nr;
    nl_ = nl;
    const long periods = std::lround(t / 1e-3);
    const auto cmd = tracker_.update(reference_, float(periods) * 1e-3f, controller_.pose());
    drive_.command(t, cmd.rates.eta.cast<double>(), 1e-3, ricimaf::Vector2<double>::Zero(), 0, 0);
  }

private:
  MotorControllerTpl<float> controller_;
  ricimaf::tracking::TrackingControllerf tracker_;
  ricimaf::tracking::Referencef reference_;
  ricimaf::tracking::StepRateDrive drive_;
  bool started_ = false;
  std::int32_t nr_ = 0, nl_ = 0;
};

} // namespace

TEST_CASE(
    "firmware: the float tracking controller in the loop of the simulated robot tracks as the double one",
    "[firmware][tracking]") {
  // The firmware example's settings (main.cpp: the lemniscate of
  // examples/tracking/lemniscate_kanayama_stepper.yaml, gains 2, 9, 6, limits 25 rad/s and 100 rad/s^2,
  // 4096-count encoders, the stepper drive) with the controller in float, against the simulator's own closed
  // loop in double (closed_loop.hpp). Both converge to what the encoder quantisation leaves (a few 1e-5 m:
  // one count is r 2 pi / 4096 = 61 um of wheel arc); float adds its rounding of positions of size 1 m (6e-8
  // m) and of the sample time (1e-6 s at 20 s, times 0.42 m/s), far below. So after the 10 s of convergence
  // both errors are within 4 counts' arc (2.5e-4 m) of the reference.
  const ricimaf::DriveModel model;
  ricimaf::tracking::ControllerSettingsTpl<float> sf;
  sf.outer = ricimaf::tracking::KanayamaGainsTpl<float>{2.0f, 9.0f, 6.0f};
  sf.limits.max_rate = 25.0f;
  sf.limits.max_accel = 100.0f;
  ricimaf::tracking::ControllerSettingsTpl<double> sd;
  sd.outer = ricimaf::tracking::KanayamaGainsTpl<double>{2.0, 9.0, 6.0};
  sd.limits.max_rate = 25.0;
  sd.limits.max_accel = 100.0;
  const ricimaf::tracking::Reference ref = ricimaf::tracking::Reference::lemniscate({0.0, 0.0, 1.0, 0.3});
  ricimaf::Vector7<double> q0 = ricimaf::Vector7<double>::Zero();
  q0[ricimaf::coord::Y] = -0.05;
  q0[ricimaf::coord::PSI] = 0.1;
  ricimaf::RkOptionsTpl<double> opt;
  opt.rtol = 1e-9;
  opt.atol = 1e-11;
  opt.keep_step_at_events = true;
  ricimaf::ReducedSimulatorTpl<double, FirmwareInTheLoop> fw(model, FirmwareInTheLoop(model, sf), q0,
                                                             ricimaf::Vector2<double>::Zero(), 0.0, opt);
  const ricimaf::tracking::StepperLoop loop(
      model, ref, sd, ricimaf::tracking::SensingSettingsTpl<double>{},
      ricimaf::tracking::StepRateDrive(ricimaf::StepperPair(model), true));
  ricimaf::ReducedSimulatorTpl<double, ricimaf::tracking::StepperLoop> db(
      model, loop, q0, ricimaf::Vector2<double>::Zero(), 0.0, opt);
  double worst_f = 0, worst_d = 0;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * 0.01;
    REQUIRE(fw.advance_to(t));
    REQUIRE(db.advance_to(t));
    if (t < 10) continue;
    const ricimaf::tracking::ReferenceState r = ref.at(t);
    worst_f = std::max(worst_f, std::hypot(r.x - fw.q()[0], r.y - fw.q()[1]));
    worst_d = std::max(worst_d, std::hypot(r.x - db.q()[0], r.y - db.q()[1]));
  }
  std::printf(
      "[firmware] tracking in the loop, 10-20 s: largest position error %.3g m with the float firmware "
      "controller, %.3g m with the double closed loop\n",
      worst_f, worst_d);
  const double counts4 = 4 * 0.04 * 2 * pi / 4096;
  CHECK(worst_f < counts4);
  CHECK(worst_d < counts4);
}
