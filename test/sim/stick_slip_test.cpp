// Stick–slip events of the exact slider friction law in the IDA DAE
// (docs/forward-dynamics.md §6): static friction holds a slider below
// breakaway, releases it above (at the time the holding force says), and a
// sliding slider that stops under a force below breakaway stays stopped.
#include <gtest/gtest.h>

#include "pkm/prs3/holding_forces.hpp"

#include <cmath>

#include "allocation_counter.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/sim/ida_integrator.hpp"
#include "sim_fixtures.hpp"

namespace pkm::sim {
namespace {

constexpr double kBreakaway_N = 4.0;

/// huang2025 with gravity and an exact (sign-function) Coulomb–viscous law on
/// the sliders: breakaway = the Coulomb level, 4 N (load-independent in the DAE).
prs3::Parameters<double> robot_with_exact_friction() {
  prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  p.friction.prismatic.law = FrictionLaw::kCoulombViscous;
  p.friction.prismatic.coulomb_N = kBreakaway_N;
  p.friction.prismatic.viscous_Ns_per_m = 20.0;
  p.friction.prismatic.smooth = false;
  return p;
}

IdaOptions with_friction() {
  IdaOptions o;
  o.friction.slider = true;
  return o;
}

/// The slider forces that hold the platform at rest at q (prs3/holding_forces.hpp).
Vec3<double> holding_forces(const prs3::Model<double>& model, const Vec3<double>& q) {
  prs3::DynamicsData<double> data;
  Vec3<double> F;
  EXPECT_EQ(prs3::compute_holding_forces_at_pose(model, q, data, F), KinematicsStatus::kOk);
  return F;
}

TEST(StickSlip, StaticFrictionHoldsEverySliderBelowBreakaway) {
  const prs3::Model<double> model(robot_with_exact_friction());
  const Vec3<double> q0(0.01, 0.05, -0.03);
  AppliedLoads<double> loads;
  // Each slider pushed off balance by less than breakaway, in both directions.
  loads.slider_force_N = holding_forces(model, q0) + kBreakaway_N * Vec3<double>(0.9, -0.7, 0.3);
  IdaIntegrator ida(model, with_friction());
  ASSERT_EQ(ida.initialize(0.0, q0, Vec3<double>::Zero(), loads), SimStatus::kOk);
  const Vec3<double> h0 = ida.state().h_m;
  for (int k = 1; k <= 1000; ++k) ASSERT_EQ(ida.advance(1e-3 * k, loads), SimStatus::kOk);
  for (SliderMotion m : ida.slider_motion()) EXPECT_EQ(m, SliderMotion::kStuck);
  EXPECT_LT((ida.state().h_m - h0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ida.state().q - q0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(ida.stats().stick_slip_events, 0);
}

TEST(StickSlip, ASliderBreaksAwayWhenItsHoldingForceReachesBreakaway) {
  const prs3::Model<double> model(robot_with_exact_friction());
  const Vec3<double> q0(0.0, 0.02, 0.01);
  AppliedLoads<double> hold;
  hold.slider_force_N = holding_forces(model, q0);
  // Slider 1 pushed up by a ramp k t. With all three stuck the mechanism is
  // locked, so the friction holding slider 1 is exactly k t: it must let go at
  // t* = F_s / k, and then move up while the others stay put.
  const double k_N_per_s = 10.0;
  const double t_star = kBreakaway_N / k_N_per_s;
  IdaIntegrator ida(model, with_friction());
  ida.set_load_function([k_N_per_s](double t, AppliedLoads<double>& loads) { loads.slider_force_N[0] += k_N_per_s * t; });
  ASSERT_EQ(ida.initialize(0.0, q0, Vec3<double>::Zero(), hold), SimStatus::kOk);
  const Vec3<double> h0 = ida.state().h_m;
  for (int k = 1; k <= 600; ++k) {
    ASSERT_EQ(ida.advance(1e-3 * k, hold), SimStatus::kOk);
    if (1e-3 * k < t_star - 1e-3) {
      ASSERT_EQ(ida.slider_motion()[0], SliderMotion::kStuck) << "t = " << 1e-3 * k;
      ASSERT_LT(std::abs(ida.state().h_m[0] - h0[0]), 1e-12);
    }
  }
  EXPECT_GE(ida.stats().stick_slip_events, 1);
  EXPECT_EQ(ida.slider_motion()[0], SliderMotion::kSlidingUp);
  EXPECT_GT(ida.state().h_m[0] - h0[0], 1e-6);  // it moved up after breakaway
  // The first switch is the breakaway, located by IDA's root finder.
  IdaIntegrator first(model, with_friction());
  first.set_load_function([k_N_per_s](double t, AppliedLoads<double>& loads) { loads.slider_force_N[0] += k_N_per_s * t; });
  ASSERT_EQ(first.initialize(0.0, q0, Vec3<double>::Zero(), hold), SimStatus::kOk);
  int k = 1;
  while (first.stats().stick_slip_events == 0 && k <= 600) ASSERT_EQ(first.advance(1e-3 * k++, hold), SimStatus::kOk);
  EXPECT_NEAR(first.last_stick_slip_time(), t_star, 1e-6);
}

TEST(StickSlip, ASlidingPlatformStopsAndStaysStoppedUnderForcesBelowBreakaway) {
  const prs3::Model<double> model(robot_with_exact_friction());
  const Vec3<double> q0(0.0, 0.0, 0.0);
  AppliedLoads<double> loads;
  loads.slider_force_N = holding_forces(model, q0);  // gravity balanced at the start
  IdaIntegrator ida(model, with_friction());
  ASSERT_EQ(ida.initialize(0.0, q0, Vec3<double>(0.02, 0.0, 0.0), loads), SimStatus::kOk);  // heaving up
  for (SliderMotion m : ida.slider_motion()) EXPECT_EQ(m, SliderMotion::kSlidingUp);
  for (int k = 1; k <= 500; ++k) ASSERT_EQ(ida.advance(1e-3 * k, loads), SimStatus::kOk);
  // Friction (3 × 4 N, plus viscous) stops a ~1 kg-scale heave at 20 mm/s in
  // well under 0.5 s; the forces left are the holding ones ± the change of the
  // pose, far below breakaway, so every slider sticks.
  EXPECT_GE(ida.stats().stick_slip_events, 1);
  EXPECT_LT(ida.last_stick_slip_time(), 0.5);
  for (SliderMotion m : ida.slider_motion()) EXPECT_EQ(m, SliderMotion::kStuck);
  const Vec3<double> h_stopped = ida.state().h_m;
  EXPECT_GT(ida.state().q[0], 1e-5);  // it did move up first
  test::AllocationCounter counter;  // stepping while stuck allocates nothing
  for (int k = 501; k <= 1000; ++k) ASSERT_EQ(ida.advance(1e-3 * k, loads), SimStatus::kOk);
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_LT((ida.state().h_m - h_stopped).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(ida.state().hd_m_s.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(StickSlip, EventsAllocateNothing) {
  const prs3::Model<double> model(robot_with_exact_friction());
  const Vec3<double> q0(0.0, 0.02, 0.01);
  AppliedLoads<double> hold;
  hold.slider_force_N = holding_forces(model, q0);
  IdaIntegrator ida(model, with_friction());
  // Slider 1 pushed up and down through breakaway: stick, slip, stop, reverse.
  ida.set_load_function([](double t, AppliedLoads<double>& loads) { loads.slider_force_N[0] += 8.0 * std::sin(6.0 * t); });
  ASSERT_EQ(ida.initialize(0.0, q0, Vec3<double>::Zero(), hold), SimStatus::kOk);
  test::AllocationCounter counter;
  for (int k = 1; k <= 2000; ++k) ASSERT_EQ(ida.advance(1e-3 * k, hold), SimStatus::kOk) << "t = " << 1e-3 * k;
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_GE(ida.stats().stick_slip_events, 4);
}

}  // namespace
}  // namespace pkm::sim
