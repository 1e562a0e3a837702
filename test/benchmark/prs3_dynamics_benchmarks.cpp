// Benchmarks of the 3-PRS dynamics hot path (names tracked: keep them).
#include <benchmark/benchmark.h>

#include <cmath>

#include "pkm/prs3.hpp"

namespace {

using namespace pkm;
using namespace pkm::prs3;

Parameters<double> huang2025_parameters() {
  Parameters<double> p;
  p.base_radius_m = 0.31;
  p.platform_radius_m = 0.15;
  p.rod_length_m = 0.30;
  p.platform.mass_kg = 4.15;
  p.platform.inertia_com_B = Vec3<double>(0.0324, 0.0324, 0.0645).asDiagonal();
  p.rod.mass_kg = 0.578;
  p.rod.com_from_slider_m = 0.15;
  p.rod.inertia_com_L = Vec3<double>(1e-6, 0.004295, 0.004295).asDiagonal();
  p.slider_mass_kg = 0.646;
  return p;
}

struct State {
  Vec3<double> q, qd, qdd;
};

State state_at(double t) {
  return {{0.02 * std::sin(3.1 * t), 0.2 * std::sin(2.0 * t), 0.2 * std::cos(1.7 * t) - 0.2},
          {0.062 * std::cos(3.1 * t), 0.4 * std::cos(2.0 * t), -0.34 * std::sin(1.7 * t)},
          {-0.19 * std::sin(3.1 * t), -0.8 * std::sin(2.0 * t), -0.58 * std::cos(1.7 * t)}};
}

void BM_Prs3DynamicsTerms(benchmark::State& state) {
  // M, C q̇, G and J_h (with the IK, Jacobians and rates they stand on) at a new state.
  const Model<double> model(huang2025_parameters());
  DynamicsData<double> data;
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    const State s = state_at(t);
    const KinematicsStatus st = compute_dynamics_terms(model, s.q, s.qd, data);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(data.M.data());
    benchmark::DoNotOptimize(data.C_qd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prs3DynamicsTerms);

// The same in float (the single-precision MCU path, docs/firmware.md); the
// state is rounded to float outside the timed call's arithmetic.
void BM_Prs3DynamicsTermsFloat(benchmark::State& state) {
  const Model<float> model(huang2025_parameters().cast<float>());
  DynamicsData<float> data;
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    const State s = state_at(t);
    const Vec3<float> q = s.q.cast<float>(), qd = s.qd.cast<float>();
    const KinematicsStatus st = compute_dynamics_terms(model, q, qd, data);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(data.M.data());
    benchmark::DoNotOptimize(data.C_qd.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prs3DynamicsTermsFloat);

void BM_Prs3InverseDynamics(benchmark::State& state) {
  const Model<double> model(huang2025_parameters());
  DynamicsData<double> data;
  Vec3<double> F;
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    const State s = state_at(t);
    benchmark::DoNotOptimize(compute_inverse_dynamics(model, s.q, s.qd, s.qdd, PlatformWrench<double>{}, data, F));
    benchmark::DoNotOptimize(F.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prs3InverseDynamics);

void BM_Prs3InverseDynamicsReactions(benchmark::State& state) {
  // Newton–Euler: drive forces and every P, R, S reaction, frictionless.
  const Model<double> model(huang2025_parameters());
  DynamicsData<double> data;
  JointReactions<double> jr;
  ReactionOptions options;
  options.friction = false;
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    const State s = state_at(t);
    benchmark::DoNotOptimize(compute_joint_reactions(model, s.q, s.qd, s.qdd, PlatformWrench<double>{}, options, data, jr));
    benchmark::DoNotOptimize(jr.F_N.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prs3InverseDynamicsReactions);

void BM_Prs3InverseDynamicsFriction(benchmark::State& state) {
  // Load-dependent friction in P, R and S joints iterated to convergence (Chen 2021 values).
  Parameters<double> p = huang2025_parameters();
  for (JointFriction<double>* f : {&p.friction.prismatic, &p.friction.revolute, &p.friction.spherical}) {
    f->law = FrictionLaw::kCoulombViscousStatic;
    f->mu = 0.05;
    f->viscous_Ns_per_m = 0.01;
    f->mu_static = 0.1;
  }
  p.friction.revolute.radius_m = 0.010;
  p.friction.spherical.radius_m = 0.0125;
  p.payload.mass_kg = 30;
  const Model<double> model(p);
  DynamicsData<double> data;
  JointReactions<double> jr;
  double t = 0;
  long iterations = 0, calls = 0;
  for (auto _ : state) {
    t += 1e-3;
    const State s = state_at(t);
    benchmark::DoNotOptimize(
        compute_joint_reactions(model, s.q, s.qd, s.qdd, PlatformWrench<double>{}, ReactionOptions{}, data, jr));
    benchmark::DoNotOptimize(jr.F_N.data());
    benchmark::ClobberMemory();
    iterations += jr.iterations;
    ++calls;
  }
  state.counters["friction_iterations"] = calls > 0 ? double(iterations) / double(calls) : 0.0;
}
BENCHMARK(BM_Prs3InverseDynamicsFriction);

}  // namespace
