// Tests for include/pkm/io/urdf.hpp: write → read round trips every
// geometric and inertial parameter (shipped robots and seeded random ones),
// the written zero configuration is the assembled home pose (checked with
// urdfdom's own transforms against the inverse kinematics), the URDF route
// loads to the same parameters as the parametric file, and malformed URDFs
// are rejected naming the element.
#include "pkm/io/urdf.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "test_data.hpp"
#include "urdf_xml_check.hpp"  // src/io: the nesting scan is tested directly

namespace pkm::io {
namespace {

constexpr double kTol = 1e-12;

void expect_same(const prs3::Parameters<double>& a, const prs3::Parameters<double>& b) {
  EXPECT_EQ(a.rotation_chart, b.rotation_chart);
  EXPECT_EQ(a.slider_branch, b.slider_branch);
  EXPECT_NEAR(a.base_radius_m, b.base_radius_m, kTol);
  EXPECT_NEAR(a.platform_radius_m, b.platform_radius_m, kTol);
  EXPECT_NEAR(a.rod_length_m, b.rod_length_m, kTol);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.column_azimuth_rad[i], b.column_azimuth_rad[i], kTol) << "column " << i;
    EXPECT_NEAR(a.platform_joint_azimuth_rad[i], b.platform_joint_azimuth_rad[i], kTol) << "joint " << i;
  }
  EXPECT_LE((a.gravity_W - b.gravity_W).cwiseAbs().maxCoeff(), kTol);
  EXPECT_NEAR(a.platform.mass_kg, b.platform.mass_kg, kTol);
  EXPECT_LE((a.platform.com_B_m - b.platform.com_B_m).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LE((a.platform.inertia_com_B - b.platform.inertia_com_B).cwiseAbs().maxCoeff(), kTol)
      << a.platform.inertia_com_B << "\n vs\n" << b.platform.inertia_com_B;
  EXPECT_NEAR(a.payload.mass_kg, b.payload.mass_kg, kTol);
  EXPECT_LE((a.payload.com_B_m - b.payload.com_B_m).cwiseAbs().maxCoeff(), kTol);
  EXPECT_LE((a.payload.inertia_com_B - b.payload.inertia_com_B).cwiseAbs().maxCoeff(), kTol);
  EXPECT_NEAR(a.rod.mass_kg, b.rod.mass_kg, kTol);
  EXPECT_NEAR(a.rod.com_from_slider_m, b.rod.com_from_slider_m, kTol);
  EXPECT_LE((a.rod.inertia_com_L - b.rod.inertia_com_L).cwiseAbs().maxCoeff(), kTol)
      << a.rod.inertia_com_L << "\n vs\n" << b.rod.inertia_com_L;
  EXPECT_NEAR(a.slider_mass_kg, b.slider_mass_kg, kTol);
  EXPECT_EQ(a.actuator.screw_lead_m, b.actuator.screw_lead_m);
  EXPECT_EQ(a.actuator.efficiency, b.actuator.efficiency);
  EXPECT_EQ(a.actuator.rotor_inertia_kgm2, b.actuator.rotor_inertia_kgm2);
  EXPECT_EQ(a.actuator.rated_torque_Nm, b.actuator.rated_torque_Nm);
  EXPECT_EQ(a.actuator.encoder_counts_per_rev, b.actuator.encoder_counts_per_rev);
  EXPECT_EQ(a.limits.slider_min_m, b.limits.slider_min_m);
  EXPECT_EQ(a.limits.slider_max_m, b.limits.slider_max_m);
  EXPECT_EQ(a.limits.rod_angle_max_rad, b.limits.rod_angle_max_rad);
  EXPECT_EQ(a.limits.force_max_N, b.limits.force_max_N);
}

/// Reads into default parameters with only the URDF-less keys copied over.
prs3::Parameters<double> round_trip(const prs3::Parameters<double>& p) {
  const std::string text = write_prs3_urdf(p, "test");
  prs3::Parameters<double> q;
  q.rotation_chart = p.rotation_chart;
  q.gravity_W = p.gravity_W;
  q.actuator = p.actuator;
  q.limits = p.limits;
  read_prs3_urdf(text, "test.urdf", q);
  return q;
}

TEST(Urdf, ShippedPrs3RobotsRoundTrip) {
  for (const char* name : {"huang2025", "wang2016", "chen2021", "huang2025-urdf"}) {
    SCOPED_TRACE(name);
    const RobotDescription robot = load_robot(test::source_path(std::string("config/robots/") + name + ".yaml"));
    ASSERT_EQ(robot.mechanism, Mechanism::kPrs3);
    expect_same(robot.prs3, round_trip(robot.prs3));
  }
}

Mat3<double> random_inertia(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-1, 1);
  // Principal moments satisfying the triangle inequality, rotated arbitrarily.
  const Vec3<double> m(scale * (1 + 0.3 * u(rng)), scale * (1 + 0.3 * u(rng)), scale * (1 + 0.3 * u(rng)));
  const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
  return q.toRotationMatrix() * m.asDiagonal() * q.toRotationMatrix().transpose();
}

TEST(Urdf, RandomParametersRoundTrip) {
  std::mt19937 rng(20250101);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    SCOPED_TRACE(trial);
    prs3::Parameters<double> p;
    p.rotation_chart = trial % 2 ? RotationChart::kXyz : RotationChart::kZyx;
    p.slider_branch = trial % 3 ? prs3::SliderBranch::kAbove : prs3::SliderBranch::kBelow;
    p.base_radius_m = 0.1 + 0.5 * u(rng);
    p.platform_radius_m = 0.05 + 0.3 * u(rng);
    p.rod_length_m = std::abs(p.base_radius_m - p.platform_radius_m) + 0.05 + 0.5 * u(rng);
    const double phi0 = 2 * std::numbers::pi * u(rng);
    for (int i = 0; i < 3; ++i) {
      p.column_azimuth_rad[i] = std::fmod(phi0 + i * (2 * std::numbers::pi / 3) + 0.2 * (u(rng) - 0.5),
                                          2 * std::numbers::pi);
      p.platform_joint_azimuth_rad[i] =
          std::fmod(p.column_azimuth_rad[i] + 0.1 * (u(rng) - 0.5) + 2 * std::numbers::pi, 2 * std::numbers::pi);
    }
    p.platform.mass_kg = 1 + 10 * u(rng);
    p.platform.com_B_m = Vec3<double>(0.01 * u(rng), -0.02 * u(rng), 0.03 * u(rng));
    p.platform.inertia_com_B = random_inertia(rng, 0.05);
    if (trial % 4 != 0) {
      p.payload.mass_kg = 5 * u(rng);
      p.payload.com_B_m = Vec3<double>(0.0, 0.01 * u(rng), 0.1 * u(rng));
      p.payload.inertia_com_B = random_inertia(rng, 0.2);
    }
    p.rod.mass_kg = u(rng);
    p.rod.com_from_slider_m = p.rod_length_m * u(rng);
    p.rod.inertia_com_L = random_inertia(rng, 0.003);
    p.slider_mass_kg = u(rng);
    const prs3::Parameters<double> q = round_trip(p);
    expect_same(p, q);
  }
}

TEST(Urdf, ReadLeavesTheNonUrdfKeysAsGiven) {
  const RobotDescription robot = load_robot(test::source_path("config/robots/huang2025.yaml"));
  prs3::Parameters<double> q;
  q.rotation_chart = RotationChart::kXyz;
  q.actuator.screw_lead_m = 0.123;
  q.limits.force_max_N = 7;
  read_prs3_urdf(write_prs3_urdf(robot.prs3, "huang2025"), "x.urdf", q);
  EXPECT_EQ(q.rotation_chart, RotationChart::kXyz);
  EXPECT_EQ(q.actuator.screw_lead_m, 0.123);
  EXPECT_EQ(q.limits.force_max_N, 7.0);
  EXPECT_EQ(q.rod_length_m, robot.prs3.rod_length_m);
}

Eigen::Isometry3d to_pose(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  t.translation() << p.position.x, p.position.y, p.position.z;
  return t;
}

/// World pose of a link at the zero configuration, by urdfdom's own tree.
Eigen::Isometry3d world_pose(const urdf::ModelInterface& model, const std::string& name) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (auto l = model.getLink(name); l && l->parent_joint; l = l->getParent()) {
    T = to_pose(l->parent_joint->parent_to_joint_origin_transform) * T;
  }
  return T;
}

TEST(Urdf, ZeroConfigurationIsTheAssembledHomePose) {
  for (const char* name : {"huang2025", "wang2016", "chen2021"}) {
    SCOPED_TRACE(name);
    const prs3::Parameters<double> p = load_robot(test::source_path(std::string("config/robots/") + name + ".yaml")).prs3;
    const auto model = urdf::parseURDF(write_prs3_urdf(p, name));
    ASSERT_TRUE(model);
    // Independent: the inverse kinematics at the home pose z = −s √(l² − (R − r)²).
    const double s = p.slider_branch == prs3::SliderBranch::kAbove ? 1 : -1;
    const double gap = p.base_radius_m - p.platform_radius_m;
    const double z_home = -s * std::sqrt(p.rod_length_m * p.rod_length_m - gap * gap);
    const prs3::Model<double> m(p);
    prs3::Configuration<double> config;
    ASSERT_EQ(prs3::compute_inverse_kinematics(m, Vec3<double>(z_home, 0, 0), config), KinematicsStatus::kOk);
    const Eigen::Isometry3d T_W_platform = world_pose(*model, "platform");
    EXPECT_LE((T_W_platform.translation() - config.p_WP).norm(), kTol);
    EXPECT_LE((T_W_platform.linear() - config.R_WP).cwiseAbs().maxCoeff(), kTol);
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      EXPECT_NEAR(config.h_m[i], 0.0, kTol) << "leg " << n;
      EXPECT_LE((world_pose(*model, "rod_" + n).translation() - config.p_WA[i]).norm(), kTol);
      // Loop closure: each rod tip meets its platform joint.
      EXPECT_LE((world_pose(*model, "rod_" + n + "_tip").translation() - config.p_WB[i]).norm(), kTol)
          << "leg " << n;
      EXPECT_LE((T_W_platform * m.platform_joint(i) - config.p_WB[i]).norm(), kTol);
    }
  }
}

TEST(Urdf, ShippedUrdfRouteLoadsTheSameParameters) {
  const RobotDescription parametric = load_robot(test::source_path("config/robots/huang2025.yaml"));
  const RobotDescription via_urdf = load_robot(test::source_path("config/robots/huang2025-urdf.yaml"));
  EXPECT_FALSE(via_urdf.urdf_path.empty());
  EXPECT_NE(via_urdf.urdf_path.find("huang2025.urdf"), std::string::npos);
  expect_same(parametric.prs3, via_urdf.prs3);
  EXPECT_EQ(parametric.prs3.limits.min_jacobian_rcond, via_urdf.prs3.limits.min_jacobian_rcond);
}

TEST(Urdf, ShippedUrdfIsWhatTheWriterProduces) {
  std::ifstream in(test::source_path("config/robots/huang2025.urdf"));
  ASSERT_TRUE(in);
  std::stringstream text;
  text << in.rdbuf();
  const RobotDescription robot = load_robot(test::source_path("config/robots/huang2025.yaml"));
  EXPECT_EQ(text.str(), write_prs3_urdf(robot.prs3, "huang2025"));
}

std::string huang_urdf_for_shapes() {
  return write_prs3_urdf(load_robot(test::source_path("config/robots/huang2025.yaml")).prs3, "huang2025");
}

TEST(Urdf, EveryMovingLinkHasMassAndInertiaMuJoCoAccepts) {
  // MuJoCo: "mass and inertia of moving bodies must be larger than mjMINVAL"
  // (1e-15); the fixed links are merged into their parents first.
  for (const char* name : {"huang2025", "wang2016", "chen2021", "huang2025-actual"}) {
    SCOPED_TRACE(name);
    const prs3::Parameters<double> p = load_robot(test::source_path(std::string("config/robots/") + name + ".yaml")).prs3;
    const auto model = urdf::parseURDF(write_prs3_urdf(p, name));
    ASSERT_TRUE(model);
    std::vector<urdf::LinkSharedPtr> links;
    model->getLinks(links);
    int moving = 0;
    for (const auto& link : links) {
      if (!link->parent_joint || link->parent_joint->type == urdf::Joint::FIXED) continue;
      SCOPED_TRACE(link->name);
      ++moving;
      ASSERT_TRUE(link->inertial);
      EXPECT_GT(link->inertial->mass, 1e-15);
      EXPECT_GT(link->inertial->ixx + link->inertial->iyy + link->inertial->izz, 1e-15);
      const bool dummy = link->name.starts_with("rod_1_sphere_");
      if (dummy) {
        EXPECT_EQ(link->inertial->mass, kUrdfNegligibleMassKg);
        EXPECT_EQ(link->inertial->ixx, kUrdfNegligibleInertiaKgm2);
      }
    }
    EXPECT_EQ(moving, 9);  // three sliders, three rods, three dummy links
  }
}

TEST(Urdf, JointLimitsAreNonZeroAndTheRobots) {
  for (const char* name : {"huang2025", "wang2016", "chen2021"}) {
    SCOPED_TRACE(name);
    const prs3::Parameters<double> p = load_robot(test::source_path(std::string("config/robots/") + name + ".yaml")).prs3;
    const auto model = urdf::parseURDF(write_prs3_urdf(p, name));
    ASSERT_TRUE(model);
    // Independent of the writer's fallbacks: the rated screw force by hand.
    const double force = std::isfinite(p.limits.force_max_N)
                             ? p.limits.force_max_N
                             : 2 * std::numbers::pi * p.actuator.efficiency * p.actuator.rated_torque_Nm /
                                   p.actuator.screw_lead_m;
    const double s = p.slider_branch == prs3::SliderBranch::kAbove ? 1 : -1;
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      const auto slider = model->getJoint("slider_" + n + "_joint");
      ASSERT_TRUE(slider && slider->limits);
      EXPECT_EQ(slider->limits->lower, p.limits.slider_min_m);
      EXPECT_EQ(slider->limits->upper, p.limits.slider_max_m);
      EXPECT_NEAR(slider->limits->effort, force, 1e-9 * force);
      EXPECT_EQ(slider->limits->velocity, kUrdfDefaultSliderSpeedMps);  // no shipped robot sets a speed limit
      const auto rod = model->getJoint("rod_" + n + "_joint");
      ASSERT_TRUE(rod && rod->limits);
      EXPECT_GT(rod->limits->effort, 0);
      EXPECT_GT(rod->limits->velocity, 0);
      // At either end of its range the rod leans ±rod_angle_max from its column,
      // measured as compute_rod_angles does: θ = atan2(−u·d, −s d_z).
      const Eigen::Isometry3d T_W_rod = world_pose(*model, "rod_" + n);
      const Vec3<double> u(std::cos(p.column_azimuth_rad[i]), std::sin(p.column_azimuth_rad[i]), 0);
      for (const double q : {rod->limits->lower, rod->limits->upper}) {
        const Vec3<double> d = T_W_rod.linear() * Eigen::AngleAxisd(q, Vec3<double>::UnitY()) * Vec3<double>::UnitX();
        const double angle = std::atan2(-u.dot(d), -s * d.z());
        EXPECT_NEAR(std::abs(angle), p.limits.rod_angle_max_rad, 1e-12) << "leg " << n << " q " << q;
      }
      for (const char* axis : {"x", "y", "z"}) {
        if (i > 0) break;
        const auto sphere = model->getJoint(std::string("rod_1_sphere_") + axis + "_joint");
        ASSERT_TRUE(sphere && sphere->limits);
        EXPECT_GT(sphere->limits->effort, 0);
        EXPECT_GT(sphere->limits->velocity, 0);
      }
    }
  }
}

TEST(Urdf, EveryBodyHasAVisualAndACollisionShape) {
  const auto model = urdf::parseURDF(huang_urdf_for_shapes());
  ASSERT_TRUE(model);
  for (const char* name : {"base", "slider_1", "slider_2", "slider_3", "rod_1", "rod_2", "rod_3", "platform"}) {
    SCOPED_TRACE(name);
    const auto link = model->getLink(name);
    ASSERT_TRUE(link);
    EXPECT_FALSE(link->visual_array.empty());
    EXPECT_EQ(link->visual_array.size(), link->collision_array.size());
  }
  EXPECT_EQ(model->getLink("base")->visual_array.size(), 3u);  // the columns
}

// ---------------------------------------------------------------------------
// Malformed URDFs

std::string huang_urdf() {
  return write_prs3_urdf(load_robot(test::source_path("config/robots/huang2025.yaml")).prs3, "huang2025");
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

void expect_urdf_error(const std::string& text, const std::string& element, const std::string& fragment) {
  prs3::Parameters<double> p;
  const prs3::Parameters<double> before = p;
  try {
    read_prs3_urdf(text, "bad.urdf", p);
    ADD_FAILURE() << "no error for " << element;
  } catch (const RobotFileError& e) {
    EXPECT_EQ(e.file(), "bad.urdf");
    EXPECT_EQ(e.key(), element);
    EXPECT_NE(e.reason().find(fragment), std::string::npos) << e.reason();
    EXPECT_NE(std::string(e.what()).find("bad.urdf"), std::string::npos);
  }
  EXPECT_EQ(p.rod_length_m, before.rod_length_m);  // untouched on error
}

TEST(Urdf, AllThreeLegsClosedByLoopJointsAlsoRead) {
  // The platform on a floating joint from the base, leg 1 closed like legs 2 and 3.
  const prs3::Parameters<double> p = load_robot(test::source_path("config/robots/wang2016.yaml")).prs3;
  std::string text = write_prs3_urdf(p, "wang2016");
  text = replace(text, "<joint name=\"platform_joint\" type=\"fixed\">\n    <parent link=\"rod_1_sphere_z\"/>",
                 "<joint name=\"platform_joint\" type=\"floating\">\n    <parent link=\"base\"/>");
  const double psi = p.platform_joint_azimuth_rad[0], r = p.platform_radius_m;
  std::ostringstream loop;
  loop.precision(17);
  loop << "  <loop_joint name=\"leg_1_sphere\" type=\"spherical\">\n    <link1 link=\"rod_1\" xyz=\""
       << p.rod_length_m << " 0 0\"/>\n    <link2 link=\"platform\" xyz=\"" << r * std::cos(psi) << " "
       << r * std::sin(psi) << " 0\"/>\n  </loop_joint>\n</robot>";
  text = replace(text, "</robot>", loop.str());
  prs3::Parameters<double> q;
  q.rotation_chart = p.rotation_chart;
  q.actuator = p.actuator;
  q.limits = p.limits;
  read_prs3_urdf(text, "floating.urdf", q);
  expect_same(p, q);
}

TEST(UrdfErrors, LinkWithTwoParents) {
  // Close leg 2 in the tree as well: urdfdom alone would silently keep one parent.
  const std::string text = replace(huang_urdf(), "</robot>", R"(  <joint name="second_parent" type="fixed">
    <parent link="rod_2_tip"/>
    <child link="platform"/>
  </joint>
</robot>)");
  expect_urdf_error(text, "link 'platform'", "has two parent joints, 'platform_joint' and 'second_parent'");
}

TEST(UrdfErrors, XmlSyntax) {
  expect_urdf_error(replace(huang_urdf(), "</robot>", "</robbot>"), "xml", "XML error");
}

// fuzz_urdf found a heap over-read (ASan, in TinyXML 2.6.2 under both readers):
// TiXmlBase::GetChar steps over a UTF-8 lead byte's whole length without
// looking for the end, so a text ending in a cut multi-byte character was
// parsed on past its terminator. Made visible without ASan: bytes left in the
// string's buffer past its end form a valid document there, which the reader
// took (and failed later, on a missing link 'platform') instead of reporting
// the cut XML.
TEST(UrdfErrors, CutUtf8CharacterAtTheEndIsAnXmlErrorNotAReadPastTheEnd) {
  const std::string shown = "<?xml version=\"1.0\"?><robot name=\"r\"><link name=\"\xE1";  // declaration: UTF-8
  const std::string hidden = "\"/></robot>";
  std::string text(256, '\0');
  text.replace(0, shown.size(), shown);
  text.replace(shown.size() + 2, hidden.size(), hidden);  // where the 3-byte step past the end lands
  text.resize(shown.size());                              // the hidden bytes stay in the buffer
  ASSERT_EQ(text, shown);
  ASSERT_EQ(text.data()[shown.size() + 2], '"');
  expect_urdf_error(text, "xml", "XML error");
}

// fuzz_urdf found a joint whose parent is its child (minimised below): urdfdom
// found no root and leaked the links it had built, which held each other
// (LeakSanitizer). Joints that form a loop are refused before urdfdom sees them.
TEST(UrdfErrors, JointsThatFormALoop) {
  expect_urdf_error("<robot name=\"r\"><link name=\"a\"/><joint name=\"j\" type=\"continuous\"><parent "
                    "link=\"a\"/><child link=\"a\"/></joint></robot>",
                    "link 'a'", "is its own ancestor");
  // A loop of two links beside the real tree: x → y → x.
  const std::string loop = replace(huang_urdf(), "</robot>", R"(  <link name="x"/>
  <link name="y"/>
  <joint name="to_y" type="fixed"><parent link="x"/><child link="y"/></joint>
  <joint name="to_x" type="fixed"><parent link="y"/><child link="x"/></joint>
</robot>)");
  expect_urdf_error(loop, "link 'x'", "is its own ancestor");
}

TEST(UrdfErrors, LoopJointNotSpherical) {
  expect_urdf_error(replace(huang_urdf(), "name=\"leg_3_sphere\" type=\"spherical\"", "name=\"leg_3_sphere\" type=\"revolute\""),
                    "loop_joint 'leg_3_sphere'", "type must be \"spherical\"");
}

TEST(UrdfErrors, LegNotClosed) {
  std::string text = huang_urdf();
  const auto begin = text.find("  <loop_joint name=\"leg_3_sphere\"");
  const auto end = text.find("</loop_joint>", begin) + std::string("</loop_joint>\n").size();
  text.erase(begin, end - begin);
  expect_urdf_error(text, "leg 3", "is not closed");
}

TEST(UrdfErrors, MissingTransmission) {
  std::string text = huang_urdf();
  const auto begin = text.find("  <transmission name=\"slider_2_transmission\">");
  const auto end = text.find("</transmission>", begin) + std::string("</transmission>\n").size();
  text.erase(begin, end - begin);
  expect_urdf_error(text, "joint 'slider_2_joint'", "no <transmission>");
}

TEST(UrdfErrors, TransmissionOnAPassiveJoint) {
  expect_urdf_error(replace(huang_urdf(), "<joint name=\"slider_2_joint\">\n      <hardwareInterface>",
                            "<joint name=\"rod_2_joint\">\n      <hardwareInterface>"),
                    "transmission for joint 'rod_2_joint'", "only the three slider");
}

TEST(UrdfErrors, HingeAxisNotTangential) {
  std::string text = huang_urdf();
  const auto at = text.find("<joint name=\"rod_2_joint\"");
  text.replace(text.find("<axis xyz=\"0 1 0\"/>", at), 19, "<axis xyz=\"1 0 0\"/>");
  expect_urdf_error(text, "joint 'rod_2_joint'", "axis must be the hinge axis");
}

TEST(UrdfErrors, MassOnACutLink) {
  expect_urdf_error(replace(huang_urdf(), "<link name=\"rod_3_tip\"/>",
                            "<link name=\"rod_3_tip\"><inertial><mass value=\"0.1\"/>"
                            "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>"),
                    "link 'rod_3_tip'", "has mass 0.1 kg");
}

TEST(UrdfErrors, InertiaOnACutLink) {
  // A mass within the negligible one but a real inertia is still refused.
  expect_urdf_error(replace(huang_urdf(), "<link name=\"rod_3_tip\"/>",
                            "<link name=\"rod_3_tip\"><inertial><mass value=\"1e-10\"/>"
                            "<inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>"),
                    "link 'rod_3_tip'", "has inertia 0.001 kg m²");
  // Twice the negligible mass is refused too.
  expect_urdf_error(replace(huang_urdf(), "<mass value=\"1e-09\"/>", "<mass value=\"2e-09\"/>"),
                    "link 'rod_1_sphere_x'", "has mass 2e-09 kg");
}

TEST(UrdfErrors, LegsThatDiffer) {
  std::string text = huang_urdf();
  const auto at = text.find("<link name=\"slider_3\">");
  text.replace(text.find("<mass value=\"0.646\"/>", at), 21, "<mass value=\"0.700\"/>");
  expect_urdf_error(text, "leg 3", "slider mass 0.7 differs from leg 1's 0.646");
}

TEST(UrdfErrors, MissingLink) {
  std::string text = huang_urdf();
  text = replace(text, "<link name=\"slider_2\">", "<link name=\"carriage_2\">");
  text = replace(text, "<child link=\"slider_2\"/>", "<child link=\"carriage_2\"/>");
  text = replace(text, "<parent link=\"slider_2\"/>", "<parent link=\"carriage_2\"/>");
  expect_urdf_error(text, "link 'slider_2'", "missing");
}

// Issue #18, defect 6: urdfdom reads an unparsable number as 0 (mass "heavy"
// gave a massless slider and wrong forces; iyy="big" zeroed a rod inertia).
TEST(UrdfErrors, UnparsableMassIsAnErrorNotZero) {
  const std::string text = huang_urdf();
  expect_urdf_error(replace(text, "<mass value=\"0.646\"/>", "<mass value=\"heavy\"/>"), "link 'slider_1' <mass>",
                    "value=\"heavy\" is not a finite number");
  expect_urdf_error(replace(text, "<mass value=\"0.646\"/>", "<mass value=\"inf\"/>"), "link 'slider_1' <mass>",
                    "value=\"inf\" is not a finite number");
  expect_urdf_error(replace(text, "<mass value=\"0.646\"/>", "<mass value=\"0.6.4\"/>"), "link 'slider_1' <mass>",
                    "is not a finite number");
}

TEST(UrdfErrors, UnparsableInertiaAndVectorsAreErrors) {
  const std::string text = huang_urdf();
  expect_urdf_error(replace(text, "iyy=\"0.004295\"", "iyy=\"big\""), "link 'rod_1' <inertia>",
                    "iyy=\"big\" is not a finite number");
  // Two numbers where three are needed.
  expect_urdf_error(replace(text, "<origin xyz=\"0.31 0 0\"", "<origin xyz=\"0.31 0\""),
                    "joint 'slider_1_joint' <origin>", "xyz=\"0.31 0\" is not 3 finite numbers");
  expect_urdf_error(replace(text, "<origin xyz=\"0.31 0 0\"", "<origin xyz=\"0.31 0 nan\""),
                    "joint 'slider_1_joint' <origin>", "is not 3 finite numbers");
}

TEST(UrdfErrors, ControlCharactersInAValueAreNotEchoed) {
  const std::string text = replace(huang_urdf(), "<mass value=\"0.646\"/>", "<mass value=\"\x1b[31mred\"/>");
  prs3::Parameters<double> p;
  try {
    read_prs3_urdf(text, "bad.urdf", p);
    ADD_FAILURE() << "no error";
  } catch (const RobotFileError& e) {
    EXPECT_EQ(std::string(e.what()).find('\x1b'), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\\x1B[31mred"), std::string::npos) << e.what();
  }
}

// Issue #18, defect 5: 50 000 nested elements overflowed TinyXML's recursive
// parser (a segfault); the nesting is checked before it parses.
TEST(UrdfErrors, DeepNestingIsRefusedBeforeParsing) {
  std::string deep = "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n";
  for (int i = 0; i < 50000; ++i) deep += "<a>";
  for (int i = 0; i < 50000; ++i) deep += "</a>";
  deep += "\n</robot>\n";
  expect_urdf_error(deep, "xml", "nested deeper than 64 levels");
  // Behind a processing instruction TinyXML ends at its first '>' (review finding).
  std::string hidden = "<?xml version=\"1.0\"?>\n<robot name=\"deep\"><?x>";
  for (int i = 0; i < 50000; ++i) hidden += "<a>";
  hidden += "?>";
  expect_urdf_error(hidden, "xml", "nested deeper than 64 levels");
}

TEST(UrdfXmlCheck, NestingScanSkipsCommentsQuotesAndSelfClosingTags) {
  using pkm::io::detail::find_excess_nesting;
  EXPECT_EQ(find_excess_nesting("<a><b/><c x=\"<d>\"></c><!-- <e><f><g> --></a>", 2), std::nullopt);
  EXPECT_EQ(find_excess_nesting("<a><b><c/></b></a>", 2), std::nullopt);
  EXPECT_EQ(find_excess_nesting("<a>\n<b>\n<c>\n</c></b></a>", 2), std::optional<int>(3));
  EXPECT_EQ(find_excess_nesting("<a><![CDATA[<b><c><d>]]></a>", 1), std::nullopt);
  // TinyXML ends "<?…" and "<!…" at the first '>' and parses what follows:
  // so does the scan (found in review: skipping "<?x>" to "?>" hid a nest).
  std::string nest;
  for (int i = 0; i < 100; ++i) nest += "<a>";
  EXPECT_NE(find_excess_nesting("<robot><?x>" + nest + "?>", 64), std::nullopt);
  EXPECT_NE(find_excess_nesting("<robot><?>" + nest, 64), std::nullopt);
  EXPECT_NE(find_excess_nesting("<!DOCTYPE r [<!ENTITY e \"x\">]><robot>" + nest, 64), std::nullopt);
  // The shipped URDF is far from the limit.
  EXPECT_EQ(find_excess_nesting(huang_urdf(), 8), std::nullopt);
}

}  // namespace
}  // namespace pkm::io
