#pragma once
/// \file actuator_limits.hpp
/// What is enforced after every controller, every cycle: non-finite values
/// trip a safe stop (torque off), force saturation, slew-rate limit, and the
/// slider stroke (outside it, only forces that push the slider back are passed).
/// Real-time: no allocation, no exceptions; the result says what acted.

#include <cmath>
#include <cstdint>

#include "pkm/core/types.hpp"

namespace pkm::control {

struct ActuatorLimitsConfig {
  double force_max_N{INFINITY};            ///< |Fᵢ| ≤ force_max
  double slew_rate_max_N_per_s{INFINITY};  ///< |dFᵢ/dt| ≤ slew_rate_max
  double slider_min_m{-INFINITY};
  double slider_max_m{INFINITY};
  double slider_speed_max_m_s{INFINITY};  ///< |ḣᵢ| above it is a safety stop (the loop's, not the limiter's)
};

/// What a limiter pass changed or decided: bit flags in a std::uint8_t word
/// (named constants of the word's type, not an unscoped enum).
inline constexpr std::uint8_t kLimitNone = 0;
inline constexpr std::uint8_t kLimitSaturated = 1 << 0;
inline constexpr std::uint8_t kLimitSlewed = 1 << 1;
inline constexpr std::uint8_t kLimitStroke = 1 << 2;
inline constexpr std::uint8_t kLimitNonFinite = 1 << 3;  ///< safe stop: the output is zero torque

class ActuatorLimiter {
 public:
  ActuatorLimiter() = default;
  explicit ActuatorLimiter(const ActuatorLimitsConfig& config) : config_(config) {}

  void reset(const Vec3<double>& last_output = Vec3<double>::Zero()) { last_ = last_output; }

  /// Limits `command` in place given the measured slider heights; returns the flags.
  [[nodiscard]] std::uint8_t apply(Vec3<double>& command, const Vec3<double>& h_m, double dt) {
    std::uint8_t flags = kLimitNone;
    if (!command.allFinite() || !h_m.allFinite()) {
      command.setZero();
      last_.setZero();
      return kLimitNonFinite;
    }
    for (int i = 0; i < 3; ++i) {
      double f = command[i];
      if (std::abs(f) > config_.force_max_N) {
        f = std::copysign(config_.force_max_N, f);
        flags |= kLimitSaturated;
      }
      const double max_step = config_.slew_rate_max_N_per_s * dt;
      if (std::abs(f - last_[i]) > max_step) {
        f = last_[i] + std::copysign(max_step, f - last_[i]);
        flags |= kLimitSlewed;
      }
      // Outside the stroke only a force back toward it is allowed.
      if ((h_m[i] > config_.slider_max_m && f > 0) || (h_m[i] < config_.slider_min_m && f < 0)) {
        f = 0;
        flags |= kLimitStroke;
      }
      command[i] = f;
    }
    last_ = command;
    return flags;
  }

 private:
  ActuatorLimitsConfig config_{};
  Vec3<double> last_{Vec3<double>::Zero()};
};

}  // namespace pkm::control
