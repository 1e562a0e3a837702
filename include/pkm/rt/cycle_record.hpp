#pragma once
/// \file cycle_record.hpp
/// What one control cycle leaves behind: a fixed-size POD record the loop
/// fills, the runner completes with timing, and the telemetry ring carries to
/// the CSV writer. "Task" coordinates are (z, α, β) for the 3-PRS and
/// (x, y, z) for the linear delta (docs/control.md §Telemetry lists the
/// columns).

#include <cstdint>
#include <string_view>

#include "pkm/control/stop_reason.hpp"
#include "pkm/core/types.hpp"

namespace pkm::rt {

/// Why the loop is in safe stop: the flag word of control/stop_reason.hpp
/// (the controller step's reasons and the runner's), named here as before.
using control::kStopEstimator;
using control::kStopHighestBit;
using control::kStopNonFiniteInput;
using control::kStopNonFiniteOutput;
using control::kStopNone;
using control::kStopOverrun;
using control::kStopPlant;
using control::kStopRequested;
using control::kStopSpeed;
using control::kStopStroke;
using control::kStopWatchdog;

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
