/// \file lost_steps.hpp
/// \brief The per-motor lost-step report of MODEL.md section 13 over the rows of a run: the first
///        pole slip, the lost full steps, the largest |load angle| and the smallest torque margin.
///        Part of `ricimaf::run`. (Written for `track`; `drive` reports the same figures and the two
///        are meant to share one monitor.)
#pragma once

#include <array>
#include <cmath>
#include <string>

#include "ricimaf/run/summary.hpp"
#include "ricimaf/stepper_drive.hpp"

namespace ricimaf {
namespace run {

/// One motor over a run (MODEL.md section 13, "Load angle").
struct MotorSteps {
  const char *name = "";
  bool slipped = false;         ///< a row had |delta| past pi (a pole slip)
  double first_slip = 0.0;      ///< the first such row [s]
  long long lost_steps = 0;     ///< 4 round(delta / (2 pi)) on the last row [full steps], signed
  double max_load_angle = 0.0;  ///< largest |delta| over the rows [electrical rad]
  double min_torque_margin = 1; ///< smallest 1 - |sin delta| over the rows before the first slip [1]
  double min_margin_time = 0.0; ///< its row [s]
};

/// Watches the load angles delta = N_r N (theta_cmd - theta) of both motors row by row.
class LostStepMonitor {
public:
  explicit LostStepMonitor(const StepperPair &motors) : motors_(motors) {
    m_[0].name = "right motor";
    m_[1].name = "left motor";
  }

  /// One row at t [s]: the commanded wheel angles [rad] and the coordinates q.
  void add(double t, const Vector2<double> &theta_cmd, const Vector7<double> &q) {
    const Vector2<double> delta = motors_.load_angle(theta_cmd, q);
    for (int i = 0; i < 2; ++i) {
      MotorSteps &m = m_[std::size_t(i)];
      const double d = delta[i];
      const long long lost = StepperMotor::lost_steps(d);
      if (lost != 0 && !m.slipped) {
        m.slipped = true;
        m.first_slip = t;
      }
      m.lost_steps = lost;
      m.max_load_angle = std::fmax(m.max_load_angle, std::fabs(d));
      if (!m.slipped) {
        const double margin = StepperMotor::torque_margin(d);
        if (margin < m.min_torque_margin) {
          m.min_torque_margin = margin;
          m.min_margin_time = t;
        }
      }
    }
  }

  const std::array<MotorSteps, 2> &motors() const { return m_; }

private:
  StepperPair motors_;
  std::array<MotorSteps, 2> m_;
};

/// "right motor: no pole slip, max |load angle| 0.52 rad, min torque margin 0.5 at t = 1.2 s; left
/// motor: first pole slip at t = 0.047 s, 8 full steps lost, ..." (no line end).
inline std::string lost_steps_text(const std::array<MotorSteps, 2> &motors) {
  std::string out;
  for (const MotorSteps &m : motors) {
    out += out.empty() ? "" : "; ";
    out += std::string(m.name) + ": ";
    if (m.slipped)
      out += "first pole slip at t = " + summary_number(m.first_slip) + " s, " +
             std::to_string(m.lost_steps) + " full steps lost at the end";
    else
      out += "no pole slip";
    out += ", max |load angle| " + summary_number(m.max_load_angle) + " rad, min torque margin " +
           summary_number(m.min_torque_margin) + " at t = " + summary_number(m.min_margin_time) + " s" +
           (m.slipped ? " (before the slip)" : "");
  }
  return out;
}

} // namespace run
} // namespace ricimaf
