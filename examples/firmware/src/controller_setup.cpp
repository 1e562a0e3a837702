/// \file controller_setup.cpp
/// Setup of the controller (controller.hpp): the run's double values
/// (generated/run_config.hpp) converted once to the controller's scalar. Not
/// real time; the only place a float image converts from double.
#include "controller_state.hpp"
#include "run_config.hpp"

namespace fw {

const char* controller_scalar_name() { return sizeof(ControlScalar) == 4 ? "float" : "double"; }

void controller_setup() {
  ControllerState& s = controller_state();
  s.model = pkm::prs3::Model<ControlScalar>(pkm_fw_run::kControllerRobot.cast<ControlScalar>());
  s.controller.emplace(s.model, pkm_fw_run::kController.cast<ControlScalar>());
  s.trajectory_offset = pkm_fw_run::kTrajectoryOffset.cast<ControlScalar>();
  s.period_s = static_cast<ControlScalar>(1.0 / pkm_fw_run::kRateHz);
}

std::uint16_t controller_start(const std::array<std::int32_t, 3>& counts) {
  ControllerState& s = controller_state();
  pkm::control::ControllerInputTpl<ControlScalar> in;
  in.encoder_counts = counts;
  return s.controller->start(in, s.period_s);
}

}  // namespace fw
