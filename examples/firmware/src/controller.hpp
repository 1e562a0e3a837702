#pragma once
/// \file controller.hpp
/// The controller of the image: pkm::control::Prs3ControllerTpl<Scalar>
/// (control/prs3_controller.hpp) on the run's controller robot and
/// configuration (generated/run_config.hpp), in the image's scalar
/// PKM_FW_SCALAR (float or double). The real-time step is its own
/// translation unit (controller.cpp), so its object code can be checked for
/// double arithmetic; the setup, which converts the run's double values once,
/// is another (controller_setup.cpp).

#include <array>
#include <cstdint>

#ifndef PKM_FW_SCALAR
#error "PKM_FW_SCALAR (float or double) is set by examples/firmware/CMakeLists.txt"
#endif

namespace fw {

using ControlScalar = PKM_FW_SCALAR;

/// Forces of one step, N, and the latched stop reasons (0: running).
struct ControlOutput {
  std::array<ControlScalar, 3> force_N{};
  std::uint16_t stop_reason{0};
};

/// The name of the controller's scalar, "float" or "double".
const char* controller_scalar_name();
/// Builds the controller's model and configuration in its scalar (setup: once).
void controller_setup();
/// start() on the first reading; the stop reasons (0: running).
std::uint16_t controller_start(const std::array<std::int32_t, 3>& counts);
/// One step at cycle k (t = k T, dt = T = 1 / rate): the reference sampled in
/// the controller's scalar, then Prs3ControllerTpl::step. Real time.
ControlOutput controller_step(const std::array<std::int32_t, 3>& counts, std::uint32_t k);

}  // namespace fw
