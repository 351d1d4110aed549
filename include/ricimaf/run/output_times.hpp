/// \file output_times.hpp
/// \brief The output times of a run (INTERFACE.md, "Scenario file"): part of `ricimaf::run`.
#pragma once

#include <cmath>
#include <cstddef>

namespace ricimaf {
namespace run {

/// The output times of INTERFACE.md: t_k = k * step for k = 0, 1, ... while t_k <= duration, plus
/// a last row at t = duration when duration is not a multiple of step.
///
/// "Multiple" is decided with a relative tolerance of 1e-9 of the step: duration / step is computed
/// in floating point, so 6.0 / 0.01 or 0.3 / 0.1 come out a few ulps away from the integer they
/// stand for (0.1 has no exact binary form). Without the tolerance such a scenario would get either
/// a last row at 5.99999... plus a near-duplicate at 6, or miss its final row. When it is a
/// multiple, the last row is placed at exactly t = duration.
///
/// When the step is 1/m for an integer m (0.01, 0.02, 0.5), t_k is computed as k / m, which is the
/// double nearest to the decimal time, so t prints as 0.57, not 0.5700000000000001 (57 * 0.01), and
/// a row meant to sit on a breakpoint (a decimal in the file) is exactly on it.
class OutputTimes {
public:
  /// \param duration [s], > 0; \param step [s], > 0 (the loaders check both).
  OutputTimes(double duration, double step) : duration_(duration), step_(step) {
    const double ratio = duration / step;
    const double nearest = std::round(ratio);
    if (std::abs(duration - nearest * step) <= kRelTol * step) {
      regular_ = std::size_t(nearest) + 1; // k = 0 .. nearest; the last is t = duration
      extra_ = false;
    } else {
      regular_ = std::size_t(std::floor(ratio)) + 1;
      extra_ = true;
    }
    const double inv = 1.0 / step;
    const double m = std::round(inv);
    per_second_ = (m >= 1.0 && std::abs(inv - m) <= kRelTol * inv) ? m : 0.0;
  }

  /// Number of rows.
  std::size_t count() const { return regular_ + (extra_ ? 1 : 0); }

  /// The time of row k [s], 0 <= k < count().
  double time(std::size_t k) const {
    if (k + 1 == count()) return duration_;
    return per_second_ > 0.0 ? double(k) / per_second_ : double(k) * step_;
  }

  /// Relative tolerance (of the step) for "duration is a multiple of the step".
  static constexpr double kRelTol = 1e-9;

private:
  double duration_, step_;
  std::size_t regular_ = 1;
  bool extra_ = false;
  double per_second_ = 0.0;
};

} // namespace run
} // namespace ricimaf
