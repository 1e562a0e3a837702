/// \file regressor.cpp
/// SampleRegressor: the kinematics in double, the Newton–Euler balances
/// differentiated w.r.t. the standard inertial parameters (forward mode).

#include "pkm/ident/regressor.hpp"

#include <ceres/jet.h>

#include <Eigen/LU>

#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/joint_reactions.hpp"

namespace pkm::ident {

namespace {
using Jet = ceres::Jet<double, kStandardCount>;


/// Symmetric 3×3 from (xx, yy, zz, xy, xz, yz) (the π layout).
Mat3<Jet> symmetric(const Jet* I) {
  Mat3<Jet> M;
  M << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  return M;
}

/// R (double) times a Jet vector / R M Rᵀ: the kinematics stay double.
Vec3<Jet> rotate(const Mat3<double>& R, const Vec3<Jet>& x) {
  Vec3<Jet> y;
  for (int r = 0; r < 3; ++r) y[r] = R(r, 0) * x[0] + R(r, 1) * x[1] + R(r, 2) * x[2];
  return y;
}
Mat3<Jet> rotate(const Mat3<double>& R, const Mat3<Jet>& M) {
  Mat3<Jet> RM;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) RM(r, c) = R(r, 0) * M(0, c) + R(r, 1) * M(1, c) + R(r, 2) * M(2, c);
  }
  Mat3<Jet> out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = RM(r, 0) * R(c, 0) + RM(r, 1) * R(c, 1) + RM(r, 2) * R(c, 2);
  }
  return out;
}
Vec3<Jet> times(const Mat3<Jet>& M, const Vec3<double>& x) {
  Vec3<Jet> y;
  for (int r = 0; r < 3; ++r) y[r] = M(r, 0) * x[0] + M(r, 1) * x[1] + M(r, 2) * x[2];
  return y;
}
Vec3<Jet> cross(const Vec3<double>& a, const Vec3<Jet>& b) {
  return Vec3<Jet>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
}
Vec3<Jet> cross(const Vec3<Jet>& a, const Vec3<double>& b) { return -cross(b, a); }
}  // namespace

KinematicsStatus compute_sample_regressor(const prs3::Model<double>& model, const Vec3<double>& q,
                                          const Vec3<double>& qd, const Vec3<double>& qdd,
                                          SampleRegressor& out) {
  // The kinematics (configuration, Jacobians, rates) do not depend on π: they
  // are computed once in double. Only the Newton–Euler balances of
  // pkm::prs3::compute_joint_reactions (Chen 2021 eq. (36)–(42), written here
  // in π: first moments and inertias about the body-frame origins) carry Jets,
  // π₀ seeded as the infinitesimal part, so column k is ∂/∂π_k (exact: the
  // balances are affine in π).
  prs3::DynamicsData<double> data;
  const KinematicsStatus status = prs3::compute_dynamics_terms(model, q, qd, data);
  if (status != KinematicsStatus::kOk) return status;
  const prs3::Parameters<double>& p = model.parameters();
  const prs3::Configuration<double>& c = data.config;
  const prs3::VelocityKinematics<double>& v = data.vel;
  const prs3::MotionRates<double>& rt = data.rates;
  const Vec3<double>& g = p.gravity_W;
  const Eigen::Matrix<double, kStandardCount, 1> pi0 = standard_parameters(p);
  Jet pi[kStandardCount];
  for (int k = 0; k < kStandardCount; ++k) pi[k] = Jet(pi0[k], k);
  // The payload is fixed to the platform and known: its (m, h, I_P) add to the
  // platform's as constants (the regressor's constant column).
  double payload[10];
  standard_from_body(p.payload.mass_kg, p.payload.com_B_m, p.payload.inertia_com_B, payload);
  Jet plat[10];
  for (int k = 0; k < 10; ++k) plat[k] = pi[kPlatformOffset + k] + payload[k];

  // Platform accelerations at P: a_P, ω̇ (V̇ = J_V q̈ + bias, twist at P).
  const Vec6<double> Vd = v.J_V_q * qdd + rt.Vd_bias;
  const Vec3<double> a_P = Vd.head<3>();
  const Vec3<double> w = rt.V.tail<3>();
  const Vec3<double> wd = Vd.tail<3>();
  const Vec3<double> hdd = v.J_h_q * qdd + rt.hdd_bias;
  // Platform about P (Featherstone 2008 eq. (2.63) at a non-COM point, h = m c):
  //   Σ f_S = m (a_P − g) + ω̇ × h + ω × (ω × h),
  //   Σ r_PB × f_S = I_P ω̇ + ω × I_P ω + h × (a_P − g)
  // — compute_joint_reactions' eq. (36)–(37) about C, moved to P (same f_S).
  const Vec3<Jet> h_W = rotate(c.R_WP, Vec3<Jet>(plat[1], plat[2], plat[3]));
  const Mat3<Jet> I_P_W = rotate(c.R_WP, symmetric(plat + 4));
  Eigen::Matrix<Jet, 9, 1> b;
  {
    const Vec3<Jet> force = plat[0] * (a_P - g) + cross(wd, h_W) + cross(w, cross(w, h_W));
    const Vec3<Jet> moment = times(I_P_W, wd) + cross(w, times(I_P_W, w)) + cross(h_W, a_P - g);
    b.head<3>() = force;
    b.segment<3>(3) = moment;
  }
  // Rods about A (frame L: x along d_AB, rod_orientation): m r_AC = (h_x / l) d_AB,
  //   rod force  m (a_L − g) = m (a_A − g) + (h_x / l) d̈_AB,
  //   rod moment I_A ω̇_L + ω_L × I_A ω_L + m r_AC × (a_A − g)
  // (Chen 2021 eq. (39), (44)–(45) about C_L, moved to A), with a_A = ḧ e_z and
  // d̈_AB = a_B − a_A, a_B = a_P + ω̇ × r_PB + ω × (ω × r_PB).
  const Jet& m_L = pi[kRodOffset];
  const Jet h_over_l = pi[kRodOffset + 1] / p.rod_length_m;
  Jet rod_I[6];
  for (int k = 0; k < 6; ++k) rod_I[k] = pi[kRodOffset + 2 + k];
  const Mat3<Jet> I_A_L = symmetric(rod_I);
  std::array<Vec3<Jet>, 3> rod_force;
  Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < 3; ++i) {
    const Vec3<double> a_A(0, 0, hdd[i]);
    const Vec3<double>& r_PB = c.r_PB_W[i];
    const Vec3<double> a_B = a_P + wd.cross(r_PB) + w.cross(w.cross(r_PB));
    const Vec3<double>& d = c.d_AB_W[i];
    rod_force[i] = m_L * (a_A - g) + h_over_l * (a_B - a_A);
    const Mat3<double> R_WL = prs3::rod_orientation(model, c, i);
    const Mat3<Jet> I_A_W = rotate(R_WL, I_A_L);
    const Vec3<double> wd_L = v.J_wrod_q[i] * qdd + rt.wd_rod_bias[i];
    const Vec3<double>& w_L = rt.w_rod[i];
    const Vec3<Jet> hr = h_over_l * d;
    const Vec3<Jet> rod_moment = times(I_A_W, wd_L) + cross(w_L, times(I_A_W, w_L)) + cross(hr, a_A - g);
    const Vec3<double>& t = model.hinge_axis(i);
    // Hinge row (joint_reactions.hpp): −(t × d)·f_S = t·rod_moment.
    b[6 + i] = t[0] * rod_moment[0] + t[1] * rod_moment[1] + t[2] * rod_moment[2];
    A.block<3, 3>(0, 3 * i).setIdentity();
    A.block<3, 3>(3, 3 * i) = skew(r_PB);
    A.block<1, 3>(6 + i, 3 * i) = -t.cross(d).transpose();
    out.hinge_axis_W[i] = t;
  }
  const Eigen::PartialPivLU<Eigen::Matrix<double, 9, 9>> lu(A);
  const Eigen::Matrix<double, 9, 9> A_inv = lu.inverse();
  Eigen::Matrix<Jet, 9, 1> f_S;
  for (int r = 0; r < 9; ++r) {
    Jet acc(0);
    for (int k = 0; k < 9; ++k) acc += A_inv(r, k) * b[k];
    f_S[r] = acc;
  }
  auto put = [&](int row, const Jet& value) {
    out.rows.block<1, kStandardCount>(row, 0) = value.v.transpose();
    out.rows(row, kStandardCount) = value.a - value.v.dot(pi0);
  };
  const Jet& m_s = pi[kSliderIndex];
  const Jet& m_rot = pi[kRotorIndex];
  for (int i = 0; i < 3; ++i) {
    const Vec3<Jet> fS = f_S.segment<3>(3 * i);
    const Vec3<Jet> fR = rod_force[i] + fS;  // Chen 2021 eq. (38)
    // Slider (point mass at A_i), eq. (40)–(42): F e_z + f_P − f_R + m_s g = m_s ḧ e_z.
    const Vec3<Jet> slider = m_s * (Vec3<double>(0, 0, hdd[i]) - g) + fR;
    put(kRowF + i, slider[2] + m_rot * hdd[i]);
    put(kRowP + 2 * i, slider[0]);
    put(kRowP + 2 * i + 1, slider[1]);
    for (int k = 0; k < 3; ++k) {
      put(kRowR + 3 * i + k, fR[k]);
      put(kRowS + 3 * i + k, fS[k]);
    }
  }
  // Response of f_S to couples: columns 3..8 of A⁻¹ (moments about P).
  out.couple_response = A_inv.block<9, 6>(0, 3);
  for (int i = 0; i < 3; ++i) {
    out.hd[i] = rt.hd[i];
    out.hinge_rate[i] = model.hinge_axis(i).dot(rt.w_rod[i]);
    out.w_rel_W[i] = w - rt.w_rod[i];
  }
  return KinematicsStatus::kOk;
}

}  // namespace pkm::ident
