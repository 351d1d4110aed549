/// \file drives.hpp
/// \brief The registry of the closed loop's drives (docs/model.md section 14, "Drives"): the choice
///        `drive.kind` of a tracking file, each alternative with its name, its settings and the
///        drive it builds for ClosedLoopTpl. A new drive is its class (the interface of
///        StepRateDriveTpl and ComputedTorqueDriveTpl, closed_loop.hpp), its settings struct here
///        and its line in DriveSettingsTpl; the loader, its messages, Python and docs/files.md
///        follow from the list (docs/extending.md).
///
/// A drive's settings struct provides kName and for_each_setting() (choice.hpp), `using Drive`
/// (the drive class) and `Drive make(const DriveModelTpl<Scalar> &robot, const ControllerSettingsTpl<Scalar>
/// &controller) const`.
///
/// Core: Eigen only, fixed sizes, no heap, no exceptions, float and double.
#pragma once

#include <cmath>
#include <variant>

#include "ricimaf/tracking/choice.hpp"
#include "ricimaf/tracking/closed_loop.hpp"

namespace ricimaf {
namespace tracking {

/// `drive.kind: stepper`: the controller's wheel rates are the step rate of the robot's stepper
/// motors (its parameter file's stepper: section), ramping over each period when the acceleration
/// is limited (StepRateDriveTpl). No settings of its own.
template <typename Scalar>
struct StepperDriveSettingsTpl {
  /// The name the tracking file and Python give this choice (tracking/choice.hpp).
  static constexpr const char *kName = "stepper";
  /// Calls f(key, value, range) for each setting, in the file's order: the loader, the checks and Python read
  /// them from it.
  template <typename Self, typename F>
  static void for_each_setting(Self &, F &&) {}
  using Drive = StepRateDriveTpl<Scalar>; ///< the drive these settings make
  /// \param robot a model with stepper parameters (the caller checks robot.stepper().has_value()).
  /// \param controller the controller's settings (a finite acceleration limit makes the step rate ramp).
  Drive make(const DriveModelTpl<Scalar> &robot, const ControllerSettingsTpl<Scalar> &controller) const {
    using std::isfinite;
    return Drive(StepperPairTpl<Scalar>(robot), isfinite(controller.limits.max_accel));
  }
};

/// `drive.kind: torque`: the computed-torque inner loop (ComputedTorqueDriveTpl) with its gain.
template <typename Scalar>
struct TorqueDriveSettingsTpl {
  Scalar kv = Scalar(50); ///< k_v [1/s], > 0, with k_v T < 2 (the sampled inner loop's stability)

  /// The name the tracking file and Python give this choice (tracking/choice.hpp).
  static constexpr const char *kName = "torque";
  /// Calls f(key, value, range) for each setting, in the file's order: the loader, the checks and Python read
  /// them from it.
  template <typename Self, typename F>
  static void for_each_setting(Self &d, F &&f) {
    f(Setting{"kv", "1/s", Bound::Positive}, d.kv);
  }
  using Drive = ComputedTorqueDriveTpl<Scalar>; ///< the drive these settings make
  /// The computed-torque drive of these settings (k_v).
  Drive make(const DriveModelTpl<Scalar> &, const ControllerSettingsTpl<Scalar> &) const { return Drive(kv); }
};

/// The drive of a closed loop and its settings; the first alternative is the default.
template <typename Scalar>
using DriveSettingsTpl = std::variant<StepperDriveSettingsTpl<Scalar>, TorqueDriveSettingsTpl<Scalar>>;

/// Whether the drive `d` holds is a stepper drive (commanded wheel angles exist: pose sensing
/// `steps` is possible, and the robot needs its stepper: section).
template <typename Scalar>
bool steps_commanded(const DriveSettingsTpl<Scalar> &d) {
  return visit_choice(d, [](const auto &a) { return std::decay_t<decltype(a)>::Drive::kSteps; });
}

} // namespace tracking
} // namespace ricimaf
