/// \file plant.cpp
/// The simulated 3-PRS of the example (plant.hpp), in double. The RK4 step
/// and the encoder model follow the host plant's, sim/ode_integrator.cpp and
/// sim/plant.cpp (`plant.method: ode`), operation for operation, so a
/// firmware run and `pkm run --plant ode` of the same run file see the same
/// machine.
#include "plant.hpp"

#include <cmath>
#include <random>

#include "pkm/core/actuator.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/sim/end_stop.hpp"

namespace fw {
namespace {

struct Machine {
  pkm::prs3::Model<double> model;
  pkm::sim::EndStopParameters stops;
  pkm::prs3::DynamicsData<double> stage;  ///< RK4 stages 2–4
  pkm::prs3::DynamicsData<double> end;    ///< at (q, q̇): the next first stage
  pkm::Vec3<double> q{pkm::Vec3<double>::Zero()}, qd{pkm::Vec3<double>::Zero()};
  pkm::Vec3<double> F{pkm::Vec3<double>::Zero()};
  std::array<std::int32_t, 3> counts{};
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  double t{0};
};
Machine g_machine;

/// q̈ from the terms at (q, q̇) with the held forces and the end stops
/// (sim/ode_integrator.cpp, acceleration_from_terms).
void acceleration_from_terms(const Machine& m, const pkm::prs3::DynamicsData<double>& terms, pkm::Vec3<double>& qdd) {
  pkm::Vec3<double> F = m.F;
  const auto& lim = m.model.parameters().limits;
  for (int i = 0; i < 3; ++i) {
    F[i] += pkm::sim::end_stop_force(terms.config.h_m[i], terms.rates.hd[i], lim.slider_min_m, lim.slider_max_m,
                                     m.stops);
  }
  // Huang 2025 eq. (28)–(29), no external wrench.
  const pkm::Vec3<double> rhs = terms.vel.J_h_q.transpose() * F +
                                pkm::prs3::generalized_wrench(terms, pkm::prs3::PlatformWrench<double>{}) -
                                terms.C_qd - terms.G;
  qdd.noalias() = terms.M.inverse() * rhs;
}

bool acceleration(Machine& m, const pkm::Vec3<double>& q, const pkm::Vec3<double>& qd, pkm::Vec3<double>& qdd) {
  if (pkm::prs3::compute_dynamics_terms(m.model, q, qd, m.stage) != pkm::KinematicsStatus::kOk) return false;
  acceleration_from_terms(m, m.stage, qdd);
  return true;
}

void read_encoders(Machine& m, bool noise) {
  const pkm::ActuatorParameters<double>& a = m.model.parameters().actuator;
  const double sigma = noise ? a.encoder_noise_counts : 0.0;
  for (int i = 0; i < 3; ++i) {
    double counts = pkm::encoder_counts_exact(m.end.config.h_m[i], a);
    if (sigma > 0) counts += sigma * m.normal(m.rng);
    m.counts[i] = static_cast<std::int32_t>(std::llround(counts));
  }
}

}  // namespace

bool plant_reset(const PlantSetup& setup) {
  Machine& m = g_machine;
  m.model = pkm::prs3::Model<double>(*setup.robot);
  m.stops = {setup.end_stops_enabled, setup.end_stop_stiffness_N_per_m, setup.end_stop_damping_s_per_m};
  m.rng.seed(setup.seed);
  m.normal.reset();
  m.q = setup.q0;
  m.qd.setZero();
  m.F.setZero();
  m.t = 0;
  if (pkm::prs3::compute_dynamics_terms(m.model, m.q, m.qd, m.end) != pkm::KinematicsStatus::kOk) return false;
  read_encoders(m, false);
  return true;
}

bool plant_advance(const pkm::Vec3<double>& force_N, double dt_s) {
  Machine& m = g_machine;
  m.F = force_N;
  const double h = dt_s;
  // Classical RK4 on (q, q̇), the first stage from the terms at (q, q̇).
  pkm::Vec3<double> a1, a2, a3, a4;
  acceleration_from_terms(m, m.end, a1);
  const pkm::Vec3<double> v1 = m.qd;
  const pkm::Vec3<double> v2 = m.qd + 0.5 * h * a1;
  if (!acceleration(m, m.q + 0.5 * h * v1, v2, a2)) return false;
  const pkm::Vec3<double> v3 = m.qd + 0.5 * h * a2;
  if (!acceleration(m, m.q + 0.5 * h * v2, v3, a3)) return false;
  const pkm::Vec3<double> v4 = m.qd + h * a3;
  if (!acceleration(m, m.q + h * v3, v4, a4)) return false;
  const pkm::Vec3<double> q_next = m.q + (h / 6.0) * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
  const pkm::Vec3<double> qd_next = m.qd + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  if (!q_next.allFinite() || !qd_next.allFinite()) return false;
  if (pkm::prs3::compute_dynamics_terms(m.model, q_next, qd_next, m.end) != pkm::KinematicsStatus::kOk) {
    (void)pkm::prs3::compute_dynamics_terms(m.model, m.q, m.qd, m.end);
    return false;
  }
  m.q = q_next;
  m.qd = qd_next;
  m.t += h;
  read_encoders(m, true);
  return true;
}

const std::array<std::int32_t, 3>& plant_encoder_counts() { return g_machine.counts; }
const pkm::Vec3<double>& plant_pose() { return g_machine.q; }

}  // namespace fw
