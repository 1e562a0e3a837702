// The delta hot path never touches the heap: IK, FK, Jacobians, bias terms
// and the workspace check are counted with the global allocation counter,
// which is itself shown to fire on a known allocation.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "allocation_counter.hpp"
#include "delta_fixtures.hpp"
#include "pkm/delta.hpp"

namespace pkm::delta {
namespace {

TEST(DeltaAllocation, CounterFiresOnAKnownAllocation) {
  pkm::test::AllocationCounter counter;
  auto p = std::make_unique<std::vector<double>>(16);
  EXPECT_GE(counter.allocations(), 2u);
}

TEST(DeltaAllocation, HotPathDoesNotAllocate) {
  std::mt19937_64 rng(0);
  std::vector<Vec3<double>> positions;  // setup may allocate
  for (double z : test::kHeights_m) {
    for (int k = 0; k < 20; ++k) positions.push_back(test::random_position(rng, z));
  }
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Model<double> model(test::minh2020_parameters(branch));
    Configuration<double> c, f;
    VelocityKinematics<double> v;
    MotionRates<double> r;
    int ok = 0;
    pkm::test::AllocationCounter counter;
    for (const Vec3<double>& p : positions) {
      ok += compute_inverse_kinematics(model, p, c) == KinematicsStatus::kOk;
      ok += compute_forward_kinematics(model, c.h_m, f).status == KinematicsStatus::kOk;
      ok += compute_velocity_kinematics(model, f, v) == KinematicsStatus::kOk;
      compute_motion_rates(model, f, v, Vec3<double>(0.1, 0.2, -0.1), r);
      ok += check_position(model, p, c, v).reachable();
    }
    EXPECT_EQ(counter.allocations(), 0u);
    EXPECT_EQ(ok, 4 * static_cast<int>(positions.size()));
  }
}

TEST(DeltaAllocation, FloatHotPathDoesNotAllocate) {
  // The firmware build (Scalar = float, docs/firmware.md).
  std::mt19937_64 rng(0);
  std::vector<Vec3<float>> positions;
  for (double z : test::kHeights_m) {
    for (int k = 0; k < 20; ++k) positions.push_back(test::random_position(rng, z).cast<float>());
  }
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Model<float> model(test::minh2020_parameters(branch).cast<float>());
    Configuration<float> c, f;
    VelocityKinematics<float> v;
    MotionRates<float> r;
    int ok = 0;
    pkm::test::AllocationCounter counter;
    for (const Vec3<float>& p : positions) {
      ok += compute_inverse_kinematics(model, p, c) == KinematicsStatus::kOk;
      ok += compute_forward_kinematics(model, c.h_m, f).status == KinematicsStatus::kOk;
      ok += compute_velocity_kinematics(model, f, v) == KinematicsStatus::kOk;
      compute_motion_rates(model, f, v, Vec3<float>(0.1f, 0.2f, -0.1f), r);
    }
    EXPECT_EQ(counter.allocations(), 0u);
    EXPECT_EQ(ok, 3 * static_cast<int>(positions.size()));
  }
}

}  // namespace
}  // namespace pkm::delta
