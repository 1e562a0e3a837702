#pragma once
/// \file plant.hpp
/// The simulated 3-PRS machine that a 1 kHz control loop drives:
/// step(F, dt) advances exactly one control period with the slider forces
/// held (zero-order hold) and returns what a real machine's sensors give —
/// encoder counts per slider, optionally an IMU's (α, β). The plant has its
/// own Parameters (model mismatch: inertial parameters scaled independently
/// of the controller's model; payload), external disturbances (a per-step
/// value or a function of time), and two integrators behind one interface
/// (IDA on the GGL DAE, or RK4 on the minimal ODE).
///
/// Construction and reset() may allocate and throw; step() neither allocates
/// nor throws — failures come back as SimStatus.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>

#include "pkm/core/types.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/sim/ida_integrator.hpp"
#include "pkm/sim/loads.hpp"
#include "pkm/sim/ode_integrator.hpp"
#include "pkm/sim/state.hpp"
#include "pkm/sim/status.hpp"

namespace pkm::sim {

enum class Method : std::uint8_t {
  kIda,  ///< GGL index-2 DAE in s = (z, α, β, h), SUNDIALS IDA (ida_integrator.hpp)
  kOde,  ///< minimal-coordinate ODE, fixed-step RK4 (ode_integrator.hpp)
};

/// Multipliers on the plant's inertial parameters (Minh 2020 uses ×1.2).
struct InertialScaling {
  double platform_mass{1};
  double platform_inertia{1};
  double rod_mass{1};
  double rod_inertia{1};
  double slider_mass{1};
  double rotor_inertia{1};
};

/// `parameters` with every inertial parameter multiplied by its factor.
/// Throws std::invalid_argument for a factor ≤ 0 or non-finite (names it).
prs3::Parameters<double> scale_inertial_parameters(const prs3::Parameters<double>& parameters,
                                                   const InertialScaling& scaling);

struct ImuOptions {
  bool enabled{false};
  double noise_rad{0};  ///< standard deviation on α and β
};

struct PlantOptions {
  Method method{Method::kIda};
  IdaOptions ida{};
  OdeOptions ode{.report_energy = false};  ///< a control loop needs no energy bookkeeping
  InertialScaling mismatch{};  ///< applied to the plant's own parameters
  double payload_kg{0};        ///< point mass added at the platform centre P (on top of the robot's payload)
  bool friction{false};        ///< slider friction of parameters.friction.prismatic (load-independent part)
  bool clamp_force{true};      ///< saturate |Fᵢ| at limits.force_max_N like a drive
  bool encoder_noise{true};    ///< N(0, actuator.encoder_noise_counts²) on each count
  ImuOptions imu{};
  std::uint64_t seed{1};                     ///< encoder and IMU noise
  double max_constraint_residual_m{1e-6};    ///< above: kConstraintViolation
};

/// What the sensors read at the end of a step.
struct SensorReadings {
  double t_s{0};
  std::array<std::int64_t, 3> encoder_counts{};  ///< round(h / lead · counts_per_rev + noise), from h = 0
  Vec3<double> h_measured_m{Vec3<double>::Zero()};  ///< counts · lead / counts_per_rev
  bool imu_valid{false};
  double alpha_rad{0};
  double beta_rad{0};
};

class Plant {
 public:
  /// Builds the plant's own model from `parameters` (scaled by
  /// options.mismatch, payload added) and its integrator. Throws on bad options.
  explicit Plant(const prs3::Parameters<double>& parameters, const PlantOptions& options = {});
  ~Plant();
  Plant(Plant&&) noexcept;
  Plant& operator=(Plant&&) noexcept;

  /// Consistent start at q₀, q̇₀ with `initial_force_N` held (the first
  /// command, if known: the start accelerations then match it).
  SimStatus reset(const Vec3<double>& q0, const Vec3<double>& qd0 = Vec3<double>::Zero(),
                  const Vec3<double>& initial_force_N = Vec3<double>::Zero(), double t0_s = 0.0);

  /// One control period: slider forces held for dt_s, then the sensors.
  SimStatus step(const Vec3<double>& slider_force_N, double dt_s, SensorReadings& readings);

  /// A disturbance added to every following step (held; slider forces and wrench).
  void set_disturbance(const AppliedLoads<double>& disturbance) { disturbance_ = disturbance; }
  /// A disturbance as a function of time, evaluated inside the integrator (setup only).
  void set_disturbance_function(LoadFunction function);

  const MechanismState& state() const;
  /// The plant's own model (after mismatch and payload).
  const prs3::Model<double>& model() const { return model_; }
  const PlantOptions& options() const { return options_; }
  /// Σ over steps of the held slider forces times the slider travel, J
  /// (exact for a zero-order hold without a time-varying disturbance).
  double work_J() const { return work_J_; }
  /// Integrator steps so far (IDA internal steps, or RK4 steps).
  long integrator_steps() const;
  /// IDA counters (zeros for the ODE method).
  IdaStats ida_stats() const;

 private:
  void read_sensors(SensorReadings& readings);

  prs3::Model<double> model_;
  PlantOptions options_;
  std::unique_ptr<IdaIntegrator> ida_;
  std::unique_ptr<OdeIntegrator> ode_;
  AppliedLoads<double> disturbance_{};
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double work_J_{0};
  bool ready_{false};
};

}  // namespace pkm::sim
