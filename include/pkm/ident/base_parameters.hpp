#pragma once
/// \file base_parameters.hpp
/// Base (identifiable) parameters of the drive-force regressor: a
/// rank-revealing QR (Eigen ColPivHouseholderQR) of Y_F stacked at random
/// states, β = π₁ + K_d π₂ (Gautier 1991; the numerical recipe of
/// SymPyBotics dyn_parm_dep.py). docs/identification.md §2.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pkm/ident/inertial_parameters.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::ident {

struct BaseParameters {
  int rank{0};
  std::vector<int> base_index;       ///< standard indices of the base columns, pivot order
  Eigen::MatrixXd K;                 ///< β = K π (rank × kStandardCount)
  std::vector<std::string> names;    ///< "slider.m + 1 rod.m", one per β
  /// Standard parameters with no effect on F at all (zero columns).
  std::vector<int> no_effect;
  /// Standard parameters regrouped into a base parameter (dependent columns).
  std::vector<int> regrouped;
  Eigen::VectorXd project(const Eigen::Matrix<double, kStandardCount, 1>& pi) const { return K * pi; }
};

struct BaseParameterOptions {
  int states{400};             ///< random (q, q̇, q̈)
  double tolerance{1e-9};      ///< |R_kk| / |R_00| below: dependent (unit-scaled columns)
  std::uint64_t seed{7};
  double tilt_rad{0.2};        ///< |α|, |β| of the random poses
  double stroke_m{0.04};       ///< |z − z₀|
};

/// The base parameters of the geometry in `model` (throws std::runtime_error
/// when no random pose is reachable).
BaseParameters compute_base_parameters(const prs3::Model<double>& model,
                                       const BaseParameterOptions& options = {});

/// A reachable central pose: level platform with the sliders at mid-stroke
/// (or at the height where the rods lean 30° when the stroke is unbounded).
Vec3<double> central_pose(const prs3::Model<double>& model);

}  // namespace pkm::ident
