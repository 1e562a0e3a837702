#pragma once
/// \file sim_plant_adapter.hpp
/// The simulated plants of pkm::sim seen through the loop's rt::Plant
/// interface (rt/plant.hpp): the 3-PRS sim::Plant (SUNDIALS IDA on the DAE or
/// RK4 on the minimal ODE, encoder counts, mismatch, disturbances) and the
/// linear delta's sim::DeltaPlant (RK4 on the projected model), the 3-PRS
/// optionally through an in-process model of the CAN path (DrivePathModel). advance()
/// steps the plant with the last written force; a non-usable SimStatus is a
/// fault. They live in the run-assembly layer, above both rt and sim, so the
/// real-time loop library does not depend on the simulator.
/// read/write/advance are allocation-free.

#include <array>
#include <cstdint>

#include "pkm/can/units.hpp"
#include "pkm/core/actuator.hpp"
#include "pkm/rt/plant.hpp"
#include "pkm/sim/delta_plant.hpp"
#include "pkm/sim/plant.hpp"

namespace pkm::runs {

/// What the CAN path does to the loop's signals, modelled in process on the
/// simulated plant (docs/canopen.md §Cycle): the torque set-point travels in
/// ‰ of the rated torque (CiA 402 0x6071, INT16, rounded), and the feedback
/// is one period old (the TPDO is sampled at the SYNC that applies the new
/// torque, so cycle k reads the pose of cycle k − 1).
struct DrivePathModel {
  bool permille_torque{false};  ///< F → round(‰ of rated torque) → F
  bool feedback_latency{false};  ///< read() returns the readings one period old
};

class SimPlantAdapter final : public rt::Plant {
 public:
  explicit SimPlantAdapter(sim::Plant& plant, const DrivePathModel& drive_path = {})
      : plant_(&plant), drive_path_(drive_path), units_(plant.model().parameters().actuator, 32767) {}

  /// After sim::Plant::reset(): takes its first readings (no time passes).
  void prime(double t0_s = 0.0) {
    readings_ = {};
    readings_.t_s = t0_s;
    const sim::MechanismState& s = plant_->state();
    const ActuatorParameters<double>& a = plant_->model().parameters().actuator;
    for (int i = 0; i < 3; ++i) readings_.encoder_counts[i] = encoder_counts_from_height(s.h_m[i], a);
    sampled_counts_ = readings_.encoder_counts;
    status_ = sim::SimStatus::kOk;
  }

  void read(rt::SensorFrame& sensors) override {
    // With latency a read returns what the previous read saw (the TPDO of the
    // previous SYNC): sampled at reads, not at advances, so a skipped slot the
    // session replays (no SYNC sent) does not shift the delay.
    sensors.encoder_counts = drive_path_.feedback_latency ? sampled_counts_ : readings_.encoder_counts;
    sampled_counts_ = readings_.encoder_counts;
    sensors.use_heights = false;
    sensors.use_rates = false;
  }
  void write(const Vec3<double>& force_N) override {
    F_ = force_N;
    if (drive_path_.permille_torque) {
      // The master's conversion and the drive's: ‰ of rated, rounded to INT16.
      for (int i = 0; i < 3; ++i) F_[i] = units_.force_from_permille(units_.permille_from_force(F_[i]));
    }
  }
  rt::PlantStatus advance(double dt_s) override {
    status_ = plant_->step(F_, dt_s, readings_);
    return sim::is_usable(status_) ? rt::PlantStatus::kOk : rt::PlantStatus::kFault;
  }
  Vec3<double> true_pose() const override { return plant_->state().q; }
  const char* fault_message() const override { return sim::to_string(status_).data(); }
  sim::SimStatus last_status() const { return status_; }
  sim::Plant& plant() { return *plant_; }

 private:
  sim::Plant* plant_;
  DrivePathModel drive_path_{};
  can::DriveUnits units_{};  ///< the CAN path's ‰ conversion (can/units.hpp), clamped at INT16
  sim::SensorReadings readings_{};
  std::array<std::int64_t, 3> sampled_counts_{};
  Vec3<double> F_{Vec3<double>::Zero()};
  sim::SimStatus status_{sim::SimStatus::kOk};
};

/// sim::DeltaPlant for the loop: encoder counts, or exact h and ḣ when the
/// plant's options ask for exact sensors.
class DeltaSimPlantAdapter final : public rt::Plant {
 public:
  explicit DeltaSimPlantAdapter(sim::DeltaPlant& plant) : plant_(&plant) {}

  void read(rt::SensorFrame& sensors) override {
    plant_->read_sensors(readings_);
    const bool exact = plant_->options().exact_sensors;
    sensors.encoder_counts = readings_.encoder_counts;
    sensors.use_heights = exact;
    sensors.h_m = readings_.h_m;
    sensors.use_rates = exact;
    sensors.hd_m_s = readings_.hd_m_s;
  }
  void write(const Vec3<double>& force_N) override { F_ = force_N; }
  rt::PlantStatus advance(double dt_s) override {
    status_ = plant_->step(F_, dt_s);
    return sim::is_usable(status_) ? rt::PlantStatus::kOk : rt::PlantStatus::kFault;
  }
  Vec3<double> true_pose() const override { return plant_->position(); }
  const char* fault_message() const override {
    return status_ == sim::SimStatus::kKinematicsFailure ? "delta plant left the workspace (forward kinematics failed)"
                                                         : sim::to_string(status_).data();
  }
  sim::DeltaPlant& plant() { return *plant_; }

 private:
  sim::DeltaPlant* plant_;
  sim::DeltaSensorReadings readings_{};
  Vec3<double> F_{Vec3<double>::Zero()};
  sim::SimStatus status_{sim::SimStatus::kOk};
};

}  // namespace pkm::runs
