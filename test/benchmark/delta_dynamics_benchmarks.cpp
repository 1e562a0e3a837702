// Hot-path timing of the linear delta dynamics (minh2020, sliders above):
// from measured slider heights and rates (h, ḣ) — FK, Jacobians, bias terms,
// the model's constrained terms and the projection M̄, C̄, C̄ḣ, ḡ (Minh 2020 eq. (21)) —
// i.e. what a Minh 2020 computed-torque controller evaluates each cycle.
#include <benchmark/benchmark.h>

#include "benchmark_support.hpp"

#include "pkm/delta.hpp"

namespace {

pkm::delta::Model<double> minh2020_dynamic_model() {
  pkm::delta::Parameters<double> p;
  p.base_radius_m = 0.16;
  p.platform_radius_m = 0.029;
  p.rod_length_m = 0.242;
  p.slider_mass_kg = 0.12;
  p.leg_mass_kg = 0.3;
  p.platform_mass_kg = 0.2;
  const double bar = p.leg_mass_kg * p.rod_length_m * p.rod_length_m / 12;
  p.leg_inertia_com_L.diagonal() << 0, bar, bar;
  return pkm::delta::Model<double>(p);
}

void run_projected(benchmark::State& state, pkm::delta::DeltaDynamicsModel which) {
  const pkm::delta::Model<double> model = minh2020_dynamic_model();
  pkm::delta::DeltaDynamicsData<double> data;
  pkm::bench::require_ok(pkm::delta::compute_motion_state_at_position(model, pkm::Vec3<double>(0.02, -0.03, -0.2),
                                                                     pkm::Vec3<double>(0.1, 0.2, -0.1), data.state),
                         "delta motion state");
  pkm::Vec3<double> h = data.state.config.h_m;
  const pkm::Vec3<double> hd = data.state.rates.hd;
  double wiggle = 1e-6;
  for (auto _ : state) {
    h[0] += wiggle;
    wiggle = -wiggle;
    benchmark::DoNotOptimize(h);
    const pkm::KinematicsStatus s = pkm::delta::compute_projected_dynamics_at_joints(model, which, h, hd, data);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(data.projected);
  }
}

void BM_DeltaModel1ProjectedDynamics(benchmark::State& state) {
  run_projected(state, pkm::delta::DeltaDynamicsModel::kModel1RigidBars);
}
BENCHMARK(BM_DeltaModel1ProjectedDynamics);

void BM_DeltaModel2ProjectedDynamics(benchmark::State& state) {
  run_projected(state, pkm::delta::DeltaDynamicsModel::kModel2PointMasses);
}
BENCHMARK(BM_DeltaModel2ProjectedDynamics);

// The model terms and projection alone, at a fixed kinematic state.
void BM_DeltaModel1TermsAndProjection(benchmark::State& state) {
  const pkm::delta::Model<double> model = minh2020_dynamic_model();
  pkm::delta::DeltaDynamicsData<double> data;
  pkm::bench::require_ok(pkm::delta::compute_motion_state_at_position(model, pkm::Vec3<double>(0.02, -0.03, -0.2),
                                                                     pkm::Vec3<double>(0.1, 0.2, -0.1), data.state),
                         "delta motion state");
  for (auto _ : state) {
    benchmark::DoNotOptimize(data.state);
    pkm::delta::compute_model1_dynamics(model, data.state, data.model1);
    pkm::delta::project_model1_dynamics(data.state, data.model1, data.projected);
    benchmark::DoNotOptimize(data.projected);
  }
}
BENCHMARK(BM_DeltaModel1TermsAndProjection);

void BM_DeltaModel1Multipliers(benchmark::State& state) {
  const pkm::delta::Model<double> model = minh2020_dynamic_model();
  pkm::delta::DeltaDynamicsData<double> data;
  pkm::bench::require_ok(pkm::delta::compute_projected_dynamics_at_position(model, pkm::delta::DeltaDynamicsModel::kModel1RigidBars,
                                                     pkm::Vec3<double>(0.02, -0.03, -0.2),
                                                     pkm::Vec3<double>(0.1, 0.2, -0.1), data),
                         "delta projected dynamics");
  pkm::Vec3<double> hdd(1, 2, 3), F, mu;
  pkm::delta::Vec12<double> sdd;
  pkm::delta::Vec9<double> lambda;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hdd);
    pkm::delta::compute_model1_multipliers(model, data.state, data.model1, hdd, sdd, lambda, F, mu);
    benchmark::DoNotOptimize(lambda);
    benchmark::DoNotOptimize(F);
  }
}
BENCHMARK(BM_DeltaModel1Multipliers);

}  // namespace
