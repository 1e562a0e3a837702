#pragma once
/// \file identify_stages.hpp
/// The stages of pkm::ident::identify() (identify.hpp), one function each, in
/// the order identify() runs them (docs/identification.md §3, §7):
///
///   prepare_data → estimate_base_parameters → fit_full_model →
///   estimate_covariance → fit_consistent_bodies → make_report
///
/// Each stage takes what the stages before it returned, so a caller can run
/// them one by one, look at what passes between them, or run one again with
/// other options; identify() is exactly this chain, and the chain gives
/// identify()'s results to the last bit. The friction coefficients have no
/// stage of their own: stage 2 fits them together with π and the drive gain.
/// Setup-time code: allocates and throws.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pkm/core/types.hpp"
#include "pkm/ident/base_parameters.hpp"
#include "pkm/ident/identify.hpp"
#include "pkm/ident/inertial_parameters.hpp"
#include "pkm/ident/regressor.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::ident {

/// What the estimator works on (prepare_data): the robot file, the initial
/// guess every stage starts from, and the samples of every log one after
/// another (docs/identification.md §7).
struct IdentificationData {
  /// The robot file as given: geometry, friction laws, payload; the point the
  /// regressors and the base parameters are expanded at.
  prs3::Parameters<double> robot;
  /// `robot` with each body's inertia about its COM moved onto the physically
  /// consistent set (the log-Cholesky fit needs a consistent start); the
  /// identified robot is this with the identified values.
  prs3::Parameters<double> guess;
  /// One per sample, each with its log's payload in the constant column.
  std::vector<SampleRegressor> regressors;
  std::vector<Vec3<double>> measured;  ///< F (N), or τ (N·m) when `torque`, one per sample
  bool torque{false};                  ///< the logs measure τ, not F
  bool payloads_differ{false};         ///< some log carried another payload than the first
  int logs{0};                         ///< how many experiments
  double seconds{0};                   ///< wall time of prepare_data
};

/// Stage 1, linear IDIM-WLS on the base parameters with constant slider
/// friction columns (docs/identification.md §2–§3), and the start it gives
/// stage 2.
struct LinearEstimate {
  BaseParameters base;  ///< β = K π, from the regressor of the robot file's geometry
  /// friction_structure() of the guess for options.friction; with
  /// SmoothingVelocitySource::kFromData the slider's v_ε is the one chosen
  /// from the data.
  prs3::FrictionParameters<double> friction_structure;
  /// The coefficients options.friction identifies (kFrictionNames order).
  std::array<bool, kFrictionCount> friction_identified{};
  /// The kFrictionNames index of each stage-1 friction column, in column order.
  std::vector<int> friction_columns;
  /// τ logs with different payloads and options.identify_drive_gain (one
  /// payload cannot tell the drive gain from the platform, §3).
  bool drive_gain_identifiable{false};
  /// x̂ of y ≈ W x: β (base.rank), the friction columns' coefficients, then
  /// (2π/lead) η when drive_gain_identifiable.
  Eigen::VectorXd solution;
  Eigen::MatrixXd covariance;  ///< of `solution`: (Wᵀ Σ⁻¹ W)⁻¹, Σ = diag(σ_j²)
  /// Per-axis σ_j² = ‖ρ_j‖²/(N − p/3) of the OLS residual ρ (Gautier & Poignet 2001).
  Vec3<double> noise_sigma_N{Vec3<double>::Zero()};
  double condition_number{0};  ///< of the column-scaled regressor W
  /// kFromData: the residual's minimum over v_ε lay inside the searched 1e-5–1e-1 m/s.
  bool smoothing_velocity_resolved{false};
  /// Stage 2's start: the guess's π moved the least (relative units) onto β̂.
  Eigen::Matrix<double, kStandardCount, 1> pi_start{Eigen::Matrix<double, kStandardCount, 1>::Zero()};
  /// Stage 2's start: the positive stage-1 coefficients, the others the structure's.
  std::array<double, kFrictionCount> friction_start{};
  double efficiency_start{0};  ///< stage 1's screw efficiency (the guess's when not identified)
  /// Coefficients stage 1 cannot pin (σ/value > 30 % or value ≤ 0): stage 2
  /// holds them at the robot file's value.
  std::array<bool, kFrictionCount> friction_held{};
  /// What stage 1 found not identifiable, with the reason, in report order:
  /// an unresolved v_ε, π entries without effect or regrouped, held coefficients.
  std::vector<std::string> not_identifiable;
  double seconds{0};  ///< wall time of estimate_base_parameters
};

/// Stage 2, Ceres Levenberg–Marquardt on the full model with load-dependent
/// friction (docs/identification.md §3). Log coordinates are kept next to the
/// values: estimate_covariance linearises at exactly this point.
struct FullModelFit {
  Eigen::Matrix<double, kStandardCount, 1> pi{Eigen::Matrix<double, kStandardCount, 1>::Zero()};  ///< π̂
  Eigen::VectorXd beta;  ///< β̂ = K π̂
  /// η of each coefficient (a free one is exp(η); with the slider's
  /// coulomb_viscous_static law μ_s = μ + exp(η₃), docs/identification.md §3),
  /// then η_g of the efficiency exp(η_g).
  std::array<double, kFrictionCount> friction_log{};
  double efficiency_log{0};
  std::array<double, kFrictionCount> friction{};  ///< the coefficients (kFrictionNames order)
  double efficiency{0};                           ///< the screw efficiency η
  std::array<bool, kFrictionCount> friction_free{};     ///< fitted in the last solve
  /// The value of each coefficient not free (μ_s: the excess μ_s − μ under the static law).
  std::array<double, kFrictionCount> friction_fixed{};
  /// Identified by options.friction but held (by stage 1 or here).
  std::array<bool, kFrictionCount> friction_dropped{};
  Vec3<double> residual_weight{1, 1, 1};  ///< 1/σ_j the residuals were divided by
  /// σ_j re-estimated from the full model's residuals (stage 1's without options.nonlinear).
  Vec3<double> noise_sigma_N{Vec3<double>::Zero()};
  /// c_b of the rod-COM bound h_x = c_b m when the free fit left the rod.
  std::optional<double> rod_com_bound_m;
  /// The free fit gave a negative reflected rotor mass: held at the bound 0
  /// (docs/identification.md §3, Physical validity).
  bool rotor_at_bound{false};
  /// The free fit gave an efficiency above 1: held at the bound 1.
  bool efficiency_at_bound{false};
  int iterations{0};   ///< LM iterations over every solve
  std::string report;  ///< Ceres' brief report of the last solve
  bool converged{false};
  /// Coefficients held here and an active rod-COM bound, with the reason.
  std::vector<std::string> not_identifiable;
  double seconds{0};  ///< wall time of fit_full_model
};

/// σ of stage 2's estimates (docs/identification.md §3).
struct CovarianceEstimate {
  /// ceres::Covariance gave the covariance (false: the full model's σ are
  /// NaN); true without options.nonlinear (stage 1's covariance).
  bool available{false};
  /// Covariance of (π, η of kFrictionNames, η_g), kStandardCount +
  /// kFrictionCount + 1 square; zero when not available, empty without
  /// options.nonlinear.
  Eigen::MatrixXd full;
  /// Cov_β = K C_π Kᵀ (rank × rank); stage 1's without options.nonlinear.
  Eigen::MatrixXd base;
  double seconds{0};  ///< wall time of estimate_covariance
};

/// The log-Cholesky fit of the bodies to β̂ (docs/identification.md §3,
/// Physical consistency).
struct ConsistentBodies {
  /// Every body's pseudo-inertia ≻ 0; stage 2's π̂ when the guess has no
  /// log-Cholesky coordinates (physically_consistent false).
  Eigen::Matrix<double, kStandardCount, 1> pi{Eigen::Matrix<double, kStandardCount, 1>::Zero()};
  bool physically_consistent{false};
  double miss_sigma{0};  ///< max |K π − β̂|/σ_β (0 when not fitted)
};

/// The data stage (docs/identification.md §1, §7): checks the robot file's
/// initial guess (platform, rod and slider masses and the rod COM distance
/// > 0) and the experiments (at least one; all F or all τ; one triple per
/// sample; payload mass finite and ≥ 0; ≥ 20 samples in all), makes the guess
/// physically consistent, and computes every sample's regressor with its
/// log's payload (options.num_threads threads). Throws std::invalid_argument
/// naming the log and what is wrong, std::runtime_error for a sample at a
/// singular or unreachable pose (messages start "identify:").
[[nodiscard]] IdentificationData prepare_data(const prs3::Parameters<double>& robot,
                                              const std::vector<Experiment>& experiments,
                                              const IdentificationOptions& options = {});

/// Stage 1 (docs/identification.md §2–§3): the base parameters of the robot
/// file (options.base), the linear system y ≈ W x with columns β, slider
/// Coulomb tanh(ḣ/v_ε), viscous ḣ, μ_P |f_P(π_guess)| tanh(ḣ/v_ε) (as
/// options.friction asks) and −τ for the drive gain; with
/// SmoothingVelocitySource::kFromData v_ε chosen by the OLS residual; σ_j from
/// OLS, then WLS. Also what stage 2 starts from and holds.
[[nodiscard]] LinearEstimate estimate_base_parameters(const IdentificationData& data,
                                                      const IdentificationOptions& options = {});

/// Stage 2 (docs/identification.md §3): Levenberg–Marquardt on the full model
/// over (π, friction η, drive-gain η) from `linear`'s start, with the weak
/// null-space pull, decimated first on long logs, σ_j re-estimated and
/// re-solved, coefficients with σ/value > 30 % dropped (essential
/// parameters), the bounds a robot file requires (rod COM on the rod, rotor
/// inertia ≥ 0, efficiency ≤ 1) by an active set. Without
/// options.nonlinear: `linear`'s start, not solved.
[[nodiscard]] FullModelFit fit_full_model(const IdentificationData& data, const LinearEstimate& linear,
                                          const IdentificationOptions& options = {});

/// The covariance of `fit` (docs/identification.md §3): ceres::Covariance
/// (DENSE_SVD, null_space_rank −1) of the full log's problem at fit's point,
/// Cov_β = K C_π Kᵀ. Without options.covariance: not available (zero); without
/// options.nonlinear: stage 1's WLS covariance of β.
[[nodiscard]] CovarianceEstimate estimate_covariance(const IdentificationData& data, const LinearEstimate& linear,
                                                     const FullModelFit& fit,
                                                     const IdentificationOptions& options = {});

/// The physically consistent bodies (docs/identification.md §3, Physical
/// consistency; Rucker & Wensing 2022): log-Cholesky coordinates fitted to
/// β̂ in the metric of `covariance` (Wensing et al. 2018), from the guess and
/// from stage 2's π clipped onto the consistent set, the lower cost kept;
/// the rod COM on the rod, no body lighter than a tenth of its guess nor
/// degenerate. Throws std::runtime_error when Ceres fails.
[[nodiscard]] ConsistentBodies fit_consistent_bodies(const IdentificationData& data, const LinearEstimate& linear,
                                                     const FullModelFit& fit, const CovarianceEstimate& covariance);

/// The result identify() returns (docs/identification.md §3, §6): the guess
/// with the consistent bodies, the fitted friction and efficiency; every
/// estimate with σ and identifiability (%σ ≤ 30 %); what is not identifiable
/// and why; the RMS residual of stage 2's model; each stage's time
/// (stage1_seconds: data and stage 1). total_seconds is left 0 (identify()
/// times the whole chain).
[[nodiscard]] IdentificationResult make_report(const IdentificationData& data, const LinearEstimate& linear,
                                               const FullModelFit& fit, const CovarianceEstimate& covariance,
                                               const ConsistentBodies& bodies,
                                               const IdentificationOptions& options = {});

}  // namespace pkm::ident
