#pragma once
/// \file excitation.hpp
/// Excitation trajectories for identification: finite Fourier series in
/// q = (z, α, β) (Swevers et al. 1997),
///   q_j(t) = q0_j + Σ_k a_jk/(kω) sin(kωt) − b_jk/(kω) cos(kωt),
/// with the coefficients optimised for the condition number of the
/// column-scaled base regressor (plus slider Coulomb and viscous columns)
/// subject to the workspace (check_pose) and the force limit.
/// Setup-time only.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "pkm/ident/base_parameters.hpp"
#include "pkm/ident/motion_data.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/prs3/model.hpp"

namespace pkm::ident {

struct FourierTrajectory {
  double period_s{10};
  Vec3<double> q0{Vec3<double>::Zero()};
  Eigen::Matrix<double, 3, Eigen::Dynamic> a, b;  ///< 3 × harmonics, units of q̇
  int harmonics() const { return static_cast<int>(a.cols()); }
  /// q, q̇, q̈ at t (analytic derivatives).
  void evaluate(double t, Vec3<double>& q, Vec3<double>& qd, Vec3<double>& qdd) const;
};

struct ExcitationOptions {
  int harmonics{5};
  double period_s{10};
  int evaluation_samples{120};   ///< over one period, for the criterion
  int iterations{400};           ///< (1+1)-evolution strategy steps
  std::uint64_t seed{1};
  double stroke_m{0.04};         ///< bound on |z − z₀|
  double tilt_rad{0.2};          ///< bound on |α|, |β|
  /// Called after each optimiser step with the steps done and `iterations`
  /// (a progress display; empty: not called).
  std::function<void(int done, int total)> progress;
};

struct ExcitationResult {
  FourierTrajectory trajectory;
  double condition_number{0};
  bool in_workspace{false};     ///< every sample of one period passed check_pose and |F| ≤ force_max
};

/// Optimises a trajectory around central_pose(model).
ExcitationResult optimise_excitation(const prs3::Model<double>& model, const BaseParameters& base,
                                     const ExcitationOptions& options = {});

/// Condition number of the unit-scaled base regressor on `samples` points of
/// one period (infinity when a point is outside the workspace).
double excitation_condition(const prs3::Model<double>& model, const BaseParameters& base,
                            const FourierTrajectory& trajectory, int samples, bool* in_workspace = nullptr);

/// Samples [0, duration] at `rate_hz`: columns t, z, alpha, beta, dz, dalpha,
/// dbeta, ddz, ddalpha, ddbeta, h1, h2, h3, dh1, dh2, dh3, ddh1, ddh2, ddh3.
/// Throws std::runtime_error naming the first unreachable time.
io::CsvTable sample_trajectory(const prs3::Model<double>& model, const FourierTrajectory& trajectory,
                               double duration_s, double rate_hz);

/// The TaskSample of every table row (columns z … ddbeta).
std::vector<TaskSample> task_samples(const io::CsvTable& table);

}  // namespace pkm::ident
