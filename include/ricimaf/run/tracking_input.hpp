/// \file tracking_input.hpp
/// \brief What a `track` run starts from, as plain values (part of `ricimaf::run`): the tracking
///        file of docs/files.md "Closed-loop tracking" after loading (ricimaf/io/tracking_yaml.hpp
///        fills it; a binding may build it itself).
#pragma once

#include <string>
#include <vector>

#include "ricimaf/tracking/closed_loop.hpp"
#include "ricimaf/tracking/drives.hpp"
#include "ricimaf/tracking/reference.hpp"
#include "ricimaf/types.hpp"

namespace ricimaf {
namespace run {

/// A tracking experiment (docs/files.md "Closed-loop tracking").
struct Tracking {
  double duration = 0.0;    ///< [s], > 0
  double output_step = 0.0; ///< [s], > 0; rows as for a scenario
  /// The robot's start q(0) [m, rad] (off the reference, typically) and wheel rates [rad/s].
  Vector7<double> q0 = Vector7<double>::Zero();
  Vector2<double> eta0 = Vector2<double>::Zero(); ///< the initial wheel rates [rad/s]

  tracking::ReferenceKind reference_kind = tracking::ReferenceKind::Circle; ///< circle, lemniscate or samples
  tracking::CircleTpl<double> circle;         ///< the circle's parameters (reference_kind Circle)
  tracking::LemniscateTpl<double> lemniscate; ///< the lemniscate's parameters (reference_kind Lemniscate)
  /// The rows of a samples reference (owned here; reference() views them).
  std::vector<tracking::ReferenceSample> samples;
  std::string samples_file; ///< where they came from (the path as resolved), for messages
  bool reverse = false;     ///< drive the path backwards (docs/model.md section 14)

  /// The controller's settings (outer loop, gains, period, limits).
  tracking::ControllerSettingsTpl<double> controller;
  tracking::SensingSettingsTpl<double> sensing; ///< where the estimates come from
  /// The drive (docs/model.md section 14, "Drives"; tracking/drives.hpp): stepper, or torque with its k_v.
  tracking::DriveSettingsTpl<double> drive;
  /// The controller's parameter file as resolved (empty: the controller uses the robot's model).
  std::string controller_params_file;

  /// The reference; a samples reference is a view of `samples` (valid while this Tracking lives
  /// and its samples are unchanged).
  tracking::Reference reference() const {
    switch (reference_kind) {
    case tracking::ReferenceKind::Lemniscate:
      return tracking::Reference::lemniscate(lemniscate, reverse);
    case tracking::ReferenceKind::Samples:
      return tracking::Reference::samples(samples.data(), int(samples.size()), reverse);
    default:
      return tracking::Reference::circle(circle, reverse);
    }
  }
};

} // namespace run
} // namespace ricimaf
