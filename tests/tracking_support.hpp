// Shared helpers of the closed-loop tests (test_tracking_loop.cpp, test_pure_pursuit.cpp): the
// core integrator as `track --integrator rk` sets it up at tight tolerances, and true sensing.
#pragma once

#include <ricimaf/ricimaf.hpp>

namespace ricimaf_test {

/// The rk integrator as `track --integrator rk` sets it up, at tight tolerances.
inline ricimaf::RkOptionsTpl<double> tight(double rtol = 1e-11) {
  ricimaf::RkOptionsTpl<double> o;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  o.dense_output = true;
  o.keep_step_at_events = true;
  o.max_steps =
      2000000; // a loop broken unstable fails here instead of stepping ever smaller (runs need < 1e5)
  return o;
}

/// True sensing, exact angles.
inline ricimaf::tracking::SensingSettingsTpl<double> truth() {
  ricimaf::tracking::SensingSettingsTpl<double> s;
  s.pose = ricimaf::tracking::PoseSensing::True;
  s.caster = ricimaf::tracking::CasterSensing::True;
  s.counts_per_rev = 0;
  return s;
}

} // namespace ricimaf_test
