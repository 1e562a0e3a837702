#pragma once
/// \file scalar.hpp
/// Helpers that let the same template code run with `double`, `float` (the
/// firmware build, docs/firmware.md) and `ceres::Jet<double, N>`
/// (identification differentiates through it). Math functions are called
/// unqualified after `using std::sin;` etc., so ADL picks `ceres::sin` for Jets.
///
/// Tolerances of the kinematics derive from the precision of the scalar's real
/// part, `std::numeric_limits<Real<Scalar>>`, times a length of the model:
/// a few ulps · r for a residual, √ε for a step-size test. A double literal in
/// a float instantiation would promote the arithmetic to double (software
/// double on a Cortex-M4F), so comparisons use Real<Scalar> constants.

#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace pkm {

namespace detail {
template <class Scalar, class = void>
struct RealType {
  using type = Scalar;  // float, double, long double
};
/// A Jet (or any dual-number type with a real part `.a`): the type of `.a`, recursively.
template <class Scalar>
struct RealType<Scalar, std::enable_if_t<!std::is_arithmetic_v<Scalar>>> {
  using type = typename RealType<std::remove_cvref_t<decltype(std::declval<const Scalar&>().a)>>::type;
};
}  // namespace detail

/// The arithmetic type of a scalar's plain value: float for float, double for
/// double and for ceres::Jet<double, N>.
template <class Scalar>
using Real = typename detail::RealType<Scalar>::type;

/// The plain value of a scalar as double: itself for arithmetic types, `.a` for
/// a Jet. For reports and setup code; hot paths compare with real_value.
template <class Scalar>
double value_of(const Scalar& s) {
  if constexpr (std::is_arithmetic_v<Scalar>) {
    return static_cast<double>(s);
  } else {
    return value_of(s.a);
  }
}

/// The plain value of a scalar in its own precision (Real<Scalar>): no
/// conversion for float or double, `.a` for a Jet.
template <class Scalar>
Real<Scalar> real_value(const Scalar& s) {
  if constexpr (std::is_arithmetic_v<Scalar>) {
    return s;
  } else {
    return real_value(s.a);
  }
}

/// Machine epsilon of the scalar's real part (2⁻²³ for float, 2⁻⁵² for double and Jets).
template <class Scalar>
constexpr Real<Scalar> epsilon_of() {
  return std::numeric_limits<Real<Scalar>>::epsilon();
}

/// √ε of the scalar's real part, as a constant expression (Newton's iteration
/// for the square root; std::sqrt is not constexpr in C++20). The resolution of
/// a quantity computed as √(a² − b²) near zero: a vertical rod component, the
/// distance between two coincident roots. double 1.49e-8, float 3.45e-4.
template <class Scalar>
constexpr Real<Scalar> sqrt_epsilon_of() {
  using R = Real<Scalar>;
  const R x = epsilon_of<Scalar>();
  R g(1);
  for (int i = 0; i < 64; ++i) g = (g + x / g) / R(2);
  return g;
}

/// True when the plain value of `s` is finite (Jets: the real part only).
template <class Scalar>
bool is_finite(const Scalar& s) {
  return std::isfinite(real_value(s));
}

}  // namespace pkm
