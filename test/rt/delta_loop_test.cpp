// Linear-delta computed torque on the projected model, against the RK4 delta
// plant (sim::DeltaPlant through runs::DeltaSimPlantAdapter).
#include "pkm/rt/delta_loop.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>

#include "allocation_counter.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/runs/sim_plant_adapter.hpp"
#include "pkm/sim/delta_plant.hpp"
#include "test_data.hpp"

namespace pkm::rt {
namespace {

delta::Parameters<double> minh() { return io::load_robot(test::source_path("config/robots/minh2020.yaml")).delta; }

double max_error(ControlLoop& loop, Plant& plant, const control::Trajectory& traj, int n, int skip) {
  SensorFrame s;
  plant.read(s);
  loop.start(s, 0);
  double worst = 0;
  for (int k = 0; k < n; ++k) {
    plant.read(s);
    plant.write(loop.step(s, k * 1'000'000LL));
    EXPECT_EQ(plant.advance(1e-3), PlantStatus::kOk);
    if (k >= skip) worst = std::max(worst, (plant.true_pose() - traj.sample((k + 1) * 1e-3).q).norm());
  }
  return worst;
}

TEST(DeltaLoop, ProjectedModelMatchesTheRedundantDaeMultipliers) {
  // Independent check of M̄ ḧ + C̄ḣ + ḡ against Model 2's multiplier solve (Minh 2020 eq. (3)).
  const delta::Model<double> model(minh());
  delta::DeltaDynamicsData<double> data;
  delta::MotionState<double> st;
  const Vec3<double> p(0.01, -0.02, -0.2), pd(0.1, 0.05, -0.02);
  ASSERT_EQ(delta::compute_motion_state_at_position(model, p, pd, st), KinematicsStatus::kOk);
  const Vec3<double> h = st.config.h_m, hd = st.rates.hd, hdd(0.3, -0.7, 1.1);
  ASSERT_EQ(delta::compute_projected_dynamics_at_joints(model, delta::DeltaDynamicsModel::kModel2PointMasses, h, hd,
                                                        data),
            KinematicsStatus::kOk);
  Vec6<double> sdd;
  Vec3<double> lambda, F_dae;
  delta::compute_model2_multipliers(data.model2, hdd, sdd, lambda, F_dae);
  const Vec3<double> F_proj = delta::joint_space_forces(data.projected, hdd);
  EXPECT_LT((F_proj - F_dae).norm(), 1e-10 * (1 + F_dae.norm()));
}

TEST(DeltaLoop, ComputedTorqueTracksTheCircleWithTheExactModel) {
  const delta::Parameters<double> par = minh();
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.trajectory.kind = control::Minh2020Circle{0.05, 1.0, -0.2};
  DeltaControlLoop loop(delta::Model<double>(par), c);
  sim::DeltaPlant sim_plant(par, {delta::DeltaDynamicsModel::kModel1RigidBars, 1.0, 0.0, 1, true});
  ASSERT_TRUE(sim_plant.reset(c.trajectory.sample(0).q));
  runs::DeltaSimPlantAdapter plant(sim_plant);
  // The plant starts at rest while the circle starts at 0.31 m/s: skip that
  // transient (1 s); then with the exact model and exact sensors only the
  // zero-order hold is left.
  EXPECT_LT(max_error(loop, plant, c.trajectory, 3000, 1000), 2e-5);
}

/// Max |p − p_d| over t ∈ (2 s, 10 s] against the plant with inertias × 1.2 and
/// the Minh 2020 disturbance; counts allocations in the loop.
double mismatch_error(double kp, double kd, double ki, double bandwidth, std::size_t& allocations,
                      control::EstimatorKind estimator = control::EstimatorKind::kAlphaBeta, bool disturbance = false,
                      bool compensate = false) {
  const delta::Parameters<double> par = minh();
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.computed_torque.kp = Vec3<double>::Constant(kp);
  c.computed_torque.kd = Vec3<double>::Constant(kd);
  c.computed_torque.ki = Vec3<double>::Constant(ki);
  c.estimator.bandwidth_rad_s = bandwidth;
  c.estimator.kind = estimator;
  c.estimator.estimate_disturbance = disturbance;
  c.disturbance_compensation = compensate;
  c.trajectory.kind = control::Minh2020Circle{0.05, 1.0, -0.2};
  DeltaControlLoop loop(delta::Model<double>(par), c);
  sim::DeltaPlant sim_plant(par, {delta::DeltaDynamicsModel::kModel1RigidBars, 1.2, 1.0, 1, false});
  EXPECT_TRUE(sim_plant.reset(c.trajectory.sample(0).q));
  runs::DeltaSimPlantAdapter plant(sim_plant);
  SensorFrame s;
  plant.read(s);
  loop.start(s, 0);
  test::AllocationCounter counter;
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    plant.read(s);
    plant.write(loop.step(s, k * 1'000'000LL));
    EXPECT_EQ(plant.advance(1e-3), PlantStatus::kOk);
    if (k > 2000) worst = std::max(worst, (plant.true_pose() - c.trajectory.sample((k + 1) * 1e-3).q).norm());
  }
  allocations = counter.allocations();
  EXPECT_FALSE(loop.stopped());
  return worst;
}

TEST(DeltaLoop, MismatchAndDisturbancePaperGainsAndTunedGains) {
  std::size_t a_pd = 1, a_pid = 1, a_tuned = 1;
  const double pd = mismatch_error(2500, 150, 0, 300, a_pd);        // Minh 2020 §5 PD
  const double pid = mismatch_error(2500, 150, 250, 300, a_pid);    // Minh 2020 §5 PID
  const double tuned = mismatch_error(40000, 400, 1e6, 2000, a_tuned);  // config/runs/minh2020-pid-tuned.yaml
  EXPECT_EQ(a_pd + a_pid + a_tuned, 0u);
  EXPECT_LT(pid, pd);        // the integral removes part of the gravity-mismatch offset
  EXPECT_GT(pd, 1e-4);       // the mismatch and the disturbance are really there
  EXPECT_LT(tuned, 1e-4);    // ten times better than the paper's ≈ 1e-3 m
}

TEST(DeltaLoop, TheModelObserversDisturbanceEstimateCompensatesMismatchAndDisturbance) {
  // The plant's inertias are 1.2× the model's and the Minh 2020 disturbance
  // acts. The observer alone helps little (2.17 → 1.68 mm: the error is the
  // law's, on a wrong model); its third state estimates the acceleration the model misses, and
  // subtracted from v it restores ḧ = v. Paper PD gains; allocation-free.
  std::size_t a_ab = 1, a_mo = 1, a_dc = 1;
  const double ab = mismatch_error(2500, 150, 0, 300, a_ab);
  const double mo = mismatch_error(2500, 150, 0, 300, a_mo, control::EstimatorKind::kModelObserver, true);
  const double dc = mismatch_error(2500, 150, 0, 300, a_dc, control::EstimatorKind::kModelObserver, true, true);
  std::printf("delta mismatch: max |p - p_d| alpha-beta %.3g m, observer %.3g m, compensated %.3g m\n", ab, mo, dc);
  EXPECT_EQ(a_ab + a_mo + a_dc, 0u);
  EXPECT_LT(mo, ab);
  // Measured ≈ a fifth (2026-12-18: 2.17 → 0.42 mm): the disturbance is a 20 rad/s
  // sine, which the third pole at ω = 300 rad/s follows with a lag.
  EXPECT_LT(dc, 0.25 * ab);
}

TEST(DeltaLoop, SlidingModeIsRejectedForTheDelta) {
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  EXPECT_THROW(DeltaControlLoop(delta::Model<double>(minh()), c), std::invalid_argument);
}

}  // namespace
}  // namespace pkm::rt
