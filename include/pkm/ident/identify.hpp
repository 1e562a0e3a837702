#pragma once
/// \file identify.hpp
/// Two-stage identification of the 3-PRS inertial, friction and drive-gain
/// parameters from logged motion (docs/identification.md):
///   1. linear IDIM-WLS on the base parameters with constant Coulomb, viscous
///      and (nominal-load) load-dependent slider friction columns; per-axis
///      noise σ_j² = ‖ρ_j‖²/(N − p/3) (Gautier & Poignet 2001);
///   2. Ceres Levenberg–Marquardt (DENSE_QR) on the full model with
///      load-dependent friction at P, R, S, each body's pseudo-inertia by
///      log-Cholesky (Rucker & Wensing 2022), coefficients as exp(η),
///      residuals divided by σ_j, σ of every parameter from
///      ceres::Covariance (DENSE_SVD).
/// Setup-time code: allocates and throws.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "pkm/core/rigid_body.hpp"
#include "pkm/ident/base_parameters.hpp"
#include "pkm/ident/motion_data.hpp"
#include "pkm/ident/regressor.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::ident {

/// Which friction coefficients are identified (the law's other fields — joint
/// radii, smoothing velocity v_ε of tanh(v/v_ε), Stribeck velocity — are
/// taken from the robot file, not identified).
enum class FrictionModel {
  kNone,          ///< frictionless
  kViscous,       ///< slider: constant Coulomb + viscous (law coulomb_viscous)
  kLoad,          ///< + μ|f_P| at the slider, μ|f_R| r at R, μ|f_S| r at S (Chen 2021 eq. (31), (51)–(52))
  kStatic,        ///< + slider static level μ_s|f_P| with the file's Stribeck velocity (eq. (35))
};

/// Parses "none", "viscous", "load", "static"; throws std::invalid_argument.
FrictionModel parse_friction_model(const std::string& name);
const char* to_string(FrictionModel model);

/// Order of the friction coefficients (kFrictionCount). The last is the
/// slider's v_ε of tanh(ḣ/v_ε) (m/s), identified in stage 2 from the stage-1
/// choice when SmoothingVelocitySource::kFromData.
inline constexpr int kFrictionCount = 7;
inline constexpr const char* kFrictionNames[kFrictionCount] = {
    "prismatic.coulomb", "prismatic.viscous", "prismatic.mu", "prismatic.mu_static", "revolute.mu",
    "spherical.mu",      "prismatic.smoothing_velocity"};

/// Where the slider's tanh(ḣ/v_ε) velocity scale v_ε comes from.
enum class SmoothingVelocitySource {
  kFromData,       ///< chosen by stage 1's residual over log v_ε (docs/identification.md §3)
  kFromRobotFile,  ///< friction.prismatic.smoothing_velocity of the robot file
};

/// A log that does not excite the robot enough to identify the parameters
/// asked for: the column-scaled stage-1 regressor is rank-deficient or its
/// condition number is above IdentificationOptions::max_condition_number
/// (e.g. a log of the machine holding still). Thrown by identify() before
/// the nonlinear stage, so nothing unusable comes out.
class NotExcitingError : public std::runtime_error {
 public:
  NotExcitingError(const std::string& what, double condition_number)
      : std::runtime_error(what), condition_number_(condition_number) {}
  double condition_number() const { return condition_number_; }

 private:
  double condition_number_;
};

struct IdentificationOptions {
  FrictionModel friction{FrictionModel::kLoad};
  /// Above this condition number of the column-scaled stage-1 regressor the
  /// log is refused (NotExcitingError). The well-conditioned logs of
  /// `pkm excite` and of closed-loop runs are 10–10⁴; 10⁸ leaves an estimate
  /// with σ/|value| above 100 % for noise at 1 % of the forces.
  double max_condition_number{1e8};
  SmoothingVelocitySource smoothing_velocity{SmoothingVelocitySource::kFromData};
  /// Identify the screw efficiency (drive gain F = 2π η τ / lead) from τ logs.
  /// Needs a known payload (payload.mass > 0) or it is not identifiable.
  bool identify_drive_gain{true};
  bool nonlinear{true};         ///< run stage 2 (false: stage 1 only)
  bool huber{false};            ///< HuberLoss on the normalised residuals (real data)
  double huber_scale{2.5};
  int max_iterations{60};
  int num_threads{2};
  int samples_per_block{40};    ///< residual block size
  /// LM iterates on about this many evenly spaced samples first, then on the
  /// full log to the same tolerances (0: full log only). Logs shorter than
  /// twice this are used whole.
  int decimated_samples{3000};
  /// Weight of the pull of the unseen directions of π toward the initial
  /// guess (relative units; they still move when friction sees them).
  double null_space_weight{1.0};
  BaseParameterOptions base{};
  bool covariance{true};
  bool verbose{false};           ///< print Ceres' per-iteration progress
  /// A progress display: called as each stage starts and after each stage-2
  /// (Ceres) iteration with the fraction of the five stages done (data,
  /// stage 1, stage 2, covariance, consistent bodies: 0, 0.2, … 0.8, then 1
  /// at the end) and what runs, e.g. "stage 2: Ceres, 12 iterations". Empty:
  /// not called.
  std::function<void(double fraction, const std::string& stage)> progress;
};

struct ParameterEstimate {
  std::string name;
  double initial{0};     ///< the robot file's (nominal) value
  double stage1{0};      ///< linear WLS (NaN when not in stage 1)
  double value{0};       ///< final
  double sigma{0};       ///< standard deviation (NaN when not available)
  bool identifiable{true};
  double relative_sigma() const;
};

struct IdentificationResult {
  prs3::Parameters<double> parameters;   ///< the robot with the identified values
  BaseParameters base;
  std::vector<ParameterEstimate> base_estimates;      ///< one per β
  std::vector<ParameterEstimate> friction_estimates;  ///< the identified coefficients
  std::optional<ParameterEstimate> efficiency;        ///< when identified
  std::vector<std::string> not_identifiable;          ///< with the reason
  /// The slider's v_ε of tanh(ḣ/v_ε) used (and written to `parameters`).
  double smoothing_velocity_m_s{0};
  /// kFromData: the residual's minimum lay inside the searched 1e-5–1e-1 m/s.
  bool smoothing_velocity_resolved{false};
  double condition_number{0};      ///< of the column-scaled stage-1 regressor
  Vec3<double> noise_sigma_N{Vec3<double>::Zero()};  ///< per-axis σ_j (final fit)
  Vec3<double> rms_residual_N{Vec3<double>::Zero()};
  int samples{0};
  int ceres_iterations{0};
  std::string ceres_report;
  bool converged{false};
  /// Every body of `parameters` came from log-Cholesky (pseudo-inertia ≻ 0).
  bool physically_consistent{false};
  /// max |K π − β̂|/σ_β of the consistent bodies (0 when β̂ is realisable).
  double consistency_miss_sigma{0};
  double stage1_seconds{0}, stage2_seconds{0}, covariance_seconds{0}, total_seconds{0};
  /// Covariance of β (rank × rank), from stage 2 (or stage 1 when !nonlinear).
  Eigen::MatrixXd base_covariance;
};

/// One recorded motion: its task-space samples, the measured drive forces F
/// (or motor torques τ) per sample, and the payload the platform carried
/// (known, rigidly fixed to it, frame P). Logs of one machine with different
/// payloads separate what a single log cannot (Gautier & Briot 2014): the
/// load-dependent guide friction μ_P from the constant Coulomb level when the
/// guide load hardly varies along a motion (docs/identification.md §7), and
/// the drive gain from the inertial parameters.
struct Experiment {
  std::vector<TaskSample> motion;
  std::vector<Vec3<double>> force_N;  ///< one per sample; empty when tau_Nm is given
  std::vector<Vec3<double>> tau_Nm;   ///< one per sample; used when force_N is empty
  RigidBodyInertia<double> payload{};
};

/// Identifies one machine from one or more experiments (all with forces, or
/// all with torques). `robot` gives the geometry, friction laws and the
/// initial guess; its payload is what the identified robot carries. Runs the
/// stages of identify_stages.hpp in order.
IdentificationResult identify(const prs3::Parameters<double>& robot, const std::vector<Experiment>& experiments,
                              const IdentificationOptions& options = {});

/// One log whose payload is the robot file's: identify(robot, {{motion, F, τ,
/// robot.payload}}, options). Measured F, or τ when `force_N` is empty.
IdentificationResult identify(const prs3::Parameters<double>& robot, const std::vector<TaskSample>& motion,
                              const std::vector<Vec3<double>>& force_N, const std::vector<Vec3<double>>& tau_Nm,
                              const IdentificationOptions& options = {});

/// The robot's friction laws set up for `model` (laws chosen, coefficients
/// kept from `robot`; coefficients that must be > 0 start at a small value).
prs3::FrictionParameters<double> friction_structure(const prs3::FrictionParameters<double>& robot,
                                                    FrictionModel model);

/// Per-axis RMS of F_measured − F_predicted, predicted by
/// pkm::prs3::compute_joint_reactions with friction (the model `pkm id
/// --friction on` uses).
Vec3<double> prediction_rms(const prs3::Parameters<double>& robot, const std::vector<TaskSample>& motion,
                            const std::vector<Vec3<double>>& force_N,
                            std::vector<Vec3<double>>* predicted = nullptr);

/// True when M(q) ≻ 0 at `states` random reachable poses and every body's
/// pseudo-inertia is ≻ 0.
bool physically_consistent(const prs3::Parameters<double>& robot, int states = 1000);

/// What physically_consistent found wrong (empty when nothing).
std::string physical_consistency_problem(const prs3::Parameters<double>& robot, int states = 1000);

}  // namespace pkm::ident
