// Scalar = float against double on the workspace grid of every shipped 3-PRS
// (config/robots/*.yaml with mechanism prs3): inverse kinematics, forward
// kinematics from a warm and from a cold start, velocity and acceleration
// kinematics. The bounds and the measured worst cases are in docs/firmware.md,
// "Accuracy of float against double: kinematics"; each test prints its row.
//
// The grid: 5 heights × 9 α × 9 β (405 poses). The heights put the level
// platform's sliders at 10, 30, 50, 70 and 90 % of the slider stroke; α and β
// run over ±0.4 rad in steps of 0.1 rad. The poses the double workspace check
// (prs3::check_pose: rod length, stroke, rod angle, singularities, Jacobian
// conditioning) accepts are the grid of the robot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "pkm/io/robot_file.hpp"
#include "pkm/prs3.hpp"
#include "prs3_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::prs3 {
namespace {

/// The file names of the shipped robots of one mechanism, sorted.
std::vector<std::string> shipped_robots(io::Mechanism mechanism) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("config/robots"))) {
    if (entry.path().extension() != ".yaml") continue;
    if (io::load_robot(entry.path().string()).mechanism == mechanism) {
      names.push_back(entry.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// The 405-pose grid of the file comment, before the workspace check.
std::vector<Vec3<double>> pose_grid(const Model<double>& model) {
  const Parameters<double>& p = model.parameters();
  const double dr = p.base_radius_m - p.platform_radius_m;
  const double level_vertical = std::sqrt(p.rod_length_m * p.rod_length_m - dr * dr);
  double h_lo = p.limits.slider_min_m, h_hi = p.limits.slider_max_m;
  if (!std::isfinite(h_lo) || !std::isfinite(h_hi)) {  // no stroke given: ±l around the level pose at z = 0
    h_lo = model.branch_sign() * level_vertical - p.rod_length_m;
    h_hi = model.branch_sign() * level_vertical + p.rod_length_m;
  }
  std::vector<Vec3<double>> grid;
  for (int k = 0; k < 5; ++k) {
    const double h = h_lo + (0.1 + 0.2 * k) * (h_hi - h_lo);
    const double z = h - model.branch_sign() * level_vertical;
    for (int a = -4; a <= 4; ++a) {
      for (int b = -4; b <= 4; ++b) grid.emplace_back(z, 0.1 * a, 0.1 * b);
    }
  }
  return grid;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

/// Largest entry error relative to the largest entry of the double matrix.
template <class Single, class Reference>
double relative_error(const Single& single, const Reference& reference) {
  const Eigen::MatrixXd d = reference.template cast<double>();
  return max_abs(single.template cast<double>() - d) / max_abs(d);
}

/// Position error [m] and largest angle error [rad] of a float pose against the double one.
void pose_error(const Configuration<float>& f, const Configuration<double>& d, double& position_m,
                double& angle_rad) {
  const Vec3<double> pf(f.x_m, f.y_m, f.q[0]);
  const Vec3<double> pd(d.x_m, d.y_m, d.q[0]);
  position_m = (pf - pd).norm();
  angle_rad = std::max({std::abs(double(f.q[1]) - d.q[1]), std::abs(double(f.q[2]) - d.q[2]),
                        std::abs(double(f.gamma_rad) - d.gamma_rad)});
}

struct Worst {
  int poses{0};
  int failures{0};  ///< float calls that failed where double succeeded
  double dh_m{0};
  double warm_position_m{0}, warm_angle_rad{0};
  double cold_position_m{0}, cold_angle_rad{0};
  int warm_iterations{0}, cold_iterations{0};
  double J_h_q{0}, J_V_q{0}, J_theta_q{0}, hdd_bias{0}, Vd_bias{0};
  double min_dz_over_l{1};
};

Worst measure(const std::string& file) {
  const io::RobotDescription robot = io::load_robot(test::source_path("config/robots/" + file));
  const Model<double> md(robot.prs3);
  const Model<float> mf(robot.prs3.cast<float>());
  EXPECT_EQ(mf.equally_spaced(), md.equally_spaced()) << file;
  Worst w;
  for (const Vec3<double>& q : pose_grid(md)) {
    Configuration<double> cd;
    VelocityKinematics<double> vd;
    if (!check_pose(md, q, cd, vd).reachable()) continue;
    ++w.poses;
    for (int i = 0; i < 3; ++i) w.min_dz_over_l = std::min(w.min_dz_over_l, std::abs(cd.d_AB_W[i][2]) / md.parameters().rod_length_m);

    // Inverse kinematics at the pose rounded to float.
    Configuration<float> cf;
    if (compute_inverse_kinematics(mf, Vec3<float>(q.cast<float>()), cf) != KinematicsStatus::kOk) {
      ++w.failures;
      ADD_FAILURE() << file << ": float IK failed at q = " << q.transpose();
      continue;
    }
    w.dh_m = std::max(w.dh_m, max_abs(cf.h_m.cast<double>() - cd.h_m));

    // Velocity and acceleration kinematics at that configuration.
    VelocityKinematics<float> vf;
    if (compute_velocity_kinematics(mf, cf, vf) != KinematicsStatus::kOk) {
      ++w.failures;
      ADD_FAILURE() << file << ": float velocity kinematics failed at q = " << q.transpose();
      continue;
    }
    w.J_h_q = std::max(w.J_h_q, relative_error(vf.J_h_q, vd.J_h_q));
    w.J_V_q = std::max(w.J_V_q, relative_error(vf.J_V_q, vd.J_V_q));
    // J_θq vanishes at the level pose (a rod angle is stationary there), so its
    // error is absolute: rad per m (ż column) and rad per rad.
    w.J_theta_q = std::max(w.J_theta_q, max_abs(vf.J_theta_q.cast<double>() - vd.J_theta_q));
    const Vec3<double> qd(0.05, 0.5, -0.5);  // m/s, rad/s
    MotionRates<double> rd;
    MotionRates<float> rf;
    compute_motion_rates(md, cd, vd, qd, rd);
    compute_motion_rates(mf, cf, vf, Vec3<float>(qd.cast<float>()), rf);
    w.hdd_bias = std::max(w.hdd_bias, relative_error(rf.hdd_bias, rd.hdd_bias));
    w.Vd_bias = std::max(w.Vd_bias, relative_error(rf.Vd_bias, rd.Vd_bias));

    // Forward kinematics of the heights as float holds them (the encoder
    // reading): warm-started from a previous estimate 1 ms away at 0.2 m/s and
    // 2 rad/s, and cold-started from the level pose at the mean height.
    const Vec3<float> h = cd.h_m.cast<float>();
    const Vec3<float> warm_guess = (q + Vec3<double>(2e-4, 2e-3, -2e-3)).cast<float>();
    Configuration<float> fk;
    Mat3<float> J;
    const BasicForwardKinematicsReport<float> warm = compute_forward_kinematics(mf, h, warm_guess, fk, J);
    if (warm.status != KinematicsStatus::kOk) {
      ++w.failures;
      ADD_FAILURE() << file << ": float FK (warm) " << to_string(warm.status) << " at q = " << q.transpose()
                    << ", residual " << warm.residual_m << " m after " << warm.iterations;
    } else {
      double position, angle;
      pose_error(fk, cd, position, angle);
      w.warm_position_m = std::max(w.warm_position_m, position);
      w.warm_angle_rad = std::max(w.warm_angle_rad, angle);
      w.warm_iterations = std::max(w.warm_iterations, warm.iterations);
    }
    // Cold start: only where double finds this assembly from there too.
    Configuration<double> fk_d;
    Mat3<double> J_d;
    const ForwardKinematicsReport cold_d =
        compute_forward_kinematics(md, cd.h_m, forward_kinematics_cold_start(md, cd.h_m), fk_d, J_d);
    if (cold_d.status != KinematicsStatus::kOk || (fk_d.q - q).cwiseAbs().maxCoeff() > 1e-9) continue;
    const BasicForwardKinematicsReport<float> cold =
        compute_forward_kinematics(mf, h, forward_kinematics_cold_start(mf, h), fk, J);
    if (cold.status != KinematicsStatus::kOk) {
      ++w.failures;
      ADD_FAILURE() << file << ": float FK (cold) " << to_string(cold.status) << " at q = " << q.transpose()
                    << ", residual " << cold.residual_m << " m after " << cold.iterations;
    } else {
      double position, angle;
      pose_error(fk, cd, position, angle);
      w.cold_position_m = std::max(w.cold_position_m, position);
      w.cold_angle_rad = std::max(w.cold_angle_rad, angle);
      w.cold_iterations = std::max(w.cold_iterations, cold.iterations);
    }
  }
  std::printf(
      "float-accuracy prs3 %-24s poses %3d failures %d | max|dh| %.3f um | FK warm %.3f um %.2e rad (%d it) "
      "| FK cold %.3f um %.2e rad (%d it) | rel J_h_q %.1e J_V_q %.1e, abs J_theta_q %.1e, rel hdd_bias %.1e Vd_bias %.1e "
      "| min|d_z|/l %.2f\n",
      file.c_str(), w.poses, w.failures, w.dh_m * 1e6, w.warm_position_m * 1e6, w.warm_angle_rad, w.warm_iterations,
      w.cold_position_m * 1e6, w.cold_angle_rad, w.cold_iterations, w.J_h_q, w.J_V_q, w.J_theta_q, w.hdd_bias,
      w.Vd_bias, w.min_dz_over_l);
  return w;
}

class FloatAccuracy : public ::testing::TestWithParam<std::string> {};

// Bounds (docs/firmware.md): slider heights within 2 µm, FK within 5 µm and
// 5e-5 rad of the double pose. Jacobians relative to their largest entry
// within 2e-6 (≈ 17 ε_float): the float configuration differs from the double
// one by the rounding of q and a few ulps of each length, J_a divides by d_iz
// (≥ 0.77 l on these grids, so less than a factor 1.3) and the plane block is
// well conditioned, so a few ε are expected. J_θq vanishes at the level pose:
// absolute, 2e-6 rad/rad. The bias accelerations square rates and subtract
// centripetal terms of similar size: relative 1e-5 (≈ 84 ε_float).
TEST_P(FloatAccuracy, MatchesDoubleOnTheWorkspaceGrid) {
  const Worst w = measure(GetParam());
  EXPECT_GT(w.poses, 0);
  EXPECT_EQ(w.failures, 0);
  EXPECT_LE(w.dh_m, 2e-6);
  EXPECT_LE(w.warm_position_m, 5e-6);
  EXPECT_LE(w.warm_angle_rad, 5e-5);
  EXPECT_LE(w.cold_position_m, 5e-6);
  EXPECT_LE(w.cold_angle_rad, 5e-5);
  EXPECT_LE(w.J_h_q, 2e-6);
  EXPECT_LE(w.J_V_q, 2e-6);
  EXPECT_LE(w.J_theta_q, 2e-6);
  EXPECT_LE(w.hdd_bias, 1e-5);
  EXPECT_LE(w.Vd_bias, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, FloatAccuracy, ::testing::ValuesIn(shipped_robots(io::Mechanism::kPrs3)),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param.substr(0, info.param.size() - 5);  // drop ".yaml"
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(FloatAccuracy, NumericalParasiticMotionOnIrregularRobots) {
  // Columns not 120° apart take Newton on the plane equations
  // (solve_parasitic_motion_numerically); in float it must converge to its
  // ulp-scaled tolerance and give the heights within the same 2 µm.
  std::mt19937_64 rng(19);
  double worst_dh = 0;
  for (int n = 0; n < 20; ++n) {
    const Parameters<double> p = test::random_parameters(rng, true);
    const Model<double> md(p);
    const Model<float> mf(p.cast<float>());
    ASSERT_FALSE(mf.equally_spaced());
    for (int k = 0; k < 20; ++k) {
      const Vec3<double> q = test::random_pose(rng, 0.3);
      Configuration<double> cd;
      if (compute_inverse_kinematics(md, q, cd) != KinematicsStatus::kOk) continue;
      Configuration<float> cf;
      ASSERT_EQ(compute_inverse_kinematics(mf, Vec3<float>(q.cast<float>()), cf), KinematicsStatus::kOk)
          << "robot " << n << ", q = " << q.transpose();
      worst_dh = std::max(worst_dh, max_abs(cf.h_m.cast<double>() - cd.h_m));
    }
  }
  std::printf("float-accuracy prs3 irregular robots: max|dh| %.3f um\n", worst_dh * 1e6);
  EXPECT_LE(worst_dh, 2e-6);
}

TEST(FloatAccuracy, EveryShippedThreePrsIsCovered) {
  // huang2025, its actual, friction and URDF variants, chen2021, wang2016.
  EXPECT_GE(shipped_robots(io::Mechanism::kPrs3).size(), 6u);
}

}  // namespace
}  // namespace pkm::prs3
