// Runtime budget and the full-length accuracy gates (ctest -L timing):
// identification of a 30 s log at 1 kHz ≤ 5 s on this machine.
#include <gtest/gtest.h>

#include "ident_fixtures.hpp"

namespace pkm::ident {
namespace {

TEST(IdentifyTiming, ThirtySecondsAtOneKilohertzWithinFiveSeconds) {
  for (const char* name : {"huang2025", "chen2021"}) {
    SCOPED_TRACE(name);
    const prs3::Parameters<double> truth = test::truth_robot(name);
    std::mt19937_64 rng(1);
    const prs3::Parameters<double> guess = test::perturbed(truth, rng);
    const test::Data d = test::simulate(truth, test::excitation(truth, 3, 100), 30.0, 1000.0, 0.01, 3);
    const IdentificationResult r = identify(guess, d.motion, d.F, {});
    std::printf("%s 30 s log: %d samples, cond %.1f, stage 1 %.2f s, stage 2 %.2f s, covariance %.2f s, total %.2f s, "
                "%d LM iterations\n",
                name, r.samples, r.condition_number, r.stage1_seconds, r.stage2_seconds, r.covariance_seconds,
                r.total_seconds, r.ceres_iterations);
    std::printf("  %s\n  consistency miss %.3g sigma\n", r.ceres_report.c_str(), r.consistency_miss_sigma);
    for (const std::string& why : r.not_identifiable) std::printf("  not identifiable: %s\n", why.c_str());
    EXPECT_LE(r.total_seconds, 5.0);
    EXPECT_TRUE(r.converged);
    const Eigen::VectorXd beta = r.base.project(standard_parameters(truth));
    for (int b = 0; b < r.base.rank; ++b) {
      const ParameterEstimate& e = r.base_estimates[b];
      std::printf("  %-50s true %12.6g  identified %12.6g  sigma %10.3g\n", e.name.c_str(), beta[b], e.value, e.sigma);
      if (e.relative_sigma() < 0.01) {
        EXPECT_LE(std::abs(e.value / beta[b] - 1), 0.02) << e.name;
      }
      if (e.relative_sigma() < 0.10) {
        EXPECT_LE(std::abs(e.value - beta[b]), 3 * e.sigma) << e.name;
      }
    }
    const prs3::FrictionParameters<double>& f = truth.friction;
    for (const ParameterEstimate& e : r.friction_estimates) {
      const double t = e.name == "prismatic.coulomb"   ? f.prismatic.coulomb_N
                       : e.name == "prismatic.viscous" ? f.prismatic.viscous_Ns_per_m
                       : e.name == "prismatic.mu"      ? f.prismatic.mu
                       : e.name == "revolute.mu"       ? f.revolute.mu
                                                       : f.spherical.mu;
      std::printf("  %-50s true %12.6g  identified %12.6g  sigma %10.3g %s\n", e.name.c_str(), t, e.value, e.sigma,
                  e.identifiable ? "" : "(not identifiable)");
      const double rel = std::abs(e.value / t - 1);
      if (e.name == "prismatic.coulomb" || e.name == "prismatic.viscous") {
        EXPECT_LE(rel, 0.03) << e.name;
      } else if (e.name == "prismatic.mu") {
        // Issue #7: within 5 %, no "or not identifiable" clause — a μ held at
        // the guess (which is within ±15 %, maybe within 5 %) does not count.
        EXPECT_TRUE(e.identifiable) << e.name;
        EXPECT_LE(rel, 0.05) << e.name;
      } else {
        EXPECT_TRUE(rel <= 0.25 || !e.identifiable) << e.name;
      }
    }
    const test::Data h = test::simulate(truth, test::excitation(truth, 17, 20, 0.7), 10.0, 1000.0, 0.01, 4);
    const Vec3<double> rms = prediction_rms(r.parameters, h.motion, h.F);
    std::printf("  held-out RMS / noise floor: %.4f %.4f %.4f\n", rms[0] / h.sigma[0], rms[1] / h.sigma[1],
                rms[2] / h.sigma[2]);
    for (int i = 0; i < 3; ++i) EXPECT_LE(rms[i] / h.sigma[i], 1.05);
    EXPECT_EQ(physical_consistency_problem(r.parameters, 1000), "");
  }
}

}  // namespace
}  // namespace pkm::ident
