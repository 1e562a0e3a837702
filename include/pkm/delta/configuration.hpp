#pragma once
/// \file configuration.hpp
/// The position-level state of the linear delta: what inverse and forward
/// kinematics compute and everything above them (Jacobians, dynamics) reads.
/// Preallocated, fixed size.
///
/// Leg i runs from the slider joint B_i = R uᵢ + hᵢ e_z to the platform joint
/// D_i = p + r uᵢ (Minh 2020 Fig. 2 names); its leg vector is
///   nᵢ = D_i − B_i = p − cᵢ − hᵢ e_z,  cᵢ = (R − r) uᵢ,  |nᵢ| = l.

#include <array>
#include <cmath>

#include "pkm/core/types.hpp"
#include "pkm/delta/leg_angles.hpp"
#include "pkm/delta/model.hpp"

namespace pkm::delta {

template <class Scalar>
struct Configuration {
  Vec3<Scalar> p_WP{Vec3<Scalar>::Zero()};  ///< platform centre P = (x_p, y_p, z_p) [m]
  Vec3<Scalar> h_m{Vec3<Scalar>::Zero()};   ///< slider heights along +Z (Minh 2020: dᵢ = −hᵢ) [m]
  std::array<Vec3<Scalar>, 3> p_WB{};       ///< slider joint B_i = R uᵢ + hᵢ e_z
  std::array<Vec3<Scalar>, 3> p_WD{};       ///< platform joint D_i = p + r uᵢ
  std::array<Vec3<Scalar>, 3> n_BD_W{};     ///< leg vector nᵢ = D_i − B_i, |nᵢ| = l
  /// Minh 2020 Model-1 Cardan angles of each leg (eq. (12), leg_angles.hpp).
  Vec3<Scalar> theta_rad{Vec3<Scalar>::Zero()};
  Vec3<Scalar> gamma_rad{Vec3<Scalar>::Zero()};
  /// Angle between leg i and its column, measured from the direction that
  /// points from the slider toward the platform side (−e_z for sliders above,
  /// +e_z below): 0 = leg along the column, π/2 = leg horizontal (singular).
  /// Not differentiable (Jet derivative infinite) at 0, a leg exactly vertical.
  Vec3<Scalar> leg_angle_rad{Vec3<Scalar>::Zero()};
};

/// Given config.p_WP and config.h_m, fills the joint points, leg vectors and
/// leg angles of leg i. No check: the caller has solved |nᵢ| = l.
template <class Scalar>
void update_leg_geometry(const Model<Scalar>& model, int i, Configuration<Scalar>& config) {
  using std::atan2;
  using std::sqrt;
  const Parameters<Scalar>& par = model.parameters();
  const Vec3<Scalar>& u = model.column_direction(i);
  config.p_WB[i] = par.base_radius_m * u;
  config.p_WB[i][2] = config.h_m[i];
  config.p_WD[i] = config.p_WP + par.platform_radius_m * u;
  // nᵢ = p − cᵢ − hᵢ e_z (Minh 2020 eq. (4), d = −h)
  config.n_BD_W[i] = config.p_WD[i] - config.p_WB[i];
  const Vec3<Scalar>& n = config.n_BD_W[i];
  compute_leg_angles(u, n, config.theta_rad[i], config.gamma_rad[i]);
  config.leg_angle_rad[i] =
      atan2(sqrt(n[0] * n[0] + n[1] * n[1]), -model.branch_sign() * n[2]);
}

}  // namespace pkm::delta
