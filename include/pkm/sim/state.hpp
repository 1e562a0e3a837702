#pragma once
/// \file state.hpp
/// The mechanical state of the simulated 3-PRS as both integrators report it.

#include "pkm/core/types.hpp"

namespace pkm::sim {

struct MechanismState {
  double t_s{0};
  Vec3<double> q{Vec3<double>::Zero()};   ///< (z [m], α [rad], β [rad])
  Vec3<double> qd{Vec3<double>::Zero()};  ///< (ż, α̇, β̇)
  double x_m{0}, y_m{0}, gamma_rad{0};    ///< parasitic motion
  Vec3<double> h_m{Vec3<double>::Zero()};     ///< slider heights
  Vec3<double> hd_m_s{Vec3<double>::Zero()};  ///< slider rates
  /// max |Φᵢ| = max ||dᵢ|² − l²| / (2l) ≈ max ||dᵢ| − l|, m (0 by construction on the ODE path)
  double constraint_residual_m{0};
  /// max |Φ_s v|ᵢ, m/s (velocity-level closure)
  double velocity_residual_m_s{0};
  double kinetic_J{0};
  double potential_J{0};
};

}  // namespace pkm::sim
