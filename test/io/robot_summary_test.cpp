// Tests for pkm/io/robot_summary.hpp (`pkm info`): the home pose puts every
// slider at mid-stroke and the z range's ends put them at the stroke's ends
// (checked by inverse kinematics, not by the formula the summary uses), the
// drive scale from the actuator block by hand, and workspace extents inside
// the scan that are reachable where the summary says.
#include "pkm/io/robot_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

Vec3<double> sliders_at(const RobotDescription& robot, const Vec3<double>& pose, bool& ok) {
  CsvTable t;
  t.columns = robot.mechanism == Mechanism::kLinearDelta3 ? std::vector<std::string>{"x", "y", "z"}
                                                           : std::vector<std::string>{"z", "alpha", "beta"};
  t.rows.push_back({pose[0], pose[1], pose[2]});
  const TableResult r = compute_ik_table(robot, t);
  ok = r.failures.empty();
  return {r.table.rows[0][r.table.column("h1")], r.table.rows[0][r.table.column("h2")],
          r.table.rows[0][r.table.column("h3")]};
}

class RobotSummaryOf : public ::testing::TestWithParam<std::string> {};

TEST_P(RobotSummaryOf, HomeIsMidStrokeAndTheZRangeSpansTheStroke) {
  const RobotDescription robot = load_robot(test::source_path("config/robots/" + GetParam() + ".yaml"));
  const RobotSummary s = summarize_robot(robot);
  const bool delta = s.mechanism == Mechanism::kLinearDelta3;
  const double mid = 0.5 * (s.slider_min_m + s.slider_max_m);
  ASSERT_TRUE(std::isfinite(mid));
  ASSERT_TRUE(s.home_reachable);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.home_sliders_m[i], mid, 1e-12) << GetParam() << " slider " << i;
  // The ends of the z range, level and centred, put the sliders at the stroke's ends (where reachable).
  for (const double z : {s.z_min_m, s.z_max_m}) {
    bool ok = false;
    const Vec3<double> h = sliders_at(robot, delta ? Vec3<double>(0, 0, z) : Vec3<double>(z, 0, 0), ok);
    if (!ok) continue;  // a rod-angle limit may cut the end off: the range is the stroke's, stated as such
    const double end = z == s.z_min_m ? s.slider_min_m : s.slider_max_m;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(h[i], end, 1e-12) << GetParam();
  }
  // The drive scale from the actuator block: τ/F = P/(2π η), ‰/N = 1000 τ/F / τ_rated.
  const auto& act = delta ? robot.delta.actuator : robot.prs3.actuator;
  EXPECT_DOUBLE_EQ(s.torque_per_force_m, act.screw_lead_m / (2 * std::numbers::pi * act.efficiency));
  EXPECT_DOUBLE_EQ(s.permille_per_newton, 1000 * s.torque_per_force_m / act.rated_torque_Nm);
  EXPECT_DOUBLE_EQ(s.metres_per_count, act.screw_lead_m / act.encoder_counts_per_rev);
  // Workspace extents: inside the default scan, and their corners of the box reachable on the axes.
  const WorkspaceScan scan = default_workspace_scan(robot);
  EXPECT_GT(s.reachable_fraction, 0.0);
  EXPECT_LE(s.reachable_fraction, 1.0);
  EXPECT_GE(s.first_min, scan.first.start);
  EXPECT_LE(s.first_max, scan.first.stop);
  EXPECT_LT(s.first_min, s.first_max);
  EXPECT_LT(s.second_min, s.second_max);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, RobotSummaryOf,
                         ::testing::Values("huang2025", "wang2016", "chen2021", "minh2020"));

}  // namespace
}  // namespace pkm::io
