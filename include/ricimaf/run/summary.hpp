/// \file summary.hpp
/// \brief What a run reports at its end, as a result object: the solver work, the largest
///        constraint residual, the power balance, and docs/model.md section 10's slip and lift report.
///        Accumulated row by row (the trajectory itself is never held). Part of `ricimaf::run`.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "ricimaf/dynamics.hpp"
#include "ricimaf/trajectory.hpp"

namespace ricimaf {
namespace run {

/// Slip and lift of one contact over a run (docs/model.md section 10).
struct ContactSummary {
  const char *name = ""; ///< "r", "l" or "caster"
  // slip: N > 0 and grip > mu
  bool floor_slip = false;       ///< some row needed more grip than mu (not a stepper's lost step)
  double first_floor_slip = 0.0; ///< the first such row [s]
  double max_grip = 0.0;         ///< the largest grip of the slipping rows [1]
  double max_grip_time = 0.0;    ///< [s]
  // lift: N <= 0 (grip = inf)
  long lifted_rows = 0;         ///< rows with N <= 0
  int lift_spans = 0;           ///< separate stretches of lifted rows
  double first_lift = 0.0;      ///< first row of the first lifted stretch [s]
  double first_lift_last = 0.0; ///< last row of the first lifted stretch [s]
};

/// The end-of-run report of a command (the one-line summary of ricimaf-sim).
struct RunSummary {
  const char *command = "";             ///< "simulate", "inverse", ...
  long rows = 0;                        ///< rows written
  double t_end = 0.0;                   ///< time of the last row [s]
  long steps = 0;                       ///< integrator steps
  double max_constraint_residual = 0.0; ///< largest |A(q) qdot| over the rows [m/s]
  /// largest |h(q(t)) - h(q(0))| over the rows [rad], h = psi - (r/l)(theta_r - theta_l) the
  /// holonomic invariant (docs/model.md section 9 item 17, paper eq. 24; holonomic_invariant()). Both
  /// integrators keep it to rounding (docs/derivation.md section 7): a larger value is a defect.
  double max_holonomic_drift = 0.0;
  bool has_power_balance = false;         ///< whether the power balance below was computed
  double max_power_error = 0.0;           ///< largest |dT/dt - (P_in - P_diss)| [W] (docs/model.md section 7)
  double max_power = 0.0;                 ///< largest |P_in| [W], its scale
  double mu = 0.8;                        ///< friction.ground_mu, the slip threshold [1]
  std::array<ContactSummary, 3> contacts; ///< right wheel, left wheel, caster (also by name below)
  long indeterminate_rows = 0;            ///< rows whose contacts were collinear (loads NaN)
  double first_indeterminate = 0.0;       ///< [s]

  const ContactSummary &right_wheel() const { return contacts[0]; } ///< contacts[0]
  const ContactSummary &left_wheel() const { return contacts[1]; }  ///< contacts[1]
  const ContactSummary &caster() const { return contacts[2]; }      ///< contacts[2]
  /// Whether any contact slipped on the floor (floor_slip; a stepper's pole slip is in MotorReport).
  bool floor_slip() const {
    return contacts[0].floor_slip || contacts[1].floor_slip || contacts[2].floor_slip;
  }
};

/// Formats a number for the summary (6 significant digits).
inline std::string summary_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

/// The one-line summary of ricimaf-sim (without the line end).
inline std::string summary_text(const RunSummary &s) {
  const auto num = summary_number;
  std::string out = std::string("ricimaf-sim ") + s.command + ": " + std::to_string(s.rows) +
                    " rows to t = " + num(s.t_end) + " s, " + std::to_string(s.steps) +
                    " steps; max constraint residual " + num(s.max_constraint_residual) +
                    " m/s, holonomic drift " + num(s.max_holonomic_drift) + " rad";
  if (s.has_power_balance)
    out +=
        "; power balance error " + num(s.max_power_error) + " W (max input power " + num(s.max_power) + " W)";
  std::string slip;
  for (const ContactSummary &c : s.contacts) {
    if (!c.floor_slip) continue;
    slip += std::string(slip.empty() ? "" : ", ") + c.name + " from t = " + num(c.first_floor_slip) +
            " s, max grip " + num(c.max_grip) + " at " + num(c.max_grip_time) + " s";
  }
  out += "; floor slip (grip > mu = " + num(s.mu) + "): " + (slip.empty() ? "none" : slip);
  std::string lift;
  for (const ContactSummary &c : s.contacts) {
    if (c.lifted_rows == 0) continue;
    lift += std::string(lift.empty() ? "" : ", ") + c.name + " on the rows from t = " + num(c.first_lift) +
            " to " + num(c.first_lift_last) + " s";
    if (c.lift_spans > 1)
      lift += " (the first of " + std::to_string(c.lift_spans) + " spans, " + std::to_string(c.lifted_rows) +
              " rows in all)";
    else
      lift += " (" + std::to_string(c.lifted_rows) + " rows)";
  }
  out += "; lift (N <= 0): " + (lift.empty() ? std::string("none") : lift);
  if (s.indeterminate_rows > 0)
    out += "; loads indeterminate (contacts collinear) on " + std::to_string(s.indeterminate_rows) +
           " rows from t = " + num(s.first_indeterminate) + " s";
  return out;
}

/// Accumulates a RunSummary over the rows of a run.
class SummaryBuilder {
public:
  /// \param model the robot (masses for the loads, mu for the slips).
  /// \param command the command's name, for the summary line.
  /// \param power_balance whether to check dT/dt = P_in - P_diss on every row (from the row's q,
  ///        qdot, qddot and tau; docs/model.md section 7).
  SummaryBuilder(const Model &model, const char *command, bool power_balance) : model_(model) {
    s_.command = command;
    s_.has_power_balance = power_balance;
    s_.mu = model.params().friction.ground_mu;
    s_.contacts[0].name = "right wheel";
    s_.contacts[1].name = "left wheel";
    s_.contacts[2].name = "caster";
  }

  /// Adds one output row.
  void add(const TrajectoryRow &row) {
    ++s_.rows;
    s_.t_end = row.t;
    s_.max_constraint_residual = std::max(s_.max_constraint_residual, row.constraint_residual);
    const double h = holonomic_invariant(model_, row.q);
    if (s_.rows == 1) h0_ = h;
    s_.max_holonomic_drift = std::max(s_.max_holonomic_drift, std::abs(h - h0_));
    if (s_.has_power_balance) {
      const double p_in = power_input(row.qdot, row.tau);
      const double err = kinetic_energy_rate(model_, row.q, row.qdot, row.qddot) -
                         (p_in - power_dissipated(model_, row.qdot));
      s_.max_power_error = std::max(s_.max_power_error, std::abs(err));
      s_.max_power = std::max(s_.max_power, std::abs(p_in));
    }
    if (!row.loads.determinate) {
      if (s_.indeterminate_rows == 0) s_.first_indeterminate = row.t;
      ++s_.indeterminate_rows;
      return;
    }
    add_contact(0, row.t, row.loads.normal_r, row.loads.grip_r);
    add_contact(1, row.t, row.loads.normal_l, row.loads.grip_l);
    add_contact(2, row.t, row.loads.normal_caster, row.loads.grip_caster);
  }

  /// The summary so far, with the integrator's step count.
  RunSummary result(long steps) const {
    RunSummary s = s_;
    s.steps = steps;
    return s;
  }
  /// Rows added so far.
  long rows() const { return s_.rows; }

private:
  void add_contact(int k, double t, double normal, double grip) {
    ContactSummary &c = s_.contacts[std::size_t(k)];
    bool &lifted_now = lifted_now_[std::size_t(k)];
    const bool lifted = !(normal > 0.0);
    if (lifted) {
      if (!lifted_now) ++c.lift_spans;
      if (c.lift_spans == 1) {
        if (!lifted_now) c.first_lift = t;
        c.first_lift_last = t;
      }
      ++c.lifted_rows;
    } else if (grip > s_.mu) {
      if (!c.floor_slip) c.first_floor_slip = t;
      c.floor_slip = true;
      if (grip > c.max_grip) {
        c.max_grip = grip;
        c.max_grip_time = t;
      }
    }
    lifted_now = lifted;
  }

  Model model_;
  RunSummary s_;
  double h0_ = 0.0; ///< the holonomic invariant on the first row [rad]
  std::array<bool, 3> lifted_now_{{false, false, false}};
};

} // namespace run
} // namespace ricimaf
