// The minimal-coordinate RK4 path against IDA on the paper-000 open-loop
// scenarios (31), (32), (33), and against the S1 reference.
#include "pkm/sim/ode_integrator.hpp"

#include <gtest/gtest.h>

#include <functional>

#include "pkm/sim/ida_integrator.hpp"
#include "sim_fixtures.hpp"

namespace pkm::sim {
namespace {

struct Agreement {
  double max_abs[3]{0, 0, 0};
  double range[3]{0, 0, 0};
};

/// Both integrators from rest at the home pose, forces sampled at the start
/// of each 1 ms period and held.
Agreement compare(const prs3::Parameters<double>& p, const std::function<Vec3<double>(double)>& force, double T,
                  int substeps) {
  const prs3::Model<double> model(p);
  IdaIntegrator ida{model};
  OdeIntegrator ode{model, OdeOptions{substeps, {}}};
  AppliedLoads<double> loads;
  loads.slider_force_N = force(0.0);
  EXPECT_EQ(ida.initialize(0, Vec3<double>::Zero(), Vec3<double>::Zero(), loads), SimStatus::kOk);
  EXPECT_EQ(ode.initialize(0, Vec3<double>::Zero(), Vec3<double>::Zero(), loads), SimStatus::kOk);
  Agreement a;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  const int n = static_cast<int>(std::lround(T / 1e-3));
  for (int k = 0; k < n; ++k) {
    loads.slider_force_N = force(1e-3 * k);
    EXPECT_EQ(ida.advance(1e-3 * (k + 1), loads), SimStatus::kOk);
    EXPECT_EQ(ode.advance(1e-3 * (k + 1), loads), SimStatus::kOk);
    for (int c = 0; c < 3; ++c) {
      a.max_abs[c] = std::max(a.max_abs[c], std::abs(ida.state().q[c] - ode.state().q[c]));
      lo[c] = std::min(lo[c], ida.state().q[c]);
      hi[c] = std::max(hi[c], ida.state().q[c]);
    }
  }
  for (int c = 0; c < 3; ++c) a.range[c] = hi[c] - lo[c];
  return a;
}

void expect_agreement(const char* name, const Agreement& a) {
  const char* names[3] = {"z", "alpha", "beta"};
  for (int c = 0; c < 3; ++c) {
    EXPECT_LE(a.max_abs[c], 1e-7) << name << " " << names[c];
    EXPECT_LE(a.max_abs[c], 1e-7 * a.range[c]) << name << " " << names[c] << " (relative to range)";
    std::printf("[ %s ] %-5s |IDA - ODE| max %.3e (range %.3e, relative %.3e)\n", name, names[c], a.max_abs[c],
                a.range[c], a.max_abs[c] / a.range[c]);
  }
}

TEST(OdeIntegrator, AgreesWithIdaOnEq31) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(0.0);
  expect_agreement("eq31", compare(p, test::force_eq31, 3.0, 1));
}

TEST(OdeIntegrator, AgreesWithIdaOnEq32) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  expect_agreement("eq32", compare(p, [&](double) { return test::force_eq32(p); }, 2.0, 1));
}

TEST(OdeIntegrator, AgreesWithIdaOnEq33) {
  // 0–3 s: z rises by ≈ 6 mm and α, β stay within 0.1 rad (reachable).
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  expect_agreement("eq33", compare(p, [&](double t) { return test::force_eq33(p, t); }, 3.0, 1));
}

TEST(OdeIntegrator, ConservesEnergyToRk4Accuracy) {
  const prs3::Model<double> model(test::huang2025_with_gravity(0.0));
  OdeIntegrator ode{model};
  ASSERT_EQ(ode.initialize(0, Vec3<double>(0.0, 0.02, -0.01), Vec3<double>(0.002, 0.01, -0.008),
                           AppliedLoads<double>{}),
            SimStatus::kOk);
  const double T0 = ode.state().kinetic_J;
  double drift = 0;
  for (int k = 1; k <= 10000; ++k) {
    ASSERT_EQ(ode.advance(1e-3 * k, AppliedLoads<double>{}), SimStatus::kOk);
    drift = std::max(drift, std::abs(ode.state().kinetic_J - T0));
  }
  EXPECT_LE(drift / T0, 1e-8);
  std::printf("[ ODE energy g=0 10 s ] relative drift %.3e\n", drift / T0);
}

TEST(OdeIntegrator, ReportsErrorsAsStatus) {
  EXPECT_THROW(OdeIntegrator(prs3::Model<double>(test::huang2025_reference_parameters()), OdeOptions{0, {}}),
               std::invalid_argument);
  OdeIntegrator ode{prs3::Model<double>(test::huang2025_reference_parameters())};
  EXPECT_EQ(ode.advance(1e-3, AppliedLoads<double>{}), SimStatus::kNotInitialized);
  ASSERT_EQ(ode.initialize(0, Vec3<double>::Zero(), Vec3<double>::Zero(), AppliedLoads<double>{}), SimStatus::kOk);
  EXPECT_EQ(ode.advance(-1.0, AppliedLoads<double>{}), SimStatus::kInvalidArgument);
}

}  // namespace
}  // namespace pkm::sim
