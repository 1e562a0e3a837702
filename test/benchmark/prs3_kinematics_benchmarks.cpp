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
Model<double> huang2025() { return Model<double>(huang2025_parameters()); }

Vec3<double> pose_at(double t) {
  return {0.02 * std::sin(3.1 * t), 0.2 * std::sin(2.0 * t), 0.2 * std::cos(1.7 * t) - 0.2};
}

/// The poses of the IK benchmarks, precomputed so that the figures are the
/// kinematics alone (the three sin/cos of pose_at would be a third of them).
template <class Scalar>
const std::vector<Vec3<Scalar>>& ik_poses() {
  static const std::vector<Vec3<Scalar>> poses = [] {
    std::vector<Vec3<Scalar>> v(1024);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = pose_at(1e-3 * double(k + 1)).cast<Scalar>();
    return v;
  }();
  return poses;
}

template <class Scalar>
void inverse_kinematics_benchmark(benchmark::State& state) {
  const Model<Scalar> model(huang2025_parameters().cast<Scalar>());
  const std::vector<Vec3<Scalar>>& poses = ik_poses<Scalar>();
  Configuration<Scalar> c;
  std::size_t k = 0;
  for (auto _ : state) {
    const KinematicsStatus s = compute_inverse_kinematics(model, poses[k], c);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(c.h_m.data());
    benchmark::ClobberMemory();
    k = (k + 1) % poses.size();
  }
}

void BM_Prs3InverseKinematics(benchmark::State& state) { inverse_kinematics_benchmark<double>(state); }
BENCHMARK(BM_Prs3InverseKinematics);

void BM_Prs3InverseKinematicsFloat(benchmark::State& state) { inverse_kinematics_benchmark<float>(state); }
BENCHMARK(BM_Prs3InverseKinematicsFloat);

/// The yardstick of BM_Prs3InverseKinematics: the textbook closed form for the
/// huang2025 machine (zyx chart, columns at 0°, 120°, 240°, sliders above),
/// computing the three slider heights and nothing else. Three sin/cos pairs
/// (α, β, γ), one atan2 (γ, Huang 2025 eq. (8)), the parasitic x, y
/// (Huang 2025 eq. (8)), R (Huang 2025 eq. (3)) and three square roots for h
/// (Huang 2025 eq. (9)).
void BM_NaiveClosedFormIk(benchmark::State& state) {
  const Parameters<double> p = huang2025_parameters();
  const double R = p.base_radius_m, r = p.platform_radius_m, l2 = p.rod_length_m * p.rod_length_m;
  double c_phi[3], s_phi[3];
  for (int i = 0; i < 3; ++i) {
    c_phi[i] = std::cos(p.column_azimuth_rad[i]);
    s_phi[i] = std::sin(p.column_azimuth_rad[i]);
  }
  const std::vector<Vec3<double>>& poses = ik_poses<double>();
  std::size_t k = 0;
  for (auto _ : state) {
    const double z = poses[k][0], alpha = poses[k][1], beta = poses[k][2];
    const double sa = std::sin(alpha), ca = std::cos(alpha);
    const double sb = std::sin(beta), cb = std::cos(beta);
    const double gamma = std::atan2(sa * sb, ca + cb);
    const double sg = std::sin(gamma), cg = std::cos(gamma);
    const double R00 = cg * cb, R01 = cg * sb * sa - sg * ca;
    const double R10 = sg * cb, R11 = sg * sb * sa + cg * ca;
    const double R20 = -sb, R21 = cb * sa;
    const double x = -r * (R11 - R00) / 2, y = -r * R01;
    double h[3];
    for (int i = 0; i < 3; ++i) {
      const double bx = r * c_phi[i], by = r * s_phi[i];
      const double Bx = x + R00 * bx + R01 * by, By = y + R10 * bx + R11 * by;
      const double Bz = z + R20 * bx + R21 * by;
      const double dx = R * c_phi[i] - Bx, dy = R * s_phi[i] - By;
      h[i] = Bz + std::sqrt(l2 - dx * dx - dy * dy);
    }
    benchmark::DoNotOptimize(h);
    benchmark::ClobberMemory();
    k = (k + 1) % poses.size();
  }
}
BENCHMARK(BM_NaiveClosedFormIk);

template <class Scalar>
void forward_kinematics_benchmark(benchmark::State& state) {
  // Warm start, as a 1 kHz state estimator runs it: slider heights of the next
  // millisecond, initial guess the previous solution.
  const Model<Scalar> model(huang2025_parameters().cast<Scalar>());
  constexpr int kSamples = 4096;
  std::vector<Vec3<Scalar>> heights(kSamples), poses(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    Configuration<Scalar> c;
    poses[k] = pose_at(1e-3 * k).cast<Scalar>();
    pkm::bench::require_ok(compute_inverse_kinematics(model, poses[k], c), "IK");
    heights[k] = c.h_m;
  }
  Configuration<Scalar> c;
  Mat3<Scalar> J_h_q;
  int k = 1;
  for (auto _ : state) {
    const auto r = compute_forward_kinematics(model, heights[k], poses[k - 1], c, J_h_q);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(c.q.data());
    k = k + 1 == kSamples ? 1 : k + 1;
  }
}

void BM_Prs3ForwardKinematics(benchmark::State& state) { forward_kinematics_benchmark<double>(state); }
BENCHMARK(BM_Prs3ForwardKinematics);

void BM_Prs3ForwardKinematicsFloat(benchmark::State& state) { forward_kinematics_benchmark<float>(state); }
BENCHMARK(BM_Prs3ForwardKinematicsFloat);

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
