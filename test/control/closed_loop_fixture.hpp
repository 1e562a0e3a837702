#pragma once
// A minimal-coordinate simulation of the 3-PRS for controller tests: RK4 on
// q̈ = M⁻¹(J_hᵀF − C q̇ − G) with the force law evaluated at every stage
// (continuous control) or held over the step (sampled control).
#include <functional>

#include "pkm/prs3/dynamics.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::test {

struct PlantState {
  Vec3<double> q{Vec3<double>::Zero()}, qd{Vec3<double>::Zero()};
};

using ForceLaw = std::function<Vec3<double>(const prs3::DynamicsData<double>&, double t)>;

/// One RK4 step of length dt; `law` is called with the dynamics terms at each stage.
inline PlantState rk4_step(const prs3::Model<double>& plant, const PlantState& x, double t, double dt,
                           const ForceLaw& law) {
  prs3::DynamicsData<double> data;
  auto f = [&](const PlantState& s, double tt, Vec3<double>& qdd) {
    EXPECT_EQ(prs3::compute_dynamics_terms(plant, s.q, s.qd, data), KinematicsStatus::kOk);
    const Vec3<double> F = law(data, tt);
    qdd = data.M.llt().solve(data.vel.J_h_q.transpose() * F - data.C_qd - data.G);
  };
  Vec3<double> a1, a2, a3, a4;
  f(x, t, a1);
  const PlantState x2{x.q + 0.5 * dt * x.qd, x.qd + 0.5 * dt * a1};
  f(x2, t + 0.5 * dt, a2);
  const PlantState x3{x.q + 0.5 * dt * x2.qd, x.qd + 0.5 * dt * a2};
  f(x3, t + 0.5 * dt, a3);
  const PlantState x4{x.q + dt * x3.qd, x.qd + dt * a3};
  f(x4, t + dt, a4);
  return {x.q + dt / 6 * (x.qd + 2 * x2.qd + 2 * x3.qd + x4.qd), x.qd + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4)};
}

}  // namespace pkm::test
