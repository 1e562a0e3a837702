// The simulated plant: sensors (encoder quantisation and seeded noise, IMU),
// model mismatch and payload, disturbances, both methods behind one
// interface, statuses instead of exceptions.
#include "pkm/sim/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim_fixtures.hpp"

namespace pkm::sim {
namespace {

prs3::Parameters<double> robot() {
  prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  p.actuator.screw_lead_m = 0.005;
  p.actuator.encoder_counts_per_rev = 131072;
  return p;
}

TEST(Plant, EncoderCountsQuantiseTheSliderHeight) {
  PlantOptions o;
  Plant plant(robot(), o);
  ASSERT_EQ(plant.reset(Vec3<double>(0.01, 0.05, -0.03)), SimStatus::kOk);
  SensorReadings r;
  ASSERT_EQ(plant.step(test::force_eq32(robot()), 1e-3, r), SimStatus::kOk);
  const double counts_per_m = 131072 / 0.005;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.encoder_counts[i], std::llround(plant.state().h_m[i] * counts_per_m));
    EXPECT_LE(std::abs(r.h_measured_m[i] - plant.state().h_m[i]), 0.5 / counts_per_m + 1e-15);
  }
  EXPECT_DOUBLE_EQ(r.t_s, 1e-3);
  EXPECT_FALSE(r.imu_valid);
}

TEST(Plant, NoiseIsSeededAndHasTheRequestedSpread) {
  prs3::Parameters<double> p = robot();
  p.actuator.encoder_noise_counts = 3.0;
  PlantOptions o;
  o.method = Method::kOde;
  o.imu = {true, 1e-3};
  o.seed = 42;
  Plant a(p, o), b(p, o);
  o.seed = 43;
  Plant c(p, o);
  for (Plant* plant : {&a, &b, &c}) ASSERT_EQ(plant->reset(Vec3<double>::Zero()), SimStatus::kOk);
  const Vec3<double> F = test::force_eq32(p);
  double sum2 = 0, imu2 = 0;
  bool differs = false;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    SensorReadings ra, rb, rc;
    ASSERT_EQ(a.step(F, 1e-3, ra), SimStatus::kOk);
    ASSERT_EQ(b.step(F, 1e-3, rb), SimStatus::kOk);
    ASSERT_EQ(c.step(F, 1e-3, rc), SimStatus::kOk);
    EXPECT_EQ(ra.encoder_counts, rb.encoder_counts);
    EXPECT_EQ(ra.alpha_rad, rb.alpha_rad);
    differs = differs || ra.encoder_counts != rc.encoder_counts;
    const double exact = a.state().h_m[0] * 131072 / 0.005;
    sum2 += (ra.encoder_counts[0] - exact) * (ra.encoder_counts[0] - exact);
    imu2 += (ra.alpha_rad - a.state().q[1]) * (ra.alpha_rad - a.state().q[1]);
  }
  EXPECT_TRUE(differs);
  // σ² of the counts: 9 (noise) + 1/12 (rounding); 2000 samples → ±≈0.3.
  EXPECT_NEAR(std::sqrt(sum2 / n), std::sqrt(9.0 + 1.0 / 12), 0.3);
  EXPECT_NEAR(std::sqrt(imu2 / n), 1e-3, 1e-4);
}

TEST(Plant, MismatchAndPayloadChangeTheResponse) {
  const prs3::Parameters<double> p = robot();
  // Forces that hold the nominal robot still hold the ×1.2 robot less: it sinks.
  const Vec3<double> F = Vec3<double>::Constant(test::static_share_N(p));
  PlantOptions nominal, heavy, loaded;
  heavy.mismatch.platform_mass = 1.2;
  heavy.mismatch.rod_mass = 1.2;
  heavy.mismatch.slider_mass = 1.2;
  loaded.payload_kg = 1.0;
  Plant a(p, nominal), b(p, heavy), c(p, loaded);
  EXPECT_DOUBLE_EQ(b.model().parameters().platform.mass_kg, 1.2 * p.platform.mass_kg);
  EXPECT_DOUBLE_EQ(c.model().platform_body().mass_kg, p.platform.mass_kg + 1.0);
  for (Plant* plant : {&a, &b, &c}) ASSERT_EQ(plant->reset(Vec3<double>::Zero(), Vec3<double>::Zero(), F), SimStatus::kOk);
  SensorReadings r;
  for (int k = 0; k < 200; ++k) {
    ASSERT_EQ(a.step(F, 1e-3, r), SimStatus::kOk);
    ASSERT_EQ(b.step(F, 1e-3, r), SimStatus::kOk);
    ASSERT_EQ(c.step(F, 1e-3, r), SimStatus::kOk);
  }
  EXPECT_LT(std::abs(a.state().q[0]), 1e-9);  // balanced (eq. (32) without offsets)
  // ×1.2 masses: extra weight 0.2 g (m_p + 3 m_l + 3 m_b) over 1.2× inertia → z ≈ −a t²/2.
  EXPECT_LT(b.state().q[0], -1e-3);
  EXPECT_LT(c.state().q[0], -1e-3);
  EXPECT_THROW(Plant(p, [] {
                 PlantOptions o;
                 o.mismatch.rod_inertia = -1;
                 return o;
               }()),
               std::invalid_argument);
}

TEST(Plant, DisturbanceForceActsLikeACommand) {
  const prs3::Parameters<double> p = robot();
  const Vec3<double> F = test::force_eq32(p);
  const Vec3<double> d(0.5, -0.3, 0.2);
  for (Method m : {Method::kIda, Method::kOde}) {
    PlantOptions o;
    o.method = m;
    Plant a(p, o), b(p, o), c(p, o);
    AppliedLoads<double> dist;
    dist.slider_force_N = d;
    b.set_disturbance(dist);
    c.set_disturbance_function([d](double, AppliedLoads<double>& loads) { loads.slider_force_N += d; });
    // Each starts holding what it will be commanded, so all three start from
    // the same consistent state and IDA takes the same steps.
    ASSERT_EQ(a.reset(Vec3<double>::Zero(), Vec3<double>::Zero(), F + d), SimStatus::kOk);
    ASSERT_EQ(b.reset(Vec3<double>::Zero(), Vec3<double>::Zero(), F), SimStatus::kOk);
    ASSERT_EQ(c.reset(Vec3<double>::Zero(), Vec3<double>::Zero(), F), SimStatus::kOk);
    SensorReadings r;
    for (int k = 0; k < 300; ++k) {
      ASSERT_EQ(a.step(F + d, 1e-3, r), SimStatus::kOk);
      ASSERT_EQ(b.step(F, 1e-3, r), SimStatus::kOk);
      ASSERT_EQ(c.step(F, 1e-3, r), SimStatus::kOk);
    }
    EXPECT_LT((a.state().q - b.state().q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((a.state().q - c.state().q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT(std::abs(a.state().q[1]), 1e-4);  // it did move
  }
}

TEST(Plant, WrenchDisturbanceTiltsThePlatform) {
  const prs3::Parameters<double> p = robot();
  Plant plant(p);
  AppliedLoads<double> dist;
  dist.wrench.couple_W_Nm << 0.5, 0.0, 0.0;  // about +X: α grows
  plant.set_disturbance(dist);
  ASSERT_EQ(plant.reset(Vec3<double>::Zero()), SimStatus::kOk);
  SensorReadings r;
  for (int k = 0; k < 100; ++k) ASSERT_EQ(plant.step(test::force_eq32(p), 1e-3, r), SimStatus::kOk);
  EXPECT_GT(plant.state().q[1], 1e-4);
}

TEST(Plant, IdaAndOdeMethodsAgree) {
  const prs3::Parameters<double> p = robot();
  PlantOptions oi, oo;
  oo.method = Method::kOde;
  Plant a(p, oi), b(p, oo);
  ASSERT_EQ(a.reset(Vec3<double>(0.01, 0.02, -0.01), Vec3<double>(0.0, 0.05, 0.02)), SimStatus::kOk);
  ASSERT_EQ(b.reset(Vec3<double>(0.01, 0.02, -0.01), Vec3<double>(0.0, 0.05, 0.02)), SimStatus::kOk);
  SensorReadings ra, rb;
  for (int k = 0; k < 1000; ++k) {
    const Vec3<double> F = test::force_eq33(p, 1e-3 * k);
    ASSERT_EQ(a.step(F, 1e-3, ra), SimStatus::kOk);
    ASSERT_EQ(b.step(F, 1e-3, rb), SimStatus::kOk);
  }
  EXPECT_LT((a.state().q - b.state().q).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((a.state().h_m - b.state().h_m).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Plant, StepReportsStatusesAndNeverThrows) {
  const prs3::Parameters<double> p = robot();
  PlantOptions o;
  Plant plant(p, o);
  SensorReadings r;
  EXPECT_EQ(plant.step(Vec3<double>::Zero(), 1e-3, r), SimStatus::kNotInitialized);
  ASSERT_EQ(plant.reset(Vec3<double>::Zero()), SimStatus::kOk);
  EXPECT_EQ(plant.step(Vec3<double>::Zero(), 0.0, r), SimStatus::kInvalidArgument);
  EXPECT_EQ(plant.step(Vec3<double>(std::nan(""), 0, 0), 1e-3, r), SimStatus::kInvalidArgument);
  EXPECT_EQ(plant.step(test::force_eq32(p), 1e-3, r), SimStatus::kOk);
  // A bound no integrator can meet: the residual check reports it.
  PlantOptions strict;
  strict.max_constraint_residual_m = 1e-30;
  Plant s(p, strict);
  ASSERT_EQ(s.reset(Vec3<double>(0.0, 0.1, 0.1)), SimStatus::kOk);
  SimStatus st = SimStatus::kOk;
  for (int k = 0; k < 50 && st == SimStatus::kOk; ++k) st = s.step(test::force_eq32(p), 1e-3, r);
  EXPECT_EQ(st, SimStatus::kConstraintViolation);
}

TEST(Plant, ForcesSaturateAtTheDriveLimit) {
  prs3::Parameters<double> p = robot();
  p.limits.force_max_N = 30.0;
  PlantOptions o;
  o.method = Method::kOde;
  Plant a(p, o), b(p, o);
  ASSERT_EQ(a.reset(Vec3<double>::Zero()), SimStatus::kOk);
  ASSERT_EQ(b.reset(Vec3<double>::Zero()), SimStatus::kOk);
  SensorReadings r;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(a.step(Vec3<double>(1000.0, 30.0, 30.0), 1e-3, r), SimStatus::kOk);
    ASSERT_EQ(b.step(Vec3<double>(30.0, 30.0, 30.0), 1e-3, r), SimStatus::kOk);
  }
  EXPECT_EQ(a.state().q, b.state().q);
}

}  // namespace
}  // namespace pkm::sim
