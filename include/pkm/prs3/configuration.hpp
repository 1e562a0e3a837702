#pragma once
/// \file configuration.hpp
/// The position-level state of a 3-PRS: what inverse kinematics computes and
/// everything above it (Jacobians, dynamics) reads. Preallocated, fixed size.

#include <array>

#include "pkm/core/rotation.hpp"
#include "pkm/core/types.hpp"

namespace pkm::prs3 {

template <class Scalar>
struct Configuration {
  Vec3<Scalar> q{Vec3<Scalar>::Zero()};  ///< independent coordinates (z [m], α [rad], β [rad])
  Scalar x_m{0}, y_m{0}, gamma_rad{0};   ///< parasitic coordinates, fixed by the plane constraints
  EulerTrig<Scalar> trig{};                     ///< sin/cos of (α, β, γ)
  Mat3<Scalar> R_WP{Mat3<Scalar>::Identity()};  ///< platform orientation (chart of the model)
  Vec3<Scalar> p_WP{Vec3<Scalar>::Zero()};      ///< platform centre P = (x, y, z)
  Vec3<Scalar> h_m{Vec3<Scalar>::Zero()};       ///< slider heights along +Z from the base origin
  std::array<Vec3<Scalar>, 3> p_WA{};    ///< revolute joint (slider point) A_i
  std::array<Vec3<Scalar>, 3> p_WB{};    ///< spherical joint B_i
  std::array<Vec3<Scalar>, 3> r_PB_W{};  ///< B_i − P in world axes (R_WP b_i)
  std::array<Vec3<Scalar>, 3> d_AB_W{};  ///< rod vector B_i − A_i, |d| = l

  Scalar z() const { return q[0]; }
  Scalar alpha() const { return q[1]; }
  Scalar beta() const { return q[2]; }
};

}  // namespace pkm::prs3
