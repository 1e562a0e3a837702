// Batch open-loop simulation (include/pkm/sim/open_loop.hpp).
#include "pkm/sim/open_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace pkm::sim {

std::vector<std::string> open_loop_columns() {
  return {"t",   "z",   "alpha", "beta", "x",  "y",  "gamma", "h1", "h2", "h3",
          "dh1", "dh2", "dh3",   "constraint_residual", "kinetic_energy", "potential_energy", "work"};
}

std::array<double, kOpenLoopColumnCount> open_loop_row(const MechanismState& s, double work_J) {
  return {s.t_s,      s.q[0],     s.q[1],     s.q[2], s.x_m,  s.y_m, s.gamma_rad, s.h_m[0], s.h_m[1],
          s.h_m[2],   s.hd_m_s[0], s.hd_m_s[1], s.hd_m_s[2], s.constraint_residual_m, s.kinetic_J,
          s.potential_J, work_J};
}

OpenLoopSummary simulate_open_loop(const prs3::Parameters<double>& parameters, const OpenLoopOptions& options,
                                   const ForceFunction& force, const SampleCallback& on_sample) {
  if (!(options.dt_s > 0) || !(options.duration_s > 0)) {
    throw std::invalid_argument("pkm::sim::simulate_open_loop: duration and dt must be > 0");
  }
  if (!force) throw std::invalid_argument("pkm::sim::simulate_open_loop: no force function");
  // The forces act as a continuous function of time inside the integrator (not
  // held over each period), so a time-varying or tabulated force is integrated
  // as given; with no held input left, IDA may step freely and interpolate.
  PlantOptions plant_options = options.plant;
  plant_options.ida.stop_at_samples = false;
  plant_options.ode.report_energy = true;  // the summary reports the energy balance
  Plant plant(parameters, plant_options);
  plant.set_disturbance_function([force](double t, AppliedLoads<double>& loads) { loads.slider_force_N += force(t); });
  OpenLoopSummary sum;
  sum.conservative = !options.plant.friction;
  const auto wall_start = std::chrono::steady_clock::now();
  sum.status = plant.reset(options.start_q, options.start_qd, Vec3<double>::Zero(), 0.0);
  if (sum.status != SimStatus::kOk) return sum;
  // Work of the slider forces, W = ∫ Fᵀḣ dt, by the trapezoidal rule on the
  // samples (exact for constant forces: Fᵀ(h − h₀)).
  double work_J = 0;
  Vec3<double> last_F = force(0.0), last_h = plant.state().h_m;
  const prs3::Limits<double>& lim = plant.model().parameters().limits;
  auto record = [&](const MechanismState& s) {
    if ((s.h_m.array() > lim.slider_max_m).any() || (s.h_m.array() < lim.slider_min_m).any()) {
      sum.end_stop_contact = true;
      sum.conservative = false;  // the stop dissipates; its spring energy is not in T + V
    }
    sum.max_constraint_residual_m = std::max(sum.max_constraint_residual_m, s.constraint_residual_m);
    sum.max_velocity_residual_m_s = std::max(sum.max_velocity_residual_m_s, s.velocity_residual_m_s);
    const double E = s.kinetic_J + s.potential_J - work_J;
    if (sum.periods == 0) sum.energy_start_J = E;
    sum.max_energy_drift_J = std::max(sum.max_energy_drift_J, std::abs(E - sum.energy_start_J));
    sum.max_kinetic_J = std::max(sum.max_kinetic_J, s.kinetic_J);
    if (on_sample) on_sample(s, work_J);
  };
  record(plant.state());
  const long periods = std::lround(options.duration_s / options.dt_s);
  SensorReadings readings;
  for (long n = 0; n < periods; ++n) {
    const SimStatus st = plant.step(Vec3<double>::Zero(), options.dt_s, readings);
    const Vec3<double> F = force(plant.state().t_s);
    work_J += 0.5 * (F + last_F).dot(plant.state().h_m - last_h);
    last_F = F;
    last_h = plant.state().h_m;
    if (!is_usable(st) || st == SimStatus::kConstraintViolation) {
      sum.status = st;
      break;
    }
    if (st != SimStatus::kOk && sum.status == SimStatus::kOk) sum.status = st;
    ++sum.periods;
    record(plant.state());
  }
  const auto wall_end = std::chrono::steady_clock::now();
  sum.wall_time_s = std::chrono::duration<double>(wall_end - wall_start).count();
  sum.t_end_s = plant.state().t_s;
  sum.real_time_factor = sum.wall_time_s > 0 ? sum.t_end_s / sum.wall_time_s : 0.0;
  sum.integrator_steps = plant.integrator_steps();
  sum.ida = plant.ida_stats();
  sum.energy_drift_relative = sum.max_kinetic_J > 0 ? sum.max_energy_drift_J / sum.max_kinetic_J : 0.0;
  return sum;
}

}  // namespace pkm::sim
