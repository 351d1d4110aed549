/// \file plan.hpp
/// \brief `plan`: the fastest motion along a path that the motors and the floor allow (docs/model.md
///        section 17, docs/files.md "Planning: plan"), as a library function: a path file in, a
///        motion file (section 11) that `drive` and `inverse` accept out, and the summary of which
///        constraint binds on which stretch. The planner is plan/planner.hpp (docs/planning.md).
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "ricimaf/commands/command.hpp"
#include "ricimaf/plan/path.hpp"
#include "ricimaf/plan/planner.hpp"
#include "ricimaf/run/inputs.hpp"
#include "ricimaf/run/path_input.hpp"
#include "ricimaf/run/summary.hpp"

namespace ricimaf {
namespace commands {

/// The most grid intervals of a plan: its motion file must stay within the loaders' 4 MiB input
/// cap (one breakpoint is about 70 bytes).
inline constexpr int kMaxPlanIntervals = 50000;
/// The fewest grid intervals of a plan.
inline constexpr int kMinPlanIntervals = 20;

/// The settings of `plan`.
struct PlanOptions {
  int intervals = 0;               ///< grid intervals (0: one per 5 mm of path, at least 200)
  std::string constraints = "all"; ///< all | kinematic (the wheel-rate and acceleration limits alone)
  double output_step = 0.01;       ///< the motion file's output_step [s]
};

/// The description of `plan` (command.hpp).
inline const CommandInfo &plan_command() {
  static const CommandInfo info = [] {
    CommandInfo c;
    c.name = "plan";
    c.help = "the fastest motion along a path within the motors' torque and the floor's grip (path "
             "file), motion file out";
    c.input = "path";
    c.python = false;
    c.options.push_back(
        params_option("parameter file (YAML); with a stepper: section the motors' torque is a "
                      "constraint"));
    c.options.push_back(
        file_option("path", OptionKind::InputFile, "path file (YAML: reference, limits, laps)"));
    OptionInfo out = file_option("output", OptionKind::OutputFile,
                                 "write the motion file to FILE instead of standard output");
    out.flags = "--output,-o";
    out.scope = OptionScope::Cli;
    c.options.push_back(out);
    OptionInfo n =
        real_option("intervals", "N", "1", 0.0, 0.0, double(kMaxPlanIntervals),
                    "grid intervals along the path (0: one per 5 mm, at least 200; else at least " +
                        std::to_string(kMinPlanIntervals) + ")");
    n.kind = OptionKind::Count;
    c.options.push_back(n);
    OptionInfo which;
    which.name = "constraints";
    which.kind = OptionKind::Choice;
    which.flags = "--constraints";
    which.help =
        "all: wheel rate, acceleration, torque (with a stepper section), grip and lift; kinematic: the "
        "wheel-rate and acceleration limits alone";
    which.default_text = "all";
    which.choices = {"all", "kinematic"};
    c.options.push_back(which);
    c.options.push_back(real_option("output_step", "S", "s", 0.01, 1e-6, 10.0,
                                    "the motion file's output_step (the rows drive and inverse write)"));
    c.options.push_back(quiet_option("no summary on standard error"));
    return c;
  }();
  return info;
}

/// The options of `plan` given in `v` (unchecked: check()).
inline PlanOptions plan_options(const OptionValues &v) {
  PlanOptions o;
  o.intervals = v.count("intervals");
  o.constraints = v.text("constraints");
  o.output_step = v.real("output_step");
  return o;
}

/// \throws OptionError naming the option, its value and what is allowed.
inline void check(const PlanOptions &o) {
  if (o.intervals != 0 && (o.intervals < kMinPlanIntervals || o.intervals > kMaxPlanIntervals))
    throw OptionError("intervals", std::to_string(o.intervals),
                      "must be 0 (automatic) or from " + std::to_string(kMinPlanIntervals) + " to " +
                          std::to_string(kMaxPlanIntervals));
  if (o.constraints != "all" && o.constraints != "kinematic")
    throw OptionError("constraints", "'" + o.constraints + "'", "must be 'all' or 'kinematic'");
  if (!(o.output_step >= 1e-6 && o.output_step <= 10.0))
    throw OptionError("output_step", std::to_string(o.output_step),
                      "must be a number of seconds in [1e-6, 10]");
}

/// The path of a path file. \throws std::invalid_argument (plan::PathError) naming what is wrong,
/// with the samples file's name for a samples path.
inline plan::Path make_path(const run::PathSpec &spec) {
  switch (spec.reference_kind) {
  case tracking::ReferenceKind::Circle:
    return plan::Path::circle(spec.circle, spec.laps);
  case tracking::ReferenceKind::Lemniscate:
    return plan::Path::lemniscate(spec.lemniscate, spec.laps);
  default:
    try {
      return plan::Path::samples(spec.samples);
    } catch (const plan::PathError &e) {
      throw plan::PathError((spec.samples_file.empty() ? std::string("samples") : spec.samples_file) + ": " +
                            e.what());
    }
  }
}

/// The limits of a path file.
inline plan::Limits limits_of(const run::PathSpec &spec) {
  return {spec.max_wheel_rate, spec.max_wheel_accel, spec.torque_reserve, spec.grip_reserve};
}

/// A plan and what it was made from.
struct PlanOutput {
  plan::PlanResult result;         ///< the plan
  plan::Limits limits;             ///< the path file's limits
  bool torque_constrained = false; ///< the parameter file has a stepper section and constraints = all
  double mu = 0.0;                 ///< friction.ground_mu
};

/// Plans the path of `spec` for `model` (plan::Planner; docs/planning.md). Without a stepper
/// section the torque is not a constraint (the summary says so).
/// \throws OptionError; std::invalid_argument for a bad path or limits (exit 2); plan::Infeasible
///         when the robot cannot start or move on within the limits (exit 1).
inline PlanOutput plan_path(const DriveModel &model, const run::PathSpec &spec, const PlanOptions &opt) {
  check(opt);
  PlanOutput out;
  out.limits = limits_of(spec);
  plan::check(out.limits);
  const plan::Path path = make_path(spec);
  plan::PlanOptions p;
  p.intervals = opt.intervals;
  if (opt.constraints == "kinematic") p.constraints = plan::Constraints::kinematic();
  p.constraints.torque = p.constraints.torque && model.stepper().has_value();
  out.torque_constrained = p.constraints.torque;
  out.mu = model.params().friction.ground_mu;
  out.result = plan::plan(model, path, spec.reverse, out.limits, p);
  return out;
}

namespace detail {
inline std::string plan_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v == 0.0 ? 0.0 : v); // no -0
  return buf;
}
inline std::string plan_short(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g", v == 0.0 ? 0.0 : v);
  return buf;
}
} // namespace detail

/// The plan as a motion (docs/model.md section 11): one breakpoint per grid point, from rest to rest,
/// the start pose and the caster's trailing angle as `initial`.
inline run::Motion plan_motion(const plan::PlanResult &r, double output_step) {
  run::Motion m;
  m.duration = r.duration;
  m.output_step = output_step;
  const plan::PlanPoint &p0 = r.points.front();
  m.q0[coord::X] = p0.x;
  m.q0[coord::Y] = p0.y;
  m.q0[coord::PSI] = p0.psi;
  m.q0[coord::SIGMA] = p0.sigma;
  for (const plan::PlanPoint &p : r.points)
    m.wheel_rates.push_back({p.t, p.eta[0], p.eta[1]});
  return m;
}

/// The plan as the text of a motion file (docs/files.md "Motion file"), with a comment saying what
/// it is; numbers to 17 digits.
inline std::string plan_motion_yaml(const PlanOutput &out, double output_step) {
  const plan::PlanResult &r = out.result;
  const auto num = detail::plan_number;
  const auto sh = run::summary_number; // 6 digits, as every summary writes them
  std::ostringstream s;
  s << "# ricimaf-sim plan: the fastest motion along the path (docs/model.md section 17), "
    << detail::plan_short(r.duration) << " s over " << detail::plan_short(r.length) << " m"
    << (r.reverse ? " driven backwards" : "") << "\n# limits: max_wheel_rate "
    << sh(out.limits.max_wheel_rate) << " rad/s, max_wheel_accel " << sh(out.limits.max_wheel_accel)
    << " rad/s^2, torque_reserve " << sh(out.limits.torque_reserve)
    << (out.torque_constrained ? "" : " (torque not constrained)") << ", grip_reserve "
    << sh(out.limits.grip_reserve) << (r.constraints.grip ? "" : " (grip not constrained)")
    << "\n# breakpoints [t, dtheta_r, dtheta_l] in s and rad/s, one per grid point\n";
  const plan::PlanPoint &p0 = r.points.front();
  s << "duration: " << num(r.duration) << "\noutput_step: " << num(output_step)
    << "\ninitial: {x: " << num(p0.x) << ", y: " << num(p0.y) << ", psi: " << num(p0.psi)
    << ", sigma: " << num(p0.sigma) << "}\nwheel_rates:\n";
  for (const plan::PlanPoint &p : r.points)
    s << "  - [" << num(p.t) << ", " << num(p.eta[0]) << ", " << num(p.eta[1]) << "]\n";
  return s.str();
}

/// The human-readable summary (standard error): the time, the length, the binding constraint of
/// each stretch (stretches shorter than 1 ms merged into their neighbours' list as they come),
/// the peaks, and what was not constrained.
inline std::string plan_summary(const PlanOutput &out) {
  const plan::PlanResult &r = out.result;
  const auto sh = detail::plan_short;
  std::string s = "ricimaf-sim plan: " + sh(r.duration) + " s along " + sh(r.length) + " m (" +
                  std::to_string(r.points.size() - 1) + " intervals" +
                  (r.reverse ? ", driven backwards" : "") + "); binding:";
  int shown = 0;
  for (const plan::Stretch &st : r.stretches) {
    if (st.t1 - st.t0 < 1e-3) continue;
    if (shown == 40) {
      s += " ...";
      break;
    }
    s += std::string(shown ? "," : "") + " " + plan::bound_name(st.bound) + " t " + sh(st.t0) + "-" +
         sh(st.t1) + " s (s " + sh(st.s0) + "-" + sh(st.s1) + " m)";
    ++shown;
  }
  double eta = 0.0, etadot = 0.0, load = 0.0, grip = 0.0, vmax = 0.0;
  for (const plan::PlanPoint &p : r.points) {
    for (int i = 0; i < 2; ++i) {
      eta = std::fmax(eta, std::fabs(p.eta[i]));
      etadot = std::fmax(etadot, std::fabs(p.etadot[i]));
      load = std::fmax(load, std::fabs(p.load[i]));
    }
    grip = std::fmax(grip, p.max_grip);
    vmax = std::fmax(vmax, p.sdot);
  }
  s += "; peaks: speed " + sh(vmax) + " m/s, wheel rate " + sh(eta) + " rad/s, wheel acceleration " +
       sh(etadot) + " rad/s^2";
  if (out.torque_constrained)
    s += ", motor load " + sh(load) + " of T_0 (bound " + sh(1.0 - out.limits.torque_reserve) +
         "; ringing: load rate at most " + sh(r.ringing_rate_min) + " 1/s)";
  else
    s += "; torque not constrained (" +
         std::string(r.constraints.grip ? "no stepper section in the parameter file"
                                        : "--constraints kinematic") +
         ")";
  if (r.constraints.grip)
    s += ", grip " + sh(grip) + " (bound " + sh((1.0 - out.limits.grip_reserve) * out.mu) + ")";
  else
    s += "; grip and lift not constrained";
  if (!r.ringing_relaxed_at.empty())
    s += "; the ringing limit gave way to a steady bound at " + std::to_string(r.ringing_relaxed_at.size()) +
         " points, the first at s = " + sh(r.ringing_relaxed_at.front()) + " m (run drive to see the margin)";
  return s + "\n";
}

} // namespace commands
} // namespace ricimaf
