#pragma once
// Simulated identification data with known truth: excitation trajectories,
// drive forces from compute_joint_reactions (friction on), Gaussian force noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "pkm/ident/excitation.hpp"
#include "pkm/ident/identify.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/joint_reactions.hpp"
#include "identified_robot.hpp"
#include "test_data.hpp"

namespace pkm::ident::test {

/// A robot file with every identified quantity non-trivial: COM offsets,
/// products of inertia, rotor inertia, load-dependent friction at P, R, S.
inline prs3::Parameters<double> truth_robot(const std::string& name) {
  return pkm::test::identified_style_robot(name);
}

/// `truth` with each identified value scaled by a factor in [0.85, 1.15].
inline prs3::Parameters<double> perturbed(const prs3::Parameters<double>& truth, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.85, 1.15);
  prs3::Parameters<double> p = truth;
  p.platform.mass_kg *= u(rng);
  for (int k = 0; k < 3; ++k) p.platform.com_B_m[k] *= u(rng);
  for (int k = 0; k < 3; ++k) p.platform.inertia_com_B(k, k) *= u(rng);
  p.platform.inertia_com_B(2, 2) = std::min(p.platform.inertia_com_B(2, 2), 0.95 * (p.platform.inertia_com_B(0, 0) + p.platform.inertia_com_B(1, 1)));
  p.rod.mass_kg *= u(rng);
  p.rod.com_from_slider_m *= u(rng);
  // The transverse moments together (a CAD guess of a slender rod stays one).
  const double rod_factor = u(rng);
  for (int k = 1; k < 3; ++k) p.rod.inertia_com_L(k, k) *= rod_factor;
  p.slider_mass_kg *= u(rng);
  p.actuator.rotor_inertia_kgm2 *= u(rng);
  p.friction.prismatic.coulomb_N *= u(rng);
  p.friction.prismatic.viscous_Ns_per_m *= u(rng);
  p.friction.prismatic.mu *= u(rng);
  p.friction.revolute.mu *= u(rng);
  p.friction.spherical.mu *= u(rng);
  return p;
}

inline FourierTrajectory excitation(const prs3::Parameters<double>& robot, std::uint64_t seed, int iterations = 40,
                                    double scale = 1.0, double period_s = 10.0) {
  const prs3::Model<double> model(robot);
  ExcitationOptions o;
  o.seed = seed;
  o.period_s = period_s;
  o.iterations = iterations;
  o.stroke_m *= scale;
  o.tilt_rad *= scale;
  return optimise_excitation(model, compute_base_parameters(model), o).trajectory;
}

struct Data {
  io::CsvTable table;                 ///< the trajectory (t, q…, h…)
  std::vector<TaskSample> motion;
  std::vector<Vec3<double>> F_true, F;  ///< noise-free and measured
  Vec3<double> sigma{Vec3<double>::Zero()};
};

/// Forces along `trajectory` for `duration` s at `rate` Hz with noise σ_j =
/// `noise` × RMS(F_j).
inline Data simulate(const prs3::Parameters<double>& truth, const FourierTrajectory& trajectory, double duration,
                     double rate, double noise, std::uint64_t seed) {
  const prs3::Model<double> model(truth);
  Data d;
  d.table = sample_trajectory(model, trajectory, duration, rate);
  d.motion = task_samples(d.table);
  prs3::DynamicsData<double> data;
  prs3::JointReactions<double> out;
  Vec3<double> ss = Vec3<double>::Zero();
  for (const TaskSample& s : d.motion) {
    if (prs3::compute_joint_reactions(model, s.q, s.qd, s.qdd, prs3::PlatformWrench<double>{},
                                      prs3::ReactionOptions{}, data, out) != KinematicsStatus::kOk) {
      ADD_FAILURE() << "the simulated excitation left the workspace at sample " << d.F_true.size();
    }
    d.F_true.push_back(out.F_N);
    ss += out.F_N.cwiseAbs2();
  }
  d.sigma = noise * (ss / static_cast<double>(d.motion.size())).cwiseSqrt();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (const Vec3<double>& F : d.F_true) d.F.push_back(F + Vec3<double>(d.sigma[0] * g(rng), d.sigma[1] * g(rng), d.sigma[2] * g(rng)));
  return d;
}

}  // namespace pkm::ident::test
