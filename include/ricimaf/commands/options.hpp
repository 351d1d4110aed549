/// \file options.hpp
/// \brief What the commands share: the integrator choice, the tolerances, and the error a bad
///        option raises (part of `ricimaf::commands`).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "ricimaf/rk.hpp"
#include "ricimaf/run/summary.hpp"

namespace ricimaf {
namespace commands {

/// A bad option of a command: which option (its library name, e.g. "rtol", "max_steps"), the
/// value as given and what is allowed. what() reads "rtol = 0: the relative tolerance must be a
/// finite number > 0"; the command line names the option its own way (--rtol).
class OptionError : public std::invalid_argument {
public:
  /// The error of `option` given `value`, with what it allows.
  OptionError(std::string option, std::string value, std::string allowed)
      : std::invalid_argument(option + " = " + value + ": " + allowed), option_(std::move(option)),
        value_(std::move(value)), allowed_(std::move(allowed)) {}
  /// The option's name as the library spells it.
  const std::string &option() const { return option_; }
  /// The value given, as text.
  const std::string &value() const { return value_; }
  /// What the option allows.
  const std::string &allowed() const { return allowed_; }

private:
  std::string option_, value_, allowed_;
};

/// The integrators of simulate and drive.
enum class IntegratorKind {
  Ida, ///< SUNDIALS IDA on the 19-unknown DAE (docs/model.md section 8), the reference path
  Rk,  ///< the core's Dormand-Prince 5(4) on the reduced 9-state ODE (docs/model.md section 7)
};

/// Tolerances and the step cap, shared by every command.
struct Tolerances {
  double rtol = 1e-8;  ///< relative tolerance [1] (docs/files.md default)
  double atol = 1e-10; ///< absolute tolerance [m, rad, m/s, rad/s] (docs/files.md default)
  long max_steps = 0;  ///< stop with a solver failure after this many steps; 0: no cap
};

///@{
/// The ranges check() allows (docs/reliability.md, "Bounds"). Below kMinRtol a step's relative
/// error would have to be within ~50 ulp, which the error estimates cannot resolve: the step size
/// collapses (rtol 1e-20 ran for ever with rk and inverse, IDA fails at t = 0 from 1e-14). Above
/// kMaxRtol the error test no longer controls the physics (rtol 0.1 reports slips that tighter
/// runs do not have; 1e10 gave a constraint residual of 1.2e4 m/s with exit 0). atol is in m,
/// rad, m/s, rad/s: below kMinAtol it means nothing for any double of the state's scale and only
/// makes values crossing zero unattainable (IDA with atol 1e-30: first step 3e-37 s, then a
/// failure); above kMaxAtol (a millimetre, a milliradian) the end points move by centimetres
/// (atol 0.1: bench10 ends 16 m off).
constexpr double kMinRtol = 1e-14, kMaxRtol = 1e-2;
constexpr double kMinAtol = 1e-20, kMaxAtol = 1e-3;
///@}

/// The allowed range of "rtol" or "atol" in words, for messages and help texts.
inline std::string tolerance_range(const std::string &which) {
  return which == "rtol" ? "a number from 1e-14 to 0.01" : "a number from 1e-20 to 0.001";
}

/// \throws OptionError unless kMinRtol <= rtol <= kMaxRtol, kMinAtol <= atol <= kMaxAtol and
///         max_steps >= 0.
inline void check(const Tolerances &tol) {
  if (!(std::isfinite(tol.rtol) && tol.rtol >= kMinRtol && tol.rtol <= kMaxRtol))
    throw OptionError(
        "rtol", run::summary_number(tol.rtol),
        "the relative tolerance must be " + tolerance_range("rtol") +
            " (tighter cannot be resolved in double precision, looser no longer controls the error)");
  if (!(std::isfinite(tol.atol) && tol.atol >= kMinAtol && tol.atol <= kMaxAtol))
    throw OptionError("atol", run::summary_number(tol.atol),
                      "the absolute tolerance must be " + tolerance_range("atol") +
                          " (m, rad, m/s, rad/s; below 1e-20 it only stalls the steps near zero, above 0.001 "
                          "the error is no longer controlled)");
  if (tol.max_steps < 0)
    throw OptionError("max_steps", std::to_string(tol.max_steps), "must be >= 0 (0: no cap)");
}

/// The core integrator's options for these tolerances.
inline RkOptionsTpl<double> rk_options(const Tolerances &tol, bool dense_output) {
  RkOptionsTpl<double> opt;
  opt.rtol = tol.rtol;
  opt.atol = tol.atol;
  opt.max_steps = tol.max_steps;
  opt.dense_output = dense_output;
  return opt;
}

} // namespace commands
} // namespace ricimaf
