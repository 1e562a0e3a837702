/// \file size_image.cpp
/// The code-size images of docs/firmware.md: start-up and semihosting plus
/// one configuration of the core, in the image's scalar —
///   PKM_FW_SIZE_KIN   inverse and forward kinematics,
///   PKM_FW_SIZE_DYN   + the dynamics terms (M, C q̇, G),
///   PKM_FW_SIZE_STEP  the whole controller step (controller.cpp) and its setup.
/// The inputs are volatile, so nothing is folded away; arm-none-eabi-size
/// reads text, data and bss.
#include <cstdint>

#include "controller.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "run_config.hpp"

namespace {
using Scalar = fw::ControlScalar;
volatile Scalar g_in[6] = {Scalar(0.1), Scalar(0.05), Scalar(0.1), Scalar(0), Scalar(0), Scalar(0)};
volatile Scalar g_out[3];
volatile std::int32_t g_counts[3] = {2000000, 2000000, 2000000};
}  // namespace

int main() {
#if defined(PKM_FW_SIZE_STEP)
  fw::controller_setup();
  const std::array<std::int32_t, 3> counts{g_counts[0], g_counts[1], g_counts[2]};
  std::uint16_t status = fw::controller_start(counts);
  const fw::ControlOutput out = fw::controller_step(counts, 0);
  for (int i = 0; i < 3; ++i) g_out[i] = out.force_N[i];
  status |= out.stop_reason;
  return status;
#else
  const pkm::prs3::Model<Scalar> model(pkm_fw_run::kControllerRobot.cast<Scalar>());
  const pkm::Vec3<Scalar> q = pkm::Vec3<Scalar>(static_cast<Scalar>(g_in[0]), static_cast<Scalar>(g_in[1]),
                                                static_cast<Scalar>(g_in[2]));
  pkm::prs3::Configuration<Scalar> config;
  int status = static_cast<int>(pkm::prs3::compute_inverse_kinematics(model, q, config));
  pkm::Mat3<Scalar> J;
  const auto fk = pkm::prs3::compute_forward_kinematics(model, config.h_m, q, config, J);
  status |= static_cast<int>(fk.status);
  for (int i = 0; i < 3; ++i) g_out[i] = config.q[i];
#if defined(PKM_FW_SIZE_DYN)
  pkm::prs3::DynamicsData<Scalar> data;
  const pkm::Vec3<Scalar> qd = pkm::Vec3<Scalar>(static_cast<Scalar>(g_in[3]), static_cast<Scalar>(g_in[4]),
                                                 static_cast<Scalar>(g_in[5]));
  status |= static_cast<int>(pkm::prs3::compute_dynamics_terms(model, q, qd, data));
  for (int i = 0; i < 3; ++i) g_out[i] = data.G[i] + data.M(i, i) + data.C_qd[i];
#endif
  return status;
#endif
}
