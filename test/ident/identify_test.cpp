// Identification on simulated data with known truth (1 kHz, compute_joint_reactions
// with load-dependent friction, initial guesses within ±15 %, held-out motion).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <numbers>

#include "ident_fixtures.hpp"
#include "pkm/ident/identify.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/io/robot_writer.hpp"

namespace pkm::ident {
namespace {

constexpr double kDuration = 2.0;  // s per log (unit tests; the 30 s case is under `timing`)
constexpr double kRate = 1000.0;

double friction_truth(const prs3::Parameters<double>& p, const std::string& name) {
  const prs3::FrictionParameters<double>& f = p.friction;
  if (name == "prismatic.coulomb") return f.prismatic.coulomb_N;
  if (name == "prismatic.viscous") return f.prismatic.viscous_Ns_per_m;
  if (name == "prismatic.mu") return f.prismatic.mu;
  if (name == "revolute.mu") return f.revolute.mu;
  if (name == "spherical.mu") return f.spherical.mu;
  if (name == "prismatic.smoothing_velocity") return f.prismatic.smoothing_velocity_m_s;
  return NAN;
}

// Noise-free data: every base parameter (relative to the larger of itself and
// 1e-3 of the largest) and every friction coefficient back to 1e-6.
void expect_exact_recovery(const IdentificationResult& r, const prs3::Parameters<double>& truth) {
  const Eigen::VectorXd beta = r.base.project(standard_parameters(truth));
  for (int b = 0; b < r.base.rank; ++b) {
    const double scale = std::max(std::abs(beta[b]), 1e-3 * beta.cwiseAbs().maxCoeff());
    EXPECT_LE(std::abs(r.base_estimates[b].value - beta[b]) / scale, 1e-6) << r.base.names[b];
  }
  for (const ParameterEstimate& e : r.friction_estimates) {
    EXPECT_NEAR(e.value / friction_truth(truth, e.name), 1.0, 1e-6) << e.name;
  }
}

class NoiseFree : public ::testing::TestWithParam<const char*> {};

TEST_P(NoiseFree, RecoversEveryBaseAndFrictionParameter) {
  const prs3::Parameters<double> truth = test::truth_robot(GetParam());
  std::mt19937_64 rng(21);
  const prs3::Parameters<double> guess = test::perturbed(truth, rng);
  const test::Data d = test::simulate(truth, test::excitation(truth, 3, 30, 1.0, kDuration), kDuration, kRate, 0.0, 0);
  IdentificationOptions o;
  o.verbose = std::getenv("PKM_IDENT_VERBOSE") != nullptr;
  const IdentificationResult r = identify(guess, d.motion, d.F_true, {}, o);
  std::printf("%s: %s (%.2f s) consistent %d\n", GetParam(), r.ceres_report.c_str(), r.total_seconds, int(r.physically_consistent));
  for (const auto& s : r.not_identifiable) std::printf("  %s\n", s.c_str());
  ASSERT_EQ(r.friction_estimates.size(), 6u);  // slider Coulomb, viscous, μ; R, S μ; v_ε
  expect_exact_recovery(r, truth);
  EXPECT_LT(r.rms_residual_N.maxCoeff(), 1e-6);
  EXPECT_TRUE(r.physically_consistent);
  const auto& L = r.parameters.rod;
  std::printf("rod m %.9g c %.9g I %.9g %.9g %.9g | %.3g %.3g %.3g miss %.3g\n", L.mass_kg, L.com_from_slider_m,
              L.inertia_com_L(0, 0), L.inertia_com_L(1, 1), L.inertia_com_L(2, 2), L.inertia_com_L(0, 1),
              L.inertia_com_L(0, 2), L.inertia_com_L(1, 2), r.consistency_miss_sigma);
  EXPECT_EQ(physical_consistency_problem(r.parameters, 200), "");
}

INSTANTIATE_TEST_SUITE_P(Robots, NoiseFree, ::testing::Values("huang2025", "chen2021"));

/// Issue #7's repeated-noise gates over kRuns seeded runs: `logs(run)` gives
/// run `run`'s experiments (fresh noise), the guess is ±15 % (seed 100 + run).
/// Well-excited base parameters within 2 % and 3σ (≥ 95 %), the spread over
/// runs against the reported σ, slider Coulomb/viscous within 3 %, R and S μ
/// within 25 % or not identifiable, held-out force RMS ≤ 1.05 × noise,
/// consistent bodies. μ_P: within 5 % when `mu_p_within_5_percent`, else
/// within 3σ (a 2 s single log pins it to ~4 %).
void check_noisy_runs(const prs3::Parameters<double>& truth,
                      const std::function<std::vector<Experiment>(int)>& logs, const FourierTrajectory& held_out_traj,
                      double held_out_s, bool mu_p_within_5_percent) {
  constexpr int kRuns = 10;
  std::vector<IdentificationResult> runs;
  int checks_3sigma = 0, within_3sigma = 0;
  for (int run = 0; run < kRuns; ++run) {
    std::mt19937_64 rng(100 + run);
    const prs3::Parameters<double> guess = test::perturbed(truth, rng);
    IdentificationResult r = identify(guess, logs(run));
    std::printf("run %d: %s cond %.1f, v_eps %.4g m/s, consistent %d (miss %.3g sigma)\n", run, r.ceres_report.c_str(),
                r.condition_number, r.smoothing_velocity_m_s, int(r.physically_consistent), r.consistency_miss_sigma);
    SCOPED_TRACE("run " + std::to_string(run));
    const Eigen::VectorXd beta = r.base.project(standard_parameters(truth));
    for (int b = 0; b < r.base.rank; ++b) {
      const ParameterEstimate& e = r.base_estimates[b];
      const double err = std::abs(e.value - beta[b]);
      if (e.relative_sigma() < 0.01) {
        EXPECT_LE(err / std::abs(beta[b]), 0.02) << e.name;
      }
      if (e.relative_sigma() < 0.10) {
        ++checks_3sigma;
        within_3sigma += err <= 3 * e.sigma ? 1 : 0;
      }
    }
    for (const ParameterEstimate& e : r.friction_estimates) {
      const double rel = std::abs(e.value / friction_truth(truth, e.name) - 1);
      if (e.name == "prismatic.coulomb" || e.name == "prismatic.viscous") {
        EXPECT_LE(rel, 0.03) << e.name;
      } else if (e.name == "prismatic.mu") {
        std::printf("  prismatic.mu %.6g sigma %.3g (%+.2f %%)\n", e.value, e.sigma, 100 * (e.value / friction_truth(truth, e.name) - 1));
        if (mu_p_within_5_percent) {
          EXPECT_TRUE(e.identifiable) << e.name;
          EXPECT_LE(rel, 0.05) << e.name;
        } else {
          EXPECT_LE(std::abs(e.value - friction_truth(truth, e.name)), 3 * e.sigma) << e.name;
        }
      } else {
        // Anchors G8: within 25 % when %σ < 10 %; flagged when %σ > 30 %.
        if (e.identifiable && e.relative_sigma() < 0.10) {
          EXPECT_LE(rel, 0.25) << e.name;
        }
        if (e.relative_sigma() > 0.30) {
          EXPECT_FALSE(e.identifiable) << e.name;
        }
      }
    }
    // Held-out motion: force RMS against the noise floor, predicted by
    // compute_joint_reactions with the identified robot (what `pkm id --friction on` uses).
    const test::Data h = test::simulate(truth, held_out_traj, held_out_s, kRate, 0.01, 5000 + run);
    const Vec3<double> rms = prediction_rms(r.parameters, h.motion, h.F);
    for (int i = 0; i < 3; ++i) EXPECT_LE(rms[i] / h.sigma[i], 1.05) << "axis " << i;
    EXPECT_EQ(physical_consistency_problem(r.parameters, 200), "");
    if (std::getenv("PKM_IDENT_DUMP")) {
      const auto& P = r.parameters.platform;
      const auto& L = r.parameters.rod;
      std::printf("  platform m %.6g c (%.4g %.4g %.4g) I diag (%.4g %.4g %.4g) off (%.4g %.4g %.4g); rod m %.4g c %.4g; slider %.4g\n",
                  P.mass_kg, P.com_B_m[0], P.com_B_m[1], P.com_B_m[2], P.inertia_com_B(0, 0), P.inertia_com_B(1, 1),
                  P.inertia_com_B(2, 2), P.inertia_com_B(0, 1), P.inertia_com_B(0, 2), P.inertia_com_B(1, 2), L.mass_kg,
                  L.com_from_slider_m, r.parameters.slider_mass_kg);
    }
    runs.push_back(std::move(r));
  }
  // G4: |error| ≤ 3σ in ≥ 95 % of the (run, parameter) pairs with %σ < 10 %.
  ASSERT_GT(checks_3sigma, 0);
  EXPECT_GE(within_3sigma, 0.95 * checks_3sigma) << within_3sigma << " of " << checks_3sigma;
  // Covariance calibration: the spread over runs against the reported σ,
  // pooled over the well-excited parameters (10 runs give one ratio to ±24 %
  // alone; pooled, to a few %).
  double ratio_sum = 0;
  int pooled = 0;
  for (int b = 0; b < runs[0].base.rank; ++b) {
    if (runs[0].base_estimates[b].relative_sigma() > 0.10) continue;
    double mean = 0, sigma = 0;
    for (const auto& r : runs) {
      mean += (r.base_estimates[b].value - r.base.project(standard_parameters(truth))[b]) / kRuns;
      sigma += r.base_estimates[b].sigma / kRuns;
    }
    double var = 0;
    for (const auto& r : runs) {
      var += std::pow(r.base_estimates[b].value - r.base.project(standard_parameters(truth))[b] - mean, 2) / (kRuns - 1);
    }
    ratio_sum += var / (sigma * sigma);
    ++pooled;
  }
  const double ratio = std::sqrt(ratio_sum / pooled);
  std::printf("spread / reported sigma (pooled over %d base parameters): %.3f\n", pooled, ratio);
  EXPECT_GE(ratio, 0.67);
  EXPECT_LE(ratio, 1.5);
  ::testing::Test::RecordProperty("spread_over_sigma", std::to_string(ratio));
}

TEST(NoisyMonteCarlo, AccuracyCalibratedSigmaAndHeldOutForces) {
  const prs3::Parameters<double> truth = test::truth_robot("huang2025");
  const FourierTrajectory traj = test::excitation(truth, 3, 30, 1.0, kDuration);
  auto logs = [&](int run) {
    const test::Data d = test::simulate(truth, traj, kDuration, kRate, 0.01, 1000 + run);
    return std::vector<Experiment>{{d.motion, d.F, {}, truth.payload}};
  };
  check_noisy_runs(truth, logs, test::excitation(truth, 17, 10, 0.7, kDuration), kDuration, false);
}

// chen2021, whose μ_P one log cannot separate from the Coulomb level
// (docs/identification.md §7): each run an empty and a 30 kg log of one 4 s
// excitation; every gate of the issue including μ_P within 5 %.
TEST(NoisyMonteCarlo, TwoPayloadLogsPinTheSliderMuOnChen2021) {
  constexpr double kLog = 4.0;
  const prs3::Parameters<double> truth = test::truth_robot("chen2021");
  prs3::Parameters<double> loaded = truth;
  loaded.payload.mass_kg = 30.0;
  const FourierTrajectory traj = test::excitation(truth, 3, 30, 1.0, kLog);
  auto logs = [&](int run) {
    const test::Data d = test::simulate(truth, traj, kLog, kRate, 0.01, 2000 + run);
    const test::Data dl = test::simulate(loaded, traj, kLog, kRate, 0.01, 3000 + run);
    return std::vector<Experiment>{{d.motion, d.F, {}, truth.payload}, {dl.motion, dl.F, {}, loaded.payload}};
  };
  check_noisy_runs(truth, logs, test::excitation(truth, 17, 10, 0.7, kLog), kLog, true);
}

TEST(FilteredVelocities, PositionsOnlyLog) {
  const prs3::Parameters<double> truth = test::truth_robot("huang2025");
  std::mt19937_64 rng(7);
  const prs3::Parameters<double> guess = test::perturbed(truth, rng);
  const test::Data d = test::simulate(truth, test::excitation(truth, 3, 30, 1.0, kDuration), kDuration, kRate, 0.01, 77);
  io::CsvTable log;
  log.source = "filtered";
  log.columns = {"t", "h1", "h2", "h3", "F1", "F2", "F3"};
  for (std::size_t k = 0; k < d.motion.size(); ++k) {
    const auto& row = d.table.rows[k];
    log.rows.push_back({row[0], row[10], row[11], row[12], d.F[k][0], d.F[k][1], d.F[k][2]});
  }
  const MotionLog m = read_motion_log(log, guess, {4, 20});
  const IdentificationResult r = identify(guess, compute_task_motion(prs3::Model<double>(guess), m), m.F, {});
  for (const ParameterEstimate& e : r.friction_estimates) {
    const double rel = std::abs(e.value / friction_truth(truth, e.name) - 1);
    if (e.name == "prismatic.coulomb" || e.name == "prismatic.viscous") {
      EXPECT_LE(rel, 0.05) << e.name;
    }
    if (e.name == "prismatic.mu") {
      EXPECT_LE(rel, 0.10) << e.name;
    }
  }
  const test::Data h = test::simulate(truth, test::excitation(truth, 17, 10, 0.7, kDuration), kDuration, kRate, 0.01, 78);
  const Vec3<double> rms = prediction_rms(r.parameters, h.motion, h.F);
  for (int i = 0; i < 3; ++i) EXPECT_LE(rms[i] / h.sigma[i], 1.2) << "axis " << i;
}

TEST(DriveGain, TorqueLogsUseTheFileGainAndFlagItNotIdentifiable) {
  prs3::Parameters<double> truth = test::truth_robot("huang2025");
  truth.actuator.efficiency = 0.92;
  std::mt19937_64 rng(9);
  prs3::Parameters<double> guess = test::perturbed(truth, rng);
  const test::Data d = test::simulate(truth, test::excitation(truth, 3, 30, 1.0, kDuration), kDuration, kRate, 0.01, 91);
  const double gain = 2 * std::numbers::pi * truth.actuator.efficiency / truth.actuator.screw_lead_m;
  std::vector<Vec3<double>> tau;
  for (const Vec3<double>& F : d.F) tau.push_back(F / gain);
  const IdentificationResult r = identify(guess, d.motion, {}, tau, {});
  EXPECT_FALSE(r.efficiency.has_value());
  bool flagged = false;
  for (const std::string& s : r.not_identifiable) flagged = flagged || s.find("efficiency") != std::string::npos;
  EXPECT_TRUE(flagged);
  // τ converted with the file's gain (0.92): the forces are predicted as from F logs.
  const Vec3<double> rms = prediction_rms(r.parameters, d.motion, d.F);
  for (int i = 0; i < 3; ++i) EXPECT_LE(rms[i] / d.sigma[i], 1.05);
}


/// Two logs of one excitation, the second with a known payload, as torques
/// (F / g with the truth's gain g = 2π η / lead) or forces.
std::vector<Experiment> two_payload_logs(const prs3::Parameters<double>& truth, double payload_kg, double noise,
                                         bool torques, std::uint64_t noise_seed = 31) {
  const FourierTrajectory traj = test::excitation(truth, 3, 30, 1.0, kDuration);
  prs3::Parameters<double> loaded = truth;
  loaded.payload.mass_kg = payload_kg;
  const test::Data d[2] = {test::simulate(truth, traj, kDuration, kRate, noise, noise_seed),
                           test::simulate(loaded, traj, kDuration, kRate, noise, noise_seed + 1)};
  const double gain = 2 * std::numbers::pi * truth.actuator.efficiency / truth.actuator.screw_lead_m;
  std::vector<Experiment> logs(2);
  for (int e = 0; e < 2; ++e) {
    logs[e].motion = d[e].motion;
    const std::vector<Vec3<double>>& F = noise > 0 ? d[e].F : d[e].F_true;
    if (torques) {
      for (const Vec3<double>& f : F) logs[e].tau_Nm.push_back(f / gain);
    } else {
      logs[e].force_N = F;
    }
  }
  logs[1].payload = loaded.payload;
  return logs;
}

// A drive-gain case: the truth's screw efficiency 0.92, the guess's (±15 %
// perturbed, seeded) 0.85.
struct GainCase {
  prs3::Parameters<double> truth, guess;
};
GainCase drive_gain_case(const char* robot, std::uint64_t seed) {
  GainCase c{test::truth_robot(robot), {}};
  c.truth.actuator.efficiency = 0.92;
  std::mt19937_64 rng(seed);
  c.guess = test::perturbed(c.truth, rng);
  c.guess.actuator.efficiency = 0.85;
  return c;
}

TEST(TwoPayloads, NoiseFreeTorqueLogsGiveBackEveryParameterAndTheDriveGain) {
  const GainCase c = drive_gain_case("chen2021", 23);
  const IdentificationResult r = identify(c.guess, two_payload_logs(c.truth, 30.0, 0.0, true));
  ASSERT_TRUE(r.efficiency.has_value());
  EXPECT_TRUE(r.efficiency->identifiable);
  EXPECT_NEAR(r.efficiency->value / 0.92, 1.0, 1e-6);
  expect_exact_recovery(r, c.truth);
  EXPECT_NEAR(r.parameters.actuator.efficiency, 0.92, 1e-6);
  EXPECT_EQ(r.parameters.payload.mass_kg, c.truth.payload.mass_kg);  // the robot file's, not the second log's
}

TEST(TwoPayloads, NoisyTorqueLogsIdentifyTheDriveGainWithinItsSigma) {
  const GainCase c = drive_gain_case("huang2025", 29);
  const IdentificationResult r = identify(c.guess, two_payload_logs(c.truth, 5.0, 0.01, true));
  ASSERT_TRUE(r.efficiency.has_value());
  std::printf("efficiency %.6f sigma %.3g (truth 0.92)\n", r.efficiency->value, r.efficiency->sigma);
  EXPECT_LE(std::abs(r.efficiency->value - 0.92), 3 * r.efficiency->sigma);
  EXPECT_LE(std::abs(r.efficiency->value / 0.92 - 1), 0.005);
  for (const std::string& s : r.not_identifiable) EXPECT_EQ(s.find("efficiency"), std::string::npos) << s;
}

TEST(TwoPayloads, LogsMustMeasureTheSameQuantity) {
  const prs3::Parameters<double> truth = test::truth_robot("huang2025");
  std::vector<Experiment> logs = two_payload_logs(truth, 5.0, 0.0, false);
  logs[1].tau_Nm = logs[1].force_N;
  logs[1].force_N.clear();
  try {
    (void)identify(truth, logs);
    FAIL() << "mixed force and torque logs were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("log 2"), std::string::npos) << e.what();
  }
  logs = two_payload_logs(truth, 5.0, 0.0, false);
  logs[0].force_N.pop_back();
  EXPECT_THROW((void)identify(truth, logs), std::invalid_argument);
}


// v_ε of the slider's tanh(ḣ/v_ε): a robot file 10× off (1e-2 m/s for a
// truth of 1e-3) smears the Coulomb switch over the reversals; chosen from
// the data (the default), v_ε and every gate come back.
TEST(SmoothingVelocity, ChosenFromTheDataWhenTheRobotFileIsTenTimesOff) {
  const prs3::Parameters<double> truth = test::truth_robot("huang2025");
  std::mt19937_64 rng(41);
  prs3::Parameters<double> guess = test::perturbed(truth, rng);
  guess.friction.prismatic.smoothing_velocity_m_s = 1e-2;
  const test::Data d = test::simulate(truth, test::excitation(truth, 3, 30, 1.0, kDuration), kDuration, kRate, 0.01, 43);
  const test::Data h = test::simulate(truth, test::excitation(truth, 17, 10, 0.7, kDuration), kDuration, kRate, 0.01, 44);
  for (const SmoothingVelocitySource source : {SmoothingVelocitySource::kFromData, SmoothingVelocitySource::kFromRobotFile}) {
    const bool from_data = source == SmoothingVelocitySource::kFromData;
    SCOPED_TRACE(from_data ? "from the data" : "from the robot file");
    IdentificationOptions o;
    o.smoothing_velocity = source;
    const IdentificationResult r = identify(guess, d.motion, d.F, {}, o);
    const Vec3<double> rms = prediction_rms(r.parameters, h.motion, h.F);
    double coulomb = 0, viscous = 0;
    for (const ParameterEstimate& e : r.friction_estimates) {
      if (e.name == "prismatic.coulomb") coulomb = std::abs(e.value / truth.friction.prismatic.coulomb_N - 1);
      if (e.name == "prismatic.viscous") viscous = std::abs(e.value / truth.friction.prismatic.viscous_Ns_per_m - 1);
    }
    std::printf("%s: v_eps %.4g m/s, Coulomb %.2f %%, viscous %.2f %% off, held-out %.4f %.4f %.4f\n",
                from_data ? "data" : "file", r.smoothing_velocity_m_s, 100 * coulomb, 100 * viscous,
                rms[0] / h.sigma[0], rms[1] / h.sigma[1], rms[2] / h.sigma[2]);
    EXPECT_EQ(r.parameters.friction.prismatic.smoothing_velocity_m_s, r.smoothing_velocity_m_s);
    if (from_data) {
      EXPECT_TRUE(r.smoothing_velocity_resolved);
      EXPECT_NEAR(std::log(r.smoothing_velocity_m_s / 1e-3), 0.0, std::log(1.5));
      EXPECT_LE(coulomb, 0.03);
      EXPECT_LE(viscous, 0.03);
      for (int i = 0; i < 3; ++i) EXPECT_LE(rms[i] / h.sigma[i], 1.05) << "axis " << i;
    } else {
      // The check above can fail: the file's v_ε biases the fit.
      EXPECT_EQ(r.smoothing_velocity_m_s, 1e-2);
      EXPECT_TRUE(coulomb > 0.03 || viscous > 0.03 || (rms.array() / h.sigma.array()).maxCoeff() > 1.05);
    }
  }
}

// Physical validity (docs/identification.md §3): every identified quantity the
// robot loader constrains (core/parameter_check.hpp, prs3/parameter_check.hpp)
// is kept valid inside the fits, so what identify() returns is a robot file.
// The written text is loaded back as `pkm identify` writes it.
void expect_loads(const prs3::Parameters<double>& p) {
  try {
    (void)io::load_robot_from_string(io::robot_yaml(p), "identified.yaml");
  } catch (const io::RobotFileError& e) {
    ADD_FAILURE() << e.what();
  }
}

// A machine without a rotor (direct drive; J_m = 0): with 1 % force noise the
// free estimate of J_m (2π/P)² scatters around 0, so seeds write a negative
// rotor inertia (before the bounds: seeds 1–3 of 4, −5.7e-10, −7.7e-10,
// −4.9e-10 kg·m², each a file the loader rejects). Bounded at 0 in stage 2 and in the consistent fit: ≥ 0, the file
// loads, and the held-out forces are as good as before.
TEST(PhysicalValidity, ZeroRotorInertiaWithNoiseStaysNonNegativeAndTheFileLoads) {
  prs3::Parameters<double> truth = test::truth_robot("huang2025");
  truth.actuator.rotor_inertia_kgm2 = 0;
  const FourierTrajectory traj = test::excitation(truth, 3, 30, 1.0, kDuration);
  const test::Data h = test::simulate(truth, test::excitation(truth, 17, 10, 0.7, kDuration), kDuration, kRate, 0.01, 70);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const prs3::Parameters<double> guess = test::perturbed(truth, rng);
    const test::Data d = test::simulate(truth, traj, kDuration, kRate, 0.01, 60 + seed);
    const IdentificationResult r = identify(guess, d.motion, d.F, {});
    std::printf("seed %d: rotor inertia %.6g kg m^2, %d iterations, %.2f s\n", int(seed),
                r.parameters.actuator.rotor_inertia_kgm2, r.ceres_iterations, r.total_seconds);
    EXPECT_TRUE(r.converged) << r.ceres_report;
    EXPECT_GE(r.parameters.actuator.rotor_inertia_kgm2, 0.0);
    expect_loads(r.parameters);
    const Vec3<double> rms = prediction_rms(r.parameters, h.motion, h.F);
    for (int i = 0; i < 3; ++i) EXPECT_LE(rms[i] / h.sigma[i], 1.05) << "axis " << i;
  }
}

// A screw of efficiency 1 (the loader's upper end, (0, 1]): the drive gain
// from two payload logs scatters around it, so a free η = exp(η_g) comes out
// above 1 about half the time (before the bound: 1.00038 on seed 1 and
// 1.00061 on seed 3, σ 0.0005). Bounded
// (η_g ≤ 0): ≤ 1, within 0.5 % of the truth, and the file loads.
TEST(PhysicalValidity, ScrewEfficiencyOfOneStaysAtMostOneAndTheFileLoads) {
  GainCase c = drive_gain_case("huang2025", 29);
  c.truth.actuator.efficiency = 1.0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const IdentificationResult r = identify(c.guess, two_payload_logs(c.truth, 5.0, 0.01, true, 10 * seed));
    ASSERT_TRUE(r.efficiency.has_value());
    std::printf("seed %d: efficiency %.6f sigma %.3g, %d iterations, %.2f s\n", int(seed), r.efficiency->value,
                r.efficiency->sigma, r.ceres_iterations, r.total_seconds);
    EXPECT_TRUE(r.converged) << r.ceres_report;
    EXPECT_LE(r.parameters.actuator.efficiency, 1.0);
    EXPECT_GE(r.parameters.actuator.efficiency, 0.995);
    expect_loads(r.parameters);
  }
}

// The slider's static level without a Stribeck peak (mu_static = mu, what the
// loader allows at the limit, coulomb_viscous_static): free, μ_s and μ
// scatter independently and μ_s < μ is a file the loader rejects. μ_s = μ +
// exp(η), the excess over μ, keeps μ_s ≥ μ by construction.
TEST(PhysicalValidity, StaticFrictionLevelStaysAtLeastTheCoulombLevelAndTheFileLoads) {
  prs3::Parameters<double> truth = test::truth_robot("huang2025");
  truth.friction.prismatic.law = FrictionLaw::kCoulombViscousStatic;
  truth.friction.prismatic.mu_static = truth.friction.prismatic.mu;
  truth.friction.prismatic.stribeck_velocity_m_s = 0.01;
  const FourierTrajectory traj = test::excitation(truth, 3, 30, 1.0, kDuration);
  IdentificationOptions o;
  o.friction = FrictionModel::kStatic;
  const test::Data h = test::simulate(truth, test::excitation(truth, 17, 10, 0.7, kDuration), kDuration, kRate, 0.01, 90);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    prs3::Parameters<double> guess = test::perturbed(truth, rng);
    guess.friction.prismatic.mu_static = 1.2 * guess.friction.prismatic.mu;
    const test::Data d = test::simulate(truth, traj, kDuration, kRate, 0.01, 80 + seed);
    const IdentificationResult r = identify(guess, d.motion, d.F, {}, o);
    const JointFriction<double>& f = r.parameters.friction.prismatic;
    std::printf("seed %d: mu %.6g mu_static %.6g, %d iterations, %.2f s\n", int(seed), f.mu, f.mu_static,
                r.ceres_iterations, r.total_seconds);
    for (const std::string& why : r.not_identifiable) {
      if (why.find("mu_static") != std::string::npos) std::printf("  %s\n", why.c_str());
    }
    EXPECT_EQ(f.law, FrictionLaw::kCoulombViscousStatic);
    EXPECT_GE(f.mu_static, f.mu);
    expect_loads(r.parameters);
    const Vec3<double> rms = prediction_rms(r.parameters, h.motion, h.F);
    for (int i = 0; i < 3; ++i) EXPECT_LE(rms[i] / h.sigma[i], 1.05) << "axis " << i;
  }
}

}  // namespace
}  // namespace pkm::ident
