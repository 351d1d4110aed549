/// \file stepper_report.hpp
/// \brief What a run of the stepper-driven robot adds to its table and its report (MODEL.md
///        section 13, INTERFACE.md "Stepper drives"): the stepper columns of `drive`, the torque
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

/// Appends the 8 stepper columns of INTERFACE.md `drive`: theta_cmd_r, theta_cmd_l [rad],
/// load_angle_r, load_angle_l [electrical rad, not wrapped], lost_steps_r, lost_steps_l [full
/// steps, integers], torque_limit_r, torque_limit_l [N m: N T_0(omega_m) at the wheel].
inline Recorder &add_stepper_columns(Recorder &rec, const CommandAngles &theta_cmd,
                                     const StepperPair &motors) {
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
  for (int i = 0; i < 2; ++i)
    rec.add(std::string("torque_limit") + side[i], "N m",
            [motors, i](const TrajectoryRow &r) { return motors.torque_limit(r.qdot)[i]; });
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

/// One motor over a `drive` run.
struct MotorReport {
  const char *name = "";
  bool slipped = false;            ///< the load angle passed pi (a pole slip)
  double first_slip = 0.0;         ///< when |delta| first passed pi [s] (cubic Hermite between rows)
  long long lost_steps = 0;        ///< full steps lost at the last row (signed like delta)
  double max_abs_load_angle = 0.0; ///< largest |delta| over the rows [electrical rad]
  double max_abs_load_angle_time = 0.0;
  double min_torque_margin = 1.0; ///< smallest 1 - |sin delta| over the rows before the first slip
  double min_torque_margin_time = 0.0;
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
    out +=
        std::string(i ? "," : "") + " " + m.name + " motor " +
        (m.slipped ? "first pole slip at t = " + num(m.first_slip) + " s, " : std::string("no pole slip, ")) +
        std::to_string(m.lost_steps) + " steps lost, max |load angle| " + num(m.max_abs_load_angle) +
        " rad at " + num(m.max_abs_load_angle_time) + " s, min torque margin " + num(m.min_torque_margin) +
        " at " + num(m.min_torque_margin_time) + " s";
  }
  return out;
}

/// Accumulates the StepperReport of a `drive` run over its rows (a run_rows() observer). A pole
/// slip between two rows is timed on the cubic Hermite interpolant of delta, whose rate is
/// N_r N (eta_cmd - thetadot).
class StepperMonitor {
public:
  StepperMonitor(CommandAngles theta_cmd, CommandRates eta_cmd, const StepperPair &motors)
      : theta_cmd_(std::move(theta_cmd)), eta_cmd_(std::move(eta_cmd)), motors_(motors) {
    r_.motors[0].name = "right";
    r_.motors[1].name = "left";
  }

  void add(const TrajectoryRow &row) {
    const Vector2<double> delta = motors_.load_angle(theta_cmd_(row.t), row.q);
    const Vector2<double> eta = eta_cmd_(row.t);
    const double k = motors_.motor().rotor_teeth() * motors_.motor().gear_ratio();
    const Vector2<double> rate(k * (eta[0] - row.qdot[coord::THETA_R]),
                               k * (eta[1] - row.qdot[coord::THETA_L]));
    for (int i = 0; i < 2; ++i) {
      MotorReport &m = r_.motors[std::size_t(i)];
      const double d = delta[i], ad = std::abs(d);
      if (!m.slipped && have_prev_ && ad > kPi) {
        m.slipped = true;
        m.first_slip = crossing(prev_t_, prev_delta_[i], prev_rate_[i], row.t, d, rate[i]);
      } else if (!m.slipped && !have_prev_ && ad > kPi) {
        m.slipped = true;
        m.first_slip = row.t;
      }
      if (ad > m.max_abs_load_angle || !have_prev_) {
        m.max_abs_load_angle = ad;
        m.max_abs_load_angle_time = row.t;
      }
      const double margin = StepperMotor::torque_margin(d);
      if (!m.slipped && (margin < m.min_torque_margin || !have_prev_)) {
        m.min_torque_margin = margin;
        m.min_torque_margin_time = row.t;
      }
      m.lost_steps = StepperMotor::lost_steps(d);
    }
    prev_t_ = row.t;
    prev_delta_ = delta;
    prev_rate_ = rate;
    have_prev_ = true;
  }

  const StepperReport &result() const { return r_; }

private:
  static constexpr double kPi = 3.14159265358979323846;

  /// The first time in [ta, tb] where |delta| reaches pi on the cubic Hermite of (delta, rate) at
  /// both ends (tb when it is not bracketed: the slip happened at the row).
  static double crossing(double ta, double da, double ra, double tb, double db, double rb) {
    const double h = tb - ta;
    auto value = [&](double t) {
      const double s = (t - ta) / h, s2 = s * s, s3 = s2 * s;
      return (2 * s3 - 3 * s2 + 1) * da + (s3 - 2 * s2 + s) * h * ra + (-2 * s3 + 3 * s2) * db +
             (s3 - s2) * h * rb;
    };
    // scan for the first point past pi, then bisect
    const int n = 64;
    double lo = ta;
    for (int j = 1; j <= n; ++j) {
      const double t = ta + h * j / n;
      if (std::abs(value(t)) > kPi) {
        double hi = t;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          (std::abs(value(mid)) > kPi ? hi : lo) = mid;
        }
        return hi;
      }
      lo = t;
    }
    return tb;
  }

  CommandAngles theta_cmd_;
  CommandRates eta_cmd_;
  StepperPair motors_;
  StepperReport r_;
  bool have_prev_ = false;
  double prev_t_ = 0.0;
  Vector2<double> prev_delta_ = Vector2<double>::Zero(), prev_rate_ = Vector2<double>::Zero();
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
///   limit of a synchronous machine. The first row is a step from delta = 0 (MODEL.md section 13:
///   the rotors start at the commanded angle). Conservative, since b_m damps the swing;
/// - little reserve: a steady margin in [0, kTorqueReserve). Neither check above sees the lag the
///   load angle's ringing adds to a load that keeps growing (a fast ramp): stepper_stall's right
///   motor slips with a steady margin of 0.126 all along, the left holds with 0.424. A motion
///   with less than this reserve may lose steps: run `drive` to know (docs/stepper.md).
/// The steady torque margin below which `inverse` warns that a motor may lose steps in the
/// transient (TorqueNeedReport); the default reserve of the firmware's torque check too.
inline constexpr double kTorqueReserve = 0.3;

struct TorqueNeedReport {
  struct Motor {
    const char *name = "";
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
  explicit TorqueNeedMonitor(const StepperPair &motors) : motors_(motors) {
    r_.motors[0].name = "right";
    r_.motors[1].name = "left";
  }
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
