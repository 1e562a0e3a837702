#pragma once
/// \file loads.hpp
/// Loads on the simulated 3-PRS: slider drive forces and an external platform
/// wrench, held over an interval (zero-order hold) and optionally a function
/// of time added on top (disturbances evaluated inside the integrator).

#include <functional>

#include "pkm/core/types.hpp"
#include "pkm/prs3/dynamics.hpp"

namespace pkm::sim {

/// Loads held over an integration interval: drive force on each slider along
/// +Z (actuator plus any disturbance) and an external wrench on the platform.
template <class Scalar>
struct AppliedLoads {
  Vec3<Scalar> slider_force_N{Vec3<Scalar>::Zero()};
  prs3::PlatformWrench<Scalar> wrench{};

  template <class NewScalar>
  AppliedLoads<NewScalar> cast() const {
    AppliedLoads<NewScalar> out;
    out.slider_force_N = slider_force_N.template cast<NewScalar>();
    out.wrench.force_W_N = wrench.force_W_N.template cast<NewScalar>();
    out.wrench.couple_W_Nm = wrench.couple_W_Nm.template cast<NewScalar>();
    return out;
  }
};

/// A time-varying load added to the held one at every evaluation time t (s)
/// inside the integrator: `loads` arrives holding the held value; add to it.
/// Set at setup; calling it must not allocate (a plain lambda does not).
using LoadFunction = std::function<void(double t_s, AppliedLoads<double>& loads)>;

}  // namespace pkm::sim
