/// \file ricimaf.hpp
/// \brief Umbrella header of `ricimaf::core`: the Eigen-only physics of the RICIMAF robot.
///        Pulls in nothing but Eigen and the C++ standard library's `<cmath>` and `<limits>`.
#pragma once

#include "ricimaf/version.hpp"
#include "ricimaf/layout.hpp"
#include "ricimaf/validation.hpp"
#include "ricimaf/params.hpp"
#include "ricimaf/types.hpp"
#include "ricimaf/kinematics.hpp"
#include "ricimaf/constraints.hpp"
#include "ricimaf/dynamics.hpp"
#include "ricimaf/dae.hpp"
#include "ricimaf/loads.hpp"
#include "ricimaf/stepper.hpp"
#include "ricimaf/drive_params.hpp"
#include "ricimaf/profile.hpp"
#include "ricimaf/component.hpp"
#include "ricimaf/trajectory.hpp"
#include "ricimaf/rk.hpp"
#include "ricimaf/motion.hpp"
#include "ricimaf/stepper_drive.hpp"
#include "ricimaf/tracking/angle.hpp"
#include "ricimaf/tracking/reference.hpp"
#include "ricimaf/tracking/controller.hpp"
#include "ricimaf/tracking/sensing.hpp"
#include "ricimaf/tracking/closed_loop.hpp"
