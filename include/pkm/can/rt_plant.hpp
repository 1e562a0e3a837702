#pragma once
/// \file rt_plant.hpp
/// CanDrives behind pkm::rt::Plant (include/pkm/rt/plant.hpp), so the 1 kHz
/// loop drives real CiA 402 drives like a simulated plant:
///   read()    → CanDrives::read_sensors (drain frames, supervisor)
///   write(F)  → keeps F
///   advance() → CanDrives::write_forces (402 steppers → RPDOs → SYNC); the
///               loop's scheduler, not the plant, waits for the next period.
/// Time: the adapter's own clock advanced by dt (or set with set_time() from
/// the loop's clock). advance() returns kFault once the master is in safe
/// stop or start-up failed; fault_message() names the error class.
/// No allocation or exceptions after construction.

#include <cmath>
#include <limits>

#include "pkm/can/can_drives.hpp"
#include "pkm/rt/plant.hpp"

namespace pkm::can {

class CanDrivesPlant final : public rt::Plant {
 public:
  explicit CanDrivesPlant(CanDrives& drives, TimeUs t0_us = 0) : drives_(&drives), now_us_(t0_us) {}

  void set_time(TimeUs now_us) { now_us_ = now_us; }

  void read(rt::SensorFrame& sensors) override {
    drives_->read_sensors(now_us_, last_);
    for (int i = 0; i < 3; ++i) sensors.encoder_counts[i] = last_.encoder_counts[i];
    sensors.use_heights = false;
    sensors.use_rates = false;
  }
  void write(const Vec3<double>& force_N) override { force_N_ = force_N; }
  rt::PlantStatus advance(double dt_s) override {
    drives_->write_forces(force_N_, now_us_);
    now_us_ += static_cast<TimeUs>(std::llround(dt_s * 1e6));
    const MasterPhase p = drives_->master().phase();
    return (p == MasterPhase::kSafeStop || p == MasterPhase::kStartupFailed) ? rt::PlantStatus::kFault
                                                                              : rt::PlantStatus::kOk;
  }
  /// The drives do not know the pose: NaN (telemetry shows it as missing).
  Vec3<double> true_pose() const override {
    return Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const char* fault_message() const override { return to_string(drives_->master().error().code).data(); }

  const DriveSensors& last_sensors() const { return last_; }

 private:
  CanDrives* drives_;
  TimeUs now_us_;
  Vec3<double> force_N_{Vec3<double>::Zero()};
  DriveSensors last_{};
};

}  // namespace pkm::can
