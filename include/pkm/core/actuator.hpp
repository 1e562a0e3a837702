#pragma once
/// \file actuator.hpp
/// What every slider-driven mechanism of this library shares: a vertical
/// slider on a ball screw turned by a motor with an encoder. The actuator's
/// parameters and limits, which side of its joint the slider sits on, and
/// the unit conversions of one axis, written once:
///
///   slider height    h = counts · P / counts_per_rev + offset       [m]
///   motor torque     τ = F P / (2π η)            (Huang 2025 eq. (56)) [N·m]
///   drive units      τ‰ = 1000 τ / τ_rated       (CiA 402 0x6071/0x6077, INT16)
///
/// with P the screw lead (m/rev) and η the screw efficiency. The holding force
/// at rest is a mechanism's business (it needs the mechanism's dynamics); the
/// shared interface is the HoldingForceModel concept below, filled in by
/// prs3::compute_holding_forces and delta::compute_holding_forces.
/// Header-only, Scalar-templated, allocation-free; no mechanism header.

#include <cmath>
#include <concepts>
#include <cstdint>
#include <numbers>

#include "pkm/core/scalar.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"

namespace pkm {

/// Where a slider sits relative to the platform joint it drives.
enum class SliderBranch {
  kAbove,  ///< hᵢ = B_iz + √(l² − ρᵢ²)  (Huang 2025 eq. (9))
  kBelow,  ///< hᵢ = B_iz − √(l² − ρᵢ²)  (Wang 2016 eq. (5))
};

/// +1 for SliderBranch::kAbove, −1 for kBelow.
template <class Scalar>
Scalar branch_sign(SliderBranch branch) {
  return branch == SliderBranch::kAbove ? Scalar(1) : Scalar(-1);
}

/// One ball-screw axis: screw, motor, encoder (the same in all three legs).
template <class Scalar>
struct ActuatorParameters {
  Scalar screw_lead_m{Scalar(0.005)};           ///< P, slider travel per motor revolution, m
  Scalar efficiency{1};                   ///< screw efficiency η (Huang 2025 eq. (56))
  Scalar rotor_inertia_kgm2{0};           ///< motor + screw inertia about the screw axis
  Scalar rated_torque_Nm{1};              ///< for per-mille torque units (CiA 402 0x6076)
  Scalar encoder_counts_per_rev{131072};  ///< motor encoder resolution
  Scalar encoder_noise_counts{0};         ///< standard deviation of the encoder noise, counts

  template <class NewScalar>
  ActuatorParameters<NewScalar> cast() const {
    return {NewScalar(screw_lead_m),       NewScalar(efficiency),
            NewScalar(rotor_inertia_kgm2), NewScalar(rated_torque_Nm),
            NewScalar(encoder_counts_per_rev), NewScalar(encoder_noise_counts)};
  }
};

/// The machine's limits, enforced by the workspace checks and the loop's limiter.
template <class Scalar>
struct Limits {
  Scalar slider_min_m{-INFINITY};
  Scalar slider_max_m{INFINITY};
  Scalar rod_angle_max_rad{Scalar(std::numbers::pi / 2)};  ///< |rod angle from the column|
  Scalar force_max_N{INFINITY};                    ///< |Fᵢ| saturation
  Scalar min_jacobian_rcond{Scalar(1e-6)};               ///< below: reported as near-singular
  Scalar slider_speed_max_m_s{INFINITY};           ///< |ḣᵢ| above it: a run's safety stop (docs/robustness.md)

  template <class NewScalar>
  Limits<NewScalar> cast() const {
    return {NewScalar(slider_min_m),      NewScalar(slider_max_m),      NewScalar(rod_angle_max_rad),
            NewScalar(force_max_N),       NewScalar(min_jacobian_rcond), NewScalar(slider_speed_max_m_s)};
  }
};

// ---- encoder counts ⇄ slider position ---------------------------------------

/// Slider travel per encoder count, P / counts_per_rev [m].
template <class Scalar>
Scalar metres_per_count(const ActuatorParameters<Scalar>& a) {
  return a.screw_lead_m / a.encoder_counts_per_rev;
}

/// Slider height for an encoder reading: h = counts · P / counts_per_rev + offset [m].
inline double slider_height_from_counts(std::int64_t counts, double screw_lead_m, double counts_per_rev,
                                        double offset_m = 0.0) {
  return static_cast<double>(counts) * screw_lead_m / counts_per_rev + offset_m;
}
/// The same from the actuator block.
inline double slider_height_from_counts(std::int64_t counts, const ActuatorParameters<double>& a,
                                        double offset_m = 0.0) {
  return slider_height_from_counts(counts, a.screw_lead_m, a.encoder_counts_per_rev, offset_m);
}

/// The encoder reading as a real number before rounding, (h − offset) · counts_per_rev / P
/// (what a simulated encoder adds its noise to).
template <class Scalar>
Scalar encoder_counts_exact(const Scalar& h_m, const ActuatorParameters<Scalar>& a,
                            const Scalar& offset_m = Scalar(0)) {
  return (h_m - offset_m) / a.screw_lead_m * a.encoder_counts_per_rev;
}

/// The reading of an ideal encoder at slider height h: the nearest count.
inline std::int64_t encoder_counts_from_height(double h_m, const ActuatorParameters<double>& a,
                                               double offset_m = 0.0) {
  return std::llround(encoder_counts_exact(h_m, a, offset_m));
}

// ---- slider force ⇄ motor torque ⇄ per-mille -----------------------------------

/// τ/F = P / (2π η), constant for a ball screw [N·m/N = m] (Huang 2025 eq. (56)).
template <class Scalar>
Scalar torque_per_force_m(const ActuatorParameters<Scalar>& a) {
  return a.screw_lead_m / (Scalar(2 * std::numbers::pi) * a.efficiency);
}

/// Motor torque for a slider force: τ = F P / (2π η) (Huang 2025 eq. (56)) [N·m].
template <class Scalar>
Scalar motor_torque_from_force(const ActuatorParameters<Scalar>& a, const Scalar& force_N) {
  return force_N * a.screw_lead_m / (Scalar(2 * std::numbers::pi) * a.efficiency);
}

/// Slider force for a motor torque, the inverse of motor_torque_from_force [N].
template <class Scalar>
Scalar force_from_motor_torque(const ActuatorParameters<Scalar>& a, const Scalar& torque_Nm) {
  return torque_Nm * Scalar(2 * std::numbers::pi) * a.efficiency / a.screw_lead_m;
}

/// Motor torque in per-mille of the rated torque (CiA 402 0x6071 / 0x6077 units,
/// before rounding and clamping to INT16): 1000 τ / τ_rated.
template <class Scalar>
Scalar torque_permille_from_torque(const ActuatorParameters<Scalar>& a, const Scalar& torque_Nm) {
  return Scalar(1000) * torque_Nm / a.rated_torque_Nm;
}

/// Motor torque for a per-mille value of the rated torque: τ_rated · ‰ / 1000 [N·m].
template <class Scalar>
Scalar torque_from_permille(const ActuatorParameters<Scalar>& a, const Scalar& permille) {
  return a.rated_torque_Nm * permille / Scalar(1000);
}

// ---- rotor inertia -------------------------------------------------------------

/// J_m (2π/P)²: the rotor (motor + screw) inertia seen as a mass moving with the
/// slider, θ = 2π h / P (Wang 2016 eq. (21)); it adds inertia, not weight [kg].
template <class Scalar>
Scalar reflected_rotor_mass_kg(const ActuatorParameters<Scalar>& a) {
  const Scalar ratio = Scalar(2 * std::numbers::pi) / a.screw_lead_m;
  return a.rotor_inertia_kgm2 * ratio * ratio;
}

// ---- holding force at rest -----------------------------------------------------

/// A mechanism model that can say which slider forces hold it at rest at given
/// slider heights: a free function found by argument-dependent lookup,
///
///   KinematicsStatus compute_holding_forces(const Model&, const Vec3<double>& h_m, Vec3<double>& F_N);
///
/// (forward kinematics from h, then inverse dynamics with q̇ = q̈ = 0). The CAN
/// start-up preload and the simulated plants' consistent start use it, so one
/// implementation per mechanism serves both.
template <class Model>
concept HoldingForceModel = requires(const Model& model, const Vec3<double>& h_m, Vec3<double>& F_N) {
  { compute_holding_forces(model, h_m, F_N) } -> std::same_as<KinematicsStatus>;
};

}  // namespace pkm
