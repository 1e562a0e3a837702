#pragma once
/// \file ode_integrator.hpp
/// The second forward-dynamics path: the minimal-coordinate ODE
///   q̈ = M⁻¹ (J_hᵀ (F − f_fric(ḣ)) + J_Vᵀ w − C q̇ − G)     (Huang 2025 eq. (28)–(29))
/// with the library's M, C q̇, G (prs3::compute_dynamics_terms), integrated by
/// classical fixed-step RK4, `substeps` per advance() interval. The loop
/// closures hold by construction (inverse kinematics in the right-hand side).
/// M, C q̇, G, J_h depend on the state only, so the terms evaluated at the end
/// of a step serve the state output and the next step's first stage (with the
/// loads of that time): four evaluations per step (stages 2–4 and the end
/// point), where the output used to add its own kinematics.
/// Allocation-free after construction; never throws in advance().

#include "pkm/core/types.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/sim/end_stop.hpp"
#include "pkm/sim/loads.hpp"
#include "pkm/sim/redundant_dynamics.hpp"
#include "pkm/sim/state.hpp"
#include "pkm/sim/status.hpp"

namespace pkm::sim {

struct OdeOptions {
  int substeps{1};  ///< RK4 steps per advance() interval (1 per 1 ms control period by default)
  FrictionSwitch friction{};
  /// Fill State::kinetic_J / potential_J after every advance (from the end-point
  /// terms, no extra evaluation); off leaves them NaN.
  bool report_energy{true};
  /// Compliant slider end stops at limits.slider_min/max (end_stop.hpp).
  EndStopParameters end_stops{};
};

class OdeIntegrator {
 public:
  /// Throws std::invalid_argument for substeps < 1.
  explicit OdeIntegrator(const prs3::Model<double>& model, const OdeOptions& options = {});

  SimStatus initialize(double t0_s, const Vec3<double>& q0, const Vec3<double>& qd0,
                       const AppliedLoads<double>& loads);
  void set_load_function(LoadFunction function) { load_function_ = std::move(function); }
  /// RK4 from the current time to t_stop_s with `held` loads (plus the load function).
  SimStatus advance(double t_stop_s, const AppliedLoads<double>& held);

  const MechanismState& state() const { return state_; }
  const OdeOptions& options() const { return options_; }
  long steps() const { return steps_; }

 private:
  /// q̈ from terms already evaluated at (q, q̇) and the loads at t.
  void acceleration_from_terms(double t, const prs3::DynamicsData<double>& terms, Vec3<double>& qdd) const;
  KinematicsStatus acceleration(double t, const Vec3<double>& q, const Vec3<double>& qd, Vec3<double>& qdd);
  void update_state();  ///< from end_ (the terms at q_, q̇_)

  prs3::Model<double> model_;
  OdeOptions options_;
  prs3::DynamicsData<double> data_{};  ///< stages 2–4
  prs3::DynamicsData<double> end_{};   ///< at (q_, q̇_): the output and the next first stage
  LoadFunction load_function_{};
  AppliedLoads<double> held_{};
  Vec3<double> q_{Vec3<double>::Zero()}, qd_{Vec3<double>::Zero()};
  double t_{0};
  bool initialized_{false};
  long steps_{0};
  MechanismState state_{};
};

}  // namespace pkm::sim
