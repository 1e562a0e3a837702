/// \file base_parameters.cpp
/// Numerical base parameters by column-pivoted QR at random states.

#include "pkm/ident/base_parameters.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "pkm/ident/regressor.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::ident {

Vec3<double> central_pose(const prs3::Model<double>& model) {
  const prs3::Parameters<double>& p = model.parameters();
  double h_mid = 0;
  if (std::isfinite(p.limits.slider_min_m) && std::isfinite(p.limits.slider_max_m)) {
    h_mid = 0.5 * (p.limits.slider_min_m + p.limits.slider_max_m);
  }
  const Vec3<double> h(h_mid, h_mid, h_mid);
  Vec3<double> q = prs3::forward_kinematics_cold_start(model, h);
  // Level platform, all sliders equal: the cold start is exact when r < R.
  prs3::Configuration<double> c;
  prs3::VelocityKinematics<double> v;
  if (prs3::check_pose(model, q, c, v).reachable()) return q;
  // Otherwise lean the rods 30° from the column.
  const double dr = p.base_radius_m - p.platform_radius_m;
  const double vertical = std::sqrt(std::max(p.rod_length_m * p.rod_length_m - dr * dr, 0.0));
  return Vec3<double>(h_mid - model.branch_sign() * vertical, 0, 0);
}

BaseParameters compute_base_parameters(const prs3::Model<double>& model, const BaseParameterOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3<double> q0 = central_pose(model);
  Eigen::MatrixXd Y(3 * options.states, kStandardCount);
  int filled = 0, attempts = 0;
  SampleRegressor s;
  prs3::Configuration<double> c;
  prs3::VelocityKinematics<double> v;
  while (filled < options.states && attempts < 50 * options.states) {
    ++attempts;
    const Vec3<double> q = q0 + Vec3<double>(options.stroke_m * u(rng), options.tilt_rad * u(rng),
                                             options.tilt_rad * u(rng));
    if (prs3::compute_inverse_kinematics(model, q, c) != KinematicsStatus::kOk) continue;
    if (prs3::compute_velocity_kinematics(model, c, v) != KinematicsStatus::kOk) continue;
    const Vec3<double> qd(0.2 * u(rng), 2 * u(rng), 2 * u(rng));
    const Vec3<double> qdd(2 * u(rng), 20 * u(rng), 20 * u(rng));
    if (compute_sample_regressor(model, q, qd, qdd, s) != KinematicsStatus::kOk) continue;
    Y.middleRows<3>(3 * filled) = s.rows.block<3, kStandardCount>(kRowF, 0);
    ++filled;
  }
  if (filled < options.states) {
    throw std::runtime_error("compute_base_parameters: only " + std::to_string(filled) + " of " +
                             std::to_string(options.states) + " random poses around z = " +
                             std::to_string(q0[0]) + " m were reachable");
  }
  // Unit-scaled columns so the rank decision does not depend on units.
  // Columns below 1e-9 of the largest are structural zeros (round-off only).
  Eigen::VectorXd scale(kStandardCount);
  double largest = 0;
  for (int k = 0; k < kStandardCount; ++k) largest = std::max(largest, Y.col(k).norm());
  for (int k = 0; k < kStandardCount; ++k) {
    const double n = Y.col(k).norm();
    if (n <= 1e-9 * largest) Y.col(k).setZero();
    scale[k] = n > 1e-9 * largest ? n : 1.0;
  }
  // Entries rounded to 1e-11 of the largest: columns that tie in exact
  // arithmetic (e.g. a mass and a first moment a constant length apart) then
  // tie exactly, so the pivoting picks by column order, not by the round-off
  // of how the regressor was evaluated.
  Eigen::MatrixXd Ys = Y * scale.cwiseInverse().asDiagonal();
  {
    const double quantum = 1e-11 * std::max(Ys.cwiseAbs().maxCoeff(), 1e-300);
    Ys = (Ys / quantum).array().round().matrix() * quantum;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ys);
  const Eigen::MatrixXd R = qr.matrixR().topRows(kStandardCount).triangularView<Eigen::Upper>();
  const double r00 = std::abs(R(0, 0));
  int rank = 0;
  while (rank < kStandardCount && std::abs(R(rank, rank)) > options.tolerance * r00) ++rank;
  BaseParameters b;
  b.rank = rank;
  const auto& perm = qr.colsPermutation().indices();
  std::vector<int> dependent;
  for (int k = 0; k < kStandardCount; ++k) (k < rank ? b.base_index : dependent).push_back(perm[k]);
  // Ys P₂ = Ys P₁ K_d with K_d = R₁₁⁻¹ R₁₂ (SymPyBotics dyn_parm_dep.py), unscaled:
  // β = π₁ + D₁⁻¹ K_d D₂ π₂.
  const Eigen::MatrixXd R11 = R.topLeftCorner(rank, rank);
  const Eigen::MatrixXd R12 = R.topRightCorner(rank, kStandardCount - rank);
  const Eigen::MatrixXd Kd = R11.triangularView<Eigen::Upper>().solve(R12);
  b.K = Eigen::MatrixXd::Zero(rank, kStandardCount);
  for (int i = 0; i < rank; ++i) {
    b.K(i, b.base_index[i]) = 1.0;
    for (int j = 0; j < kStandardCount - rank; ++j) {
      double k = Kd(i, j) * scale[dependent[j]] / scale[b.base_index[i]];
      if (std::abs(Kd(i, j)) < 1e-8) k = 0;  // round-off of a structural zero
      b.K(i, dependent[j]) = k;
    }
  }
  for (int j : dependent) {
    bool used = false;
    for (int i = 0; i < rank; ++i) used = used || b.K(i, j) != 0;
    (used ? b.regrouped : b.no_effect).push_back(j);
  }
  for (int i = 0; i < rank; ++i) {
    std::ostringstream name;
    name << kStandardNames[b.base_index[i]];
    for (int j : dependent) {
      const double k = b.K(i, j);
      if (k == 0) continue;
      name << (k > 0 ? " + " : " - ") << std::abs(k) << " " << kStandardNames[j];
    }
    b.names.push_back(name.str());
  }
  return b;
}

}  // namespace pkm::ident
