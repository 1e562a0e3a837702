#pragma once
/// \file types.hpp
/// Fixed-size Eigen aliases used throughout pkmcore. Every hot-path quantity has
/// its size in its type, so nothing here ever touches the heap.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <Eigen/LU>        // fixed-size inverse and determinant

namespace pkm {

template <class Scalar> using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
template <class Scalar> using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
template <class Scalar> using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
template <class Scalar> using Mat6 = Eigen::Matrix<Scalar, 6, 6>;
template <class Scalar> using Mat63 = Eigen::Matrix<Scalar, 6, 3>;
template <class Scalar> using Mat36 = Eigen::Matrix<Scalar, 3, 6>;

/// Skew-symmetric cross-product matrix: skew(a) * b == a.cross(b).
template <class Scalar>
Mat3<Scalar> skew(const Vec3<Scalar>& a) {
  Mat3<Scalar> s;
  s << Scalar(0), -a.z(), a.y(),  //
      a.z(), Scalar(0), -a.x(),   //
      -a.y(), a.x(), Scalar(0);
  return s;
}

}  // namespace pkm
