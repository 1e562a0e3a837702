#pragma once
/// \file regressor.hpp
/// The identification regressor of one motion sample: the drive forces and
/// the P, R, S joint reactions as exact affine functions of the standard
/// inertial parameters π (inertial_parameters.hpp),
///
///   F = Y_F π + c_F,   f_P = Y_P π + c_P,   f_R = Y_R π + c_R,   f_S = Y_S π + c_S
///
/// (frictionless reactions), computed as the Jacobian ∂(·)/∂π with
/// ceres::Jet through the Newton–Euler balances of
/// pkm::prs3::compute_joint_reactions (Chen 2021 eq. (36)–(42)), written in π
/// (moments about P and A) on kinematics computed once in double
/// (docs/identification.md §1). The dynamics are linear in π, so the Jacobian
/// is exact at any π₀ with m > 0.
/// Friction is added on top by compute_model_forces (friction_model.hpp),
/// which needs how the R and S friction couples change the reactions: the
/// columns of A⁻¹ of the reaction system for couple loads (they depend on the
/// geometry only, not on π).
///
/// Setup-time (allocates nothing; a few times a double inverse dynamics).

#include <Eigen/Core>

#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/ident/inertial_parameters.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::ident {

/// Rows of SampleRegressor::rows.
inline constexpr int kRowF = 0;    ///< F₁..F₃ along +Z (N)
inline constexpr int kRowP = 3;    ///< f_P x, y per leg (6)
inline constexpr int kRowR = 9;    ///< f_R x, y, z per leg (9)
inline constexpr int kRowS = 18;   ///< f_S x, y, z per leg (9)
inline constexpr int kRegressorRows = 27;

struct SampleRegressor {
  /// Columns 0..19: ∂/∂π; column 20: the constant part (payload, nothing else).
  Eigen::Matrix<double, kRegressorRows, kStandardCount + 1> rows{};
  /// Change of f_S (9) for a unit platform couple (columns 0–2, world axes)
  /// and a unit hinge couple on rod i (columns 3–5): columns 3..8 of A⁻¹.
  Eigen::Matrix<double, 9, 6> couple_response{};
  Vec3<double> hd{Vec3<double>::Zero()};           ///< slider rates ḣ, m/s
  Vec3<double> hinge_rate{Vec3<double>::Zero()};   ///< tᵢ·ω_Lᵢ, rad/s (R joint)
  std::array<Vec3<double>, 3> w_rel_W{};           ///< ω − ω_Lᵢ (S joint), rad/s
  std::array<Vec3<double>, 3> hinge_axis_W{};      ///< tᵢ
};

/// Fills `out` at (q, q̇, q̈) for the geometry, payload and gravity of
/// `model` (its inertial values only set the expansion point π₀).
KinematicsStatus compute_sample_regressor(const prs3::Model<double>& model, const Vec3<double>& q,
                                          const Vec3<double>& qd, const Vec3<double>& qdd,
                                          SampleRegressor& out);

}  // namespace pkm::ident
