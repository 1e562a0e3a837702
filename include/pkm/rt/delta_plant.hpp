#pragma once
/// \file delta_plant.hpp
/// A simulated linear delta for the control loop: RK4 on the projected
/// joint-space dynamics M̄ ḧ = Bᵀ F + Rᵀ d(t) − C̄ ḣ − ḡ (delta_joint_model.hpp)
/// of the plant's own parameters (inertial mismatch against the controller's
/// model, Minh 2020 §5: "20 % model uncertainty"), the 002 disturbance d(t),
/// slider forces held over the period, and quantised encoders
/// (counts = round(h / lead · counts_per_rev)). read/write/advance are
/// allocation-free.

#include <cmath>

#include "pkm/delta/model.hpp"
#include "pkm/rt/delta_joint_model.hpp"
#include "pkm/rt/plant.hpp"

namespace pkm::rt {

struct DeltaPlantOptions {
  DeltaDynamicsModel dynamics{DeltaDynamicsModel::kModel1};
  double inertia_scale{1.0};      ///< multiplies slider, leg, platform masses and the leg inertia
  double disturbance_scale{0.0};  ///< × Minh 2020 d(t) (1 = the paper's)
  int substeps{1};                ///< RK4 steps per control period
  bool exact_sensors{false};      ///< report exact h and ḣ instead of encoder counts
};

/// `p` with its inertial parameters multiplied by `scale` (Minh 2020's 20 %: 1.2).
inline delta::Parameters<double> scale_delta_inertia(delta::Parameters<double> p, double scale) {
  p.slider_mass_kg *= scale;
  p.leg_mass_kg *= scale;
  p.platform_mass_kg *= scale;
  p.payload_mass_kg *= scale;
  p.leg_inertia_com_L *= scale;
  p.actuator.rotor_inertia_kgm2 *= scale;
  return p;
}

class DeltaOdePlant final : public Plant {
 public:
  DeltaOdePlant(const delta::Parameters<double>& parameters, const DeltaPlantOptions& options)
      : model_(scale_delta_inertia(parameters, options.inertia_scale)), options_(options) {}

  /// Starts at rest at the platform position p0 (IK). False if p0 is unreachable.
  bool reset(const Vec3<double>& p0) {
    delta::MotionState<double> s;
    if (delta::compute_motion_state_at_position(model_, p0, Vec3<double>(Vec3<double>::Zero()), s) != KinematicsStatus::kOk) {
      return false;
    }
    h_ = s.config.h_m;
    hd_.setZero();
    p_ = p0;
    t_ = 0;
    F_.setZero();
    faulted_ = false;
    return true;
  }

  void read(SensorFrame& sensors) override {
    const auto& a = model_.parameters().actuator;
    for (int i = 0; i < 3; ++i) {
      sensors.encoder_counts[i] = std::llround(h_[i] / a.screw_lead_m * a.encoder_counts_per_rev);
    }
    sensors.use_heights = options_.exact_sensors;
    sensors.h_m = h_;
    sensors.use_rates = options_.exact_sensors;
    sensors.hd_m_s = hd_;
  }
  void write(const Vec3<double>& force_N) override { F_ = force_N; }

  PlantStatus advance(double dt_s) override {
    if (faulted_) return PlantStatus::kFault;
    const int n = options_.substeps > 0 ? options_.substeps : 1;
    const double h = dt_s / n;
    for (int k = 0; k < n; ++k) {
      Vec3<double> a1, a2, a3, a4;
      const Vec3<double> x = h_, v = hd_;
      if (!accel(t_, x, v, a1)) return fault();
      if (!accel(t_ + 0.5 * h, x + 0.5 * h * v, v + 0.5 * h * a1, a2)) return fault();
      const Vec3<double> v2 = v + 0.5 * h * a1;
      if (!accel(t_ + 0.5 * h, x + 0.5 * h * v2, v + 0.5 * h * a2, a3)) return fault();
      const Vec3<double> v3 = v + 0.5 * h * a2;
      if (!accel(t_ + h, x + h * v3, v + h * a3, a4)) return fault();
      const Vec3<double> v4 = v + h * a3;
      h_ = x + h / 6 * (v + 2 * v2 + 2 * v3 + v4);
      hd_ = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      t_ += h;
    }
    if (delta::compute_motion_state_at_joints(model_, h_, hd_, data_.state) != KinematicsStatus::kOk) return fault();
    p_ = data_.state.config.p_WP;
    return PlantStatus::kOk;
  }

  Vec3<double> true_pose() const override { return p_; }
  const char* fault_message() const override { return "delta plant left the workspace (forward kinematics failed)"; }
  const Vec3<double>& h() const { return h_; }
  const Vec3<double>& hd() const { return hd_; }
  const delta::Model<double>& model() const { return model_; }

 private:
  PlantStatus fault() {
    faulted_ = true;
    return PlantStatus::kFault;
  }
  bool accel(double t, const Vec3<double>& h, const Vec3<double>& hd, Vec3<double>& hdd) {
    const delta::Vec12<double> d = minh2020_disturbance(t, options_.disturbance_scale);
    if (compute_delta_joint_model(model_, options_.dynamics, h, hd, data_, jm_, &d) != KinematicsStatus::kOk) {
      return false;
    }
    hdd = jm_.M_bar.llt().solve(jm_.B.transpose() * F_ + jm_.d_bar - jm_.Cbar_hd - jm_.g_bar);
    return hdd.allFinite();
  }

  delta::Model<double> model_;
  DeltaPlantOptions options_;
  DeltaJointModelData data_{};
  DeltaJointModel jm_{};
  Vec3<double> h_{Vec3<double>::Zero()}, hd_{Vec3<double>::Zero()}, p_{Vec3<double>::Zero()};
  Vec3<double> F_{Vec3<double>::Zero()};
  double t_{0};
  bool faulted_{false};
};

}  // namespace pkm::rt
