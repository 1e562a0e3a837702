#pragma once
/// \file minh2020_disturbance.hpp
/// The generalised disturbance of the linear delta's simulations in Minh &
/// Quyen 2020 §5: d(s) = ⅓ [sin 20t, cos 20t, sin 20t, …] over the model's
/// redundant coordinates s (12 for Model 1; Model 2 takes the first 6). Its
/// projection onto the sliders is project_disturbance (projected_dynamics.hpp).

#include <cmath>

#include "pkm/delta/dynamics_model1.hpp"

namespace pkm::delta {

/// Minh 2020 §5: d(t) = ⅓ [sin 20t, cos 20t, …] (length 12), times `scale`.
template <class Scalar>
Vec12<Scalar> minh2020_disturbance(const Scalar& t_s, const Scalar& scale = Scalar(1)) {
  using std::cos;
  using std::sin;
  const Scalar s = sin(Scalar(20) * t_s) / Scalar(3) * scale, c = cos(Scalar(20) * t_s) / Scalar(3) * scale;
  Vec12<Scalar> d;
  for (int k = 0; k < 12; ++k) d[k] = (k % 2 == 0) ? s : c;
  return d;
}

}  // namespace pkm::delta
