/// \file output_times.hpp
/// \brief The output times of a run (docs/files.md, "Scenario file"): part of `ricimaf::run`.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace ricimaf {
namespace run {

/// The output times of docs/files.md: t_k = k * step for k = 0, 1, ... while t_k <= duration, plus
/// a last row at t = duration when duration is not a multiple of step.
///
/// "Multiple" is decided with a relative tolerance of 1e-9 of the step: duration / step is computed
/// in floating point, so 6.0 / 0.01 or 0.3 / 0.1 come out a few ulps away from the integer they
/// stand for (0.1 has no exact binary form). Without the tolerance such a scenario would get either
/// a last row at 5.99999... plus a near-duplicate at 6, or miss its final row. When it is a
/// multiple, the last row is placed at exactly t = duration. A duration shorter than 1e-9 of the
/// step is not a multiple: its rows are t = 0 and t = duration.
///
/// When the step is the double nearest 1/m for an integer m (0.01, 0.02, 0.5 as a file writes
/// them), t_k is computed as k / m, which is the double nearest to the decimal time, so t prints as
/// 0.57, not 0.5700000000000001 (57 * 0.01), and a row meant to sit on a breakpoint (a decimal in
/// the file) is exactly on it.
///
/// The times are strictly increasing from t_0 = 0 to the last, t = duration (a regular row that
/// rounding would put at or after the duration is dropped for the last row).
class OutputTimes {
public:
  /// \param duration [s], > 0; \param step [s], > 0; duration / step <= io::kMaxOutputRows (the
  /// loaders check all three; a larger ratio is clamped to 1e15 rows).
  OutputTimes(double duration, double step) : duration_(duration), step_(step) {
    const double inv = 1.0 / step;
    const double m = std::round(inv);
    per_second_ = (m >= 1.0 && 1.0 / m == step) ? m : 0.0;
    const double ratio = std::min(duration / step, 1e15);
    const double nearest = std::round(ratio);
    std::size_t last; // the last regular row, k = 0 .. last
    if (nearest >= 1.0 && std::abs(duration - nearest * step) <= kRelTol * step) {
      last = std::size_t(nearest); // its time is replaced by exactly `duration`
      extra_ = false;
      while (last > 1 && regular_time(last - 1) >= duration)
        --last;
    } else {
      last = std::size_t(std::floor(ratio));
      extra_ = true;
      while (last > 0 && regular_time(last) >= duration)
        --last;
    }
    regular_ = last + 1;
  }

  /// Number of rows.
  std::size_t count() const { return regular_ + (extra_ ? 1 : 0); }

  /// The time of row k [s], 0 <= k < count().
  double time(std::size_t k) const {
    if (k + 1 == count()) return duration_;
    return regular_time(k);
  }

  /// Relative tolerance (of the step) for "duration is a multiple of the step".
  static constexpr double kRelTol = 1e-9;

private:
  double regular_time(std::size_t k) const {
    return per_second_ > 0.0 ? double(k) / per_second_ : double(k) * step_;
  }

  double duration_, step_;
  std::size_t regular_ = 1;
  bool extra_ = false;
  double per_second_ = 0.0;
};
} // namespace run
} // namespace ricimaf
