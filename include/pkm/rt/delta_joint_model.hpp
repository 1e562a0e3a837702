#pragma once
/// \file delta_joint_model.hpp
/// The linear delta's dynamics projected onto the slider coordinates h by the
/// null-space matrix R (ṡ = R ḣ, Φ R = 0), Minh 2020 eq. (17)–(21):
///
///   M̄ ḧ + C̄ ḣ + ḡ = Bᵀ F + Rᵀ d,
///   M̄ = Rᵀ M R,   C̄ ḣ = Rᵀ (M Ṙ ḣ + C(s, ṡ) ṡ),   ḡ = Rᵀ g,
///
/// with B the rows of R at the slider coordinates (Rᵀ τ = Bᵀ F for τ = F at
/// the slider entries; B = I for both models) and d a generalised
/// disturbance in s. Model 1 (rigid bars, s ∈ ℝ¹²) or Model 2 (point masses,
/// s ∈ ℝ⁶). Allocation-free.

#include <cmath>
#include <cstdint>

#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/dynamics_model1.hpp"
#include "pkm/delta/dynamics_model2.hpp"
#include "pkm/delta/motion_state.hpp"

namespace pkm::rt {

enum class DeltaDynamicsModel : std::uint8_t { kModel1, kModel2 };

struct DeltaJointModel {
  Mat3<double> M_bar{Mat3<double>::Zero()};   ///< kg
  Vec3<double> Cbar_hd{Vec3<double>::Zero()};  ///< N
  Vec3<double> g_bar{Vec3<double>::Zero()};    ///< N
  Mat3<double> B{Mat3<double>::Identity()};    ///< slider rows of R
  Vec3<double> d_bar{Vec3<double>::Zero()};    ///< Rᵀ d, N (when a disturbance is given)
};

/// Workspace for compute_delta_joint_model (preallocated).
struct DeltaJointModelData {
  delta::MotionState<double> state{};
  delta::Model1Dynamics<double> m1{};
  delta::Model2Dynamics<double> m2{};
};

/// Minh 2020 (002) d(s) = ⅓ [sin 20t, cos 20t, sin 20t, …] (length 12 for
/// Model 1; the first 6 entries for Model 2), times `scale`.
inline delta::Vec12<double> minh2020_disturbance(double t_s, double scale = 1.0) {
  delta::Vec12<double> d;
  const double s = std::sin(20 * t_s) / 3 * scale, c = std::cos(20 * t_s) / 3 * scale;
  for (int k = 0; k < 12; ++k) d[k] = (k % 2 == 0) ? s : c;
  return d;
}

/// Projected model at (h, ḣ) (forward kinematics inside); `d` (may be null)
/// is projected too. Returns the FK / velocity status.
inline KinematicsStatus compute_delta_joint_model(const delta::Model<double>& model, DeltaDynamicsModel which,
                                                  const Vec3<double>& h, const Vec3<double>& hd,
                                                  DeltaJointModelData& data, DeltaJointModel& out,
                                                  const delta::Vec12<double>* d = nullptr) {
  const KinematicsStatus st = delta::compute_motion_state_at_joints(model, h, hd, data.state);
  if (st != KinematicsStatus::kOk) return st;
  if (which == DeltaDynamicsModel::kModel1) {
    delta::compute_model1_dynamics(model, data.state, data.m1);
    const auto& m = data.m1;
    // Minh 2020 eq. (20)–(21).
    out.M_bar.noalias() = m.R.transpose() * m.M * m.R;
    out.Cbar_hd.noalias() = m.R.transpose() * (m.M * m.Rd_hd + m.C_sd);
    out.g_bar.noalias() = m.R.transpose() * m.g;
    for (int i = 0; i < 3; ++i) out.B.row(i) = m.R.row(3 * i);
    out.d_bar = d ? Vec3<double>(m.R.transpose() * *d) : Vec3<double>::Zero();
  } else {
    delta::compute_model2_dynamics(model, data.state, data.m2);
    const auto& m = data.m2;
    out.M_bar.noalias() = m.R.transpose() * m.M * m.R;
    out.Cbar_hd.noalias() = m.R.transpose() * (m.M * m.Rd_hd);  // C = 0 (002 eq. (5))
    out.g_bar.noalias() = m.R.transpose() * m.g;
    out.B = m.R.template topRows<3>();
    out.d_bar = d ? Vec3<double>(m.R.transpose() * d->template head<6>()) : Vec3<double>::Zero();
  }
  return KinematicsStatus::kOk;
}

}  // namespace pkm::rt
