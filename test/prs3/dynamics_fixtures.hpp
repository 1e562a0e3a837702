#pragma once
// Shared helpers for the dynamics tests: random inertial parameters and
// smooth trajectories with exact derivatives.
#include <cmath>
#include <random>

#include "pkm/core/types.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::test {

/// A random symmetric positive-definite inertia satisfying the triangle inequality.
inline Mat3<double> random_inertia(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(0.2, 1.0), angle(-3.0, 3.0);
  const Vec3<double> moments(u(rng), u(rng), u(rng));
  Vec3<double> principal = scale * moments;
  // Keep each moment ≤ the sum of the others.
  principal[2] = std::min(principal[2], principal[0] + principal[1]);
  const Mat3<double> R = (Eigen::AngleAxisd(angle(rng), Vec3<double>::UnitZ()) *
                          Eigen::AngleAxisd(angle(rng), Vec3<double>::UnitY()) *
                          Eigen::AngleAxisd(angle(rng), Vec3<double>::UnitX()))
                             .toRotationMatrix();
  return R * principal.asDiagonal() * R.transpose();
}

/// A random robot with full inertia tensors, offset COMs, payload, rotor
/// inertia and gravity in a random direction.
inline prs3::Parameters<double> random_dynamic_parameters(std::mt19937_64& rng, bool irregular = false) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  prs3::Parameters<double> p = random_parameters(rng, irregular);
  p.platform.com_B_m = 0.02 * Vec3<double>(u(rng), u(rng), u(rng));
  p.platform.inertia_com_B = random_inertia(rng, 0.05);
  p.payload.mass_kg = 2.0 + u(rng);
  p.payload.com_B_m = 0.03 * Vec3<double>(u(rng), u(rng), 1 + u(rng));
  p.payload.inertia_com_B = random_inertia(rng, 0.01);
  Mat3<double> rod = random_inertia(rng, 0.01);
  p.rod.inertia_com_L = rod;
  p.actuator.rotor_inertia_kgm2 = 1e-5 * (1 + u(rng));
  p.gravity_W = Vec3<double>(2 * u(rng), 2 * u(rng), -9.81);
  return p;
}

struct SmoothTrajectory {
  Vec3<double> q0, amplitude, omega, phase;
  Vec3<double> q(double t) const {
    return q0 + amplitude.cwiseProduct((omega * t + phase).array().sin().matrix());
  }
  Vec3<double> qd(double t) const {
    return amplitude.cwiseProduct(omega).cwiseProduct((omega * t + phase).array().cos().matrix());
  }
  Vec3<double> qdd(double t) const {
    return -amplitude.cwiseProduct(omega).cwiseProduct(omega).cwiseProduct(
        (omega * t + phase).array().sin().matrix());
  }
};

inline SmoothTrajectory random_trajectory(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {random_pose(rng, 0.1), Vec3<double>(0.03, 0.15, 0.15),
          Vec3<double>(1 + 4 * u(rng), 1 + 4 * u(rng), 1 + 4 * u(rng)),
          Vec3<double>(6 * u(rng), 6 * u(rng), 6 * u(rng))};
}

}  // namespace pkm::test
