// load_robot(save_robot(p)) == p for the shipped robots and an identified-style one.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "pkm/io/robot_file.hpp"
#include "pkm/io/robot_writer.hpp"
#include "identified_robot.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

void expect_same(const prs3::Parameters<double>& a, const prs3::Parameters<double>& b) {
  EXPECT_EQ(a.rotation_chart, b.rotation_chart);
  EXPECT_EQ(a.slider_branch, b.slider_branch);
  EXPECT_EQ(a.base_radius_m, b.base_radius_m);
  EXPECT_EQ(a.platform_radius_m, b.platform_radius_m);
  EXPECT_EQ(a.rod_length_m, b.rod_length_m);
  for (int i = 0; i < 3; ++i) {
    // rad → deg → rad: at most a few ulp.
    EXPECT_NEAR(a.column_azimuth_rad[i], b.column_azimuth_rad[i], 4e-16 * 7);
    EXPECT_NEAR(a.platform_joint_azimuth_rad[i], b.platform_joint_azimuth_rad[i], 4e-16 * 7);
  }
  EXPECT_EQ(a.gravity_W, b.gravity_W);
  EXPECT_EQ(a.platform.mass_kg, b.platform.mass_kg);
  EXPECT_EQ(a.platform.com_B_m, b.platform.com_B_m);
  EXPECT_EQ(a.platform.inertia_com_B, b.platform.inertia_com_B);
  EXPECT_EQ(a.payload.mass_kg, b.payload.mass_kg);
  EXPECT_EQ(a.payload.inertia_com_B, b.payload.inertia_com_B);
  EXPECT_EQ(a.rod.mass_kg, b.rod.mass_kg);
  EXPECT_EQ(a.rod.com_from_slider_m, b.rod.com_from_slider_m);
  EXPECT_EQ(a.rod.inertia_com_L, b.rod.inertia_com_L);
  EXPECT_EQ(a.slider_mass_kg, b.slider_mass_kg);
  EXPECT_EQ(a.actuator.screw_lead_m, b.actuator.screw_lead_m);
  EXPECT_EQ(a.actuator.efficiency, b.actuator.efficiency);
  EXPECT_EQ(a.actuator.rotor_inertia_kgm2, b.actuator.rotor_inertia_kgm2);
  EXPECT_EQ(a.actuator.rated_torque_Nm, b.actuator.rated_torque_Nm);
  EXPECT_EQ(a.limits.slider_min_m, b.limits.slider_min_m);
  EXPECT_EQ(a.limits.slider_max_m, b.limits.slider_max_m);
  EXPECT_NEAR(a.limits.rod_angle_max_rad, b.limits.rod_angle_max_rad, 1e-15);
  EXPECT_EQ(a.limits.force_max_N, b.limits.force_max_N);
  const JointFriction<double>* fa[] = {&a.friction.prismatic, &a.friction.revolute, &a.friction.spherical};
  const JointFriction<double>* fb[] = {&b.friction.prismatic, &b.friction.revolute, &b.friction.spherical};
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(fa[j]->law, fb[j]->law);
    EXPECT_EQ(fa[j]->mu, fb[j]->mu);
    EXPECT_EQ(fa[j]->coulomb_N, fb[j]->coulomb_N);
    EXPECT_EQ(fa[j]->viscous_Ns_per_m, fb[j]->viscous_Ns_per_m);
    EXPECT_EQ(fa[j]->mu_static, fb[j]->mu_static);
    EXPECT_EQ(fa[j]->stribeck_velocity_m_s, fb[j]->stribeck_velocity_m_s);
    EXPECT_EQ(fa[j]->radius_m, fb[j]->radius_m);
    EXPECT_EQ(fa[j]->smooth, fb[j]->smooth);
    EXPECT_EQ(fa[j]->smoothing_velocity_m_s, fb[j]->smoothing_velocity_m_s);
  }
}

TEST(RobotWriter, LoadOfSaveIsIdentity) {
  for (const char* name : {"huang2025", "chen2021", "wang2016"}) {
    const prs3::Parameters<double> p = load_robot(pkm::test::source_path(std::string("config/robots/") + name + ".yaml")).prs3;
    SCOPED_TRACE(name);
    expect_same(p, load_robot_from_string(robot_yaml(p, "round trip"), "saved.yaml").prs3);
  }
  prs3::Parameters<double> p = pkm::test::identified_style_robot("huang2025");
  p.platform.mass_kg = 4.1234567890123456;  // full precision survives
  const std::string path = ::testing::TempDir() + "identified_robot.yaml";
  save_robot(p, path, "identified\nsecond line");
  expect_same(p, load_robot(path).prs3);
  std::remove(path.c_str());
  EXPECT_THROW(save_robot(p, "/nonexistent-dir/x.yaml"), std::runtime_error);
}

// save_robot writes only what load_robot loads: a negative rotor inertia (what
// `pkm identify` once wrote, -3.3e-09) is refused with the loader's key and
// reason naming the target path; an earlier file there is left as it was and
// no temporary is left beside it.
TEST(RobotWriter, WritesOnlyWhatLoads) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "robot_writer_refuses";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "identified.yaml").string();
  const prs3::Parameters<double> valid = pkm::test::identified_style_robot("huang2025");
  save_robot(valid, path, "earlier");
  const std::string earlier = robot_yaml(valid, "earlier");
  prs3::Parameters<double> p = valid;
  p.actuator.rotor_inertia_kgm2 = -3.3e-09;
  try {
    save_robot(p, path, "invalid");
    FAIL() << "a robot file the loader rejects was written";
  } catch (const RobotFileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "actuator.rotor_inertia");
    EXPECT_NE(std::string(e.what()).find("must be ≥ 0"), std::string::npos) << e.what();
  }
  std::ifstream in(path);
  const std::string kept{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(kept, earlier);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "identified.yaml");
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pkm::io
