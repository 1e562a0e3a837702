#pragma once
/// \file controller_state.hpp
/// The controller's objects, shared by its setup (controller_setup.cpp) and
/// its step (controller.cpp). Statically allocated (controller.cpp).

#include <optional>

#include "controller.hpp"
#include "pkm/control/prs3_controller.hpp"
#include "pkm/prs3/model.hpp"

namespace fw {

struct ControllerState {
  pkm::prs3::Model<ControlScalar> model;  ///< the controller's robot in its scalar
  std::optional<pkm::control::Prs3ControllerTpl<ControlScalar>> controller;
  pkm::Vec3<ControlScalar> trajectory_offset{pkm::Vec3<ControlScalar>::Zero()};
  ControlScalar period_s{0};
};

ControllerState& controller_state();

}  // namespace fw
