// Tests for include/pkm/runs/sim_plant_adapter.hpp: the in-process model of
// the CAN path (DrivePathModel) — the torque set-point in ‰ of the rated
// torque, and the feedback one period old — against the plain adapter.
#include "pkm/runs/sim_plant_adapter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "allocation_counter.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "test_data.hpp"

namespace pkm::runs {
namespace {

prs3::Parameters<double> huang() { return io::load_robot(test::source_path("config/robots/huang2025.yaml")).prs3; }

struct Rig {
  explicit Rig(const DrivePathModel& m) : plant(huang(), options()), adapter(plant, m) {
    prs3::DynamicsData<double> data;
    EXPECT_EQ(prs3::compute_holding_forces_at_pose(plant.model(), Vec3<double>(0.01, 0.05, 0.0), data, hold),
              KinematicsStatus::kOk);
    EXPECT_EQ(plant.reset(Vec3<double>(0.01, 0.05, 0.0), Vec3<double>::Zero(), hold), sim::SimStatus::kOk);
    adapter.prime();
  }
  static sim::PlantOptions options() {
    sim::PlantOptions o;
    o.method = sim::Method::kOde;
    o.encoder_noise = false;
    return o;
  }
  sim::Plant plant;
  SimPlantAdapter adapter;
  Vec3<double> hold;
};

TEST(DrivePathModel, FeedbackLatencyReturnsThePreviousPeriodsCounts) {
  Rig ideal({}), delayed({false, true});
  std::array<std::int64_t, 3> previous{};
  for (int k = 0; k < 50; ++k) {
    rt::SensorFrame a, b;
    ideal.adapter.read(a);
    delayed.adapter.read(b);
    if (k == 0) {
      EXPECT_EQ(a.encoder_counts, b.encoder_counts);  // at the start nothing is older
    } else {
      EXPECT_EQ(b.encoder_counts, previous) << "cycle " << k;
    }
    previous = a.encoder_counts;
    const Vec3<double> F = ideal.hold + Vec3<double>(20, -10, 5);  // both plants move the same way
    ideal.adapter.write(F);
    delayed.adapter.write(F);
    ASSERT_EQ(ideal.adapter.advance(1e-3), rt::PlantStatus::kOk);
    ASSERT_EQ(delayed.adapter.advance(1e-3), rt::PlantStatus::kOk);
  }
  rt::SensorFrame first;
  Rig fresh({});
  fresh.adapter.read(first);
  EXPECT_NE(previous, first.encoder_counts);  // the plants really moved
}

TEST(DrivePathModel, PermilleTorqueRoundsTheForceToTheDrivesResolution) {
  // One ‰ of 0.29 N·m through τ = F P / (2π η) is 2π·0.9·0.29e-3/0.005 = 0.328 N.
  Rig ideal({}), quantised({true, false});
  const ActuatorParameters<double>& a = quantised.plant.model().parameters().actuator;
  const double step_N = force_from_motor_torque(a, torque_from_permille(a, 1.0));
  EXPECT_NEAR(step_N, 2 * std::acos(-1.0) * 0.9 * 0.29e-3 / 0.005, 1e-12);
  // A force a third of a step above 100 ‰ is applied as exactly 100 ‰: the
  // plant's acceleration equals the one of the rounded force.
  const Vec3<double> F = Vec3<double>::Constant(100 * step_N + step_N / 3);
  Rig reference({});
  quantised.adapter.write(F);
  reference.adapter.write(Vec3<double>::Constant(100 * step_N));
  ideal.adapter.write(F);
  test::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(quantised.adapter.advance(1e-3), rt::PlantStatus::kOk);
    ASSERT_EQ(reference.adapter.advance(1e-3), rt::PlantStatus::kOk);
    ASSERT_EQ(ideal.adapter.advance(1e-3), rt::PlantStatus::kOk);
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(quantised.plant.state().h_m, reference.plant.state().h_m);
  EXPECT_NE(quantised.plant.state().h_m, ideal.plant.state().h_m);
}

/// RMS of z_true − z_ref over t ∈ (0.5 s, 3 s] of computed torque with the
/// model observer on trajectory (52) from the reference, through `drive_path`.
double z_rms(const DrivePathModel& drive_path, int latency_periods) {
  const prs3::Parameters<double> p = huang();
  rt::LoopConfig c;
  c.controller = rt::ControllerKind::kComputedTorque;
  c.computed_torque.kd = Vec3<double>::Constant(100);
  c.trajectory.kind = control::Huang2025SlidingMode{};
  c.estimator.kind = control::EstimatorKind::kModelObserver;
  c.estimator.latency_periods = latency_periods;
  rt::Prs3ControlLoop loop(prs3::Model<double>(p), c);
  sim::Plant plant(p, Rig::options());
  const Vec3<double> q0 = c.trajectory.sample(0).q;
  prs3::DynamicsData<double> data;
  Vec3<double> hold;
  EXPECT_EQ(prs3::compute_holding_forces_at_pose(plant.model(), q0, data, hold), KinematicsStatus::kOk);
  EXPECT_EQ(plant.reset(q0, Vec3<double>::Zero(), hold), sim::SimStatus::kOk);
  SimPlantAdapter adapter(plant, drive_path);
  adapter.prime();
  rt::SensorFrame s;
  adapter.read(s);
  loop.start(s, 0);
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    adapter.read(s);
    adapter.write(loop.step(s, k * 1'000'000LL));
    EXPECT_EQ(adapter.advance(1e-3), rt::PlantStatus::kOk);
    const double t = (k + 1) * 1e-3;
    if (t > 0.5) {
      const double e = adapter.true_pose()[0] - c.trajectory.sample(t).q[0];
      sum += e * e;
      ++n;
    }
  }
  EXPECT_FALSE(loop.stopped());
  return std::sqrt(sum / n);
}

TEST(DrivePathModel, TheObserversLatencyVariantCancelsTheOnePeriodFeedbackDelay) {
  // Through the in-process CAN path's one-period TPDO latency the plain
  // observer estimates the state a period ago; its latency variant predicts
  // it forward with the force applied in between.
  const double ideal = z_rms({}, 0);
  const double delayed = z_rms({false, true}, 0);
  const double compensated = z_rms({false, true}, 1);
  std::printf("z RMS: no latency %.3g m, latency %.3g m, latency compensated %.3g m\n", ideal, delayed, compensated);
  EXPECT_GT(delayed, 10 * ideal);
  EXPECT_LT(compensated, 1.2 * ideal);
}

}  // namespace
}  // namespace pkm::runs
