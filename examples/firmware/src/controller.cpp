/// \file controller.cpp
/// The real-time controller step of the image in PKM_FW_SCALAR
/// (controller.hpp). This translation unit is the one
/// scripts/firmware-qemu.sh disassembles: in a float image it must hold no
/// double arithmetic (no __aeabi_d* call, no .f64 instruction).
#include "controller_state.hpp"
#include "pkm/control/trajectory.hpp"
#include "run_config.hpp"

namespace fw {

namespace {
ControllerState g_state;
}  // namespace

ControllerState& controller_state() { return g_state; }

ControlOutput controller_step(const std::array<std::int32_t, 3>& counts, std::uint32_t k) {
  ControllerState& s = g_state;
  const ControlScalar t = static_cast<ControlScalar>(k) * s.period_s;
  pkm::control::TrajectorySampleTpl<ControlScalar> ref = pkm_fw_run::kTrajectory.sample<ControlScalar>(t);
  ref.q += s.trajectory_offset;
  pkm::control::ControllerInputTpl<ControlScalar> in;
  in.encoder_counts = counts;
  const pkm::control::ControllerOutputTpl<ControlScalar>& out = s.controller->step(in, ref, s.period_s);
  ControlOutput o;
  for (int i = 0; i < 3; ++i) o.force_N[i] = out.force_N[i];
  o.stop_reason = out.stop_reason;
  return o;
}

}  // namespace fw
