// The planner (docs/model.md section 17, docs/planning.md): the path geometry against closed forms and
// finite differences, the classical kinematic profile against its closed form, the caster's
// geometric state against the time integration of `inverse`, the torque split against the
// inverse dynamics, feasibility (drive, inverse, grip) of the examples and of random paths, and
// time-optimality (some constraint active at every point), all checked through routes other than
// the planner's own.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "ricimaf/commands/drive.hpp"
#include "ricimaf/commands/inverse.hpp"
#include "ricimaf/commands/plan.hpp"
#include "ricimaf/io/params_yaml.hpp"
#include "ricimaf/io/path_yaml.hpp"
#include "ricimaf/io/scenario_yaml.hpp"
#include "ricimaf/run/memory_sink.hpp"

using namespace ricimaf;

namespace {

const std::string kSrc = RICIMAF_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

DriveModel default_model() {
  return DriveModel(io::load_params_file(kSrc + "/data/params.yaml"));
}

// The path's length by composite Simpson on the closed-form speed of a lemniscate of Gerono,
// |p'(tau)| = a sqrt(cos^2 tau + cos^2 2 tau): independent of the path's Gauss tables.
double lemniscate_length(double a, double laps) {
  const int n = 200000;
  const double h = 2 * kPi * laps / n;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * h, f = a * std::sqrt(std::cos(t) * std::cos(t) + std::cos(2 * t) * std::cos(2 * t));
    sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
  }
  return sum * h / 3;
}

// What a plan gives `drive` and `inverse`, and what they say of it.
struct Checked {
  run::RunResult drive, inverse;
  double inverse_max_grip = 0.0; ///< the largest grip of the three contacts over inverse's rows
};

Checked check_plan(const DriveModel &model, const plan::PlanResult &r) {
  const run::Motion motion = commands::plan_motion(r, 0.01);
  // The plan's motion file is what drive and inverse read: through the text and the loader.
  commands::PlanOutput out;
  out.result = r;
  const run::Motion loaded = io::parse_motion(commands::plan_motion_yaml(out, 0.01), "plan");
  REQUIRE(loaded.wheel_rates.size() == motion.wheel_rates.size());
  Checked c;
  commands::DriveOptions d;
  d.integrator = commands::IntegratorKind::Rk;
  d.tolerances.rtol = 1e-8;
  d.tolerances.atol = 1e-10;
  run::MemorySink drive_rows, inverse_rows;
  c.drive = commands::drive(model, loaded, d, drive_rows);
  c.inverse = commands::inverse(model, loaded, commands::InverseOptions{}, inverse_rows);
  const run::ColumnTable &t = inverse_rows.table();
  for (const char *col : {"grip_r", "grip_l", "grip_caster"})
    for (std::size_t i = 0; i < t.rows(); ++i)
      c.inverse_max_grip = std::max(c.inverse_max_grip, t.column(col)[i]);
  return c;
}

// The feasibility of a plan, by the runs of drive and inverse (issue #25):
// - drive: no step lost; the smallest torque margin 1 - |sin delta| at least the reserve less
//   (a) the ringing allowance reserve / 4 the planner's load-rate limit admits, (b) the detent
//   torque T_d / T_0, which the steady margin leaves out (it averages over a step but is there
//   at every instant), and (c) 0.02 for the grid: the motion's wheel rates are linear in time
//   between grid points, the planner's accelerations constant in s (an O(ds) difference in the
//   load: 0.006 at 5 mm measured on the examples);
// - drive: no slip (grip <= mu), no lift;
// - inverse: no torque beyond the motors, no step that throws a rotor out, and the steady margin
//   at least the reserve less (c);
// - inverse: the grip within (1 - grip_reserve) mu + 2 % (the same O(ds) difference) and no lift.
void require_feasible(const DriveModel &model, const plan::PlanResult &r, const plan::Limits &lim) {
  const Checked c = check_plan(model, r);
  REQUIRE(c.drive.ok());
  REQUIRE(c.inverse.ok());
  const double t0 = StepperMotor(*model.stepper(), model.params().motor.gear_ratio).standstill_amplitude();
  const double tol = lim.torque_reserve / 4 + model.stepper()->detent_torque / t0 + 0.02;
  for (const run::MotorReport &m : c.drive.stepper->motors) {
    INFO(m.name << " motor: min margin " << m.min_torque_margin << " at " << m.min_torque_margin_time);
    CHECK_FALSE(m.pole_slip);
    CHECK(m.lost_steps == 0);
    CHECK(m.min_torque_margin >= lim.torque_reserve - tol);
  }
  for (const run::ContactSummary &k : c.drive.summary.contacts) {
    INFO(k.name << ": drive's largest grip " << k.max_grip << " at " << k.max_grip_time << " s");
    CHECK_FALSE(k.floor_slip);
    CHECK(k.lifted_rows == 0);
  }
  for (const auto &m : c.inverse.torque_need->motors) {
    INFO(m.name << " motor: steady margin " << m.min_margin << " at " << m.min_margin_time);
    CHECK(m.rows_over == 0);
    CHECK(m.rows_sudden == 0);
    CHECK(m.min_margin >= lim.torque_reserve - 0.02);
  }
  const double gmax = (1 - lim.grip_reserve) * model.params().friction.ground_mu;
  CHECK(c.inverse_max_grip <= gmax * 1.02);
  for (const run::ContactSummary &k : c.inverse.summary.contacts)
    CHECK(k.lifted_rows == 0);
}

// A smooth random path: x from 0 to `length`, y a sum of two sines of random amplitude and
// wavelength (curvature up to about 4 1/m), sampled every 5 cm.
std::vector<tracking::ReferenceSample> random_path(std::mt19937 &rng, double length) {
  std::uniform_real_distribution<double> amp(0.02, 0.15), wave(1.0, 3.0), phase(0, 2 * kPi);
  const double a1 = amp(rng), w1 = wave(rng), p1 = phase(rng), a2 = amp(rng) / 2, w2 = wave(rng) / 2,
               p2 = phase(rng);
  std::vector<tracking::ReferenceSample> rows;
  const int n = int(length / 0.05);
  for (int i = 0; i <= n; ++i) {
    const double x = length * i / n;
    rows.push_back(
        {0.1 * i, x, a1 * std::sin(2 * kPi * x / w1 + p1) + a2 * std::sin(2 * kPi * x / w2 + p2), 0, 0, 0});
  }
  return rows;
}

} // namespace

TEST_CASE("path: lengths, headings and curvatures against closed forms and finite differences",
          "[plan][path]") {
  SECTION("circle: length 2 pi R per lap, curvature -+1/R by the direction round") {
    tracking::CircleTpl<double> c{0.1, -0.2, 0.4, -0.5, 0.3};
    const plan::Path p = plan::Path::circle(c, 1.5);
    CHECK(std::abs(p.length() - 2 * kPi * 0.4 * 1.5) < 1e-12);
    for (double s : {0.0, 0.7, 2.0, p.length()}) {
      const plan::PathPoint q = p.at(s);
      CHECK(std::abs(q.kappa + 1 / 0.4) < 1e-12); // clockwise: curvature < 0
      CHECK(std::abs(std::hypot(q.x - 0.1, q.y + 0.2) - 0.4) < 1e-12);
      CHECK(std::abs(q.phi - (0.3 - s / 0.4 - kPi / 2)) < 1e-10); // the tangent turns at -1/R
    }
  }
  SECTION("lemniscate: length by Simpson, heading and curvature by finite differences of the points") {
    tracking::LemniscateTpl<double> l{0.0, 0.0, 1.0, 0.3};
    const plan::Path p = plan::Path::lemniscate(l, 1.0);
    // Simpson with 2e5 intervals: error ~ h^4 |f''''| L / 180 < 1e-15; the path's 3-point Gauss on
    // 512 pieces is exact to h^6: agreement at 1e-11 relative.
    CHECK(std::abs(p.length() - lemniscate_length(1.0, 1.0)) < 1e-11 * p.length());
    CHECK(std::abs(p.at(0).kappa) < 1e-12); // the centre is an inflection point
    CHECK(std::abs(p.at(0).phi - kPi / 4) < 1e-12);
    const double h = 1e-4;
    for (double s = 0.3; s < p.length() - 0.3; s += 0.37) {
      const plan::PathPoint a = p.at(s - h), b = p.at(s + h), m = p.at(s);
      // central differences: error h^2 |p'''| / 6 ~ 1e-8 (curvature up to ~3 1/m here)
      CHECK(std::abs(std::hypot(b.x - a.x, b.y - a.y) / (2 * h) - 1) < 1e-7); // unit speed in s
      CHECK(std::abs(std::atan2(b.y - a.y, b.x - a.x) - tracking::wrap_angle(m.phi)) < 1e-7);
      CHECK(std::abs((b.phi - a.phi) / (2 * h) - m.kappa) < 1e-6);
      CHECK(std::abs((b.kappa - a.kappa) / (2 * h) - m.dkappa) < 1e-5 * (1 + std::abs(m.dkappa)));
    }
  }
  SECTION("samples: the spline passes through the points; a sampled circle has curvature 1/R inside") {
    std::vector<tracking::ReferenceSample> rows;
    for (int i = 0; i <= 60; ++i) {
      const double a = 2 * kPi * i / 120; // half a circle of radius 0.5, every 3 degrees
      rows.push_back({double(i), 0.5 * std::cos(a), 0.5 * std::sin(a), 0, 0, 0});
    }
    const plan::Path p = plan::Path::samples(rows);
    CHECK(std::abs(p.length() - kPi * 0.5) < 2e-5); // chords vs arcs: ~1e-5
    // Inside, a cubic spline's error on a circle sampled every h = 0.026 m is ~h^4 / (384 R^3) =
    // 1e-8; near the ends the natural spline's zero curvature costs ~h^2 kappa / 8 = 1e-4.
    double inside = 0, ends = 0;
    for (double s = 0; s <= p.length(); s += 1e-4) {
      const plan::PathPoint q = p.at(s);
      const double e = std::abs(std::hypot(q.x, q.y) - 0.5);
      (s > 0.25 * p.length() && s < 0.75 * p.length() ? inside : ends) =
          std::max(e, s > 0.25 * p.length() && s < 0.75 * p.length() ? inside : ends);
    }
    INFO("radial error inside " << inside << ", near the ends " << ends);
    CHECK(inside < 1e-7);
    CHECK(ends < 2e-4);
    const plan::PathPoint mid = p.at(p.length() / 2);
    CHECK(std::abs(mid.kappa - 2.0) < 1e-3);
    CHECK(std::abs(p.at(0).x - 0.5) < 1e-15);
    CHECK(std::abs(p.at(p.length()).x + 0.5) < 1e-12);
  }
  SECTION("bad paths: a repeated point, a cusp, too few points, zero laps") {
    std::vector<tracking::ReferenceSample> rows = {
        {0, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0}, {2, 1, 0, 0, 0, 0}};
    CHECK_THROWS_WITH(plan::Path::samples(rows), Catch::Contains("row 3 repeats the point of row 2"));
    rows = {{0, 0, 0, 0, 0, 0}, {1, 1, 0, 0, 0, 0}, {2, 0.2, 0.1, 0, 0, 0}};
    CHECK_THROWS_WITH(plan::Path::samples(rows), Catch::Contains("row 2 is a cusp"));
    CHECK_THROWS_WITH(plan::Path::samples({rows[0]}), Catch::Contains("at least 2 rows"));
    CHECK_THROWS_WITH(plan::Path::circle({0, 0, 1, 1, 0}, 0.0), Catch::Contains("laps must be a number > 0"));
  }
}

TEST_CASE("plan, kinematic limits on a circle: the closed-form trapezoid of the outer wheel", "[plan]") {
  // On a circle c_i is constant, so the outer wheel's rate c v and acceleration c vdot bind: the
  // time-optimal profile accelerates at alpha / c to eta_max / c, cruises and brakes:
  // T = L / v_max + v_max / a. The grid's error is O(ds^2 / L) in the ramps' length: with ds =
  // 1 mm and ramps of ~0.1 m the time agrees to 1e-4 relative.
  const DriveModel model = default_model();
  const double R = 0.3, l = model.l(), r = model.r();
  const plan::Path path = plan::Path::circle({0, 0, R, 1.0, 0}, 1.0);
  plan::Limits lim{20.0, 80.0, 0.3, 0.2};
  plan::PlanOptions opt;
  opt.constraints = plan::Constraints::kinematic();
  opt.intervals = int(path.length() / 0.001);
  const plan::PlanResult res = plan::plan(model, path, false, lim, opt);
  const double c = (1 + l / (2 * R)) / r;
  const double v = lim.max_wheel_rate / c, a = lim.max_wheel_accel / c;
  const double T = path.length() / v + v / a;
  CHECK(std::abs(res.duration - T) < 1e-4 * T);
  // and the binding stretches: acceleration, wheel rate, acceleration
  REQUIRE(res.stretches.size() == 3);
  CHECK(res.stretches[0].bound == plan::Bound::WheelAccel);
  CHECK(res.stretches[1].bound == plan::Bound::WheelRate);
  CHECK(res.stretches[2].bound == plan::Bound::WheelAccel);
  CHECK(std::abs(res.stretches[0].t1 - v / a) < 1e-2 * v / a);
}

TEST_CASE("plan: the torque split and the caster's geometric state against independent routes", "[plan]") {
  const DriveModel model = default_model();
  const run::PathSpec spec = io::load_path_file(kSrc + "/examples/plan/lemniscate.path.yaml");
  const plan::Path path = commands::make_path(spec);
  const plan::PlanResult res = plan::plan(model, path, false, commands::limits_of(spec));
  // tau = tau_w w + tau_x x + tau_v sqrt(x) is exact: the torques of the plan's points equal the
  // inverse dynamics at (sigma, eta, etadot) to rounding.
  for (std::size_t k = 0; k + 1 < res.points.size(); k += 7) {
    const plan::PlanPoint &p = res.points[k];
    const InverseResult inv = inverse_dynamics(model, p.sigma, Vector2<double>(p.eta[0], p.eta[1]),
                                               Vector2<double>(p.etadot[0], p.etadot[1]));
    CHECK(std::abs(inv.tau[0] - p.tau[0]) < 1e-12);
    CHECK(std::abs(inv.tau[1] - p.tau[1]) < 1e-12);
  }
  // sigma(s) is the path's alone: `inverse` integrates the caster in time along the plan's wheel
  // rates (qdot = S(q) eta) and finds the plan's sigma at the plan's times. The motion's wheel
  // rates are linear in t between grid points where the plan's speed is linear in t: their
  // difference moves sigma by O(ds^2 kappa') ~ 1e-4 rad over the lap.
  run::MemorySink rows;
  const run::Motion motion = commands::plan_motion(res, 0.01);
  REQUIRE(commands::inverse(model, motion, commands::InverseOptions{}, rows).ok());
  const auto t = rows.table().column("t"), sigma = rows.table().column("sigma"), x = rows.table().column("x");
  std::size_t k = 0;
  double worst = 0, worst_pos = 0;
  for (std::size_t i = 0; i < rows.table().rows(); ++i) {
    while (k + 2 < res.points.size() && res.points[k + 1].t <= t[i])
      ++k;
    const plan::PlanPoint &a = res.points[k], &b = res.points[k + 1];
    const double f = std::clamp((t[i] - a.t) / (b.t - a.t), 0.0, 1.0);
    worst = std::max(worst, std::abs(sigma[i] - (a.sigma + f * (b.sigma - a.sigma))));
    worst_pos = std::max(worst_pos, std::abs(x[i] - (a.x + f * (b.x - a.x))));
  }
  CHECK(worst < 2e-3);
  CHECK(worst_pos < 5e-3); // the open-loop motion ends within a few mm of the path
}

TEST_CASE("plan: the examples and random paths are feasible for drive and inverse", "[plan][feasible]") {
  const DriveModel model = default_model();
  // Under the sanitizers (CI's second stage, at -O0 some forty times slower than here) the
  // shortest example and one random path below, reversed: the same code paths.
#if defined(__SANITIZE_ADDRESS__)
  const std::vector<const char *> examples = {"circle"};
#else
  const std::vector<const char *> examples = {"lemniscate", "lemniscate_reverse", "circle", "slalom",
                                              "lemniscate_fast"};
#endif
  for (const char *name : examples) {
    INFO(name);
    const run::PathSpec spec = io::load_path_file(kSrc + "/examples/plan/" + name + ".path.yaml");
    const plan::PlanResult res =
        plan::plan(model, commands::make_path(spec), spec.reverse, commands::limits_of(spec));
    // where the torque and the grip bind together the admissible set can shrink to a point that
    // moves faster than the load-rate limit: lemniscate_fast has such points (listed, and its
    // drive still keeps the margin below); the others none
    if (std::string(name) != "lemniscate_fast") CHECK(res.ringing_relaxed_at.empty());
    require_feasible(model, res, commands::limits_of(spec));
  }
#if defined(__SANITIZE_ADDRESS__)
  const int trials = 1;
#else
  const int trials = 3;
#endif
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> rate(12, 30), accel(40, 200), reserve(0.2, 0.4), grip(0.1, 0.3);
  for (int trial = 0; trial < trials; ++trial) {
    const std::vector<tracking::ReferenceSample> rows = random_path(rng, 1.5);
    const plan::Limits lim{rate(rng), accel(rng), reserve(rng), grip(rng)};
    const bool reverse = trial == 1 || trials == 1; // the one sanitized trial reversed (the caster at pi)
    INFO("random path " << trial << ": limits " << lim.max_wheel_rate << " rad/s, " << lim.max_wheel_accel
                        << " rad/s^2, reserves " << lim.torque_reserve << ", " << lim.grip_reserve
                        << (reverse ? ", reverse" : ""));
    const plan::PlanResult res = plan::plan(model, plan::Path::samples(rows), reverse, lim);
    require_feasible(model, res, lim);
  }
}

TEST_CASE("plan: time-optimal, some constraint is active at every point", "[plan][optimal]") {
  // Each constraint evaluated here from its definition (docs/model.md 17, docs/planning.md) with the
  // core's functions, not the planner's split: the wheel rates and accelerations, the steady
  // torque margin of the inverse dynamics' torques, the grip with the ringing swing, the lift,
  // and the load-rate limit. At a point where none is active to 1e-3 the profile could be sped
  // up, but for the one grid point where the profile meets a braking curve between two points.
  const DriveModel model = default_model();
  const StepperMotor motor(*model.stepper(), model.params().motor.gear_ratio);
  const double gear = model.params().motor.gear_ratio, bm = model.stepper()->damping;
#if defined(__SANITIZE_ADDRESS__)
  const std::vector<const char *> paths = {"slalom"}; // under the sanitizers: one path, both problems
#else
  const std::vector<const char *> paths = {"lemniscate", "slalom"};
#endif
  for (const char *name : paths)
    for (bool kinematic : {true, false}) {
      INFO(name << (kinematic ? " kinematic" : " all constraints"));
      const run::PathSpec spec = io::load_path_file(kSrc + "/examples/plan/" + name + ".path.yaml");
      const plan::Limits lim = commands::limits_of(spec);
      plan::PlanOptions opt;
      if (kinematic) opt.constraints = plan::Constraints::kinematic();
      const plan::PlanResult res = plan::plan(model, commands::make_path(spec), spec.reverse, lim, opt);
      const double allowance = kinematic ? 0.0 : lim.torque_reserve / 4;
      const double gmax = (1 - lim.grip_reserve) * model.params().friction.ground_mu;
      int inactive = 0;
      double prev_load[2] = {0, 0}, dt_prev = 0;
      for (std::size_t k = 0; k + 1 < res.points.size(); ++k) {
        const plan::PlanPoint &p = res.points[k], &q = res.points[k + 1];
        double ratio = 0;
        const Vector2<double> eta(p.eta[0], p.eta[1]), etadot(p.etadot[0], p.etadot[1]);
        ratio = std::max(ratio, eta.cwiseAbs().maxCoeff() / lim.max_wheel_rate);
        ratio = std::max(ratio, etadot.cwiseAbs().maxCoeff() / lim.max_wheel_accel);
        bool ringing = false;
        if (!kinematic) {
          const InverseResult inv = inverse_dynamics(model, p.sigma, eta, etadot);
          double load[2];
          for (int i = 0; i < 2; ++i) {
            load[i] = (inv.tau[i] / gear + bm * gear * eta[i]) / motor.amplitude(gear * eta[i]);
            ratio = std::max(ratio,
                             (1 - motor.steady_torque_margin(inv.tau[i], eta[i])) / (1 - lim.torque_reserve));
          }
          // grip and lift at the plan's floor forces and, with the ringing limit, at the four corners
          // of the motor torques' swing +-N a T_0 about the plan (the rigid robot's floor forces
          // follow the torques by L H^-1: multipliers and torques per unit wheel acceleration)
          const InverseResult e1 =
              inverse_dynamics(model, p.sigma, Vector2<double>::Zero(), Vector2<double>(1, 0));
          const InverseResult e2 =
              inverse_dynamics(model, p.sigma, Vector2<double>::Zero(), Vector2<double>(0, 1));
          Matrix2<double> H;
          H << e1.tau[0], e2.tau[0], e1.tau[1], e2.tau[1];
          Eigen::Matrix<double, 5, 2> L;
          L << e1.lambda, e2.lambda;
          const ContactLoads rest = contact_loads(model, p.sigma, Vector5<double>::Zero());
          for (int corner = 0; corner < (kinematic ? 1 : 5); ++corner) {
            Vector2<double> dtau = Vector2<double>::Zero();
            if (corner > 0)
              for (int i = 0; i < 2; ++i)
                dtau[i] =
                    ((corner - 1) >> i & 1 ? 1 : -1) * gear * allowance * motor.amplitude(gear * eta[i]);
            const ContactLoads cl =
                contact_loads(model, p.sigma, Vector5<double>(inv.lambda + L * H.inverse() * dtau));
            ratio = std::max(ratio, std::max(cl.grip_r, std::max(cl.grip_l, cl.grip_caster)) / gmax);
            ratio = std::max(ratio, lim.grip_reserve * rest.normal_r / cl.normal_r);
            ratio = std::max(ratio, lim.grip_reserve * rest.normal_l / cl.normal_l);
            ratio = std::max(ratio, lim.grip_reserve * rest.normal_caster / cl.normal_caster);
          }
          // the load-rate limit: rho = (allowance / 2) omega_n, omega_n = sqrt(N_r N^2 T_0 cos(delta) / J)
          // at the pull-out bound's load angle, J the larger of the common and differential inertias
          const double Jc =
              inverse_dynamics(model, p.sigma, Vector2<double>::Zero(), Vector2<double>(1, 1)).tau[0];
          const double Jd =
              inverse_dynamics(model, p.sigma, Vector2<double>::Zero(), Vector2<double>(1, -1)).tau[0];
          const double top = 1 - lim.torque_reserve;
          const double t0 = std::min(motor.amplitude(gear * eta[0]), motor.amplitude(gear * eta[1]));
          const double omega_n = std::sqrt(model.stepper()->rotor_teeth * gear * gear * t0 *
                                           std::sqrt(1 - top * top) / std::max(Jc, Jd));
          const double reach =
              k == 0 ? allowance / 4 : std::min(allowance / 4, allowance / 2 * omega_n * dt_prev);
          for (int i = 0; i < 2; ++i) {
            ringing = ringing || std::abs(load[i] - prev_load[i]) >= reach * (1 - 1e-6);
            prev_load[i] = load[i];
          }
        }
        dt_prev = q.t - p.t;
        if (ratio < 1 - 1e-3 && !ringing) ++inactive;
      }
      INFO(inactive << " inactive points of " << res.points.size() - 1 << ", " << res.stretches.size()
                    << " stretches");
      CHECK(inactive <= int(res.stretches.size()) + 2);
    }
}

TEST_CASE("plan: bad path files and limits are refused, an impossible start is named", "[plan][io]") {
  const auto parse = [](const std::string &text) { return io::parse_path(text, "p.yaml"); };
  const std::string ref = "reference: {kind: circle, size: 1.0, rate: 0.3}\n";
  const std::string lim =
      "limits: {max_wheel_rate: 25, max_wheel_accel: 100, torque_reserve: 0.3, grip_reserve: 0.2}\n";
  CHECK_NOTHROW(parse(ref + lim + "laps: 2\n"));
  CHECK_THROWS_WITH(parse(ref), Catch::Contains("missing required key(s): limits"));
  CHECK_THROWS_WITH(
      parse(ref +
            "limits: {max_wheel_rate: 0, max_wheel_accel: 100, torque_reserve: 0.3, grip_reserve: 0.2}"),
      Catch::Contains("limits.max_wheel_rate = 0 is out of range; allowed: a finite number > 0 (rad/s)"));
  CHECK_THROWS_WITH(
      parse(ref +
            "limits: {max_wheel_rate: 25, max_wheel_accel: -1, torque_reserve: 0.3, grip_reserve: 0.2}"),
      Catch::Contains("limits.max_wheel_accel = -1 is out of range"));
  CHECK_THROWS_WITH(
      parse(ref + "limits: {max_wheel_rate: 25, max_wheel_accel: 100, torque_reserve: 1, grip_reserve: 0.2}"),
      Catch::Contains("limits.torque_reserve = 1 is out of range; allowed: a number in [0, 1)"));
  CHECK_THROWS_WITH(
      parse(ref +
            "limits: {max_wheel_rate: 25, max_wheel_accel: 100, torque_reserve: 0.3, grip_reserve: -0.1}"),
      Catch::Contains("limits.grip_reserve = -0.1 is out of range"));
  CHECK_THROWS_WITH(parse(ref + "limits: {max_wheel_rate: 25, max_wheel_accel: 100, torque_reserve: 0.3}"),
                    Catch::Contains("limits misses grip_reserve"));
  CHECK_THROWS_WITH(parse(ref + lim + "laps: 0\n"), Catch::Contains("laps = 0 is out of range"));
  CHECK_THROWS_WITH(parse("reference: {kind: samples, file: a.csv}\n" + lim + "laps: 2\n"),
                    Catch::Contains("does not apply to a samples path"));
  CHECK_THROWS_WITH(parse(ref + lim + "speed: 3\n"), Catch::Contains("speed"));
  // mu = 0: the floor holds no force, the robot cannot start.
  DriveParams p = io::load_params_file(kSrc + "/data/params.yaml");
  p.robot.friction.ground_mu = 0.0;
  const DriveModel slippery(p);
  const plan::Path path = plan::Path::circle({0, 0, 1, 0.3, 0}, 1.0);
  CHECK_THROWS_AS(plan::plan(slippery, path, false, plan::Limits{}), plan::Infeasible);
  CHECK_THROWS_WITH(plan::plan(slippery, path, false, plan::Limits{}),
                    Catch::Contains("cannot even start") && Catch::Contains("grip"));
}
