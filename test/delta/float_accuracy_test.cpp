// Scalar = float against double on the workspace grid of every shipped linear
// delta (config/robots/*.yaml with mechanism linear_delta3): inverse and
// forward kinematics, velocity and acceleration kinematics. The bounds and the
// measured worst cases are in docs/firmware.md, "Accuracy of float against
// double: kinematics"; the test prints its row.
//
// The grid: 5 heights × 9 x × 9 y (405 positions). The heights put the
// centred platform's sliders at 10, 30, 50, 70 and 90 % of the slider stroke;
// x and y run over ±0.08 m in steps of 0.02 m. The positions the double
// workspace check (delta::check_position: rod length, stroke, leg angle,
// singularities, Jacobian conditioning) accepts are the grid of the robot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "pkm/delta.hpp"
#include "pkm/io/robot_file.hpp"
#include "test_data.hpp"

namespace pkm::delta {
namespace {

std::vector<std::string> shipped_deltas() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("config/robots"))) {
    if (entry.path().extension() != ".yaml") continue;
    if (io::load_robot(entry.path().string()).mechanism == io::Mechanism::kLinearDelta3) {
      names.push_back(entry.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<Vec3<double>> position_grid(const Model<double>& model) {
  const Parameters<double>& p = model.parameters();
  const double dr = p.base_radius_m - p.platform_radius_m;
  const double centred_vertical = std::sqrt(p.rod_length_m * p.rod_length_m - dr * dr);
  double h_lo = p.limits.slider_min_m, h_hi = p.limits.slider_max_m;
  if (!std::isfinite(h_lo) || !std::isfinite(h_hi)) {
    h_lo = model.branch_sign() * centred_vertical - p.rod_length_m;
    h_hi = model.branch_sign() * centred_vertical + p.rod_length_m;
  }
  std::vector<Vec3<double>> grid;
  for (int k = 0; k < 5; ++k) {
    const double z = h_lo + (0.1 + 0.2 * k) * (h_hi - h_lo) - model.branch_sign() * centred_vertical;
    for (int a = -4; a <= 4; ++a) {
      for (int b = -4; b <= 4; ++b) grid.emplace_back(0.02 * a, 0.02 * b, z);
    }
  }
  return grid;
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

template <class Single, class Reference>
double relative_error(const Single& single, const Reference& reference) {
  const Eigen::MatrixXd d = reference.template cast<double>();
  return max_abs(single.template cast<double>() - d) / max_abs(d);
}

struct Worst {
  int poses{0};
  int failures{0};
  double dh_m{0}, fk_position_m{0};
  double J_h_p{0}, J_p_h{0}, J_theta_p{0}, hdd_bias{0}, pdd_bias{0}, s12dd_bias{0};
};

Worst measure(const std::string& file) {
  const io::RobotDescription robot = io::load_robot(test::source_path("config/robots/" + file));
  const Model<double> md(robot.delta);
  const Model<float> mf(robot.delta.cast<float>());
  Worst w;
  for (const Vec3<double>& p : position_grid(md)) {
    Configuration<double> cd;
    VelocityKinematics<double> vd;
    if (!check_position(md, p, cd, vd).reachable()) continue;
    ++w.poses;
    Configuration<float> cf;
    if (compute_inverse_kinematics(mf, Vec3<float>(p.cast<float>()), cf) != KinematicsStatus::kOk) {
      ++w.failures;
      ADD_FAILURE() << file << ": float IK failed at p = " << p.transpose();
      continue;
    }
    w.dh_m = std::max(w.dh_m, max_abs(cf.h_m.cast<double>() - cd.h_m));
    VelocityKinematics<float> vf;
    if (compute_velocity_kinematics(mf, cf, vf) != KinematicsStatus::kOk) {
      ++w.failures;
      ADD_FAILURE() << file << ": float velocity kinematics failed at p = " << p.transpose();
      continue;
    }
    w.J_h_p = std::max(w.J_h_p, relative_error(vf.J_h_p, vd.J_h_p));
    w.J_p_h = std::max(w.J_p_h, relative_error(vf.J_p_h, vd.J_p_h));
    w.J_theta_p = std::max(w.J_theta_p, relative_error(vf.J_theta_p, vd.J_theta_p));
    const Vec3<double> pd(0.3, -0.2, 0.1);  // m/s
    MotionRates<double> rd;
    MotionRates<float> rf;
    compute_motion_rates(md, cd, vd, pd, rd);
    compute_motion_rates(mf, cf, vf, Vec3<float>(pd.cast<float>()), rf);
    w.hdd_bias = std::max(w.hdd_bias, relative_error(rf.hdd_bias, rd.hdd_bias));
    w.pdd_bias = std::max(w.pdd_bias, relative_error(rf.pdd_bias, rd.pdd_bias));
    w.s12dd_bias = std::max(w.s12dd_bias, relative_error(rf.s12dd_bias, rd.s12dd_bias));
    // Forward kinematics (closed form) of the heights as float holds them.
    Configuration<float> fk;
    const BasicForwardKinematicsReport<float> rep = compute_forward_kinematics(mf, Vec3<float>(cd.h_m.cast<float>()), fk);
    if (rep.status != KinematicsStatus::kOk) {
      ++w.failures;
      ADD_FAILURE() << file << ": float FK " << to_string(rep.status) << " at p = " << p.transpose();
      continue;
    }
    w.fk_position_m = std::max(w.fk_position_m, (fk.p_WP.cast<double>() - p).norm());
  }
  std::printf(
      "float-accuracy delta %-12s poses %3d failures %d | max|dh| %.3f um | FK %.3f um | rel J_h_p %.1e "
      "J_p_h %.1e J_theta_p %.1e hdd_bias %.1e pdd_bias %.1e s12dd_bias %.1e\n",
      file.c_str(), w.poses, w.failures, w.dh_m * 1e6, w.fk_position_m * 1e6, w.J_h_p, w.J_p_h, w.J_theta_p,
      w.hdd_bias, w.pdd_bias, w.s12dd_bias);
  return w;
}

class DeltaFloatAccuracy : public ::testing::TestWithParam<std::string> {};

// Bounds (docs/firmware.md): slider heights within 2 µm, FK within 5 µm of the
// double position; Jacobians within 2e-6 (≈ 17 ε_float) and bias accelerations
// within 1e-5 (≈ 84 ε_float) of their largest entry. Rounding of p and of the
// leg vectors is a few ulps; the legs stay ≥ 30° from horizontal on the grid
// (the 60° leg-angle limit), so 1/n_iz amplifies it at most twofold.
TEST_P(DeltaFloatAccuracy, MatchesDoubleOnTheWorkspaceGrid) {
  const Worst w = measure(GetParam());
  EXPECT_GT(w.poses, 0);
  EXPECT_EQ(w.failures, 0);
  EXPECT_LE(w.dh_m, 2e-6);
  EXPECT_LE(w.fk_position_m, 5e-6);
  EXPECT_LE(w.J_h_p, 2e-6);
  EXPECT_LE(w.J_p_h, 2e-6);
  EXPECT_LE(w.J_theta_p, 2e-6);
  EXPECT_LE(w.hdd_bias, 1e-5);
  EXPECT_LE(w.pdd_bias, 1e-5);
  EXPECT_LE(w.s12dd_bias, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, DeltaFloatAccuracy, ::testing::ValuesIn(shipped_deltas()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param.substr(0, info.param.size() - 5);
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(DeltaFloatAccuracy, EveryShippedDeltaIsCovered) { EXPECT_GE(shipped_deltas().size(), 1u); }

}  // namespace
}  // namespace pkm::delta
