#pragma once
/// \file cycle_record.hpp
/// What one control cycle leaves behind: a fixed-size POD record the loop
/// fills, the runner completes with timing, and the telemetry ring carries to
/// the CSV writer. "Task" coordinates are (z, α, β) for the 3-PRS and
/// (x, y, z) for the linear delta (docs/control.md §Telemetry lists the
/// columns).

#include <cstdint>
#include <string_view>

#include "pkm/core/types.hpp"

namespace pkm::rt {

/// Why the loop is in safe stop: bit flags in a std::uint16_t word (0 =
/// running). Named constants of the flag word's type, not an unscoped enum,
/// so a reason set never converts silently to or from another enum.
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

/// Human-readable list of the bits in `reasons` ("watchdog, plant fault").
std::string_view stop_reason_name(std::uint16_t single_bit);

struct CycleRecord {
  std::uint64_t cycle{0};
  double t_s{0};                          ///< grid time of the cycle, s from the start
  Vec3<double> q_ref{Vec3<double>::Zero()};   ///< reference, task coordinates
  Vec3<double> q{Vec3<double>::Zero()};       ///< estimate, task coordinates
  Vec3<double> q_true{Vec3<double>::Zero()};  ///< plant truth (simulation only; NaN otherwise)
  Vec3<double> h_m{Vec3<double>::Zero()};     ///< measured slider heights
  Vec3<double> h_ref_m{Vec3<double>::Zero()};
  Vec3<double> force_N{Vec3<double>::Zero()};     ///< slider force command after limits
  Vec3<double> torque_Nm{Vec3<double>::Zero()};   ///< motor torque F P / (2π η) (Huang 2025 eq. (56))
  Vec3<double> error{Vec3<double>::Zero()};       ///< q − q_ref
  Vec3<double> surface{Vec3<double>::Zero()};     ///< sliding variable s (0 for other laws)
  double wake_latency_us{0};
  double compute_us{0};
  std::uint32_t skipped_before{0};  ///< grid slots skipped just before this cycle
  std::uint16_t stop_reason{kStopNone};
  std::uint8_t limit_flags{0};      ///< control::LimitFlags
  std::uint8_t late{0};             ///< this cycle ended after the next slot
};

}  // namespace pkm::rt
