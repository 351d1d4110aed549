/// \file run_report.hpp
/// \brief What ricimaf-sim tells the user at the end of a run: solver work, the largest
///        constraint residual, the power balance, and MODEL.md section 10's slip and lift report.
///        Accumulated row by row, so the trajectory itself is never held.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "ricimaf/trajectory.hpp"

namespace ricimaf {
namespace cli {

/// Formats a number for the summary (6 significant digits).
inline std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// Slip and lift of one contact over a run (MODEL.md section 10).
struct ContactTrack {
  const char *name = "";
  // slip: N > 0 and grip > mu
  bool slipped = false;
  double first_slip = 0.0, max_grip = 0.0, max_grip_time = 0.0;
  // lift: N <= 0 (grip = inf)
  long lifted_rows = 0;
  int lift_spans = 0;
  bool lifted_now = false;
  double first_lift = 0.0, first_lift_last = 0.0; ///< first and last row of the first lifted span

  void add(double t, double normal, double grip, double mu) {
    const bool lifted = !(normal > 0.0);
    if (lifted) {
      if (!lifted_now) ++lift_spans;
      if (lift_spans == 1) {
        if (!lifted_now) first_lift = t;
        first_lift_last = t;
      }
      ++lifted_rows;
    } else if (grip > mu) {
      if (!slipped) first_slip = t;
      slipped = true;
      if (grip > max_grip) {
        max_grip = grip;
        max_grip_time = t;
      }
    }
    lifted_now = lifted;
  }
};

/// Everything the one-line summary reports, accumulated over the rows.
class RunReport {
public:
  explicit RunReport(double mu) : mu_(mu) {
    contacts_[0].name = "right wheel";
    contacts_[1].name = "left wheel";
    contacts_[2].name = "caster";
  }

  /// Adds one output row.
  void add(const TrajectoryRow &row) {
    ++rows_;
    last_t_ = row.t;
    max_residual_ = std::max(max_residual_, row.constraint_residual);
    if (!row.loads.determinate) {
      if (indeterminate_rows_ == 0) first_indeterminate_ = row.t;
      ++indeterminate_rows_;
      return;
    }
    contacts_[0].add(row.t, row.loads.normal_r, row.loads.grip_r, mu_);
    contacts_[1].add(row.t, row.loads.normal_l, row.loads.grip_l, mu_);
    contacts_[2].add(row.t, row.loads.normal_caster, row.loads.grip_caster, mu_);
  }

  /// Adds the power balance of one row: |dT/dt - (P_in - P_diss)| [W] and the scale P_in [W].
  void add_power(double error, double input) {
    has_power_ = true;
    max_power_error_ = std::max(max_power_error_, std::abs(error));
    max_power_ = std::max(max_power_, std::abs(input));
  }

  long rows() const { return rows_; }
  double max_residual() const { return max_residual_; }
  double max_power_error() const { return max_power_error_; }
  const ContactTrack &contact(int k) const { return contacts_[k]; }
  long indeterminate_rows() const { return indeterminate_rows_; }

  /// The one-line summary (without the line end).
  std::string summary(const char *command, long steps) const {
    std::string s = std::string("ricimaf-sim ") + command + ": " + std::to_string(rows_) +
                    " rows to t = " + num(last_t_) + " s, " + std::to_string(steps) +
                    " steps; max constraint residual " + num(max_residual_) + " m/s";
    if (has_power_)
      s +=
          "; power balance error " + num(max_power_error_) + " W (max input power " + num(max_power_) + " W)";
    std::string slip;
    for (const ContactTrack &c : contacts_) {
      if (!c.slipped) continue;
      slip += std::string(slip.empty() ? "" : ", ") + c.name + " from t = " + num(c.first_slip) +
              " s, max grip " + num(c.max_grip) + " at " + num(c.max_grip_time) + " s";
    }
    s += "; slip (grip > mu = " + num(mu_) + "): " + (slip.empty() ? "none" : slip);
    std::string lift;
    for (const ContactTrack &c : contacts_) {
      if (c.lifted_rows == 0) continue;
      lift += std::string(lift.empty() ? "" : ", ") + c.name + " on the rows from t = " + num(c.first_lift) +
              " to " + num(c.first_lift_last) + " s";
      if (c.lift_spans > 1)
        lift += " (the first of " + std::to_string(c.lift_spans) + " spans, " +
                std::to_string(c.lifted_rows) + " rows in all)";
      else
        lift += " (" + std::to_string(c.lifted_rows) + " rows)";
    }
    s += "; lift (N <= 0): " + (lift.empty() ? std::string("none") : lift);
    if (indeterminate_rows_ > 0)
      s += "; loads indeterminate (contacts collinear) on " + std::to_string(indeterminate_rows_) +
           " rows from t = " + num(first_indeterminate_) + " s";
    return s;
  }

private:
  double mu_;
  long rows_ = 0;
  double last_t_ = 0.0;
  double max_residual_ = 0.0;
  bool has_power_ = false;
  double max_power_error_ = 0.0, max_power_ = 0.0;
  ContactTrack contacts_[3];
  long indeterminate_rows_ = 0;
  double first_indeterminate_ = 0.0;
};

} // namespace cli
} // namespace ricimaf
