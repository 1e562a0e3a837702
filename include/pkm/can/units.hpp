#pragma once
/// \file units.hpp
/// Drive units ⇄ SI for one ball-screw axis, from the shared actuator block
/// (pkm/core/actuator.hpp): slider force ⇄ motor torque by screw lead P and
/// efficiency η (Huang 2025 eq. (56), τ = F P / (2π η)) ⇄ per-mille of the
/// rated torque (CiA 402 0x6071 target torque / 0x6077 torque actual, INT16,
/// ‰ of 0x6076); encoder counts (0x6064, INT32) ⇄ slider position
/// h = offset + d · counts · P / counts_per_rev, with d = ±1 the counting
/// direction (d = −1: the motor's positive direction moves the slider down, so
/// its positive torque pushes down too). Mechanism-independent: built once
/// from any robot's actuator block, the encoder and rated torque overridable
/// per axis by a bus description (runs/bus_config.hpp); the conversions are
/// O(1), noexcept.

#include <cmath>
#include <cstdint>

#include "pkm/core/actuator.hpp"

namespace pkm::can {

class DriveUnits {
 public:
  DriveUnits() = default;
  /// From the actuator block of the robot (screw_lead_m, efficiency,
  /// rated_torque_Nm, encoder_counts_per_rev). `max_torque_permille` is the
  /// 0x6072 limit the commands are clamped to; `h_offset_m` is the slider
  /// position at 0 counts.
  explicit DriveUnits(const ActuatorParameters<double>& actuator, std::uint16_t max_torque_permille = 1000,
                      double h_offset_m = 0.0)
      : torque_per_force_m_(pkm::torque_per_force_m(actuator)),  // τ/F, Huang 2025 eq. (56)
        rated_torque_Nm_(actuator.rated_torque_Nm),
        metres_per_count_(pkm::metres_per_count(actuator)),
        encoder_counts_per_rev_(actuator.encoder_counts_per_rev),
        h_offset_m_(h_offset_m),
        max_permille_(max_torque_permille) {}
  /// From any mechanism's model (3-PRS or delta): its parameters' actuator block.
  template <class MechanismModel>
    requires requires(const MechanismModel& m) { m.parameters().actuator; }
  explicit DriveUnits(const MechanismModel& model, std::uint16_t max_torque_permille = 1000, double h_offset_m = 0.0)
      : DriveUnits(model.parameters().actuator, max_torque_permille, h_offset_m) {}

  /// Setup: an axis whose encoder or motor differs from the robot file's
  /// actuator block (a bus description's encoder and rated_torque keys).
  DriveUnits& set_encoder(double counts_per_rev, int direction) {
    metres_per_count_ = metres_per_count_ * encoder_counts_per_rev_ / counts_per_rev;
    encoder_counts_per_rev_ = counts_per_rev;
    direction_ = direction < 0 ? -1 : 1;
    return *this;
  }
  DriveUnits& set_rated_torque(double rated_torque_Nm) {
    rated_torque_Nm_ = rated_torque_Nm;
    return *this;
  }
  DriveUnits& set_offset(double h_offset_m) {
    h_offset_m_ = h_offset_m;
    return *this;
  }
  DriveUnits& set_max_torque_permille(std::uint16_t permille) {
    max_permille_ = permille;
    return *this;
  }

  /// Motor torque (in the motor's positive direction) for a slider force, and back.
  double torque_from_force_Nm(double force_N) const { return direction_ * force_N * torque_per_force_m_; }
  double force_from_torque_N(double torque_Nm) const { return direction_ * torque_Nm / torque_per_force_m_; }

  /// Target torque 0x6071 for a slider force, rounded, clamped to ±0x6072.
  std::int16_t permille_from_force(double force_N) const {
    const double pm = 1000.0 * torque_from_force_Nm(force_N) / rated_torque_Nm_;
    const double lim = max_permille_;
    if (!(pm == pm)) return 0;  // NaN → no torque
    const double c = pm > lim ? lim : (pm < -lim ? -lim : pm);
    return static_cast<std::int16_t>(std::lround(c));
  }
  /// The smallest 0x6072 limit (‰ of rated) that passes |F| ≤ force_max_N:
  /// ⌈1000 τ(F)/τ_rated⌉ in 1..32767 (an infinite limit gives 32767).
  static std::uint16_t permille_limit_for_force(const ActuatorParameters<double>& actuator, double force_max_N) {
    const DriveUnits u(actuator);
    return u.permille_limit_for(force_max_N);
  }
  /// The same for this axis (its rated torque).
  std::uint16_t permille_limit_for(double force_max_N) const {
    const double pm = std::ceil(1000.0 * std::abs(force_max_N) * torque_per_force_m_ / rated_torque_Nm_ - 1e-9);
    if (!(pm < 32767.0)) return 32767;
    return static_cast<std::uint16_t>(pm < 1.0 ? 1.0 : pm);
  }
  template <class MechanismModel>
    requires requires(const MechanismModel& m) { m.parameters().actuator; }
  static std::uint16_t permille_limit_for_force(const MechanismModel& model, double force_max_N) {
    return permille_limit_for_force(model.parameters().actuator, force_max_N);
  }
  /// Slider force for a torque in ‰ of rated (0x6077 torque actual).
  double force_from_permille(std::int16_t permille) const {
    return force_from_torque_N(rated_torque_Nm_ * permille / 1000.0);
  }

  double position_from_counts_m(std::int32_t counts) const {
    return h_offset_m_ + direction_ * counts * metres_per_count_;
  }
  /// Counts for a slider position, rounded, saturated to INT32 (NaN → 0).
  std::int32_t counts_from_position(double h_m) const {
    return saturate_counts(direction_ * (h_m - h_offset_m_) / metres_per_count_);
  }
  /// 0x606C velocity actual (counts/s) → slider velocity, m/s.
  double velocity_from_counts(std::int32_t counts_per_s) const { return direction_ * counts_per_s * metres_per_count_; }
  /// Slider velocity → counts/s (0x60FF target velocity), rounded, saturated.
  std::int32_t counts_from_velocity(double hd_mps) const { return saturate_counts(direction_ * hd_mps / metres_per_count_); }
  /// A slider length as a count of encoder increments (no offset, no sign).
  double counts_per_metre() const { return 1.0 / metres_per_count_; }

  double torque_per_force_m() const { return torque_per_force_m_; }
  double rated_torque_Nm() const { return rated_torque_Nm_; }
  double metres_per_count() const { return metres_per_count_; }
  std::uint16_t max_torque_permille() const { return max_permille_; }
  int direction() const { return direction_; }
  double h_offset_m() const { return h_offset_m_; }
  double encoder_counts_per_rev() const { return encoder_counts_per_rev_; }

 private:
  static std::int32_t saturate_counts(double c) {
    if (!(c == c)) return 0;
    if (c >= 2147483647.0) return 2147483647;
    if (c <= -2147483648.0) return -2147483647 - 1;
    return static_cast<std::int32_t>(std::llround(c));
  }

  double torque_per_force_m_{0.005 / (2 * 3.141592653589793)};
  double rated_torque_Nm_{1};
  double metres_per_count_{0.005 / 131072};
  double encoder_counts_per_rev_{131072};
  double h_offset_m_{0};
  int direction_{1};
  std::uint16_t max_permille_{1000};
};

}  // namespace pkm::can
