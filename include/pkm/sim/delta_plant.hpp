#pragma once
/// \file delta_plant.hpp
/// A simulated linear delta: RK4 on the minimal form of Minh & Quyen 2020
/// eq. (20) with the disturbance, M̄ ḧ = F + Rᵀ d(t) − C̄ ḣ − ḡ, on the tested
/// projection (delta/projected_dynamics.hpp) of the plant's own parameters
/// (inertial mismatch against the controller's model, Minh 2020 §5: "20 %
/// model uncertainty"), the Minh 2020 disturbance d(t)
/// (delta/minh2020_disturbance.hpp), slider forces held over each step
/// (zero-order hold) and quantised encoders (core/actuator.hpp). The loop sees
/// it through runs::DeltaSimPlantAdapter (runs/sim_plant_adapter.hpp). Stepping is
/// allocation-free and returns a SimStatus.

#include <array>
#include <cmath>
#include <cstdint>

#include "pkm/core/actuator.hpp"
#include "pkm/core/status.hpp"
#include "pkm/core/types.hpp"
#include "pkm/delta/minh2020_disturbance.hpp"
#include "pkm/delta/model.hpp"
#include "pkm/delta/projected_dynamics.hpp"
#include "pkm/sim/end_stop.hpp"
#include "pkm/sim/status.hpp"

namespace pkm::sim {

struct DeltaPlantOptions {
  delta::DeltaDynamicsModel dynamics{delta::DeltaDynamicsModel::kModel1RigidBars};
  double inertia_scale{1.0};      ///< multiplies slider, leg, platform masses and the leg inertia
  double disturbance_scale{0.0};  ///< × Minh 2020 d(t) (1 = the paper's)
  int substeps{1};                ///< RK4 steps per control period
  bool exact_sensors{false};      ///< report exact h and ḣ instead of encoder counts
  EndStopParameters end_stops{};  ///< compliant slider end stops at limits.slider_min/max (end_stop.hpp)
};

/// What the delta plant's sensors read after a step.
struct DeltaSensorReadings {
  std::array<std::int64_t, 3> encoder_counts{};  ///< round(h / lead · counts_per_rev), from h = 0
  Vec3<double> h_m{Vec3<double>::Zero()};        ///< exact slider heights (for exact_sensors)
  Vec3<double> hd_m_s{Vec3<double>::Zero()};     ///< exact slider rates (for exact_sensors)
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

class DeltaPlant {
 public:
  DeltaPlant(const delta::Parameters<double>& parameters, const DeltaPlantOptions& options)
      : model_(scale_delta_inertia(parameters, options.inertia_scale)), options_(options) {}

  /// Starts at rest at the platform position p0 (IK). False if p0 is unreachable.
  bool reset(const Vec3<double>& p0) {
    delta::MotionState<double> s;
    if (delta::compute_motion_state_at_position(model_, p0, Vec3<double>(Vec3<double>::Zero()), s) !=
        KinematicsStatus::kOk) {
      return false;
    }
    h_ = s.config.h_m;
    hd_.setZero();
    p_ = p0;
    t_ = 0;
    status_ = SimStatus::kOk;
    return true;
  }

  /// Sensors at the current plant time.
  void read_sensors(DeltaSensorReadings& readings) const {
    const ActuatorParameters<double>& a = model_.parameters().actuator;
    for (int i = 0; i < 3; ++i) readings.encoder_counts[i] = encoder_counts_from_height(h_[i], a);
    readings.h_m = h_;
    readings.hd_m_s = hd_;
  }

  /// Advances by dt_s with the slider forces F [N] held over the step.
  /// kKinematicsFailure (latched) when the plant leaves the workspace.
  SimStatus step(const Vec3<double>& force_N, double dt_s) {
    if (status_ != SimStatus::kOk) return status_;
    if (!(dt_s > 0) || !force_N.allFinite()) return SimStatus::kInvalidArgument;
    const int n = options_.substeps > 0 ? options_.substeps : 1;
    const double h = dt_s / n;
    for (int k = 0; k < n; ++k) {
      Vec3<double> a1, a2, a3, a4;
      const Vec3<double> x = h_, v = hd_;
      if (!accel(t_, x, v, force_N, a1)) return fault();
      if (!accel(t_ + 0.5 * h, x + 0.5 * h * v, v + 0.5 * h * a1, force_N, a2)) return fault();
      const Vec3<double> v2 = v + 0.5 * h * a1;
      if (!accel(t_ + 0.5 * h, x + 0.5 * h * v2, v + 0.5 * h * a2, force_N, a3)) return fault();
      const Vec3<double> v3 = v + 0.5 * h * a2;
      if (!accel(t_ + h, x + h * v3, v + h * a3, force_N, a4)) return fault();
      const Vec3<double> v4 = v + h * a3;
      h_ = x + h / 6 * (v + 2 * v2 + 2 * v3 + v4);
      hd_ = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      t_ += h;
    }
    if (delta::compute_motion_state_at_joints(model_, h_, hd_, data_.state) != KinematicsStatus::kOk) return fault();
    p_ = data_.state.config.p_WP;
    return SimStatus::kOk;
  }

  const Vec3<double>& position() const { return p_; }  ///< platform position p_WP (truth), m
  const Vec3<double>& h() const { return h_; }
  const Vec3<double>& hd() const { return hd_; }
  double time_s() const { return t_; }
  const delta::Model<double>& model() const { return model_; }
  const DeltaPlantOptions& options() const { return options_; }
  SimStatus status() const { return status_; }

 private:
  SimStatus fault() {
    status_ = SimStatus::kKinematicsFailure;
    return status_;
  }
  /// ḧ = M̄⁻¹ (F + f_stop + Rᵀ d(t) − C̄ ḣ − ḡ) (Minh 2020 eq. (20) with the
  /// disturbance and the end stops, end_stop.hpp).
  bool accel(double t, const Vec3<double>& h, const Vec3<double>& hd, const Vec3<double>& F, Vec3<double>& hdd) {
    if (delta::compute_projected_dynamics_at_joints(model_, options_.dynamics, h, hd, data_,
                                                    delta::ProjectedTerms::kJointSpaceForces) != KinematicsStatus::kOk) {
      return false;
    }
    const delta::ProjectedDynamics<double>& pd = data_.projected;
    Vec3<double> rhs = F - pd.C_bar_hd - pd.g_bar;
    const Limits<double>& lim = model_.parameters().limits;
    for (int i = 0; i < 3; ++i) {
      rhs[i] += end_stop_force(h[i], hd[i], lim.slider_min_m, lim.slider_max_m, options_.end_stops);
    }
    if (options_.disturbance_scale != 0.0) {
      rhs += delta::project_disturbance(options_.dynamics, data_,
                                        delta::minh2020_disturbance(t, options_.disturbance_scale));
    }
    hdd = pd.M_bar.llt().solve(rhs);
    return hdd.allFinite();
  }

  delta::Model<double> model_;
  DeltaPlantOptions options_;
  delta::DeltaDynamicsData<double> data_{};
  Vec3<double> h_{Vec3<double>::Zero()}, hd_{Vec3<double>::Zero()}, p_{Vec3<double>::Zero()};
  double t_{0};
  SimStatus status_{SimStatus::kOk};
};

}  // namespace pkm::sim
