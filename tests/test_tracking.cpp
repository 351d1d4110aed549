// The pieces of the closed-loop tracking of docs/model.md section 14 (include/ricimaf/tracking/), one at
// a time, float and double: the references against their geometric properties (on the curve,
// moving along the heading at v_d, turning at omega_d, by central differences), the tracking errors
// and the outer loops against values worked out by hand, the look-ahead law against the point's
// velocity it must produce, the limits against the bounds they promise, the computed torque
// against the forward dynamics, the odometry against the exact arc and its quantisation bound.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <ricimaf/ricimaf.hpp>

using namespace ricimaf;
using namespace ricimaf::tracking;

namespace {

const double kPi = 3.14159265358979323846;

template <typename S>
double eps() {
  return double(std::numeric_limits<S>::epsilon());
}

/// Central difference of the reference's members at t.
struct Derivatives {
  double x, y, psi, v, omega;
};
template <typename S>
Derivatives central(const ReferenceTpl<S> &ref, double t, double h) {
  const ReferenceStateTpl<S> a = ref.at(S(t - h)), b = ref.at(S(t + h));
  const double d = 2 * h;
  return {(double(b.x) - double(a.x)) / d, (double(b.y) - double(a.y)) / d,
          (double(b.psi) - double(a.psi)) / d, (double(b.v) - double(a.v)) / d,
          (double(b.omega) - double(a.omega)) / d};
}

/// The checks every reference must pass at t: it moves along its heading at v_d (the
/// nonholonomic condition pdot = v_d (cos psi_d, sin psi_d)), turns at omega_d, and its v_d and
/// omega_d change at vdot_d and omegadot_d. `tol` bounds the central differences' error.
template <typename S>
void check_consistent(const ReferenceTpl<S> &ref, double t, double h, double tol) {
  const ReferenceStateTpl<S> r = ref.at(S(t));
  const Derivatives d = central(ref, t, h);
  INFO("t = " << t << ", psi_d = " << r.psi << ", v_d = " << r.v);
  CHECK(std::abs(d.x - double(r.v) * std::cos(double(r.psi))) <= tol);
  CHECK(std::abs(d.y - double(r.v) * std::sin(double(r.psi))) <= tol);
  CHECK(std::abs(d.psi - double(r.omega)) <= tol);
  CHECK(std::abs(d.v - double(r.vdot)) <= tol);
  CHECK(std::abs(d.omega - double(r.omegadot)) <= tol);
}

} // namespace

TEMPLATE_TEST_CASE("circle: on the circle, tangent heading, moving at R |W| and turning at W", "[tracking]",
                   float, double) {
  using S = TestType;
  // Central differences with h = 3e-2 s (float) / 1e-4 s (double): the truncation h^2/6 |f'''| with
  // |f'''| <= R |W|^3 = 0.073 is 1.1e-5 / 1.2e-10; the rounding of values of size up to 8 (psi_d at
  // t = 15 s) over 2h, 8 eps / h, is 3.2e-5 / 1.8e-11. The tolerances take 3x the sum.
  const double h = sizeof(S) == 4 ? 3e-2 : 1e-4;
  const double tol = 3 * (h * h / 6 * 0.073 + 8 * eps<S>() / h);
  for (const double W : {0.45, -0.45}) {
    for (const bool reverse : {false, true}) {
      const CircleTpl<S> c{S(0.2), S(-0.1), S(0.8), S(W), S(0.3)};
      const ReferenceTpl<S> ref = ReferenceTpl<S>::circle(c, reverse);
      for (double t = 0; t < 15; t += 1.3) {
        const ReferenceStateTpl<S> r = ref.at(S(t));
        const double dx = double(r.x) - 0.2, dy = double(r.y) + 0.1;
        INFO("W = " << W << ", reverse " << reverse << ", t = " << t);
        // |p - c| = R to the rounding of cos, sin and the sums (a few ulps of 1)
        CHECK(std::abs(std::hypot(dx, dy) - 0.8) <= 8 * eps<S>());
        // the heading is perpendicular to the radius, and the robot moves at |v_d| = R |W|,
        // backwards when reversing
        // (psi_d = s + pi/2 carries the roundings of s and of the sum, ~6 ulps of 8 rad: 16 eps)
        CHECK(std::abs(dx * std::cos(double(r.psi)) + dy * std::sin(double(r.psi))) <= 16 * 8 * eps<S>());
        CHECK(double(r.v) == Approx(reverse ? -0.8 * std::abs(W) : 0.8 * std::abs(W)));
        CHECK(double(r.omega) == Approx(W));
        check_consistent(ref, t, h, tol);
      }
    }
  }
  // Counter-clockwise (W > 0) at start phase 0: at (c_x + R, c_y) heading +y, i.e. psi = pi/2.
  const ReferenceStateTpl<S> r0 =
      ReferenceTpl<S>::circle(CircleTpl<S>{S(0), S(0), S(1), S(0.3), S(0)}).at(S(0));
  CHECK(double(r0.psi) == Approx(kPi / 2));
  CHECK(double(r0.x) == Approx(1.0));
}

TEMPLATE_TEST_CASE("lemniscate of Gerono: on the curve, consistent derivatives, continuous heading",
                   "[tracking]", float, double) {
  using S = TestType;
  // v_d >= a |W| sqrt(7/16) (cos^2 s + cos^2 2s is smallest, 7/16, at cos^2 s = 3/8), so none of
  // the members divides by a small number; the largest third derivative of those checked is
  // omega_d''' = 112 rad/s^4 for a = 1.2 m, |W| = 0.7 (x''' 0.45, y''' 1.7, psi''' 22, v''' 7.2;
  // measured by third differences on a 2e5-point grid over a period). h = 3e-3 / 1e-4 s gives a
  // truncation h^2/6 * 120 of 1.8e-4 / 2e-7 and a rounding of values up to 8 (|psi_d|), 8 eps / h,
  // of 3.2e-4 / 1.8e-11. 3x the sum.
  const double h = sizeof(S) == 4 ? 3e-3 : 1e-4;
  const double tol = 3 * (h * h / 6 * 120 + 8 * eps<S>() / h);
  const double a = 1.2, cx = 0.3, cy = -0.4;
  for (const double W : {0.7, -0.7}) {
    for (const bool reverse : {false, true}) {
      const ReferenceTpl<S> ref =
          ReferenceTpl<S>::lemniscate(LemniscateTpl<S>{S(cx), S(cy), S(a), S(W)}, reverse);
      double psi_prev = double(ref.at(S(0)).psi);
      double v_min = 1e9;
      const double period = 2 * kPi / std::abs(W);
      for (double t = 0; t < 2 * period; t += 0.01) {
        const ReferenceStateTpl<S> r = ref.at(S(t));
        const double x = double(r.x) - cx, y = double(r.y) - cy;
        INFO("W = " << W << ", reverse " << reverse << ", t = " << t);
        // the implicit equation of the lemniscate of Gerono, x^4 = a^2 (x^2 - y^2)
        CHECK(std::abs(x * x * x * x - a * a * (x * x - y * y)) <= 16 * eps<S>() * a * a * a * a);
        // continuous heading: 0.01 s moves psi by |omega| 0.01 <= 0.05 rad; a 2 pi jump would show
        CHECK(std::abs(double(r.psi) - psi_prev) < 0.1);
        psi_prev = double(r.psi);
        v_min = std::min(v_min, std::abs(double(r.v)));
        CHECK((double(r.v) < 0) == reverse);
      }
      CHECK(v_min >= a * std::abs(W) * std::sqrt(7.0 / 16.0) * (1 - 1e-3));
      for (double t = 0.05; t < period; t += 0.37)
        check_consistent(ref, t, h, tol);
      // at t = 0 the curve leaves its centre along sign(W) (1, 1): psi_d is pi/4 (or that plus pi)
      const ReferenceStateTpl<S> r0 = ref.at(S(0));
      const double dir = (W > 0) != reverse ? 1.0 : -1.0; // where the heading points
      CHECK(std::abs(std::cos(double(r0.psi)) - dir * std::sqrt(0.5)) <= 8 * eps<S>());
      CHECK(std::abs(std::sin(double(r0.psi)) - dir * std::sqrt(0.5)) <= 8 * eps<S>());
    }
  }
}

TEST_CASE("reverse: the same path, heading turned by pi, v_d and vdot_d negated", "[tracking]") {
  const LemniscateTpl<double> l{0.1, 0.2, 0.9, 0.4};
  const Reference fwd = Reference::lemniscate(l), back = Reference::lemniscate(l, true);
  for (double t = 0; t < 20; t += 0.7) {
    const ReferenceState f = fwd.at(t), b = back.at(t);
    CHECK(b.x == f.x);
    CHECK(b.y == f.y);
    CHECK(b.psi - f.psi == Approx(kPi));
    CHECK(b.v == -f.v);
    CHECK(b.vdot == -f.vdot);
    CHECK(b.omega == f.omega);
    CHECK(b.omegadot == f.omegadot);
  }
}

TEST_CASE("samples: linear between rows, the slopes as vdot and omegadot, the end rows held", "[tracking]") {
  const std::vector<ReferenceSample> rows = {
      {0.0, 0.0, 0.0, 0.1, 0.2, 0.0}, {1.0, 0.2, 0.1, 0.3, 0.4, 0.5}, {3.0, 0.6, 0.5, 0.4, 0.0, -0.5}};
  const Reference ref = Reference::samples(rows.data(), int(rows.size()));
  for (const ReferenceSample &row : rows) { // exactly the rows at their times
    const ReferenceState r = ref.at(row.t);
    CHECK(r.x == row.x);
    CHECK(r.psi == row.psi);
    CHECK(r.omega == row.omega);
  }
  const ReferenceState m = ref.at(2.0); // halfway between rows 1 and 2
  CHECK(m.x == Approx(0.4));
  CHECK(m.y == Approx(0.3));
  CHECK(m.psi == Approx(0.35));
  CHECK(m.v == Approx(0.2));
  CHECK(m.vdot == Approx(-0.2)); // (0 - 0.4) / 2
  CHECK(m.omegadot == Approx(-0.5));
  CHECK(ref.at(1.0).vdot == Approx(-0.2)); // at a row: the segment that starts there
  CHECK(ref.at(0.5).vdot == Approx(0.2));
  for (const double t : {-1.0, 5.0}) { // held, no slope
    const ReferenceState r = ref.at(t);
    const ReferenceSample &end = t < 0 ? rows.front() : rows.back();
    CHECK(r.x == end.x);
    CHECK(r.v == end.v);
    CHECK(r.vdot == 0.0);
    CHECK(r.omegadot == 0.0);
  }
  const Reference back = Reference::samples(rows.data(), int(rows.size()), true);
  CHECK(back.at(2.0).v == Approx(-0.2));
  CHECK(back.at(2.0).psi == Approx(0.35 + kPi));
}

TEMPLATE_TEST_CASE("tracking errors in the robot frame, e_psi wrapped to (-pi, pi]", "[tracking]", float,
                   double) {
  using S = TestType;
  // The robot at (1, 1) heading +y (psi = pi/2), the reference at (2, 3): 2 m ahead, 1 m to the
  // right (e_y = -1).
  ReferenceStateTpl<S> ref;
  ref.x = S(2);
  ref.y = S(3);
  ref.psi = S(kPi / 2 + 0.3);
  const PoseTpl<S> pose{S(1), S(1), S(kPi / 2)};
  const TrackingErrorTpl<S> e = tracking_error(ref, pose);
  CHECK(double(e.x) == Approx(2.0).margin(8 * eps<S>()));
  CHECK(double(e.y) == Approx(-1.0).margin(8 * eps<S>()));
  CHECK(double(e.psi) == Approx(0.3).margin(8 * eps<S>()));
  // psi_d - psi = 4 pi + 0.1 and -2 pi - 0.1 wrap to +-0.1; exactly pi (or -pi) is +pi
  ref.psi = S(kPi / 2 + 4 * kPi + 0.1);
  CHECK(double(tracking_error(ref, pose).psi) == Approx(0.1).margin(64 * eps<S>()));
  ref.psi = S(kPi / 2 - 2 * kPi - 0.1);
  CHECK(double(tracking_error(ref, pose).psi) == Approx(-0.1).margin(64 * eps<S>()));
  // +-pi rounded to S: the double nearest pi is below pi, so it stays (+pi), and so is -pi's
  // wrap; float(pi) is above pi, so its wrap is just above -pi. Either way |e_psi| = pi.
  for (const double a : {kPi, -kPi}) {
    const double w = double(wrap_to_half_open(S(a)));
    CHECK(std::abs(w) == Approx(kPi));
    if (sizeof(S) == 8) CHECK(w > 0);
  }
}

TEST_CASE("Kanayama's law: values worked out by hand, forward and reversing", "[tracking]") {
  // v_c = v_d cos e_psi + k_x e_x, omega_c = omega_d + v_d k_y e_y + |v_d| k_theta sin e_psi with
  // v_d = +-0.5, omega_d = 0.2, e = (0.1, -0.05, 0.3), gains (2, 3, 4); evaluated separately (python).
  ReferenceState ref;
  ref.v = 0.5;
  ref.omega = 0.2;
  TrackingErrorTpl<double> e;
  e.x = 0.1;
  e.y = -0.05;
  e.psi = 0.3;
  const KanayamaGainsTpl<double> g{2, 3, 4};
  const Twist fwd = kanayama(ref, e, g);
  CHECK(fwd.u == Approx(0.6776682445628031).epsilon(1e-14));
  CHECK(fwd.omega == Approx(0.7160404133226791).epsilon(1e-14));
  // reversing: the k_y term changes sign with v_d, the k_theta term keeps it (|v_d|)
  ref.v = -0.5;
  const Twist back = kanayama(ref, e, g);
  CHECK(back.u == Approx(-0.277668244562803).epsilon(1e-14));
  CHECK(back.omega == Approx(0.8660404133226791).epsilon(1e-14));
}

TEMPLATE_TEST_CASE("look-ahead law: the point P moves at pdot_Pd + k (p_Pd - p_P)", "[tracking]", float,
                   double) {
  using S = TestType;
  // The twist the law returns, put through the point's own kinematics pdot_P = v (cos psi, sin
  // psi) + L_p omega (-sin psi, cos psi) (written out here, not the code's A(psi)), must give the
  // rate the law asks for. Both sides are sums of terms of size <= 2 (m/s): 64 eps of that.
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> d(-1, 1);
  for (int i = 0; i < 200; ++i) {
    ReferenceStateTpl<S> ref;
    ref.x = S(d(gen));
    ref.y = S(d(gen));
    ref.psi = S(4 * d(gen));
    ref.v = S(0.5 * d(gen));
    ref.omega = S(d(gen));
    const PoseTpl<S> pose{S(d(gen)), S(d(gen)), S(4 * d(gen))};
    const LookaheadGainsTpl<S> g{S(d(gen) > 0 ? 0.08 : -0.05), S(3)};
    const TwistTpl<S> tw = lookahead(ref, pose, g);
    const double L = double(g.distance), c = std::cos(double(pose.psi)), s = std::sin(double(pose.psi));
    const double cd = std::cos(double(ref.psi)), sd = std::sin(double(ref.psi));
    const double px = double(pose.x) + L * c, py = double(pose.y) + L * s;
    const double pdx = double(ref.x) + L * cd, pdy = double(ref.y) + L * sd;
    const double want_x = double(ref.v) * cd - L * double(ref.omega) * sd + 3 * (pdx - px);
    const double want_y = double(ref.v) * sd + L * double(ref.omega) * cd + 3 * (pdy - py);
    const double got_x = double(tw.u) * c - L * double(tw.omega) * s;
    const double got_y = double(tw.u) * s + L * double(tw.omega) * c;
    const double scale = 2 + std::abs(double(tw.u)) + std::abs(L * double(tw.omega));
    CHECK(std::abs(got_x - want_x) <= 64 * eps<S>() * scale);
    CHECK(std::abs(got_y - want_y) <= 64 * eps<S>() * scale);
  }
}

TEST_CASE(
    "limits: the rate limit keeps the wheel-rate ratio, the acceleration limit the direction of the change",
    "[tracking]") {
  const double T = 1e-3;
  WheelLimitsTpl<double> lim;
  lim.max_rate = 25;
  // Only the rate limit binds: (30, 15) -> (25, 12.5), ratio 2 both before and after.
  LimitedRatesTpl<double> out =
      limit_wheel_rates(Vector2<double>(30, 15), Vector2<double>(24.995, 12.5), T, lim);
  CHECK(out.eta[0] == Approx(25));
  CHECK(out.eta[1] == Approx(12.5));
  CHECK(out.eta[0] / out.eta[1] == Approx(30.0 / 15.0));
  CHECK(out.rate_scale == Approx(25.0 / 30.0));
  CHECK(out.accel_scale == 1.0);
  CHECK(out.active());
  // Only the acceleration limit binds: from (10, 10) towards (12, 11) at alpha T = 0.1: the change
  // (2, 1) scaled by 0.05 to (0.1, 0.05), its direction kept.
  lim.max_rate = std::numeric_limits<double>::infinity();
  lim.max_accel = 100;
  out = limit_wheel_rates(Vector2<double>(12, 11), Vector2<double>(10, 10), T, lim);
  CHECK(out.eta[0] == Approx(10.1));
  CHECK(out.eta[1] == Approx(10.05));
  CHECK(out.accel_scale == Approx(0.05));
  // Both bind, the case where the opposite order (the acceleration step first, then the rate scale)
  // breaks the acceleration limit: from (25, 25) at eta_max 25 towards (125, -75). By hand:
  // the opposite order: (25, 25) + 0.001 (100, -100) = (25.1, 24.9), times 25 / 25.1: (25, 24.8008),
  // a change of 0.199 > alpha T = 0.1 on the left wheel. The order used: the target
  // (125, -75) * 25/125 = (25, -15), then (25, 25) + (0.1 / 40) (0, -40) = (25, 24.9).
  lim.max_rate = 25;
  out = limit_wheel_rates(Vector2<double>(125, -75), Vector2<double>(25, 25), T, lim);
  CHECK(out.eta[0] == Approx(25));
  CHECK(out.eta[1] == Approx(24.9));
  const double model_order_left = 24.9 * 25 / 25.1;
  CHECK(25 - model_order_left > 0.1 * 1.9); // the opposite order would have moved it by 0.199
}

TEST_CASE("limits: never above the wheel-rate or the acceleration limit (random commands)", "[tracking]") {
  // From any previous command inside the box |eta_i| <= eta_max, towards any command: the result
  // is inside the box and within alpha T of the previous command. Rounding: s_v eta_c and the
  // convex combination eta_prev + s_a (target - eta_prev) carry a few roundings of |eta| <= 100:
  // 4 eps 100 of slack.
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> d(-1, 1);
  const double T = 1e-3, slack = 4 * eps<double>() * 100;
  WheelLimitsTpl<double> lim;
  lim.max_rate = 25;
  lim.max_accel = 300;
  int rate_only = 0;
  for (int i = 0; i < 100000; ++i) {
    const Vector2<double> prev(25 * d(gen), 25 * d(gen));
    const double spread = i % 2 ? 0.5 : 100; // small changes (acceleration free) and large ones
    const Vector2<double> cmd = prev + Vector2<double>(spread * d(gen), spread * d(gen));
    const LimitedRatesTpl<double> out = limit_wheel_rates(cmd, prev, T, lim);
    REQUIRE(std::abs(out.eta[0]) <= lim.max_rate + slack);
    REQUIRE(std::abs(out.eta[1]) <= lim.max_rate + slack);
    REQUIRE(std::abs(out.eta[0] - prev[0]) <= lim.max_accel * T + slack);
    REQUIRE(std::abs(out.eta[1] - prev[1]) <= lim.max_accel * T + slack);
    if (out.rate_scale < 1 && out.accel_scale == 1) { // the curvature kept: the same wheel-rate ratio
      ++rate_only;
      REQUIRE(std::abs(out.eta[0] * cmd[1] - out.eta[1] * cmd[0]) <= slack * 100);
    }
  }
  CHECK(rate_only > 100); // the case occurred
}

TEST_CASE("computed torque: with the same model, the wheels accelerate at etadot_ff + k_v (eta_c - eta)",
          "[tracking]") {
  // tau comes from the inverse dynamics; the forward reduced dynamics at that tau must give back the
  // commanded acceleration: two routes through the dynamics (tested against each other to 1e-11
  // of max(1, |etadot|) in test_dynamics).
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> d(-1, 1);
  for (const Params &p : {Params{}, [] {
                            Params q;
                            q.friction.axle_viscous = 2e-3;
                            q.friction.swivel_viscous = 1e-4;
                            q.motor.gear_ratio = 3;
                            return q;
                          }()}) {
    const Model model(p);
    for (int i = 0; i < 500; ++i) {
      const double sigma = 4 * d(gen);
      const Vector2<double> eta(20 * d(gen), 20 * d(gen)), eta_c(20 * d(gen), 20 * d(gen)),
          ff(50 * d(gen), 50 * d(gen));
      const double kv = 50;
      const Vector2<double> tau = computed_torque(model, sigma, eta, eta_c, ff, kv);
      const Vector2<double> want = ff + kv * (eta_c - eta);
      const Vector2<double> got = reduced_dynamics(model, sigma, eta, tau);
      CHECK((got - want).cwiseAbs().maxCoeff() <= 1e-11 * std::max(1.0, want.cwiseAbs().maxCoeff()));
    }
  }
}

TEMPLATE_TEST_CASE("odometry with exact angles: the exact arc of a constant twist, however it is split",
                   "[tracking]", float, double) {
  using S = TestType;
  // The wheels turn at constant rates (a circle of radius 0.4 m, or straight): readings every
  // period. The exact pose after the total angles is one arc (integrate_arc in double). The heading
  // is (r/l) times the angle difference of the readings, one rounding of |psi| <= 2: 8 eps; the
  // position sums 100 exact chords (Kahan), each with ~10 roundings of its 1-cm length, and carries
  // the heading's error over the 1 m path: 16 eps per unit of path plus 8 eps (1 m).
  const ModelTpl<S> model;
  const Model md;
  for (const double ratio : {1.0, 5.0 / 3.0, -1.0}) {
    WheelOdometryTpl<S> odo(model, 0);
    const Pose start{0.3, -0.2, 0.7};
    odo.reset(PoseTpl<S>{S(start.x), S(start.y), S(start.psi)}, S(1.5), S(-2));
    const double dr = 0.25, dl = dr / ratio; // per period [rad]
    for (int k = 1; k <= 100; ++k)
      odo.update_angles(S(1.5 + k * dr), S(-2 + k * dl));
    const Pose want = integrate_arc(start, twist_from_wheel_rates(md, 100 * dr, 100 * dl), 1.0);
    const PoseTpl<S> got = odo.pose();
    INFO("ratio " << ratio);
    CHECK(std::abs(std::remainder(double(got.psi) - want.psi, 2 * kPi)) <= 32 * eps<S>());
    CHECK(std::abs(double(got.x) - want.x) <= 32 * eps<S>() * 2);
    CHECK(std::abs(double(got.y) - want.y) <= 32 * eps<S>() * 2);
  }
}

TEST_CASE("odometry with encoder counts: whole counts, the heading within (r/l) k of the truth",
          "[tracking]") {
  // Random wheel-angle paths read through a 1024-count encoder: each reading is floor(theta / k)
  // counts, off the true angle by [0, k), so the heading (r/l) (n_r - n_l) k is within (r/l) k of
  // (r/l)(theta_r - theta_l) plus the start's own quantisation: the holonomic relation of docs/model.md
  // section 9 item 17 makes that the whole heading error, at every period, whatever the path.
  const Model model;
  WheelOdometry odo(model, 1024);
  const double k = odo.rad_per_count();
  CHECK(k == Approx(2 * kPi / 1024));
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> d(-1, 1);
  double tr = 0.123, tl = -0.456;
  odo.reset(Pose{0, 0, 0.25}, tr, tl);
  const double psi0 = 0.25 - model.r_over_l() * (tr - tl);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    tr += 0.02 * d(gen) + 0.01;
    tl += 0.02 * d(gen) + 0.008;
    const Vector2<double> inc = odo.update_angles(tr, tl);
    // whole counts
    CHECK(std::abs(inc[0] / k - std::round(inc[0] / k)) < 1e-9);
    const double truth = psi0 + model.r_over_l() * (tr - tl);
    const double err = std::abs(std::remainder(odo.heading() - truth, 2 * kPi));
    worst = std::max(worst, err);
  }
  // two readings (now, and at the reset) of two wheels, each off by < k: < 2 (r/l) k in all
  CHECK(worst < 2 * model.r_over_l() * k);
  CHECK(worst > 0.3 * model.r_over_l() * k); // and it is the quantisation that shows, not zero
}

TEST_CASE("caster tracking settles where the swivel rate vanishes", "[tracking]") {
  // Driving forward the caster trails (sigma -> 0); in a steady left turn at (u, omega) it settles
  // where caster_swivel_rate = 0: (-u sin s + p omega cos s) / d = omega, solved here by bisection.
  const Model model;
  for (const Twist tw : {Twist{0.3, 0.0}, Twist{0.3, 0.8}, Twist{0.2, -1.5}}) {
    CasterTracker ct(1e-3);
    ct.reset(1.0);
    for (int k = 0; k < 5000; ++k) // 5 s: the swivel equation contracts at u / d = 10-15 1/s
      ct.update(model, tw);
    double lo = -1.5, hi = 1.5;
    const auto f = [&](double s) { return caster_swivel_rate(model, s, tw); };
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      ((f(lo) < 0) == (f(mid) < 0) ? lo : hi) = mid;
    }
    INFO("u = " << tw.u << ", omega = " << tw.omega);
    CHECK(ct.angle() == Approx(0.5 * (lo + hi)).margin(1e-9));
  }
}
