// Hot-path timing of the linear delta kinematics (minh2020 geometry, sliders
// above). Each iteration perturbs the input slightly so nothing is hoisted.
#include <benchmark/benchmark.h>

#include "benchmark_support.hpp"

#include "pkm/delta.hpp"

namespace {

pkm::delta::Parameters<double> minh2020_parameters() {
  pkm::delta::Parameters<double> p;
  p.base_radius_m = 0.16;
  p.platform_radius_m = 0.029;
  p.rod_length_m = 0.242;
  return p;
}
pkm::delta::Model<double> minh2020_model() { return pkm::delta::Model<double>(minh2020_parameters()); }

template <class Scalar>
void delta_inverse_kinematics_benchmark(benchmark::State& state) {
  const pkm::delta::Model<Scalar> model(minh2020_parameters().cast<Scalar>());
  pkm::delta::Configuration<Scalar> config;
  pkm::Vec3<Scalar> p(Scalar(0.02), Scalar(-0.03), Scalar(-0.2));
  Scalar wiggle(1e-6);
  for (auto _ : state) {
    p[0] += wiggle;
    wiggle = -wiggle;
    benchmark::DoNotOptimize(p);
    const pkm::KinematicsStatus s = pkm::delta::compute_inverse_kinematics(model, p, config);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(config.h_m);
  }
}

void BM_DeltaInverseKinematics(benchmark::State& state) { delta_inverse_kinematics_benchmark<double>(state); }
BENCHMARK(BM_DeltaInverseKinematics);

void BM_DeltaInverseKinematicsFloat(benchmark::State& state) { delta_inverse_kinematics_benchmark<float>(state); }
BENCHMARK(BM_DeltaInverseKinematicsFloat);

template <class Scalar>
void delta_forward_kinematics_benchmark(benchmark::State& state) {
  const pkm::delta::Model<Scalar> model(minh2020_parameters().cast<Scalar>());
  pkm::delta::Configuration<Scalar> config;
  pkm::bench::require_ok(
      pkm::delta::compute_inverse_kinematics(model, pkm::Vec3<Scalar>(Scalar(0.02), Scalar(-0.03), Scalar(-0.2)), config),
      "delta IK");
  pkm::Vec3<Scalar> h = config.h_m;
  Scalar wiggle(1e-6);
  for (auto _ : state) {
    h[1] += wiggle;
    wiggle = -wiggle;
    benchmark::DoNotOptimize(h);
    const auto r = pkm::delta::compute_forward_kinematics(model, h, config);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(config.p_WP);
  }
}

void BM_DeltaForwardKinematics(benchmark::State& state) { delta_forward_kinematics_benchmark<double>(state); }
BENCHMARK(BM_DeltaForwardKinematics);

void BM_DeltaForwardKinematicsFloat(benchmark::State& state) { delta_forward_kinematics_benchmark<float>(state); }
BENCHMARK(BM_DeltaForwardKinematicsFloat);

void BM_DeltaJacobians(benchmark::State& state) {
  const pkm::delta::Model<double> model = minh2020_model();
  pkm::delta::Configuration<double> config;
  pkm::delta::VelocityKinematics<double> vel;
  pkm::delta::MotionRates<double> rates;
  pkm::bench::require_ok(pkm::delta::compute_inverse_kinematics(model, pkm::Vec3<double>(0.02, -0.03, -0.2), config),
                         "delta IK");
  pkm::Vec3<double> pd(0.1, 0.2, -0.1);
  double wiggle = 1e-6;
  // Velocity kinematics (J_h_p, J_p_h, Model-1/-2 Φ and R, leg Jacobians) plus
  // all bias terms, at a configuration the compiler must treat as changed.
  for (auto _ : state) {
    pd[0] += wiggle;
    wiggle = -wiggle;
    benchmark::DoNotOptimize(config);
    benchmark::DoNotOptimize(pd);
    const pkm::KinematicsStatus s = pkm::delta::compute_velocity_kinematics(model, config, vel);
    pkm::delta::compute_motion_rates(model, config, vel, pd, rates);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(vel.J_p_h);
    benchmark::DoNotOptimize(rates.s12dd_bias);
  }
}
BENCHMARK(BM_DeltaJacobians);

}  // namespace
