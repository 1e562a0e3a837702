// The simulated 3-PRS plant (include/pkm/sim/plant.hpp).
#include "pkm/sim/plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "pkm/core/actuator.hpp"

namespace pkm::sim {

namespace {
void check_factor(double f, const char* name) {
  if (!(f > 0) || !std::isfinite(f)) {
    throw std::invalid_argument(std::string("pkm::sim::InertialScaling: '") + name +
                                "' must be a finite factor > 0, got " + std::to_string(f));
  }
}
}  // namespace

prs3::Parameters<double> scale_inertial_parameters(const prs3::Parameters<double>& parameters,
                                                   const InertialScaling& k) {
  check_factor(k.platform_mass, "platform_mass");
  check_factor(k.platform_inertia, "platform_inertia");
  check_factor(k.rod_mass, "rod_mass");
  check_factor(k.rod_inertia, "rod_inertia");
  check_factor(k.slider_mass, "slider_mass");
  check_factor(k.rotor_inertia, "rotor_inertia");
  prs3::Parameters<double> p = parameters;
  p.platform.mass_kg *= k.platform_mass;
  p.platform.inertia_com_B *= k.platform_inertia;
  p.rod.mass_kg *= k.rod_mass;
  p.rod.inertia_com_L *= k.rod_inertia;
  p.slider_mass_kg *= k.slider_mass;
  p.actuator.rotor_inertia_kgm2 *= k.rotor_inertia;
  return p;
}

namespace {
prs3::Model<double> plant_model(const prs3::Parameters<double>& parameters, const PlantOptions& options) {
  if (!(options.payload_kg >= 0) || !std::isfinite(options.payload_kg)) {
    throw std::invalid_argument("pkm::sim::PlantOptions: payload_kg must be finite and >= 0, got " +
                                std::to_string(options.payload_kg));
  }
  prs3::Parameters<double> p = scale_inertial_parameters(parameters, options.mismatch);
  p.payload.mass_kg += options.payload_kg;
  return prs3::Model<double>(p);
}
}  // namespace

Plant::Plant(const prs3::Parameters<double>& parameters, const PlantOptions& options)
    : model_(plant_model(parameters, options)), options_(options), rng_(options.seed) {
  if (!(options.max_constraint_residual_m > 0)) {
    throw std::invalid_argument("pkm::sim::PlantOptions: max_constraint_residual_m must be > 0");
  }
  if (options.imu.enabled && !(options.imu.noise_rad >= 0)) {
    throw std::invalid_argument("pkm::sim::PlantOptions: imu.noise_rad must be >= 0");
  }
  if (options_.method == Method::kIda) {
    IdaOptions o = options.ida;
    o.friction.slider = options.friction;
    ida_ = std::make_unique<IdaIntegrator>(model_, o);
  } else {
    OdeOptions o = options.ode;
    o.friction.slider = options.friction;
    ode_ = std::make_unique<OdeIntegrator>(model_, o);
  }
}

Plant::~Plant() = default;
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;

void Plant::set_disturbance_function(LoadFunction function) {
  if (ida_) ida_->set_load_function(std::move(function));
  else ode_->set_load_function(std::move(function));
}

SimStatus Plant::reset(const Vec3<double>& q0, const Vec3<double>& qd0, const Vec3<double>& initial_force_N,
                       double t0_s) {
  AppliedLoads<double> loads = disturbance_;
  loads.slider_force_N += initial_force_N;
  work_J_ = 0;
  const SimStatus st = ida_ ? ida_->initialize(t0_s, q0, qd0, loads) : ode_->initialize(t0_s, q0, qd0, loads);
  ready_ = st == SimStatus::kOk;
  return st;
}

const MechanismState& Plant::state() const { return ida_ ? ida_->state() : ode_->state(); }

long Plant::integrator_steps() const { return ida_ ? ida_->stats().steps : ode_->steps(); }

IdaStats Plant::ida_stats() const { return ida_ ? ida_->stats() : IdaStats{}; }

SimStatus Plant::step(const Vec3<double>& slider_force_N, double dt_s, SensorReadings& readings) {
  if (!ready_) return SimStatus::kNotInitialized;
  if (!(dt_s > 0) || !std::isfinite(dt_s) || !slider_force_N.allFinite()) return SimStatus::kInvalidArgument;
  AppliedLoads<double> held = disturbance_;
  Vec3<double> F = slider_force_N;
  if (options_.clamp_force) {
    const double f_max = model_.parameters().limits.force_max_N;
    F = F.cwiseMax(-f_max).cwiseMin(f_max);
  }
  held.slider_force_N += F;
  const Vec3<double> h_before = state().h_m;
  const double t_stop = state().t_s + dt_s;
  const SimStatus st = ida_ ? ida_->advance(t_stop, held) : ode_->advance(t_stop, held);
  if (!is_usable(st)) {
    ready_ = false;  // the state is not trustworthy: reset() before stepping again
    return st;
  }
  work_J_ += held.slider_force_N.dot(state().h_m - h_before);
  read_sensors(readings);
  if (!(state().constraint_residual_m <= options_.max_constraint_residual_m)) {
    return SimStatus::kConstraintViolation;
  }
  return st;
}

void Plant::read_sensors(SensorReadings& readings) {
  const MechanismState& s = state();
  const ActuatorParameters<double>& a = model_.parameters().actuator;
  const double sigma = options_.encoder_noise ? a.encoder_noise_counts : 0.0;
  readings.t_s = s.t_s;
  for (int i = 0; i < 3; ++i) {
    // counts ⇄ h as the loop reads them (core/actuator.hpp), plus the encoder noise.
    double counts = encoder_counts_exact(s.h_m[i], a);
    if (sigma > 0) counts += sigma * normal_(rng_);
    readings.encoder_counts[i] = static_cast<std::int64_t>(std::llround(counts));
    readings.h_measured_m[i] = slider_height_from_counts(readings.encoder_counts[i], a);
  }
  readings.imu_valid = options_.imu.enabled;
  if (options_.imu.enabled) {
    const double n = options_.imu.noise_rad;
    readings.alpha_rad = s.q[1] + (n > 0 ? n * normal_(rng_) : 0.0);
    readings.beta_rad = s.q[2] + (n > 0 ? n * normal_(rng_) : 0.0);
  }
}

}  // namespace pkm::sim
