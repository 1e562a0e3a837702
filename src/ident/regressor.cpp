/// \file regressor.cpp
/// SampleRegressor by forward-mode differentiation of the Newton–Euler
/// reactions w.r.t. the standard inertial parameters.

#include "pkm/ident/regressor.hpp"

#include <ceres/jet.h>

#include <Eigen/LU>

#include "pkm/prs3/joint_reactions.hpp"

namespace pkm::ident {

namespace {
using Jet = ceres::Jet<double, kStandardCount>;
}

KinematicsStatus compute_sample_regressor(const prs3::Model<double>& model, const Vec3<double>& q,
                                          const Vec3<double>& qd, const Vec3<double>& qdd,
                                          SampleRegressor& out) {
  // π₀ seeded as the Jet's infinitesimal part: column k of the Jacobian is ∂/∂π_k.
  const Eigen::Matrix<double, kStandardCount, 1> pi0 = standard_parameters(model.parameters());
  prs3::Parameters<Jet> pj = model.parameters().cast<Jet>();
  Jet pi[kStandardCount];
  for (int k = 0; k < kStandardCount; ++k) pi[k] = Jet(pi0[k], k);
  apply_standard_parameters(pi, pj);
  const prs3::Model<Jet> jet_model(pj);
  prs3::DynamicsData<Jet> data;
  prs3::JointReactions<Jet> reactions;
  prs3::ReactionOptions options;
  options.friction = false;
  const KinematicsStatus status =
      prs3::compute_joint_reactions(jet_model, q.cast<Jet>().eval(), qd.cast<Jet>().eval(),
                                    qdd.cast<Jet>().eval(), prs3::PlatformWrench<Jet>{}, options, data,
                                    reactions);
  if (status != KinematicsStatus::kOk) return status;
  auto put = [&](int row, const Jet& value) {
    out.rows.block<1, kStandardCount>(row, 0) = value.v.transpose();
    out.rows(row, kStandardCount) = value.a - value.v.dot(pi0);
  };
  for (int i = 0; i < 3; ++i) {
    put(kRowF + i, reactions.F_N[i]);
    put(kRowP + 2 * i, reactions.f_P_W[i][0]);
    put(kRowP + 2 * i + 1, reactions.f_P_W[i][1]);
    for (int k = 0; k < 3; ++k) {
      put(kRowR + 3 * i + k, reactions.f_R_W[i][k]);
      put(kRowS + 3 * i + k, reactions.f_S_W[i][k]);
    }
  }
  // Response of f_S to couples (joint_reactions.hpp's 9×9 system). For loads
  // with zero resultant the moment reference point does not matter, so P is
  // used instead of the (π-dependent) platform COM.
  Eigen::Matrix<double, 9, 9> A = Eigen::Matrix<double, 9, 9>::Zero();
  for (int i = 0; i < 3; ++i) {
    Vec3<double> r_PB, d_AB;
    for (int k = 0; k < 3; ++k) {
      r_PB[k] = data.config.r_PB_W[i][k].a;
      d_AB[k] = data.config.d_AB_W[i][k].a;
    }
    const Vec3<double>& t = model.hinge_axis(i);
    A.block<3, 3>(0, 3 * i).setIdentity();
    A.block<3, 3>(3, 3 * i) = skew(r_PB);
    A.block<1, 3>(6 + i, 3 * i) = -t.cross(d_AB).transpose();
    out.hinge_axis_W[i] = t;
  }
  const Eigen::PartialPivLU<Eigen::Matrix<double, 9, 9>> lu(A);
  const Eigen::Matrix<double, 9, 9> A_inv = lu.inverse();
  out.couple_response = A_inv.block<9, 6>(0, 3);
  Vec3<double> w;
  for (int k = 0; k < 3; ++k) w[k] = data.rates.V[3 + k].a;
  for (int i = 0; i < 3; ++i) {
    out.hd[i] = data.rates.hd[i].a;
    Vec3<double> w_rod;
    for (int k = 0; k < 3; ++k) w_rod[k] = data.rates.w_rod[i][k].a;
    out.hinge_rate[i] = model.hinge_axis(i).dot(w_rod);
    out.w_rel_W[i] = w - w_rod;
  }
  return KinematicsStatus::kOk;
}

}  // namespace pkm::ident
