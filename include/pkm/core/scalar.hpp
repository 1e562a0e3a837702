#pragma once
/// \file scalar.hpp
/// Helpers that let the same template code run with `double` and with
/// `ceres::Jet<double, N>` (identification differentiates through it).
/// Math functions are called unqualified after `using std::sin;` etc., so ADL
/// picks `ceres::sin` for Jets.

#include <cmath>
#include <type_traits>

namespace pkm {

/// The plain value of a scalar: itself for arithmetic types, `.a` for a Jet.
template <class Scalar>
double value_of(const Scalar& s) {
  if constexpr (std::is_arithmetic_v<Scalar>) {
    return static_cast<double>(s);
  } else {
    return value_of(s.a);
  }
}

/// True when the plain value of `s` is finite (Jets: the real part only).
template <class Scalar>
bool is_finite(const Scalar& s) {
  return std::isfinite(value_of(s));
}

}  // namespace pkm
