#pragma once
/// \file model.hpp
/// The immutable description of a 3-PRS machine (geometry, inertia, actuator,
/// limits) and the per-leg constants derived from it once at construction.
///
/// Frames (docs/conventions.md): base frame W with origin at the centre of the
/// circle through the columns, Z up. Column i stands at azimuth φᵢ; its slider
/// point is A_i = R uᵢ + hᵢ e_z with uᵢ = (cos φᵢ, sin φᵢ, 0). The revolute axis
/// is tᵢ = e_z × uᵢ, so rod i stays in the vertical plane through the Z axis
/// and column i. The spherical joint sits at b_i = r uᵢ' in the platform frame
/// P (uᵢ' at the platform-joint azimuth, by default the column azimuth).

#include <array>
#include <cmath>
#include <numbers>

#include "pkm/core/actuator.hpp"
#include "pkm/core/friction.hpp"
#include "pkm/core/rigid_body.hpp"
#include "pkm/core/rotation.hpp"
#include "pkm/core/scalar.hpp"
#include "pkm/core/types.hpp"

namespace pkm::prs3 {

// The actuator, its limits and the slider branch are shared by every mechanism
// (pkm/core/actuator.hpp); the names stay reachable as prs3::… too.
using pkm::ActuatorParameters;
using pkm::Limits;
using pkm::SliderBranch;

template <class Scalar>
struct RodInertia {
  Scalar mass_kg{0};
  Scalar com_from_slider_m{0};  ///< distance of the COM from the R joint A_i along the rod
  /// About the COM in the rod frame: x along the rod (A→B), y along the hinge axis tᵢ,
  /// z = x × y.
  Mat3<Scalar> inertia_com_L{Mat3<Scalar>::Zero()};
};

/// Friction per joint type (Chen 2021 §2, §3.5); the same law in all three legs.
template <class Scalar>
struct FrictionParameters {
  JointFriction<Scalar> prismatic{};  ///< slider on its column, normal force |f_P|
  JointFriction<Scalar> revolute{};   ///< slider–rod hinge, radius r_Q, normal force |f_R|
  JointFriction<Scalar> spherical{};  ///< rod–platform ball, radius r_N, normal force |f_S|

  bool any() const {
    return prismatic.law != FrictionLaw::kNone || revolute.law != FrictionLaw::kNone ||
           spherical.law != FrictionLaw::kNone;
  }
  template <class NewScalar>
  FrictionParameters<NewScalar> cast() const {
    return {prismatic.template cast<NewScalar>(), revolute.template cast<NewScalar>(),
            spherical.template cast<NewScalar>()};
  }
};

/// Everything a robot file says about a 3-PRS. Plain data; see Model for the
/// derived constants. All lengths in m, angles in rad, masses in kg.
template <class Scalar>
struct Parameters {
  RotationChart rotation_chart{RotationChart::kZyx};
  SliderBranch slider_branch{SliderBranch::kAbove};
  Scalar base_radius_m{0};      ///< R
  Scalar platform_radius_m{0};  ///< r
  Scalar rod_length_m{0};       ///< l
  std::array<Scalar, 3> column_azimuth_rad{Scalar(0), Scalar(2 * std::numbers::pi / 3),
                                           Scalar(4 * std::numbers::pi / 3)};
  std::array<Scalar, 3> platform_joint_azimuth_rad{column_azimuth_rad};
  Vec3<Scalar> gravity_W{Scalar(0), Scalar(0), Scalar(-9.81)};  ///< m/s²
  RigidBodyInertia<Scalar> platform{};  ///< platform frame P, origin at the joint-circle centre
  RigidBodyInertia<Scalar> payload{};   ///< rigidly fixed to the platform, frame P
  RodInertia<Scalar> rod{};
  Scalar slider_mass_kg{0};
  ActuatorParameters<Scalar> actuator{};
  Limits<Scalar> limits{};
  FrictionParameters<Scalar> friction{};

  template <class NewScalar>
  Parameters<NewScalar> cast() const {
    Parameters<NewScalar> p;
    p.friction = friction.template cast<NewScalar>();
    p.rotation_chart = rotation_chart;
    p.slider_branch = slider_branch;
    p.base_radius_m = NewScalar(base_radius_m);
    p.platform_radius_m = NewScalar(platform_radius_m);
    p.rod_length_m = NewScalar(rod_length_m);
    for (int i = 0; i < 3; ++i) {
      p.column_azimuth_rad[i] = NewScalar(column_azimuth_rad[i]);
      p.platform_joint_azimuth_rad[i] = NewScalar(platform_joint_azimuth_rad[i]);
    }
    p.gravity_W = gravity_W.template cast<NewScalar>();
    p.platform = platform.template cast<NewScalar>();
    p.payload = payload.template cast<NewScalar>();
    p.rod.mass_kg = NewScalar(rod.mass_kg);
    p.rod.com_from_slider_m = NewScalar(rod.com_from_slider_m);
    p.rod.inertia_com_L = rod.inertia_com_L.template cast<NewScalar>();
    p.slider_mass_kg = NewScalar(slider_mass_kg);
    p.actuator = actuator.template cast<NewScalar>();
    p.limits = limits.template cast<NewScalar>();
    return p;
  }
};

/// Immutable model: the parameters plus per-leg constants computed once.
/// Construct from validated Parameters (pkm::io::load_robot validates; see
/// check_parameters in parameter_check.hpp).
template <class Scalar>
class Model {
 public:
  Model() = default;
  explicit Model(const Parameters<Scalar>& parameters) : parameters_(parameters) {
    using std::abs;
    using std::cos;
    using std::sin;
    const Parameters<Scalar>& p = parameters_;
    for (int i = 0; i < 3; ++i) {
      const Scalar phi = p.column_azimuth_rad[i];
      u_W_[i] << cos(phi), sin(phi), Scalar(0);
      t_W_[i] << -sin(phi), cos(phi), Scalar(0);
      p_WC_[i] = p.base_radius_m * u_W_[i];
      const Scalar psi = p.platform_joint_azimuth_rad[i];
      b_P_[i] << p.platform_radius_m * cos(psi), p.platform_radius_m * sin(psi), Scalar(0);
    }
    // The closed-form parasitic motion (docs/kinematics.md §3) needs columns
    // 120° apart with the platform joints at the same azimuths, to within the
    // rounding of the azimuths in the scalar's precision: 64 ε · 2π (double
    // 9e-14 rad, float 5e-5 rad; 2π/3 rounds to float with an error of 6e-8).
    using R_t = Real<Scalar>;
    equally_spaced_ = true;
    const R_t two_pi = R_t(2 * std::numbers::pi);
    const R_t two_pi_3 = R_t(2 * std::numbers::pi / 3);
    const R_t spacing_tolerance = R_t(64) * epsilon_of<Scalar>() * two_pi;
    for (int i = 0; i < 3; ++i) {
      const R_t d = std::remainder(real_value(p.column_azimuth_rad[i]) - real_value(p.column_azimuth_rad[0]) -
                                       R_t(i) * two_pi_3,
                                   two_pi);
      const R_t dj =
          std::remainder(real_value(p.platform_joint_azimuth_rad[i]) - real_value(p.column_azimuth_rad[i]), two_pi);
      if (std::abs(d) > spacing_tolerance || std::abs(dj) > spacing_tolerance) equally_spaced_ = false;
    }
    const Scalar phi0 = p.column_azimuth_rad[0];
    cos_3phi0_ = cos(Scalar(3) * phi0);
    sin_3phi0_ = sin(Scalar(3) * phi0);
    branch_sign_ = pkm::branch_sign<Scalar>(p.slider_branch);

    // Platform and payload as one rigid body (parallel-axis theorem about the
    // combined COM, platform frame).
    const Scalar m = p.platform.mass_kg + p.payload.mass_kg;
    const Vec3<Scalar> com =
        real_value(m) > Real<Scalar>(0) ? Vec3<Scalar>((p.platform.mass_kg * p.platform.com_B_m + p.payload.mass_kg * p.payload.com_B_m) / m)
                        : Vec3<Scalar>(p.platform.com_B_m);
    auto shifted = [&](const RigidBodyInertia<Scalar>& b) {
      const Vec3<Scalar> c = b.com_B_m - com;
      return Mat3<Scalar>(b.inertia_com_B + b.mass_kg * (c.squaredNorm() * Mat3<Scalar>::Identity() - c * c.transpose()));
    };
    platform_body_.mass_kg = m;
    platform_body_.com_B_m = com;
    platform_body_.inertia_com_B = shifted(p.platform) + shifted(p.payload);
    reflected_rotor_mass_kg_ = pkm::reflected_rotor_mass_kg(p.actuator);
  }

  /// Platform plus payload as one body: mass, COM and inertia about it, frame P.
  const RigidBodyInertia<Scalar>& platform_body() const { return platform_body_; }
  /// J_m (2π/P)², the rotor inertia as a mass moving with each slider.
  const Scalar& reflected_rotor_mass_kg() const { return reflected_rotor_mass_kg_; }

  const Parameters<Scalar>& parameters() const { return parameters_; }

  /// Unit radial direction of column i (world).
  const Vec3<Scalar>& column_direction(int i) const { return u_W_[i]; }
  /// Revolute (hinge) axis of leg i (world), tᵢ = e_z × uᵢ.
  const Vec3<Scalar>& hinge_axis(int i) const { return t_W_[i]; }
  /// Foot of column i (slider point at h = 0), world.
  const Vec3<Scalar>& column_foot(int i) const { return p_WC_[i]; }
  /// Spherical joint i in the platform frame.
  const Vec3<Scalar>& platform_joint(int i) const { return b_P_[i]; }
  /// +1 for SliderBranch::kAbove, −1 for kBelow.
  const Scalar& branch_sign() const { return branch_sign_; }
  bool equally_spaced() const { return equally_spaced_; }
  const Scalar& cos_3phi0() const { return cos_3phi0_; }
  const Scalar& sin_3phi0() const { return sin_3phi0_; }

  template <class NewScalar>
  Model<NewScalar> cast() const {
    return Model<NewScalar>(parameters_.template cast<NewScalar>());
  }

 private:
  Parameters<Scalar> parameters_{};
  std::array<Vec3<Scalar>, 3> u_W_{};
  std::array<Vec3<Scalar>, 3> t_W_{};
  std::array<Vec3<Scalar>, 3> p_WC_{};
  std::array<Vec3<Scalar>, 3> b_P_{};
  RigidBodyInertia<Scalar> platform_body_{};
  Scalar reflected_rotor_mass_kg_{0};
  Scalar branch_sign_{1};
  Scalar cos_3phi0_{1};
  Scalar sin_3phi0_{0};
  bool equally_spaced_{true};
};

}  // namespace pkm::prs3
