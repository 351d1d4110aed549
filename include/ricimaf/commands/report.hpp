/// \file report.hpp
/// \brief The fields of the reports a command's result carries (part of `ricimaf::commands`):
///        for_each_field(report, f) calls f(name, unit, value) for each field in order, so that
///        a binding writes each report out from this one list (the Python summary's dicts,
///        python/src/runs.cpp) and a test checks the Python dataclasses against it. The base
///        summary (run::RunSummary, its contacts), the stepper report (run::StepperReport) and
///        the torque-need report (run::TorqueNeedReport); the tracking report's own is beside it
///        (track.hpp). Units as docs/model.md and docs/files.md give them; "" for names and flags.
#pragma once

#include <optional>

#include "ricimaf/run/electrical_report.hpp"
#include "ricimaf/run/stepper_report.hpp"
#include "ricimaf/run/summary.hpp"

namespace ricimaf {
namespace commands {

/// The fields of one contact's slip and lift report (docs/model.md section 10).
template <typename F>
void for_each_field(const run::ContactSummary &c, F &&f) {
  f("name", "", c.name);
  f("floor_slip", "", c.floor_slip);
  f("first_floor_slip", "s", c.first_floor_slip);
  f("max_grip", "1", c.max_grip);
  f("max_grip_time", "s", c.max_grip_time);
  f("lifted_rows", "1", c.lifted_rows);
  f("lift_spans", "1", c.lift_spans);
  f("first_lift", "s", c.first_lift);
  f("first_lift_last", "s", c.first_lift_last);
}

/// The fields of the base summary of every run command (the power balance empty where the
/// command has none: std::nullopt).
template <typename F>
void for_each_field(const run::RunSummary &s, F &&f) {
  const auto power = [&s](double v) { return s.has_power_balance ? std::optional<double>(v) : std::nullopt; };
  f("command", "", s.command);
  f("rows", "1", s.rows);
  f("t_end", "s", s.t_end);
  f("steps", "1", s.steps);
  f("max_constraint_residual", "m/s", s.max_constraint_residual);
  f("max_holonomic_drift", "rad", s.max_holonomic_drift);
  f("max_power_error", "W", power(s.max_power_error));
  f("max_power", "W", power(s.max_power));
  f("mu", "1", s.mu);
  f("contacts", "", s.contacts);
  f("indeterminate_rows", "1", s.indeterminate_rows);
  f("first_indeterminate", "s", s.first_indeterminate);
}

/// The fields of one stepper's report over a run (docs/model.md section 13); first_pole_slip empty
/// (std::nullopt) when the motor did not slip.
template <typename F>
void for_each_field(const run::MotorReport &m, F &&f) {
  f("name", "", m.name);
  f("pole_slip", "", m.pole_slip);
  // empty (Python's None) for a motor that did not slip: run::MotorReport keeps 0 there
  f("first_pole_slip", "s", m.pole_slip ? std::optional<double>(m.first_pole_slip) : std::nullopt);
  f("lost_steps", "1", m.lost_steps);
  f("max_abs_load_angle", "rad", m.max_abs_load_angle);
  f("max_abs_load_angle_time", "s", m.max_abs_load_angle_time);
  f("min_torque_margin", "1", m.min_torque_margin);
  f("min_torque_margin_time", "s", m.min_torque_margin_time);
}

/// The stepper report: the two motors, right then left.
template <typename F>
void for_each_field(const run::StepperReport &s, F &&f) {
  f("motors", "", s.motors);
}

/// The fields of one motor's torque need over an `inverse` run.
template <typename F>
void for_each_field(const run::TorqueNeedReport::Motor &m, F &&f) {
  f("name", "", m.name);
  f("rows_over", "1", m.rows_over);
  f("first_over", "s", m.first_over);
  f("rows_sudden", "1", m.rows_sudden);
  f("first_sudden", "s", m.first_sudden);
  f("rows_low", "1", m.rows_low);
  f("first_low", "s", m.first_low);
  f("min_margin", "1", m.min_margin);
  f("min_margin_time", "s", m.min_margin_time);
}

/// The torque-need report: the two motors, right then left.
template <typename F>
void for_each_field(const run::TorqueNeedReport &s, F &&f) {
  f("motors", "", s.motors);
}

/// One motor's electrical figures (docs/model.md section 15, run::ElectricalMotorReport).
template <typename F>
void for_each_field(const run::ElectricalMotorReport &m, F &&f) {
  f("name", "", m.name);
  f("max_current", "A", m.max_current);
  f("max_current_time", "s", m.max_current_time);
  f("supply_energy", "J", m.supply_energy);
  f("copper_loss", "J", m.copper_loss);
  f("work", "J", m.work);
  f("magnetic_change", "J", m.magnetic_change);
  f("balance_error", "J", m.balance_error);
}

/// Calls f(name, value) for each figure of an electrical report (the summary's and Python's fields).
template <typename F>
void for_each_field(const run::ElectricalReport &s, F &&f) {
  f("motors", "", s.motors);
}

} // namespace commands
} // namespace ricimaf
