// The 3-PRS control cycle against the tests' own RK4 plant (rk4_plant.hpp).
#include "pkm/rt/prs3_loop.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <numbers>

#include "allocation_counter.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/workspace.hpp"
#include "rk4_plant.hpp"
#include "test_data.hpp"

namespace pkm::rt {
namespace {

prs3::Parameters<double> huang() { return io::load_robot(test::source_path("config/robots/huang2025.yaml")).prs3; }

/// Closed loop for n cycles on the RK4 plant; returns the plant's final pose.
Vec3<double> run(ControlLoop& loop, test::Rk4Plant& plant, int n, Nanoseconds T = 1'000'000) {
  SensorFrame s;
  plant.read(s);
  loop.start(s, 0);
  for (int k = 0; k < n; ++k) {
    plant.read(s);
    plant.write(loop.step(s, k * T));
    EXPECT_EQ(plant.advance(to_seconds(T)), PlantStatus::kOk);
  }
  return plant.true_pose();
}

/// Decoupling run: plant pose after `duration` with the virtual input on one axis.
Vec3<double> decoupled(const Vec3<double>& v, double duration, Nanoseconds T) {
  const prs3::Parameters<double> p = huang();
  LoopConfig c;
  c.period_ns = T;
  c.controller = ControllerKind::kDecoupling;
  c.virtual_input = v;
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, /*exact_sensors=*/true);
  plant.reset(Vec3<double>::Zero());
  return run(loop, plant, static_cast<int>(std::llround(duration / to_seconds(T))), T);
}

const std::array<Vec3<double>, 3> kSteps{Vec3<double>(1, 0, 0), Vec3<double>(0, std::numbers::pi / 180, 0),
                                         Vec3<double>(0, 0, std::numbers::pi / 180)};

// Huang 2025 Fig. 6–8: a virtual input on one axis moves only that axis. The
// sampled loop holds F over the period while gravity changes with the pose
// (zero-order hold), which couples at O(T); at 10 kHz that is below 1e-9.
TEST(Prs3Loop, DecouplingStepMovesOnlyItsOwnAxis) {
  const double duration = 0.5;
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3<double> q = decoupled(kSteps[axis], duration, 100'000);
    const double expected = 0.5 * kSteps[axis][axis] * duration * duration;  // double integrator
    EXPECT_NEAR(q[axis], expected, 1e-3 * std::abs(expected)) << "axis " << axis;
    for (int other = 0; other < 3; ++other) {
      if (other != axis) {
        EXPECT_LE(std::abs(q[other]), 1e-9) << "input on axis " << axis << " moved axis " << other;
      }
    }
  }
}

// What cross-axis motion remains is the zero-order hold's: it shrinks
// linearly with the period (1 kHz vs 10 kHz), so the law itself decouples.
TEST(Prs3Loop, DecouplingResidualIsFirstOrderInThePeriod) {
  // An α input is the case that couples at all (a β or z input keeps α = 0 by
  // the mirror symmetry y → −y of the machine): look at β.
  const Vec3<double> slow = decoupled(kSteps[1], 0.5, 1'000'000);
  const Vec3<double> fast = decoupled(kSteps[1], 0.5, 100'000);
  ASSERT_GT(std::abs(slow[2]), 0.0);
  const double ratio = std::abs(slow[2]) / std::max(std::abs(fast[2]), 1e-300);
  EXPECT_GT(ratio, 5.0);
  EXPECT_LT(ratio, 20.0);
  EXPECT_LE(std::abs(slow[2]), 1e-8);
}

TEST(Prs3Loop, SlidingModeConvergesFromTheDisturbedStart) {
  const prs3::Parameters<double> p = huang();
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  c.trajectory.kind = control::Huang2025SlidingMode{};
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, /*exact_sensors=*/false);  // quantised 17-bit encoders, α–β rates
  plant.reset(Vec3<double>(0.001, 0, 0));             // Huang 2025 eq. (53)
  const Vec3<double> q = run(loop, plant, 3000);
  const Vec3<double> ref = c.trajectory.sample(3.0).q;
  EXPECT_LT(std::abs(q[0] - ref[0]), 1e-4);
  EXPECT_LT(std::abs(q[1] - ref[1]), 1e-3);
  EXPECT_LT(std::abs(q[2] - ref[2]), 1e-3);  // from 45° off at t = 0
  EXPECT_FALSE(loop.stopped());
}

/// The largest |ḣ_est − ḣ_true| per slider after `t_from`, with the estimator `est`,
/// sliding mode with a boundary layer on trajectory (52) started on the reference.
Vec3<double> worst_rate_error(const control::EstimatorConfig& est, double t_from) {
  const prs3::Parameters<double> p = huang();
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  c.sliding_mode.boundary_layer = Vec3<double>::Constant(0.01);
  c.trajectory.kind = control::Huang2025SlidingMode{};
  c.estimator = est;
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, /*exact_sensors=*/false);  // 17-bit encoder counts
  plant.reset(c.trajectory.sample(0).q);
  SensorFrame s;
  plant.read(s);
  loop.start(s, 0);
  Vec3<double> worst = Vec3<double>::Zero();
  for (int k = 0; k < 3000; ++k) {
    plant.read(s);  // encoder counts; the frame also carries the true ḣ (unused by the loop)
    plant.write(loop.step(s, k * 1'000'000LL));
    if (k * 1e-3 >= t_from) worst = worst.cwiseMax((loop.estimator().hd() - s.hd_m_s).cwiseAbs());
    EXPECT_EQ(plant.advance(1e-3), PlantStatus::kOk);
  }
  EXPECT_FALSE(loop.stopped());
  return worst;
}

TEST(Prs3Loop, TheModelObserverRemovesTheRateLagOfTheAlphaBetaFilter) {
  // Trajectory (52) accelerates (z̈_d = 0.1 m/s², α̈_d, β̈_d ≠ 0): the α–β
  // filter's rate lags by ≈ 2ḧ/ω; the observer, fed the model's acceleration
  // for the applied forces, has only the encoders' quantisation left.
  control::EstimatorConfig ab;
  control::EstimatorConfig mo;
  mo.kind = control::EstimatorKind::kModelObserver;
  const Vec3<double> e_ab = worst_rate_error(ab, 0.5);
  const Vec3<double> e_mo = worst_rate_error(mo, 0.5);
  for (int i = 0; i < 3; ++i) {
    // α–β: ≈ 2ḧ/ω with the sliders' ḧ ≈ 0.1 m/s² of z̈_d = 0.1 m/s² → ≈ 6e-4 m/s.
    EXPECT_GT(e_ab[i], 5e-4) << "slider " << i + 1;
    // The observer: quantisation (≈ 3 µm/s) and the zero-order hold's drift of
    // the acceleration within a period (what the model input holds constant).
    EXPECT_LT(e_mo[i], 2e-5) << "slider " << i + 1;
    EXPECT_LT(e_mo[i], 0.05 * e_ab[i]) << "slider " << i + 1;
  }
}

TEST(Prs3Loop, ZeroAllocationsOverTenThousandCycles) {
  const prs3::Parameters<double> p = huang();
  control::EstimatorConfig observer;
  observer.kind = control::EstimatorKind::kModelObserver;
  observer.estimate_disturbance = true;
  observer.latency_periods = 1;
  for (ControllerKind kind : {ControllerKind::kJointPid, ControllerKind::kComputedTorque,
                              ControllerKind::kSlidingMode, ControllerKind::kDecoupling})
  for (const control::EstimatorConfig& est : {control::EstimatorConfig{}, observer}) {
    LoopConfig c;
    c.controller = kind;
    c.estimator = est;
    c.disturbance_compensation = est.kind == control::EstimatorKind::kModelObserver && kind != ControllerKind::kJointPid;
    for (auto& g : c.pid) g = {20000, 1000, 400, 0.002, 300, 100};
    c.gravity_feedforward = true;
    c.trajectory.kind = control::Chen2021Cone{0.05, 1.0, 0.0};
    c.virtual_input = Vec3<double>(0, 1e-4, 0);
    Prs3ControlLoop loop(prs3::Model<double>(p), c);
    test::Rk4Plant plant(p, false);
    plant.reset(Vec3<double>(0, 0, 0.05));
    SensorFrame s;
    plant.read(s);
    loop.start(s, 0);
    test::AllocationCounter counter;
    for (int k = 0; k < 10000; ++k) {
      plant.read(s);
      plant.write(loop.step(s, k * 1'000'000LL));
      ASSERT_EQ(plant.advance(1e-3), PlantStatus::kOk);
    }
    EXPECT_EQ(counter.allocations(), 0u) << to_string(kind) << (est.kind == control::EstimatorKind::kModelObserver ? " observer" : "");
    EXPECT_FALSE(loop.stopped()) << to_string(kind);
  }
}

TEST(Prs3Loop, AMeasuredSliderOutsideTheStrokeStopsTheLoopOnThatCycle) {
  // The safety envelope (issue #18): before, a stroke violation only zeroed
  // the force pushing further out and the loop ran on.
  const prs3::Parameters<double> p = huang();
  test::Rk4Plant plant(p, true);
  plant.reset(Vec3<double>::Zero());
  SensorFrame s;
  plant.read(s);
  const double top = s.h_m.maxCoeff();  // the home pose sits at the top of this run's stroke
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.limits.slider_min_m = 0.1;
  c.limits.slider_max_m = top;
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  loop.start(s, 0);
  EXPECT_GT(loop.step(s, 0).norm(), 1.0);
  EXPECT_FALSE(loop.stopped());
  const double count_m = 0.005 / 131072;  // huang2025: 5 mm lead, 17-bit encoder
  s.h_m[2] = top + 2 * count_m;           // within the 4-count tolerance: encoder rounding, not a violation
  EXPECT_GT(loop.step(s, 1'000'000).norm(), 1.0);
  EXPECT_FALSE(loop.stopped()) << loop.stop_reason();
  s.h_m[2] = top + 1e-6;  // slider 3 past the top of the stroke (26 counts)
  EXPECT_TRUE(loop.step(s, 2'000'000).isZero());
  EXPECT_EQ(loop.stop_reason(), kStopStroke);
  EXPECT_EQ(loop.record().stop_reason, kStopStroke);
  EXPECT_EQ(stop_reason_name(kStopStroke), "slider outside its stroke");
  plant.read(s);  // back inside: the stop stays latched
  EXPECT_TRUE(loop.step(s, 3'000'000).isZero());
}

TEST(Prs3Loop, AnEstimatedSpeedAboveTheLimitStopsTheLoopOnThatCycle) {
  // The safety envelope's speed check (issue #18): measured rates (use_rates)
  // above limits.slider_speed_max latch kStopSpeed with zero force.
  const prs3::Parameters<double> p = huang();
  test::Rk4Plant plant(p, true);
  plant.reset(Vec3<double>::Zero());
  SensorFrame s;
  plant.read(s);
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.limits.slider_speed_max_m_s = 0.5;
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  loop.start(s, 0);
  s.use_rates = true;
  s.hd_m_s = Vec3<double>(0.0, 0.49, -0.49);  // below the limit
  EXPECT_GT(loop.step(s, 0).norm(), 1.0);
  EXPECT_FALSE(loop.stopped()) << loop.stop_reason();
  s.hd_m_s = Vec3<double>(0.0, 0.2, -0.51);
  EXPECT_TRUE(loop.step(s, 1'000'000).isZero());
  EXPECT_EQ(loop.stop_reason(), kStopSpeed);
  EXPECT_EQ(stop_reason_name(kStopSpeed), "slider speed above its limit");
  s.hd_m_s.setZero();  // latched
  EXPECT_TRUE(loop.step(s, 2'000'000).isZero());
}

TEST(Prs3Loop, TheEstimatorsSpeedStopsARunawayWithoutMeasuredRates) {
  // A slider running away (no rate column: the α–β estimate) trips the speed stop.
  const prs3::Parameters<double> p = huang();
  test::Rk4Plant plant(p, true);
  plant.reset(Vec3<double>::Zero());
  SensorFrame s;
  plant.read(s);
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.limits.slider_speed_max_m_s = 0.05;
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  loop.start(s, 0);
  const Vec3<double> h0 = s.h_m;
  s.use_rates = false;  // the plant's exact rates off: the estimator's ḣ
  int stopped_at = -1;
  for (int k = 0; k < 200 && stopped_at < 0; ++k) {
    s.h_m = h0 + Vec3<double>(0.1e-3 * k, 0, 0);  // slider 1 at 0.1 m/s
    (void)loop.step(s, k * 1'000'000LL);
    if (loop.stopped()) stopped_at = k;
  }
  ASSERT_GT(stopped_at, 0);
  EXPECT_LT(stopped_at, 100);  // the estimate passes 0.05 m/s within the filter's settling
  EXPECT_EQ(loop.stop_reason(), kStopSpeed);
}

TEST(Prs3Loop, NonFiniteSensorTripsSafeStopAndZeroForce) {
  const prs3::Parameters<double> p = huang();
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, true);
  plant.reset(Vec3<double>::Zero());
  SensorFrame s;
  plant.read(s);
  loop.start(s, 0);
  const Vec3<double> F0 = loop.step(s, 0);
  EXPECT_GT(F0.norm(), 1.0);  // holding the platform against gravity
  s.h_m[1] = std::nan("");
  EXPECT_TRUE(loop.step(s, 1'000'000).isZero());
  EXPECT_TRUE(loop.stopped());
  EXPECT_EQ(loop.stop_reason() & kStopNonFiniteInput, kStopNonFiniteInput);
  plant.read(s);  // healthy again: the stop stays latched
  EXPECT_TRUE(loop.step(s, 2'000'000).isZero());
}

TEST(Prs3Loop, StallLongerThanTheWatchdogTimeoutTripsSafeStop) {
  const prs3::Parameters<double> p = huang();
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.stall_timeout_ns = 5'000'000;
  Prs3ControlLoop loop(prs3::Model<double>(p), c);
  test::Rk4Plant plant(p, true);
  plant.reset(Vec3<double>::Zero());
  SensorFrame s;
  plant.read(s);
  loop.start(s, 0);
  loop.step(s, 0);
  loop.step(s, 5'000'000);  // exactly the timeout: still alive
  EXPECT_FALSE(loop.stopped());
  EXPECT_TRUE(loop.step(s, 10'000'001).isZero());
  EXPECT_EQ(loop.stop_reason(), kStopWatchdog);
}

/// Max |q − q_d| over t ∈ (0.5 s, 3 s] of computed torque on trajectory (52)
/// from the reference, against a plant carrying an unknown 1.245 kg payload
/// (+30 % of the platform), 17-bit encoder counts.
double payload_error(const control::EstimatorConfig& est, bool compensate) {
  const prs3::Parameters<double> nominal = huang();
  prs3::Parameters<double> heavy = nominal;
  heavy.payload.mass_kg = 0.3 * nominal.platform.mass_kg;
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.computed_torque.kd = Vec3<double>::Constant(100);
  c.trajectory.kind = control::Huang2025SlidingMode{};
  c.estimator = est;
  c.disturbance_compensation = compensate;
  Prs3ControlLoop loop(prs3::Model<double>(nominal), c);
  test::Rk4Plant plant(heavy, /*exact_sensors=*/false);
  plant.reset(c.trajectory.sample(0).q);
  SensorFrame s;
  plant.read(s);
  loop.start(s, 0);
  double worst = 0;
  for (int k = 0; k < 3000; ++k) {
    plant.read(s);
    plant.write(loop.step(s, k * 1'000'000LL));
    EXPECT_EQ(plant.advance(1e-3), PlantStatus::kOk);
    const double t = (k + 1) * 1e-3;
    if (t > 0.5) worst = std::max(worst, (plant.true_pose() - c.trajectory.sample(t).q).cwiseAbs().maxCoeff());
  }
  EXPECT_FALSE(loop.stopped());
  return worst;
}

TEST(Prs3Loop, TheObserversDisturbanceEstimateCompensatesAnUnknownPayload) {
  // The linearisation cancels the nominal gravity: 12 N short on a ~7 kg
  // platform. The observer's third state estimates the missing slider
  // acceleration; subtracted from v it restores q̈ = v.
  control::EstimatorConfig eso;
  eso.kind = control::EstimatorKind::kModelObserver;
  eso.estimate_disturbance = true;
  const double uncompensated = payload_error(eso, false);
  const double compensated = payload_error(eso, true);
  // The gravity offset over k_P alone is ≈ 1.7 m/s² / 2500 s⁻² ≈ 0.7 mm on z;
  // measured 1.6e-3 (the largest of z in m, α and β in rad).
  EXPECT_GT(uncompensated, 5e-4);
  // What is left is the transient of the estimate (the third pole at e^{−ωT})
  // while the reference accelerates: two orders of magnitude down.
  EXPECT_LT(compensated, 0.05 * uncompensated);
  std::printf("payload: max error %.3g uncompensated, %.3g compensated\n", uncompensated, compensated);
}

TEST(Prs3Loop, DisturbanceCompensationNeedsTheObserversDisturbanceState) {
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.disturbance_compensation = true;
  c.estimator.kind = control::EstimatorKind::kModelObserver;  // without its disturbance state
  EXPECT_THROW(
      {
        try {
          Prs3ControlLoop loop(prs3::Model<double>(huang()), c);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("controller.disturbance_compensation"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  c.estimator.estimate_disturbance = true;
  c.controller = ControllerKind::kJointPid;
  for (auto& g : c.pid) g = {1000, 0, 10, 0.002, 100, 100};
  EXPECT_THROW(Prs3ControlLoop(prs3::Model<double>(huang()), c), std::invalid_argument);  // not a model-based law
}

TEST(Prs3Loop, NonHurwitzGainsAreAClearConfigurationError) {
  LoopConfig c;
  c.controller = ControllerKind::kComputedTorque;
  c.computed_torque.kp = Vec3<double>::Constant(100);
  c.computed_torque.kd = Vec3<double>::Constant(1);
  c.computed_torque.ki = Vec3<double>::Constant(1000);  // kd·kp = 100 < ki
  try {
    Prs3ControlLoop loop(prs3::Model<double>(huang()), c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("controller.gains"), std::string::npos) << what;
    EXPECT_NE(what.find("Hurwitz"), std::string::npos) << what;
  }
}

TEST(Prs3Loop, WorkspaceCheckNamesTheFirstUnreachableTime) {
  prs3::Parameters<double> p = huang();
  p.limits.rod_angle_max_rad = 40 * std::numbers::pi / 180;  // the SMC trajectory needs ≈ 49°
  LoopConfig c;
  c.controller = ControllerKind::kSlidingMode;
  c.trajectory.kind = control::Huang2025SlidingMode{};
  const prs3::Model<double> model(p);
  Prs3ControlLoop loop(model, c);
  const auto v = loop.find_workspace_violation(3.0, Vec3<double>(0.001, 0, 0));
  ASSERT_TRUE(v.has_value());
  EXPECT_NE(v->reason.find("rod angle limit"), std::string::npos) << v->reason;
  // Independent check: the pose just before the reported time is reachable, the one at it is not.
  prs3::Configuration<double> cfg;
  prs3::VelocityKinematics<double> vel;
  EXPECT_FALSE(prs3::check_pose(model, c.trajectory.sample(v->t_s).q, cfg, vel).reachable());
  if (v->t_s > 0) {
    EXPECT_TRUE(prs3::check_pose(model, c.trajectory.sample(v->t_s - 1e-3).q, cfg, vel).reachable());
  }
  // With the shipped 60° limit the whole run is reachable.
  Prs3ControlLoop ok(prs3::Model<double>(huang()), c);
  EXPECT_FALSE(ok.find_workspace_violation(3.0, Vec3<double>(0.001, 0, 0)).has_value());
}

}  // namespace
}  // namespace pkm::rt
