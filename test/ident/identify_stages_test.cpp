// Each stage of identify() alone (identify_stages.hpp), on simulated data with
// known truth (1 kHz, compute_joint_reactions, guesses within ±15 %).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "ident_fixtures.hpp"
#include "pkm/ident/identify.hpp"
#include "pkm/ident/identify_stages.hpp"

namespace pkm::ident {
namespace {

constexpr double kDuration = 2.0;  // s per log
constexpr double kRate = 1000.0;

/// The robot of ident_fixtures.hpp with slider Coulomb + viscous friction
/// only: the model stage 1 fits is then the data's exactly.
prs3::Parameters<double> slider_friction_only(prs3::Parameters<double> p) {
  p.friction.prismatic.mu = 0;
  p.friction.revolute.law = FrictionLaw::kNone;
  p.friction.spherical.law = FrictionLaw::kNone;
  return p;
}

/// Options whose stage-1 model is that robot's friction: slider Coulomb +
/// viscous, the robot file's v_ε (the truth's).
IdentificationOptions slider_friction_options() {
  IdentificationOptions o;
  o.friction = FrictionModel::kViscous;
  o.smoothing_velocity = SmoothingVelocitySource::kFromRobotFile;
  return o;
}

const FourierTrajectory& huang2025_excitation() {
  static const FourierTrajectory traj = test::excitation(test::truth_robot("huang2025"), 3, 30, 1.0, kDuration);
  return traj;
}

/// A ±15 % guess (seeded) of `truth` and its simulated log with noise σ_j =
/// `noise` × RMS(F_j) (seed 11: the same draws at every noise level).
struct Case {
  prs3::Parameters<double> truth, guess;
  test::Data log;
};
Case simulated_case(const prs3::Parameters<double>& truth, double noise) {
  std::mt19937_64 rng(21);
  Case c{truth, test::perturbed(truth, rng), {}};
  c.log = test::simulate(truth, huang2025_excitation(), kDuration, kRate, noise, 11);
  return c;
}

std::vector<Experiment> one_log(const Case& c, bool noise_free) {
  return {{c.log.motion, noise_free ? c.log.F_true : c.log.F, {}, c.truth.payload}};
}

/// β of the truth relative to the larger of itself and 1e-3 of the largest β.
double relative_base_error(const BaseParameters& base, const Eigen::VectorXd& beta_hat,
                           const prs3::Parameters<double>& truth, int b) {
  const Eigen::VectorXd beta = base.project(standard_parameters(truth));
  const double scale = std::max(std::abs(beta[b]), 1e-3 * beta.cwiseAbs().maxCoeff());
  return std::abs(beta_hat[b] - beta[b]) / scale;
}

/// Runs `call` and returns the message of the std::invalid_argument it
/// throws (empty, and a failure, when it throws nothing).
std::string invalid_argument_message(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

// ---- prepare_data ------------------------------------------------------------------

// Two logs of one motion, the second with a 5 kg payload: the samples one after
// another, each regressor with its own log's payload. The frictionless drive
// forces of the regressor at the truth's π match the Newton–Euler reactions
// of the robot carrying that log's payload.
TEST(PrepareData, StacksTheLogsWithEachLogsPayload) {
  const prs3::Parameters<double> truth = test::truth_robot("huang2025");
  const test::Data d = test::simulate(truth, huang2025_excitation(), 0.5, kRate, 0.01, 5);
  prs3::Parameters<double> loaded = truth;
  loaded.payload.mass_kg = 5.0;
  std::vector<Vec3<double>> F2(d.F.size(), Vec3<double>(1, 2, 3));
  const IdentificationData data =
      prepare_data(truth, {{d.motion, d.F, {}, truth.payload}, {d.motion, F2, {}, loaded.payload}});
  const std::size_t n = d.motion.size();
  ASSERT_EQ(data.regressors.size(), 2 * n);
  ASSERT_EQ(data.measured.size(), 2 * n);
  EXPECT_EQ(data.logs, 2);
  EXPECT_FALSE(data.torque);
  EXPECT_TRUE(data.payloads_differ);
  EXPECT_EQ(data.measured[0], d.F[0]);
  EXPECT_EQ(data.measured[n - 1], d.F[n - 1]);
  EXPECT_EQ(data.measured[n], F2[0]);
  const Eigen::Matrix<double, kStandardCount, 1> pi = standard_parameters(truth);
  prs3::DynamicsData<double> dynamics;
  prs3::JointReactions<double> reactions;
  prs3::ReactionOptions frictionless;
  frictionless.friction = false;
  for (const std::size_t s : {std::size_t{0}, n / 2, n + 7, 2 * n - 1}) {
    const prs3::Model<double> model(s < n ? truth : loaded);
    const TaskSample& x = d.motion[s % n];
    ASSERT_EQ(prs3::compute_joint_reactions(model, x.q, x.qd, x.qdd, prs3::PlatformWrench<double>{}, frictionless,
                                            dynamics, reactions),
              KinematicsStatus::kOk);
    const SampleRegressor& g = data.regressors[s];
    const Vec3<double> F = g.rows.block<3, kStandardCount>(kRowF, 0) * pi + g.rows.block<3, 1>(kRowF, kStandardCount);
    EXPECT_LE((F - reactions.F_N).cwiseAbs().maxCoeff(), 1e-9 * reactions.F_N.cwiseAbs().maxCoeff()) << "sample " << s;
  }
}

// A guess whose platform violates the triangle inequality (Izz > Ixx + Iyy)
// comes out of the data stage physically consistent.
TEST(PrepareData, MakesTheGuessPhysicallyConsistent) {
  prs3::Parameters<double> robot = test::truth_robot("huang2025");
  Mat3<double>& I = robot.platform.inertia_com_B;
  I(2, 2) = 1.5 * (I(0, 0) + I(1, 1));
  ASSERT_NE(physical_consistency_problem(robot, 0), "");
  const test::Data d = test::simulate(robot, huang2025_excitation(), 0.05, kRate, 0.0, 0);
  const IdentificationData data = prepare_data(robot, {{d.motion, d.F_true, {}, robot.payload}});
  EXPECT_EQ(physical_consistency_problem(data.guess, 0), "");
  EXPECT_EQ(data.robot.platform.inertia_com_B, I);  // the robot file as given
}

TEST(PrepareData, RejectsMalformedInputWithAClearMessage) {
  const prs3::Parameters<double> robot = test::truth_robot("huang2025");
  const test::Data d = test::simulate(robot, huang2025_excitation(), 0.05, kRate, 0.0, 0);  // 51 samples
  const Experiment good{d.motion, d.F_true, {}, robot.payload};
  auto message = [&](const prs3::Parameters<double>& r, const std::vector<Experiment>& logs) {
    return invalid_argument_message([&] { (void)prepare_data(r, logs); });
  };
  EXPECT_EQ(message(robot, {}), "identify: no log given");

  Experiment short_forces = good;
  short_forces.force_N.pop_back();
  EXPECT_EQ(message(robot, {short_forces}), "identify: 51 samples but 50 force (or torque) triples");

  Experiment torques = good;
  torques.tau_Nm = torques.force_N;
  torques.force_N.clear();
  EXPECT_EQ(message(robot, {good, torques}),
            "identify: log 2: has torques where log 1 has forces: every log must measure the same quantity");

  for (const double mass : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Experiment bad_payload = good;
    bad_payload.payload.mass_kg = mass;
    EXPECT_EQ(message(robot, {good, bad_payload}), "identify: log 2: payload mass must be finite and >= 0 kg") << mass;
  }

  Experiment few = good;
  few.motion.resize(19);
  few.force_N.resize(19);
  EXPECT_EQ(message(robot, {few}), "identify: need ≥ 20 samples with one force (or torque) triple each, got 19");

  prs3::Parameters<double> massless_rod = robot;
  massless_rod.rod.mass_kg = 0;
  EXPECT_EQ(message(massless_rod, {good}),
            "identify: the initial platform, rod and slider masses and the rod COM distance must be > 0");
}

TEST(PrepareData, NamesTheLogAndSampleAtAnUnreachablePose) {
  const prs3::Parameters<double> robot = test::truth_robot("huang2025");
  const test::Data d = test::simulate(robot, huang2025_excitation(), 0.05, kRate, 0.0, 0);
  Experiment unreachable{d.motion, d.F_true, {}, robot.payload};
  unreachable.motion[3].q = Vec3<double>(unreachable.motion[3].q[0], 1.5, 1.5);  // tilted 86° about x and y
  try {
    (void)prepare_data(robot, {{d.motion, d.F_true, {}, robot.payload}, unreachable});
    FAIL() << "an unreachable pose was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "identify: log 2: sample 3 is at a singular or unreachable pose");
  }
}

// ---- estimate_base_parameters --------------------------------------------------------

// Noise-free data whose friction is the stage-1 model's (slider Coulomb +
// viscous): the linear WLS gives every base parameter and both coefficients
// back to round-off.
TEST(EstimateBaseParameters, NoiseFreeSliderFrictionDataGiveTheBaseParametersExactly) {
  const Case c = simulated_case(slider_friction_only(test::truth_robot("huang2025")), 0.0);
  const IdentificationOptions o = slider_friction_options();
  const IdentificationData data = prepare_data(c.guess, one_log(c, true), o);
  const LinearEstimate linear = estimate_base_parameters(data, o);
  ASSERT_EQ(linear.base.rank, 13);
  ASSERT_EQ(linear.friction_columns, (std::vector<int>{0, 1}));
  ASSERT_EQ(linear.solution.size(), 15);
  for (int b = 0; b < linear.base.rank; ++b) {
    EXPECT_LE(relative_base_error(linear.base, linear.solution, c.truth, b), 1e-9) << linear.base.names[b];
  }
  EXPECT_NEAR(linear.solution[13] / c.truth.friction.prismatic.coulomb_N, 1.0, 1e-9);
  EXPECT_NEAR(linear.solution[14] / c.truth.friction.prismatic.viscous_Ns_per_m, 1.0, 1e-9);
  EXPECT_LT(linear.noise_sigma_N.maxCoeff(), 1e-8);
  EXPECT_EQ(linear.friction_held, (std::array<bool, kFrictionCount>{}));
}

// The same model with 1 % force noise: σ_j of the residual is the injected σ_j
// (2000 samples: to ~2 %), and the truth lies within 4σ of every β̂.
TEST(EstimateBaseParameters, NoiseSigmaIsTheInjectedNoise) {
  const Case c = simulated_case(slider_friction_only(test::truth_robot("huang2025")), 0.01);
  const IdentificationOptions o = slider_friction_options();
  const IdentificationData data = prepare_data(c.guess, one_log(c, false), o);
  const LinearEstimate linear = estimate_base_parameters(data, o);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(linear.noise_sigma_N[i] / c.log.sigma[i], 1.0, 0.05) << "axis " << i;
  const Eigen::VectorXd beta = linear.base.project(standard_parameters(c.truth));
  for (int b = 0; b < linear.base.rank; ++b) {
    EXPECT_LE(std::abs(linear.solution[b] - beta[b]), 4 * std::sqrt(linear.covariance(b, b))) << linear.base.names[b];
  }
}

// ---- fit_full_model ------------------------------------------------------------------

// Noise-free data with load-dependent friction at P, R and S: stage 1's
// constant-load model misses it; the full model gives every coefficient and
// base parameter back.
TEST(FitFullModel, RecoversTheLoadDependentFrictionStageOneOnlyApproximates) {
  const Case c = simulated_case(test::truth_robot("huang2025"), 0.0);
  const IdentificationData data = prepare_data(c.guess, one_log(c, true));
  const LinearEstimate linear = estimate_base_parameters(data);
  const FullModelFit fit = fit_full_model(data, linear);
  const std::array<double, kFrictionCount> truth = {c.truth.friction.prismatic.coulomb_N,
                                                    c.truth.friction.prismatic.viscous_Ns_per_m,
                                                    c.truth.friction.prismatic.mu,
                                                    0.0,
                                                    c.truth.friction.revolute.mu,
                                                    c.truth.friction.spherical.mu,
                                                    c.truth.friction.prismatic.smoothing_velocity_m_s};
  EXPECT_GT(std::abs(linear.friction_start[2] / truth[2] - 1), 1e-4);  // μ_P at the guess's loads
  EXPECT_TRUE(fit.converged) << fit.report;
  for (int k = 0; k < kFrictionCount; ++k) {
    if (!linear.friction_identified[static_cast<std::size_t>(k)]) continue;
    EXPECT_NEAR(fit.friction[static_cast<std::size_t>(k)] / truth[static_cast<std::size_t>(k)], 1.0, 1e-6)
        << kFrictionNames[k];
  }
  for (int b = 0; b < linear.base.rank; ++b) {
    EXPECT_LE(relative_base_error(linear.base, fit.beta, c.truth, b), 1e-6) << linear.base.names[b];
  }
  // σ_j re-estimated after the first solve: the misfit left is a small part of stage 1's.
  EXPECT_LT(fit.noise_sigma_N.maxCoeff(), 1e-2 * linear.noise_sigma_N.minCoeff());
}

// Without options.nonlinear the stage is stage 1's start, unsolved.
TEST(FitFullModel, WithoutNonlinearIsStageOnesStart) {
  const Case c = simulated_case(test::truth_robot("huang2025"), 0.01);
  IdentificationOptions o;
  o.nonlinear = false;
  const IdentificationData data = prepare_data(c.guess, one_log(c, false), o);
  const LinearEstimate linear = estimate_base_parameters(data, o);
  const FullModelFit fit = fit_full_model(data, linear, o);
  EXPECT_EQ(fit.pi, linear.pi_start);
  EXPECT_EQ(fit.iterations, 0);
  EXPECT_EQ(fit.report, "");
  EXPECT_EQ(fit.noise_sigma_N, linear.noise_sigma_N);
  for (int k = 0; k < kFrictionCount; ++k) {
    if (!linear.friction_identified[static_cast<std::size_t>(k)]) continue;
    EXPECT_NEAR(fit.friction[static_cast<std::size_t>(k)] / linear.friction_start[static_cast<std::size_t>(k)], 1.0,
                1e-14);
  }
}

// ---- estimate_covariance -------------------------------------------------------------

struct CovarianceRun {
  LinearEstimate linear;
  FullModelFit fit;
  CovarianceEstimate covariance;
};
CovarianceRun covariance_at_noise(double noise, const IdentificationOptions& o) {
  const Case c = simulated_case(slider_friction_only(test::truth_robot("huang2025")), noise);
  const IdentificationData data = prepare_data(c.guess, one_log(c, false), o);
  CovarianceRun run{estimate_base_parameters(data, o), {}, {}};
  run.fit = fit_full_model(data, run.linear, o);
  run.covariance = estimate_covariance(data, run.linear, run.fit, o);
  return run;
}

// The same noise draws at 0.5 % and 1 %: every σ_β doubles. On a model linear
// in its unknowns the full-model covariance of β is stage 1's WLS covariance
// (two independent computations: Ceres' DENSE_SVD in π, Eigen's LDLT in β).
TEST(EstimateCovariance, SigmaScalesWithTheNoiseLevel) {
  const IdentificationOptions o = slider_friction_options();
  const CovarianceRun low = covariance_at_noise(0.005, o), high = covariance_at_noise(0.01, o);
  ASSERT_TRUE(low.covariance.available);
  ASSERT_TRUE(high.covariance.available);
  const int r = low.linear.base.rank;
  ASSERT_EQ(high.covariance.base.rows(), r);
  for (int b = 0; b < r; ++b) {
    const double s_low = std::sqrt(low.covariance.base(b, b)), s_high = std::sqrt(high.covariance.base(b, b));
    EXPECT_NEAR(s_high / s_low, 2.0, 1e-3) << low.linear.base.names[b];
    EXPECT_NEAR(s_high / std::sqrt(high.linear.covariance(b, b)), 1.0, 1e-3) << low.linear.base.names[b];
  }
  EXPECT_LE((high.covariance.base - high.covariance.base.transpose()).cwiseAbs().maxCoeff(),
            1e-12 * high.covariance.base.cwiseAbs().maxCoeff());
}

TEST(EstimateCovariance, NotAvailableWhenNotAsked) {
  IdentificationOptions o = slider_friction_options();
  o.covariance = false;
  const CovarianceRun run = covariance_at_noise(0.01, o);
  EXPECT_FALSE(run.covariance.available);
  EXPECT_EQ(run.covariance.base.cwiseAbs().maxCoeff(), 0.0);
}

// ---- fit_consistent_bodies -----------------------------------------------------------

// Stage 2's π made inconsistent along a direction the forces cannot see (the
// rod's roll moment, no column in K): the consistent bodies pass
// physically_consistent and still reproduce β̂ (within 1.5 σ).
TEST(FitConsistentBodies, InconsistentStageTwoPiComesOutConsistentWithTheSameBeta) {
  const IdentificationOptions o = slider_friction_options();
  const Case c = simulated_case(slider_friction_only(test::truth_robot("huang2025")), 0.01);
  const IdentificationData data = prepare_data(c.guess, one_log(c, false), o);
  const LinearEstimate linear = estimate_base_parameters(data, o);
  FullModelFit fit = fit_full_model(data, linear, o);
  const CovarianceEstimate covariance = estimate_covariance(data, linear, fit, o);
  constexpr int kRodIxx = kRodOffset + 2;
  ASSERT_EQ(linear.base.K.col(kRodIxx).cwiseAbs().maxCoeff(), 0.0);
  fit.pi[kRodIxx] = -1.0;
  prs3::Parameters<double> inconsistent = data.guess;
  apply_standard_parameters(fit.pi.data(), inconsistent);
  ASSERT_NE(physical_consistency_problem(inconsistent, 0), "");

  const ConsistentBodies bodies = fit_consistent_bodies(data, linear, fit, covariance);
  ASSERT_TRUE(bodies.physically_consistent);
  prs3::Parameters<double> robot = data.guess;
  apply_standard_parameters(bodies.pi.data(), robot);
  EXPECT_TRUE(physically_consistent(robot, 200)) << physical_consistency_problem(robot, 200);
  const Eigen::VectorXd beta = linear.base.project(bodies.pi);
  double miss = 0;
  for (int b = 0; b < linear.base.rank; ++b) {
    miss = std::max(miss, std::abs(beta[b] - fit.beta[b]) / std::sqrt(covariance.base(b, b)));
  }
  EXPECT_LT(miss, 1.5);
  EXPECT_NEAR(bodies.miss_sigma, miss, 1e-6 * std::max(miss, 1.0));
  EXPECT_GE(robot.rod.com_from_slider_m, 0.0);
  EXPECT_LE(robot.rod.com_from_slider_m, robot.rod_length_m);
}

// ---- make_report ---------------------------------------------------------------------

/// a and b the same number, or both NaN.
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

void expect_same_estimate(const ParameterEstimate& a, const ParameterEstimate& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.initial, b.initial) << a.name;
  EXPECT_TRUE(same(a.stage1, b.stage1)) << a.name << ": " << a.stage1 << " vs " << b.stage1;
  EXPECT_EQ(a.value, b.value) << a.name;
  EXPECT_TRUE(same(a.sigma, b.sigma)) << a.name << ": " << a.sigma << " vs " << b.sigma;
  EXPECT_EQ(a.identifiable, b.identifiable) << a.name;
}

// The report of the stages run one by one is identify()'s, and its RMS
// residual is that of stage 2's robot through compute_joint_reactions (the
// independent force model of `pkm id --friction on`).
TEST(MakeReport, TheChainOfStagesIsIdentify) {
  const Case c = simulated_case(test::truth_robot("huang2025"), 0.01);
  const std::vector<Experiment> logs = one_log(c, false);
  const IdentificationOptions o;
  const IdentificationData data = prepare_data(c.guess, logs, o);
  const LinearEstimate linear = estimate_base_parameters(data, o);
  const FullModelFit fit = fit_full_model(data, linear, o);
  const CovarianceEstimate covariance = estimate_covariance(data, linear, fit, o);
  const ConsistentBodies bodies = fit_consistent_bodies(data, linear, fit, covariance);
  const IdentificationResult report = make_report(data, linear, fit, covariance, bodies, o);
  const IdentificationResult whole = identify(c.guess, logs, o);

  EXPECT_EQ(standard_parameters(report.parameters), standard_parameters(whole.parameters));
  EXPECT_EQ(standard_parameters(report.parameters), bodies.pi);
  ASSERT_EQ(report.base_estimates.size(), whole.base_estimates.size());
  for (std::size_t b = 0; b < report.base_estimates.size(); ++b) {
    expect_same_estimate(report.base_estimates[b], whole.base_estimates[b]);
    EXPECT_EQ(report.base_estimates[b].value, fit.beta[static_cast<Eigen::Index>(b)]);
  }
  ASSERT_EQ(report.friction_estimates.size(), whole.friction_estimates.size());
  for (std::size_t k = 0; k < report.friction_estimates.size(); ++k) {
    expect_same_estimate(report.friction_estimates[k], whole.friction_estimates[k]);
  }
  EXPECT_EQ(report.not_identifiable, whole.not_identifiable);
  EXPECT_EQ(report.base_covariance, whole.base_covariance);
  EXPECT_EQ(report.noise_sigma_N, whole.noise_sigma_N);
  EXPECT_EQ(report.rms_residual_N, whole.rms_residual_N);
  EXPECT_EQ(report.smoothing_velocity_m_s, whole.smoothing_velocity_m_s);
  EXPECT_EQ(report.consistency_miss_sigma, whole.consistency_miss_sigma);
  EXPECT_EQ(report.ceres_report, whole.ceres_report);
  EXPECT_EQ(report.ceres_iterations, whole.ceres_iterations);
  EXPECT_EQ(report.samples, whole.samples);
  EXPECT_TRUE(report.physically_consistent);
  EXPECT_EQ(report.total_seconds, 0.0);

  prs3::Parameters<double> stage2 = data.guess;
  apply_standard_parameters(fit.pi.data(), stage2);
  stage2.friction = report.parameters.friction;
  const Vec3<double> rms = prediction_rms(stage2, c.log.motion, c.log.F);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(report.rms_residual_N[i] / rms[i], 1.0, 1e-6) << "axis " << i;
}

// Stage 1 alone: its estimates and σ, no friction estimates (they are stage 2's).
TEST(MakeReport, WithoutNonlinearReportsStageOne) {
  const Case c = simulated_case(test::truth_robot("huang2025"), 0.01);
  IdentificationOptions o;
  o.nonlinear = false;
  const IdentificationData data = prepare_data(c.guess, one_log(c, false), o);
  const LinearEstimate linear = estimate_base_parameters(data, o);
  const FullModelFit fit = fit_full_model(data, linear, o);
  const CovarianceEstimate covariance = estimate_covariance(data, linear, fit, o);
  const IdentificationResult report =
      make_report(data, linear, fit, covariance, fit_consistent_bodies(data, linear, fit, covariance), o);
  ASSERT_EQ(static_cast<int>(report.base_estimates.size()), linear.base.rank);
  for (int b = 0; b < linear.base.rank; ++b) {
    EXPECT_EQ(report.base_estimates[b].value, linear.solution[b]);
    EXPECT_EQ(report.base_estimates[b].sigma, std::sqrt(linear.covariance(b, b)));
  }
  EXPECT_TRUE(report.friction_estimates.empty());
  EXPECT_FALSE(report.efficiency.has_value());
  EXPECT_EQ(report.ceres_iterations, 0);
  EXPECT_EQ(report.noise_sigma_N, linear.noise_sigma_N);
}

}  // namespace
}  // namespace pkm::ident
