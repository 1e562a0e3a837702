// The batch open-loop runner: sample count, summary values and the energy
// bookkeeping it reports.
#include "pkm/sim/open_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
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

TEST(OpenLoop, TableRowHoldsEachColumnsValue) {
  const std::vector<std::string> names = open_loop_columns();
  ASSERT_EQ(names.size(), kOpenLoopColumnCount);
  MechanismState st;
  st.t_s = 0.25;
  st.q = Vec3<double>(0.1, 0.2, 0.3);
  st.x_m = 1e-4, st.y_m = 2e-4, st.gamma_rad = 3e-4;
  st.h_m = Vec3<double>(0.4, 0.5, 0.6);
  st.hd_m_s = Vec3<double>(-1, -2, -3);
  st.constraint_residual_m = 1e-13;
  st.kinetic_J = 7;
  st.potential_J = 8;
  const auto row = open_loop_row(st, 9.0);
  const auto value = [&](const std::string& name) {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return row[static_cast<std::size_t>(it - names.begin())];
  };
  EXPECT_EQ(value("t"), 0.25);
  EXPECT_EQ(value("alpha"), 0.2);
  EXPECT_EQ(value("gamma"), 3e-4);
  EXPECT_EQ(value("h3"), 0.6);
  EXPECT_EQ(value("dh2"), -2);
  EXPECT_EQ(value("constraint_residual"), 1e-13);
  EXPECT_EQ(value("kinetic_energy"), 7);
  EXPECT_EQ(value("potential_energy"), 8);
  EXPECT_EQ(value("work"), 9);
}

}  // namespace
}  // namespace pkm::sim
