#pragma once
/// \file open_loop.hpp
/// Batch open-loop simulation (what `pkm sim` runs): a Plant stepped every
/// dt with slider forces F(t) acting as a continuous function of time inside
/// the integrator (src/sim/open_loop.cpp), a callback per sample, and a summary — steps, the
/// largest loop-closure residual, energy drift where the run is
/// conservative, wall time and real-time factor. Setup-level code.

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "pkm/core/types.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/sim/ida_integrator.hpp"
#include "pkm/sim/plant.hpp"
#include "pkm/sim/state.hpp"
#include "pkm/sim/status.hpp"

namespace pkm::sim {

struct OpenLoopOptions {
  double duration_s{1.0};
  double dt_s{1e-3};  ///< output period (the forces are evaluated wherever the integrator needs them)
  Vec3<double> start_q{Vec3<double>::Zero()};
  Vec3<double> start_qd{Vec3<double>::Zero()};
  PlantOptions plant{};
};

/// Slider forces along +Z at time t (N).
using ForceFunction = std::function<Vec3<double>(double t_s)>;
/// Called at t = 0 and after every period with the state and the work of the forces so far.
using SampleCallback = std::function<void(const MechanismState& state, double work_J)>;

struct OpenLoopSummary {
  SimStatus status{SimStatus::kOk};  ///< first non-ok status (the run stops at a failure)
  long periods{0};                   ///< control periods completed
  long integrator_steps{0};
  IdaStats ida{};
  double t_end_s{0};
  double max_constraint_residual_m{0};
  double max_velocity_residual_m_s{0};
  /// E = T + V − W (W: work of the slider forces). Meaningful when
  /// `conservative` (no friction, no disturbance).
  bool conservative{false};
  bool end_stop_contact{false};  ///< a slider went past its stroke into an end stop (end_stop.hpp): not conservative
  double energy_start_J{0};
  double max_energy_drift_J{0};         ///< max |E(t) − E(0)|
  double max_kinetic_J{0};
  double energy_drift_relative{0};      ///< max |E(t) − E(0)| / max_t T(t)
  double wall_time_s{0};
  double real_time_factor{0};           ///< simulated time / wall time
};

/// The columns of an open-loop trajectory table, in order (`pkm sim --out`):
/// t, z, alpha, beta, x, y, gamma, h1..h3, dh1..dh3, constraint_residual,
/// kinetic_energy, potential_energy, work (s, m, rad, m/s, m, J).
inline constexpr std::size_t kOpenLoopColumnCount = 17;
std::vector<std::string> open_loop_columns();

/// One row of open_loop_columns() for a sample (SampleCallback's arguments).
std::array<double, kOpenLoopColumnCount> open_loop_row(const MechanismState& state, double work_J);

/// Runs the open loop; throws only for bad options (from Plant's constructor).
OpenLoopSummary simulate_open_loop(const prs3::Parameters<double>& parameters, const OpenLoopOptions& options,
                                   const ForceFunction& force, const SampleCallback& on_sample = {});

}  // namespace pkm::sim
