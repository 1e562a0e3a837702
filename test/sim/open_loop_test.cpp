// The batch open-loop runner: sample count, summary values and the energy
// bookkeeping it reports.
#include "pkm/sim/open_loop.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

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

TEST(OpenLoop, TimeVaryingForcesActContinuouslyAndBothMethodsAgree) {
  // Huang 2025 eq. (33): forces quadratic in t. They act inside the integrator as
  // the function they are (not held per period): IDA stepping freely and RK4 with
  // 4 substeps per period, each evaluating F(t) at its own stage times, agree.
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  auto force = [&p](double t) { return test::force_eq33(p, t); };
  auto run = [&](Method method, int substeps) {
    OpenLoopOptions o;
    o.duration_s = 1.5;
    o.plant.method = method;
    o.plant.ode.substeps = substeps;
    std::vector<double> z, a, b;
    const OpenLoopSummary s = simulate_open_loop(p, o, force, [&](const MechanismState& st, double) {
      z.push_back(st.q[0]);
      a.push_back(st.q[1]);
      b.push_back(st.q[2]);
    });
    EXPECT_EQ(s.status, SimStatus::kOk);
    EXPECT_LE(s.max_constraint_residual_m, 1e-10);
    return std::array<std::vector<double>, 3>{z, a, b};
  };
  const auto ida = run(Method::kIda, 1);
  const auto ode = run(Method::kOde, 4);
  for (int k = 0; k < 3; ++k) EXPECT_LE(test::error_over_range(ida[k], ode[k]), 1e-7) << "coordinate " << k;
  // A zero-order hold of the same forces would be visibly different in z.
  EXPECT_GT(std::abs(ida[0].back() - ida[0].front()), 0.0);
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
