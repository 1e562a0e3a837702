// Tests for include/pkm/sim/delta_plant.hpp: the simulated linear delta held
// by its holding forces stays at rest; a force step moves it as the projected
// model says; leaving the workspace is a latched fault; stepping does not allocate.
#include "pkm/sim/delta_plant.hpp"

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "pkm/io/robot_file.hpp"
#include "test_data.hpp"

namespace pkm::sim {
namespace {

delta::Parameters<double> minh() { return io::load_robot(test::source_path("config/robots/minh2020.yaml")).delta; }

TEST(DeltaPlant, HeldByItsHoldingForcesItStaysAtRest) {
  DeltaPlant plant(minh(), {});
  const Vec3<double> p0(0.02, -0.01, -0.2);
  ASSERT_TRUE(plant.reset(p0));
  Vec3<double> F;
  ASSERT_EQ(delta::compute_holding_forces(plant.model(), plant.h(), F), KinematicsStatus::kOk);
  test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(plant.step(F, 1e-3), SimStatus::kOk);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_LT((plant.position() - p0).norm(), 1e-10);
  EXPECT_LT(plant.hd().norm(), 1e-10);
}

TEST(DeltaPlant, AForceStepAcceleratesAsTheProjectedModelSays) {
  // From rest, ḧ(0) = M̄⁻¹ (F − ḡ): after a short step h moves by ½ ḧ dt².
  DeltaPlant plant(minh(), {delta::DeltaDynamicsModel::kModel1RigidBars, 1.0, 0.0, 10, false});
  ASSERT_TRUE(plant.reset(Vec3<double>(0, 0, -0.2)));
  delta::DeltaDynamicsData<double> data;
  ASSERT_EQ(delta::compute_projected_dynamics_at_joints(plant.model(), delta::DeltaDynamicsModel::kModel1RigidBars,
                                                        plant.h(), Vec3<double>(Vec3<double>::Zero()), data),
            KinematicsStatus::kOk);
  const Vec3<double> F = data.projected.g_bar + Vec3<double>(3, -2, 1);
  const Vec3<double> hdd0 = delta::joint_space_accelerations(data.projected, F);
  const Vec3<double> h0 = plant.h();
  const double dt = 1e-4;
  ASSERT_EQ(plant.step(F, dt), SimStatus::kOk);
  EXPECT_LT(((plant.h() - h0) - 0.5 * hdd0 * dt * dt).norm(), 1e-3 * 0.5 * hdd0.norm() * dt * dt);
}

TEST(DeltaPlant, LeavingTheWorkspaceIsALatchedFault) {
  DeltaPlant plant(minh(), {});
  ASSERT_TRUE(plant.reset(Vec3<double>(0, 0, -0.2)));
  SimStatus st = SimStatus::kOk;
  for (int k = 0; k < 5000 && st == SimStatus::kOk; ++k) st = plant.step(Vec3<double>(2000, -2000, 0), 1e-3);
  EXPECT_EQ(st, SimStatus::kKinematicsFailure);
  EXPECT_EQ(plant.step(Vec3<double>::Zero(), 1e-3), SimStatus::kKinematicsFailure);
  EXPECT_EQ(plant.step(Vec3<double>(NAN, 0, 0), 1e-3), SimStatus::kKinematicsFailure);
  DeltaPlant fresh(minh(), {});
  ASSERT_TRUE(fresh.reset(Vec3<double>(0, 0, -0.2)));
  EXPECT_EQ(fresh.step(Vec3<double>(NAN, 0, 0), 1e-3), SimStatus::kInvalidArgument);
  EXPECT_FALSE(fresh.reset(Vec3<double>(1.0, 0, -0.2)));  // 1 m off axis: the legs cannot reach
}

}  // namespace
}  // namespace pkm::sim
