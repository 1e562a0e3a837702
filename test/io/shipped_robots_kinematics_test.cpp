// FK(IK(p)) = p over the workspace of every shipped robot file, loaded the way a
// user loads it: the 3-PRS robots over an (α, β) grid at several heights inside
// their limits, the linear delta over a disc at several heights.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pkm/delta.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

class ShippedPrs3Robot : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedPrs3Robot, ForwardKinematicsInvertsInverseKinematicsOverItsWorkspace) {
  const RobotDescription robot = load_robot(test::source_path("config/robots/" + GetParam() + ".yaml"));
  ASSERT_EQ(robot.mechanism, Mechanism::kPrs3);
  const prs3::Model<double> model(robot.prs3);
  const prs3::Limits<double>& lim = robot.prs3.limits;
  // Heights: the level platform with its sliders at 25 %, 50 % and 75 % of the stroke.
  prs3::Configuration<double> level;
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, Vec3<double>::Zero().eval(), level), KinematicsStatus::kOk);
  int checked = 0;
  double worst = 0;
  Vec3<double> last = Vec3<double>::Zero();
  for (double fraction : {0.25, 0.5, 0.75}) {
    const double z = lim.slider_min_m + fraction * (lim.slider_max_m - lim.slider_min_m) - level.h_m[0];
    for (int ia = -8; ia <= 8; ++ia) {
      for (int ib = -8; ib <= 8; ++ib) {
        const Vec3<double> q(z, ia * 0.05, ib * 0.05);  // |α|, |β| ≤ 0.4 rad
        prs3::Configuration<double> c;
        prs3::VelocityKinematics<double> v;
        if (!prs3::check_pose(model, q, c, v).reachable()) continue;
        prs3::Configuration<double> fk;
        Mat3<double> J;
        // Warm start from the neighbouring grid point, as a trajectory would.
        prs3::ForwardKinematicsReport rep = prs3::compute_forward_kinematics(model, c.h_m, last, fk, J);
        if (rep.status != KinematicsStatus::kOk || (fk.q - q).cwiseAbs().maxCoeff() > 1e-6) {
          rep = prs3::compute_forward_kinematics(model, c.h_m, prs3::forward_kinematics_cold_start(model, c.h_m), fk, J);
        }
        ASSERT_EQ(rep.status, KinematicsStatus::kOk) << GetParam() << " q = " << q.transpose();
        worst = std::max(worst, (fk.q - q).cwiseAbs().maxCoeff());
        last = fk.q;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 300) << "too little of the workspace is reachable to mean anything";
  EXPECT_LE(worst, 1e-12) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(ConfigRobots, ShippedPrs3Robot,
                         ::testing::Values("huang2025", "huang2025-urdf", "wang2016", "chen2021"));

TEST(ShippedDeltaRobot, ForwardKinematicsInvertsInverseKinematicsOverItsWorkspace) {
  const RobotDescription robot = load_robot(test::source_path("config/robots/minh2020.yaml"));
  ASSERT_EQ(robot.mechanism, Mechanism::kLinearDelta3);
  const delta::Model<double> model(robot.delta);
  int checked = 0;
  double worst = 0;
  for (double z : {-0.35, -0.25, -0.15}) {
    for (int ix = -10; ix <= 10; ++ix) {
      for (int iy = -10; iy <= 10; ++iy) {
        const Vec3<double> p(ix * 0.01, iy * 0.01, z);
        delta::Configuration<double> c, fk;
        if (delta::compute_inverse_kinematics(model, p, c) != KinematicsStatus::kOk) continue;
        const delta::ForwardKinematicsReport rep = delta::compute_forward_kinematics(model, c.h_m, fk);
        ASSERT_EQ(rep.status, KinematicsStatus::kOk) << p.transpose();
        worst = std::max(worst, (fk.p_WP - p).cwiseAbs().maxCoeff());
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 500);
  EXPECT_LE(worst, 1e-12);
}

}  // namespace
}  // namespace pkm::io
