/// \file planner.hpp
/// \brief The fastest motion along a path that the motors and the floor allow (docs/model.md section
///        17): the time-optimal speed profile from rest to rest in the phase plane (s, sdot^2),
///        with a limit on how fast the motors' load may change so that the load angle's ringing
///        stays inside the torque reserve. Part of `ricimaf::plan` (docs/planning.md).
///
/// Method. Along the path (path.hpp, arc length s, curvature kappa) the robot's twist is
/// u = e sdot, omega = kappa sdot (e = +1 forward, -1 reverse), so each wheel rate is
/// eta_i = c_i(s) sdot with c_r = (e + kappa l/2) / r, c_l = (e - kappa l/2) / r, and
/// etadot_i = c_i sddot + c_i' sdot^2. The caster's swivel rate is linear in the twist (section 5),
/// so dsigma/ds = (-e sin sigma + p kappa cos sigma) / d - kappa depends on the path alone: the
/// caster's state along the path is the same for every speed profile, integrated once (RK4 on the
/// grid) from its trailing angle at the start; no iteration over profiles is needed. With x =
/// sdot^2 and w = sddot the inverse dynamics (section 7) is exactly
///   tau = tau_w(s) w + tau_x(s) x + tau_v(s) sqrt(x),  lambda likewise,
/// (the sqrt(x) terms are the viscous friction), three inverse_dynamics() calls per grid point.
/// At a point s and a speed x every constraint bounds w to an interval: the wheel accelerations
/// and the torques (|tau_i / N + b_m omega_m| <= (1 - reserve) T_0(omega_m), section 13's
/// voltage-limited amplitude at that speed) linearly, the grip and lift (section 10) through the
/// loads, which are affine in w (found by bisection). The profile is TOPP-RA's on a grid of
/// points s_k (Pham and Pham 2018): w constant on each interval, x_{k+1} = x_k + 2 w_k ds, the
/// constraints at s_k; a backward pass gives K_k, the largest x_k from which the rest of the path
/// can still be driven to rest, and a forward pass from rest takes the largest w_k that keeps
/// x_{k+1} within K_{k+1}. That is time-optimal for the grid problem: at every point some
/// constraint is active (the greedy w_k at a bound, x_k on the velocity limit, or on a braking
/// curve, where the bound of w_k's lower end is the active one).
///
/// Ringing. The load angle of a stepper is a nearly undamped oscillator at omega_n = sqrt(N_r N^2
/// T_0 cos delta / J) (16-20 Hz here). A jump of the normalised load l_i = (tau_i / N + b_m
/// omega_m) / T_0 (the steady sin delta) makes delta overshoot by the jump, which a bang-bang
/// profile does at each switch (up to twice the bound). The planner therefore limits how fast l_i
/// may change: |dl_i/dt| <= rho = (reserve / 4) omega_n / 2. A ramp of rate rho leaves a ringing
/// of amplitude rho / omega_n at each change of slope, so at most two of them in phase keep the
/// overshoot below a third of the reserve (docs/planning.md). The forward pass keeps that limit
/// by looking ahead: it takes the largest w_k from which a braking manoeuvre (l ramped down at
/// rate rho until the steady deceleration bound is reached) still stays within K (a simulation
/// on the grid, w_k found by bisection). Where it cannot (a steady bound forces a jump), the limit
/// is relaxed at that point and the result lists it.
#pragma once

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ricimaf/constraints.hpp"
#include "ricimaf/drive_params.hpp"
#include "ricimaf/dynamics.hpp"
#include "ricimaf/loads.hpp"
#include "ricimaf/plan/path.hpp"
#include "ricimaf/stepper.hpp"

namespace ricimaf {
namespace plan {

/// The limits of a plan (docs/model.md section 17; the path file's `limits:`).
struct Limits {
  double max_wheel_rate = 25.0;   ///< eta_max [rad/s], > 0: |eta_i| <= eta_max
  double max_wheel_accel = 100.0; ///< alpha_max [rad/s^2], > 0: |etadot_i| <= alpha_max
  double torque_reserve = 0.3;    ///< [1], in [0, 1): |tau_i/N + b_m omega_m| <= (1 - reserve) T_0
  double grip_reserve = 0.2;      ///< [1], in [0, 1): grip <= (1 - reserve) mu at every contact
};

/// Which constraints a plan honours (all by default; `kinematic()`: the wheel-rate and
/// acceleration limits alone, the classical problem).
struct Constraints {
  bool torque = true;  ///< the motors' torque (needs the parameter file's stepper section)
  bool grip = true;    ///< grip and no lift at the three contacts
  bool ringing = true; ///< the load-rate limit that keeps the load angle's ringing in the reserve
  /// The wheel-rate and acceleration limits alone.
  static Constraints kinematic() { return {false, false, false}; }
};

/// What bounds the profile at a point.
enum class Bound : int { None = 0, WheelRate, WheelAccel, Torque, Grip, Lift, Ringing };

/// The name of a bound as the summary and the report write it.
inline const char *bound_name(Bound b) {
  switch (b) {
  case Bound::WheelRate:
    return "wheel rate";
  case Bound::WheelAccel:
    return "wheel acceleration";
  case Bound::Torque:
    return "torque";
  case Bound::Grip:
    return "grip";
  case Bound::Lift:
    return "lift";
  case Bound::Ringing:
    return "ringing";
  default:
    return "none";
  }
}

/// A plan that cannot be made (the robot cannot start, or cannot move on from rest somewhere):
/// the message names the binding constraint and where.
class Infeasible : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Limits outside their ranges: the message names the limit and what is allowed.
class BadLimits : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

/// The plan at one grid point s_k.
struct PlanPoint {
  double s = 0.0;                ///< arc length [m]
  double t = 0.0;                ///< time [s]
  double x = 0.0;                ///< position of O [m]
  double y = 0.0;                ///< [m]
  double psi = 0.0;              ///< the robot's heading [rad] (the tangent's, + pi in reverse)
  double sigma = 0.0;            ///< caster swivel angle [rad]
  double sdot = 0.0;             ///< speed along the path [m/s], >= 0
  double sddot = 0.0;            ///< on the interval from this point to the next [m/s^2] (0 at the last)
  double eta[2] = {0.0, 0.0};    ///< wheel rates (right, left) [rad/s]
  double etadot[2] = {0.0, 0.0}; ///< wheel accelerations at this point on that interval [rad/s^2]
  double tau[2] = {0.0, 0.0};    ///< the wheel torques the motion needs [N m]
  double load[2] = {0.0, 0.0};   ///< the normalised motor load (tau/N + b_m omega_m) / T_0 [1]
  double max_grip = 0.0;         ///< the largest grip of the three contacts [1]
  /// The speed limits here [m/s] (inf: none): [0] the wheel-rate limit, [1] the wheel
  /// accelerations alone (their c' x term), [2] the torque with them, [3] all constraints (the
  /// maximum velocity curve), [4] the grip and lift with the wheel limits.
  double sdot_limit[5] = {0, 0, 0, 0, 0};
  Bound bound = Bound::None; ///< what bounds the profile here
};

/// A stretch of the path over which one constraint binds.
struct Stretch {
  Bound bound = Bound::None; ///< the constraint that binds
  double s0 = 0.0;           ///< where the stretch starts [m]
  double s1 = 0.0;           ///< where it ends [m]
  double t0 = 0.0;           ///< when it starts [s]
  double t1 = 0.0;           ///< when it ends [s]
};

/// The plan: the profile on the grid, its time, and the binding constraint of each stretch.
struct PlanResult {
  std::vector<PlanPoint> points;          ///< s_0 = 0 ... s_N = length, from rest to rest
  double duration = 0.0;                  ///< [s]
  double length = 0.0;                    ///< [m]
  bool reverse = false;                   ///< driven backwards
  std::vector<Stretch> stretches;         ///< the binding constraint along the path, stretch by stretch
  Constraints constraints;                ///< those honoured
  double ringing_rate_min = 0.0;          ///< the smallest load-rate limit rho on the path [1/s] (0: none)
  std::vector<double> ringing_relaxed_at; ///< arc lengths where a steady bound forced a jump [m]
};

/// The planner's settings.
struct PlanOptions {
  int intervals = 0;       ///< grid intervals N (0: one per 5 mm of path, at least 200)
  Constraints constraints; ///< which constraints to honour
};

/// The default grid: one interval per 5 mm of path, at least 200, at most 200 000.
inline int default_intervals(double length) {
  const double n = std::ceil(length / 0.005);
  return int(std::min(2.0e5, std::max(200.0, n)));
}

/// Checks the limits. \throws BadLimits naming the limit, its value and what is allowed.
inline void check(const Limits &lim) {
  const auto positive = [](const char *name, double v, const char *unit) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw BadLimits(std::string("limits.") + name + " = " + std::to_string(v) +
                      ": allowed: a finite number > 0 (" + unit + ")");
  };
  positive("max_wheel_rate", lim.max_wheel_rate, "rad/s");
  positive("max_wheel_accel", lim.max_wheel_accel, "rad/s^2");
  const auto reserve = [](const char *name, double v) {
    if (!(v >= 0.0 && v < 1.0))
      throw BadLimits(std::string("limits.") + name + " = " + std::to_string(v) +
                      ": allowed: a number in [0, 1) (the fraction of the bound kept in reserve)");
  };
  reserve("torque_reserve", lim.torque_reserve);
  reserve("grip_reserve", lim.grip_reserve);
}

/// The time-optimal plan along `path` (the file comment's method).
/// \param reverse drive the path backwards (heading + pi, the robot's speed < 0).
/// \throws BadLimits; Infeasible when the robot cannot start or move on within the limits;
///         std::invalid_argument when the torque constraint is asked for without a stepper section.
class Planner {
public:
  /// Builds the grid and what each constraint gives at its points; run() plans. The model and the
  /// path must outlive the planner.
  Planner(const DriveModel &model, const Path &path, bool reverse, const Limits &limits,
          const PlanOptions &options = {})
      : model_(model), path_(path), limits_(limits), opt_(options), e_(reverse ? -1.0 : 1.0) {
    check(limits_);
    if (opt_.constraints.torque && !model_.stepper().has_value())
      throw std::invalid_argument(
          "the torque constraint needs the parameter file's stepper section "
          "(docs/model.md section 13); without one plan the kinematic and grip limits only");
    if (opt_.constraints.torque) {
      motor_.emplace(*model_.stepper(), model_.params().motor.gear_ratio);
      gear_ = model_.params().motor.gear_ratio;
      b_m_ = model_.stepper()->damping;
      teeth_ = double(model_.stepper()->rotor_teeth);
    }
    ringing_ = opt_.constraints.torque && opt_.constraints.ringing && limits_.torque_reserve > 0.0;
    n_ = opt_.intervals > 0 ? opt_.intervals : default_intervals(path_.length());
    make_grid();
    build_nodes();
  }

  /// Runs the backward and forward passes. \throws Infeasible.
  PlanResult run() {
    mvc();
    backward();
    PlanResult res = forward();
    speed_limits(res);
    return res;
  }

  /// The caster's trailing angle at the start [rad]: the fixed point of the swivel ODE at the
  /// start's curvature next to 0 (forward) or pi (reverse), where the caster settles.
  double initial_sigma() const { return nodes_.front().sigma; }

private:
  /// What the constraints give at one grid point, independent of the profile.
  struct Node {
    PathPoint pt;
    double sigma = 0.0;
    double c[2] = {0, 0}, dc[2] = {0, 0}; ///< eta_i = c_i sdot, c_i' = dc_i/ds
    Vector2<double> tau_w, tau_x, tau_v;  ///< tau = tau_w w + tau_x x + tau_v sqrt(x)
    Vector5<double> lam_w, lam_x, lam_v;  ///< lambda likewise
    double inertia = 0.0;                 ///< max(H11 + H12, H11 - H12) [kg m^2]
    double x_rate = 0.0;                  ///< the wheel-rate limit on x [m^2/s^2]
    double rest[3] = {1, 1, 1};           ///< normal loads at rest (right, left, caster) [N]
    /// the floor forces' change per change of the wheel torques at this point, L H^-1 [N / N m]
    /// (H the reduced inertia, L the multipliers per unit etadot)
    Eigen::Matrix<double, 5, 2> swing = Eigen::Matrix<double, 5, 2>::Zero();
    /// the normal loads' change per floor force at this caster angle [N / N]: N = rest + map lambda
    Eigen::Matrix<double, 3, 5> normal_map = Eigen::Matrix<double, 3, 5>::Zero();
    double mvc = 0.0; ///< the largest admissible x [m^2/s^2]
    Bound mvc_by = Bound::None;
  };
  /// The admissible interval of w at one (s_k, x), and what sets each end.
  struct Interval {
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    Bound lo_by = Bound::None, hi_by = Bound::None;
    bool empty() const { return !(lo <= hi); }
    void upper(double v, Bound b) {
      if (v < hi) hi = v, hi_by = b;
    }
    void lower(double v, Bound b) {
      if (v > lo) lo = v, lo_by = b;
    }
    /// a w + b within [-B, B].
    void linear(double a, double b, double B, Bound by) {
      if (std::fabs(a) > 1e-300) {
        const double w1 = (-B - b) / a, w2 = (B - b) / a;
        lower(std::min(w1, w2), by);
        upper(std::max(w1, w2), by);
      } else if (!(std::fabs(b) <= B)) {
        lower(std::numeric_limits<double>::infinity(), by);
        upper(-std::numeric_limits<double>::infinity(), by);
      }
    }
  };

  /// The grid: uniform in s (N intervals) but graded towards the two ends, where the robot starts
  /// and stops, as s_k = z (k/m)^2 over an end zone of length z (m = 2 z / ds points, so the
  /// spacing meets ds where the zone ends): from rest at constant acceleration that is a constant
  /// step in time, and the first interval is ds/100 long instead of ds (a load that ramps up from
  /// rest then does so over many short intervals, not one long one).
  void make_grid() {
    const double L = path_.length(), ds = L / n_;
    const double zone = std::min(0.25 * L, 25.0 * ds);
    const int m = std::max(2, int(std::ceil(2.0 * zone / ds)));
    const int inner = std::max(1, int(std::ceil((L - 2.0 * zone) / ds)));
    grid_.clear();
    for (int k = 0; k < m; ++k)
      grid_.push_back(zone * double(k) * double(k) / (double(m) * double(m)));
    for (int k = 0; k < inner; ++k)
      grid_.push_back(zone + (L - 2.0 * zone) * double(k) / double(inner));
    for (int k = m; k > 0; --k)
      grid_.push_back(L - zone * double(k) * double(k) / (double(m) * double(m)));
    grid_.push_back(L);
    n_ = int(grid_.size()) - 1;
  }
  /// The length of interval k [m].
  double h(int k) const { return grid_[std::size_t(k) + 1] - grid_[std::size_t(k)]; }

  /// The caster's swivel rate per unit arc length at curvature kappa [rad/m].
  double dsigma_ds(double sigma, double kappa) const {
    return (-e_ * std::sin(sigma) + model_.p() * kappa * std::cos(sigma)) * model_.inv_d() - kappa;
  }

  void build_nodes() {
    nodes_.assign(std::size_t(n_) + 1, Node{});
    hint_.assign(nodes_.size(), std::numeric_limits<double>::quiet_NaN());
    std::vector<PathPoint> half(static_cast<std::size_t>(n_));
    for (int k = 0; k <= n_; ++k)
      nodes_[std::size_t(k)].pt = path_.at(grid_[std::size_t(k)]);
    for (int k = 0; k < n_; ++k)
      half[std::size_t(k)] = path_.at(0.5 * (grid_[std::size_t(k)] + grid_[std::size_t(k) + 1]));
    // The trailing angle at the start: Newton on dsigma/ds = 0 from 0 (forward) or pi (reverse).
    const double k0 = nodes_[0].pt.kappa;
    double sigma = e_ > 0.0 ? 0.0 : tracking::pi<double>();
    for (int it = 0; it < 50; ++it) {
      const double f = dsigma_ds(sigma, k0);
      const double df = (-e_ * std::cos(sigma) - model_.p() * k0 * std::sin(sigma)) * model_.inv_d();
      if (!(std::fabs(df) > 1e-12)) break;
      const double step = f / df;
      sigma -= std::max(-0.5, std::min(0.5, step));
      if (std::fabs(step) < 1e-15) break;
    }
    nodes_[0].sigma = sigma;
    for (int k = 0; k < n_; ++k) { // RK4 in s
      const double ka = nodes_[std::size_t(k)].pt.kappa, km = half[std::size_t(k)].kappa,
                   kb = nodes_[std::size_t(k) + 1].pt.kappa;
      const double s0 = nodes_[std::size_t(k)].sigma;
      const double hk = h(k);
      const double f1 = dsigma_ds(s0, ka), f2 = dsigma_ds(s0 + 0.5 * hk * f1, km),
                   f3 = dsigma_ds(s0 + 0.5 * hk * f2, km), f4 = dsigma_ds(s0 + hk * f3, kb);
      nodes_[std::size_t(k) + 1].sigma = s0 + hk / 6.0 * (f1 + 2.0 * f2 + 2.0 * f3 + f4);
    }
    const double half_l = 0.5 * model_.l();
    for (Node &nd : nodes_) {
      nd.c[0] = (e_ + nd.pt.kappa * half_l) * model_.inv_r();
      nd.c[1] = (e_ - nd.pt.kappa * half_l) * model_.inv_r();
      nd.dc[0] = nd.pt.dkappa * half_l * model_.inv_r();
      nd.dc[1] = -nd.pt.dkappa * half_l * model_.inv_r();
      const SinCos<double> sc(nd.sigma);
      const Vector2<double> c(nd.c[0], nd.c[1]), dc(nd.dc[0], nd.dc[1]);
      // inverse dynamics is affine in etadot and (quadratic + linear) in eta: three calls split it.
      const InverseResult a = inverse_dynamics(model_, sc, Vector2<double>::Zero(), c);
      const InverseResult b = inverse_dynamics(model_, sc, c, dc);
      const InverseResult m = inverse_dynamics(model_, sc, Vector2<double>(-c), dc);
      nd.tau_w = a.tau;
      nd.lam_w = a.lambda;
      nd.tau_x = 0.5 * (b.tau + m.tau);
      nd.tau_v = 0.5 * (b.tau - m.tau);
      nd.lam_x = 0.5 * (b.lambda + m.lambda);
      nd.lam_v = 0.5 * (b.lambda - m.lambda);
      const Vector2<double> cm =
          inverse_dynamics(model_, sc, Vector2<double>::Zero(), Vector2<double>(1, 1)).tau;
      const Vector2<double> dm =
          inverse_dynamics(model_, sc, Vector2<double>::Zero(), Vector2<double>(1, -1)).tau;
      nd.inertia = std::max(cm[0], dm[0]);
      {
        const InverseResult e1 = inverse_dynamics(model_, sc, Vector2<double>::Zero(), Vector2<double>(1, 0));
        const InverseResult e2 = inverse_dynamics(model_, sc, Vector2<double>::Zero(), Vector2<double>(0, 1));
        Matrix2<double> H;
        H << e1.tau[0], e2.tau[0], e1.tau[1], e2.tau[1];
        Eigen::Matrix<double, 5, 2> L;
        L << e1.lambda, e2.lambda;
        nd.swing = L * H.inverse();
      }
      const ContactLoads rest = contact_loads(model_, sc, Vector5<double>::Zero());
      nd.rest[0] = rest.normal_r, nd.rest[1] = rest.normal_l, nd.rest[2] = rest.normal_caster;
      for (int j = 0; j < 5; ++j) { // exact: the loads are affine in lambda (loads.hpp)
        const ContactLoads cj = contact_loads(model_, sc, Vector5<double>(Vector5<double>::Unit(j)));
        nd.normal_map(0, j) = cj.normal_r - rest.normal_r;
        nd.normal_map(1, j) = cj.normal_l - rest.normal_l;
        nd.normal_map(2, j) = cj.normal_caster - rest.normal_caster;
      }
      if (opt_.constraints.grip &&
          !(rest.determinate && rest.normal_r > 0.0 && rest.normal_l > 0.0 && rest.normal_caster > 0.0))
        throw Infeasible("the robot does not stand on its three contacts at rest at arc length " +
                         num(nd.pt.s) + " m (caster angle " + num(nd.sigma) +
                         " rad): its mass centre is outside the triangle of the contacts");
      const double cmax = std::max(std::fabs(nd.c[0]), std::fabs(nd.c[1]));
      nd.x_rate =
          cmax > 0.0 ? std::pow(limits_.max_wheel_rate / cmax, 2) : std::numeric_limits<double>::infinity();
    }
  }

  /// The motor load (tau_i / N + b_m omega_m) [N m] and the amplitude T_0 [N m] at (node, x, w).
  void loads(const Node &nd, double x, double w, double out_load[2], double out_t0[2]) const {
    const double v = std::sqrt(x);
    for (int i = 0; i < 2; ++i) {
      const double omega_m = gear_ * nd.c[i] * v;
      out_load[i] = (nd.tau_w[i] * w + nd.tau_x[i] * x + nd.tau_v[i] * v) / gear_ + b_m_ * omega_m;
      out_t0[i] = motor_->amplitude(omega_m);
    }
  }

  /// How far the floor forces `lam` at node `nd` are outside the grip and lift bounds, <= 0
  /// inside: the largest of grip_k - (1 - r_g) mu over the three contacts and (r_g N_k,rest - N_k) /
  /// N_k,rest (each contact keeps the grip reserve's fraction of its load at rest: a contact that
  /// carries almost nothing lifts on the first disturbance). +inf where the loads are
  /// indeterminate. \param[out] lift set when a load term is the largest.
  double contact_excess(const Node &nd, const Vector5<double> &lam, bool &lift) const {
    // The loads are affine in lambda at a caster angle (docs/model.md section 10; Node::normal_map), the
    // grips as contact_loads() forms them.
    const double inf = std::numeric_limits<double>::infinity();
    const Vector3<double> N = Vector3<double>(nd.rest[0], nd.rest[1], nd.rest[2]) + nd.normal_map * lam;
    const double rg = limits_.grip_reserve;
    const double load =
        std::max((rg * nd.rest[0] - N[0]) / nd.rest[0],
                 std::max((rg * nd.rest[1] - N[1]) / nd.rest[1], (rg * nd.rest[2] - N[2]) / nd.rest[2]));
    double g = inf;
    if (N[0] > 0.0 && N[1] > 0.0 && N[2] > 0.0) {
      const double both = N[0] + N[1];
      const double lr = N[0] / both * lam[LATERAL], ll = N[1] / both * lam[LATERAL];
      g = std::max(std::sqrt(lam[RIGHT_ROLL] * lam[RIGHT_ROLL] + lr * lr) / N[0],
                   std::sqrt(lam[LEFT_ROLL] * lam[LEFT_ROLL] + ll * ll) / N[1]);
      g = std::max(
          g,
          std::sqrt(lam[CASTER_ROLL] * lam[CASTER_ROLL] + lam[CASTER_LATERAL] * lam[CASTER_LATERAL]) / N[2]);
      g -= grip_bound();
    }
    lift = !(g < inf) || load >= g;
    return g < inf ? std::max(g, load) : inf;
  }

  /// contact_excess() of the plan's floor forces at (node, x, w), and with the ringing limit on,
  /// the largest of it over the four corners of the motor torques' swing about the plan: each
  /// wheel's torque off by +-N a T_0 (a the ringing allowance), which the rigid robot follows
  /// with etadot off by H^-1 dtau and the floor forces off by the map of Node::swing.
  double grip_excess(const Node &nd, double x, double w, bool *lift = nullptr) const {
    const Vector5<double> lam = nd.lam_w * w + nd.lam_x * x + nd.lam_v * std::sqrt(x);
    bool l = false;
    double worst = contact_excess(nd, lam, l);
    if (ringing_) {
      const double v = std::sqrt(x);
      const double sr = gear_ * ringing_allowance() * motor_->amplitude(gear_ * nd.c[0] * v);
      const double sl = gear_ * ringing_allowance() * motor_->amplitude(gear_ * nd.c[1] * v);
      for (int corner = 0; corner < 4; ++corner) {
        const Vector2<double> dtau((corner & 1) ? sr : -sr, (corner & 2) ? sl : -sl);
        bool lc = false;
        const double e = contact_excess(nd, lam + nd.swing * dtau, lc);
        if (e > worst) worst = e, l = lc;
      }
    }
    if (lift) *lift = l;
    return worst;
  }
  double grip_bound() const { return (1.0 - limits_.grip_reserve) * model_.params().friction.ground_mu; }
  bool lifted(const Node &nd, double x, double w) const {
    bool lift = false;
    grip_excess(nd, x, w, &lift);
    return lift;
  }

  /// The admissible interval of w at node k and speed x (steady constraints).
  /// \param upper false when only the lower end is wanted (the grip's upper edge is not located).
  Interval admissible(int k, double x, bool upper = true) const {
    const Node &nd = nodes_[std::size_t(k)];
    Interval I;
    if (x > nd.x_rate * (1.0 + 1e-12)) {
      I.lower(std::numeric_limits<double>::infinity(), Bound::WheelRate);
      I.upper(-std::numeric_limits<double>::infinity(), Bound::WheelRate);
      return I;
    }
    for (int i = 0; i < 2; ++i)
      I.linear(nd.c[i], nd.dc[i] * x, limits_.max_wheel_accel, Bound::WheelAccel);
    if (opt_.constraints.torque) {
      const double v = std::sqrt(x);
      for (int i = 0; i < 2; ++i) {
        const double omega_m = gear_ * nd.c[i] * v;
        const double B = (1.0 - limits_.torque_reserve) * motor_->amplitude(omega_m);
        I.linear(nd.tau_w[i] / gear_, (nd.tau_x[i] * x + nd.tau_v[i] * v) / gear_ + b_m_ * omega_m, B,
                 Bound::Torque);
      }
    }
    if (opt_.constraints.grip && !I.empty()) grip_interval(nd, x, I, upper);
    return I;
  }

  /// Narrows I to where the grip and lift hold (the loads are affine in w; the grip a ratio of
  /// affine functions, quasi-convex in w on this robot: its feasible set is taken as an interval,
  /// found around its best point by bisection).
  void grip_interval(const Node &nd, double x, Interval &I, bool upper = true) const {
    const auto f = [&](double w) { return grip_excess(nd, x, w); };
    const double flo = f(I.lo), fhi = f(I.hi);
    if (flo <= 0.0 && fhi <= 0.0) return;
    // A feasible point: golden-section search for the smallest excess on [lo, hi].
    double a = I.lo, b = I.hi;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double best = flo <= fhi ? a : b, fbest = std::min(flo, fhi);
    // The node's last feasible point first: the queries at one node (bisections in x, the
    // look-ahead's braking runs) come in nearby speeds, where it is usually still feasible.
    double &hint = hint_[std::size_t(&nd - nodes_.data())];
    if (fbest > 0.0 && hint > I.lo && hint < I.hi) {
      const double fh = f(hint);
      if (fh < fbest) best = hint, fbest = fh;
    }
    if (fbest > 0.0) {
      double c1 = b - g * (b - a), c2 = a + g * (b - a), f1 = f(c1), f2 = f(c2);
      for (int it = 0; it < 60 && (b - a) > 1e-12 * (1.0 + std::fabs(a) + std::fabs(b)); ++it) {
        if (f1 <= f2) {
          b = c2, c2 = c1, f2 = f1, c1 = b - g * (b - a), f1 = f(c1);
        } else {
          a = c1, c1 = c2, f1 = f2, c2 = a + g * (b - a), f2 = f(c2);
        }
        if (std::min(f1, f2) <= 0.0) break;
      }
      if (f1 <= f2)
        best = c1, fbest = f1;
      else
        best = c2, fbest = f2;
    }
    if (fbest <= 0.0) hint = best;
    if (!(fbest <= 0.0)) {
      const Bound by = lifted(nd, x, best) ? Bound::Lift : Bound::Grip;
      I.lower(std::numeric_limits<double>::infinity(), by);
      I.upper(-std::numeric_limits<double>::infinity(), by);
      return;
    }
    // The edge between in (f <= 0) and out (f > 0): regula falsi with the Illinois halving (the
    // excess is nearly linear in w there: a few steps), bisection where f is infinite (a lift).
    const auto edge = [&](double in, double out, double fin, double fout) {
      int side = 0;
      for (int it = 0; it < 100 && std::fabs(out - in) > 1e-9 * (1.0 + std::fabs(in) + std::fabs(out));
           ++it) {
        double mid = std::isfinite(fout) && std::isfinite(fin) && fout > fin
                         ? in + (out - in) * (-fin) / (fout - fin)
                         : 0.5 * (in + out);
        if (!(std::fabs(mid - in) > 0.0 && std::fabs(out - mid) > 0.0)) mid = 0.5 * (in + out);
        const double fm = f(mid);
        if (fm <= 0.0) {
          in = mid, fin = fm;
          if (side == -1) fout *= 0.5;
          side = -1;
        } else {
          out = mid, fout = fm;
          if (side == 1) fin *= 0.5;
          side = 1;
        }
      }
      return in;
    };
    if (flo > 0.0) {
      const double lo = edge(best, I.lo, fbest, flo);
      I.lower(lo, lifted(nd, x, 0.5 * (lo + I.lo) - 1e-9 * std::fabs(I.lo)) ? Bound::Lift : Bound::Grip);
    }
    if (fhi > 0.0 && upper) {
      const double hi = edge(best, I.hi, fbest, fhi);
      I.upper(hi, lifted(nd, x, 0.5 * (hi + I.hi)) ? Bound::Lift : Bound::Grip);
    }
  }

  /// The maximum velocity curve: the largest x at each node with a non-empty admissible set.
  void mvc() {
    for (int k = 0; k <= n_; ++k) {
      Node &nd = nodes_[std::size_t(k)];
      const double top = std::isfinite(nd.x_rate) ? nd.x_rate : 1e6;
      Interval I = admissible(k, top);
      if (!I.empty()) {
        nd.mvc = top;
        nd.mvc_by = Bound::WheelRate;
        continue;
      }
      Interval I0 = admissible(k, 0.0);
      if (I0.empty())
        throw Infeasible("the robot cannot even start within the limits: at rest at arc length " +
                         num(nd.pt.s) + " m the " + bound_name(I0.hi_by) +
                         " bound leaves no admissible acceleration");
      double lo = 0.0, hi = top;
      Bound by = I.hi_by != Bound::None ? I.hi_by : I.lo_by;
      for (int it = 0; it < 100 && hi - lo > 1e-10 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        Interval J = admissible(k, mid);
        if (J.empty()) {
          hi = mid;
          by = J.lo_by == J.hi_by ? J.lo_by : (J.lo_by == Bound::WheelAccel ? J.hi_by : J.lo_by);
        } else {
          lo = mid;
        }
      }
      nd.mvc = lo;
      nd.mvc_by = by;
    }
  }

  /// The speed limit of each constraint alone at every point (for the plot of docs/planning.md):
  /// the largest sdot at which the admissible set is not empty with the wheel limits and that
  /// constraint only (bisection in x as mvc()); inf where the constraint is off or never binds.
  void speed_limits(PlanResult &res) {
    const Constraints all = opt_.constraints;
    const bool ring = ringing_;
    const auto limit = [&](int k) {
      const Node &nd = nodes_[std::size_t(k)];
      const double top = std::isfinite(nd.x_rate) ? nd.x_rate : 1e6;
      if (!admissible(k, top).empty()) return std::numeric_limits<double>::infinity();
      double lo = 0.0, hi = top;
      for (int it = 0; it < 100 && hi - lo > 1e-10 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (admissible(k, mid).empty() ? hi : lo) = mid;
      }
      return std::sqrt(lo);
    };
    for (int k = 0; k <= n_; ++k) {
      PlanPoint &p = res.points[std::size_t(k)];
      const Node &nd = nodes_[std::size_t(k)];
      p.sdot_limit[0] = std::sqrt(nd.x_rate);
      p.sdot_limit[3] = std::sqrt(nd.mvc);
      p.sdot_limit[2] = p.sdot_limit[4] = std::numeric_limits<double>::infinity();
      opt_.constraints = {false, false, false};
      ringing_ = false;
      p.sdot_limit[1] = limit(k);
      if (all.torque) {
        opt_.constraints = {true, false, false};
        p.sdot_limit[2] = limit(k);
      }
      if (all.grip) {
        opt_.constraints = {false, true, all.ringing};
        ringing_ = ring;
        p.sdot_limit[4] = limit(k);
      }
      opt_.constraints = all;
      ringing_ = ring;
    }
  }

  /// Can node k at speed x reach [0, K_{k+1}] at the next node within its steady bounds?
  bool reaches(int k, double x, double knext) const {
    const Interval I = admissible(k, x);
    if (I.empty()) return false;
    return I.lo <= (knext - x) / (2.0 * h(k)) && I.hi >= -x / (2.0 * h(k));
  }

  void backward() {
    K_.assign(std::size_t(n_) + 1, 0.0);
    K_[std::size_t(n_)] = 0.0;
    for (int k = n_ - 1; k >= 0; --k) {
      const Node &nd = nodes_[std::size_t(k)];
      const double knext = K_[std::size_t(k) + 1];
      if (reaches(k, nd.mvc, knext)) {
        K_[std::size_t(k)] = nd.mvc;
        continue;
      }
      if (!reaches(k, 0.0, knext)) {
        K_[std::size_t(k)] = -1.0; // nothing from here reaches the end: reported by forward()
        continue;
      }
      double lo = 0.0, hi = nd.mvc;
      for (int it = 0; it < 100 && hi - lo > 1e-11 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (reaches(k, mid, knext) ? lo : hi) = mid;
      }
      K_[std::size_t(k)] = lo;
    }
  }

  /// The normalised loads l_i = (tau_i/N + b_m omega_m) / T_0 at (node, x, w): a_i w + b_i.
  void load_line(const Node &nd, double x, double a[2], double b[2]) const {
    double l0[2], l1[2], t0[2];
    loads(nd, x, 0.0, l0, t0);
    loads(nd, x, 1.0, l1, t0);
    for (int i = 0; i < 2; ++i) {
      const double T = t0[i] > 0.0 ? t0[i] : std::numeric_limits<double>::min();
      a[i] = (l1[i] - l0[i]) / T;
      b[i] = l0[i] / T;
    }
  }

  /// The load-rate limit rho [1/s] at node k and speed x (file comment).
  double ringing_rate(int k, double x) const {
    const Node &nd = nodes_[std::size_t(k)];
    double t0 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 2; ++i)
      t0 = std::min(t0, motor_->amplitude(gear_ * nd.c[i] * std::sqrt(x)));
    const double top = 1.0 - limits_.torque_reserve;
    const double omega_n = std::sqrt(teeth_ * gear_ * gear_ * t0 * std::sqrt(1.0 - top * top) / nd.inertia);
    return ringing_allowance() * omega_n / 2.0;
  }

  /// The largest step of the normalised load at one grid point [1]: a quarter of the ringing
  /// allowance (a step rings with its own amplitude).
  double ringing_step() const { return ringing_allowance() / 4.0; }
  /// The ringing allowance: the largest swing of the normalised load about its plan the ringing
  /// limit admits, a quarter of the torque reserve [1] (0 without the limit).
  double ringing_allowance() const { return ringing_ ? limits_.torque_reserve / 4.0 : 0.0; }

  /// Narrows I to the loads within `reach` of `prev` (normalised).
  void rate_interval(int k, double x, const double prev[2], double reach, Interval &I) const {
    double a[2], b[2];
    load_line(nodes_[std::size_t(k)], x, a, b);
    for (int i = 0; i < 2; ++i)
      I.linear(a[i], b[i] - prev[i], reach, Bound::Ringing);
  }

  /// Time of the interval from x0 to x1 over ds [s].
  double interval_time(int k, double x0, double x1) const {
    const double v = std::sqrt(std::max(x0, 0.0)) + std::sqrt(std::max(x1, 0.0));
    return v > 0.0 ? 2.0 * h(k) / v : std::numeric_limits<double>::infinity();
  }

  /// Lower bound of w that keeps x >= 0 over one interval.
  double keep_positive(int k, double x) const { return -x / (2.0 * h(k)); }

  /// From node j at speed x with the previous loads `prev` held for `dt` seconds: does the
  /// hardest braking the load-rate limit allows stay within K until the steady deceleration bound
  /// is reached?
  bool safe(int j, double x, const double prev_in[2], double dt) const {
    double prev[2] = {prev_in[0], prev_in[1]};
    double elapsed = 0.0;
    const double horizon = 6.0 / std::max(ringing_rate_min_, 1e-6);
    for (; j <= n_; ++j) {
      if (x > K_[std::size_t(j)] * (1.0 + 1e-9) + 1e-15) return false;
      if (j == n_) return true;
      Interval I = admissible(j, x, false);
      if (I.empty()) return false;
      const double steady_lo = std::max(I.lo, keep_positive(j, x));
      rate_interval(j, x, prev, std::min(ringing_step(), ringing_rate(j, x) * dt), I);
      if (I.empty()) return false;
      const double w = std::max(I.lo, keep_positive(j, x));
      if (w <= steady_lo * (1.0 + 1e-12) + 1e-15) return true; // at the steady bound, below K
      double a[2], b[2];
      load_line(nodes_[std::size_t(j)], x, a, b);
      for (int i = 0; i < 2; ++i)
        prev[i] = a[i] * w + b[i];
      const double xn = std::max(0.0, x + 2.0 * w * h(j));
      dt = interval_time(j, x, xn);
      elapsed += dt;
      x = xn;
      if (elapsed > horizon) return x <= K_[std::size_t(j) + 1];
    }
    return true;
  }

  PlanResult forward() {
    PlanResult res;
    res.length = path_.length();
    res.reverse = e_ < 0.0;
    res.constraints = opt_.constraints;
    if (ringing_) {
      ringing_rate_min_ = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= n_; ++k)
        ringing_rate_min_ = std::min(ringing_rate_min_, ringing_rate(k, 0.0));
      res.ringing_rate_min = ringing_rate_min_;
    }
    if (K_[0] < 0.0 || !reaches(0, 0.0, K_[1])) {
      const Interval I = admissible(0, 0.0);
      throw Infeasible("the robot cannot even start within the limits: at rest at the start the " +
                       std::string(bound_name(I.hi_by != Bound::None ? I.hi_by : I.lo_by)) +
                       " bound leaves no acceleration that reaches the end");
    }
    res.points.assign(std::size_t(n_) + 1, PlanPoint{});
    double x = 0.0, t = 0.0;
    double prev[2] = {0.0, 0.0}, dt_prev = 0.0;
    for (int k = 0; k <= n_; ++k) {
      const Node &nd = nodes_[std::size_t(k)];
      PlanPoint &pp = res.points[std::size_t(k)];
      pp.s = nd.pt.s;
      pp.t = t;
      pp.x = nd.pt.x;
      pp.y = nd.pt.y;
      pp.psi = nd.pt.phi + (e_ < 0.0 ? tracking::pi<double>() : 0.0);
      pp.sigma = nd.sigma;
      pp.sdot = std::sqrt(x);
      for (int i = 0; i < 2; ++i)
        pp.eta[i] = nd.c[i] * pp.sdot;
      if (k == n_) break;
      const double knext = K_[std::size_t(k) + 1];
      Interval I = admissible(k, x);
      if (I.empty() || K_[std::size_t(k)] < 0.0)
        throw Infeasible("no admissible motion at arc length " + num(nd.pt.s) + " m: the " +
                         bound_name(I.hi_by) + " bound");
      const Interval steady = I;
      I.upper((knext - x) / (2.0 * h(k)), Bound::None); // None: the braking curve ahead
      I.lower(keep_positive(k, x), Bound::None);
      double w;
      if (ringing_) {
        Interval R = I;
        // A load step at a grid point rings as a step does: at most ringing_step() each, and
        // within a ramp at most rho times the interval before.
        const double reach = k == 0 ? ringing_step() : std::min(ringing_step(), ringing_rate(k, x) * dt_prev);
        rate_interval(k, x, prev, reach, R);
        if (R.empty()) {
          // The load cannot move as far as the steady bounds ask: take the nearest end of I; a gap
          // above rounding is a jump the ringing limit does not cover (listed).
          Interval Q;
          rate_interval(k, x, prev, reach, Q);
          const bool above = Q.lo > I.hi;
          w = above ? I.hi : I.lo;
          const double gap = above ? Q.lo - I.hi : I.lo - Q.hi;
          double a[2], b[2];
          load_line(nd, x, a, b);
          // a load jump above 1e-6 of T_0 (the bisections' rounding is far below) is listed
          if (gap * std::max(std::fabs(a[0]), std::fabs(a[1])) > 1e-6)
            res.ringing_relaxed_at.push_back(nd.pt.s);
          pp.bound = above ? I.hi_by : I.lo_by;
        } else {
          const auto try_w = [&](double ww) {
            double a[2], b[2], l[2];
            load_line(nd, x, a, b);
            for (int i = 0; i < 2; ++i)
              l[i] = a[i] * ww + b[i];
            const double xn = std::max(0.0, x + 2.0 * ww * h(k));
            return safe(k + 1, xn, l, interval_time(k, x, xn));
          };
          if (try_w(R.hi)) {
            w = R.hi;
            pp.bound = R.hi_by;
          } else if (!try_w(R.lo)) {
            res.ringing_relaxed_at.push_back(nd.pt.s);
            w = R.lo;
            pp.bound = R.lo_by;
          } else {
            double lo = R.lo, hi = R.hi;
            for (int it = 0; it < 50 && hi - lo > 1e-12 * (1.0 + std::fabs(hi)); ++it) {
              const double mid = 0.5 * (lo + hi);
              (try_w(mid) ? lo : hi) = mid;
            }
            w = lo;
            pp.bound = Bound::Ringing;
          }
        }
      } else {
        w = I.hi;
        pp.bound = I.hi_by;
      }
      // What binds: on the braking curve ahead (None), the bound of the steady lower end.
      if (pp.bound == Bound::None) pp.bound = steady.lo_by;
      if (x >= nd.mvc * (1.0 - 1e-6) && nd.mvc > 0.0) pp.bound = nd.mvc_by;
      pp.sddot = w;
      for (int i = 0; i < 2; ++i)
        pp.etadot[i] = nd.c[i] * w + nd.dc[i] * x;
      double l[2], t0[2];
      loads(nd, x, w, l, t0);
      for (int i = 0; i < 2; ++i) {
        pp.tau[i] = nd.tau_w[i] * w + nd.tau_x[i] * x + nd.tau_v[i] * std::sqrt(x);
        pp.load[i] = opt_.constraints.torque ? l[i] / t0[i] : 0.0;
        prev[i] = pp.load[i];
      }
      {
        const Vector5<double> lam = nd.lam_w * w + nd.lam_x * x + nd.lam_v * std::sqrt(x);
        const ContactLoads cl = contact_loads(model_, nd.sigma, lam);
        pp.max_grip = std::max(cl.grip_r, std::max(cl.grip_l, cl.grip_caster));
      }
      const double xn = std::min(std::max(0.0, x + 2.0 * w * h(k)), std::max(knext, 0.0));
      if (x <= 0.0 && xn <= 0.0)
        throw Infeasible("the robot cannot move on from rest at arc length " + num(nd.pt.s) + " m: the " +
                         bound_name(steady.hi_by) + " bound leaves no acceleration");
      dt_prev = interval_time(k, x, xn);
      t += dt_prev;
      x = xn;
    }
    res.points.back().bound = res.points[res.points.size() - 2].bound;
    res.duration = t;
    // Stretches: consecutive points with the same bound.
    for (std::size_t k = 0; k + 1 < res.points.size(); ++k) {
      const PlanPoint &a = res.points[k], &b = res.points[k + 1];
      if (res.stretches.empty() || res.stretches.back().bound != a.bound)
        res.stretches.push_back({a.bound, a.s, b.s, a.t, b.t});
      else
        res.stretches.back().s1 = b.s, res.stretches.back().t1 = b.t;
    }
    return res;
  }

  static std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
  }

  const DriveModel &model_;
  const Path &path_;
  Limits limits_;
  PlanOptions opt_;
  double e_;
  std::optional<StepperMotor> motor_;
  double gear_ = 1.0, b_m_ = 0.0, teeth_ = 1.0;
  bool ringing_ = false;
  double ringing_rate_min_ = 0.0;
  int n_ = 0;
  std::vector<double> grid_; ///< s_0 = 0 < s_1 < ... < s_N = length [m]
  std::vector<Node> nodes_;
  std::vector<double> K_;
  mutable std::vector<double> hint_; ///< per node, the last feasible w of grip_interval() [m/s^2]
};

/// The time-optimal plan along `path` (Planner's method). \throws as Planner does.
inline PlanResult plan(const DriveModel &model, const Path &path, bool reverse, const Limits &limits,
                       const PlanOptions &options = {}) {
  Planner p(model, path, reverse, limits, options);
  return p.run();
}

} // namespace plan
} // namespace ricimaf
