// The heading mode of the stepper drive's closed loop (docs/model.md sections 13-14): its stability
// bound is not the common mode's. Every expected value is derived here from the library's reduced
// inertia H = S^T M S (docs/model.md section 7) and the parameters, by the linearisation below, not read
// from the code under test.
//
// The linearisation. A stepper wheel follows its commanded angle through a spring: per wheel,
// tau = K (theta_cmd - theta) - c thetadot with K = N_r N^2 T_0 and c = b_m N^2 (docs/model.md section
// 13, sin delta ~ delta). On the robot the two wheels are coupled by H: with x_c = (theta_r +
// theta_l) / 2 and x_d = (theta_r - theta_l) / 2 the kinetic energy is (H11 + H12) x_c'^2 + (H11 -
// H12) x_d'^2 (H11 = H22 and H12 = H21 by the robot's symmetry), so per wheel the common mode has
// the inertia J_cm = H11 + H12 and the differential (heading) mode J_dm = H11 - H12. The heading
// psi = (2 r / l) x_d + const (docs/model.md section 9 item 17). Kanayama's omega_c = omega_d + v_d k_y
// e_y + |v_d| k_theta sin e_psi commands x_d' = (l / 2r) omega_c, so the differential command
// integrates |v_d| k_theta times the heading error in wheel angle: with k = |v_d| k_theta,
// theta_cmd,d' = ... + k (x_d,ref - x_d), the loop gain k w^2 / (s (s^2 + 2 zeta w s + w^2)) with
// w^2 = K / J_dm and 2 zeta w = c / J_dm. The characteristic polynomial s (s^2 + 2 zeta w s + w^2) + k
// w^2 moves the resonant pair, to first order in k / w, by ds = k w^2 / (-(d/ds) (s^3 + ...) at
// s = j w) = k w^2 / (2 w^2) = k / 2: Re s = (k - c / J_dm) / 2. So the heading mode is stable only
// for |v_d| k_theta < b_m N^2 / (H11 - H12) (4.264 1/s for RICIMAF), not b_m N^2 / (H11 + H12)
// (3.635 1/s, the common mode's bound, which docs/tracking.md used to claim for both). The e_y
// term adds an integral of e_psi: at s = j w it only shifts the frequency (its contribution to ds
// is imaginary).
//
// The yaw coupling. The yaw row of the Boltzmann-Hamel equations (dynamics.hpp) has g_omega = u
// p_w, p_w = M_{w,omega} omega: a mass centre a ahead of the axle gives the yaw a viscous term u
// m_c a omega (the lateral force m_c u omega that turns the mass centre acts at the axle, behind
// it). With omega = (2 r / l) x_d' its share per wheel in the differential mode is 2 (r/l)^2 u m_c
// a x_d', so the damping c becomes c + 2 (r/l)^2 m_c a u_d and the bound moves by
//     Delta = 2 (r/l)^2 m_c a |v_d| / J_dm   (0.614 1/s at 0.3 m/s),
// up driving forward (u_d > 0) and down in reverse: reverse is less stable. The caster's fork and
// wheel (25 g at the pivot p = 0.1 m, swivelling) couple too, by less (measured here: up to
// 0.07 1/s), so the test removes them where it needs an uncoupled robot.
//
// How it is measured, as in test_tracking_loop's "stepper drive with pose feedback": the closed
// loop StepperLoop (true sensing, no ramps) on a nearly straight reference (circle R = 100 m,
// |v_d| = 0.3 m/s), started 10 mrad off in heading (the differential command jumps by (l / 2r)
// k 0.01 ~ 0.1 rad/s: the load angles ring by ~0.05 electrical rad, linear), k_x = 1 1/s (far
// below the common mode's 3.64: that mode decays at 1.3 1/s and is hardly excited), k_y = 1 1/m^2.
// The differential load angle delta_d = (delta_r - delta_l) / 2 (the heading mode alone: the
// common mode cancels) is sampled every 1 ms. From 1 s on (the heading error's fast pole, near
// -|v_d| k_theta ~ -4 1/s, has then decayed by e^-4; the slow one, -v_d^2 k_y / (|v_d| k_theta) ~
// -0.02 1/s, asks for almost no torque) to 3 s, its extrema (the largest or smallest sample within
// +-10 ms, a third of the ringing's half period, which rejects the detent's 4 ms ripple; refined by
// a parabola through the three samples around it) give one peak-to-peak amplitude per half period,
// and the slope of their logarithm over time (least squares) is the growth rate.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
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

const double kSpeed = 0.3;         // |v_d| [m/s]
const double kRadius = 100;        // [m]: nearly straight (omega_d = 0.003 rad/s)
const double kHeadingError = 0.01; // e_psi at t = 0 [rad]
const double kFrom = 1, kTo = 3;   // the fitted window [s]

/// The reduced inertia H = S^T M S at rest (docs/model.md section 7) from the library's inverse
/// dynamics: at eta = 0 the bias terms vanish, so tau = H etadot and etadot = (1, 0) gives H's
/// first column (H11, H21 = H12).
struct ReducedInertia {
  double h11, h12;
  double common() const { return h11 + h12; }       // J_cm, per wheel
  double differential() const { return h11 - h12; } // J_dm, per wheel
};

ReducedInertia reduced_inertia(const DriveModel &model, double sigma) {
  const Vector2<double> col =
      inverse_dynamics(model, sigma, Vector2<double>::Zero(), Vector2<double>(1, 0)).tau;
  return {col[0], col[1]};
}

/// c = b_m N^2 [N m s/rad]: the motor's damping on the wheel.
double wheel_damping(const DriveModel &model) {
  const double N = model.params().motor.gear_ratio;
  return model.stepper()->damping * N * N;
}

/// The caster trailing for the direction of travel (sigma = 0 forward, pi in reverse).
double trailing(bool reverse) {
  return reverse ? kPi : 0;
}

/// The ringing of the heading mode in one run.
struct Ringing {
  double rate = 0;        // growth rate of delta_d's amplitude [1/s] (< 0: decays)
  double half_period = 0; // mean time between successive extrema [s]
  int amplitudes = 0;     // peak-to-peak amplitudes fitted
};

/// Runs the closed loop with |v_d| k_theta = `heading_gain` and fits the growth rate of delta_d's
/// ringing over [kFrom, kTo] (file comment).
Ringing heading_ringing(const DriveModel &model, bool reverse, double heading_gain) {
  const Reference ref =
      Reference::circle(CircleTpl<double>{0, kRadius, kRadius, kSpeed / kRadius, -kPi / 2}, reverse);
  ControllerSettingsTpl<double> cs;
  cs.outer = KanayamaGainsTpl<double>{1, 1, heading_gain / kSpeed}; // k_x, k_y, k_theta
  const StepperLoop loop(model, ref, cs, truth(), StepRateDrive(StepperPair(model), false));
  const ReferenceState r0 = ref.at(0);
  Vector7<double> q0 = Vector7<double>::Zero(); // on the reference, its heading off by kHeadingError
  q0[coord::PSI] = r0.psi - kHeadingError;
  q0[coord::SIGMA] = trailing(reverse);
  ReducedSimulatorTpl<double, StepperLoop> sim(
      model, loop, q0, wheel_rates_from_twist(model, Twist{r0.v, r0.omega}), 0.0, tight(1e-9));
  const double dt = 1e-3;
  const int n = int(std::lround(kTo / dt));
  std::vector<double> d(std::size_t(n) + 1, 0.0); // delta_d at k dt
  for (int k = 1; k <= n; ++k) {
    REQUIRE(sim.advance_to(k * dt));
    const Vector2<double> delta =
        sim.input().drive().motors().load_angle(sim.input().drive().theta_cmd(sim.time()), sim.q());
    d[std::size_t(k)] = 0.5 * (delta[0] - delta[1]);
  }
  // extrema: strictly above (below) the 10 samples before, at least as high (low) as the 10 after
  const int w = 10;
  std::vector<double> te, ye;
  for (int i = int(std::lround(kFrom / dt)); i + w <= n; ++i) {
    bool hi = true, lo = true;
    for (int j = i - w; j <= i + w; ++j) {
      if (j == i) continue;
      const double a = d[std::size_t(i)], b = d[std::size_t(j)];
      hi = hi && (j < i ? a > b : a >= b);
      lo = lo && (j < i ? a < b : a <= b);
    }
    if (!hi && !lo) continue;
    const double y0 = d[std::size_t(i - 1)], y1 = d[std::size_t(i)], y2 = d[std::size_t(i + 1)];
    const double x = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2); // the parabola's vertex, in samples
    te.push_back((i + x) * dt);
    ye.push_back(y1 - 0.25 * (y0 - y2) * x);
  }
  Ringing out;
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 1; i < te.size(); ++i) {
    const double t = 0.5 * (te[i] + te[i - 1]), y = std::log(0.5 * std::abs(ye[i] - ye[i - 1]));
    st += t;
    sy += y;
    stt += t * t;
    sty += t * y;
    ++out.amplitudes;
  }
  const double m = out.amplitudes;
  REQUIRE(m >= 2);
  out.rate = (m * sty - st * sy) / (m * stt - st * st);
  out.half_period = (te.back() - te.front()) / m;
  return out;
}

/// Where the growth rate crosses zero, by linear interpolation between two gains (g is linear in
/// k to first order: Re s = (k - bound) / 2).
double located_bound(double k1, double g1, double k2, double g2) {
  return k1 - g1 * (k2 - k1) / (g2 - g1);
}

/// The ringing frequency of the heading mode, sqrt(K cos delta_0 / J_dm) [rad/s]: K = N_r N^2 T_0
/// with T_0 = T_hold I_run / I_rated (docs/model.md section 13; at 7.5 rad/s the motors run far below
/// the voltage limit), and delta_0 the static load angle that holds the damping torque at the
/// wheel rate |v_d| / r: N T_0 sin delta_0 = b_m N^2 |v_d| / r (sin delta_0 = 0.13, so the
/// stiffness is 0.9 % below K).
double heading_frequency(const DriveModel &model, const ReducedInertia &H) {
  const Stepper &s = *model.stepper();
  const double N = model.params().motor.gear_ratio;
  const double T0 = s.holding_torque * s.run_current / s.rated_current;
  const double sin0 = s.damping * N * (kSpeed / model.r()) / T0;
  return std::sqrt(s.rotor_teeth * N * N * T0 * std::sqrt(1 - sin0 * sin0) / H.differential());
}

/// The default robot with its mass centre on the axle (a = 0) and the chassis's yaw inertia about
/// the axle kept (I_c + m_c a^2), so H is unchanged: the chassis's yaw coupling removed, the
/// caster's kept.
DriveParams centred_chassis() {
  DriveParams p;
  const double a = p.robot.geometry.com_offset;
  p.robot.inertia.chassis_yaw_inertia += p.robot.inertia.chassis_mass * a * a;
  p.robot.geometry.com_offset = 0;
  return p;
}

} // namespace

TEST_CASE("stepper loop, heading mode without yaw coupling: stable below |v_d| k_theta = b_m N^2 / (H11 - "
          "H12), forward and reverse alike",
          "[tracking][loop][stepper]") {
  // The default robot's bounds, from the library's H: the heading mode's b_m N^2 / (H11 - H12) is
  // 4.264 1/s (H11 - H12 = 1.1726e-3 kg m^2), the common mode's b_m N^2 / (H11 + H12) 3.635 1/s
  // (1.3754e-3); the figures are a sanity check of H, the assertions below use the computed values.
  const DriveModel robot;
  const ReducedInertia H0 = reduced_inertia(robot, 0.0);
  const double c = wheel_damping(robot);
  std::printf(
      "[tracking] reduced inertia at rest: H11 %.5g, H12 %.5g kg m^2; J_cm = H11 + H12 = %.5g, J_dm = "
      "H11 - H12 = %.5g; b_m N^2 / J_cm = %.4f 1/s (common mode), b_m N^2 / J_dm = %.4f 1/s (heading "
      "mode without coupling)\n",
      H0.h11, H0.h12, H0.common(), H0.differential(), c / H0.common(), c / H0.differential());
  CHECK(c / H0.differential() == Approx(4.264).epsilon(1e-3));
  CHECK(c / H0.common() == Approx(3.635).epsilon(1e-3));

  // The uncoupled robot: a = 0 and a massless caster (fork and caster wheel without mass or
  // inertia: docs/model.md section 7 allows it, S^T M S stays positive definite). a = 0 alone is not
  // enough: the caster's 25 g at the pivot and its swivel still couple the yaw to the speed, by
  // 0.01-0.07 1/s (the centred-chassis robot of the next test case). Without them the robot is
  // symmetric fore and aft, and a reverse run is the forward run mirrored (right and left wheels
  // swapped, every angle negated, delta_d the same), so the two agree to the integration error.
  DriveParams p;
  p.robot.geometry.com_offset = 0;
  p.robot.inertia.fork_mass = 0;
  p.robot.inertia.fork_yaw_inertia = 0;
  p.robot.inertia.caster_wheel_mass = 0;
  p.robot.inertia.caster_wheel_spin_inertia = 0;
  p.robot.inertia.caster_wheel_yaw_inertia = 0;
  const DriveModel model(p);
  // The tolerances (1/s). The first-order Re s = (k - bound) / 2 neglects the pull of the real
  // pole near -k (from the exact roots of s^3 + (c / J_dm) s^2 + w^2 s + k w^2: 0.0004-0.0007 1/s
  // at these gains) and the command's delay (the step rate is held over each period T = 1 ms, a
  // lag of T / 2: +0.002 1/s, from a Pade approximant of it); the fit scatters by 0.0001-0.0007
  // 1/s here (the detent's ripple, the offsets in the peaks; up to 0.003 at lower gains). 0.01 is
  // twice their sum; the predicted rates are +-0.337.
  const double tol_rate = 0.01;
  double g[2][2]; // [reverse][0.85, 1.15]
  double located[2];
  for (const bool reverse : {false, true}) {
    const ReducedInertia H = reduced_inertia(model, trailing(reverse));
    const double bound = c / H.differential(); // 4.491 1/s (J_dm 1.1134e-3: no m_c a^2, no caster)
    const double w = heading_frequency(model, H);
    const double f[2] = {0.85, 1.15};
    for (int i = 0; i < 2; ++i) {
      const Ringing r = heading_ringing(model, reverse, f[i] * bound);
      g[reverse][i] = r.rate;
      const double predicted = (f[i] * bound - bound) / 2;
      // the ringing's frequency: the heading mode's sqrt(K cos delta_0 / J_dm), not the common
      // mode's (sqrt(J_dm / J_cm) = 0.92 of it): within 0.5 %, for what the linear model leaves out
      // (the sine's softening at the ringing's amplitude A ~ 0.1 rad, A^2 / 16 < 0.1 %; the loop's
      // and the half-period delay's imaginary shifts, k c / (2 J_dm w) and k sin(w T / 2) / 2, 0.2 %
      // together; damping (rate / w)^2 / 2 < 1e-5)
      const double w_measured = kPi / r.half_period;
      std::printf(
          "[tracking] heading mode, no coupling, %s, |v_d| k_theta = %.2f b_m N^2 / J_dm = %.4f 1/s: "
          "ringing grows at %.4f 1/s (%d amplitudes at %.2f rad/s; sqrt(K cos delta_0 / J_dm) = %.2f), "
          "predicted (k - bound) / 2 = %.4f\n",
          reverse ? "reverse" : "forward", f[i], f[i] * bound, r.rate, r.amplitudes, w_measured, w,
          predicted);
      INFO((reverse ? "reverse" : "forward")
           << " at " << f[i] << " of the bound: measured " << r.rate << ", predicted " << predicted);
      CHECK(std::abs(r.rate - predicted) < tol_rate);
      CHECK(std::abs(w_measured / w - 1) < 0.005);
    }
    // the zero crossing, against the bound: the two rates' errors (< 0.003 each) over a slope of
    // 1/2 make < 0.012, plus the interpolation's curvature (the slope is 1/2 to 1 %)
    located[reverse] = located_bound(0.85 * bound, g[reverse][0], 1.15 * bound, g[reverse][1]);
    std::printf(
        "[tracking] heading mode, no coupling, %s: bound located at %.4f 1/s, b_m N^2 / (H11 - H12) = "
        "%.4f\n",
        reverse ? "reverse" : "forward", located[reverse], bound);
    CHECK(std::abs(located[reverse] - bound) < 0.02);
  }
  // forward and reverse: mirror images, the same to the integration error (rtol 1e-9: measured
  // 1e-7 1/s); any yaw coupling left would split them (the caster's alone: 0.03 1/s in a rate)
  std::printf(
      "[tracking] heading mode, no coupling: forward - reverse %.2g, %.2g 1/s (rates), %.2g 1/s (bounds)\n",
      g[0][0] - g[1][0], g[0][1] - g[1][1], located[0] - located[1]);
  for (int i = 0; i < 2; ++i) {
    INFO("forward " << g[0][i] << ", reverse " << g[1][i]);
    CHECK(std::abs(g[0][i] - g[1][i]) < 1e-5);
  }
  CHECK(std::abs(located[0] - located[1]) < 1e-5);
}

TEST_CASE("stepper loop, heading mode with the mass centre ahead of the axle: the bound rises forward and "
          "falls in reverse by 2 (r/l)^2 m_c a |v_d| / J_dm",
          "[tracking][loop][stepper]") {
  // The default robot (a = 2 cm) against the same robot with its mass centre on the axle and its
  // yaw inertia about the axle kept (centred_chassis(): H unchanged, so only the chassis's coupling
  // differs; the caster's is in both). Bounds located by linear interpolation between two gains
  // either side of each.
  const DriveModel robot, centred(centred_chassis());
  const ReducedInertia H = reduced_inertia(robot, 0.0);
  REQUIRE(reduced_inertia(centred, 0.0).differential() == Approx(H.differential()).epsilon(1e-12));
  const double c = wheel_damping(robot);
  const double bound0 = c / H.differential(); // 4.264 1/s
  const Params &rp = robot.params();
  const double rl = robot.r_over_l();
  const double shift = 2 * rl * rl * rp.inertia.chassis_mass * rp.geometry.com_offset * kSpeed /
                       H.differential();                             // Delta, 0.614 1/s
  const double fwd_pred = bound0 + shift, rev_pred = bound0 - shift; // 4.878, 3.650 1/s
  std::printf(
      "[tracking] heading mode: b_m N^2 / J_dm = %.4f 1/s, the chassis's yaw coupling 2 (r/l)^2 m_c a "
      "|v_d| / J_dm = %.4f 1/s at %.1f m/s: predicted bounds %.4f forward, %.4f reverse\n",
      bound0, shift, kSpeed, fwd_pred, rev_pred);

  // The default robot at |v_d| k_theta = 4.2, between the two bounds: forward decays, reverse grows.
  const double k_mid = 4.2, k_fwd_hi = 5.4, k_rev_lo = 3.0;
  const double fwd_mid = heading_ringing(robot, false, k_mid).rate;
  const double rev_mid = heading_ringing(robot, true, k_mid).rate;
  const double fwd_hi = heading_ringing(robot, false, k_fwd_hi).rate;
  const double rev_lo = heading_ringing(robot, true, k_rev_lo).rate;
  std::printf(
      "[tracking] heading mode, default robot: forward %.4f 1/s at %.1f, %.4f at %.1f; reverse %.4f at "
      "%.1f, %.4f at %.1f (predicted %.4f, %.4f, %.4f, %.4f)\n",
      fwd_mid, k_mid, fwd_hi, k_fwd_hi, rev_lo, k_rev_lo, rev_mid, k_mid, (k_mid - fwd_pred) / 2,
      (k_fwd_hi - fwd_pred) / 2, (k_rev_lo - rev_pred) / 2, (k_mid - rev_pred) / 2);
  CHECK(fwd_mid < -0.2); // forward: stable at 4.2 (predicted -0.34 1/s)
  CHECK(rev_mid > 0.2);  // reverse: unstable at 4.2 (predicted +0.28 1/s)
  CHECK(fwd_hi > 0.1);   // forward: unstable above its bound (predicted +0.26 1/s at 5.4)
  CHECK(rev_lo < -0.1);  // reverse: stable below its bound (predicted -0.33 1/s at 3.0)
  // against the first-order rates with the chassis's coupling alone: within 0.05 1/s, the
  // caster's own coupling (up to 0.07 1/s in the bound, half that in a rate: the centred robot
  // below) plus the 0.01 of the uncoupled test
  CHECK(std::abs(fwd_mid - (k_mid - fwd_pred) / 2) < 0.05);
  CHECK(std::abs(rev_mid - (k_mid - rev_pred) / 2) < 0.05);
  CHECK(std::abs(fwd_hi - (k_fwd_hi - fwd_pred) / 2) < 0.05);
  CHECK(std::abs(rev_lo - (k_rev_lo - rev_pred) / 2) < 0.05);
  const double fwd_bound = located_bound(k_mid, fwd_mid, k_fwd_hi, fwd_hi);
  const double rev_bound = located_bound(k_rev_lo, rev_lo, k_mid, rev_mid);

  // The centred robot: the caster's coupling alone, bracketed by 3.6 and 4.8.
  double centred_bound[2];
  for (const bool reverse : {false, true}) {
    const double lo = heading_ringing(centred, reverse, 3.6).rate,
                 hi = heading_ringing(centred, reverse, 4.8).rate;
    centred_bound[reverse] = located_bound(3.6, lo, 4.8, hi);
    std::printf(
        "[tracking] heading mode, mass centre on the axle (H unchanged), %s: %.4f 1/s at 3.6, %.4f at "
        "4.8: bound %.4f (b_m N^2 / J_dm = %.4f)\n",
        reverse ? "reverse" : "forward", lo, hi, centred_bound[reverse], bound0);
    // the caster's share: measured -0.012 forward, -0.068 reverse; 0.1 bounds it with the
    // location's 0.02
    CHECK(std::abs(centred_bound[reverse] - bound0) < 0.1);
  }
  std::printf("[tracking] heading mode, default robot: bound located at %.4f 1/s forward, %.4f reverse "
              "(predicted %.4f, %.4f; the shift from the centred robot %+.4f, %+.4f against %+.4f, %+.4f)\n",
              fwd_bound, rev_bound, fwd_pred, rev_pred, fwd_bound - centred_bound[0],
              rev_bound - centred_bound[1], shift, -shift);
  // reverse is less stable, and the split is the chassis's coupling
  CHECK(rev_bound < bound0 - 0.5 * shift);
  CHECK(fwd_bound > bound0 + 0.5 * shift);
  // the default robot's bounds against the prediction: within the caster's share (0.1, above)
  CHECK(std::abs(fwd_bound - fwd_pred) < 0.1);
  CHECK(std::abs(rev_bound - rev_pred) < 0.1);
  // the chassis's share alone, the default robot against the centred one: +-Delta to first order;
  // 0.02 for two located bounds (the uncoupled test locates one to 0.001, against its 0.02) and
  // the chassis's coupling's interaction with the caster's, second order (Delta times the
  // caster's share over the bound, 0.614 0.068 / 4.26 = 0.01 at most)
  CHECK(std::abs((fwd_bound - centred_bound[0]) - shift) < 0.02);
  CHECK(std::abs((rev_bound - centred_bound[1]) + shift) < 0.02);
}
