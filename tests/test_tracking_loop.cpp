// The closed loop of docs/model.md section 14 (include/ricimaf/tracking/closed_loop.hpp) with the
// core's integrator: the linearised Kanayama loop decays with the poles of (s + k_x)(s^2 + v_d
// k_theta s + v_d^2 k_y), the look-ahead point at rate k; Yun and Yamamoto's result (the look-ahead
// robot turns around when its path is reversed, Kanayama's with |v_d| does not); the limits in
// the loop; step-count odometry against the load angles and the lost steps; encoder odometry
// within its quantisation; the zero-order hold and the sampling period; samples between rows.
// Every expected value is derived here (by hand, or from the linearisation), not read from the
// code under test.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include <ricimaf/ricimaf.hpp>

#include "tracking_support.hpp"

using namespace ricimaf;
using namespace ricimaf::tracking;

namespace {

const double kPi = 3.14159265358979323846;

using ricimaf_test::tight;
using ricimaf_test::truth;

/// The coordinates of a robot whose errors against `r` are e = (e_x, e_y, e_psi) (docs/model.md
/// section 14 inverted: p = p_d - R(psi) (e_x, e_y), psi = psi_d - e_psi).
Vector7<double> offset_pose(const ReferenceState &r, double ex, double ey, double epsi) {
  Vector7<double> q = Vector7<double>::Zero();
  const double psi = r.psi - epsi;
  q[coord::X] = r.x - (std::cos(psi) * ex - std::sin(psi) * ey);
  q[coord::Y] = r.y - (std::sin(psi) * ex + std::cos(psi) * ey);
  q[coord::PSI] = psi;
  return q;
}

TrackingErrorTpl<double> errors_of(const Reference &ref, double t, const Vector7<double> &q) {
  return tracking_error(ref.at(t), Pose{q[coord::X], q[coord::Y], q[coord::PSI]});
}

/// The real roots' magnitudes (decay rates) of a cubic s^3 + c2 s^2 + c1 s + c0, and the real
/// parts of complex ones, sorted, from its companion matrix.
std::vector<double> decay_rates(double c2, double c1, double c0) {
  Eigen::Matrix3d C;
  C << -c2, -c1, -c0, 1, 0, 0, 0, 1, 0;
  const Eigen::Vector3cd ev = C.eigenvalues();
  std::vector<double> r;
  for (int i = 0; i < 3; ++i)
    r.push_back(-ev[i].real());
  std::sort(r.begin(), r.end());
  return r;
}

} // namespace

TEST_CASE("Kanayama on a circle, perfect model, true sensing: the errors decay with the linearised poles",
          "[tracking][loop]") {
  // Circle R = 2 m at W = 0.15 rad/s (v_d = 0.3 m/s), gains (6, 25, 15): the poles of
  // (s + k_x)(s^2 + v_d k_theta s + v_d^2 k_y) = (s + 6)(s^2 + 4.5 s + 2.25) are 6, 3.927 and 0.573
  // 1/s (distinct, so the identification below is well conditioned). Three runs from offsets of
  // 1 mm / 1 mm / 1 mrad in e_x, e_y, e_psi (nonlinear terms 1e-3 relative), the robot already at
  // the reference's wheel rates; the error rows every 20 ms from 0.06 s on give a least-squares
  // transition matrix e_{k+1} = Phi e_k, whose eigenvalues are exp(-rate dt).
  const Model model;
  const double R = 2, W = 0.15, vd = R * W, dt = 0.02;
  const KanayamaGainsTpl<double> g{6, 25, 15};
  const Reference ref = Reference::circle(CircleTpl<double>{0.1, -0.2, R, W, 0.4});
  ControllerSettingsTpl<double> cs;
  cs.outer = g;
  const int n = 100;
  Eigen::Matrix<double, 3, Eigen::Dynamic> X(3, 3 * (n - 1)), Y(3, 3 * (n - 1));
  int col = 0;
  for (int run = 0; run < 3; ++run) {
    const ReferenceState r0 = ref.at(0);
    const Vector7<double> q0 = offset_pose(r0, run == 0 ? 1e-3 : 0, run == 1 ? 1e-3 : 0, run == 2 ? 1e-3 : 0);
    // k_v = 500 1/s: the inner loop's lag 1/k_v = 2 ms plus the hold's T/2 shift the fastest pole
    // (6) by about 6 * 2.5 ms = 1.5 %
    const TorqueLoop loop(model, ref, cs, truth(), ComputedTorqueDrive(500.0));
    ReducedSimulatorTpl<double, TorqueLoop> sim(model, loop, q0, wheel_rates_from_twist(model, Twist{vd, W}),
                                                0.0, tight());
    std::vector<Eigen::Vector3d> e;
    for (int k = 0; k < n; ++k) {
      REQUIRE(sim.advance_to(0.06 + k * dt));
      const TrackingErrorTpl<double> er = errors_of(ref, sim.time(), sim.q());
      e.push_back({er.x, er.y, er.psi});
    }
    for (int k = 0; k + 1 < n; ++k, ++col) {
      X.col(col) = e[std::size_t(k)];
      Y.col(col) = e[std::size_t(k + 1)];
    }
  }
  const Eigen::Matrix3d Phi = Y * X.transpose() * (X * X.transpose()).inverse();
  const Eigen::Vector3cd lambda = Phi.eigenvalues();
  std::vector<double> measured;
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(std::arg(lambda[i])) < 1e-6); // real poles
    measured.push_back(-std::log(std::abs(lambda[i])) / dt);
  }
  std::sort(measured.begin(), measured.end());
  // the stated poles: (s + 6)(s^2 + 4.5 s + 2.25)
  const double b = vd * g.ktheta, c = vd * vd * g.ky;
  const std::vector<double> stated = {(b - std::sqrt(b * b - 4 * c)) / 2, (b + std::sqrt(b * b - 4 * c)) / 2,
                                      g.kx};
  // the exact linearisation on a circle adds omega_d^2 (s + |v_d| k_theta) (controller.hpp): here
  // 0.0225 (s + 4.5), which moves the slow pole by 3 %
  const std::vector<double> circle = decay_rates(g.kx + b, c + g.kx * b + W * W, g.kx * c + W * W * b);
  std::printf(
      "[tracking] Kanayama poles (1/s): measured %.4f %.4f %.4f; (s + k_x)(s^2 + v_d k_theta s + v_d^2 "
      "k_y): %.4f %.4f %.4f; circle linearisation: %.4f %.4f %.4f\n",
      measured[0], measured[1], measured[2], stated[0], stated[1], stated[2], circle[0], circle[1],
      circle[2]);
  for (int i = 0; i < 3; ++i) {
    INFO("pole " << i << ": measured " << measured[std::size_t(i)] << ", stated " << stated[std::size_t(i)]
                 << ", circle linearisation " << circle[std::size_t(i)]);
    CHECK(std::abs(measured[std::size_t(i)] / stated[std::size_t(i)] - 1) < 0.10); // the 10 %
    // against the circle's own linearisation, within the inner loop's and the hold's 1.5 %
    CHECK(std::abs(measured[std::size_t(i)] / circle[std::size_t(i)] - 1) < 0.02);
  }
}

TEST_CASE("look-ahead on a circle: the point's error decays at rate k", "[tracking][loop]") {
  // p_P' = pdot_Pd + k (p_Pd - p_P) when the twist is realised: |p_Pd - p_P| ~ e^{-k t}. A 2 cm,
  // 0.1 rad offset; the slope of log |e_P| fitted over 0.2-2 s (the inner loop's lag, 1/k_v =
  // 2 ms, shifts the rate by about k / k_v = 0.6 %).
  const Model model;
  const double L = 0.1, k = 3;
  const Reference ref = Reference::circle(CircleTpl<double>{0, 0, 1, 0.3, 0});
  ControllerSettingsTpl<double> cs;
  cs.outer = LookaheadGainsTpl<double>{L, k};
  const ReferenceState r0 = ref.at(0);
  const TorqueLoop loop(model, ref, cs, truth(), ComputedTorqueDrive(500.0));
  ReducedSimulatorTpl<double, TorqueLoop> sim(model, loop, offset_pose(r0, 0.02, -0.01, 0.1),
                                              wheel_rates_from_twist(model, Twist{r0.v, r0.omega}), 0.0,
                                              tight());
  double st = 0, sy = 0, stt = 0, sty = 0;
  int m = 0;
  for (double t = 0.2; t <= 2.0 + 1e-9; t += 0.05, ++m) {
    REQUIRE(sim.advance_to(t));
    const Vector7<double> q = sim.q();
    const ReferenceState r = ref.at(t);
    const double e = (lookahead_point(q[0], q[1], q[2], L) - lookahead_point(r.x, r.y, r.psi, L)).norm();
    const double y = std::log(e);
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
  }
  const double slope = (m * sty - st * sy) / (m * stt - st * st);
  std::printf("[tracking] look-ahead point: measured rate %.4f 1/s, k = %g\n", -slope, k);
  INFO("measured rate " << -slope << ", k = " << k);
  CHECK(std::abs(-slope / k - 1) < 0.02);
}

TEST_CASE(
    "Yun and Yamamoto: the look-ahead robot turns around when its path is reversed; Kanayama's does not",
    "[tracking][loop]") {
  // Circle R = 1 m at 0.3 rad/s, look-ahead distance L = 0.1 m, k = 3; Kanayama with the default
  // gains. Forward, both track (errors at rounding level after 20 s, true sensing). Reversed (the
  // same circle driven backwards), the point still converges, but the heading's internal dynamics
  // (rate v_d / L = -3 1/s) are unstable: the robot turns round and drives forwards with P on the
  // reference's point. By hand, O then runs on the same circle (P and P_d both on the circle of
  // radius sqrt(R^2 + L^2)), 2 atan(L/R) behind the reference: |e_psi| = pi - 2 atan(L/R) =
  // 2.94225 rad and |p_d - p| = 2 R sin(atan(L/R)) = 0.19901 m. Kanayama's loop with |v_d| stays
  // stable reversing and tracks.
  const Model model;
  const double R = 1, L = 0.1;
  for (const bool reverse : {false, true}) {
    for (const bool look : {true, false}) {
      const Reference ref = Reference::circle(CircleTpl<double>{0, 0, R, 0.3, 0}, reverse);
      ControllerSettingsTpl<double> cs;
      if (look) cs.outer = LookaheadGainsTpl<double>{L, 3};
      const ReferenceState r0 = ref.at(0);
      Vector7<double> q0 = offset_pose(r0, 0.01, 0.01, 0.05);
      q0[coord::SIGMA] = reverse ? kPi : 0; // the caster trailing for the direction of travel
      const TorqueLoop loop(model, ref, cs, truth(), ComputedTorqueDrive(200.0));
      ReducedSimulatorTpl<double, TorqueLoop> sim(
          model, loop, q0, wheel_rates_from_twist(model, Twist{r0.v, r0.omega}), 0.0, tight(1e-9));
      REQUIRE(sim.advance_to(20.0));
      const Vector7<double> q = sim.q();
      const ReferenceState r = ref.at(20.0);
      const double point =
          (lookahead_point(q[0], q[1], q[2], L) - lookahead_point(r.x, r.y, r.psi, L)).norm();
      const double pos = std::hypot(r.x - q[0], r.y - q[1]);
      const double heading = std::abs(errors_of(ref, 20.0, q).psi);
      std::printf("[tracking] %s, %s: |e_P| %.3g m, |p_d - p| %.6g m, |e_psi| %.6g rad at t = 20 s\n",
                  reverse ? "reverse" : "forward", look ? "look-ahead" : "kanayama", point, pos, heading);
      INFO((reverse ? "reverse" : "forward") << ", " << (look ? "look-ahead" : "kanayama") << ": |e_P| "
                                             << point << ", |p_d - p| " << pos << ", |e_psi| " << heading);
      if (look) CHECK(point < 1e-9); // the point converges either way
      if (reverse && look) {
        CHECK(heading == Approx(kPi - 2 * std::atan(L / R)).epsilon(1e-6));
        CHECK(pos == Approx(2 * R * std::sin(std::atan(L / R))).epsilon(1e-6));
      } else {
        CHECK(heading < 1e-9);
        CHECK(pos < 1e-9);
      }
    }
  }
}

TEST_CASE("limits in the loop: never above the wheel-rate or acceleration limit, the curvature kept",
          "[tracking][loop]") {
  // A lemniscate whose wheel rates reach 10.7 rad/s (|pdot| <= a W sqrt 2 = 0.42 m/s plus the turn)
  // against a limit of 9 rad/s, from rest 5 cm off (the start needs more than 30 rad/s^2). Every
  // sample's command is read from the loop: |eta_i| <= 9, |eta_i - eta_prev,i| <= 30 T (plus the
  // rounding of the scalings, 1e-12), and in the periods where only the rate limit binds the
  // command has the wheel-rate ratio of the outer loop's twist.
  const Model model;
  const double T = 1e-3;
  const Reference ref = Reference::lemniscate(LemniscateTpl<double>{0, 0, 1.0, 0.3});
  ControllerSettingsTpl<double> cs;
  cs.limits.max_rate = 9;
  cs.limits.max_accel = 30;
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::Y] = -0.05;
  const TorqueLoop loop(model, ref, cs, truth(), ComputedTorqueDrive(50.0));
  ReducedSimulatorTpl<double, TorqueLoop> sim(model, loop, q0, Vector2<double>::Zero(), 0.0, tight(1e-8));
  Vector2<double> prev = sim.input().command().rates.eta; // the command of the first sample, at t = 0
  REQUIRE(prev.cwiseAbs().maxCoeff() <= 30 * T + 1e-12);  // from rest
  int rate_only = 0, accel = 0;
  for (int k = 1; k <= 20000; ++k) {
    REQUIRE(sim.advance_to(k * T));
    const TrackingCommandTpl<double> &c = sim.input().command();
    const Vector2<double> eta = c.rates.eta;
    REQUIRE(eta.cwiseAbs().maxCoeff() <= 9 + 1e-12);
    REQUIRE((eta - prev).cwiseAbs().maxCoeff() <= 30 * T + 1e-12);
    if (c.rates.rate_scale < 1 && c.rates.accel_scale == 1) {
      ++rate_only;
      const Vector2<double> raw = wheel_rates_from_twist(model, c.twist);
      REQUIRE(eta[0] / eta[1] == Approx(raw[0] / raw[1]).epsilon(1e-12));
    }
    accel += c.rates.accel_scale < 1;
    prev = eta;
  }
  CHECK(rate_only > 100); // both limits did bind
  CHECK(accel > 10);
}

TEST_CASE("step-count odometry: off by the load angles, exactly, so by the lost steps once a motor slips",
          "[tracking][loop][stepper]") {
  // A stepper robot without encoders runs its odometry on the commanded angles. The heading is
  // holonomic (docs/model.md section 9 item 17): psi = psi0 + (r/l)(Delta theta_r - Delta theta_l), so
  // the step-count heading is off by exactly (r/l)(delta_r - delta_l) / (N_r N), delta the load
  // angles N_r N (theta_cmd - theta), at every sample: bounded (|delta| < pi) while no step is
  // lost, and off by (r/l) (pi/2) / (N_r N) per full step lost on one wheel more than the other
  // afterwards. A slow circle (0.6 rad/s wheels) 5 cm off with k_x = 3 and no acceleration limit:
  // the start asks for a step-rate jump; at the driver's default 1.2 A the motors hold it, at
  // 0.3 A (T_0 = 0.071 N m) they slip a few steps and fall back into step.
  for (const double current : {1.2, 0.3}) {
    DriveParams p;
    p.stepper->run_current = current;
    const DriveModel model(p);
    const Reference ref = Reference::circle(CircleTpl<double>{0, 0, 0.5, 0.05, -kPi / 2});
    ControllerSettingsTpl<double> cs;
    cs.outer = KanayamaGainsTpl<double>{3, 16, 8};
    SensingSettingsTpl<double> ss;
    ss.pose = PoseSensing::Steps;
    ss.counts_per_rev = 0;
    const StepperLoop loop(model, ref, cs, ss, StepRateDrive(StepperPair(model), false));
    Vector7<double> q0 = Vector7<double>::Zero();
    q0[coord::X] = -0.05;
    q0[coord::Y] = -0.5;
    ReducedSimulatorTpl<double, StepperLoop> sim(
        model, loop, q0, wheel_rates_from_twist(model, Twist{0.025, 0.05}), 0.0, tight(1e-10));
    const StepperPair &motors = sim.input().drive().motors();
    const double per_rad = model.stepper()->rotor_teeth * model.params().motor.gear_ratio; // N_r N
    long long lost_r = 0, lost_l = 0, last_r = 0, last_l = 0;
    double worst = 0;
    for (int k = 1; k <= 5000; ++k) {
      REQUIRE(sim.advance_to(k * 1e-3));
      const Vector7<double> q = sim.q();
      const Vector2<double> delta = motors.load_angle(sim.input().drive().theta_cmd(sim.time()), q);
      const double err = std::remainder(sim.input().estimate().pose.psi - q[coord::PSI], 2 * kPi);
      // the exact relation, to the rounding of the angle sums (|theta| < 10 rad: 1e-13)
      const double want = model.r_over_l() * (delta[0] - delta[1]) / per_rad;
      worst = std::max(worst, std::abs(err - want));
      last_r = StepperMotor::lost_steps(delta[0]);
      last_l = StepperMotor::lost_steps(delta[1]);
      lost_r = std::max(lost_r, std::abs(last_r));
      lost_l = std::max(lost_l, std::abs(last_l));
      if (last_r == 0 && last_l == 0) // no step lost: within the load angles' bound (r/l) 2 pi / (N_r N)
        REQUIRE(std::abs(err) < model.r_over_l() * 2 * kPi / per_rad);
    }
    std::printf(
        "[tracking] step-count odometry at %.1f A: lost steps %lld / %lld, heading error at the end %.4g "
        "rad, |error - (r/l)(delta_r - delta_l)/(N_r N)| <= %.2g rad\n",
        current, last_r, last_l,
        std::remainder(sim.input().estimate().pose.psi - sim.q()[coord::PSI], 2 * kPi), worst);
    INFO("run current " << current << " A: lost steps " << last_r << " / " << last_l);
    CHECK(worst < 1e-12);
    if (current > 1) {
      CHECK(lost_r == 0);
      CHECK(lost_l == 0);
    } else {
      CHECK(lost_r >= 4); // the weak motors slipped,
      CHECK(last_r != last_l);
      // and at the end the heading is off by the lost steps' angle, within the residual load angles
      const Vector2<double> delta = motors.load_angle(sim.input().drive().theta_cmd(sim.time()), sim.q());
      const double res = std::abs(delta[0] - 2 * kPi * double(last_r) / 4) +
                         std::abs(delta[1] - 2 * kPi * double(last_l) / 4);
      const double err = std::remainder(sim.input().estimate().pose.psi - sim.q()[coord::PSI], 2 * kPi);
      const double steps = model.r_over_l() * (kPi / 2) * double(last_r - last_l) / per_rad;
      CHECK(std::abs(err - steps) <= model.r_over_l() * res / per_rad + 1e-12);
      CHECK(std::abs(steps) > 0.01); // (r/l) (pi/2) / N_r = 6.3 mrad per full step of difference
    }
  }
}

TEST_CASE("encoder odometry in the loop: the estimate within the quantisation bounds of the truth",
          "[tracking][loop]") {
  // 20 s of a lemniscate on a 1024-count encoder (k = 2 pi / 1024 = 6.1 mrad of wheel turn). The
  // heading error is below 2 (r/l) k at every sample (two readings of two wheels, each off by
  // [0, k): the holonomic relation makes that all of it). The position sums per-period chords:
  // by summation by parts their quantisation errors add up to at most r k (2 + Psi) (Psi the turn
  // so far), the heading error turns the chords by at most 3 (r/l) k (the heading and the half
  // turn of the chord), times the path S so far, and the arc each period assumes is off the true
  // path by O(T^2) per unit of path (1e-4 m over this run, |omegadot_d| < 10).
  const Model model;
  const Reference ref = Reference::lemniscate(LemniscateTpl<double>{0, 0, 1.0, 0.3});
  ControllerSettingsTpl<double> cs;
  SensingSettingsTpl<double> ss;
  ss.counts_per_rev = 1024;
  const TorqueLoop loop(model, ref, cs, ss, ComputedTorqueDrive(50.0));
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::PSI] = kPi / 4;
  const ReferenceState r0 = ref.at(0);
  ReducedSimulatorTpl<double, TorqueLoop> sim(
      model, loop, q0, wheel_rates_from_twist(model, Twist{r0.v, r0.omega}), 0.0, tight(1e-9));
  const double k = 2 * kPi / 1024, r = model.r(), rl = model.r_over_l();
  double S = 0, Psi = 0, worst_h = 0, worst_p = 0;
  Vector7<double> prev = q0;
  for (int n = 1; n <= 20000; ++n) {
    REQUIRE(sim.advance_to(n * 1e-3));
    const Vector7<double> q = sim.q();
    S += std::hypot(q[0] - prev[0], q[1] - prev[1]);
    Psi += std::abs(q[2] - prev[2]);
    prev = q;
    const EstimateTpl<double> &e = sim.input().estimate();
    const double eh = std::abs(std::remainder(e.pose.psi - q[coord::PSI], 2 * kPi));
    const double ep = std::hypot(e.pose.x - q[0], e.pose.y - q[1]);
    REQUIRE(eh < 2 * rl * k);
    REQUIRE(ep <= r * k * (2 + Psi) + 3 * rl * k * S + 1e-4);
    worst_h = std::max(worst_h, eh / (2 * rl * k));
    worst_p = std::max(worst_p, ep / (r * k * (2 + Psi) + 3 * rl * k * S + 1e-4));
  }
  std::printf(
      "[tracking] encoder odometry, 1024 counts, 20 s lemniscate (%.2f m): heading error up to %.2f of "
      "2 (r/l) k, position error up to %.2f of its bound\n",
      S, worst_h, worst_p);
  INFO("heading error up to " << worst_h << " of its bound, position error up to " << worst_p);
  CHECK(worst_h > 0.2); // the bounds are not vacuous: the quantisation shows
  CHECK(S > 5);
}

TEST_CASE("discrete time: halving the period halves the converged tracking error (first order in T)",
          "[tracking][loop]") {
  // A zero-order hold delays the command by T/2 on average, so the converged error of a
  // lemniscate (true sensing, perfect model) is c T + O(T^2): halving T halves it. Bound used in
  // docs/tracking.md: |e(T) - e(T/2)| <= 0.6 e(T), e the largest position error over the last
  // 10 s (the first-order term gives 0.5; the 0.1 covers O(T^2)).
  const Model model;
  const Reference ref = Reference::lemniscate(LemniscateTpl<double>{0, 0, 1.0, 0.3});
  double err[3] = {0, 0, 0};
  const double periods[3] = {4e-3, 2e-3, 1e-3};
  for (int i = 0; i < 3; ++i) {
    ControllerSettingsTpl<double> cs;
    cs.period = periods[i];
    const ReferenceState r0 = ref.at(0);
    const TorqueLoop loop(model, ref, cs, truth(), ComputedTorqueDrive(50.0));
    Vector7<double> q0 = Vector7<double>::Zero();
    q0[coord::PSI] = r0.psi;
    ReducedSimulatorTpl<double, TorqueLoop> sim(
        model, loop, q0, wheel_rates_from_twist(model, Twist{r0.v, r0.omega}), 0.0, tight(1e-10));
    for (double t = 10; t <= 20 + 1e-9; t += 0.01) {
      REQUIRE(sim.advance_to(t));
      const ReferenceState r = ref.at(t);
      err[i] = std::max(err[i], std::hypot(r.x - sim.q()[0], r.y - sim.q()[1]));
    }
  }
  std::printf("[tracking] converged position error (10-20 s) at T = 4, 2, 1 ms: %.4g, %.4g, %.4g m\n", err[0],
              err[1], err[2]);
  INFO("converged error at T = 4, 2, 1 ms: " << err[0] << ", " << err[1] << ", " << err[2] << " m");
  for (int i = 0; i + 1 < 3; ++i) {
    CHECK(std::abs(err[i] - err[i + 1]) <= 0.6 * err[i]);
    CHECK(err[i + 1] / err[i] == Approx(0.5).margin(0.1));
  }
}

TEST_CASE("rows and samples are independent grids; the torque drive holds tau over each period",
          "[tracking][loop]") {
  // A 3 ms period against rows every 10 ms (samples fall between rows, and on some), interpolated
  // from free steps, and rows every 1 ms, each the end of a step (so the two runs step differently).
  // The runs must agree at the common rows to the integration tolerance (rtol 1e-10 over 1 s: 1e-8
  // relative is the global error with a margin), the loop must have taken every sample
  // (floor(1 / 0.003) + 1 commands in 1 s), and within a period the torque of every row is the one
  // held since the last sample.
  const Model model;
  const Reference ref = Reference::circle(CircleTpl<double>{0, 0, 0.8, 0.4, 0});
  ControllerSettingsTpl<double> cs;
  cs.period = 3e-3;
  SensingSettingsTpl<double> ss;
  ss.counts_per_rev = 0;
  const ReferenceState r0 = ref.at(0);
  std::vector<Vector7<double>> coarse;
  std::vector<double> coarse_t;
  for (const double step : {0.01, 0.001}) {
    const TorqueLoop loop(model, ref, cs, ss, ComputedTorqueDrive(50.0));
    RkOptionsTpl<double> opt = tight(1e-10);
    opt.dense_output = step > 0.005;
    ReducedSimulatorTpl<double, TorqueLoop> sim(model, loop, offset_pose(r0, 0.02, 0, 0),
                                                Vector2<double>::Zero(), 0.0, opt);
    Vector2<double> held = sim.torque();
    double held_since = 0;
    for (int k = 1; k * step <= 1.0 + 1e-12; ++k) {
      const double t = k * step;
      REQUIRE(sim.advance_to(t));
      const double last_sample = std::floor(t / 3e-3 + 1e-9) * 3e-3;
      if (last_sample > held_since + 1e-12) {
        held = sim.torque();
        held_since = last_sample;
      } else {
        REQUIRE(sim.torque() == held); // zero-order hold: the same torque all period
      }
      if (step == 0.01) {
        coarse.push_back(sim.q());
        coarse_t.push_back(t);
      } else if (std::abs(t * 100 - std::round(t * 100)) < 1e-9) {
        const std::size_t i = std::size_t(std::lround(t * 100)) - 1;
        REQUIRE(coarse_t[i] == Approx(t));
        CHECK((sim.q() - coarse[i]).cwiseAbs().maxCoeff() <= 1e-8 * (1 + coarse[i].cwiseAbs().maxCoeff()));
      }
    }
    CHECK(sim.input().totals().commands == 334); // samples at 0, 3, ..., 999 ms
  }
}

TEST_CASE("stepper drive with ramps: theta_cmd is the exact integral of a continuous step rate",
          "[tracking][loop][stepper]") {
  // With the acceleration limited the step rate ramps linearly over each period from the previous
  // command to the new one, so it is continuous, changes by at most alpha_max T per period, and
  // theta_cmd (kept by the drive) is its integral: checked against Simpson's rule on the step
  // rate over each period (exact for the linear ramp, to rounding).
  const DriveModel model;
  const Reference ref = Reference::lemniscate(LemniscateTpl<double>{0, 0, 1.0, 0.3});
  ControllerSettingsTpl<double> cs;
  cs.limits.max_rate = 25;
  cs.limits.max_accel = 100;
  SensingSettingsTpl<double> ss;
  ss.pose = PoseSensing::Steps;
  const StepperLoop loop(model, ref, cs, ss, StepRateDrive(StepperPair(model), true));
  ReducedSimulatorTpl<double, StepperLoop> sim(model, loop, Vector7<double>::Zero(), Vector2<double>::Zero(),
                                               0.0, tight(1e-8));
  const double T = 1e-3;
  Vector2<double> theta = sim.input().drive().theta_cmd(0.0);
  for (int k = 0; k < 3000; ++k) {
    const double t0 = k * T, t1 = (k + 1) * T; // the sample times as the loop computes them
    const Vector2<double> a = sim.input().eta_cmd(t0), m = sim.input().eta_cmd(t0 + T / 2),
                          b = sim.input().eta_cmd(t0 + T * (1 - 1e-12));
    REQUIRE((b - a).cwiseAbs().maxCoeff() <= 100 * T + 1e-9);
    REQUIRE((m - 0.5 * (a + b)).cwiseAbs().maxCoeff() <= 1e-12); // linear within the period
    theta += T / 6 * (a + 4 * m + b);
    REQUIRE(sim.advance_to(t1));
    REQUIRE(sim.input().totals().commands == k + 2);
    REQUIRE((sim.input().drive().theta_cmd(t1) - theta).cwiseAbs().maxCoeff() <= 1e-11);
    // continuous across the sample: the new period starts where the old one ended
    REQUIRE((sim.input().eta_cmd(t1) - b).cwiseAbs().maxCoeff() <= 1e-9);
  }
}

TEST_CASE("stepper drive with pose feedback: the loop through the motors' resonance is stable below k_x = "
          "b_m N^2 / J_eff",
          "[tracking][loop][stepper]") {
  // A stepper follows its commanded angle through a lightly damped spring: theta / theta_cmd =
  // w^2 / (s^2 + 2 zeta w s + w^2), 2 zeta w = b_m N^2 / J_eff (the motor's damping over the
  // effective inertia per wheel; J_eff = 1.375e-3 kg m^2 here, from the inverse dynamics at rest,
  // so the bound is 3.64 1/s). Feeding the pose back, k_x on e_x makes the common mode's command
  // theta_cmd' = ... - k_x theta: the loop gain k_x w^2 / (s (s^2 + 2 zeta w s + w^2)) has phase
  // -180 degrees at w, magnitude k_x / (2 zeta w) there, and the resonant pole moves to
  // Re s = (k_x - 2 zeta w) / 2 (first order in k_x). So the load angle's ringing decays or grows
  // by exp((k_x - b_m N^2 / J_eff) / 2) per second: checked at 0.8 and 1.2 times the bound on a
  // nearly straight path (heading gain |v_d| k_theta = 0.6 1/s, far below), within 0.05 1/s (the
  // hold's half-period delay moves the pole along the imaginary axis, to first order).
  const DriveModel model;
  const double J = inverse_dynamics(model, 0.0, Vector2<double>::Zero(), Vector2<double>(1, 1)).tau[0];
  const double N = model.params().motor.gear_ratio;
  const double k_crit = model.stepper()->damping * N * N / J;
  CHECK(k_crit == Approx(3.635).epsilon(1e-3));
  const Reference ref = Reference::circle(CircleTpl<double>{0, 20, 20, 0.015, -kPi / 2}); // 0.3 m/s
  for (const double f : {0.8, 1.2}) {
    ControllerSettingsTpl<double> cs;
    cs.outer = KanayamaGainsTpl<double>{f * k_crit, 1, 2};
    const StepperLoop loop(model, ref, cs, truth(), StepRateDrive(StepperPair(model), false));
    Vector7<double> q0 = Vector7<double>::Zero();
    q0[coord::X] = -0.002; // 2 mm behind: the ringing starts
    ReducedSimulatorTpl<double, StepperLoop> sim(
        model, loop, q0, wheel_rates_from_twist(model, Twist{0.3, 0.015}), 0.0, tight(1e-9));
    double amplitude[3] = {0, 0, 0}; // peak-to-peak of delta_r over the seconds [1, 2), [2, 3), [3, 4)
    for (int w = 0; w < 4; ++w) {
      double hi = -1e9, lo = 1e9;
      for (int k = 1; k <= 1000; ++k) {
        REQUIRE(sim.advance_to(w + k * 1e-3));
        const double d =
            sim.input().drive().motors().load_angle(sim.input().drive().theta_cmd(sim.time()), sim.q())[0];
        hi = std::max(hi, d);
        lo = std::min(lo, d);
      }
      if (w > 0) amplitude[w - 1] = hi - lo;
    }
    const double predicted = (f * k_crit - k_crit) / 2; // [1/s]
    std::printf("[tracking] stepper loop at k_x = %.1f b_m N^2 / J_eff: ringing grows at %.4f and %.4f 1/s, "
                "predicted "
                "%.4f\n",
                f, std::log(amplitude[1] / amplitude[0]), std::log(amplitude[2] / amplitude[1]), predicted);
    CHECK(std::abs(std::log(amplitude[1] / amplitude[0]) - predicted) < 0.05);
    CHECK(std::abs(std::log(amplitude[2] / amplitude[1]) - predicted) < 0.05);
  }
}

TEST_CASE("Loop totals: the torque integral of a torque drive is the sum of its held torques' squares",
          "[tracking]") {
  // docs/model.md section 14, "Reported per run": the integral of tau^T tau over the run. A torque drive
  // holds tau_k over [t_k, t_k + T], so the integral is sum_k T |tau_k|^2 exactly; the loop's
  // trapezoid over each period (exact for a held torque; for a stepper drive, whose torque varies
  // within the period, an O(T^2) approximation) must give that to rounding (50 terms of ~1e-5:
  // 1e-12 relative).
  const Model model;
  const Reference ref = Reference::circle(CircleTpl<double>{0, 0, 1, 0.3, 0});
  ControllerSettingsTpl<double> cs;
  cs.period = 2e-3;
  SensingSettingsTpl<double> sensing;
  sensing.counts_per_rev = 1024; // encoder rates: the held torque changes every period
  const TorqueLoop loop(model, ref, cs, sensing, ComputedTorqueDrive(50.0));
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::Y] = -1.02;
  ReducedSimulatorTpl<double, TorqueLoop> sim(model, loop, q0, Vector2<double>::Zero(), 0.0, tight(1e-9));
  Vector2<double> held = sim.input().drive().held_torque();
  double sum = 0, spread = 0;
  for (int k = 1; k <= 50; ++k) {
    REQUIRE(sim.advance_to(k * cs.period));
    sum += cs.period * held.squaredNorm();
    spread = std::max(spread, (sim.input().drive().held_torque() - held).norm());
    held = sim.input().drive().held_torque();
  }
  CHECK(spread > 0); // the torque did change between periods
  CHECK(sim.input().totals().periods == 50);
  CHECK(sim.input().totals().torque_sq == Approx(sum).epsilon(1e-12));
}
