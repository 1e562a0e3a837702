// Minimal-coordinate RK4 forward dynamics (docs/forward-dynamics.md §7).
#include "pkm/sim/ode_integrator.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace pkm::sim {

OdeIntegrator::OdeIntegrator(const prs3::Model<double>& model, const OdeOptions& options)
    : model_(model), options_(options) {
  if (options.substeps < 1) {
    throw std::invalid_argument("pkm::sim::OdeIntegrator: substeps must be >= 1, got " +
                                std::to_string(options.substeps));
  }
}

void OdeIntegrator::acceleration_from_terms(double t, const prs3::DynamicsData<double>& terms,
                                            Vec3<double>& qdd) const {
  AppliedLoads<double> loads = held_;
  if (load_function_) load_function_(t, loads);
  Vec3<double> F = loads.slider_force_N;
  const auto& lim = model_.parameters().limits;
  for (int i = 0; i < 3; ++i) {
    F[i] += end_stop_force(terms.config.h_m[i], terms.rates.hd[i], lim.slider_min_m, lim.slider_max_m,
                           options_.end_stops);
  }
  if (options_.friction.slider) {
    // The same load-independent slider friction as the DAE (redundant_dynamics.hpp).
    for (int i = 0; i < 3; ++i) {
      F[i] -= friction_force(model_.parameters().friction.prismatic, terms.rates.hd[i], 0.0);
    }
  }
  // Huang 2025 eq. (28)–(29), as prs3::compute_forward_dynamics.
  const Vec3<double> rhs =
      terms.vel.J_h_q.transpose() * F + prs3::generalized_wrench(terms, loads.wrench) - terms.C_qd - terms.G;
  // M is 3×3 symmetric positive definite (a sum of Gram matrices with the
  // platform's inertia ≻ 0): Eigen's closed-form 3×3 inverse (cofactors / det)
  // is cheaper than a Cholesky factor-and-solve here (≈25 ns per evaluation,
  // BM_Prs3PlantStepOde1ms). A singular M gives a non-finite q̈, which advance()
  // reports as kNonFinite.
  qdd.noalias() = terms.M.inverse() * rhs;
}

KinematicsStatus OdeIntegrator::acceleration(double t, const Vec3<double>& q, const Vec3<double>& qd,
                                             Vec3<double>& qdd) {
  const KinematicsStatus st = prs3::compute_dynamics_terms(model_, q, qd, data_);
  if (st != KinematicsStatus::kOk) return st;
  acceleration_from_terms(t, data_, qdd);
  return KinematicsStatus::kOk;
}

SimStatus OdeIntegrator::initialize(double t0_s, const Vec3<double>& q0, const Vec3<double>& qd0,
                                    const AppliedLoads<double>& loads) {
  initialized_ = false;
  if (!std::isfinite(t0_s) || !q0.allFinite() || !qd0.allFinite()) return SimStatus::kInvalidArgument;
  held_ = loads;
  if (prs3::compute_dynamics_terms(model_, q0, qd0, end_) != KinematicsStatus::kOk) {
    return SimStatus::kInconsistentStart;
  }
  q_ = q0;
  qd_ = qd0;
  t_ = t0_s;
  initialized_ = true;
  update_state();
  return SimStatus::kOk;
}

SimStatus OdeIntegrator::advance(double t_stop_s, const AppliedLoads<double>& held) {
  if (!initialized_) return SimStatus::kNotInitialized;
  if (!(t_stop_s > t_) || !held.slider_force_N.allFinite() || !held.wrench.force_W_N.allFinite() ||
      !held.wrench.couple_W_Nm.allFinite()) {
    return SimStatus::kInvalidArgument;
  }
  held_ = held;
  const double t_start = t_;
  const double h = (t_stop_s - t_start) / options_.substeps;
  for (int n = 0; n < options_.substeps; ++n) {
    const double t = t_start + n * h;
    // Classical RK4 on (q, q̇); the first stage from the terms at (q_, q̇_).
    Vec3<double> a1, a2, a3, a4;
    acceleration_from_terms(t, end_, a1);
    const Vec3<double> v1 = qd_;
    const Vec3<double> v2 = qd_ + 0.5 * h * a1;
    if (acceleration(t + 0.5 * h, q_ + 0.5 * h * v1, v2, a2) != KinematicsStatus::kOk) {
      return SimStatus::kKinematicsFailure;
    }
    const Vec3<double> v3 = qd_ + 0.5 * h * a2;
    if (acceleration(t + 0.5 * h, q_ + 0.5 * h * v2, v3, a3) != KinematicsStatus::kOk) {
      return SimStatus::kKinematicsFailure;
    }
    const Vec3<double> v4 = qd_ + h * a3;
    if (acceleration(t + h, q_ + h * v3, v4, a4) != KinematicsStatus::kOk) return SimStatus::kKinematicsFailure;
    const Vec3<double> q_next = q_ + (h / 6.0) * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
    const Vec3<double> qd_next = qd_ + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    ++steps_;
    if (!q_next.allFinite() || !qd_next.allFinite()) return SimStatus::kNonFinite;
    // The terms at the new state: its output and the next first stage. A state
    // the kinematics refuse is not taken (q_, q̇_ and end_ stay consistent).
    if (prs3::compute_dynamics_terms(model_, q_next, qd_next, end_) != KinematicsStatus::kOk) {
      // Back to the terms of the current state, which were computed at it before (kOk).
      (void)prs3::compute_dynamics_terms(model_, q_, qd_, end_);
      return SimStatus::kKinematicsFailure;
    }
    q_ = q_next;
    qd_ = qd_next;
    t_ = t + h;
  }
  t_ = t_stop_s;
  update_state();
  return SimStatus::kOk;
}

void OdeIntegrator::update_state() {
  state_.t_s = t_;
  state_.q = q_;
  state_.qd = qd_;
  state_.constraint_residual_m = 0.0;  // minimal coordinates: closures hold by construction
  state_.velocity_residual_m_s = 0.0;
  const prs3::Configuration<double>& config = end_.config;
  if (options_.report_energy) {
    state_.kinetic_J = prs3::kinetic_energy(end_);
    state_.potential_J = prs3::potential_energy(model_, end_);
  } else {
    state_.kinetic_J = std::numeric_limits<double>::quiet_NaN();
    state_.potential_J = std::numeric_limits<double>::quiet_NaN();
  }
  state_.x_m = config.x_m;
  state_.y_m = config.y_m;
  state_.gamma_rad = config.gamma_rad;
  state_.h_m = config.h_m;
  state_.hd_m_s = end_.rates.hd;
}

}  // namespace pkm::sim
