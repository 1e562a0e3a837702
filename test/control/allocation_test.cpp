// Controller updates never touch the heap.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "pkm/control/actuator_limits.hpp"
#include "pkm/control/computed_torque.hpp"
#include "pkm/control/feedback_linearization.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/sliding_mode.hpp"
#include "pkm/control/state_estimator.hpp"
#include "pkm/control/trajectory.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::control {
namespace {

TEST(ControlAllocation, EveryUpdateIsAllocationFree) {
  const prs3::Model<double> model(test::huang2025_reference_parameters());
  Prs3StateEstimator estimator(model, EstimatorConfig{});
  SlidingModeOuterLoop smc{SlidingModeGains{}};
  JointSpaceOuterLoop ct{ComputedTorqueGains{}};
  JointPid pid;
  ActuatorLimiter limiter(ActuatorLimitsConfig{});
  const Trajectory traj{Huang2025SlidingMode{}};
  std::vector<double> t_table{0.0, 1.0, 2.0};
  const Trajectory table{TableTrajectory::from_positions(t_table, {Vec3<double>::Zero(), Vec3<double>::Ones(), Vec3<double>::Zero()})};
  prs3::DynamicsData<double> data;
  prs3::Configuration<double> c;
  test::AllocationCounter counter;
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    const TrajectorySample r = traj.sample(t);
    const TrajectorySample r2 = table.sample(t);
    ASSERT_EQ(prs3::compute_inverse_kinematics(model, Vec3<double>(0.001 * std::sin(t), 0.05 * std::sin(t), 0.0), c),
              KinematicsStatus::kOk);
    ASSERT_EQ(estimator.update(c.h_m, 1e-3), KinematicsStatus::kOk);
    ASSERT_EQ(prs3::compute_dynamics_terms(model, estimator.q(), estimator.qd(), data), KinematicsStatus::kOk);
    Vec3<double> F = feedback_linearizing_forces(data, smc.update(estimator.q(), estimator.qd(), r.q, r.qd, r.qdd, 1e-3));
    F += prs3_joint_space_forces(data, ct.update(estimator.h(), estimator.hd(), c.h_m, r2.qd, r2.qdd, 1e-3));
    F += pid.update(c.h_m, Vec3<double>::Zero(), estimator.h(), Vec3<double>::Zero(), 1e-3);
    EXPECT_EQ(limiter.apply(F, estimator.h(), 1e-3) & kLimitNonFinite, 0);
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace pkm::control
