#pragma once
/// \file rigid_body.hpp
/// Inertial parameters of one rigid body: mass, centre of mass and the
/// rotational inertia about the centre of mass, both in the body's own frame.

#include "pkm/core/types.hpp"

namespace pkm {

template <class Scalar>
struct RigidBodyInertia {
  Scalar mass_kg{0};
  Vec3<Scalar> com_B_m{Vec3<Scalar>::Zero()};             ///< centre of mass in body frame B
  Mat3<Scalar> inertia_com_B{Mat3<Scalar>::Zero()};       ///< about the COM, axes of B, kg·m²

  template <class NewScalar>
  RigidBodyInertia<NewScalar> cast() const {
    return {NewScalar(mass_kg), com_B_m.template cast<NewScalar>(),
            inertia_com_B.template cast<NewScalar>()};
  }
};

/// Symmetric inertia tensor from the six values Ixx Iyy Izz Ixy Ixz Iyz
/// (products of inertia as tensor entries, I_xy = -∫xy dm convention NOT applied:
/// the values are the matrix entries themselves).
template <class Scalar>
Mat3<Scalar> inertia_from_six(const Scalar& ixx, const Scalar& iyy, const Scalar& izz,
                              const Scalar& ixy, const Scalar& ixz, const Scalar& iyz) {
  Mat3<Scalar> i;
  i << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return i;
}

}  // namespace pkm
