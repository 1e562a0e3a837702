#pragma once
// The tests' own 3-PRS plant for the control loop (independent of pkm::sim):
// RK4 on the minimal-coordinate ODE q̈ = M⁻¹(J_hᵀ F − C q̇ − G)
// (prs3::compute_forward_dynamics), slider forces held over the period, and
// either exact sensors (h, ḣ) or quantised encoder counts.
#include <cmath>

#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/rt/plant.hpp"

namespace pkm::test {

class Rk4Plant final : public rt::Plant {
 public:
  Rk4Plant(const prs3::Parameters<double>& parameters, bool exact_sensors, int substeps = 1)
      : model_(parameters), exact_(exact_sensors), substeps_(substeps) {}

  void reset(const Vec3<double>& q0, const Vec3<double>& qd0 = Vec3<double>::Zero()) {
    q_ = q0;
    qd_ = qd0;
    F_.setZero();
    faulted_ = !update_sensors();
  }
  void read(rt::SensorFrame& s) override {
    for (int i = 0; i < 3; ++i) s.encoder_counts[i] = encoder_counts_from_height(h_[i], model_.parameters().actuator);
    s.use_heights = exact_;
    s.h_m = h_;
    s.use_rates = exact_;
    s.hd_m_s = hd_;
  }
  void write(const Vec3<double>& F) override { F_ = F; }
  rt::PlantStatus advance(double dt) override {
    if (faulted_) return rt::PlantStatus::kFault;
    const double h = dt / substeps_;
    for (int k = 0; k < substeps_; ++k) {
      Vec3<double> a1, a2, a3, a4;
      bool ok = f(q_, qd_, a1);
      const Vec3<double> q2 = q_ + 0.5 * h * qd_, v2 = qd_ + 0.5 * h * a1;
      ok = ok && f(q2, v2, a2);
      const Vec3<double> q3 = q_ + 0.5 * h * v2, v3 = qd_ + 0.5 * h * a2;
      ok = ok && f(q3, v3, a3);
      const Vec3<double> q4 = q_ + h * v3, v4 = qd_ + h * a3;
      ok = ok && f(q4, v4, a4);
      if (!ok) {
        faulted_ = true;
        return rt::PlantStatus::kFault;
      }
      q_ += h / 6 * (qd_ + 2 * v2 + 2 * v3 + v4);
      qd_ += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    }
    if (!update_sensors()) {
      faulted_ = true;
      return rt::PlantStatus::kFault;
    }
    return rt::PlantStatus::kOk;
  }
  Vec3<double> true_pose() const override { return q_; }
  const Vec3<double>& qd() const { return qd_; }
  const prs3::Model<double>& model() const { return model_; }

 private:
  bool f(const Vec3<double>& q, const Vec3<double>& qd, Vec3<double>& qdd) {
    return prs3::compute_forward_dynamics(model_, q, qd, F_, prs3::PlatformWrench<double>{}, data_, qdd) ==
           KinematicsStatus::kOk;
  }
  /// h, ḣ at the current state; false when the state has left the workspace.
  bool update_sensors() {
    if (prs3::compute_dynamics_terms(model_, q_, qd_, data_) != KinematicsStatus::kOk) return false;
    h_ = data_.config.h_m;
    hd_ = data_.vel.J_h_q * qd_;
    return true;
  }

  prs3::Model<double> model_;
  bool exact_;
  int substeps_;
  prs3::DynamicsData<double> data_{};
  Vec3<double> q_{Vec3<double>::Zero()}, qd_{Vec3<double>::Zero()};
  Vec3<double> h_{Vec3<double>::Zero()}, hd_{Vec3<double>::Zero()};
  Vec3<double> F_{Vec3<double>::Zero()};
  bool faulted_{false};
};

}  // namespace pkm::test
