/// \file stepper_report.hpp
/// \brief What a run of the stepper-driven robot adds to its table and its report (docs/model.md
///        section 13, docs/files.md "Stepper drives"): the stepper columns of `drive`, the torque
///        limit columns of `inverse`, the per-motor pole-slip report and the report of where a
///        commanded motion needs more torque than the motors give. Part of `ricimaf::run`.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "ricimaf/run/recorder.hpp"
#include "ricimaf/run/summary.hpp"
#include "ricimaf/stepper_drive.hpp"

namespace ricimaf {
namespace run {

/// The commanded wheel angles theta_cmd(t) [rad] (right, left) of a run.
using CommandAngles = std::function<Vector2<double>(double t)>;
/// The commanded wheel rates eta_cmd(t) [rad/s] (right, left) of a run.
using CommandRates = std::function<Vector2<double>(double t)>;

/// Appends the 8 stepper columns of docs/files.md `drive`: theta_cmd_r, theta_cmd_l [rad],
/// load_angle_r, load_angle_l [electrical rad, not wrapped], lost_steps_r, lost_steps_l [full
/// steps, integers], torque_limit_r, torque_limit_l [N m: N T_0(omega_m) at the wheel, or, when
/// `torque_limit` is given, what it says of the row: with the phase currents as states (docs/model.md
/// section 15) N K_m |i|, the torque the present current amplitude can give].
inline Recorder &
add_stepper_columns(Recorder &rec, const CommandAngles &theta_cmd, const StepperPair &motors,
                    std::function<Vector2<double>(const TrajectoryRow &)> torque_limit = {}) {
  const char *side[2] = {"_r", "_l"};
  for (int i = 0; i < 2; ++i)
    rec.add(std::string("theta_cmd") + side[i], "rad",
            [theta_cmd, i](const TrajectoryRow &r) { return theta_cmd(r.t)[i]; });
  for (int i = 0; i < 2; ++i)
    rec.add(std::string("load_angle") + side[i], "rad", [theta_cmd, motors, i](const TrajectoryRow &r) {
      return motors.load_angle(theta_cmd(r.t), r.q)[i];
    });
  for (int i = 0; i < 2; ++i)
    rec.add(std::string("lost_steps") + side[i], "1", [theta_cmd, motors, i](const TrajectoryRow &r) {
      const double delta = motors.load_angle(theta_cmd(r.t), r.q)[i];
      return std::isnan(delta) ? delta : double(StepperMotor::lost_steps(delta));
    });
  for (int i = 0; i < 2; ++i) {
    if (torque_limit)
      rec.add(std::string("torque_limit") + side[i], "N m",
              [torque_limit, i](const TrajectoryRow &r) { return torque_limit(r)[i]; });
    else
      rec.add(std::string("torque_limit") + side[i], "N m",
              [motors, i](const TrajectoryRow &r) { return motors.torque_limit(r.qdot)[i]; });
  }
  return rec;
}

/// Appends torque_limit_r, torque_limit_l [N m] (`inverse` with a stepper section).
inline Recorder &add_torque_limit_columns(Recorder &rec, const StepperPair &motors) {
  rec.add("torque_limit_r", "N m",
          [motors](const TrajectoryRow &r) { return motors.torque_limit(r.qdot)[0]; });
  rec.add("torque_limit_l", "N m",
          [motors](const TrajectoryRow &r) { return motors.torque_limit(r.qdot)[1]; });
  return rec;
}

/// One motor over a `drive` run. The pole slip, the largest |delta| and the smallest margin are
/// those of the integrator's accepted steps (StepperMonitor), not of the output rows, so they do
/// not depend on output_step.
struct MotorReport {
  const char *name = "";           ///< "right" or "left"
  bool pole_slip = false;          ///< the load angle passed pi (a pole slip: steps lost; not floor slip)
  double first_pole_slip = 0.0;    ///< when |delta| first passed pi [s] (0 when it did not)
  long long lost_steps = 0;        ///< full steps lost at the last row (signed like delta)
  double max_abs_load_angle = 0.0; ///< largest |delta| over the run [electrical rad]
  double max_abs_load_angle_time = 0.0; ///< when it was reached [s]
  /// smallest 1 - |sin delta| before the first slip [1]: 0 where |delta| passed pi/2
  double min_torque_margin = 1.0;
  double min_torque_margin_time = 0.0; ///< when it was reached [s]
};

/// The two motors over a `drive` run.
struct StepperReport {
  std::array<MotorReport, 2> motors; ///< right, left
};

/// The stepper part of the one-line summary (after the base summary).
inline std::string stepper_report_text(const StepperReport &s) {
  const auto num = summary_number;
  std::string out = "; steppers:";
  for (std::size_t i = 0; i < 2; ++i) {
    const MotorReport &m = s.motors[i];
    out += std::string(i ? "," : "") + " " + m.name + " motor " +
           (m.pole_slip ? "first pole slip at t = " + num(m.first_pole_slip) + " s, "
                        : std::string("no pole slip, ")) +
           std::to_string(m.lost_steps) + " steps lost, max |load angle| " + num(m.max_abs_load_angle) +
           " rad at " + num(m.max_abs_load_angle_time) + " s, min torque margin " + num(m.min_torque_margin) +
           " at " + num(m.min_torque_margin_time) + " s";
  }
  return out;
}

/// Accumulates the StepperReport of a stepper-driven run over the integrator's accepted steps
/// (add_step(), from a runner's observe_steps()) and its rows (add(), a run_rows() observer). On
/// each step delta follows the cubic Hermite through its values and rates N_r N (eta_cmd -
/// thetadot) at the step's ends: the first slip is where |delta| first reaches pi on it, the largest
/// |delta| includes the cubic's extrema inside the step, and the margin 1 - |sin delta| before the
/// slip is 0 at the first point where |delta| reaches pi/2 (the pull-out load angle), else its
/// smallest value at the step's ends and extrema. The steps are far shorter than the rows (and the
/// load angle's ringing), so the figures no longer depend on output_step: at rows of 0.1 s a cubic
/// through the rows put stepper_lost_steps' first slip 1.3 ms early and its margin at 1 at t = 0.
///
/// A step is taken into the figures once the next one starts at its end (a step that the
/// integrator redoes shorter, at a sign change of a switching function, is replaced), or at a row
/// at or after its end; result() gives the figures up to the last row. A run whose runner reports
/// no steps is followed through its rows alone.
class StepperMonitor {
public:
  /// Follows the motors under the commanded angles theta_cmd(t) [rad] and rates eta_cmd(t) [rad/s].
  StepperMonitor(CommandAngles theta_cmd, CommandRates eta_cmd, const StepperPair &motors)
      : theta_cmd_(std::move(theta_cmd)), eta_cmd_(std::move(eta_cmd)), motors_(motors) {
    current_.motors[0].name = shown_.motors[0].name = "right";
    current_.motors[1].name = shown_.motors[1].name = "left";
  }

  /// An accepted step of the integrator over [t_start, t_end] [s], with the wheel angles (in q)
  /// and rates [rad, rad/s] at its end (the signature of run::StepObserver).
  void add_step(double t_start, double t_end, const Vector7<double> &q, const Vector2<double> &wheel_rates) {
    if (!have_end_) return; // the run's first row (t = 0) comes before any step
    if (have_pending_) {
      if (t_start >= pending_.tb) { // the next step: the pending one is final
        take(current_, pending_, pending_.tb);
        end_ = pending_end_;
      } // else the integrator redoes the pending step shorter: it is dropped
      have_pending_ = false;
    }
    pending_end_ = State{t_end, Vector2<double>(q[coord::THETA_R], q[coord::THETA_L]), wheel_rates};
    pending_ = segment(end_, pending_end_);
    have_pending_ = true;
  }

  /// A row of the run: the start of the run (its first row), the lost steps at the last row, and
  /// the figures as of this row.
  void add(const TrajectoryRow &row) {
    const State at_row{row.t, Vector2<double>(row.q[coord::THETA_R], row.q[coord::THETA_L]),
                       Vector2<double>(row.qdot[coord::THETA_R], row.qdot[coord::THETA_L])};
    if (!have_end_) {
      start(current_, at_row);
      end_ = at_row;
      have_end_ = true;
    } else {
      if (have_pending_ && pending_.tb <= row.t) {
        take(current_, pending_, pending_.tb);
        end_ = pending_end_;
        have_pending_ = false;
      }
      if (!have_pending_ && row.t > end_.t) { // no step reported up to this row: the row is the sample
        take(current_, segment(end_, at_row), row.t);
        end_ = at_row;
      }
    }
    shown_ = current_;
    if (have_pending_ && pending_.ta < row.t) take(shown_, pending_, row.t); // a step beyond the row
    const Vector2<double> delta = motors_.load_angle(theta_cmd_(row.t), row.q);
    for (int i = 0; i < 2; ++i)
      shown_.motors[std::size_t(i)].lost_steps =
          std::isnan(delta[i]) ? 0 : StepperMotor::lost_steps(delta[i]);
  }

  /// The figures up to the last row added.
  const StepperReport &result() const { return shown_; }

private:
  static constexpr double kPi = 3.14159265358979323846;

  /// The wheels at one time: angles [rad] and rates [rad/s].
  struct State {
    double t = 0.0;
    Vector2<double> theta = Vector2<double>::Zero(), rate = Vector2<double>::Zero();
  };

  /// delta over one step: the cubic Hermite through its values and rates at both ends.
  struct Segment {
    double ta = 0.0, tb = 0.0;
    Vector2<double> da = Vector2<double>::Zero(), ra = Vector2<double>::Zero(), db = Vector2<double>::Zero(),
                    rb = Vector2<double>::Zero();
    double value(int i, double t) const {
      const double h = tb - ta;
      if (!(h > 0.0)) return db[i];
      const double s = (t - ta) / h, s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * da[i] + (s3 - 2 * s2 + s) * h * ra[i] + (-2 * s3 + 3 * s2) * db[i] +
             (s3 - s2) * h * rb[i];
    }
  };

  /// delta and its rate at a state, with the command as it is now (at a step's start: after a
  /// controller's sample there; at its end: before the next).
  void delta_and_rate(const State &x, Vector2<double> &delta, Vector2<double> &rate) const {
    const Vector2<double> cmd = theta_cmd_(x.t), eta = eta_cmd_(x.t);
    const StepperMotor &m = motors_.motor();
    const double k = m.rotor_teeth() * m.gear_ratio(); // electrical rad per wheel rad
    for (int i = 0; i < 2; ++i) {
      delta[i] = m.load_angle(cmd[i], x.theta[i]);
      rate[i] = k * (eta[i] - x.rate[i]);
    }
  }

  Segment segment(const State &a, const State &b) const {
    Segment g;
    g.ta = a.t;
    g.tb = b.t;
    delta_and_rate(a, g.da, g.ra);
    delta_and_rate(b, g.db, g.rb);
    return g;
  }

  /// The figures at the run's first state.
  void start(StepperReport &r, const State &x) const {
    Vector2<double> delta, rate;
    delta_and_rate(x, delta, rate);
    for (int i = 0; i < 2; ++i) {
      MotorReport &m = r.motors[std::size_t(i)];
      const double ad = std::abs(delta[i]);
      m.max_abs_load_angle = ad;
      m.max_abs_load_angle_time = x.t;
      m.min_torque_margin = StepperMotor::torque_margin(delta[i]);
      m.min_torque_margin_time = x.t;
      if (ad > kPi) {
        m.pole_slip = true;
        m.first_pole_slip = x.t;
      }
    }
  }

  /// The first time in (g.ta, t_hi] where |delta_i| - level changes sign from its sign at ta (or
  /// is 0): scanned in 64 parts, then bisected to the resolution of t. NaN when it does not.
  static double first_cross(const Segment &g, int i, double level, double t_hi) {
    const auto side = [&](double t) { return std::abs(g.value(i, t)) - level; };
    const bool below = side(g.ta) < 0.0;
    const auto crossed = [&](double t) { return below ? side(t) >= 0.0 : side(t) <= 0.0; };
    const int n = 64;
    double lo = g.ta;
    for (int j = 1; j <= n; ++j) {
      const double t = j == n ? t_hi : g.ta + (t_hi - g.ta) * j / n;
      if (crossed(t)) {
        double hi = t;
        for (int it = 0; it < 100; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (mid <= lo || mid >= hi) break;
          (crossed(mid) ? hi : lo) = mid;
        }
        return hi;
      }
      lo = t;
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  /// The times in (ta, t_hi) where the cubic of motor i has an extremum (its derivative's roots).
  static int extrema(const Segment &g, int i, double t_hi, double out[2]) {
    const double h = g.tb - g.ta;
    if (!(h > 0.0)) return 0;
    // d/ds of the Hermite form, s = (t - ta) / h: A s^2 + B s + C
    const double dd = g.da[i] - g.db[i], hra = h * g.ra[i], hrb = h * g.rb[i];
    const double A = 6 * dd + 3 * hra + 3 * hrb, B = -6 * dd - 4 * hra - 2 * hrb, C = hra;
    double s[2];
    int n = 0;
    const double scale = std::abs(A) + std::abs(B) + std::abs(C);
    if (!(scale > 0.0)) return 0;
    if (std::abs(A) <= 1e-12 * scale) {
      if (B != 0.0) s[n++] = -C / B;
    } else {
      const double disc = B * B - 4 * A * C;
      if (disc >= 0.0) {
        const double q = -0.5 * (B + (B >= 0.0 ? 1.0 : -1.0) * std::sqrt(disc));
        s[n++] = q / A;
        if (q != 0.0) s[n++] = C / q;
      }
    }
    const double s_hi = (t_hi - g.ta) / h;
    int k = 0;
    for (int j = 0; j < n; ++j)
      if (s[j] > 0.0 && s[j] < s_hi) out[k++] = g.ta + s[j] * h;
    return k;
  }

  /// Takes the part [g.ta, t_hi] of a step into the figures of r.
  static void take(StepperReport &r, const Segment &g, double t_hi) {
    for (int i = 0; i < 2; ++i) {
      MotorReport &m = r.motors[std::size_t(i)];
      double ts[3]; // the extrema inside, then the end
      int n = extrema(g, i, t_hi, ts);
      ts[n++] = t_hi;
      double peak = 0.0;
      for (int j = 0; j < n; ++j) {
        const double ad = std::abs(g.value(i, ts[j]));
        peak = std::fmax(peak, ad);
        if (ad > m.max_abs_load_angle) {
          m.max_abs_load_angle = ad;
          m.max_abs_load_angle_time = ts[j];
        }
      }
      if (m.pole_slip) continue; // the margin counts before the first slip only
      double t_end = t_hi;
      if (peak > kPi) {
        const double tc = first_cross(g, i, kPi, t_hi);
        m.pole_slip = true;
        m.first_pole_slip = std::isnan(tc) ? t_hi : tc;
        t_end = m.first_pole_slip;
      }
      if (!(m.min_torque_margin > 0.0)) continue;
      // delta's range over [ta, t_end]: its ends and the extrema inside
      double lo = g.value(i, g.ta), hi = lo;
      const double d_end = g.value(i, t_end);
      lo = std::fmin(lo, d_end);
      hi = std::fmax(hi, d_end);
      for (int j = 0; j + 1 < n; ++j)
        if (ts[j] < t_end) {
          lo = std::fmin(lo, g.value(i, ts[j]));
          hi = std::fmax(hi, g.value(i, ts[j]));
        }
      const double half = 0.5 * kPi;
      if ((lo <= half && hi >= half) || (lo <= -half && hi >= -half)) {
        // |delta| reached the pull-out load angle pi/2 in the step: no margin left there
        const double tm = first_cross(g, i, half, t_end);
        m.min_torque_margin = 0.0;
        m.min_torque_margin_time = std::isnan(tm) ? t_end : tm;
        continue;
      }
      for (int j = 0; j < n; ++j) {
        const double t = j + 1 < n ? ts[j] : t_end;
        if (t > t_end) continue;
        const double margin = StepperMotor::torque_margin(g.value(i, t));
        if (margin < m.min_torque_margin) {
          m.min_torque_margin = margin;
          m.min_torque_margin_time = t;
        }
      }
    }
  }

  CommandAngles theta_cmd_;
  CommandRates eta_cmd_;
  StepperPair motors_;
  StepperReport current_, shown_; ///< over the steps taken; as of the last row
  bool have_end_ = false, have_pending_ = false;
  State end_, pending_end_; ///< where the steps taken end; the pending step's end
  Segment pending_;
};

/// Where a commanded motion needs more torque than a motor gives (`inverse` with a stepper
/// section), in two senses:
/// - steady: the steady torque margin 1 - |tau/N + b_m omega_m| / T_0(omega_m) of
///   StepperMotorTpl::steady_torque_margin() below 0: no load angle holds that torque;
/// - sudden: the step from one row's torque to the next (at a breakpoint the command's slope, and
///   so the torque, jumps) throws the rotor past its unstable equilibrium. With the steady load
///   angles delta_a before and delta_b after (sin delta = (tau/N + b_m omega_m) / T_0) and the
///   damping neglected, the rotor swings about delta_b and escapes unless it turns back before
///   pi - delta_b, i.e. unless (the equal-area criterion, normalised by T_0)
///     cos delta_a + cos delta_b - sin delta_b (pi - delta_a - delta_b) >= 0.
///   From rest (delta_a = 0) that allows a sudden load of 72.5 % of T_0: the classic dynamic
///   limit of a synchronous machine. The first row is a step from delta = 0 (docs/model.md section 13:
///   the rotors start at the commanded angle). Conservative, since b_m damps the swing;
/// - little reserve: a steady margin in [0, kTorqueReserve). Neither check above sees the lag the
///   load angle's ringing adds to a load that keeps growing (a fast ramp): stepper_stall's right
///   motor slips with a steady margin of 0.126 all along, the left holds with 0.424. A motion
///   with less than this reserve may lose steps: run `drive` to know (docs/stepper.md).
/// The steady torque margin below which `inverse` warns that a motor may lose steps in the
/// transient (TorqueNeedReport); the default reserve of the firmware's torque check too.
inline constexpr double kTorqueReserve = 0.3;

/// The torque a motion needs against what the motors give (`inverse` with a stepper section; docs/model.md
/// section 13).
struct TorqueNeedReport {
  /// One motor's figures.
  struct Motor {
    const char *name = "";        ///< "right" or "left"
    long rows_over = 0;           ///< rows whose torque no load angle holds (steady margin < 0)
    double first_over = 0.0;      ///< the first of them [s]
    long rows_sudden = 0;         ///< rows whose step from the row before fails the equal-area criterion
    double first_sudden = 0.0;    ///< the first of them [s]
    long rows_low = 0;            ///< rows with a steady margin in [0, kTorqueReserve)
    double first_low = 0.0;       ///< the first of them [s]
    double min_margin = 1.0;      ///< smallest steady margin over the run [1]
    double min_margin_time = 0.0; ///< [s]
  };
  std::array<Motor, 2> motors; ///< right, left
};

/// The torque-need part of the one-line summary of `inverse`.
inline std::string torque_need_text(const TorqueNeedReport &s) {
  const auto num = summary_number;
  std::string over, sudden, low, margins;
  for (std::size_t i = 0; i < 2; ++i) {
    const TorqueNeedReport::Motor &m = s.motors[i];
    if (m.rows_over > 0)
      over += std::string(over.empty() ? "" : ", ") + m.name + " motor from t = " + num(m.first_over) +
              " s (" + std::to_string(m.rows_over) + " rows)";
    if (m.rows_sudden > 0)
      sudden += std::string(sudden.empty() ? "" : ", ") + m.name + " motor from t = " + num(m.first_sudden) +
                " s (" + std::to_string(m.rows_sudden) + " rows)";
    if (m.rows_low > 0)
      low += std::string(low.empty() ? "" : ", ") + m.name + " motor from t = " + num(m.first_low) + " s (" +
             std::to_string(m.rows_low) + " rows)";
    margins += std::string(i ? ", " : "") + m.name + " " + num(m.min_margin) + " at " +
               num(m.min_margin_time) + " s";
  }
  return "; more torque than the motors give (they would lose steps): " + (over.empty() ? "none" : over) +
         "; torque steps that throw a rotor out of step (equal-area criterion): " +
         (sudden.empty() ? "none" : sudden) + "; steady margin below " + num(kTorqueReserve) +
         " (may lose steps in the transient: run drive): " + (low.empty() ? "none" : low) +
         "; min steady torque margin " + margins;
}

/// Accumulates the TorqueNeedReport over the rows of an `inverse` run (a run_rows() observer).
class TorqueNeedMonitor {
public:
  /// Compares the rows' torques with what `motors` give.
  explicit TorqueNeedMonitor(const StepperPair &motors) : motors_(motors) {
    r_.motors[0].name = "right";
    r_.motors[1].name = "left";
  }
  /// Adds a row.
  void add(const TrajectoryRow &row) {
    const int wheel[2] = {coord::THETA_R, coord::THETA_L};
    const StepperMotor &m = motors_.motor();
    for (std::size_t i = 0; i < 2; ++i) {
      TorqueNeedReport::Motor &rep = r_.motors[i];
      const double tau = row.tau[int(i)], rate = row.qdot[wheel[i]];
      const double margin = m.steady_torque_margin(tau, rate);
      // the steady load angle: sin delta = 1 - margin with the sign of the shaft torque it holds
      const double shaft = tau / m.gear_ratio() + m.parameters().damping * m.gear_ratio() * rate;
      const double s = margin < 0.0 ? 1.0 : 1.0 - margin;
      const double delta = std::asin(std::fmin(1.0, s)) * (shaft < 0.0 ? -1.0 : 1.0);
      if (margin < 0.0) {
        if (rep.rows_over == 0) rep.first_over = row.t;
        ++rep.rows_over;
      } else {
        if (!holds_step(prev_delta_[i], delta)) {
          if (rep.rows_sudden == 0) rep.first_sudden = row.t;
          ++rep.rows_sudden;
        }
        if (margin < kTorqueReserve) {
          if (rep.rows_low == 0) rep.first_low = row.t;
          ++rep.rows_low;
        }
      }
      if (first_ || margin < rep.min_margin) {
        rep.min_margin = margin;
        rep.min_margin_time = row.t;
      }
      prev_delta_[i] = delta;
    }
    first_ = false;
  }
  /// The figures up to the last row.
  const TorqueNeedReport &result() const { return r_; }

  /// The equal-area criterion (TorqueNeedReport) for a sudden step of the steady load angle from
  /// delta_a to delta_b [electrical rad], in the direction the rotor swings.
  static bool holds_step(double delta_a, double delta_b) {
    if (delta_b == delta_a) return true;
    const double dir = delta_b > delta_a ? 1.0 : -1.0, a = dir * delta_a, b = dir * delta_b;
    return std::cos(a) + std::cos(b) - std::sin(b) * (3.14159265358979323846 - a - b) >= 0.0;
  }

private:
  StepperPair motors_;
  TorqueNeedReport r_;
  std::array<double, 2> prev_delta_{{0.0, 0.0}};
  bool first_ = true;
};

} // namespace run
} // namespace ricimaf
