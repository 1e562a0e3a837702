#pragma once
/// \file controller_signals.hpp
/// What goes into a controller step and what comes out of it: encoder counts
/// (or heights) in, slider forces and motor torques out, with the estimate and
/// the flags a log or a drive needs. Fixed-size, Scalar-templated.

#include <array>
#include <cstdint>

#include "pkm/control/stop_reason.hpp"
#include "pkm/core/types.hpp"

namespace pkm::control {

/// One cycle's measurements.
template <class Scalar>
struct ControllerInputTpl {
  /// Position actual values (CiA 402 0x6064 is INT32), counts; h = counts · P / cpr + offset.
  std::array<std::int32_t, 3> encoder_counts{};
  bool use_heights{false};  ///< take h_m instead of the counts (simulation, tests)
  Vec3<Scalar> h_m{Vec3<Scalar>::Zero()};
  bool use_rates{false};  ///< take hd_m_s (measured rates) instead of the estimator's
  Vec3<Scalar> hd_m_s{Vec3<Scalar>::Zero()};
};

/// One cycle's result. Fields not reached in a cycle that stops keep the
/// previous cycle's values; force_N and torque_Nm are zero in safe stop.
template <class Scalar>
struct ControllerOutputTpl {
  Vec3<Scalar> force_N{Vec3<Scalar>::Zero()};    ///< slider force command after the limits
  Vec3<Scalar> torque_Nm{Vec3<Scalar>::Zero()};  ///< motor torque F P / (2π η) (Huang 2025 eq. (56))
  Vec3<Scalar> h_m{Vec3<Scalar>::Zero()};        ///< measured slider heights
  Vec3<Scalar> h_ref_m{Vec3<Scalar>::Zero()};    ///< reference slider heights
  Vec3<Scalar> q{Vec3<Scalar>::Zero()};          ///< estimate, task coordinates
  Vec3<Scalar> error{Vec3<Scalar>::Zero()};      ///< q − q_ref
  Vec3<Scalar> surface{Vec3<Scalar>::Zero()};    ///< sliding variable s (0 for other laws)
  std::uint16_t stop_reason{kStopNone};          ///< latched reasons (stop_reason.hpp); 0 = running
  std::uint8_t limit_flags{0};                   ///< what the limiter did (actuator_limits.hpp)
};

using ControllerInput = ControllerInputTpl<double>;
using ControllerOutput = ControllerOutputTpl<double>;

}  // namespace pkm::control
