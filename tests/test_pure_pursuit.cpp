// Pure pursuit (docs/model.md section 14; include/ricimaf/tracking/pure_pursuit.hpp), the outer loop
// added as docs/extending.md's worked example: the law at a pose against the chord geometry worked
// out by hand, the closed loop on a circle (forwards and reversing) converging onto the circle
// itself, and the tracking file's `outer: pure_pursuit` with its gain and messages.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <variant>

#include <ricimaf/io/tracking_yaml.hpp>
#include <ricimaf/ricimaf.hpp>

#include "tracking_support.hpp"

using namespace ricimaf;
using namespace ricimaf::tracking;

namespace {

const double kPi = 3.14159265358979323846;

/// The curvature pure pursuit asks of a robot on the circle of radius Rp, concentric with the
/// reference circle of radius R, heading along it: the closest point is the radial projection,
/// the goal the point of the circle R at the chord L from it, at the angle phi = 2 asin(L / 2R)
/// further on; in the robot frame it is R sin(phi) ahead and Rp - R cos(phi) to the inside, and
/// the curvature asked is 2 g_y / L^2.
double curvature_by_hand(double Rp, double R, double L) {
  const double phi = 2 * std::asin(L / (2 * R));
  return 2 * (Rp - R * std::cos(phi)) / (L * L);
}

template <typename S>
TwistTpl<S> law_at(const ReferenceTpl<S> &ref, S t, const PoseTpl<S> &pose, S L) {
  ControllerSettingsTpl<S> cs;
  cs.outer = PurePursuitTpl<S>{L};
  TrackingControllerTpl<S> ctl(ModelTpl<S>(), cs);
  return ctl.update(ref, t, pose).twist;
}

using ricimaf_test::tight;
using ricimaf_test::truth;

} // namespace

TEST_CASE("pure pursuit at a pose: v_d of the closest point and the curvature of the chord",
          "[tracking][pure_pursuit]") {
  // Circle R = 1 m at W = 0.3 rad/s about the origin. The robot at the angle a = 0.65 rad (the
  // reference is at 0.6 at t = 2 s: pure pursuit ignores the timing) on the circle of radius Rp,
  // heading along it; L_d = 0.2 m.
  const double R = 1, W = 0.3, L = 0.2, a = 0.65;
  for (const bool reverse : {false, true}) {
    const Reference ref = Reference::circle(CircleTpl<double>{0, 0, R, W, 0}, reverse);
    for (const double Rp : {1.0, 1.1, 0.93}) {
      // reversing, the robot faces backwards: heading a + pi/2 + pi
      const Pose pose{Rp * std::cos(a), Rp * std::sin(a), a + kPi / 2 + (reverse ? kPi : 0)};
      const Twist tw = law_at(ref, 2.0, pose, L);
      const double v = reverse ? -R * W : R * W;
      INFO("reverse " << reverse << ", R' = " << Rp << ": v_c " << tw.u << ", omega_c " << tw.omega);
      CHECK(tw.u == Approx(v).epsilon(1e-12));
      // omega_c = |v_c| times that curvature in either direction (reversing, the robot runs the same
      // circle the same way round, its heading turned: omega_c keeps its sign, v_c changes it)
      CHECK(tw.omega / std::abs(tw.u) == Approx(curvature_by_hand(Rp, R, L)).epsilon(1e-9));
      if (Rp == 1.0) CHECK(tw.omega == Approx(W).epsilon(1e-9)); // on the circle: its own curvature
    }
  }
  // in float (the firmware's scalar): the same to float rounding (1e-7 of positions of size 1,
  // divided by L^2 / 2 = 0.02 gives 1e-5 relative)
  const Referencef reff = Referencef::circle(CircleTpl<float>{0, 0, 1, 0.3f, 0});
  const Posef posef{1.1f * std::cos(0.65f), 1.1f * std::sin(0.65f), 0.65f + float(kPi) / 2};
  const TwistTpl<float> twf = law_at(reff, 2.0f, posef, 0.2f);
  CHECK(double(twf.omega / twf.u) == Approx(curvature_by_hand(1.1, 1, 0.2)).epsilon(1e-4));
}

TEST_CASE("pure pursuit on a circle converges onto the circle itself, forwards and reversing",
          "[tracking][pure_pursuit][loop]") {
  // Circle R = 1 m at 0.3 rad/s (v_d = 0.3 m/s), L_d = 0.2 m, the computed-torque drive (k_v = 200
  // 1/s), perfect model and sensing, rk at rtol 1e-10. The robot starts 5 cm outside the circle,
  // 0.1 rad off its tangent. Linearised, the cross-track error decays at |v_d| / L_d = 1.5 1/s with
  // the period 2 pi / 1.5 s (pure_pursuit.hpp): after 30 s the initial 5 cm is down to e^{-45}, 1e-21 m.
  // What remains is the integration error, at most rtol 1e-10 of positions of size 1 m, which the
  // loop damps at 1.5 1/s instead of summing (measured: 1.2e-14 m, forwards and reversing). The
  // bound 1e-9 m is ten times rtol, and 67000 times below the 6.7e-5 m = L_d^4 / (24 R^3) at which
  // the loop would settle with the goal at the arc length L_d instead of the chord (near the
  // circle, not on it; made to fail so, with goal_time() returning tau_C + L_d / |v_d|).
  const Model model;
  const double R = 1, W = 0.3, L = 0.2;
  for (const bool reverse : {false, true}) {
    const Reference ref = Reference::circle(CircleTpl<double>{0, 0, R, W, 0}, reverse);
    ControllerSettingsTpl<double> cs;
    cs.outer = PurePursuitTpl<double>{L};
    Vector7<double> q0 = Vector7<double>::Zero();
    q0[coord::X] = R + 0.05;
    q0[coord::PSI] = kPi / 2 + 0.1 + (reverse ? kPi : 0);
    q0[coord::SIGMA] = reverse ? kPi : 0; // the caster trailing for the direction of travel
    const double v = reverse ? -R * W : R * W;
    const TorqueLoop loop(model, ref, cs, truth(), ComputedTorqueDrive(200.0));
    ReducedSimulatorTpl<double, TorqueLoop> sim(model, loop, q0, wheel_rates_from_twist(model, Twist{v, W}),
                                                0.0, tight(1e-10));
    double radial[3], phase[3];
    const double times[3] = {2.0, 25.0, 30.0};
    for (int i = 0; i < 3; ++i) {
      REQUIRE(sim.advance_to(times[i]));
      const Vector7<double> q = sim.q();
      radial[i] = std::hypot(q[coord::X], q[coord::Y]) - R;
      phase[i] = std::remainder(std::atan2(q[coord::Y], q[coord::X]) - W * times[i], 2 * kPi);
    }
    std::printf(
        "[pure_pursuit] %s: radial error %.3g m at 2 s, %.3g m at 25 s, %.3g m at 30 s; phase against "
        "the reference's point %.6f rad at 25 s, %.6f rad at 30 s\n",
        reverse ? "reverse" : "forward", radial[0], radial[1], radial[2], phase[1], phase[2]);
    INFO((reverse ? "reverse" : "forward")
         << ": radial errors " << radial[0] << ", " << radial[1] << ", " << radial[2]);
    CHECK(std::abs(radial[0]) > 1e-3); // not there at once: the test sees the convergence
    CHECK(std::abs(radial[2]) < 1e-9); // onto the circle itself
    // It follows the path, not its timing: the robot keeps whatever phase the convergence left it
    // (it runs at v_d of the closest point: the same angular rate W), which is not the reference's.
    CHECK(std::abs(phase[2] - phase[1]) < 1e-9);
    CHECK(std::abs(phase[2]) > 1e-3);
  }
}

TEST_CASE("tracking file: outer pure_pursuit with gains {distance: L}", "[tracking][pure_pursuit][io]") {
  const std::string head = "duration: 1.0\noutput_step: 0.01\n"
                           "reference: {kind: circle, size: 1.0, rate: 0.3}\n"
                           "drive: {kind: torque}\n";
  const auto parse = [&](const std::string &controller) {
    return io::parse_tracking(head + "controller:\n" + controller, "pp.yaml");
  };
  const io::Tracking t = parse("  outer: pure_pursuit\n  gains: {distance: 0.3}\n");
  REQUIRE(std::holds_alternative<PurePursuitTpl<double>>(t.controller.outer));
  CHECK(std::get<PurePursuitTpl<double>>(t.controller.outer).distance == 0.3);
  CHECK(std::string(choice_name(t.controller.outer)) == "pure_pursuit");
  // without gains: the default of docs/files.md's table (0.2 m)
  CHECK(std::get<PurePursuitTpl<double>>(parse("  outer: pure_pursuit\n").controller.outer).distance == 0.2);
  const auto error_of = [&](const std::string &controller) {
    try {
      parse(controller);
    } catch (const io::InputError &e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(error_of("  outer: pure_pursuit\n  gains: {k: 5.0}\n") ==
        "pp.yaml:7:11: unknown key controller.gains.k for controller.outer pure_pursuit; its gains are "
        "distance");
  CHECK(error_of("  outer: pure_pursuit\n  gains: {distance: 0}\n") ==
        "pp.yaml:7:21: controller.gains.distance = 0 is out of range; allowed: a finite number > 0 (m; the "
        "goal's distance from the closest path point)");
  CHECK(error_of("  outer: pursuit\n") == "pp.yaml:6:10: controller.outer = pursuit is not allowed; allowed: "
                                          "kanayama | lookahead | pure_pursuit");
}
