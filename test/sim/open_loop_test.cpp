// The batch open-loop runner: sample count, summary values and the energy
// bookkeeping it reports.
#include "pkm/sim/open_loop.hpp"

#include <gtest/gtest.h>

#include "sim_fixtures.hpp"

namespace pkm::sim {
namespace {

TEST(OpenLoop, RunsTheRequestedPeriodsAndSummarises) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(0.0);
  OpenLoopOptions o;
  o.duration_s = 0.5;
  long samples = 0;
  double last_t = -1;
  const OpenLoopSummary s = simulate_open_loop(p, o, test::force_eq31, [&](const MechanismState& st, double) {
    EXPECT_GT(st.t_s, last_t);
    last_t = st.t_s;
    ++samples;
  });
  EXPECT_EQ(s.status, SimStatus::kOk);
  EXPECT_EQ(s.periods, 500);
  EXPECT_EQ(samples, 501);
  EXPECT_NEAR(s.t_end_s, 0.5, 1e-12);
  EXPECT_TRUE(s.conservative);
  EXPECT_LE(s.max_constraint_residual_m, 1e-10);
  EXPECT_LE(s.energy_drift_relative, 1e-8);
  EXPECT_GT(s.max_kinetic_J, 0.0);
  EXPECT_GT(s.integrator_steps, 0);
  EXPECT_GT(s.real_time_factor, 0.0);
}

TEST(OpenLoop, StopsAtTheFirstFailure) {
  prs3::Parameters<double> p = test::huang2025_reference_parameters();
  p.rod_length_m = 0.155;  // nothing reachable
  OpenLoopOptions o;
  const OpenLoopSummary s = simulate_open_loop(p, o, test::force_eq31);
  EXPECT_EQ(s.status, SimStatus::kInconsistentStart);
  EXPECT_EQ(s.periods, 0);
  EXPECT_THROW(simulate_open_loop(p, o, ForceFunction{}), std::invalid_argument);
}

}  // namespace
}  // namespace pkm::sim
