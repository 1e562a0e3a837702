// Consistent initial conditions: s on the manifold, v in the null space of
// Φ_s, and v̇ equal to the minimal-coordinate forward dynamics lifted to s.
#include "pkm/sim/consistent_state.hpp"

#include <gtest/gtest.h>

#include "pkm/prs3/dynamics.hpp"
#include "sim_fixtures.hpp"

namespace pkm::sim {
namespace {

TEST(ConsistentState, MatchesMinimalCoordinateForwardDynamics) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  const prs3::Model<double> model(p);
  const Vec3<double> q0(0.02, 0.1, -0.15), qd0(0.01, -0.2, 0.3);
  AppliedLoads<double> loads;
  loads.slider_force_N << 20.0, 30.0, 25.0;
  loads.wrench.force_W_N << 0.5, -1.0, 2.0;
  loads.wrench.couple_W_Nm << 0.1, 0.05, -0.2;
  RedundantData<double> data;
  ConsistentState cs;
  ASSERT_EQ(compute_consistent_state(model, q0, qd0, loads, FrictionSwitch{}, data, cs), KinematicsStatus::kOk);
  EXPECT_LT(data.phi.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(data.phi_v.cwiseAbs().maxCoeff(), 1e-15);
  prs3::DynamicsData<double> dd;
  Vec3<double> qdd;
  ASSERT_EQ(prs3::compute_forward_dynamics(model, q0, qd0, loads.slider_force_N, loads.wrench, dd, qdd),
            KinematicsStatus::kOk);
  EXPECT_LT((cs.vd.head<3>() - qdd).cwiseAbs().maxCoeff(), 1e-11 * (1 + qdd.norm()));
  const Vec3<double> hdd = dd.vel.J_h_q * qdd + dd.rates.hdd_bias;
  EXPECT_LT((cs.vd.tail<3>() - hdd).cwiseAbs().maxCoeff(), 1e-11 * (1 + hdd.norm()));
  EXPECT_TRUE(cs.lambda.allFinite());
}

TEST(ConsistentState, RejectsUnreachableStart) {
  prs3::Parameters<double> p = test::huang2025_reference_parameters();
  p.rod_length_m = 0.155;
  const prs3::Model<double> model(p);
  RedundantData<double> data;
  ConsistentState cs;
  EXPECT_NE(compute_consistent_state(model, Vec3<double>::Zero(), Vec3<double>::Zero(), AppliedLoads<double>{},
                                     FrictionSwitch{}, data, cs),
            KinematicsStatus::kOk);
}

}  // namespace
}  // namespace pkm::sim
