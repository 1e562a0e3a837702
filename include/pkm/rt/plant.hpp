#pragma once
/// \file plant.hpp
/// What the control loop drives, seen from the loop: read the sensors, write
/// the command, advance one period. Implemented by the simulated plants
/// (sim_plant_adapter.hpp, delta_plant.hpp, the tests' RK4 plant) and, on a
/// machine, by a drive interface (pkm/can/rt_plant.hpp: advance() sends the
/// SYNC and, in lock-step, waits for the drives' answer). read/write/advance
/// must not allocate or throw; reset() may.

#include <array>
#include <cstdint>

#include "pkm/core/types.hpp"

namespace pkm::rt {

/// One sensor sample. Encoders count from h = 0 (h = counts · lead / counts_per_rev).
/// `use_heights` lets a test or an analog sensor give h directly (may be NaN);
/// `use_rates` adds measured slider rates ḣ (a tachometer, or the exact rates of
/// a test plant), which then replace the α–β filter's estimate.
struct SensorFrame {
  std::array<std::int64_t, 3> encoder_counts{};
  bool use_heights{false};
  Vec3<double> h_m{Vec3<double>::Zero()};
  bool use_rates{false};
  Vec3<double> hd_m_s{Vec3<double>::Zero()};
};

enum class [[nodiscard]] PlantStatus : std::uint8_t { kOk = 0, kFault };

class Plant {
 public:
  virtual ~Plant() = default;
  /// Sensors at the current plant time.
  virtual void read(SensorFrame& sensors) = 0;
  /// The slider forces held over the next advance (zero-order hold), N.
  virtual void write(const Vec3<double>& force_N) = 0;
  /// Advances by dt_s with the last written command.
  virtual PlantStatus advance(double dt_s) = 0;
  /// Ground truth in task coordinates ((z, α, β) or (x, y, z)), for telemetry.
  virtual Vec3<double> true_pose() const = 0;
  /// What went wrong after kFault (a string the plant owns; valid until its next call).
  virtual const char* fault_message() const { return ""; }
  /// True for a plant that moves without advance() — drives on a bus live on
  /// the wall clock (or on their own SYNCs): the session then does not replay
  /// skipped slots through advance(). False for a simulation (the default).
  virtual bool advances_itself() const { return false; }
};

}  // namespace pkm::rt
