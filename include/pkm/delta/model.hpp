#pragma once
/// \file model.hpp
/// The immutable description of a linear delta (Minh & Quyen 2020, "3-PRS"
/// delta with parallelogram legs): three vertical sliders on radius R, legs of
/// length l to a translating platform of radius r.
///
/// Frames and signs as for the 3-PRS (docs/conventions.md): base origin at the
/// centre of the column circle, Z up, hᵢ slider height along +Z, Fᵢ along +Z.
/// The paper's slider coordinate dᵢ is a depth: dᵢ = −hᵢ (Minh 2020 eq. (12)).

#include <array>
#include <cmath>
#include <numbers>

#include "pkm/core/actuator.hpp"
#include "pkm/core/types.hpp"

namespace pkm::delta {

// Shared by every mechanism (pkm/core/actuator.hpp); reachable as delta::… too.
using pkm::ActuatorParameters;
using pkm::Limits;
using pkm::SliderBranch;

template <class Scalar>
struct Parameters {
  SliderBranch slider_branch{SliderBranch::kAbove};  ///< sliders above the platform (Minh 2020)
  Scalar base_radius_m{0};      ///< R
  Scalar platform_radius_m{0};  ///< r
  Scalar rod_length_m{0};       ///< l (parallelogram length)
  std::array<Scalar, 3> column_azimuth_rad{Scalar(0), Scalar(2 * std::numbers::pi / 3),
                                           Scalar(4 * std::numbers::pi / 3)};
  Vec3<Scalar> gravity_W{Scalar(0), Scalar(0), Scalar(-9.81)};
  Scalar platform_mass_kg{0};   ///< m_p (translating only: rotational inertia never enters)
  Scalar payload_mass_kg{0};
  Scalar slider_mass_kg{0};     ///< m₁
  Scalar leg_mass_kg{0};        ///< m₂, one parallelogram leg
  /// Leg (bar) inertia about its COM in the leg frame, x along the bar
  /// (Minh 2020 Model 1: diag(0, m l²/12, m l²/12)).
  Mat3<Scalar> leg_inertia_com_L{Mat3<Scalar>::Zero()};
  ActuatorParameters<Scalar> actuator{};
  Limits<Scalar> limits{};

  template <class NewScalar>
  Parameters<NewScalar> cast() const {
    Parameters<NewScalar> p;
    p.slider_branch = slider_branch;
    p.base_radius_m = NewScalar(base_radius_m);
    p.platform_radius_m = NewScalar(platform_radius_m);
    p.rod_length_m = NewScalar(rod_length_m);
    for (int i = 0; i < 3; ++i) p.column_azimuth_rad[i] = NewScalar(column_azimuth_rad[i]);
    p.gravity_W = gravity_W.template cast<NewScalar>();
    p.platform_mass_kg = NewScalar(platform_mass_kg);
    p.payload_mass_kg = NewScalar(payload_mass_kg);
    p.slider_mass_kg = NewScalar(slider_mass_kg);
    p.leg_mass_kg = NewScalar(leg_mass_kg);
    p.leg_inertia_com_L = leg_inertia_com_L.template cast<NewScalar>();
    p.actuator = actuator.template cast<NewScalar>();
    p.limits = limits.template cast<NewScalar>();
    return p;
  }
};

/// J_m (2π/P)²: the rotor (motor + screw) inertia seen as a mass moving with
/// each slider (Wang 2016 eq. (21)); it adds inertia, not weight.
template <class Scalar>
Scalar reflected_rotor_mass_kg(const Parameters<Scalar>& p) {
  return pkm::reflected_rotor_mass_kg(p.actuator);
}

/// Immutable model with per-leg constants: uᵢ radial unit vector and the
/// offset cᵢ = (R − r) uᵢ of the sphere centres (Minh 2020 eq. (4)).
template <class Scalar>
class Model {
 public:
  Model() = default;
  explicit Model(const Parameters<Scalar>& parameters) : parameters_(parameters) {
    using std::cos;
    using std::sin;
    for (int i = 0; i < 3; ++i) {
      const Scalar phi = parameters_.column_azimuth_rad[i];
      u_W_[i] << cos(phi), sin(phi), Scalar(0);
      offset_W_[i] = (parameters_.base_radius_m - parameters_.platform_radius_m) * u_W_[i];
    }
    branch_sign_ = pkm::branch_sign<Scalar>(parameters_.slider_branch);
  }
  const Parameters<Scalar>& parameters() const { return parameters_; }
  const Vec3<Scalar>& column_direction(int i) const { return u_W_[i]; }
  /// (R − r) uᵢ: where leg i's sphere is centred, relative to the slider point, in xy.
  const Vec3<Scalar>& leg_offset(int i) const { return offset_W_[i]; }
  const Scalar& branch_sign() const { return branch_sign_; }

  template <class NewScalar>
  Model<NewScalar> cast() const {
    return Model<NewScalar>(parameters_.template cast<NewScalar>());
  }

 private:
  Parameters<Scalar> parameters_{};
  std::array<Vec3<Scalar>, 3> u_W_{};
  std::array<Vec3<Scalar>, 3> offset_W_{};
  Scalar branch_sign_{1};
};

}  // namespace pkm::delta
