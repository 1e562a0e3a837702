/// \file inverse_dynamics.cpp
/// Inverse dynamics along a trajectory, from an installed robot file: the
/// slider forces that move the chen2021 3-PRS from its home pose through a
/// rest-to-rest quintic, frictionless (virtual power, docs/dynamics.md) and with the
/// load-dependent joint friction of Chen 2021 eq. (30)–(52) (Newton–Euler
/// with the reactions in every joint, joint_reactions.hpp).
///
///   inverse_dynamics [ROBOT_FILE]   (default: the installed chen2021.yaml)
///
/// Prints the forces every 0.1 s and two checks, exit 0 when both hold:
///   - the two formulations agree without friction (≤ 1e-9 of the peak force);
///   - work-energy: over a rest-to-rest move the frictionless forces do work
///     Σ ∫ Fᵢ ḣᵢ dt equal to the change of potential energy (≤ 1e-8 relative: the
///     trapezoid rule's error terms are the power's odd derivatives at the ends
///     (Euler–Maclaurin), which a rest-to-rest quintic nearly zeroes: 1e-12 measured).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <exception>
#include <string>

#include <pkm/control/trajectory.hpp>
#include <pkm/io/robot_file.hpp>
#include <pkm/io/robot_summary.hpp>
#include <pkm/prs3.hpp>
#include <pkm/prs3/joint_reactions.hpp>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : std::string(PKMCORE_ROBOTS_DIR) + "/chen2021.yaml";
  pkm::io::RobotDescription robot;
  try {
    robot = pkm::io::load_robot(path);  // throws with the file, the line and the key
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inverse_dynamics: %s\n", e.what());
    return 2;
  }
  if (robot.mechanism != pkm::io::Mechanism::kPrs3) {
    std::fprintf(stderr, "inverse_dynamics: %s is not a 3-PRS\n", path.c_str());
    return 2;
  }
  const pkm::prs3::Model<double> model(robot.prs3);
  const pkm::io::RobotSummary summary = pkm::io::summarize_robot(robot);

  // Home → 10 mm up, α = 6°, β = −4° in 1 s, rest to rest.
  const double deg = std::numbers::pi / 180.0;
  pkm::control::QuinticMove move;
  move.start = summary.home_pose;
  move.goal = summary.home_pose + pkm::Vec3<double>(0.010, 6.0 * deg, -4.0 * deg);
  move.duration_s = 1.0;

  const pkm::prs3::PlatformWrench<double> no_wrench{};  // no external load on the platform
  pkm::prs3::ReactionOptions with_friction;             // the robot file's friction
  pkm::prs3::ReactionOptions frictionless;
  frictionless.friction = false;

  pkm::prs3::DynamicsData<double> data;  // workspaces: set up once, reused (no allocation)
  pkm::prs3::JointReactions<double> reactions;
  const int n = 1000;  // 1 kHz
  const double dt = move.duration_s / n;
  double work_J = 0, power_previous_W = 0, potential_start_J = 0, potential_end_J = 0;
  double peak_F = 0, peak_mismatch = 0;

  std::printf("%s: %s, rest-to-rest move over %.1f s\n", robot.name.c_str(), path.c_str(), move.duration_s);
  std::printf("%6s %32s %32s\n", "t [s]", "F frictionless [N]", "F with joint friction [N]");
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    const pkm::control::TrajectorySample s = move.sample(t);

    // Virtual power on the minimal coordinates: Jₕᵀ F = M q̈ + C q̇ + G.
    pkm::Vec3<double> F_N;
    if (pkm::prs3::compute_inverse_dynamics(model, s.q, s.qd, s.qdd, no_wrench, data, F_N) !=
        pkm::KinematicsStatus::kOk) {
      std::fprintf(stderr, "inverse_dynamics: pose at t = %.3f s is not reachable\n", t);
      return 1;
    }
    const double power_W = F_N.dot(data.rates.hd);
    const double potential_J = pkm::prs3::potential_energy(model, data);
    if (k == 0) potential_start_J = potential_J;
    if (k == n) potential_end_J = potential_J;
    if (k > 0) work_J += 0.5 * (power_W + power_previous_W) * dt;
    power_previous_W = power_W;
    peak_F = std::max(peak_F, F_N.cwiseAbs().maxCoeff());

    // Newton–Euler with every joint's reaction, without and with friction.
    (void)pkm::prs3::compute_joint_reactions(model, s.q, s.qd, s.qdd, no_wrench, frictionless, data, reactions);
    peak_mismatch = std::max(peak_mismatch, (reactions.F_N - F_N).cwiseAbs().maxCoeff());
    (void)pkm::prs3::compute_joint_reactions(model, s.q, s.qd, s.qdd, no_wrench, with_friction, data, reactions);
    if (k % 100 == 0) {
      std::printf("%6.2f %10.4f %10.4f %10.4f %10.4f %10.4f %10.4f\n", t, F_N[0], F_N[1], F_N[2],
                  reactions.F_N[0], reactions.F_N[1], reactions.F_N[2]);
    }
  }

  const double delta_potential_J = potential_end_J - potential_start_J;
  const double energy_error = std::abs(work_J - delta_potential_J) / std::max(std::abs(delta_potential_J), 1e-12);
  std::printf("frictionless: Newton-Euler vs virtual power, max |dF| = %.2e N (peak |F| %.3f N)\n",
              peak_mismatch, peak_F);
  std::printf("work-energy: work %.6f J, change of potential energy %.6f J (relative difference %.1e)\n",
              work_J, delta_potential_J, energy_error);
  const bool ok = peak_mismatch <= 1e-9 * peak_F && energy_error <= 1e-8;
  std::puts(ok ? "inverse_dynamics: OK" : "inverse_dynamics: FAILED");
  return ok ? 0 : 1;
}
