#pragma once
/// \file stop_reason.hpp
/// Why a controller is in safe stop: bit flags in a std::uint16_t word (0 =
/// running). Named constants of the flag word's type, not an unscoped enum,
/// so a reason set never converts silently to or from another enum. The
/// controller step (prs3_controller.hpp, delta_controller.hpp) latches the
/// first five; the runner around it (pkm::rt) the others.

#include <cstdint>

namespace pkm::control {

inline constexpr std::uint16_t kStopNone = 0;
inline constexpr std::uint16_t kStopNonFiniteInput = 1 << 0;   ///< a sensor value was NaN/inf
inline constexpr std::uint16_t kStopNonFiniteOutput = 1 << 1;  ///< the controller produced NaN/inf
inline constexpr std::uint16_t kStopEstimator = 1 << 2;        ///< forward kinematics failed on the measured heights
inline constexpr std::uint16_t kStopWatchdog = 1 << 3;         ///< the loop stalled longer than the watchdog timeout
inline constexpr std::uint16_t kStopOverrun = 1 << 4;          ///< overrun policy kStop
inline constexpr std::uint16_t kStopPlant = 1 << 5;            ///< the (simulated) plant reported a fault
inline constexpr std::uint16_t kStopRequested = 1 << 6;        ///< an operator / API stop
inline constexpr std::uint16_t kStopStroke = 1 << 7;           ///< a measured slider height outside [slider_min, slider_max]
inline constexpr std::uint16_t kStopSpeed = 1 << 8;            ///< an estimated slider speed above limits.slider_speed_max
inline constexpr std::uint16_t kStopHighestBit = kStopSpeed;   ///< the last named bit (for listing them)

}  // namespace pkm::control
