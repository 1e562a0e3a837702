// Tests for include/pkm/sim/end_stop.hpp and the end stops in the plants
// (issue #18, defect 16: `pkm sim` had no end stops, z = 4230 m after
// 1000 s): the contact force's shape (continuous, one-sided, dissipative),
// and a slider driven past its stroke held at the stop on the RK4 ODE, the
// IDA DAE and the delta plant — and run away without the stops (so the
// tests can fail).
#include "pkm/sim/end_stop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pkm/io/robot_file.hpp"
#include "pkm/sim/delta_plant.hpp"
#include "pkm/sim/plant.hpp"
#include "sim_fixtures.hpp"

namespace pkm::sim {
namespace {

TEST(EndStopForce, IsZeroInsideContinuousAtContactAndNeverPulls) {
  const EndStopParameters stop{};
  EXPECT_EQ(end_stop_force(0.5, 1.0, 0.0, 1.0, stop), 0.0);
  EXPECT_EQ(end_stop_force(1.0, 1.0, 0.0, 1.0, stop), 0.0);  // at the stop: no jump in force
  const double just_past = 1.0 + 1e-9;  // δ = just_past − 1 exactly (Sterbenz), not 1e-9
  EXPECT_DOUBLE_EQ(end_stop_force(just_past, 0.0, 0.0, 1.0, stop), -stop.stiffness_N_per_m * (just_past - 1.0));
  // Upper stop: k δ (1 + 1.5 α ḣ), downward.
  EXPECT_NEAR(end_stop_force(1.001, 0.2, 0.0, 1.0, stop), -2e5 * 0.001 * (1 + 1.5 * 0.5 * 0.2), 1e-9);
  // Lower stop, moving into it (ḣ < 0): upward, damped harder.
  EXPECT_NEAR(end_stop_force(-0.002, -0.4, 0.0, 1.0, stop), 2e5 * 0.002 * (1 + 1.5 * 0.5 * 0.4), 1e-9);
  // Leaving fast: the damping would pull; the force is clipped at zero.
  EXPECT_EQ(end_stop_force(1.001, -10.0, 0.0, 1.0, stop), 0.0);
  EXPECT_EQ(end_stop_force(-0.001, 10.0, 0.0, 1.0, stop), 0.0);
  EndStopParameters off = stop;
  off.enabled = false;
  EXPECT_EQ(end_stop_force(2.0, 0.0, 0.0, 1.0, off), 0.0);
  EXPECT_EQ(end_stop_force(2.0, 0.0, -INFINITY, INFINITY, stop), 0.0);  // no stroke, no stop
}

TEST(EndStopForce, AnImpactLosesEnergy) {
  // A 1 kg mass hitting the upper stop at 0.5 m/s, integrated finely: it
  // bounces back slower (e ≈ 1 − α v = 0.75 for small α v; Hunt & Crossley 1975).
  const EndStopParameters stop{};
  double h = 1.0, v = 0.5;
  const double dt = 1e-6;
  for (int k = 0; k < 200000 && !(h < 1.0 && v < 0); ++k) {
    const double a = end_stop_force(h, v, 0.0, 1.0, stop);
    v += a * dt;
    h += v * dt;
  }
  ASSERT_LT(v, 0.0);
  const double e = -v / 0.5;
  EXPECT_GT(e, 0.6);
  EXPECT_LT(e, 0.9);
}


/// A 3-PRS plant pushed up with `excess_N` over the static share per slider
/// for 2 s, from rest 20 mm below a stroke end.
struct PushResult {
  double slider_max{0};    ///< the stroke end, m
  double highest{0};       ///< the highest slider height reached, m
  double final_height{0};  ///< the highest slider at the end, m
  double final_speed{0};   ///< max |ḣᵢ| at the end, m/s
  SimStatus last{SimStatus::kOk};
};

PushResult push_up(Method method, bool stops_on, double excess_N = 200, bool held_command = false) {
  prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  PlantOptions o;
  o.method = method;
  o.encoder_noise = false;
  o.clamp_force = false;
  o.ode.end_stops.enabled = stops_on;
  o.ida.end_stops.enabled = stops_on;
  if (held_command) o.ida = held_command_options();  // a restart at every command change, as in a run
  o.ida.end_stops.enabled = stops_on;
  o.ida.slider_end_stop_events = false;
  PushResult out;
  {
    Plant probe(p, o);
    EXPECT_EQ(probe.reset(Vec3<double>::Zero()), SimStatus::kOk);
    out.slider_max = probe.state().h_m.maxCoeff() + 0.02;
  }
  p.limits.slider_max_m = out.slider_max;
  Plant plant(p, o);
  EXPECT_EQ(plant.reset(Vec3<double>::Zero()), SimStatus::kOk);
  const Vec3<double> F = Vec3<double>::Constant(test::static_share_N(p) + excess_N);
  // A held command that changes every period (±1 N): the IDA plant restarts
  // from a consistent state each time, in contact with the stop too.
  const Vec3<double> ripple = Vec3<double>::Constant(held_command ? 1.0 : 0.0);
  out.highest = -INFINITY;
  SensorReadings r;
  for (int k = 0; k < 2000 && is_usable(out.last); ++k) {
    out.last = plant.step(k % 2 == 0 ? Vec3<double>(F + ripple) : Vec3<double>(F - ripple), 1e-3, r);
    if (is_usable(out.last)) out.highest = std::max(out.highest, plant.state().h_m.maxCoeff());
  }
  out.final_height = plant.state().h_m.maxCoeff();
  out.final_speed = plant.state().hd_m_s.cwiseAbs().maxCoeff();
  return out;
}

/// What the stop must do, from its parameters alone: the impact after 20 mm of
/// free travel under the excess force F stays within the undamped bound
/// ½ k δ² = F (d + δ) (the damping only lowers it); at rest the penetration
/// is F / k (the static share holds the rest of the weight); the damping
/// brings it to rest within the 2 s.
void expect_held(const PushResult& r, double excess_N = 200) {
  const double k = EndStopParameters{}.stiffness_N_per_m, d = 0.02;
  const double undamped = (excess_N + std::sqrt(excess_N * excess_N + 2 * k * excess_N * d)) / k;  // 7.4 mm
  EXPECT_GT(r.highest - r.slider_max, 0.0);  // it did reach the stop
  EXPECT_LT(r.highest - r.slider_max, undamped);
  EXPECT_NEAR(r.final_height - r.slider_max, excess_N / k, 0.3 * excess_N / k);
  EXPECT_LT(r.final_speed, 1e-3);
}

TEST(PlantEndStops, OdeHoldsASliderPushedPastItsStroke) {
  const PushResult with = push_up(Method::kOde, true);
  EXPECT_TRUE(is_usable(with.last)) << to_string(with.last);
  expect_held(with);
  const PushResult without = push_up(Method::kOde, false);
  EXPECT_GT(without.highest - without.slider_max, 0.1);  // without stops the slider runs on
}

TEST(PlantEndStops, IdaHoldsASliderPushedPastItsStroke) {
  const PushResult with = push_up(Method::kIda, true);
  EXPECT_TRUE(is_usable(with.last)) << to_string(with.last);
  expect_held(with);
  const PushResult without = push_up(Method::kIda, false);
  EXPECT_GT(without.highest - without.slider_max, 0.1);
}

TEST(PlantEndStops, IdaRestartsConsistentlyAgainstTheStop) {
  // The loop's IDA options restart at every command change; each restart's
  // v̇ and λ must include the stop's force (found in review: without it every
  // restart in contact started with v̇ off by F/m).
  const PushResult with = push_up(Method::kIda, true, 200, true);
  EXPECT_TRUE(is_usable(with.last)) << to_string(with.last);
  expect_held(with);
  const PushResult ode = push_up(Method::kOde, true, 200, true);
  EXPECT_NEAR(ode.final_height, with.final_height, 1e-5);
}

TEST(PlantEndStops, OdeAndIdaAgreeAtTheStop) {
  // The same contact law in both formulations: the same impact and rest.
  const PushResult ode = push_up(Method::kOde, true);
  const PushResult ida = push_up(Method::kIda, true);
  EXPECT_NEAR(ode.highest, ida.highest, 1e-4);
  EXPECT_NEAR(ode.final_height, ida.final_height, 1e-5);
}

TEST(DeltaPlantEndStops, HoldASliderPushedPastItsStroke) {
  delta::Parameters<double> p = io::load_robot(test::source_path("config/robots/minh2020.yaml")).delta;
  DeltaPlantOptions o;
  DeltaPlant probe(p, o);
  ASSERT_TRUE(probe.reset(Vec3<double>(0, 0, -0.2)));
  // All three sliders pushed up together: the platform translates along z.
  p.limits.slider_max_m = probe.h().maxCoeff() + 0.02;
  DeltaPlant plant(p, o);
  ASSERT_TRUE(plant.reset(Vec3<double>(0, 0, -0.2)));
  Vec3<double> F;
  ASSERT_EQ(delta::compute_holding_forces(plant.model(), plant.h(), F), KinematicsStatus::kOk);
  F.array() += 100;
  double highest = -INFINITY;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(plant.step(F, 1e-3), SimStatus::kOk) << "step " << k;
    highest = std::max(highest, plant.h().maxCoeff());
  }
  EXPECT_GT(highest, p.limits.slider_max_m);
  EXPECT_LT(highest - p.limits.slider_max_m, 0.005);
  EXPECT_LT(plant.hd().norm(), 1e-3);  // at rest against the stop
}

}  // namespace
}  // namespace pkm::sim
