/// \file bounds.hpp
/// \brief The bounds of a run that every front end of the commands applies, from this one place:
///        the default step budget, the pull-out grid's intervals and the largest planned output
///        (docs/reliability.md, "Bounds"). The command line (src/cli/) and the Python binding
///        (python/src/) both call these, so a run that one refuses the other refuses too, with the
///        same sentence. Part of `ricimaf::commands`.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "ricimaf/commands/options.hpp"
#include "ricimaf/run/summary.hpp"

namespace ricimaf {
namespace commands {

// --- the default step budget -----------------------------------------------------------------

///@{
/// The default step budget of a run (no step cap given): kStepBudgetBase + kStepBudgetPerSecond
/// per simulated second + kStepBudgetPerRow per output row + kStepBudgetPerSample per control
/// period (`track`). Generous: the stiffest example (examples/motions/drive_turn.yaml with `drive`,
/// IDA, rtol 1e-12) takes 7.6e4 steps per simulated second; a row costs at least one step (IDA
/// stops at every output time); a control sample is an event where both integrators stop (and IDA
/// restarts). Measured on circle_kanayama_{stepper,torque}.yaml at periods of 2e-8, 1e-6, 1e-4 and
/// 1e-3 s (2 ms runs, both integrators): 1.0, 1.0, 1 to 4.9 and 1 to 18 steps a period, IDA on the
/// stepper drive the most; at 1e-3 s the per-second term already allows 1000 a period, so 10 a
/// sample is twice the most measured where it matters. Without it a period of 2e-8 s ran out of
/// the budget after 10^6 steps and exit 1 ("too stiff"). A run that needs more than this is stuck
/// (docs/reliability.md).
constexpr double kStepBudgetBase = 1e6, kStepBudgetPerSecond = 1e6, kStepBudgetPerRow = 10,
                 kStepBudgetPerSample = 10;
///@}
/// A budget this large or larger is no cap at all.
constexpr double kStepBudgetMax = 1e15;

/// The default step budget of a run of `duration` [s] with `rows` output rows and `samples`
/// control periods (0 but for `track`).
inline long default_step_budget(double duration, std::size_t rows, double samples = 0.0) {
  const double b = kStepBudgetBase + kStepBudgetPerSecond * duration + kStepBudgetPerRow * double(rows) +
                   kStepBudgetPerSample * samples;
  return std::isfinite(b) && b < kStepBudgetMax ? long(b) : long(kStepBudgetMax);
}

/// How the default step budget is made, in words (help texts and messages); `track`: with the
/// control periods.
inline std::string step_budget_rule(bool track = false) {
  return std::string("10^6 + 10^6 per simulated second + 10 per row") +
         (track ? " + 10 per control period" : "");
}

/// What a message adds when a run failed on the default step budget `budget` (a failure text that
/// names max_steps): the budget, how it is made, and how to lift it (`lift`: the front end's
/// words, "--max-steps N raises it, --max-steps 0 removes it"). `period` [s]: the control period
/// of a `track` run (0: none), named with its sample count since every sample is a stop of the
/// integrator. Empty when the failure was not the step cap or no default budget was in force.
inline std::string step_budget_hint(const std::string &error, long budget, double duration, double period,
                                    const std::string &lift) {
  if (budget <= 0 || error.find("max_steps") == std::string::npos) return std::string();
  std::string hint = "; this is the default step budget of the run (" + std::to_string(budget) +
                     " steps: " + step_budget_rule(period > 0.0) + ")";
  if (period > 0.0)
    hint += ", and the controller samples every " + run::summary_number(period) + " s, " +
            run::summary_number(std::floor(duration / period)) +
            " samples, each a stop and restart of the integrator: a longer controller.period is cheaper";
  return hint + ", so the inputs are too stiff for the integrator or out of scale; " + lift;
}

// --- pullout -----------------------------------------------------------------------------------

///@{
/// The pull-out grid's speed intervals (`pullout --intervals`, Python's pullout_curve): from 2 to
/// 10^6, 10^6 + 1 rows of 6 columns (about 150 MB of CSV, 48 MB of float64). More resolves nothing
/// of a smooth curve and only costs memory (10^9 asked for six 7.45 GiB columns).
constexpr long long kMinPulloutIntervals = 2, kMaxPulloutIntervals = 1000000;
///@}

///@{
/// The dynamometer's options (`pullout --load-inertia`, `--acceleration`, `--speed-step`; docs/model.md
/// section 15): a load up to 1 kg m^2 at the shaft (2e5 rotors), accelerations from 1 to 10^7
/// rad/s^2, a grid of 1 to 10^4 full steps/s.
constexpr double kMaxDynamometerInertia = 1.0;
constexpr double kMinDynamometerAcceleration = 1.0, kMaxDynamometerAcceleration = 1e7;
constexpr double kMinDynamometerSpeedStep = 1.0, kMaxDynamometerSpeedStep = 1e4;
///@}

/// \throws OptionError ("intervals") unless kMinPulloutIntervals <= intervals <= kMaxPulloutIntervals.
inline void check_pullout_intervals(long long intervals) {
  if (intervals < kMinPulloutIntervals || intervals > kMaxPulloutIntervals)
    throw OptionError("intervals", std::to_string(intervals), "must be an integer from 2 to 1000000");
}

// --- the planned output ------------------------------------------------------------------------

/// The largest output a run may plan [bytes of CSV]: its rows at their widest (`row_chars`, every
/// number 24 characters: io::csv_row_chars) and the header. 10 GB: 1.4e7 rows of the 29 standard
/// columns, 1e4 s at the 1 ms output step of a fine run, 3.2 GB as float64 columns in Python.
constexpr double kMaxOutputBytes = 1e10;

/// Empty when `rows` rows of `columns` columns (`row_chars` characters a row at most, a header of
/// `header_chars`) are within kMaxOutputBytes; otherwise the sentence that refuses the run, with
/// the output_step or the split that fits.
inline std::string planned_output_excess(std::size_t header_chars, std::size_t columns, std::size_t row_chars,
                                         std::size_t rows) {
  const double bytes = double(header_chars + 1) + double(rows) * double(row_chars);
  if (bytes <= kMaxOutputBytes) return std::string();
  const double fit = std::floor((kMaxOutputBytes - double(header_chars + 1)) / double(row_chars));
  char text[400];
  std::snprintf(text, sizeof text,
                "the run asks for %zu rows of %zu columns, up to %.3g GB of CSV (%zu bytes a row at most); "
                "the cap is %.3g GB: use an output_step %.3g times as large, or split the run into runs of "
                "at most %.0f rows, each starting from the final state of the one before",
                rows, columns, bytes / 1e9, row_chars, kMaxOutputBytes / 1e9,
                std::ceil(10.0 * double(rows) / fit) / 10.0, fit);
  return text;
}

} // namespace commands
} // namespace ricimaf
