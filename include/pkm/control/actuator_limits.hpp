#pragma once
/// \file actuator_limits.hpp
/// What is enforced after every controller, every cycle: non-finite values
/// trip a safe stop (torque off), force saturation, slew-rate limit, and the
/// slider stroke (outside it, only forces that push the slider back are passed).
/// Real-time: no allocation, no exceptions; the result says what acted.
/// Scalar-templated; `ActuatorLimiter` is the double instantiation.

#include <cmath>
#include <cstdint>
#include <limits>

#include "pkm/core/types.hpp"

namespace pkm::control {

template <class Scalar>
struct ActuatorLimitsConfigTpl {
  static constexpr Scalar kInf = std::numeric_limits<Scalar>::infinity();
  Scalar force_max_N{kInf};            ///< |Fᵢ| ≤ force_max
  Scalar slew_rate_max_N_per_s{kInf};  ///< |dFᵢ/dt| ≤ slew_rate_max
  Scalar slider_min_m{-kInf};
  Scalar slider_max_m{kInf};
  Scalar slider_speed_max_m_s{kInf};  ///< |ḣᵢ| above it is a safety stop (the loop's, not the limiter's)

  template <class NewScalar>
  ActuatorLimitsConfigTpl<NewScalar> cast() const {
    return {NewScalar(force_max_N), NewScalar(slew_rate_max_N_per_s), NewScalar(slider_min_m),
            NewScalar(slider_max_m), NewScalar(slider_speed_max_m_s)};
  }
};
using ActuatorLimitsConfig = ActuatorLimitsConfigTpl<double>;

/// What a limiter pass changed or decided: bit flags in a std::uint8_t word
/// (named constants of the word's type, not an unscoped enum).
inline constexpr std::uint8_t kLimitNone = 0;
inline constexpr std::uint8_t kLimitSaturated = 1 << 0;
inline constexpr std::uint8_t kLimitSlewed = 1 << 1;
inline constexpr std::uint8_t kLimitStroke = 1 << 2;
inline constexpr std::uint8_t kLimitNonFinite = 1 << 3;  ///< safe stop: the output is zero torque

template <class Scalar>
class ActuatorLimiterTpl {
 public:
  ActuatorLimiterTpl() = default;
  explicit ActuatorLimiterTpl(const ActuatorLimitsConfigTpl<Scalar>& config) : config_(config) {}

  void reset(const Vec3<Scalar>& last_output = Vec3<Scalar>::Zero()) { last_ = last_output; }

  /// Limits `command` in place given the measured slider heights; returns the flags.
  [[nodiscard]] std::uint8_t apply(Vec3<Scalar>& command, const Vec3<Scalar>& h_m, Scalar dt) {
    using std::abs;
    using std::copysign;
    std::uint8_t flags = kLimitNone;
    if (!command.allFinite() || !h_m.allFinite()) {
      command.setZero();
      last_.setZero();
      return kLimitNonFinite;
    }
    for (int i = 0; i < 3; ++i) {
      Scalar f = command[i];
      if (abs(f) > config_.force_max_N) {
        f = copysign(config_.force_max_N, f);
        flags |= kLimitSaturated;
      }
      const Scalar max_step = config_.slew_rate_max_N_per_s * dt;
      if (abs(f - last_[i]) > max_step) {
        f = last_[i] + copysign(max_step, f - last_[i]);
        flags |= kLimitSlewed;
      }
      // Outside the stroke only a force back toward it is allowed.
      if ((h_m[i] > config_.slider_max_m && f > Scalar(0)) || (h_m[i] < config_.slider_min_m && f < Scalar(0))) {
        f = Scalar(0);
        flags |= kLimitStroke;
      }
      command[i] = f;
    }
    last_ = command;
    return flags;
  }

 private:
  ActuatorLimitsConfigTpl<Scalar> config_{};
  Vec3<Scalar> last_{Vec3<Scalar>::Zero()};
};
using ActuatorLimiter = ActuatorLimiterTpl<double>;

}  // namespace pkm::control
