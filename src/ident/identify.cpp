/// \file identify.cpp
/// identify() and its stages (identify_stages.hpp): data, stage 1 (linear
/// IDIM-WLS), stage 2 (Ceres, full model), covariance, consistent bodies, report.

#include "pkm/ident/identify.hpp"
#include "pkm/ident/identify_stages.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pkm/ident/friction_model.hpp"
#include "pkm/prs3/joint_reactions.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::ident {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

constexpr int kThetaPlatform = 10;
constexpr int kThetaRod = 8;  // log-Cholesky with t₂ = t₃ = 0 (COM on the rod axis)
constexpr int kExtra = 2;     // log m_s, m_rotor
constexpr int kGain = 1;      // log η

/// Which friction coefficients a model identifies (kFrictionNames order).
std::array<bool, kFrictionCount> friction_mask(FrictionModel model, const prs3::FrictionParameters<double>& f,
                                               SmoothingVelocitySource smoothing = SmoothingVelocitySource::kFromRobotFile) {
  std::array<bool, kFrictionCount> m{};
  if (model == FrictionModel::kNone) return m;
  m[0] = m[1] = true;
  m[6] = smoothing == SmoothingVelocitySource::kFromData && f.prismatic.smooth;
  if (model == FrictionModel::kLoad || model == FrictionModel::kStatic) {
    m[2] = true;
    m[4] = f.revolute.radius_m > 0;
    m[5] = f.spherical.radius_m > 0;
  }
  if (model == FrictionModel::kStatic) m[3] = true;
  return m;
}

std::array<double, kFrictionCount> friction_values(const prs3::FrictionParameters<double>& f) {
  return {f.prismatic.coulomb_N, f.prismatic.viscous_Ns_per_m, f.prismatic.mu, f.prismatic.mu_static,
          f.revolute.mu,         f.spherical.mu,                f.prismatic.smoothing_velocity_m_s};
}

template <class T>
prs3::FrictionParameters<T> friction_from_values(const prs3::FrictionParameters<double>& structure,
                                                 const T* values) {
  prs3::FrictionParameters<T> f = structure.template cast<T>();
  f.prismatic.coulomb_N = values[0];
  f.prismatic.viscous_Ns_per_m = values[1];
  f.prismatic.mu = values[2];
  f.prismatic.mu_static = values[3];
  f.revolute.mu = values[4];
  f.spherical.mu = values[5];
  f.prismatic.smoothing_velocity_m_s = values[6];
  return f;
}

/// Everything the cost functions share.
struct Problem {
  const std::vector<SampleRegressor>* regressors{nullptr};
  const std::vector<Vec3<double>>* measured{nullptr};  ///< F or τ
  bool torque{false};
  double gain_per_efficiency{0};   ///< 2π / lead: F = (2π/lead) η τ
  double gain_reference{0};        ///< g₀ = (2π/lead) η of the robot file: τ residuals in force units
  prs3::FrictionParameters<double> structure{};
  std::array<bool, kFrictionCount> free{};
  /// The value of each held coefficient; for mu_static under static_excess
  /// the held excess μ_s − μ.
  std::array<double, kFrictionCount> fixed{};
  /// The slider law is coulomb_viscous_static: η₃ is the log of the excess
  /// μ_s − μ, so μ_s ≥ μ (what a robot file requires) by construction.
  bool static_excess{false};
  Vec3<double> inv_sigma{1, 1, 1};
  template <class T>
  void inertial(const T* block, T* pi) const {
    for (int k = 0; k < kStandardCount; ++k) pi[k] = block[k];
  }
};

template <class T>
void inertial_from_blocks(const T* theta_P, const T* theta_L, const T* extra, T* pi) {
  standard_from_log_cholesky(theta_P, pi + kPlatformOffset);
  const T theta_rod[10] = {theta_L[0], theta_L[1], theta_L[2], theta_L[3], theta_L[4],
                           theta_L[5], theta_L[6], theta_L[7], T(0),       T(0)};
  T rod[10];
  standard_from_log_cholesky(theta_rod, rod);
  pi[kRodOffset] = rod[0];
  pi[kRodOffset + 1] = rod[1];
  for (int k = 0; k < 6; ++k) pi[kRodOffset + 2 + k] = rod[4 + k];
  using std::exp;
  pi[kSliderIndex] = exp(extra[0]);
  pi[kRotorIndex] = extra[1];
}

/// The coefficients (kFrictionNames order) at η: a free one is exp(η), a held
/// one its fixed value; under static_excess μ_s = μ + (exp(η₃) or the held
/// excess) (docs/identification.md §3, Physical validity).
template <class T>
void friction_coefficients(const Problem& p, const T* eta, T* values) {
  using std::exp;
  for (int k = 0; k < kFrictionCount; ++k) values[k] = p.free[k] ? exp(eta[k]) : T(p.fixed[k]);
  if (p.static_excess) values[3] += values[2];
}

/// μ_s − μ of a friction parameter set, the excess stage 2 holds or starts
/// from (0 when μ_s is below μ: a law without a static level, whose μ_s means nothing).
double static_excess_of(const prs3::FrictionParameters<double>& f) {
  return std::max(f.prismatic.mu_static - f.prismatic.mu, 0.0);
}

/// Derivatives carried by the Jacobian pass: π (kStandardCount), then the
/// friction coefficient values (kFrictionNames order).
constexpr int kJetSize = kStandardCount + kFrictionCount;

/// Value and derivatives (coulomb, viscous, μ, μ_s, f_n, v_ε) of
/// friction_force_at_velocity for one joint: a 6-slot Jet through the same
/// law (core/friction.hpp), so every law of the robot file is covered.
using LawJet = ceres::Jet<double, 6>;
JointFriction<LawJet> seeded_law(const JointFriction<double>& f) {
  JointFriction<LawJet> fj = f.cast<LawJet>();
  fj.coulomb_N = LawJet(f.coulomb_N, 0);
  fj.viscous_Ns_per_m = LawJet(f.viscous_Ns_per_m, 1);
  fj.mu = LawJet(f.mu, 2);
  fj.mu_static = LawJet(f.mu_static, 3);
  fj.smoothing_velocity_m_s = LawJet(f.smoothing_velocity_m_s, 5);
  return fj;
}
LawJet friction_law_derivatives(const JointFriction<double>& f, double v, double f_n) {
  return friction_force_at_velocity(seeded_law(f), v, LawJet(f_n, 4));
}
/// The same with σ(v) given (an R or S joint: its v_ε is not identified, so
/// the v_ε slot stays 0).
LawJet friction_law_derivatives_with_sign(const JointFriction<double>& f, double v, double sigma, double f_n) {
  return friction_force_at_velocity_with_sign(seeded_law(f), v, LawJet(f_n, 4), LawJet(sigma));
}

/// F at π and the coefficient `values`, and dF = ∂F/∂(π, values) (3 × kJetSize).
/// F and the reactions are affine in π (regressor.hpp): y = rows [π; 1]. The
/// friction terms are differentiated by hand (chain rule through the norms
/// |f_P|, |f_R|, |f_S| and the 5-slot law derivatives above). The R/S couple
/// change df = A⁻¹ couples(y + df) is a contraction with factor κ ≈ μ r / l
/// ≈ 10⁻³ (friction_model.hpp); its derivative is taken as one step from zero,
/// ∂df ≈ A⁻¹ ∂couples(y + df)/∂y · ∂y (piggyback differentiation, Griewank &
/// Walther 2008 §15.3, first iterate): the neglected part is κ times the R/S
/// friction's own (small) derivative. F itself is the converged fixed point.
void compute_forces_and_derivatives(const SampleRegressor& s, const double* pi,
                                    const prs3::FrictionParameters<double>& /*structure*/, const double* /*values*/,
                                    const prs3::FrictionParameters<double>& friction, Vec3<double>& F,
                                    Eigen::Matrix<double, 3, kJetSize>& dF) {
  const RegressorRows<double> y = compute_frictionless_rows(s, pi);
  dF.leftCols<kStandardCount>() = s.rows.block<3, kStandardCount>(kRowF, 0);
  dF.rightCols<kFrictionCount>().setZero();
  if (!friction.any()) {
    F = y.segment<3>(kRowF);
    return;
  }
  const bool passive = has_passive_friction(friction);
  CoupleChange<double> df = CoupleChange<double>::Zero();
  PassiveFrictionSigns<double> signs{Vec3<double>::Zero(), Vec3<double>::Zero()};
  if (passive) {
    signs = compute_passive_friction_signs(s, friction);
    df = compute_friction_fixed_point(s, y, friction, signs);
  }
  F = compute_forces_from_reactions(s, y, df, friction);  // the same value as compute_model_forces
  // ∂df (9 × kJetSize): A⁻¹ ∂couples.
  Eigen::Matrix<double, 9, kJetSize> ddf = Eigen::Matrix<double, 9, kJetSize>::Zero();
  if (passive) {
    Eigen::Matrix<double, 6, kJetSize> dc = Eigen::Matrix<double, 6, kJetSize>::Zero();
    const JointFriction<double>& fr = friction.revolute;
    const JointFriction<double>& fs = friction.spherical;
    for (int i = 0; i < 3; ++i) {
      const Vec3<double> f_S = y.segment<3>(kRowS + 3 * i) + df.segment<3>(3 * i);
      const Vec3<double> f_R = y.segment<3>(kRowR + 3 * i) + df.segment<3>(3 * i);
      Eigen::Matrix<double, 1, kJetSize> d_tau_R = Eigen::Matrix<double, 1, kJetSize>::Zero();
      if (fr.law != FrictionLaw::kNone) {
        // τ_R = −r f(r ω_t, |f_R|) (Chen 2021 eq. (52)).
        const double r_R = fr.radius_m;
        const double n = prs3::detail::safe_norm(f_R);
        const LawJet law = friction_law_derivatives_with_sign(fr, r_R * s.hinge_rate[i], signs.revolute[i], n);
        // ∂|f_R|/∂π = (f_R/|f_R|)ᵀ Y_R,i.
        const Vec3<double> u = n > 0 ? Vec3<double>(f_R / n) : Vec3<double>::Zero();
        d_tau_R.head<kStandardCount>() = -r_R * law.v[4] * (u.transpose() * s.rows.block<3, kStandardCount>(kRowR + 3 * i, 0));
        d_tau_R[kStandardCount + 4] = -r_R * law.v[2];  // revolute.mu
      }
      Eigen::Matrix<double, 3, kJetSize> d_m_S = Eigen::Matrix<double, 3, kJetSize>::Zero();
      if (fs.law != FrictionLaw::kNone) {
        // m_S = −r f(r|ω_rel|, |f_S|) ω_rel/|ω_rel| (eq. (51)).
        const Vec3<double>& w_rel = s.w_rel_W[i];
        const double w_norm = prs3::detail::safe_norm(w_rel);
        const double r_S = fs.radius_m;
        const double n = prs3::detail::safe_norm(f_S);
        const LawJet law = friction_law_derivatives_with_sign(fs, r_S * w_norm, signs.spherical[i], n);
        const Vec3<double> dir = -r_S * w_rel / w_norm;  // ∂m_S/∂(law value)
        const Vec3<double> u = n > 0 ? Vec3<double>(f_S / n) : Vec3<double>::Zero();
        const Eigen::Matrix<double, 1, kStandardCount> dn = u.transpose() * s.rows.block<3, kStandardCount>(kRowS + 3 * i, 0);
        d_m_S.leftCols<kStandardCount>() = (dir * law.v[4]) * dn;
        d_m_S.col(kStandardCount + 5) = dir * law.v[2];  // spherical.mu
      }
      // couples: head −= m_S; [3 + i] = tᵢ·m_S − τ_R (compute_friction_couple_step).
      dc.topRows<3>() -= d_m_S;
      dc.row(3 + i) = s.hinge_axis_W[i].transpose() * d_m_S - d_tau_R;
    }
    ddf = s.couple_response * dc;
    for (int i = 0; i < 3; ++i) dF.row(i) += ddf.row(3 * i + 2);  // F = … + f_R,z of the couple change
  }
  const JointFriction<double>& fp = friction.prismatic;
  if (fp.law != FrictionLaw::kNone) {
    for (int i = 0; i < 3; ++i) {
      // Chen 2021 eq. (40): + f(ḣ, |f_P|), f_P = (y_P + df)_xy.
      const Eigen::Vector2d f_P(y[kRowP + 2 * i] + df[3 * i], y[kRowP + 2 * i + 1] + df[3 * i + 1]);
      const double n = f_P.norm();
      const LawJet law = friction_law_derivatives(fp, s.hd[i], n);
      const Eigen::Vector2d u = n > 0 ? Eigen::Vector2d(f_P / n) : Eigen::Vector2d::Zero();
      Eigen::Matrix<double, 1, kJetSize> dn = Eigen::Matrix<double, 1, kJetSize>::Zero();
      dn.head<kStandardCount>() = u.transpose() * s.rows.block<2, kStandardCount>(kRowP + 2 * i, 0);
      dn += u[0] * ddf.row(3 * i) + u[1] * ddf.row(3 * i + 1);
      dF.row(i) += law.v[4] * dn;
      for (int k = 0; k < 4; ++k) dF(i, kStandardCount + k) += law.v[k];  // coulomb, viscous, μ, μ_s
      dF(i, kStandardCount + 6) += law.v[5];                                // v_ε
    }
  }
}

/// Residuals (measured − model)/σ_j of the samples `samples` (a block of the
/// log, or every k-th sample of one for the decimated solve), with the
/// Jacobian from compute_forces_and_derivatives and the chain rule through
/// coefficient = exp(η) and the drive gain g = (2π/lead) exp(η_g).
class ForceResidual final : public ceres::CostFunction {
 public:
  /// `weight` multiplies every residual: √stride for every stride-th sample,
  /// so a decimated problem has the full log's χ² scale (and the same balance
  /// against the null-space pull).
  ForceResidual(const Problem* problem, std::vector<int> samples, double weight)
      : problem_(problem), samples_(std::move(samples)), weight_(weight) {
    set_num_residuals(3 * static_cast<int>(samples_.size()));
    *mutable_parameter_block_sizes() = {kStandardCount, kFrictionCount, kGain};
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const Problem& p = *problem_;
    const double* block = parameters[0];
    double pi[kStandardCount];
    p.inertial(block, pi);
    double values[kFrictionCount];
    friction_coefficients(p, parameters[1], values);
    const prs3::FrictionParameters<double> friction = friction_from_values(p.structure, values);
    const double gain = p.gain_per_efficiency * std::exp(parameters[2][0]);
    const bool derivatives = jacobians != nullptr && (jacobians[0] || jacobians[1] || jacobians[2]);
    Eigen::Matrix<double, 3, kJetSize> dF;
    for (std::size_t n = 0; n < samples_.size(); ++n) {
      const SampleRegressor& g = (*p.regressors)[static_cast<std::size_t>(samples_[n])];
      Vec3<double> F;
      if (derivatives) {
        compute_forces_and_derivatives(g, pi, p.structure, values, friction, F, dF);
      } else {
        F = compute_model_forces(g, pi, friction);
      }
      // A trial step far outside the data's range (e.g. exp(η) overflowing):
      // report the evaluation as failed, so LM shrinks its radius.
      if (!F.allFinite() || (derivatives && !dF.allFinite())) return false;
      const Vec3<double>& m = (*p.measured)[static_cast<std::size_t>(samples_[n])];
      for (int i = 0; i < 3; ++i) {
        const std::size_t row = 3 * n + static_cast<std::size_t>(i);
        const double w = weight_ * p.inv_sigma[i];
        // τ logs: the model predicts τ = F/g and the noise is τ's, so the
        // residual is g₀ (τ − F/g) (force units at the reference gain g₀).
        // (g τ − F, with g multiplying the noise, would pull g low by the
        // noise power: errors in variables.)
        const double s = p.torque ? p.gain_reference / gain : 1.0;
        const double meas = p.torque ? m[i] * p.gain_reference : m[i];
        residuals[row] = (meas - s * F[i]) * w;
        if (!derivatives) continue;
        if (jacobians[0]) {
          double* jrow = jacobians[0] + row * kStandardCount;
          for (int k = 0; k < kStandardCount; ++k) jrow[k] = -w * s * dF(i, k);
        }
        if (jacobians[1]) {
          for (int k = 0; k < kFrictionCount; ++k) {
            // ∂c/∂η = c for c = exp(η); a held coefficient does not depend on η.
            // Under static_excess μ_s = μ + exp(η₃): ∂μ_s/∂η₂ = μ, ∂μ_s/∂η₃ = μ_s − μ.
            double dF_deta = dF(i, kStandardCount + k) * values[k];
            if (p.static_excess && k == 2) dF_deta += dF(i, kStandardCount + 3) * values[2];
            if (p.static_excess && k == 3) dF_deta = dF(i, kStandardCount + 3) * (values[3] - values[2]);
            jacobians[1][row * kFrictionCount + static_cast<std::size_t>(k)] =
                p.free[static_cast<std::size_t>(k)] ? -w * s * dF_deta : 0.0;
          }
        }
        // ∂(−s F)/∂η_g = s F for g = g_lead exp(η_g).
        if (jacobians[2]) jacobians[2][row] = p.torque ? w * s * F[i] : 0.0;
      }
    }
    return true;
  }

 private:
  const Problem* problem_;
  std::vector<int> samples_;
  double weight_;
};

/// The active bounds of stage 2 on π as a linear manifold, π ⊕ δ = π + B δ
/// (exact: every held set is a plane): the rod COM held at c_b, h_x = c_b m
/// (the tangent m-direction moves (m, h_x) by (1, c_b)), and the reflected
/// rotor mass held at its bound 0 (its direction dropped). B's columns are
/// unit vectors but for the rod's (1, c_b), so Minus is B⁺ = (BᵀB)⁻¹Bᵀ.
class HeldBounds final : public ceres::Manifold {
 public:
  HeldBounds(std::optional<double> rod_com_m, bool rotor_held) {
    std::vector<Eigen::Matrix<double, kStandardCount, 1>> columns;
    for (int k = 0; k < kStandardCount; ++k) {
      if (rod_com_m && k == kRodOffset + 1) continue;  // h_x follows m
      if (rotor_held && k == kRotorIndex) continue;
      Eigen::Matrix<double, kStandardCount, 1> b = Eigen::Matrix<double, kStandardCount, 1>::Zero();
      b[k] = 1.0;
      if (rod_com_m && k == kRodOffset) b[kRodOffset + 1] = *rod_com_m;
      columns.push_back(b);
    }
    B_.resize(kStandardCount, static_cast<Eigen::Index>(columns.size()));
    for (std::size_t c = 0; c < columns.size(); ++c) B_.col(static_cast<Eigen::Index>(c)) = columns[c];
    B_pinv_ = (B_.transpose() * B_).ldlt().solve(B_.transpose());
  }
  int AmbientSize() const override { return kStandardCount; }
  int TangentSize() const override { return static_cast<int>(B_.cols()); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    using Vec = Eigen::Matrix<double, kStandardCount, 1>;
    Eigen::Map<Vec> out(x_plus_delta);
    out = Eigen::Map<const Vec>(x) + B_ * Eigen::Map<const Eigen::VectorXd>(delta, B_.cols());
    return true;
  }
  bool PlusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobian, kStandardCount,
                                                                                          B_.cols());
    J = B_;
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    using Vec = Eigen::Matrix<double, kStandardCount, 1>;
    Eigen::Map<Eigen::VectorXd> out(y_minus_x, B_.cols());
    out = B_pinv_ * (Eigen::Map<const Vec>(y) - Eigen::Map<const Vec>(x));
    return true;
  }
  bool MinusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobian, B_.cols(),
                                                                                          kStandardCount);
    J = B_pinv_;
    return true;
  }

 private:
  Eigen::MatrixXd B_, B_pinv_;
};

/// w P_N S⁻¹ (π − π₀): the unseen directions stay near the initial guess.
struct NullSpacePrior {
  Eigen::MatrixXd P;
  Eigen::Matrix<double, kStandardCount, 1> pi0;
  const Problem* problem{nullptr};
  template <class T>
  bool operator()(const T* block, T* r) const {
    T pi[kStandardCount];
    problem->inertial(block, pi);
    for (int i = 0; i < kStandardCount; ++i) {
      T acc(0);
      for (int k = 0; k < kStandardCount; ++k) {
        if (P(i, k) != 0.0) acc += P(i, k) * (pi[k] - pi0[k]);
      }
      r[i] = acc;
    }
    return true;
  }
};

/// Log-Cholesky bodies that reproduce β̂: r = [A π(θ) − b; P (π(θ) − π₀);
/// w (d − d₀)], A = diag(1/σ_β) K, P a weak pull on the directions K does not
/// see, and a weak pull on the log-diagonals d so no body degenerates to a
/// plane or a line (d → −∞, pseudo-inertia only semi-definite).
struct ConsistentFit {
  Eigen::MatrixXd A, P;
  Eigen::VectorXd beta;
  Eigen::Matrix<double, kStandardCount, 1> pi0;
  std::array<double, 6> d0{};
  double w_d{1e-2};
  int rank{0};
  template <class T>
  bool operator()(const T* theta_P, const T* theta_L, const T* extra, T* r) const {
    T pi[kStandardCount];
    inertial_from_blocks(theta_P, theta_L, extra, pi);
    for (int b = 0; b < rank; ++b) {
      T acc(-beta[b]);
      for (int k = 0; k < kStandardCount; ++k) {
        if (A(b, k) != 0.0) acc += A(b, k) * pi[k];
      }
      r[b] = acc;
    }
    for (int i = 0; i < kStandardCount; ++i) {
      T acc(0);
      for (int k = 0; k < kStandardCount; ++k) {
        if (P(i, k) != 0.0) acc += P(i, k) * (pi[k] - pi0[k]);
      }
      r[rank + i] = acc;
    }
    for (int k = 0; k < 3; ++k) {
      r[rank + kStandardCount + k] = w_d * (theta_P[1 + k] - d0[k]);
      r[rank + kStandardCount + 3 + k] = w_d * (theta_L[1 + k] - d0[3 + k]);
    }
    return true;
  }
};

/// Moves a body's inertia about its COM onto the physically consistent set
/// (triangle inequalities with a margin) by adding an isotropic part.
void make_consistent(Mat3<double>& I_c) {
  const Mat3<double> sigma = 0.5 * I_c.trace() * Mat3<double>::Identity() - I_c;
  const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(sigma);
  const double margin = 1e-3 * std::max(I_c.trace(), 1e-12);
  if (eig.eigenvalues()[0] < margin) I_c += 2.0 * (margin - eig.eigenvalues()[0]) * Mat3<double>::Identity();
}

/// A body π (m, h, I_O; 10 values) moved onto the consistent set with the
/// least change of its second moments: the COM second-moment matrix
/// Σ_C = ½ tr(I_C) 1 − I_C (Wensing et al. 2018 eq. (6): J ≻ 0 ⇔ m > 0,
/// Σ_C ≻ 0) has its eigenvalues raised to ≥ `floor` (m², per kg), m and h kept.
/// The start of the consistent fit from stage 2's π (so LM starts next to it,
/// not from the guess, where it found a far local minimum).
void clip_to_consistent(const double* pi, double floor, double* out) {
  for (int k = 0; k < 10; ++k) out[k] = pi[k];
  const double m = pi[0];
  if (!(m > 0)) return;
  const Vec3<double> h(pi[1], pi[2], pi[3]);
  Mat3<double> I_O;
  I_O << pi[4], pi[7], pi[8], pi[7], pi[5], pi[9], pi[8], pi[9], pi[6];
  // Σ_O = ½ tr(I_O) 1 − I_O = ∫ r rᵀ dm;  Σ_C = Σ_O − h hᵀ / m (parallel axes).
  const Mat3<double> sigma_C = 0.5 * I_O.trace() * Mat3<double>::Identity() - I_O - h * h.transpose() / m;
  const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(sigma_C);
  const Mat3<double> clipped = eig.eigenvectors() * (eig.eigenvalues().cwiseMax(floor * m)).asDiagonal() *
                               eig.eigenvectors().transpose();
  const Mat3<double> sigma_O = clipped + h * h.transpose() / m;
  const Mat3<double> I_new = sigma_O.trace() * Mat3<double>::Identity() - sigma_O;  // I = tr(Σ) 1 − Σ
  out[4] = I_new(0, 0);
  out[5] = I_new(1, 1);
  out[6] = I_new(2, 2);
  out[7] = I_new(0, 1);
  out[8] = I_new(0, 2);
  out[9] = I_new(1, 2);
}

/// The regressor of every sample of `motion` into out[offset …] (sized by the caller).
void compute_regressors(const prs3::Model<double>& model, const std::vector<TaskSample>& motion, int threads,
                        std::vector<SampleRegressor>& all, std::size_t offset) {
  SampleRegressor* out = all.data() + offset;
  std::vector<int> bad(static_cast<std::size_t>(std::max(threads, 1)), -1);
  auto work = [&](int tid, std::size_t a, std::size_t b) {
    for (std::size_t k = a; k < b; ++k) {
      if (compute_sample_regressor(model, motion[k].q, motion[k].qd, motion[k].qdd, out[k]) !=
          KinematicsStatus::kOk) {
        bad[static_cast<std::size_t>(tid)] = static_cast<int>(k);
        return;
      }
    }
  };
  const int n_threads = std::max(threads, 1);
  std::vector<std::thread> pool;
  const std::size_t chunk = (motion.size() + n_threads - 1) / n_threads;
  for (int t = 0; t < n_threads; ++t) {
    const std::size_t a = std::min(motion.size(), t * chunk), b = std::min(motion.size(), (t + 1) * chunk);
    pool.emplace_back(work, t, a, b);
  }
  for (std::thread& t : pool) t.join();
  for (int k : bad) {
    if (k >= 0) {
      throw std::runtime_error("sample " + std::to_string(k) + " is at a singular or unreachable pose");
    }
  }
}

}  // namespace

double ParameterEstimate::relative_sigma() const {
  return value != 0 ? std::abs(sigma / value) : std::numeric_limits<double>::infinity();
}

FrictionModel parse_friction_model(const std::string& name) {
  if (name == "none") return FrictionModel::kNone;
  if (name == "viscous") return FrictionModel::kViscous;
  if (name == "load") return FrictionModel::kLoad;
  if (name == "static") return FrictionModel::kStatic;
  throw std::invalid_argument("unknown friction model '" + name +
                              "': expected none, viscous (slider Coulomb + viscous), load (+ μ|reaction| at "
                              "P, R, S) or static (+ slider static level, Stribeck)");
}

const char* to_string(FrictionModel model) {
  switch (model) {
    case FrictionModel::kNone: return "none";
    case FrictionModel::kViscous: return "viscous";
    case FrictionModel::kLoad: return "load";
    case FrictionModel::kStatic: return "static";
  }
  return "?";
}

prs3::FrictionParameters<double> friction_structure(const prs3::FrictionParameters<double>& robot,
                                                    FrictionModel model) {
  prs3::FrictionParameters<double> f = robot;
  const std::array<bool, kFrictionCount> m = friction_mask(model, robot);
  auto start = [](double& v, double floor) {
    if (!(v > 0)) v = floor;
  };
  if (model == FrictionModel::kNone) {
    f.prismatic.law = f.revolute.law = f.spherical.law = FrictionLaw::kNone;
    return f;
  }
  f.prismatic.law = model == FrictionModel::kStatic ? FrictionLaw::kCoulombViscousStatic : FrictionLaw::kCoulombViscous;
  start(f.prismatic.coulomb_N, 1.0);
  start(f.prismatic.viscous_Ns_per_m, 1.0);
  if (m[2]) start(f.prismatic.mu, 0.02);
  if (m[3]) start(f.prismatic.mu_static, 1.5 * f.prismatic.mu);
  if (!m[2]) f.prismatic.mu = 0;
  // Passive joints: keep the file's law when it has one (its other
  // coefficients stay fixed), else Coulomb.
  auto passive = [&](JointFriction<double>& j, bool identified) {
    if (!identified) {
      if (model == FrictionModel::kViscous) j.law = FrictionLaw::kNone;
      return;
    }
    if (j.law == FrictionLaw::kNone) j.law = FrictionLaw::kCoulomb;
    start(j.mu, 0.02);
  };
  passive(f.revolute, m[4]);
  passive(f.spherical, m[5]);
  return f;
}

namespace {

constexpr double kSmoothingVelocityMin = 1e-5;  // m/s: searched range of v_ε
constexpr double kSmoothingVelocityMax = 1e-1;

struct SmoothingVelocityFit {
  double velocity_m_s{0};
  bool resolved{false};  ///< the minimum lies inside the searched range
};

/// v_ε of the slider's tanh(ḣ/v_ε) from the data: the OLS residual of the
/// stage-1 model y ≈ W x, with the `switching` columns (Coulomb, then μ_P
/// when present) rebuilt as tanh(ḣ/v_ε) and |f_P| tanh(ḣ/v_ε), minimised
/// over log v_ε — a grid of 4 points per decade on [1e-5, 1e-1] m/s, then
/// golden section on the best bracket to 2 % (stage 2 refines v_ε with the
/// full model). The columns that do not depend on v_ε
/// enter once, through their Gram matrix: each v_ε costs 3N (q + 2) m
/// multiply-adds (m ≤ 2 switching columns). A real guide's friction is
/// nearly discontinuous; a v_ε too large smears it over the reversals and
/// biases every coefficient seen there (docs/identification.md §3).
SmoothingVelocityFit fit_smoothing_velocity(const Eigen::MatrixXd& W, const Eigen::VectorXd& y,
                                            const std::vector<Eigen::Index>& switching,
                                            const Eigen::VectorXd& rate, const Eigen::VectorXd& load) {
  const Eigen::Index n = W.rows(), m = static_cast<Eigen::Index>(switching.size());
  std::vector<Eigen::Index> fixed;
  for (Eigen::Index k = 0; k < W.cols(); ++k) {
    if (std::find(switching.begin(), switching.end(), k) == switching.end()) fixed.push_back(k);
  }
  const Eigen::Index q = static_cast<Eigen::Index>(fixed.size());
  Eigen::MatrixXd F(n, q);
  for (Eigen::Index k = 0; k < q; ++k) {
    const double nrm = W.col(fixed[static_cast<std::size_t>(k)]).norm();
    F.col(k) = W.col(fixed[static_cast<std::size_t>(k)]) / (nrm > 0 ? nrm : 1.0);
  }
  const Eigen::MatrixXd G = F.transpose() * F;
  const Eigen::VectorXd h = F.transpose() * y;
  const double yy = y.squaredNorm();
  Eigen::MatrixXd V(n, m);
  auto rss = [&](double log_v) {
    const double v = std::exp(log_v);
    for (Eigen::Index row = 0; row < n; ++row) {
      const double sg = std::tanh(rate[row] / v);
      V(row, 0) = sg;
      if (m > 1) V(row, 1) = load[row] * sg;
    }
    for (Eigen::Index k = 0; k < m; ++k) {
      const double nrm = V.col(k).norm();
      if (nrm > 0) V.col(k) /= nrm;
    }
    Eigen::MatrixXd A(q + m, q + m);
    A.topLeftCorner(q, q) = G;
    A.topRightCorner(q, m) = F.transpose() * V;
    A.bottomLeftCorner(m, q) = A.topRightCorner(q, m).transpose();
    A.bottomRightCorner(m, m) = V.transpose() * V;
    Eigen::VectorXd b(q + m);
    b.head(q) = h;
    b.tail(m) = V.transpose() * y;
    const Eigen::VectorXd x = A.ldlt().solve(b);
    return yy - b.dot(x);
  };
  const double lo = std::log(kSmoothingVelocityMin), hi = std::log(kSmoothingVelocityMax);
  constexpr int kGrid = 17;  // 4 per decade over 4 decades
  std::array<double, kGrid> cost{};
  int best = 0;
  for (int k = 0; k < kGrid; ++k) {
    cost[static_cast<std::size_t>(k)] = rss(lo + (hi - lo) * k / (kGrid - 1));
    if (cost[static_cast<std::size_t>(k)] < cost[static_cast<std::size_t>(best)]) best = k;
  }
  SmoothingVelocityFit fit;
  fit.resolved = best > 0 && best < kGrid - 1;
  if (!fit.resolved) {
    fit.velocity_m_s = std::exp(lo + (hi - lo) * best / (kGrid - 1));
    return fit;
  }
  // Golden section on [grid(best − 1), grid(best + 1)] to 0.02 in log v_ε.
  double a = lo + (hi - lo) * (best - 1) / (kGrid - 1), b = lo + (hi - lo) * (best + 1) / (kGrid - 1);
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
  double f1 = rss(x1), f2 = rss(x2);
  while (b - a > 0.02) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - ratio * (b - a);
      f1 = rss(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + ratio * (b - a);
      f2 = rss(x2);
    }
  }
  fit.velocity_m_s = std::exp(0.5 * (a + b));
  return fit;
}

bool same_payload(const RigidBodyInertia<double>& a, const RigidBodyInertia<double>& b) {
  return a.mass_kg == b.mass_kg && a.com_B_m == b.com_B_m && a.inertia_com_B == b.inertia_com_B;
}

/// The drive gain per unit screw efficiency: F = (2π/lead) η τ (docs/identification.md §3, Drive gain).
double gain_per_efficiency(const prs3::Parameters<double>& robot) {
  return 2 * std::numbers::pi / robot.actuator.screw_lead_m;
}

/// Relative units of π (docs/identification.md §3): S_k = max(|π_k|, 1e-6).
Eigen::VectorXd relative_scale(const Eigen::Matrix<double, kStandardCount, 1>& pi) {
  Eigen::VectorXd S(kStandardCount);
  for (int k = 0; k < kStandardCount; ++k) S[k] = std::max(std::abs(pi[k]), 1e-6);
  return S;
}

/// K in the relative units S of a π: K_s = K S and its pseudo-inverse
/// K_s⁺ = K_sᵀ (K_s K_sᵀ)⁻¹; 1 − K_s⁺ K_s projects onto the directions the
/// forces cannot see (the null space of K; docs/identification.md §3).
struct RelativeBaseMap {
  Eigen::VectorXd S;
  Eigen::MatrixXd Ks, Ks_pinv;
};
RelativeBaseMap relative_base_map(const BaseParameters& base, const Eigen::Matrix<double, kStandardCount, 1>& pi) {
  RelativeBaseMap map;
  map.S = relative_scale(pi);
  map.Ks = base.K * map.S.asDiagonal();
  map.Ks_pinv = map.Ks.transpose() *
                (map.Ks * map.Ks.transpose()).ldlt().solve(Eigen::MatrixXd::Identity(base.rank, base.rank));
  return map;
}

/// The rod's entries of π as a body (m, h, I_A; 10 values), its COM on the rod
/// axis (h_y = h_z = 0, inertial_parameters.hpp).
std::array<double, 10> rod_as_body(const double* pi) {
  return {pi[kRodOffset],     pi[kRodOffset + 1], 0, 0, pi[kRodOffset + 2], pi[kRodOffset + 3],
          pi[kRodOffset + 4], pi[kRodOffset + 5], pi[kRodOffset + 6], pi[kRodOffset + 7]};
}

/// Per-axis Σ_s (measured − model)² over every sample at π, `friction` and the
/// drive gain `gain` (τ logs: τ g − F, in force units).
Vec3<double> residual_sum_of_squares(const IdentificationData& data, const double* pi,
                                     const prs3::FrictionParameters<double>& friction, double gain) {
  Vec3<double> ss = Vec3<double>::Zero();
  for (std::size_t s = 0; s < data.regressors.size(); ++s) {
    const Vec3<double> F = compute_model_forces(data.regressors[s], pi, friction);
    for (int i = 0; i < 3; ++i) {
      const double e = (data.torque ? data.measured[s][i] * gain : data.measured[s][i]) - F[i];
      ss[i] += e * e;
    }
  }
  return ss;
}

// ---- Stage 1 ---------------------------------------------------------------------

/// Stage 1's least-squares problem y ≈ W x, one row per sample and axis
/// (docs/identification.md §3).
struct LinearSystem {
  Eigen::MatrixXd W;
  Eigen::VectorXd y;
  Eigen::VectorXd slider_rate;  ///< ḣᵢ of each row
  Eigen::VectorXd guide_load;   ///< |f_P(π₀)| of each row (0 without a μ_P column)
  Eigen::VectorXd col_scale;    ///< ‖W_k‖ (1 for a zero column)
};

/// The columns β, then the friction columns of `linear` (slider Coulomb σ(ḣ),
/// viscous ḣ, μ_P |f_P(π₀)| σ(ḣ)), then −τ when the gain is identified; y the
/// measurement less the constant (payload) part. τ logs with a known gain are
/// converted with the guess's efficiency.
LinearSystem build_linear_system(const IdentificationData& data, const LinearEstimate& linear,
                                 const Eigen::Matrix<double, kStandardCount, 1>& pi_nominal, int columns) {
  const BaseParameters& base = linear.base;
  const int r = base.rank;
  const std::size_t N = data.regressors.size();
  const double lead_gain = gain_per_efficiency(data.guess);
  LinearSystem system;
  Eigen::MatrixXd& W = system.W;
  Eigen::VectorXd& y = system.y;
  W.resize(static_cast<Eigen::Index>(3 * N), columns);
  y.resize(static_cast<Eigen::Index>(3 * N));
  system.slider_rate.resize(static_cast<Eigen::Index>(3 * N));
  system.guide_load.resize(static_cast<Eigen::Index>(3 * N));
  for (std::size_t s = 0; s < N; ++s) {
    const SampleRegressor& g = data.regressors[s];
    for (int i = 0; i < 3; ++i) {
      const Eigen::Index row = static_cast<Eigen::Index>(3 * s + i);
      for (int b = 0; b < r; ++b) W(row, b) = g.rows(kRowF + i, base.base_index[b]);
      const double sg = friction_sign_at_velocity(linear.friction_structure.prismatic, g.hd[i]);
      system.slider_rate[row] = g.hd[i];
      system.guide_load[row] = 0;
      int c = r;
      for (int k : linear.friction_columns) {
        if (k == 0) W(row, c++) = sg;
        if (k == 1) W(row, c++) = g.hd[i];
        if (k == 2) {
          const double fx = g.rows.row(kRowP + 2 * i).head<kStandardCount>().dot(pi_nominal) + g.rows(kRowP + 2 * i, kStandardCount);
          const double fy = g.rows.row(kRowP + 2 * i + 1).head<kStandardCount>().dot(pi_nominal) + g.rows(kRowP + 2 * i + 1, kStandardCount);
          system.guide_load[row] = std::hypot(fx, fy);
          W(row, c++) = system.guide_load[row] * sg;
        }
      }
      const double meas = data.measured[s][i];
      if (linear.drive_gain_identifiable) {
        W(row, c) = -meas;
        y[row] = -g.rows(kRowF + i, kStandardCount);
      } else {
        y[row] = (data.torque ? meas * lead_gain * data.guess.actuator.efficiency : meas) - g.rows(kRowF + i, kStandardCount);
      }
    }
  }
  return system;
}

/// The slider's v_ε of tanh(ḣ/v_ε) chosen from the data (docs/identification.md
/// §3): fit_smoothing_velocity, then the Coulomb and μ_P columns rebuilt with
/// it; a minimum at the end of the searched range is reported.
void choose_smoothing_velocity(LinearSystem& system, LinearEstimate& linear) {
  std::vector<Eigen::Index> switching;  // the columns built on tanh(ḣ/v_ε)
  Eigen::Index c = linear.base.rank;
  for (int k : linear.friction_columns) {
    if (k == 0 || k == 2) switching.push_back(c);
    ++c;
  }
  const SmoothingVelocityFit fit =
      fit_smoothing_velocity(system.W, system.y, switching, system.slider_rate, system.guide_load);
  linear.friction_structure.prismatic.smoothing_velocity_m_s = fit.velocity_m_s;
  linear.smoothing_velocity_resolved = fit.resolved;
  for (Eigen::Index row = 0; row < system.W.rows(); ++row) {
    const double sg = std::tanh(system.slider_rate[row] / fit.velocity_m_s);
    system.W(row, switching[0]) = sg;
    if (switching.size() > 1) system.W(row, switching[1]) = system.guide_load[row] * sg;
  }
  if (!fit.resolved) {
    std::ostringstream why;
    why.precision(3);
    why << "prismatic.smoothing_velocity: the data do not resolve v_ε of tanh(ḣ/v_ε) (best " << fit.velocity_m_s
        << " m/s, at the end of the searched " << kSmoothingVelocityMin << "–" << kSmoothingVelocityMax
        << " m/s); used as found";
    linear.not_identifiable.push_back(why.str());
  }
}

/// The WLS solution of y ≈ W x with the rows of axis j weighted by
/// inv_sigma_j, on unit-scaled columns (col_scale); `normal_inverse`, when
/// given, gets (Wᵀ Σ⁻¹ W)⁻¹ in the unscaled units.
Eigen::VectorXd solve_weighted(const LinearSystem& system, const Vec3<double>& inv_sigma,
                               Eigen::MatrixXd* normal_inverse) {
  const Eigen::VectorXd& col_scale = system.col_scale;
  const Eigen::Index p1 = system.W.cols();
  const Eigen::MatrixXd Ws = system.W * col_scale.cwiseInverse().asDiagonal();
  Eigen::VectorXd w(system.W.rows());
  for (Eigen::Index row = 0; row < system.W.rows(); ++row) w[row] = inv_sigma[static_cast<int>(row % 3)];
  const Eigen::MatrixXd Ww = w.asDiagonal() * Ws;
  const Eigen::MatrixXd A = Ww.transpose() * Ww;
  const Eigen::VectorXd bvec = Ww.transpose() * (w.asDiagonal() * system.y);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  Eigen::VectorXd x = ldlt.solve(bvec);
  if (normal_inverse) {
    *normal_inverse = col_scale.cwiseInverse().asDiagonal() * ldlt.solve(Eigen::MatrixXd::Identity(p1, p1)) *
                      col_scale.cwiseInverse().asDiagonal();
  }
  return Eigen::VectorXd(x.cwiseQuotient(col_scale));
}

/// σ_max/σ_min of W S⁻¹, S the column norms, from the SVD of R of its QR
/// factors (the same singular values): forming (W S⁻¹)ᵀ(W S⁻¹) would square
/// the conditioning, so a rank-deficient W with no exactly zero column came
/// out near 1/√ε ≈ 7·10⁷ instead of ≥ 1/ε (found in review).
double condition_number(const LinearSystem& system) {
  const Eigen::MatrixXd Ws = system.W * system.col_scale.cwiseInverse().asDiagonal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Ws);
  const Eigen::Index p = Ws.cols();
  const Eigen::MatrixXd R = qr.matrixQR().topRows(p).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(R);
  const Eigen::VectorXd sv = svd.singularValues();
  return sv[0] / sv[sv.size() - 1];
}

/// Per-axis σ_j of the residual of x: Gautier & Poignet 2001, σ_j² = ‖ρ_j‖² /
/// (N − p/3) (p shared by three axes).
Vec3<double> noise_sigma(const LinearSystem& system, const Eigen::VectorXd& x) {
  const std::size_t N = static_cast<std::size_t>(system.W.rows() / 3);
  const int p1 = static_cast<int>(system.W.cols());
  const Eigen::VectorXd rho = system.y - system.W * x;
  Vec3<double> sigma;
  for (int i = 0; i < 3; ++i) {
    double ss = 0;
    for (std::size_t s = 0; s < N; ++s) ss += rho[static_cast<Eigen::Index>(3 * s + i)] * rho[static_cast<Eigen::Index>(3 * s + i)];
    sigma[i] = std::sqrt(ss / (static_cast<double>(N) - p1 / 3.0));
  }
  return sigma;
}

/// Initial full π: the nominal values moved the least (in relative units)
/// onto the stage-1 base parameters, π = π₀ + S (KS)ᵀ((KS)(KS)ᵀ)⁻¹ (β̂ − Kπ₀);
/// a body the projection moved off the consistent set keeps its nominal value.
Eigen::Matrix<double, kStandardCount, 1> project_onto_base_parameters(
    const BaseParameters& base, const Eigen::Matrix<double, kStandardCount, 1>& pi_nominal,
    const Eigen::VectorXd& beta1) {
  const Eigen::VectorXd S = relative_scale(pi_nominal);
  const Eigen::MatrixXd KS = base.K * S.asDiagonal();
  const Eigen::VectorXd rhs = beta1 - base.K * pi_nominal;
  const Eigen::VectorXd z = KS.transpose() * (KS * KS.transpose()).ldlt().solve(rhs);
  const Eigen::Matrix<double, kStandardCount, 1> candidate = pi_nominal + S.asDiagonal() * z;
  Eigen::Matrix<double, kStandardCount, 1> pi = candidate;
  double th[10];
  if (!log_cholesky_from_standard(candidate.data() + kPlatformOffset, th)) {
    pi.segment<10>(kPlatformOffset) = pi_nominal.segment<10>(kPlatformOffset);
  }
  const std::array<double, 10> rod = rod_as_body(candidate.data());
  if (!log_cholesky_from_standard(rod.data(), th) || candidate[kRodOffset + 1] <= 0) {
    pi.segment<8>(kRodOffset) = pi_nominal.segment<8>(kRodOffset);
  }
  if (!(candidate[kSliderIndex] > 0)) pi[kSliderIndex] = pi_nominal[kSliderIndex];
  if (!(candidate[kRotorIndex] >= 0)) pi[kRotorIndex] = std::max(pi_nominal[kRotorIndex], 0.0);
  return pi;
}

/// Essential friction parameters, first pass (stage 1): a coefficient whose
/// stage-1 σ/value exceeds 30 % (or that comes out ≤ 0) is not identifiable
/// from this motion and is held at the robot file's value before stage 2, so
/// LM does not slide it down the valley it shares with the others (for the
/// load-dependent slider μ: when |f_P| hardly varies, μ|f_P| σ(ḣ) is nearly
/// the Coulomb column σ(ḣ) — the chen2021 case, docs/identification.md §3, §7).
void hold_unidentifiable_friction(const LinearSystem& system, int logs, LinearEstimate& linear) {
  const int r = linear.base.rank;
  const Eigen::VectorXd& x1 = linear.solution;
  int c = r;
  // friction_columns ascend, so the reasons come in kFrictionNames order.
  for (int k : linear.friction_columns) {
    const double rel = std::sqrt(std::max(linear.covariance(c, c), 0.0)) / std::abs(x1[c]);
    if (!(x1[c] > 0) || !(rel <= 0.3)) {
      linear.friction_held[static_cast<std::size_t>(k)] = true;
      std::ostringstream why;
      why.precision(3);
      why << kFrictionNames[k] << ": not identifiable from this motion (stage 1: value " << x1[c] << ", σ/value "
          << rel;
      if (k == 2 && linear.friction_columns.front() == 0) {
        const Eigen::VectorXd a = system.W.col(r), b = system.W.col(c);
        why << "; its column |f_P| σ(ḣ) has correlation " << std::setprecision(6) << a.dot(b) / (a.norm() * b.norm())
            << " with the Coulomb column σ(ḣ): the slider load hardly varies along "
            << (logs > 1 ? "these motions" : "this motion")
            << "; a second log with a known, different payload separates them";
      }
      why << "); held at the robot file's value";
      linear.not_identifiable.push_back(why.str());
    }
    ++c;
  }
}

// ---- Stage 2 ---------------------------------------------------------------------

/// Stage 2's least-squares problem (docs/identification.md §3): what the cost
/// functions share, the parameter blocks Ceres works on (π itself — F and the
/// reactions are linear in it —, friction η, drive-gain η), the null-space
/// pull and what is held. Ceres keeps the blocks' addresses: not copyable.
struct FullModelProblem {
  Problem problem;
  // The parameter blocks. ceres::Covariance orders its columns by the blocks'
  // addresses (it sorts them by pointer), so their order here (members lie at
  // increasing addresses) fixes the covariance's round-off: η_g, η, π is the
  // order the σ have been computed in since before the stages were split.
  double eta_g[kGain];
  double eta_f[kFrictionCount];
  double pi_block[kStandardCount];
  /// w P_N S⁻¹ of the pull w P_N S⁻¹ (π − π_start) on the directions F cannot
  /// see (null space of K, relative units): keeps them defined without touching β.
  Eigen::MatrixXd prior_P;
  Eigen::Matrix<double, kStandardCount, 1> pi_start;
  std::optional<double> rod_com_bound;  ///< c_b of the active rod-COM bound
  bool rotor_at_bound{false};           ///< J_m (2π/P)² held at its bound 0
  bool efficiency_at_bound{false};      ///< the identified efficiency held at its bound 1
  bool gain_free{false};
  const IdentificationOptions* options{nullptr};

  /// At `linear`'s start, the coefficients stage 1 held at the robot file's value.
  FullModelProblem(const IdentificationData& data, const LinearEstimate& linear, const IdentificationOptions& o)
      : pi_start(linear.pi_start), gain_free(linear.drive_gain_identifiable), options(&o) {
    const double lead_gain = gain_per_efficiency(data.guess);
    problem.regressors = &data.regressors;
    problem.measured = &data.measured;
    problem.torque = data.torque;
    problem.gain_per_efficiency = lead_gain;
    problem.gain_reference = lead_gain * data.guess.actuator.efficiency;
    problem.structure = linear.friction_structure;
    problem.free = linear.friction_identified;
    problem.fixed = friction_values(linear.friction_structure);
    problem.static_excess = linear.friction_structure.prismatic.law == FrictionLaw::kCoulombViscousStatic;
    if (problem.static_excess) problem.fixed[3] = static_excess_of(linear.friction_structure);
    for (int k = 0; k < kFrictionCount; ++k) {
      if (linear.friction_held[static_cast<std::size_t>(k)]) {
        problem.free[static_cast<std::size_t>(k)] = false;
        problem.fixed[static_cast<std::size_t>(k)] = held_value(data, k);
      }
    }
    problem.inv_sigma = linear.noise_sigma_N.cwiseInverse();
    for (int k = 0; k < kStandardCount; ++k) pi_block[k] = pi_start[k];
    for (int k = 0; k < kFrictionCount; ++k) {
      eta_f[k] = linear.friction_identified[static_cast<std::size_t>(k)] ? std::log(start_value(linear, k)) : 0.0;
    }
    eta_g[0] = std::log(linear.efficiency_start);
    const RelativeBaseMap map = relative_base_map(linear.base, pi_start);
    prior_P = o.null_space_weight *
              (Eigen::MatrixXd::Identity(kStandardCount, kStandardCount) - map.Ks_pinv * map.Ks) *
              map.S.cwiseInverse().asDiagonal();
    for (int i = 0; i < kStandardCount; ++i) {
      for (int k = 0; k < kStandardCount; ++k) {
        if (std::abs(prior_P(i, k) * map.S[k]) < 1e-14) prior_P(i, k) = 0;
      }
    }
  }
  FullModelProblem(const FullModelProblem&) = delete;

  /// exp(η_k) at stage 2's start: the coefficient, or under static_excess
  /// for μ_s the excess over μ's start (half of μ's when the starts give
  /// none: friction_structure's μ_s = 1.5 μ).
  double start_value(const LinearEstimate& linear, int k) const {
    const double v = linear.friction_start[static_cast<std::size_t>(k)];
    if (!(problem.static_excess && k == 3)) return v;
    const double excess = v - linear.friction_start[2];
    return excess > 0 ? excess : 0.5 * linear.friction_start[2];
  }

  /// The value a coefficient is held at: the robot file's (under
  /// static_excess for μ_s the file's excess over its μ).
  double held_value(const IdentificationData& data, int k) const {
    if (problem.static_excess && k == 3) return static_excess_of(data.robot.friction);
    return friction_values(data.robot.friction)[static_cast<std::size_t>(k)];
  }
  FullModelProblem& operator=(const FullModelProblem&) = delete;

  /// At the point and with the weights and holds `fit` ended with.
  void restore(const FullModelFit& fit) {
    problem.free = fit.friction_free;
    problem.fixed = fit.friction_fixed;
    problem.inv_sigma = fit.residual_weight;
    for (int k = 0; k < kStandardCount; ++k) pi_block[k] = fit.pi[k];
    for (int k = 0; k < kFrictionCount; ++k) eta_f[k] = fit.friction_log[static_cast<std::size_t>(k)];
    eta_g[0] = fit.efficiency_log;
    rod_com_bound = fit.rod_com_bound_m;
    rotor_at_bound = fit.rotor_at_bound;
    efficiency_at_bound = fit.efficiency_at_bound;
  }

  /// Which friction coefficients are held: a SubsetManifold (or the whole block constant).
  void hold_friction(ceres::Problem& cp) {
    std::vector<int> constant;
    for (int k = 0; k < kFrictionCount; ++k) {
      if (!problem.free[static_cast<std::size_t>(k)]) constant.push_back(k);
    }
    if (static_cast<int>(constant.size()) == kFrictionCount) {
      cp.SetParameterBlockConstant(eta_f);
    } else if (!constant.empty()) {
      cp.SetManifold(eta_f, new ceres::SubsetManifold(kFrictionCount, constant));
    }
  }

  /// The bounds stage 2 keeps by an active set (docs/identification.md §3,
  /// Physical validity): the fit runs free; if it ends outside one, the
  /// parameter is put on the violated side and the fit re-run with it held
  /// there (HeldBounds; the efficiency's η_g constant) — the optimum on the
  /// feasible set when the cost is near-quadratic there (KKT: a bound stays
  /// active iff the free optimum lies beyond it). The bounds: the rod COM
  /// 0 ≤ c_x = h_x/m ≤ l, the reflected rotor mass J_m (2π/P)² ≥ 0 and the
  /// screw efficiency exp(η_g) ≤ 1 (what a robot file requires,
  /// parameter_check.hpp; every valid file, the truth too, satisfies them).
  /// (Ceres' own box bounds do not serve: the COM bound is on a ratio, with
  /// (u = l m − h_x, h_x) as box-bounded unknowns LM wandered far off, and
  /// with a bound on J_m or η_g active LM crept along it for 140–170
  /// iterations, 5–10× the free fit's, and stopped unconverged.)
  void hold_bounds(ceres::Problem& cp) {
    if (rod_com_bound || rotor_at_bound) cp.SetManifold(pi_block, new HeldBounds(rod_com_bound, rotor_at_bound));
    if (!gain_free || efficiency_at_bound) cp.SetParameterBlockConstant(eta_g);
  }

  /// The least-squares problem on every `stride`-th sample (residual blocks
  /// of options.samples_per_block samples) and how many samples it has.
  std::pair<std::unique_ptr<ceres::Problem>, std::size_t> build(std::size_t stride) {
    auto cp = std::make_unique<ceres::Problem>();
    const std::size_t N = problem.regressors->size();
    const std::size_t block = static_cast<std::size_t>(std::max(1, options->samples_per_block));
    std::vector<int> samples;
    for (std::size_t s = 0; s < N; s += stride) samples.push_back(static_cast<int>(s));
    for (std::size_t a = 0; a < samples.size(); a += block) {
      const std::size_t b = std::min(samples.size(), a + block);
      auto* cost = new ForceResidual(&problem, std::vector<int>(samples.begin() + static_cast<std::ptrdiff_t>(a),
                                                               samples.begin() + static_cast<std::ptrdiff_t>(b)),
                                     std::sqrt(static_cast<double>(stride)));
      ceres::LossFunction* loss = options->huber ? new ceres::HuberLoss(options->huber_scale) : nullptr;
      cp->AddResidualBlock(cost, loss, pi_block, eta_f, eta_g);
    }
    auto* prior = new NullSpacePrior;
    prior->P = prior_P;
    prior->pi0 = pi_start;
    prior->problem = &problem;
    cp->AddResidualBlock(new ceres::AutoDiffCostFunction<NullSpacePrior, kStandardCount, kStandardCount>(prior),
                         nullptr, pi_block);
    hold_friction(*cp);
    hold_bounds(*cp);
    return std::make_pair(std::move(cp), samples.size());
  }

  /// The friction coefficients at the current η (the held ones fixed).
  std::array<double, kFrictionCount> friction_now() const {
    std::array<double, kFrictionCount> values{};
    friction_coefficients(problem, eta_f, values.data());
    return values;
  }

  /// residual_sum_of_squares at the current point.
  Vec3<double> residual_ss(const IdentificationData& data) const {
    double pi_now[kStandardCount];
    problem.inertial(pi_block, pi_now);
    const std::array<double, kFrictionCount> values = friction_now();
    return residual_sum_of_squares(data, pi_now, friction_from_values(problem.structure, values.data()),
                                   problem.gain_per_efficiency * std::exp(eta_g[0]));
  }
};

/// ceres::Covariance as stage 2 uses it (docs/identification.md §3).
ceres::Covariance::Options covariance_options(const IdentificationOptions& options) {
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  co.num_threads = options.num_threads;
  return co;
}

/// Levenberg–Marquardt (DENSE_QR) as stage 2 runs it, over several solves.
class LevenbergMarquardt {
 public:
  /// Long logs (those solved decimated first) stop at a relative cost change
  /// of 1e-10, on the decimated and on the full problem: with the residuals
  /// in σ units the cost is χ²/2 ≈ 3N/2, so the step left is < 1e-10 · 3N/2
  /// ≈ 5e-6 (N = 30 000) in χ² — far below the Δχ² = 1 of one σ. Short logs
  /// (the noise-free tests' exact recovery) go to 1e-15.
  LevenbergMarquardt(const IdentificationOptions& options, bool long_log) {
    so_.minimizer_type = ceres::TRUST_REGION;
    so_.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so_.linear_solver_type = ceres::DENSE_QR;
    so_.max_num_iterations = options.max_iterations;
    so_.num_threads = options.num_threads;
    so_.function_tolerance = long_log ? 1e-10 : 1e-15;
    so_.gradient_tolerance = 1e-18;
    so_.parameter_tolerance = 1e-15;
    so_.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
    so_.minimizer_progress_to_stdout = options.verbose;
    if (options.progress) {
      progress_ = std::make_unique<ProgressCallback>(options.progress, iterations_);
      so_.callbacks.push_back(progress_.get());
    }
  }

  /// Each later solve starts from the previous one's trust radius: π has
  /// weakly seen, correlated directions whose small eigenvalues of JᵀJ the LM
  /// damping μ diag(JᵀJ) swamps at Ceres' initial radius (1e4), so LM would
  /// creep toward a nearby optimum, the radius growing ×3 per step. (The
  /// decimated problem has the full one's JᵀJ scale, so its radius carries
  /// over too.)
  void solve(ceres::Problem& problem) {
    if (!summary_.iterations.empty()) {
      so_.initial_trust_region_radius = std::max(summary_.iterations.back().trust_region_radius, 1e4);
    }
    ceres::Solve(so_, &problem, &summary_);
    iterations_ += static_cast<int>(summary_.iterations.size());
  }

  [[nodiscard]] const ceres::Solver::Summary& summary() const { return summary_; }
  [[nodiscard]] int iterations() const { return iterations_; }

 private:
  /// Reports each LM iteration to IdentificationOptions::progress (stage 2 of 5).
  class ProgressCallback : public ceres::IterationCallback {
   public:
    ProgressCallback(std::function<void(double, const std::string&)> report, const int& done)
        : report_(std::move(report)), done_(done) {}
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
      report_(0.4, "stage 2: Ceres, " + std::to_string(done_ + summary.iteration) + " iterations");
      return ceres::SOLVER_CONTINUE;
    }

   private:
    std::function<void(double, const std::string&)> report_;
    const int& done_;  ///< iterations of the earlier solves
  };

  std::unique_ptr<ProgressCallback> progress_;
  ceres::Solver::Options so_;
  ceres::Solver::Summary summary_;
  int iterations_{0};
};

/// Essential parameters, second pass: friction coefficients whose %σ exceeds
/// 30 % (or that collapsed toward 0) are fixed at the robot file's value and
/// the rest re-identified (FloBaRoID / Díaz-Rodríguez 2010 practice). On the
/// decimated problem (residuals × √stride) σ is that of the full log up to the
/// rounding of N/stride: σ_full = σ √(n_coarse stride / N). Returns whether
/// any was dropped.
[[nodiscard]] bool drop_unidentifiable_friction(FullModelProblem& m, ceres::Problem& cp, std::size_t coarse_samples,
                                                std::size_t stride, const IdentificationData& data,
                                                const LinearEstimate& linear, FullModelFit& fit) {
  ceres::Covariance covariance(covariance_options(*m.options));
  std::vector<std::pair<const double*, const double*>> pairs{{m.eta_f, m.eta_f}};
  double Cf[kFrictionCount * kFrictionCount] = {};
  bool changed = false;
  const double to_full = std::sqrt(static_cast<double>(coarse_samples * stride) /
                                   static_cast<double>(data.regressors.size()));
  if (covariance.Compute(pairs, &cp) && covariance.GetCovarianceBlock(m.eta_f, m.eta_f, Cf)) {
    for (int k = 0; k < kFrictionCount; ++k) {
      if (!m.problem.free[static_cast<std::size_t>(k)]) continue;
      const double sd_eta = to_full * std::sqrt(std::max(Cf[k * kFrictionCount + k], 0.0));
      const bool collapsed = std::exp(m.eta_f[k]) < 1e-3 * m.start_value(linear, k);
      if (sd_eta > 0.3 || collapsed) {
        m.problem.free[static_cast<std::size_t>(k)] = false;
        // v_ε stays at stage 1's choice from the data; a coefficient at the file's value.
        const bool smoothing = k == 6;
        m.problem.fixed[static_cast<std::size_t>(k)] = smoothing ? linear.friction_start[6] : m.held_value(data, k);
        fit.not_identifiable.push_back(std::string(kFrictionNames[k]) +
                                       ": not identifiable from this motion (σ/value " +
                                       std::to_string(collapsed ? INFINITY : sd_eta) + " > 0.3); held at " +
                                       (smoothing                            ? "stage 1's choice"
                                        : m.problem.static_excess && k == 3 ? "the robot file's excess over mu"
                                                                            : "the robot file's value"));
        fit.friction_dropped[static_cast<std::size_t>(k)] = true;
        changed = true;
      }
    }
  }
  return changed;
}

/// The bounds of FullModelProblem::hold_bounds, checked on the full-log
/// optimum (the decimated one does not pin the rod/slider split: −2.65 m on
/// huang2025's 30 s log, 0.36 m on the full log): each violated one is held
/// at its bound and reported. Returns whether any was (the caller re-fits).
[[nodiscard]] bool hold_violated_bounds(FullModelProblem& m, ceres::Problem& cp, double rod_length_m,
                                        FullModelFit& fit) {
  bool changed = false;
  const double c_x = m.pi_block[kRodOffset + 1] / m.pi_block[kRodOffset];
  if (!m.rod_com_bound && (c_x > rod_length_m || c_x < 0)) {
    m.rod_com_bound = c_x > rod_length_m ? rod_length_m : 0.0;
    m.pi_block[kRodOffset + 1] = *m.rod_com_bound * m.pi_block[kRodOffset];
    std::ostringstream why;
    why.precision(3);
    why << "rod.com: the free fit put the rod COM at " << c_x << " m, off the rod [0, " << rod_length_m
        << "] (the rod/slider mass split is seen only through friction); fitted on the bound c_x = "
        << *m.rod_com_bound << " m";
    fit.not_identifiable.push_back(why.str());
    changed = true;
  }
  if (!m.rotor_at_bound && m.pi_block[kRotorIndex] < 0) {
    std::ostringstream why;
    why.precision(3);
    why << "rotor.m_reflected: the free fit gave " << m.pi_block[kRotorIndex]
        << " kg (a negative rotor inertia, within the noise of a small rotor); fitted on the bound 0";
    fit.not_identifiable.push_back(why.str());
    m.rotor_at_bound = true;
    m.pi_block[kRotorIndex] = 0;
    changed = true;
  }
  if (m.gain_free && !m.efficiency_at_bound && m.eta_g[0] > 0) {
    std::ostringstream why;
    why.precision(6);
    why << "actuator.efficiency: the free fit gave " << std::exp(m.eta_g[0])
        << " > 1 (a robot file's efficiency is in (0, 1]); fitted on the bound 1";
    fit.not_identifiable.push_back(why.str());
    m.efficiency_at_bound = true;
    m.eta_g[0] = 0;
    changed = true;
  }
  if (changed) m.hold_bounds(cp);
  return changed;
}

/// Stage 2's solves (docs/identification.md §3): LM on the decimated log, σ_j
/// re-estimated and re-solved, unidentifiable coefficients dropped, LM on the
/// full log, the rod-COM bound.
void solve_full_model(FullModelProblem& m, const IdentificationData& data, const LinearEstimate& linear,
                      const IdentificationOptions& options, FullModelFit& fit) {
  const std::size_t N = data.regressors.size();
  // Decimation: the LM iterations run on every `stride`-th sample (about
  // options.decimated_samples of them), then LM continues on the full log from
  // that point to the same tolerances, so the estimate is the full-data
  // optimum; the covariance is that of the full log.
  const std::size_t stride =
      options.decimated_samples > 0
          ? std::max<std::size_t>(1, N / static_cast<std::size_t>(options.decimated_samples))
          : 1;
  auto [cp, coarse_samples] = m.build(stride);
  int n_free = linear.base.rank + (linear.drive_gain_identifiable ? 1 : 0);  // σ_j: the directions F sees
  for (bool f : linear.friction_identified) n_free += f ? 1 : 0;
  LevenbergMarquardt lm(options, stride > 1);
  lm.solve(*cp);
  // Re-weight with σ_j of the full model (stage 1's constant-friction fit
  // overestimates them; Gautier & Poignet's σ_j² = ‖ρ_j‖²/(N − p/3)) and polish.
  const Vec3<double> ss = m.residual_ss(data);
  Vec3<double> sigma2;
  for (int i = 0; i < 3; ++i) sigma2[i] = std::sqrt(ss[i] / (static_cast<double>(N) - n_free / 3.0));
  if (sigma2.minCoeff() > 1e-9 * std::max(1.0, linear.noise_sigma_N.maxCoeff())) {
    m.problem.inv_sigma = sigma2.cwiseInverse();
    lm.solve(*cp);
  }
  if (options.covariance && drop_unidentifiable_friction(m, *cp, coarse_samples, stride, data, linear, fit)) {
    m.hold_friction(*cp);
    lm.solve(*cp);
  }
  if (stride > 1) {
    // LM on the full log from the decimated optimum (typically 1–3 iterations).
    cp = m.build(1).first;
    lm.solve(*cp);
  }
  // Each re-fit with a bound held can push another across its bound (at most
  // three bounds, each held once).
  for (int pass = 0; pass < 3 && hold_violated_bounds(m, *cp, data.guess.rod_length_m, fit); ++pass) lm.solve(*cp);
  fit.iterations = lm.iterations();
  fit.report = lm.summary().BriefReport();
  fit.converged = lm.summary().termination_type == ceres::CONVERGENCE;
  fit.noise_sigma_N = m.problem.inv_sigma.cwiseInverse();
}

// ---- Physically consistent bodies --------------------------------------------------

/// Log-Cholesky coordinates of the three bodies (inertial_from_blocks): the
/// platform's θ, the rod's θ without t₂, t₃ (COM on the rod axis), then
/// (log m_s, m_rotor).
struct LogCholeskyBodies {
  double platform[kThetaPlatform];
  double rod[kThetaRod];
  double extra[kExtra];
};

/// θ of a platform and a rod body (10 values each, m h I), or nothing when
/// either pseudo-inertia is not ≻ 0.
std::optional<LogCholeskyBodies> log_cholesky_bodies(const double* platform, const double* rod,
                                                     double log_slider_mass, double rotor) {
  LogCholeskyBodies theta;
  double th[10];
  if (!log_cholesky_from_standard(platform, theta.platform) || !log_cholesky_from_standard(rod, th)) {
    return std::nullopt;
  }
  for (int k = 0; k < kThetaRod; ++k) theta.rod[k] = th[k];
  theta.extra[0] = log_slider_mass;
  theta.extra[1] = rotor;
  return theta;
}

/// The smallest eigenvalue of a body's COM second-moment matrix
/// Σ_C = ½ tr(I_O) 1 − I_O − h hᵀ/m, per kg (Wensing et al. 2018 eq. (6)).
double smallest_moment_per_kg(const double* body) {
  const Vec3<double> h(body[1], body[2], body[3]);
  Mat3<double> I_O;
  I_O << body[4], body[7], body[8], body[7], body[5], body[9], body[8], body[9], body[6];
  const Mat3<double> sc = 0.5 * I_O.trace() * Mat3<double>::Identity() - I_O - h * h.transpose() / body[0];
  return Eigen::SelfAdjointEigenSolver<Mat3<double>>(sc).eigenvalues()[0] / body[0];
}

/// The second start of the consistent fit: stage 2's π clipped onto the
/// consistent set (clip_to_consistent; floor 1e-6 of the guess's smallest COM
/// second moment per kg), the rod COM on the rod. Masses the free fit left ≤ 0
/// (the split is weakly seen) start at a tenth of the guess's; the fit moves them.
std::optional<LogCholeskyBodies> clipped_stage2_start(const double* pi_hat,
                                                      const Eigen::Matrix<double, kStandardCount, 1>& pi_init,
                                                      double rod_length_m) {
  const std::array<double, 10> rod_init = rod_as_body(pi_init.data());
  const std::array<double, 10> rod_hat = rod_as_body(pi_hat);
  double P_hat[10], L_hat[10], P_start[10], L_start[10];
  std::copy(pi_hat, pi_hat + 10, P_hat);
  std::copy(rod_hat.begin(), rod_hat.end(), L_hat);
  P_hat[0] = std::max(P_hat[0], 0.1 * pi_init[kPlatformOffset]);
  L_hat[0] = std::max(L_hat[0], 0.1 * pi_init[kRodOffset]);
  clip_to_consistent(P_hat, 1e-6 * smallest_moment_per_kg(pi_init.data()), P_start);
  clip_to_consistent(L_hat, 1e-6 * smallest_moment_per_kg(rod_init.data()), L_start);
  L_start[1] = std::clamp(L_start[1], 0.0, rod_length_m * L_start[0]);
  return log_cholesky_bodies(P_start, L_start, std::log(std::max(pi_hat[kSliderIndex], 0.1 * pi_init[kSliderIndex])),
                             pi_hat[kRotorIndex]);
}

/// The misfit's metric C_β^{-1/2} (Wensing et al. 2018 §III, the likelihood
/// view of consistent identification): ‖C_β^{-1/2}(Kπ − β̂)‖² ≈ the rise of the
/// force χ² the consistent point costs (Gauss–Newton: C_β = (JᵀJ)⁻¹ in β).
/// Per-β σ alone (a diagonal metric) ignores the strong correlations of
/// the weakly seen β and let the fit miss them by ~18 σ along directions
/// the forces see (huang2025 30 s: held-out 1.55× noise).
/// Computed on the correlation matrix (diag 1) with an eigenvalue floor
/// 1e-6 (so the metric stretches no direction by more than 10³ over the
/// per-β σ: at 1e-12, chen2021's near-collinear β drove LM to NaN).
Eigen::MatrixXd data_metric(const Eigen::MatrixXd& cov_beta, const Eigen::VectorXd& sb) {
  Eigen::MatrixXd whiten = sb.cwiseInverse().asDiagonal();
  if (cov_beta.rows() == sb.size()) {
    const Eigen::MatrixXd corr = sb.cwiseInverse().asDiagonal() * cov_beta * sb.cwiseInverse().asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(corr);
    const double floor = 1e-6 * std::max(eig.eigenvalues().maxCoeff(), 1e-300);
    const Eigen::VectorXd inv_sqrt = eig.eigenvalues().cwiseMax(floor).cwiseSqrt().cwiseInverse();
    whiten = inv_sqrt.asDiagonal() * eig.eigenvectors().transpose() * sb.cwiseInverse().asDiagonal();
  }
  return whiten;
}

/// The consistent fit from `start` (moved inside the floors and the COM
/// bound: Ceres refuses an infeasible start), bounded around the guess's θ;
/// returns the final cost.
double fit_consistent_from(const ConsistentFit& cost, const LogCholeskyBodies& guess, double rod_length_m,
                           LogCholeskyBodies& start) {
  double* thP = start.platform;
  double* thL = start.rod;
  double* ex = start.extra;
  constexpr double kStartShrink = 6.9;  // just inside ln 1000, below
  for (int k = 0; k < 3; ++k) {
    thP[1 + k] = std::max(thP[1 + k], guess.platform[1 + k] - kStartShrink);
    thL[1 + k] = std::max(thL[1 + k], guess.rod[1 + k] - kStartShrink);
  }
  thL[7] = std::clamp(thL[7], 0.0, rod_length_m);
  ex[1] = std::max(ex[1], 0.0);
  thP[0] = std::max(thP[0], guess.platform[0] + 0.5 * std::log(0.1) + 1e-9);
  thL[0] = std::max(thL[0], guess.rod[0] + 0.5 * std::log(0.1) + 1e-9);
  ex[0] = std::max(ex[0], guess.extra[0] + std::log(0.1) + 1e-9);
  ceres::Problem cq;
  cq.AddResidualBlock(new ceres::AutoDiffCostFunction<ConsistentFit, ceres::DYNAMIC, kThetaPlatform, kThetaRod,
                                                      kExtra>(new ConsistentFit(cost), cost.rank + kStandardCount + 6),
                      nullptr, thP, thL, ex);
  // No body may degenerate into a plane or a line (d → −∞, J only
  // semi-definite: a robot file load_robot rejects, parameter_check.hpp):
  // each log-diagonal stays within ln 1000 of the initial guess's, i.e. each
  // Cholesky factor ≥ 1e-3 of the guess's and Σ_kk ≥ 1e-6 of it.
  constexpr double kMaxShrink = 6.907755278982137;  // ln 1000
  for (int k = 0; k < 3; ++k) {
    cq.SetParameterLowerBound(thP, 1 + k, guess.platform[1 + k] - kMaxShrink);
    cq.SetParameterLowerBound(thL, 1 + k, guess.rod[1 + k] - kMaxShrink);
  }
  // No body lighter than a tenth of its guess (m = exp(2α); the slider's
  // exp(extra₀)): the masses are split only through friction, and on
  // chen2021 one seed's fit otherwise slid the platform and rod masses to
  // ~1e-9 kg, a COM 80 m away and a pseudo-inertia lost to round-off.
  const double kMinMassLog = std::log(0.1);
  cq.SetParameterLowerBound(thP, 0, guess.platform[0] + 0.5 * kMinMassLog);
  cq.SetParameterLowerBound(thL, 0, guess.rod[0] + 0.5 * kMinMassLog);
  cq.SetParameterLowerBound(ex, 0, guess.extra[0] + kMinMassLog);
  // The rod COM on the rod, as the robot file requires (t₁ = c_x, frame L).
  cq.SetParameterLowerBound(thL, 7, 0.0);
  cq.SetParameterUpperBound(thL, 7, rod_length_m);
  // The reflected rotor mass J_m (2π/P)² ≥ 0 (actuator.rotor_inertia ≥ 0):
  // a machine with a small rotor otherwise scatters below 0 with the noise.
  cq.SetParameterLowerBound(ex, 1, 0.0);
  ceres::Solver::Options so;
  so.max_num_iterations = 500;
  so.function_tolerance = 1e-16;
  so.gradient_tolerance = 1e-20;
  so.parameter_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &cq, &summary);
  if (summary.termination_type == ceres::FAILURE) {
    throw std::runtime_error("identify: the physically consistent fit failed: " + summary.message);
  }
  return std::isfinite(summary.final_cost) ? summary.final_cost : std::numeric_limits<double>::infinity();
}


// ---- Report --------------------------------------------------------------------------

/// One estimate per β: the guess's and stage 1's values, then stage 2's with σ
/// from the covariance (stage 1's without options.nonlinear; identifiability
/// is set by make_report).
std::vector<ParameterEstimate> base_estimates(const IdentificationData& data, const LinearEstimate& linear,
                                              const FullModelFit& fit, const CovarianceEstimate& covariance,
                                              const IdentificationOptions& options) {
  const BaseParameters& base = linear.base;
  const Eigen::VectorXd& x1 = linear.solution;
  const Eigen::Matrix<double, kStandardCount, 1> pi_nominal = standard_parameters(data.guess);
  const Eigen::VectorXd beta_nominal = base.K * pi_nominal;
  std::vector<ParameterEstimate> estimates(static_cast<std::size_t>(base.rank));
  for (int b = 0; b < base.rank; ++b) {
    ParameterEstimate& e = estimates[static_cast<std::size_t>(b)];
    e.name = base.names[static_cast<std::size_t>(b)];
    e.initial = beta_nominal[b];
    e.stage1 = x1[b];
    e.value = options.nonlinear ? fit.beta[b] : x1[b];
    e.sigma = !options.nonlinear     ? std::sqrt(linear.covariance(b, b))
              : covariance.available ? std::sqrt(std::max(covariance.base(b, b), 0.0))
                                     : std::numeric_limits<double>::quiet_NaN();
  }
  return estimates;
}

/// One estimate per coefficient options.friction identifies, σ by the delta
/// method (coefficient = exp(η): σ_value = value σ_η); one with %σ > 30 % is
/// reported weakly excited in `not_identifiable`.
std::vector<ParameterEstimate> friction_estimates(const IdentificationData& data, const LinearEstimate& linear,
                                                  const FullModelFit& fit, const CovarianceEstimate& covariance,
                                                  std::vector<std::string>& not_identifiable) {
  const Eigen::VectorXd& x1 = linear.solution;
  const std::array<double, kFrictionCount> f_nominal = friction_values(data.robot.friction);
  std::vector<ParameterEstimate> estimates;
  for (int k = 0; k < kFrictionCount; ++k) {
    if (!linear.friction_identified[static_cast<std::size_t>(k)]) continue;
    ParameterEstimate e;
    e.identifiable = !fit.friction_dropped[static_cast<std::size_t>(k)];
    e.name = kFrictionNames[k];
    e.initial = f_nominal[static_cast<std::size_t>(k)];
    e.stage1 = std::numeric_limits<double>::quiet_NaN();
    int c = linear.base.rank;
    for (int kk : linear.friction_columns) {
      if (kk == k) e.stage1 = x1[c];
      ++c;
    }
    if (k == 6) e.stage1 = linear.friction_start[6];  // v_ε: stage 1's choice from the data
    e.value = fit.friction[static_cast<std::size_t>(k)];
    const int ci = kStandardCount + k;
    e.sigma = covariance.available && e.identifiable ? e.value * std::sqrt(std::max(covariance.full(ci, ci), 0.0))
                                                     : std::numeric_limits<double>::quiet_NaN();
    if (k == 3 && linear.friction_structure.prismatic.law == FrictionLaw::kCoulombViscousStatic &&
        covariance.available && e.identifiable) {
      // μ_s = μ + exp(η₃) (stage 2's excess): σ² = gᵀ C g, g = (μ, μ_s − μ) on (η₂, η₃).
      const int c2 = kStandardCount + 2;
      const double g2 = fit.friction_free[2] ? fit.friction[2] : 0.0, g3 = fit.friction[3] - fit.friction[2];
      const double var = g2 * g2 * covariance.full(c2, c2) + 2 * g2 * g3 * covariance.full(c2, ci) +
                         g3 * g3 * covariance.full(ci, ci);
      e.sigma = std::sqrt(std::max(var, 0.0));
    }
    if (e.identifiable && e.relative_sigma() > 0.3) {
      e.identifiable = false;
      not_identifiable.push_back(e.name + ": weakly excited (σ/value > 30 %)");
    }
    estimates.push_back(e);
  }
  return estimates;
}

/// The screw efficiency, σ by the delta method (η = exp(η_g)).
ParameterEstimate efficiency_estimate(const IdentificationData& data, const LinearEstimate& linear,
                                      const FullModelFit& fit, const CovarianceEstimate& covariance) {
  ParameterEstimate e;
  e.name = "actuator.efficiency";
  e.initial = data.robot.actuator.efficiency;
  e.stage1 = linear.solution[linear.solution.size() - 1] / gain_per_efficiency(data.guess);
  e.value = fit.efficiency;
  const Eigen::Index last = covariance.full.rows() - 1;
  e.sigma = covariance.available ? fit.efficiency * std::sqrt(std::max(covariance.full(last, last), 0.0))
                                 : std::numeric_limits<double>::quiet_NaN();
  if (fit.efficiency_at_bound) {
    // Held at its bound 1: no σ (the covariance holds it fixed); reported why.
    e.sigma = std::numeric_limits<double>::quiet_NaN();
    e.identifiable = false;
  }
  return e;
}

}  // namespace

IdentificationResult identify(const prs3::Parameters<double>& robot_in, const std::vector<TaskSample>& motion,
                              const std::vector<Vec3<double>>& force_N, const std::vector<Vec3<double>>& tau_Nm,
                              const IdentificationOptions& options) {
  return identify(robot_in, std::vector<Experiment>{{motion, force_N, tau_Nm, robot_in.payload}}, options);
}

IdentificationResult identify(const prs3::Parameters<double>& robot, const std::vector<Experiment>& experiments,
                              const IdentificationOptions& options) {
  const Clock::time_point t_start = Clock::now();
  auto report = [&options](double fraction, const char* stage) {
    if (options.progress) options.progress(fraction, stage);
  };
  report(0.0, "reading the logs");
  const IdentificationData data = prepare_data(robot, experiments, options);
  report(0.2, "stage 1: linear WLS");
  const LinearEstimate linear = estimate_base_parameters(data, options);
  report(0.4, "stage 2: Ceres");
  const FullModelFit fit = fit_full_model(data, linear, options);
  report(0.6, "covariance");
  const CovarianceEstimate covariance = estimate_covariance(data, linear, fit, options);
  report(0.8, "consistent bodies");
  const ConsistentBodies bodies = fit_consistent_bodies(data, linear, fit, covariance);
  IdentificationResult result = make_report(data, linear, fit, covariance, bodies, options);
  result.total_seconds = seconds_since(t_start);
  report(1.0, "done");
  return result;
}

IdentificationData prepare_data(const prs3::Parameters<double>& robot, const std::vector<Experiment>& experiments,
                                const IdentificationOptions& options) {
  const Clock::time_point t_start = Clock::now();
  IdentificationData data;
  data.robot = robot;
  // The initial guess must be physically consistent for log-Cholesky.
  data.guess = robot;
  make_consistent(data.guess.platform.inertia_com_B);
  make_consistent(data.guess.rod.inertia_com_L);
  const prs3::Parameters<double>& guess = data.guess;
  if (!(guess.platform.mass_kg > 0) || !(guess.rod.mass_kg > 0) || !(guess.slider_mass_kg > 0) ||
      !(guess.rod.com_from_slider_m > 0)) {
    throw std::invalid_argument(
        "identify: the initial platform, rod and slider masses and the rod COM distance must be > 0");
  }
  // The fits start inside the bounds of docs/identification.md §3 (Physical validity).
  if (!(guess.actuator.rotor_inertia_kgm2 >= 0) || !(guess.actuator.efficiency > 0 && guess.actuator.efficiency <= 1)) {
    throw std::invalid_argument("identify: the initial rotor inertia must be >= 0 and the screw efficiency in (0, 1]");
  }
  if (experiments.empty()) throw std::invalid_argument("identify: no log given");
  data.torque = experiments.front().force_N.empty();
  data.logs = static_cast<int>(experiments.size());
  // The logs one after another: each sample's regressor carries its log's
  // payload in the constant column (regressor.hpp), everything after this
  // works on the concatenation.
  std::size_t total = 0;
  for (const Experiment& x : experiments) total += x.motion.size();
  data.regressors.reserve(total);
  data.measured.reserve(total);
  for (std::size_t e = 0; e < experiments.size(); ++e) {
    const Experiment& x = experiments[e];
    const std::string which = experiments.size() > 1 ? "identify: log " + std::to_string(e + 1) + ": " : "identify: ";
    if (x.force_N.empty() != data.torque) {
      throw std::invalid_argument(which + (data.torque ? "has forces where log 1 has torques"
                                                       : "has torques where log 1 has forces") +
                                  ": every log must measure the same quantity");
    }
    const std::vector<Vec3<double>>& m = data.torque ? x.tau_Nm : x.force_N;
    if (m.size() != x.motion.size()) {
      throw std::invalid_argument(which + std::to_string(x.motion.size()) + " samples but " +
                                  std::to_string(m.size()) + " force (or torque) triples");
    }
    if (!(x.payload.mass_kg >= 0) || !std::isfinite(x.payload.mass_kg)) {
      throw std::invalid_argument(which + "payload mass must be finite and >= 0 kg");
    }
    data.payloads_differ = data.payloads_differ || !same_payload(x.payload, experiments.front().payload);
    prs3::Parameters<double> carried = robot;
    carried.payload = x.payload;
    const std::size_t offset = data.regressors.size();
    data.regressors.resize(offset + x.motion.size());
    try {
      compute_regressors(prs3::Model<double>(carried), x.motion, options.num_threads, data.regressors, offset);
    } catch (const std::runtime_error& error) {
      throw std::runtime_error(which + error.what());
    }
    data.measured.insert(data.measured.end(), m.begin(), m.end());
  }
  if (data.regressors.size() < 20) {
    throw std::invalid_argument("identify: need ≥ 20 samples with one force (or torque) triple each, got " +
                                std::to_string(data.regressors.size()));
  }
  data.seconds = seconds_since(t_start);
  return data;
}

LinearEstimate estimate_base_parameters(const IdentificationData& data, const IdentificationOptions& options) {
  const Clock::time_point t_start = Clock::now();
  const prs3::Parameters<double>& guess = data.guess;
  LinearEstimate linear;
  linear.base = compute_base_parameters(prs3::Model<double>(data.robot), options.base);
  const BaseParameters& base = linear.base;
  const int r = base.rank;
  linear.friction_structure = friction_structure(guess.friction, options.friction);
  linear.friction_identified = friction_mask(options.friction, guess.friction, options.smoothing_velocity);
  // With one payload the payload is indistinguishable from the platform (the
  // platform's π absorbs it), so F = g τ scales with g: the drive gain needs a
  // second log with a known, different payload (Gautier & Briot 2014).
  linear.drive_gain_identifiable = data.torque && options.identify_drive_gain && data.payloads_differ;
  for (int k : {0, 1, 2}) {
    if (linear.friction_identified[static_cast<std::size_t>(k)]) linear.friction_columns.push_back(k);
  }
  const int p1 = r + static_cast<int>(linear.friction_columns.size()) + (linear.drive_gain_identifiable ? 1 : 0);
  const Eigen::Matrix<double, kStandardCount, 1> pi_nominal = standard_parameters(guess);
  LinearSystem system = build_linear_system(data, linear, pi_nominal, p1);
  // The slider's v_ε of tanh(ḣ/v_ε), chosen from the data (§3).
  if (options.smoothing_velocity == SmoothingVelocitySource::kFromData && linear.friction_identified[0] &&
      linear.friction_structure.prismatic.smooth) {
    choose_smoothing_velocity(system, linear);
  }
  system.col_scale.resize(p1);
  for (int k = 0; k < p1; ++k) system.col_scale[k] = system.W.col(k).norm() > 0 ? system.W.col(k).norm() : 1.0;
  linear.condition_number = condition_number(system);
  if (!(linear.condition_number <= options.max_condition_number)) {
    // A zero column (a parameter no sample moves) leaves λ_min = 0: cond = ∞.
    char text[320];
    std::snprintf(text, sizeof text,
                  "identify: the log does not excite the robot: the condition number of the column-scaled "
                  "regressor is %.3g (limit %.3g); a machine holding still or moving along one direction "
                  "cannot separate the parameters — record an excitation trajectory (pkm excite) and log that",
                  linear.condition_number, options.max_condition_number);
    throw NotExcitingError(text, linear.condition_number);
  }
  // OLS for σ_j, then WLS with them (Gautier & Poignet 2001).
  linear.noise_sigma_N = noise_sigma(system, solve_weighted(system, Vec3<double>(1, 1, 1), nullptr));
  if (data.torque && !linear.drive_gain_identifiable) {
    for (int i = 0; i < 3; ++i) linear.noise_sigma_N[i] = std::max(linear.noise_sigma_N[i], 1e-12);
  }
  linear.solution = solve_weighted(system, linear.noise_sigma_N.cwiseInverse(), &linear.covariance);
  const Eigen::VectorXd& x1 = linear.solution;
  linear.pi_start = project_onto_base_parameters(base, pi_nominal, x1.head(r));
  linear.friction_start = friction_values(linear.friction_structure);
  linear.efficiency_start = guess.actuator.efficiency;
  {
    int c = r;
    for (int k : linear.friction_columns) {
      if (x1[c] > 0) linear.friction_start[static_cast<std::size_t>(k)] = x1[c];
      ++c;
    }
    // Stage 2 bounds the efficiency at 1 (a robot file's (0, 1]) and starts inside.
    if (linear.drive_gain_identifiable && x1[c] > 0) {
      linear.efficiency_start = std::min(x1[c] / gain_per_efficiency(guess), 1.0);
    }
  }
  for (int k : base.no_effect) {
    linear.not_identifiable.push_back(std::string(kStandardNames[k]) + ": no effect on the drive forces");
  }
  for (int k : base.regrouped) {
    linear.not_identifiable.push_back(std::string(kStandardNames[k]) + ": only in a regrouped base parameter");
  }
  hold_unidentifiable_friction(system, data.logs, linear);
  linear.seconds = seconds_since(t_start);
  return linear;
}

FullModelFit fit_full_model(const IdentificationData& data, const LinearEstimate& linear,
                            const IdentificationOptions& options) {
  const Clock::time_point t_start = Clock::now();
  FullModelProblem m(data, linear, options);
  FullModelFit fit;
  fit.friction_dropped = linear.friction_held;
  fit.noise_sigma_N = linear.noise_sigma_N;
  if (options.nonlinear) solve_full_model(m, data, linear, options, fit);
  for (int k = 0; k < kStandardCount; ++k) fit.pi[k] = m.pi_block[k];
  fit.beta = linear.base.K * Eigen::Map<const Eigen::Matrix<double, kStandardCount, 1>>(m.pi_block);
  std::copy(m.eta_f, m.eta_f + kFrictionCount, fit.friction_log.begin());
  fit.efficiency_log = m.eta_g[0];
  fit.friction = m.friction_now();
  fit.efficiency = std::exp(m.eta_g[0]);
  fit.friction_free = m.problem.free;
  fit.friction_fixed = m.problem.fixed;
  fit.residual_weight = m.problem.inv_sigma;
  fit.rod_com_bound_m = m.rod_com_bound;
  fit.rotor_at_bound = m.rotor_at_bound;
  fit.efficiency_at_bound = m.efficiency_at_bound;
  fit.seconds = seconds_since(t_start);
  return fit;
}

CovarianceEstimate estimate_covariance(const IdentificationData& data, const LinearEstimate& linear,
                                       const FullModelFit& fit, const IdentificationOptions& options) {
  const Clock::time_point t_start = Clock::now();
  const BaseParameters& base = linear.base;
  CovarianceEstimate covariance;
  if (!options.nonlinear) {
    covariance.available = true;
    covariance.base = linear.covariance.topLeftCorner(base.rank, base.rank);
    return covariance;
  }
  constexpr int kAll = kStandardCount + kFrictionCount + kGain;
  Eigen::Matrix<double, kAll, kAll, Eigen::RowMajor> C = Eigen::Matrix<double, kAll, kAll, Eigen::RowMajor>::Zero();
  if (options.covariance) {
    FullModelProblem m(data, linear, options);
    m.restore(fit);
    const std::unique_ptr<ceres::Problem> cp = m.build(1).first;
    ceres::Covariance ceres_covariance(covariance_options(options));
    const std::vector<const double*> blocks{m.pi_block, m.eta_f, m.eta_g};
    std::vector<std::pair<const double*, const double*>> pairs;
    for (const double* a : blocks) {
      for (const double* b : blocks) pairs.emplace_back(a, b);
    }
    if (ceres_covariance.Compute(pairs, cp.get())) {
      covariance.available = ceres_covariance.GetCovarianceMatrix(blocks, C.data());
    }
  }
  // β = K π: Cov_β = K C_π Kᵀ.
  covariance.base = base.K * C.topLeftCorner(kStandardCount, kStandardCount) * base.K.transpose();
  covariance.full = C;
  covariance.seconds = seconds_since(t_start);
  return covariance;
}

ConsistentBodies fit_consistent_bodies(const IdentificationData& data, const LinearEstimate& linear,
                                       const FullModelFit& fit, const CovarianceEstimate& covariance) {
  const BaseParameters& base = linear.base;
  const int r = base.rank;
  const Eigen::Matrix<double, kStandardCount, 1>& pi_init = linear.pi_start;
  const double rod_length_m = data.guess.rod_length_m;
  ConsistentBodies bodies;
  bodies.pi = fit.pi;
  // The full π that reproduces β̂ (within its σ) closest to the initial guess in
  // the unseen directions, with every body's pseudo-inertia ≻ 0 by construction.
  const std::array<double, 10> rod_init = rod_as_body(pi_init.data());
  const std::optional<LogCholeskyBodies> guess =
      log_cholesky_bodies(pi_init.data(), rod_init.data(), std::log(pi_init[kSliderIndex]), pi_init[kRotorIndex]);
  if (!guess) return bodies;
  // Log-diagonal floors and pulls from the initial guess, the start from
  // stage 2's π clipped onto the consistent set when that is consistent.
  const std::optional<LogCholeskyBodies> stage2_start = clipped_stage2_start(fit.pi.data(), pi_init, rod_length_m);
  const Eigen::VectorXd& beta_hat = fit.beta;
  const Eigen::MatrixXd& cov_beta = covariance.base;
  Eigen::VectorXd sb(r);
  for (int b = 0; b < r; ++b) {
    const double sd = cov_beta.rows() == r ? std::sqrt(std::max(cov_beta(b, b), 0.0)) : 0.0;
    sb[b] = std::max(sd, 1e-9 * std::max(std::abs(beta_hat[b]), 1e-12));
  }
  ConsistentFit cost;
  const Eigen::MatrixXd whiten = data_metric(cov_beta, sb);
  cost.A = whiten * base.K;
  cost.beta = whiten * beta_hat;
  const RelativeBaseMap map = relative_base_map(base, pi_init);
  cost.P = Eigen::MatrixXd::Identity(kStandardCount, kStandardCount) - map.Ks_pinv * map.Ks;
  cost.P = 1e-3 * cost.P * map.S.cwiseInverse().asDiagonal();
  // The directions K does not see are pulled to stage 2's π, which load-
  // dependent friction does see (weakly), not to the initial guess.
  cost.pi0 = fit.pi;
  cost.rank = r;
  for (int k = 0; k < 3; ++k) {
    cost.d0[static_cast<std::size_t>(k)] = guess->platform[1 + k];
    cost.d0[static_cast<std::size_t>(3 + k)] = guess->rod[1 + k];
  }
  // The problem is not convex in θ: fit from the guess and from stage 2's
  // clipped π, keep the lower cost.
  LogCholeskyBodies from_guess = *guess;
  const double cost_guess = fit_consistent_from(cost, *guess, rod_length_m, from_guess);
  LogCholeskyBodies from_stage2{};
  if (stage2_start) from_stage2 = *stage2_start;
  const double cost_stage2 = stage2_start ? fit_consistent_from(cost, *guess, rod_length_m, from_stage2) : INFINITY;
  const LogCholeskyBodies& best = stage2_start && cost_stage2 < cost_guess ? from_stage2 : from_guess;
  double pi_c[kStandardCount];
  inertial_from_blocks(best.platform, best.rod, best.extra, pi_c);
  // How far (in σ) the consistent bodies are from β̂.
  const Eigen::Map<const Eigen::Matrix<double, kStandardCount, 1>> pc(pi_c);
  const Eigen::VectorXd miss = (base.K * pc - beta_hat).cwiseQuotient(sb);
  bodies.miss_sigma = miss.cwiseAbs().maxCoeff();
  for (int k = 0; k < kStandardCount; ++k) bodies.pi[k] = pi_c[k];
  bodies.physically_consistent = true;
  return bodies;
}

IdentificationResult make_report(const IdentificationData& data, const LinearEstimate& linear,
                                 const FullModelFit& fit, const CovarianceEstimate& covariance,
                                 const ConsistentBodies& bodies, const IdentificationOptions& options) {
  IdentificationResult result;
  result.samples = static_cast<int>(data.regressors.size());
  result.base = linear.base;
  result.condition_number = linear.condition_number;
  result.smoothing_velocity_resolved = linear.smoothing_velocity_resolved;
  result.not_identifiable = linear.not_identifiable;
  result.not_identifiable.insert(result.not_identifiable.end(), fit.not_identifiable.begin(),
                                 fit.not_identifiable.end());
  result.noise_sigma_N = fit.noise_sigma_N;
  result.ceres_iterations = fit.iterations;
  result.ceres_report = fit.report;
  result.converged = fit.converged;
  result.base_covariance = covariance.base;
  result.base_estimates = base_estimates(data, linear, fit, covariance, options);
  if (options.nonlinear) {
    result.friction_estimates = friction_estimates(data, linear, fit, covariance, result.not_identifiable);
    if (linear.drive_gain_identifiable) result.efficiency = efficiency_estimate(data, linear, fit, covariance);
  }
  result.physically_consistent = bodies.physically_consistent;
  result.consistency_miss_sigma = bodies.miss_sigma;
  const prs3::FrictionParameters<double> friction = friction_from_values(linear.friction_structure, fit.friction.data());
  result.parameters = data.guess;
  apply_standard_parameters(bodies.pi.data(), result.parameters);
  result.parameters.friction = friction;
  result.smoothing_velocity_m_s = result.parameters.friction.prismatic.smoothing_velocity_m_s;
  if (linear.drive_gain_identifiable) result.parameters.actuator.efficiency = fit.efficiency;
  // Identifiability by relative σ (essential parameters: %σ ≤ 30 %).
  for (ParameterEstimate& e : result.base_estimates) {
    e.identifiable = !(e.relative_sigma() > 0.3);
    if (!e.identifiable) result.not_identifiable.push_back(e.name + ": weakly excited (σ/|value| > 30 %)");
  }
  if (data.torque && options.identify_drive_gain && !linear.drive_gain_identifiable) {
    result.not_identifiable.push_back(
        "actuator.efficiency: the drive gain scales every parameter; it needs a second log with a known, "
        "different payload (held at the robot file's value)");
  }
  // RMS residual of stage 2's model (π̂, not the consistent bodies).
  const Vec3<double> ss =
      residual_sum_of_squares(data, fit.pi.data(), friction, gain_per_efficiency(data.guess) * fit.efficiency);
  for (int i = 0; i < 3; ++i) result.rms_residual_N[i] = std::sqrt(ss[i] / static_cast<double>(result.samples));
  result.stage1_seconds = data.seconds + linear.seconds;
  result.stage2_seconds = fit.seconds;
  result.covariance_seconds = covariance.seconds;
  return result;
}

Vec3<double> prediction_rms(const prs3::Parameters<double>& robot, const std::vector<TaskSample>& motion,
                            const std::vector<Vec3<double>>& force_N, std::vector<Vec3<double>>* predicted) {
  const prs3::Model<double> model(robot);
  prs3::DynamicsData<double> data;
  prs3::JointReactions<double> out;
  Vec3<double> ss = Vec3<double>::Zero();
  if (predicted) predicted->resize(motion.size());
  for (std::size_t s = 0; s < motion.size(); ++s) {
    if (prs3::compute_joint_reactions(model, motion[s].q, motion[s].qd, motion[s].qdd, prs3::PlatformWrench<double>{},
                                      prs3::ReactionOptions{}, data, out) != KinematicsStatus::kOk) {
      throw std::runtime_error("prediction_rms: sample " + std::to_string(s) + " is at a singular pose");
    }
    if (predicted) (*predicted)[s] = out.F_N;
    ss += (force_N[s] - out.F_N).cwiseAbs2();
  }
  return (ss / static_cast<double>(motion.size())).cwiseSqrt();
}

std::string physical_consistency_problem(const prs3::Parameters<double>& robot, int states) {
  const Eigen::Matrix<double, kStandardCount, 1> pi = standard_parameters(robot);
  double rod10[10] = {pi[10], pi[11], 0, 0, pi[12], pi[13], pi[14], pi[15], pi[16], pi[17]};
  // Jacobi-scaled, so a slender rod's tiny axial moment is not lost to round-off.
  auto definite = [](const Eigen::Matrix4d& J) {
    const Eigen::Vector4d d = J.diagonal();
    if (!(d.minCoeff() > 0)) return false;
    const Eigen::Vector4d s = d.cwiseSqrt().cwiseInverse();
    const Eigen::Matrix4d Js = s.asDiagonal() * J * s.asDiagonal();
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(Js).eigenvalues()[0] > 0;
  };
  if (!definite(pseudo_inertia(pi.data()))) return "platform pseudo-inertia not positive definite";
  if (!definite(pseudo_inertia(rod10))) return "rod pseudo-inertia not positive definite";
  if (!(robot.slider_mass_kg > 0)) return "slider mass not positive";
  if (robot.actuator.rotor_inertia_kgm2 < 0) return "rotor inertia negative";
  const prs3::Model<double> model(robot);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3<double> q0 = central_pose(model);
  prs3::DynamicsData<double> data;
  int checked = 0;
  for (int attempt = 0; attempt < 20 * states && checked < states; ++attempt) {
    const Vec3<double> q = q0 + Vec3<double>(0.03 * u(rng), 0.2 * u(rng), 0.2 * u(rng));
    if (prs3::compute_dynamics_terms(model, q, Vec3<double>::Zero().eval(), data) != KinematicsStatus::kOk) continue;
    const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(data.M);
    if (!(eig.eigenvalues()[0] > 0)) return "M(q) not positive definite at q = (" + std::to_string(q[0]) + ", " +
                                               std::to_string(q[1]) + ", " + std::to_string(q[2]) + ")";
    ++checked;
  }
  if (checked < states) return "only " + std::to_string(checked) + " reachable poses checked";
  return "";
}

bool physically_consistent(const prs3::Parameters<double>& robot, int states) {
  return physical_consistency_problem(robot, states).empty();
}

}  // namespace pkm::ident
