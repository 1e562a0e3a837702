/// \file kinematics_table_test.cpp
/// pkm/io/kinematics_table.hpp: batch IK against the reference table K1,
/// FK∘IK = id through the tables (3-PRS and linear delta), warm starts,
/// failure rows, and the workspace scan's symmetry and consistency with IK.

#include "pkm/io/kinematics_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pkm/io/robot_file.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

constexpr const char* kH[3] = {"h1", "h2", "h3"};
constexpr const char* kTheta[3] = {"theta1", "theta2", "theta3"};

RobotDescription huang2025() { return load_robot(PKM_APP_TEST_ROBOT); }

/// minh2020 (Minh & Quyen 2020 §5) built in code, so the delta path does not
/// depend on a robot file.
RobotDescription minh2020() {
  RobotDescription robot;
  robot.name = "minh2020";
  robot.source_path = "minh2020 (test)";
  robot.mechanism = Mechanism::kLinearDelta3;
  robot.delta.base_radius_m = 0.16;
  robot.delta.platform_radius_m = 0.029;
  robot.delta.rod_length_m = 0.242;
  robot.delta.limits.slider_min_m = -0.1;
  robot.delta.limits.slider_max_m = 0.3;
  robot.delta.limits.rod_angle_max_rad = 70 * std::numbers::pi / 180;
  return robot;
}

/// K1's pose columns only, plus an extra `id` column first.
CsvTable k1_poses() {
  const test::CsvTable k1 = test::read_test_csv("K1.csv");
  CsvTable poses;
  poses.source = "K1 poses";
  poses.columns = {"id", "z", "alpha", "beta"};
  for (std::size_t r = 0; r < k1.rows.size(); ++r) {
    poses.rows.push_back({double(r) + 100, k1.at(r, "z"), k1.at(r, "alpha"), k1.at(r, "beta")});
  }
  return poses;
}

TEST(KinematicsTable, IkReproducesK1) {
  const RobotDescription robot = huang2025();
  const test::CsvTable k1 = test::read_test_csv("K1.csv");
  const TableResult result = compute_ik_table(robot, k1_poses());
  EXPECT_TRUE(result.all_rows_ok()) << result.failures.front().reason;
  const CsvTable& out = result.table;
  EXPECT_EQ(out.columns,
            (std::vector<std::string>{"id", "z", "alpha", "beta", "x", "y", "gamma", "h1", "h2", "h3",
                                      "theta1", "theta2", "theta3", "reachable"}));
  ASSERT_EQ(out.row_count(), k1.rows.size());
  ASSERT_GT(out.row_count(), 100u);
  for (std::size_t r = 0; r < out.row_count(); ++r) {
    EXPECT_EQ(out.at(r, "id"), double(r) + 100);
    EXPECT_EQ(out.at(r, "reachable"), 1.0);
    for (const char* name : {"x", "y", "gamma", "h1", "h2", "h3"}) {
      EXPECT_NEAR(out.at(r, name), k1.at(r, name), 1e-12) << "row " << r + 1 << " " << name;
    }
  }
}

TEST(KinematicsTable, RodAnglesAgreeWithTheSliderHeights) {
  // Independent of the IK code: with R = Rz(γ)Ry(β)Rx(α) the joint B_i is at
  // height z + r(−sin β cos φᵢ + cos β sin α sin φᵢ), and the rod spans
  // h_i − B_iz vertically: cos θᵢ = (hᵢ − B_iz)/l (slider above).
  const RobotDescription robot = huang2025();
  const TableResult result = compute_ik_table(robot, k1_poses());
  const CsvTable& out = result.table;
  const double r = robot.prs3.platform_radius_m;
  const double l = robot.prs3.rod_length_m;
  for (std::size_t k = 0; k < out.row_count(); ++k) {
    const double z = out.at(k, "z"), a = out.at(k, "alpha"), b = out.at(k, "beta");
    for (int i = 0; i < 3; ++i) {
      const double phi = robot.prs3.column_azimuth_rad[i];
      const double B_z = z + r * (-std::sin(b) * std::cos(phi) + std::cos(b) * std::sin(a) * std::sin(phi));
      const double h = out.at(k, kH[i]);
      const double theta = out.at(k, kTheta[i]);
      EXPECT_NEAR(std::cos(theta), (h - B_z) / l, 1e-12) << "row " << k + 1 << " leg " << i + 1;
    }
  }
}

TEST(KinematicsTable, FkInvertsIkWithWarmStarts) {
  const RobotDescription robot = huang2025();
  CsvTable ik_out = compute_ik_table(robot, k1_poses()).table;
  // Repeat row 1 as row 2: warm-started from row 1's solution it needs no step.
  ik_out.rows.insert(ik_out.rows.begin() + 1, ik_out.rows.front());
  CsvTable sliders;
  sliders.source = "sliders";
  sliders.columns = {"h1", "h2", "h3"};
  for (const auto& row : ik_out.rows) {
    sliders.rows.push_back({row[ik_out.column("h1")], row[ik_out.column("h2")], row[ik_out.column("h3")]});
  }
  const TableResult fk = compute_fk_table(robot, sliders);
  EXPECT_TRUE(fk.all_rows_ok()) << fk.failures.front().reason;
  EXPECT_EQ(fk.table.columns,
            (std::vector<std::string>{"h1", "h2", "h3", "z", "alpha", "beta", "x", "y", "gamma",
                                      "iterations", "reachable"}));
  for (std::size_t r = 0; r < fk.table.row_count(); ++r) {
    for (const char* name : {"z", "alpha", "beta", "x", "y", "gamma"}) {
      EXPECT_NEAR(fk.table.at(r, name), ik_out.at(r, name), 1e-12) << "row " << r + 1 << " " << name;
    }
  }
  EXPECT_GT(fk.table.at(0, "iterations"), 0.0);  // cold start at a tilted pose
  EXPECT_EQ(fk.table.at(1, "iterations"), 0.0);  // warm start from the same pose
}

TEST(KinematicsTable, FailedRowsAreMarkedAndNamed) {
  const RobotDescription robot = huang2025();
  CsvTable poses;
  poses.source = "poses";
  poses.columns = {"z", "alpha", "beta"};
  poses.rows = {{0, 0.1, 0}, {0, 1.3, 0}, {0, 0, 0}, {2.0, 0, 0}};
  const TableResult ik = compute_ik_table(robot, poses);
  ASSERT_EQ(ik.failures.size(), 2u);
  EXPECT_EQ(ik.failures[0].row, 2u);
  EXPECT_FALSE(ik.failures[0].reason.empty());
  EXPECT_EQ(ik.failures[1].row, 4u);  // z = 2 m: sliders above their 1 m stroke
  EXPECT_NE(ik.failures[1].reason.find("slider above stroke"), std::string::npos)
      << ik.failures[1].reason;
  EXPECT_EQ(ik.table.at(1, "reachable"), 0.0);
  EXPECT_TRUE(std::isnan(ik.table.at(1, "h1")));
  EXPECT_TRUE(std::isnan(ik.table.at(1, "x")));
  EXPECT_EQ(ik.table.at(2, "reachable"), 1.0);
  EXPECT_EQ(ik.table.at(1, "alpha"), 1.3);  // inputs untouched

  // FK: heights no platform can span (rod too short), then a good row that
  // must be solved from a cold start again.
  CsvTable sliders;
  sliders.source = "sliders";
  sliders.columns = {"h1", "h2", "h3"};
  const double h0 = ik.table.at(2, "h1");
  sliders.rows = {{h0, h0, h0}, {h0 + 0.5, h0 - 0.5, h0}, {h0, h0, h0}};
  const TableResult fk = compute_fk_table(robot, sliders);
  ASSERT_EQ(fk.failures.size(), 1u);
  EXPECT_EQ(fk.failures[0].row, 2u);
  EXPECT_EQ(fk.table.at(1, "reachable"), 0.0);
  EXPECT_TRUE(std::isnan(fk.table.at(1, "alpha")));
  EXPECT_EQ(fk.table.at(2, "reachable"), 1.0);
  EXPECT_NEAR(fk.table.at(2, "z"), 0.0, 1e-12);
}

TEST(KinematicsTable, MissingColumnIsACsvError) {
  const RobotDescription robot = huang2025();
  CsvTable poses;
  poses.source = "my_poses.csv";
  poses.columns = {"z", "beta"};
  try {
    compute_ik_table(robot, poses);
    FAIL() << "no error";
  } catch (const CsvError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("my_poses.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("'alpha'"), std::string::npos) << m;
  }
}

TEST(KinematicsTable, DeltaFkInvertsIk) {
  const RobotDescription robot = minh2020();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-0.06, 0.06);
  std::uniform_real_distribution<double> z(-0.15, -0.05);
  CsvTable poses;
  poses.source = "delta poses";
  poses.columns = {"t", "x", "y", "z"};
  for (int k = 0; k < 50; ++k) poses.rows.push_back({0.01 * k, xy(rng), xy(rng), z(rng)});
  poses.rows.push_back({9, 0.5, 0, -0.1});  // 0.5 m off centre: rods too short
  const TableResult ik = compute_ik_table(robot, poses);
  ASSERT_EQ(ik.failures.size(), 1u);
  EXPECT_EQ(ik.failures[0].row, 51u);
  EXPECT_EQ(ik.failures[0].reason.rfind("leg too short", 0), 0u) << ik.failures[0].reason;
  EXPECT_EQ(ik.table.columns, (std::vector<std::string>{"t", "x", "y", "z", "h1", "h2", "h3", "theta1",
                                                        "theta2", "theta3", "reachable"}));
  // Minh 2020 eq. (4) as the independent check of each leg.
  const double R = 0.16, r = 0.029, l = 0.242;
  for (std::size_t k = 0; k + 1 < ik.table.row_count(); ++k) {
    for (int i = 0; i < 3; ++i) {
      const double phi = 2 * std::numbers::pi * i / 3;
      const double dx = ik.table.at(k, "x") + r * std::cos(phi) - R * std::cos(phi);
      const double dy = ik.table.at(k, "y") + r * std::sin(phi) - R * std::sin(phi);
      const double dz = ik.table.at(k, "z") - ik.table.at(k, kH[i]);
      EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), l, 1e-14);
      EXPECT_LT(dz, 0.0);  // sliders above the platform
    }
  }
  CsvTable sliders = ik.table;
  sliders.rows.pop_back();
  const TableResult fk = compute_fk_table(robot, sliders);
  EXPECT_TRUE(fk.all_rows_ok()) << fk.failures.front().reason;
  for (std::size_t k = 0; k < fk.table.row_count(); ++k) {
    for (const char* name : {"x", "y", "z"}) {
      EXPECT_NEAR(fk.table.at(k, name), poses.at(k, name), 1e-12) << "row " << k + 1 << " " << name;
    }
  }
}

// FkTableOptions::guess (issue #16): the heights of a strongly tilted huang2025
// pose also fit a second, less tilted upright assembly, which the cold start
// reaches; a guess near the pose returns the pose (and warm-starts the next
// row from it), and a failed row restarts from the guess, not the cold start.
TEST(FkTable, GuessPicksTheAssembly) {
  const RobotDescription robot = huang2025();
  CsvTable poses;
  poses.source = "tilted";
  poses.columns = {"z", "alpha", "beta"};
  poses.rows = {{0.25, 1.2, 0.0}};
  const TableResult ik = compute_ik_table(robot, poses);
  ASSERT_TRUE(ik.all_rows_ok());
  CsvTable sliders;
  sliders.source = "sliders";
  sliders.columns = {"h1", "h2", "h3"};
  const std::vector<double> h{ik.table.at(0, "h1"), ik.table.at(0, "h2"), ik.table.at(0, "h3")};
  sliders.rows = {h, {h[0], h[1], 5.0}, h};  // the middle row is out of the stroke: a failure
  const TableResult cold = compute_fk_table(robot, sliders);
  ASSERT_EQ(cold.failures.size(), 1u);
  EXPECT_GT(std::abs(cold.table.at(0, "alpha") - 1.2), 0.1);  // the other assembly
  EXPECT_EQ(cold.table.at(0, "reachable"), 1.0);
  FkTableOptions options;
  options.guess = Vec3<double>(0.24, 1.1, 0.05);
  const TableResult guessed = compute_fk_table(robot, sliders, options);
  ASSERT_EQ(guessed.failures.size(), 1u);
  EXPECT_EQ(guessed.failures[0].row, 2u);
  for (std::size_t r : {0u, 2u}) {  // row 3 restarts from the guess after the failure
    EXPECT_NEAR(guessed.table.at(r, "z"), 0.25, 1e-12);
    EXPECT_NEAR(guessed.table.at(r, "alpha"), 1.2, 1e-12);
    EXPECT_NEAR(guessed.table.at(r, "beta"), 0.0, 1e-12);
  }
  options.guess = Vec3<double>(0.25, std::nan(""), 0);
  EXPECT_THROW((void)compute_fk_table(robot, sliders, options), std::invalid_argument);
  options.guess = Vec3<double>::Zero();
  EXPECT_THROW((void)compute_fk_table(minh2020(), sliders, options), std::invalid_argument);
}

TEST(Workspace, HomeHeightPutsTheLevelPlatformAtMidStroke) {
  const RobotDescription robot = huang2025();
  const double z = home_height_m(robot);
  CsvTable pose;
  pose.source = "home";
  pose.columns = {"z", "alpha", "beta"};
  pose.rows = {{z, 0, 0}};
  const TableResult ik = compute_ik_table(robot, pose);
  const double mid = 0.5 * (robot.prs3.limits.slider_min_m + robot.prs3.limits.slider_max_m);
  for (const char* h : {"h1", "h2", "h3"}) EXPECT_NEAR(ik.table.at(0, h), mid, 1e-15);

  RobotDescription unbounded = robot;
  unbounded.prs3.limits.slider_max_m = INFINITY;
  EXPECT_EQ(home_height_m(unbounded), 0.0);
}

TEST(Workspace, MapIsMirrorSymmetricAndAgreesWithIk) {
  const RobotDescription robot = huang2025();
  WorkspaceScan scan = default_workspace_scan(robot);
  EXPECT_EQ(scan.first.count, 91);
  EXPECT_NEAR(scan.first.value(90), std::numbers::pi / 4, 1e-15);
  // Wider than the default ±45° (all reachable for huang2025) so the map has
  // an edge: rods too short and rod-angle limits beyond about ±50°.
  const double wide = 80 * std::numbers::pi / 180;
  scan.first = {-wide, wide, 31};
  scan.second = {-wide, wide, 31};
  std::size_t calls = 0, last_done = 0;
  const TableResult map = compute_workspace_map(robot, scan, [&](std::size_t done, std::size_t total) {
    EXPECT_GT(done, last_done);
    EXPECT_EQ(total, 31u * 31u);
    last_done = done;
    ++calls;
  });
  EXPECT_EQ(last_done, 31u * 31u);
  EXPECT_GT(calls, 1u);
  const CsvTable& t = map.table;
  EXPECT_EQ(t.columns, (std::vector<std::string>{"z", "alpha", "beta", "reachable", "reason", "rcond",
                                                 "h1", "h2", "h3"}));
  ASSERT_EQ(t.row_count(), 31u * 31u);
  // Centre cell: level platform, reachable and well conditioned.
  const std::size_t centre = 15 * 31 + 15;
  EXPECT_EQ(t.rows[centre][t.column("alpha")], 0.0);
  EXPECT_EQ(t.rows[centre][t.column("beta")], 0.0);
  EXPECT_EQ(t.rows[centre][t.column("reachable")], 1.0);
  EXPECT_GT(t.rows[centre][t.column("rcond")], 0.1);
  // Columns 0°, 120°, 240°: the robot is symmetric under the mirror y → −y,
  // which maps (α, β) to (−α, β).
  std::size_t reachable = 0, unreachable = 0;
  for (int i = 0; i < 31; ++i) {
    for (int j = 0; j < 31; ++j) {
      const auto& cell = t.rows[std::size_t(i) * 31 + j];
      const auto& mirror = t.rows[std::size_t(30 - i) * 31 + j];
      EXPECT_EQ(cell[t.column("reachable")], mirror[t.column("reachable")]) << i << "," << j;
      EXPECT_EQ(cell[t.column("reason")] == 0, cell[t.column("reachable")] == 1);
      (cell[t.column("reachable")] == 1 ? reachable : unreachable)++;
    }
  }
  EXPECT_GT(reachable, 0u);
  EXPECT_GT(unreachable, 0u);
  // The map's sliders are what ik says for the same poses.
  CsvTable poses;
  poses.source = "map poses";
  poses.columns = {"z", "alpha", "beta"};
  for (const auto& row : t.rows) poses.rows.push_back({row[0], row[1], row[2]});
  const TableResult ik = compute_ik_table(robot, poses);
  for (std::size_t k = 0; k < t.row_count(); ++k) {
    EXPECT_EQ(ik.table.at(k, "reachable"), t.rows[k][t.column("reachable")]);
    if (t.rows[k][t.column("reachable")] == 1) {
      EXPECT_EQ(ik.table.at(k, "h2"), t.rows[k][t.column("h2")]);
    }
  }
}

TEST(Workspace, DeltaMapAndBadGrids) {
  const RobotDescription robot = minh2020();
  WorkspaceScan scan = default_workspace_scan(robot);
  scan.first.count = scan.second.count = 21;
  const TableResult map = compute_workspace_map(robot, scan);
  const CsvTable& t = map.table;
  EXPECT_EQ(t.columns[1], "x");
  const std::size_t centre = 10 * 21 + 10;
  EXPECT_EQ(t.rows[centre][t.column("reachable")], 1.0);
  EXPECT_EQ(t.rows[0][t.column("reachable")], 0.0);  // (−l/2, −l/2): beyond the legs
  scan.first.count = 0;
  EXPECT_THROW(compute_workspace_map(robot, scan), std::invalid_argument);
  scan.first.count = 3;
  scan.z_m = NAN;
  EXPECT_THROW(compute_workspace_map(robot, scan), std::invalid_argument);
}

}  // namespace
}  // namespace pkm::io
