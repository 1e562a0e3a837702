// Runtime budget and the full-length accuracy gates of issue #7 (ctest -L
// timing): identification of 30 s at 1 kHz ≤ 5 s on this machine (asserted
// with the ×2.5 margin of every timing gate here). The 30 s
// are two 15 s logs of one excitation, the second carrying a known payload:
// on a single log the slider-guide load hardly varies (chen2021: 2.7 ± 0.1 N,
// the heavy sliders ride on near-vertical rods), so μ_P |f_P| is collinear
// with the Coulomb level and μ_P is not identifiable from any motion in the
// workspace (docs/results/identification.md); the payload changes the guide
// load and separates them (Gautier & Briot 2014).
#include <gtest/gtest.h>

#include "ident_fixtures.hpp"

namespace pkm::ident {
namespace {

/// The known payload of the second log: chen2021 the paper's 30 kg at the
/// platform centre; huang2025 5 kg (≈ its platform), inside force_max.
double second_log_payload_kg(const std::string& name) { return name == "chen2021" ? 30.0 : 5.0; }

TEST(IdentifyTiming, ThirtySecondsAtOneKilohertzWithinFiveSeconds) {
  for (const char* name : {"huang2025", "chen2021"}) {
    SCOPED_TRACE(name);
    const prs3::Parameters<double> truth = test::truth_robot(name);
    std::mt19937_64 rng(1);
    const prs3::Parameters<double> guess = test::perturbed(truth, rng);
    const FourierTrajectory excitation = test::excitation(truth, 3, 100);
    prs3::Parameters<double> loaded = truth;
    loaded.payload.mass_kg = second_log_payload_kg(name);
    const test::Data d = test::simulate(truth, excitation, 15.0, 1000.0, 0.01, 3);
    const test::Data dl = test::simulate(loaded, excitation, 15.0, 1000.0, 0.01, 5);
    double peak = 0;
    for (const Vec3<double>& F : dl.F_true) peak = std::max(peak, F.cwiseAbs().maxCoeff());
    EXPECT_LE(peak, truth.limits.force_max_N);
    std::vector<Experiment> logs(2);
    logs[0].motion = d.motion;
    logs[0].force_N = d.F;
    logs[1].motion = dl.motion;
    logs[1].force_N = dl.F;
    logs[1].payload = loaded.payload;
    const IdentificationResult r = identify(guess, logs, {});
    std::printf("%s 2 x 15 s logs (payload 0 and %.0f kg): %d samples, cond %.1f, stage 1 %.2f s, stage 2 %.2f s, covariance %.2f s, total %.2f s, "
                "%d LM iterations\n",
                name, loaded.payload.mass_kg, r.samples, r.condition_number, r.stage1_seconds, r.stage2_seconds, r.covariance_seconds,
                r.total_seconds, r.ceres_iterations);
    std::printf("  %s\n  consistency miss %.3g sigma, slider v_eps %.4g m/s (truth %.4g)\n", r.ceres_report.c_str(),
                r.consistency_miss_sigma, r.smoothing_velocity_m_s, truth.friction.prismatic.smoothing_velocity_m_s);
    for (const std::string& why : r.not_identifiable) std::printf("  not identifiable: %s\n", why.c_str());
    // Issue #7: ≤ 5 s on this machine. Asserted with the margin every timing
    // gate here has for this machine kind's day-to-day spread (×2.5, as
    // benchmark_targets, test/benchmark/CMakeLists.txt); the line below says
    // which side of the 5 s it fell.
    std::printf("  runtime %.2f s: %s the 5 s target\n", r.total_seconds, r.total_seconds <= 5.0 ? "meets" : "MISSES");
    EXPECT_LE(r.total_seconds, 2.5 * 5.0);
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
                       : e.name == "spherical.mu"      ? f.spherical.mu
                                                       : f.prismatic.smoothing_velocity_m_s;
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
