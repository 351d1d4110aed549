/// \file drive_params.hpp
/// \brief The robot with its drive: the robot's parameters (docs/model.md section 3) and, optionally,
///        those of its stepper motors (docs/model.md section 13), i.e. what a parameter file holds;
///        and the validated model of both, what the commands that drive the motors take.
///
/// Part of `ricimaf::core`: no heap (std::optional holds the stepper in place), no exceptions
/// required (DriveModelTpl::create() for firmware; has_value() and operator*, never value()).
#pragma once

#include <optional>

#include "ricimaf/params.hpp"
#include "ricimaf/stepper.hpp"

namespace ricimaf {

/// The parameters of a parameter file: the robot's (docs/model.md section 3) and, when the file has a
/// `stepper:` section, its motors' (docs/model.md section 13). Default-constructed it holds the RICIMAF
/// values of both (data/params.yaml); a robot without stepper motors has `stepper` empty.
template <typename Scalar>
struct DriveParamsTpl {
  ParamsTpl<Scalar> robot;                                          ///< docs/model.md section 3
  std::optional<StepperTpl<Scalar>> stepper = StepperTpl<Scalar>{}; ///< docs/model.md section 13, or none

  /// The same parameters in another scalar type.
  template <typename Other>
  DriveParamsTpl<Other> cast() const {
    DriveParamsTpl<Other> o;
    o.robot = robot.template cast<Other>();
    if (stepper.has_value())
      o.stepper = stepper->template cast<Other>();
    else
      o.stepper.reset();
    return o;
  }
};

using DriveParams = DriveParamsTpl<double>; ///< DriveParamsTpl in double
using DriveParamsf = DriveParamsTpl<float>; ///< DriveParamsTpl in float

/// Checks the robot's parameters, then the stepper's when there are any (the ranges of
/// docs/files.md and docs/model.md section 13); no exceptions, usable in firmware.
/// \return the first parameter out of range, or `ok`.
template <typename Scalar>
ParamCheck validate(const DriveParamsTpl<Scalar> &params) {
  const ParamCheck robot = validate(params.robot);
  if (!robot.ok || !params.stepper.has_value()) return robot;
  return validate(*params.stepper);
}

/// The robot's model (ModelTpl: the validated robot parameters and their derived constants) with
/// the validated parameters of its stepper motors, if it has any (docs/model.md section 13). It is a
/// ModelTpl, so every physics function takes it; what drives the motors (StepperPairTpl, the
/// `drive`, `pullout`, `inverse` and `track` commands) reads stepper() from it. Immutable.
template <typename Scalar>
class DriveModelTpl : public ModelTpl<Scalar> {
public:
  /// The RICIMAF robot with its motors (DriveParamsTpl's defaults).
  DriveModelTpl() : stepper_(StepperTpl<Scalar>{}) {}

  /// Validates `params` (validate(): the robot's keys first, then the stepper's) and derives the
  /// constants. On invalid parameters: throws InvalidParameter when exceptions are on; otherwise
  /// calls invalid_parameter_handler() (a trap by default). Firmware: see create().
  explicit DriveModelTpl(const DriveParamsTpl<Scalar> &params)
      : ModelTpl<Scalar>(params.robot), stepper_(params.stepper) {
    if (!stepper_.has_value()) return;
    const ParamCheck check = validate(*stepper_);
    if (!check.ok) reject_parameters(check);
  }

  /// The firmware form of the validating constructor: no exception, no abort. On success `out`
  /// holds the model of `params`; on failure `out` is unchanged. \return the outcome of validate().
  static ParamCheck create(const DriveParamsTpl<Scalar> &params, DriveModelTpl &out) {
    const ParamCheck check = validate(params);
    if (check.ok) out = DriveModelTpl(params);
    return check;
  }

  /// The stepper motors' parameters (docs/model.md section 13), empty when the robot has none.
  const std::optional<StepperTpl<Scalar>> &stepper() const { return stepper_; }
  /// The parameters it was built from.
  DriveParamsTpl<Scalar> drive_params() const { return {this->params(), stepper_}; }

  /// The same model in another scalar type.
  template <typename Other>
  DriveModelTpl<Other> cast() const {
    return DriveModelTpl<Other>(drive_params().template cast<Other>());
  }

private:
  std::optional<StepperTpl<Scalar>> stepper_;
};

using DriveModel = DriveModelTpl<double>; ///< DriveModelTpl in double
using DriveModelf = DriveModelTpl<float>; ///< DriveModelTpl in float

} // namespace ricimaf
