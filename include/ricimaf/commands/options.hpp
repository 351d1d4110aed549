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
  OptionError(std::string option, std::string value, std::string allowed)
      : std::invalid_argument(option + " = " + value + ": " + allowed), option_(std::move(option)),
        value_(std::move(value)), allowed_(std::move(allowed)) {}
  const std::string &option() const { return option_; }
  const std::string &value() const { return value_; }
  const std::string &allowed() const { return allowed_; }

private:
  std::string option_, value_, allowed_;
};

/// The integrators of simulate and drive.
enum class IntegratorKind {
  Ida, ///< SUNDIALS IDA on the 19-unknown DAE (MODEL.md section 8), the reference path
  Rk,  ///< the core's Dormand-Prince 5(4) on the reduced 9-state ODE (MODEL.md section 7)
};

/// Tolerances and the step cap, shared by every command.
struct Tolerances {
  double rtol = 1e-8;  ///< relative tolerance [1] (INTERFACE.md default)
  double atol = 1e-10; ///< absolute tolerance [m, rad, m/s, rad/s] (INTERFACE.md default)
  long max_steps = 0;  ///< stop with a solver failure after this many steps; 0: no cap
};

/// \throws OptionError unless rtol and atol are finite and > 0 and max_steps >= 0.
inline void check(const Tolerances &tol) {
  if (!(std::isfinite(tol.rtol) && tol.rtol > 0.0))
    throw OptionError("rtol", run::summary_number(tol.rtol),
                      "the relative tolerance must be a finite number > 0");
  if (!(std::isfinite(tol.atol) && tol.atol > 0.0))
    throw OptionError("atol", run::summary_number(tol.atol),
                      "the absolute tolerance must be a finite number > 0");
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
