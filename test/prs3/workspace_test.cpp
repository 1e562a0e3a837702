// Tests for include/pkm/prs3/workspace.hpp: each reason a pose is refused.
#include "pkm/prs3/workspace.hpp"

#include <gtest/gtest.h>

#include "prs3_fixtures.hpp"

namespace pkm::prs3 {
namespace {

class WorkspaceTest : public ::testing::Test {
 protected:
  Parameters<double> p = test::huang2025_reference_parameters();
  Configuration<double> c;
  VelocityKinematics<double> v;
};

TEST_F(WorkspaceTest, HomePoseIsReachableAndWellConditioned) {
  const WorkspaceCheck check = check_pose(Model<double>(p), Vec3<double>::Zero().eval(), c, v);
  EXPECT_TRUE(check.reachable()) << to_string(check.reason);
  EXPECT_GT(check.jacobian_rcond, 0.1);
  EXPECT_LE(check.jacobian_rcond, 1.0);
}

TEST_F(WorkspaceTest, SliderStrokeNamesTheLegAndTheLimit) {
  p.limits.slider_min_m = 0.0;
  p.limits.slider_max_m = 0.30;
  const Model<double> model(p);
  const WorkspaceCheck high = check_pose(model, Vec3<double>(0.1, 0, 0), c, v);
  EXPECT_EQ(high.reason, Reachability::kSliderAboveStroke);
  EXPECT_EQ(high.leg, 0);
  EXPECT_DOUBLE_EQ(high.limit, 0.30);
  EXPECT_GT(high.value, 0.30);
  // Tilting about x lowers leg 3's joint (at 240°) below... and raises leg 2's.
  const WorkspaceCheck low = check_pose(model, Vec3<double>(-0.26, 0, 0), c, v);
  EXPECT_EQ(low.reason, Reachability::kSliderBelowStroke);
}

TEST_F(WorkspaceTest, RodAngleLimit) {
  p.limits.rod_angle_max_rad = 0.5;  // home rod angle is asin(0.16/0.3) = 0.562
  const WorkspaceCheck check = check_pose(Model<double>(p), Vec3<double>::Zero().eval(), c, v);
  EXPECT_EQ(check.reason, Reachability::kRodAngleLimit);
  EXPECT_NEAR(check.value, std::asin(0.16 / 0.3), 1e-12);
}

TEST_F(WorkspaceTest, RodTooShortAndNonFinite) {
  p.rod_length_m = 0.17;  // just longer than R − r = 0.16
  const Model<double> model(p);
  EXPECT_EQ(check_pose(model, Vec3<double>(0, 0.5, 0), c, v).reason, Reachability::kRodTooShort);
  EXPECT_EQ(check_pose(model, Vec3<double>(NAN, 0, 0), c, v).reason, Reachability::kNonFinite);
}

TEST_F(WorkspaceTest, ConditioningDegradesTowardTheSingularity) {
  // Short rods (l = 0.17 m, R − r = 0.16 m): tilting about y pulls a joint toward the
  // axis until its rod lies flat at the edge of the reachable set.
  p.rod_length_m = 0.17;
  const Model<double> model(p);
  // Find the edge of the reachable set along β by bisection.
  double inside = 0.0, outside = 1.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (inside + outside);
    (check_pose(model, Vec3<double>(0, 0, mid), c, v).reason == Reachability::kRodTooShort ? outside : inside) = mid;
  }
  double last = 2.0;
  int checked = 0;
  for (double fraction : {0.2, 0.5, 0.8, 0.95, 0.999}) {
    const double beta = fraction * inside;
    const WorkspaceCheck check = check_pose(model, Vec3<double>(0, 0, beta), c, v);
    if (check.reason == Reachability::kIllConditioned) break;
    ASSERT_TRUE(check.reachable()) << to_string(check.reason) << " at beta " << beta;
    EXPECT_LT(check.jacobian_rcond, last);
    last = check.jacobian_rcond;
    ++checked;
  }
  EXPECT_GE(checked, 4);
  EXPECT_LT(last, 0.05);
}

}  // namespace
}  // namespace pkm::prs3
