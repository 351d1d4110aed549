/// \file path_input.hpp
/// \brief What a `plan` run starts from, as plain values (part of `ricimaf::run`): the path file
///        of docs/files.md "Planning: plan" after loading (ricimaf/io/path_yaml.hpp fills it; a
///        binding may build it itself).
#pragma once

#include <string>
#include <vector>

#include "ricimaf/tracking/reference.hpp"

namespace ricimaf {
namespace run {

/// A path file (docs/model.md section 17): the geometry of a section 14 reference, the limits, the laps.
struct PathSpec {
  tracking::ReferenceKind reference_kind = tracking::ReferenceKind::Circle; ///< which reference
  tracking::CircleTpl<double> circle;         ///< its rate's sign: the direction round
  tracking::LemniscateTpl<double> lemniscate; ///< likewise
  /// The samples' points (x, y are used; the other columns are ignored).
  std::vector<tracking::ReferenceSample> samples;
  std::string samples_file; ///< where they came from (the path as resolved), for messages
  bool reverse = false;     ///< drive the path backwards

  double max_wheel_rate = 25.0;   ///< [rad/s], > 0
  double max_wheel_accel = 100.0; ///< [rad/s^2], > 0
  double torque_reserve = 0.3;    ///< [1], in [0, 1)
  double grip_reserve = 0.2;      ///< [1], in [0, 1)
  double laps = 1.0;              ///< circle and lemniscate: times round (> 0); samples: 1
};

} // namespace run
} // namespace ricimaf
