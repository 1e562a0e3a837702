#pragma once
/// \file sim_plant_adapter.hpp
/// pkm::sim::Plant (the 3-PRS simulated machine: SUNDIALS IDA on the DAE or
/// RK4 on the minimal ODE, encoder counts, mismatch, disturbances) seen
/// through the loop's rt::Plant interface. advance() calls sim::Plant::step
/// with the last written force; a non-usable SimStatus is a fault.

#include "pkm/rt/plant.hpp"
#include "pkm/sim/plant.hpp"

namespace pkm::rt {

class SimPlantAdapter final : public Plant {
 public:
  explicit SimPlantAdapter(sim::Plant& plant) : plant_(&plant) {}

  /// After sim::Plant::reset(): takes its first readings (no time passes).
  void prime(double t0_s = 0.0) {
    readings_ = {};
    readings_.t_s = t0_s;
    const sim::MechanismState& s = plant_->state();
    const auto& a = plant_->model().parameters().actuator;
    for (int i = 0; i < 3; ++i) {
      readings_.encoder_counts[i] = std::llround(s.h_m[i] / a.screw_lead_m * a.encoder_counts_per_rev);
    }
    status_ = sim::SimStatus::kOk;
  }

  void read(SensorFrame& sensors) override {
    sensors.encoder_counts = readings_.encoder_counts;
    sensors.use_heights = false;
    sensors.use_rates = false;
  }
  void write(const Vec3<double>& force_N) override { F_ = force_N; }
  PlantStatus advance(double dt_s) override {
    status_ = plant_->step(F_, dt_s, readings_);
    return sim::is_usable(status_) ? PlantStatus::kOk : PlantStatus::kFault;
  }
  Vec3<double> true_pose() const override { return plant_->state().q; }
  const char* fault_message() const override { return sim::to_string(status_).data(); }
  sim::SimStatus last_status() const { return status_; }
  sim::Plant& plant() { return *plant_; }

 private:
  sim::Plant* plant_;
  sim::SensorReadings readings_{};
  Vec3<double> F_{Vec3<double>::Zero()};
  sim::SimStatus status_{sim::SimStatus::kOk};
};

}  // namespace pkm::rt
