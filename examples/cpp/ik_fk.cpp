/// \file ik_fk.cpp
/// The smallest pkmcore program: a 3-PRS built in code, inverse kinematics of
/// a platform pose, then forward kinematics from those slider heights back to
/// the pose. Links pkm::core only (header-only, Eigen): what firmware links.
///
///   ik_fk            prints the heights and the recovered pose; exit 0 when
///                    FK returns the pose to 1e-9 (m and rad), else 1.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <pkm/prs3.hpp>

int main() {
  // The huang2025 robot (Huang 2025 Table 1; config/robots/huang2025.yaml):
  // base radius R, platform radius r, rod length l, sliders above the joints (slider_branch: above).
  pkm::prs3::Parameters<double> parameters;
  parameters.base_radius_m = 0.310;
  parameters.platform_radius_m = 0.150;
  parameters.rod_length_m = 0.300;
  parameters.slider_branch = pkm::prs3::SliderBranch::kAbove;
  const pkm::prs3::Model<double> model(parameters);

  // A pose in the independent coordinates q = (z [m], α [rad], β [rad]).
  const pkm::Vec3<double> q_target(0.02, 5.0 * std::numbers::pi / 180.0, -3.0 * std::numbers::pi / 180.0);

  // Inverse kinematics: closed form (docs/kinematics.md), allocation-free.
  pkm::prs3::Configuration<double> pose;
  const pkm::KinematicsStatus ik = pkm::prs3::compute_inverse_kinematics(model, q_target, pose);
  if (ik != pkm::KinematicsStatus::kOk) {
    std::printf("ik_fk: inverse kinematics failed: %s\n", std::string(pkm::to_string(ik)).c_str());
    return 1;
  }
  std::printf("slider heights h = (%.9f, %.9f, %.9f) m\n", pose.h_m[0], pose.h_m[1], pose.h_m[2]);
  std::printf("parasitic motion x = %.3e m, y = %.3e m, gamma = %.3e rad\n", pose.x_m, pose.y_m,
              pose.gamma_rad);

  // Forward kinematics: Newton from a guess. The cold start (level platform at
  // the mean height) is what a machine without a previous pose has; a loop
  // passes its last pose instead (docs/kinematics.md, which assembly FK returns).
  const pkm::Vec3<double> guess = pkm::prs3::forward_kinematics_cold_start(model, pose.h_m);
  pkm::prs3::Configuration<double> solved;
  pkm::Mat3<double> J_h_q;  // ∂h/∂q at the solution, for velocities
  const auto fk = pkm::prs3::compute_forward_kinematics(model, pose.h_m, guess, solved, J_h_q);
  if (fk.status != pkm::KinematicsStatus::kOk) {
    std::printf("ik_fk: forward kinematics failed: %s\n", std::string(pkm::to_string(fk.status)).c_str());
    return 1;
  }
  std::printf("forward kinematics: z = %.9f m, alpha = %.9f rad, beta = %.9f rad "
              "(%d Newton iterations, residual %.1e m)\n",
              solved.q[0], solved.q[1], solved.q[2], fk.iterations, fk.residual_m);

  const double error = (solved.q - q_target).cwiseAbs().maxCoeff();
  std::printf("max |q_fk - q| = %.2e\n", error);
  return error <= 1e-9 ? 0 : 1;
}
