// Benchmarks of the 3-PRS kinematics hot path (names are tracked across
// issues: keep them). Inputs vary every iteration so nothing is folded away.
#include <benchmark/benchmark.h>

#include "benchmark_support.hpp"

#include <cmath>
#include <vector>

#include "pkm/prs3.hpp"

namespace {

using namespace pkm;
using namespace pkm::prs3;

/// huang2025 (Huang 2025 Table 1), as in config/robots/huang2025.yaml.
Model<double> huang2025() {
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
  return Model<double>(p);
}

Vec3<double> pose_at(double t) {
  return {0.02 * std::sin(3.1 * t), 0.2 * std::sin(2.0 * t), 0.2 * std::cos(1.7 * t) - 0.2};
}

void BM_Prs3InverseKinematics(benchmark::State& state) {
  const Model<double> model = huang2025();
  Configuration<double> c;
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    const KinematicsStatus s = compute_inverse_kinematics(model, pose_at(t), c);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c.h_m.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prs3InverseKinematics);

void BM_Prs3ForwardKinematics(benchmark::State& state) {
  // Warm start, as a 1 kHz state estimator runs it: slider heights of the next
  // millisecond, initial guess the previous solution.
  const Model<double> model = huang2025();
  constexpr int kSamples = 4096;
  std::vector<Vec3<double>> heights(kSamples), poses(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    Configuration<double> c;
    poses[k] = pose_at(1e-3 * k);
    pkm::bench::require_ok(compute_inverse_kinematics(model, poses[k], c), "IK");
    heights[k] = c.h_m;
  }
  Configuration<double> c;
  Mat3<double> J_h_q;
  int k = 1;
  for (auto _ : state) {
    const ForwardKinematicsReport r = compute_forward_kinematics(model, heights[k], poses[k - 1], c, J_h_q);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(c.q.data());
    k = k + 1 == kSamples ? 1 : k + 1;
  }
}
BENCHMARK(BM_Prs3ForwardKinematics);

/// Configurations along a smooth trajectory, so the Jacobian benchmarks see
/// changing inputs without pausing the timer.
std::vector<Configuration<double>> trajectory_configurations(const Model<double>& model) {
  std::vector<Configuration<double>> configs(1024);
  for (std::size_t k = 0; k < configs.size(); ++k) {
    pkm::bench::require_ok(compute_inverse_kinematics(model, pose_at(1e-3 * k), configs[k]), "IK");
  }
  return configs;
}

void BM_Prs3Jacobians(benchmark::State& state) {
  // The full velocity-level set: J_a, J_c, pose-rate and twist maps, ∂h/∂q, and
  // the joint, rod and rod-COM Jacobians, at a configuration from IK.
  const Model<double> model = huang2025();
  const std::vector<Configuration<double>> configs = trajectory_configurations(model);
  VelocityKinematics<double> v;
  std::size_t k = 0;
  for (auto _ : state) {
    const KinematicsStatus s = compute_velocity_kinematics(model, configs[k], v);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(v.J_h_q.data());
    benchmark::ClobberMemory();
    k = (k + 1) % configs.size();
  }
}
BENCHMARK(BM_Prs3Jacobians);

void BM_Prs3SliderJacobian(benchmark::State& state) {
  const Model<double> model = huang2025();
  const std::vector<Configuration<double>> configs = trajectory_configurations(model);
  Mat3<double> J_h_q;
  std::size_t k = 0;
  for (auto _ : state) {
    const KinematicsStatus s = compute_slider_jacobian(model, configs[k], J_h_q);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(J_h_q.data());
    benchmark::ClobberMemory();
    k = (k + 1) % configs.size();
  }
}
BENCHMARK(BM_Prs3SliderJacobian);

void BM_Prs3JacobiansWithIk(benchmark::State& state) {
  // IK plus the velocity set (no pause/resume overhead in the figure).
  const Model<double> model = huang2025();
  Configuration<double> c;
  VelocityKinematics<double> v;
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(compute_inverse_kinematics(model, pose_at(t), c));
    const KinematicsStatus s = compute_velocity_kinematics(model, c, v);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(v.J_h_q.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prs3JacobiansWithIk);

void BM_Prs3MotionRates(benchmark::State& state) {
  const Model<double> model = huang2025();
  Configuration<double> c;
  VelocityKinematics<double> v;
  MotionRates<double> r;
  pkm::bench::require_ok(compute_inverse_kinematics(model, pose_at(0.3), c), "IK");
  pkm::bench::require_ok(compute_velocity_kinematics(model, c, v), "velocity kinematics");
  Vec3<double> qd(0.1, 0.2, 0.3);
  for (auto _ : state) {
    qd[0] += 1e-9;
    compute_motion_rates(model, c, v, qd, r);
    benchmark::DoNotOptimize(r.hdd_bias.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Prs3MotionRates);

}  // namespace
