#pragma once
/// \file rt_plant.hpp
/// CanDrives behind pkm::rt::Plant (include/pkm/rt/plant.hpp), so the 1 kHz
/// loop drives real CiA 402 drives like a simulated plant:
///   read()    → CanDrives::read_sensors (drain frames, supervisor)
///   write(F)  → keeps F
///   advance() → CanDrives::write_forces (402 steppers → RPDOs → SYNC); in
///               lock-step it then waits, bounded, for the TPDOs of that SYNC
///               (CanDrives::await_feedback), so the loop cannot run ahead of
///               drives that move one period per SYNC; in real time the
///               loop's scheduler, not the plant, waits for the next period.
/// Time: `options.clock` (the wall clock the drives' heartbeats and the SDO
/// timeouts live on), or without one the adapter's own clock advanced by dt
/// (set_time() sets it). advance() returns kFault once the master is in safe
/// stop or start-up failed, or when a lock-step wait times out;
/// fault_message() then says which drive and why. Stale feedback (a read
/// after a SYNC that finds no new TPDO from some axis) is counted here; more
/// than MasterConfig::stale_limit_cycles of them in a row are the master's
/// fault kStaleFeedback (quick stop), reported like any other.
///
/// Feedback is one period old: the drives sample their TPDO at the SYNC that
/// applies the torque, so the read of cycle k sees the pose at the SYNC of
/// cycle k − 1 (docs/canopen.md §Cycle).
/// No allocation or exceptions after construction.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>

#include "pkm/can/can_drives.hpp"
#include "pkm/can/clock.hpp"
#include "pkm/can/units.hpp"
#include "pkm/rt/latency_histogram.hpp"
#include "pkm/rt/plant.hpp"

namespace pkm::can {

struct CanPlantOptions {
  ClockUs clock{nullptr};  ///< master time; null: own time advanced by dt per advance()
  bool lockstep{false};    ///< advance() waits for every axis's TPDO of its SYNC (needs `clock`)
  TimeUs feedback_timeout_us{100'000};  ///< lock-step: longest wait for one SYNC's TPDOs
  /// The units the loop reads counts in (the robot's actuator, the run's
  /// encoder offsets): read() hands the loop counts_from_position(h) of the
  /// heights the drives report through their own units (a bus file's encoder,
  /// direction, homing offset). Empty: the drives' counts as they are.
  std::optional<std::array<DriveUnits, 3>> loop_units{};
};

/// What the adapter counted (read from any thread only after the run).
struct CanPlantCounters {
  std::uint64_t syncs{0};            ///< advance() calls that sent RPDOs + SYNC
  std::uint64_t stale_reads{0};      ///< reads after a SYNC with no new TPDO from some axis
  std::uint64_t longest_stale_run{0};  ///< most stale reads in a row (the master stops above
                                       ///< MasterConfig::stale_limit_cycles: kStaleFeedback)
  std::uint64_t feedback_timeouts{0};  ///< lock-step waits that gave up
};

class CanDrivesPlant final : public rt::Plant {
 public:
  /// Throws std::invalid_argument for lock-step without a clock.
  explicit CanDrivesPlant(CanDrives& drives, TimeUs t0_us = 0, const CanPlantOptions& options = {})
      : drives_(&drives), now_us_(t0_us), options_(options) {
    if (options_.lockstep && options_.clock == nullptr)
      throw std::invalid_argument("CanDrivesPlant: lock-step needs a clock (CanPlantOptions::clock)");
    if (options_.lockstep && options_.feedback_timeout_us <= 0)
      throw std::invalid_argument("CanDrivesPlant: feedback_timeout_us must be > 0");
  }

  void set_time(TimeUs now_us) { now_us_ = now_us; }

  void read(rt::SensorFrame& sensors) override {
    const bool was_running = last_.phase == MasterPhase::kRunning;  // the SYNC went out while running
    drives_->read_sensors(now(), last_);
    if (synced_since_read_ && !last_.fresh && was_running) {
      ++counters_.stale_reads;
      if (++stale_run_ > counters_.longest_stale_run) counters_.longest_stale_run = stale_run_;
    } else if (last_.fresh) {
      stale_run_ = 0;
    }
    synced_since_read_ = false;
    for (int i = 0; i < 3; ++i)
      sensors.encoder_counts[i] = options_.loop_units ? (*options_.loop_units)[i].counts_from_position(last_.h_m[i])
                                                      : last_.encoder_counts[i];
    sensors.use_heights = false;
    sensors.use_rates = false;
  }
  void write(const Vec3<double>& force_N) override { force_N_ = force_N; }
  rt::PlantStatus advance(double dt_s) override {
    drives_->write_forces(force_N_, now());
    ++counters_.syncs;
    synced_since_read_ = true;
    if (options_.clock == nullptr) now_us_ += static_cast<TimeUs>(std::llround(dt_s * 1e6));
    if (failed_) return rt::PlantStatus::kFault;
    if (options_.lockstep) {
      const FeedbackWait w = drives_->await_feedback(options_.feedback_timeout_us, options_.clock);
      feedback_wait_.add(w.waited_us * 1000);
      if (!w.complete && !w.master_stopped) {
        ++counters_.feedback_timeouts;
        const int a = w.missing_axis;
        std::snprintf(fault_, sizeof fault_,
                      "lock-step: axis %d (node %u) sent no TPDO within %lld ms of SYNC %llu", a,
                      unsigned{drives_->master().config().drives[a].node_id},
                      static_cast<long long>(options_.feedback_timeout_us / 1000),
                      static_cast<unsigned long long>(counters_.syncs));
        failed_ = true;
        return rt::PlantStatus::kFault;
      }
    }
    const MasterPhase p = drives_->master().phase();
    if (p == MasterPhase::kSafeStop || p == MasterPhase::kStartupFailed) {
      format_error(drives_->master().error(), fault_, sizeof fault_);
      failed_ = true;
      return rt::PlantStatus::kFault;
    }
    return rt::PlantStatus::kOk;
  }
  /// The drives do not know the pose: NaN (telemetry shows it as missing).
  Vec3<double> true_pose() const override {
    return Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  /// The drives move with the wall clock (or their own SYNCs): skipped slots are not replayed.
  bool advances_itself() const override { return true; }
  const char* fault_message() const override { return fault_; }

  const DriveSensors& last_sensors() const { return last_; }
  const CanPlantCounters& counters() const { return counters_; }
  /// Lock-step: time from SYNC sent to the last TPDO of it received (1 µs bins).
  const rt::LatencyHistogram& feedback_wait() const { return feedback_wait_; }

 private:
  TimeUs now() const { return options_.clock != nullptr ? options_.clock() : now_us_; }

  CanDrives* drives_;
  TimeUs now_us_;
  CanPlantOptions options_;
  Vec3<double> force_N_{Vec3<double>::Zero()};
  DriveSensors last_{};
  CanPlantCounters counters_{};
  rt::LatencyHistogram feedback_wait_{1000};
  bool synced_since_read_{false};
  std::uint64_t stale_run_{0};
  bool failed_{false};
  char fault_[192]{};
};

}  // namespace pkm::can
