#pragma once
/// \file plant.hpp
/// The machine the firmware controls in this example: the simulated 3-PRS
/// compiled into the same image, in double in its own translation unit
/// (plant.cpp) whatever the controller's scalar. The same model as the host
/// run's `plant.method: ode` (sim/ode_integrator.hpp, docs/forward-dynamics.md):
///
///   q̈ = M⁻¹ (J_hᵀ (F + F_stop(h, ḣ)) − C q̇ − G)      (Huang 2025 eq. (28)–(29))
///
/// with M, C q̇, G from prs3::compute_dynamics_terms, one classical RK4 step per
/// control period with the slider forces held (zero-order hold), then the
/// encoders: counts = round(h · counts_per_rev / lead + σ·N(0, 1))
/// (core/actuator.hpp; σ the run's encoder noise, the host plant's generator
/// and seed). On real hardware this file is the machine itself (README.md).

#include <array>
#include <cstdint>

#include "pkm/core/types.hpp"
#include "pkm/prs3/model.hpp"

namespace fw {

struct PlantSetup {
  const pkm::prs3::Parameters<double>* robot;  ///< the plant's robot (its own inertia, noise)
  pkm::Vec3<double> q0;                        ///< start at rest here
  std::uint64_t seed;
  bool end_stops_enabled;
  double end_stop_stiffness_N_per_m;
  double end_stop_damping_s_per_m;
};

/// The one simulated machine of the image (its state lives in plant.cpp, in
/// .bss). Not real time: thread mode advances it between the controller's ticks.
///
/// At rest at setup.q0; the encoders read the exact heights (no noise) until
/// the first advance, like the host plant after its reset. False when q0 is
/// out of reach.
bool plant_reset(const PlantSetup& setup);
/// One RK4 step of dt_s with `force_N` held; false on a kinematics failure or
/// a non-finite state (the state is then left as it was).
bool plant_advance(const pkm::Vec3<double>& force_N, double dt_s);
/// What the encoders read now (counts from h = 0).
const std::array<std::int32_t, 3>& plant_encoder_counts();
/// The true pose (z, α, β) now.
const pkm::Vec3<double>& plant_pose();

}  // namespace fw
