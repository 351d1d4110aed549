// The closed loop of docs/model.md section 14 with the IDA integrator (ricimaf::ida): it agrees with the
// core's integrator for both drives, takes every sample whatever the rows; where the torque jumps
// (the torque drive's zero-order hold) it rebuilds its step history for the new torque
// (ida::Options::rebuild_history_at_events) or, when told not to, restarts; the stepper drive's
// torque is continuous across a sample and IDA steps on. A sample that changes nothing leaves the
// integration as it was with the history rebuilt; the restart's estimated first step saves steps
// and changes nothing else.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include <ricimaf/ida/simulator.hpp>
#include <ricimaf/ricimaf.hpp>

using namespace ricimaf;
using namespace ricimaf::tracking;

namespace {

/// Exact angles for the odometry (with encoder counts a run depends discontinuously on the state,
/// where a count flips, and two integrations agree only to a count).
SensingSettingsTpl<double> exact_odometry() {
  SensingSettingsTpl<double> s;
  s.counts_per_rev = 0;
  return s;
}

ida::Options ida_options(double rtol, bool estimate, bool rebuild = true) {
  ida::Options o;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.estimate_restart_step = estimate;
  o.rebuild_history_at_events = rebuild;
  return o;
}

RkOptionsTpl<double> rk_tight() {
  RkOptionsTpl<double> o;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.dense_output = true;
  o.keep_step_at_events = true;
  return o;
}

ControllerSettingsTpl<double> limited(double period = 1e-3) {
  ControllerSettingsTpl<double> cs;
  cs.period = period;
  cs.limits.max_rate = 25;
  cs.limits.max_accel = 100;
  return cs;
}

Vector7<double> start() {
  Vector7<double> q = Vector7<double>::Zero();
  q[coord::Y] = -0.05;
  q[coord::PSI] = 0.1;
  return q;
}

/// Runs `Loop` under both integrators over [0, duration] with rows every `step`, and returns the
/// largest difference of the coordinates between them.
template <typename Loop>
double ida_against_rk(const Loop &loop, double duration, double step, double rtol,
                      ida::Stats *stats = nullptr, long *commands = nullptr, bool rebuild = true) {
  const Model model;
  ida::Simulator<Loop> ida(model, loop, start(), Vector2<double>::Zero(), 0.0,
                           ida_options(rtol, true, rebuild));
  ReducedSimulatorTpl<double, Loop> rk(model, loop, start(), Vector2<double>::Zero(), 0.0, rk_tight());
  double worst = 0;
  for (int k = 1; k * step <= duration + 1e-12; ++k) {
    REQUIRE(ida.advance_to(k * step));
    REQUIRE(rk.advance_to(k * step));
    const Vector7<double> qi = ida.y().template segment<NQ>(IQ);
    // relative to 1 + |q_i|, as IDA's error test weighs them (rtol |y_i| + atol)
    worst = std::max(worst, ((qi - rk.q()).cwiseAbs().array() / (1 + rk.q().cwiseAbs().array())).maxCoeff());
  }
  if (stats) *stats = ida.stats();
  if (commands) *commands = ida.input().totals().commands;
  CHECK(ida.input().totals().commands == rk.input().totals().commands);
  return worst;
}

} // namespace

TEST_CASE("IDA closed loop: both drives agree with the core's integrator; the history is rebuilt, or IDA "
          "restarts, only where the torque jumps",
          "[tracking][ida]") {
  // 5 s of the lemniscate from 5 cm off; the rk run (rtol 1e-11) stands for the exact solution.
  const DriveModel model;
  const Reference ref = Reference::lemniscate(LemniscateTpl<double>{0, 0, 1.0, 0.3});
  const TorqueLoop torque_loop(model, ref, limited(), exact_odometry(), ComputedTorqueDrive(50.0));
  ida::Stats st;
  long commands = 0;
  double err[2];
  // Torque drive, history rebuilt at each of the 5000 samples (the default): every BDF step is one
  // on a smooth solution at IDA's order, and the period (1 ms) sets the steps, not the tolerance
  // (IDA's own steps on this motion at rtol 1e-7 are several ms): one step a period and local
  // errors far below the tolerance. Bounds: at rtol 1e-7 0.3 rtol (1 + |q_i|) and 1.02 steps a
  // period (measured 0.035 rtol, 1.006 steps; a rebuild that leaves the two highest differences
  // stale measured 0.4 rtol and 1.026 steps); at rtol 1e-9, where the reference's own error begins
  // to show, 3 rtol and 1.1 steps (measured 0.7, 1.034). A restart at each sample (below) errs by
  // 20-300 rtol.
  for (const double rtol : {1e-7, 1e-9}) {
    const double e = ida_against_rk(torque_loop, 5.0, 0.01, rtol, &st, &commands);
    std::printf("[tracking] IDA vs rk, torque drive, rebuild on, rtol %g: %.3g (relative); %ld steps, "
                "%ld rebuilds, %ld restarts\n",
                rtol, e, st.steps, st.history_rebuilds, st.restarts);
    CHECK(commands == 5001);
    if (!ida::kProjectionAvailable) { // no access to IDA's history in this build: restarts instead
      CHECK(st.restarts == 5000);
      CHECK(st.history_rebuilds == 0);
      continue;
    }
    CHECK(e < (rtol > 1e-8 ? 0.3 : 3.0) * rtol);
    CHECK(st.history_rebuilds == 5000); // one per sample after t = 0: the held torque jumps there
    CHECK(st.restarts == 0);
    CHECK(st.steps < (rtol > 1e-8 ? 1.02 : 1.1) * 5000);
  }
  // A 20 ms period, longer than IDA's steps: several steps a period, whose order changes; still
  // IDA's ordinary error (measured 0.38 rtol, 8.6 steps a period; restarted: 12 rtol, 27 steps).
  // Not caught by any bound here: a stale phi_{k+1}, which only the order-raising decision reads
  // (measured: 2204 steps against 2155, 0.65 rtol; the error test still holds every step).
  {
    const TorqueLoop slow(model, ref, limited(0.02), exact_odometry(), ComputedTorqueDrive(10.0));
    ida::Stats rebuilt, restarted;
    const double rtol = 1e-8;
    const double e = ida_against_rk(slow, 5.0, 0.01, rtol, &rebuilt, &commands);
    const double e_restart = ida_against_rk(slow, 5.0, 0.01, rtol, &restarted, &commands, false);
    std::printf(
        "[tracking] IDA vs rk, torque drive at a 20 ms period, rtol 1e-8: rebuild on %.3g (relative), %ld "
        "steps, %ld rebuilds; restarts %.3g, %ld steps\n",
        e, rebuilt.steps, rebuilt.history_rebuilds, e_restart, restarted.steps);
    CHECK(commands == 251);
    if (ida::kProjectionAvailable) {
      CHECK(rebuilt.history_rebuilds == 250);
      CHECK(e < 3 * rtol);
      CHECK(rebuilt.steps < restarted.steps);
    }
  }
  // Restarting instead: every restart begins at BDF order 1, whose local error is at the
  // tolerance: the global error is then at most the sum of the local errors, 5000 rtol (1 + |q_i|)
  // per coordinate, and it must converge with the tolerance, about linearly (measured: 130-300
  // rtol at rtol 1e-6, 1e-8, 1e-10).
  for (int i = 0; i < 2; ++i) {
    const double rtol = i == 0 ? 1e-7 : 1e-9;
    err[i] = ida_against_rk(torque_loop, 5.0, 0.01, rtol, &st, &commands, false);
    std::printf(
        "[tracking] IDA vs rk, torque drive, restarts, rtol %g: %.3g (relative); %ld steps, %ld restarts\n",
        rtol, err[i], st.steps, st.restarts);
    CHECK(err[i] < 5000 * rtol);
    CHECK(commands == 5001);
    CHECK(st.restarts == 5000);
    CHECK(st.history_rebuilds == 0);
  }
  CHECK(err[0] / err[1] > 20); // converging with the tolerance (100x for a linear dependence)
  CHECK(err[0] / err[1] < 500);
  // Stepper drive: no restarts, IDA's ordinary global error, ~10 rtol (bench10 at 1e-8: 1.3e-7 m),
  // against 2e-6.
  SensingSettingsTpl<double> steps = exact_odometry();
  steps.pose = PoseSensing::Steps;
  const double stepper =
      ida_against_rk(StepperLoop(model, ref, limited(), steps, StepRateDrive(StepperPair(model), true)), 5.0,
                     0.01, 1e-8, &st);
  std::printf("[tracking] IDA vs rk, stepper drive, rtol 1e-8: %.3g (relative); %ld steps, %ld restarts\n",
              stepper, st.steps, st.restarts);
  CHECK(stepper < 2e-6);
  // the step rate ramps continuously, the torque is continuous across the samples: no restart (the
  // wheel rates stay below the voltage limit's onset, 35.7 rad/s, so no switching function fires)
  CHECK(st.restarts == 0);
}

TEST_CASE("IDA closed loop: samples between rows are taken, whatever the rows", "[tracking][ida]") {
  // A 3 ms period against rows every 10 ms and every 1 ms: 1001 samples in 3 s either way, and the
  // two runs agree at the common rows (IDA at rtol 1e-9: 1e-7 bounds its global error here).
  const Model model;
  const Reference ref = Reference::circle(CircleTpl<double>{0, 0, 0.8, 0.4, 0});
  const TorqueLoop loop(model, ref, limited(3e-3), exact_odometry(), ComputedTorqueDrive(50.0));
  std::vector<Vector7<double>> rows[2];
  for (int i = 0; i < 2; ++i) {
    const double step = i == 0 ? 0.01 : 0.001;
    ida::Simulator<TorqueLoop> sim(model, loop, start(), Vector2<double>::Zero(), 0.0,
                                   ida_options(1e-9, true));
    for (int k = 1; k * step <= 3.0 + 1e-12; ++k) {
      REQUIRE(sim.advance_to(k * step));
      if (i == 0 || k % 10 == 0) rows[i].push_back(sim.y().segment<NQ>(IQ));
    }
    CHECK(sim.input().totals().commands == 1001); // samples at 0, 3, ..., 3000 ms
  }
  REQUIRE(rows[0].size() == rows[1].size());
  double worst = 0;
  for (std::size_t k = 0; k < rows[0].size(); ++k)
    worst = std::max(worst, (rows[0][k] - rows[1][k]).cwiseAbs().maxCoeff());
  CHECK(worst < 1e-7);
}

TEST_CASE("IDA restarts: the estimated first step saves steps; the error stays within the restarts' bound",
          "[tracking][ida]") {
  // The torque drive told to restart at every sample (rebuild_history_at_events = false). IDA's own first
  // step after a restart is nanoseconds (0.5 / |ydot| in its error norm) and it doubles up from there: many
  // steps, each far below the tolerance. The estimate (ida::Options::estimate_restart_step) starts from the
  // backward-Euler step of the coordinates' curvature: fewer steps, whose local errors are at the
  // tolerance, so the global error grows to what 2000 restarts of local errors at rtol (1 + |q_i|)
  // allow (docs/tracking.md has the work-precision table: at equal error the two are close).
  const Model model;
  const Reference ref = Reference::lemniscate(LemniscateTpl<double>{0, 0, 1.0, 0.3});
  const TorqueLoop loop(model, ref, limited(), exact_odometry(), ComputedTorqueDrive(50.0));
  ReducedSimulatorTpl<double, TorqueLoop> rk(model, loop, start(), Vector2<double>::Zero(), 0.0, rk_tight());
  REQUIRE(rk.advance_to(2.0));
  long steps[2] = {0, 0};
  double err[2] = {0, 0};
  const double rtol = 1e-6;
  for (int i = 0; i < 2; ++i) {
    ida::Simulator<TorqueLoop> sim(model, loop, start(), Vector2<double>::Zero(), 0.0,
                                   ida_options(rtol, i == 1, false));
    REQUIRE(sim.advance_to(2.0));
    steps[i] = sim.stats().steps;
    const Vector7<double> q = sim.y().segment<NQ>(IQ);
    err[i] = ((q - rk.q()).cwiseAbs().array() / (1 + rk.q().cwiseAbs().array())).maxCoeff();
  }
  std::printf(
      "[tracking] IDA, torque drive, 2 s at rtol 1e-6: %ld steps (relative error %.3g) with IDA's first "
      "step after a restart, %ld (%.3g) with the estimate\n",
      steps[0], err[0], steps[1], err[1]);
  CHECK(steps[1] < 0.6 * steps[0]);
  CHECK(err[1] < 2000 * rtol);
  CHECK(err[0] < 2000 * rtol);
}

namespace {

/// A held input whose samples change nothing: constant torques, an event every `period` s. With
/// kHeld true IDA rebuilds its history at each event; with kHeld false it is told the torque is
/// continuous there and keeps its own history, which is then exact.
template <bool kHeld>
struct QuietSamples {
  static constexpr bool kStateDependent = false;
  static constexpr int kSwitches = 0;
  static constexpr bool kExtendsBackwards = kHeld;
  static constexpr bool kContinuousAtEvents = !kHeld;
  Vector2<double> tau{0.02, 0.012};
  double period = 1e-3;
  long samples = 0;
  Vector2<double> torque(double, const Vector7<double> &, const Vector7<double> &,
                         InputJacobianTpl<double> *J = nullptr) const {
    if (J) J->setZero();
    return tau;
  }
  double next_event(double t) const { return (std::floor(t / period + 1e-9) + 1) * period; }
  void sample(double, const Vector7<double> &, const Vector7<double> &) { ++samples; }
  void switching(double, const Vector7<double> &, const Vector7<double> &, double *) const {}
};

} // namespace

TEST_CASE("IDA history rebuild: a sample that changes nothing changes nothing", "[tracking][ida]") {
  // The rebuilt history is the divided differences of the solution continued backwards under the
  // (same) torque, which is the solution IDA's own history interpolates: the two runs must take
  // the same steps to within a few (the rebuilt values differ from IDA's by its local errors,
  // which can tip a step-size decision) and agree to IDA's global error (a few rtol (1 + |q_i|)),
  // where a wrong history (a divided difference scaled or signed wrongly, the wrong nodes) makes
  // the error test reject steps and the orders drop (measured with phi_2 halved: 6.7x the steps and
  // a relative difference of 1.1e-6).
  if (!ida::kProjectionAvailable) {
    WARN("this build has no access to IDA's history (RICIMAF_IDA_PROJECTION 0): no rebuild to test");
    return;
  }
  const Model model;
  Vector7<double> q0 = Vector7<double>::Zero();
  q0[coord::SIGMA] = 0.4;
  const double rtol = 1e-8;
  ida::Simulator<QuietSamples<true>> rebuilt(model, QuietSamples<true>{}, q0, Vector2<double>(1.0, 2.0), 0.0,
                                             ida_options(rtol, true));
  ida::Simulator<QuietSamples<false>> own(model, QuietSamples<false>{}, q0, Vector2<double>(1.0, 2.0), 0.0,
                                          ida_options(rtol, true));
  double worst = 0;
  for (int k = 1; k <= 200; ++k) {
    REQUIRE(rebuilt.advance_to(0.01 * k));
    REQUIRE(own.advance_to(0.01 * k));
    const Vector7<double> a = rebuilt.y().segment<NQ>(IQ), b = own.y().segment<NQ>(IQ);
    worst = std::max(worst, ((a - b).cwiseAbs().array() / (1 + b.cwiseAbs().array())).maxCoeff());
  }
  std::printf(
      "[tracking] IDA, quiet samples over 2 s: %ld steps with the history rebuilt (%ld rebuilds), %ld "
      "with IDA's own; largest relative difference %.3g\n",
      rebuilt.stats().steps, rebuilt.stats().history_rebuilds, own.stats().steps, worst);
  CHECK(rebuilt.stats().history_rebuilds == 2000);
  CHECK(rebuilt.stats().restarts == 0);
  CHECK(own.stats().history_rebuilds == 0);
  CHECK(rebuilt.stats().steps <= own.stats().steps + 20);
  CHECK(worst < 10 * rtol);
}
