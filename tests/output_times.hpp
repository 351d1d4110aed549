// The output times of docs/files.md for tests that run cases without the YAML loader (whose
// io::OutputTimes is the production version): k * step while <= duration, plus duration.
#pragma once

#include <vector>

namespace ricimaf_test {

inline std::vector<double> output_times(double duration, double step) {
  std::vector<double> t;
  for (long k = 0;; ++k) {
    const double tk = double(k) * step;
    if (tk > duration + 1e-9 * step) break; // 1e-9 of the step: the same rule as io::OutputTimes
    t.push_back(tk);
  }
  if (duration - t.back() > 1e-9 * step) t.push_back(duration);
  return t;
}

} // namespace ricimaf_test
