// Tests for include/pkm/io/mjcf.hpp: the written MJCF, parsed as XML (TinyXML)
// and its body tree composed here, has the contract's names (the sliders the
// only slide joints, in leg order), its zero configuration is the assembled
// home pose (against the inverse kinematics), and the inertia, rotor armature,
// gravity and motor limits are the robot's. Loading it in MuJoCo itself is
// test/interop/mjcf_mujoco.py (label interop).
#include "pkm/io/mjcf.hpp"

#include <gtest/gtest.h>
#include <tinyxml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "pkm/io/robot_file.hpp"
#include "pkm/io/urdf.hpp"  // kUrdfNegligibleInertiaKgm2: the MJCF lifts a rod's axial moment as the URDF does
#include "pkm/prs3/inverse_kinematics.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

constexpr double kTol = 1e-12;

std::vector<double> numbers(const char* text) {
  std::vector<double> out;
  std::istringstream in(text ? text : "");
  for (double v; in >> v;) out.push_back(v);
  return out;
}

Vec3<double> vec(const TiXmlElement* e, const char* attribute) {
  const std::vector<double> v = numbers(e->Attribute(attribute));
  return v.size() == 3 ? Vec3<double>(v[0], v[1], v[2]) : Vec3<double>::Zero();
}

/// Each body's and site's world pose at the zero configuration, and the
/// joints in document order (name → type, world position, element).
struct Tree {
  std::map<std::string, Eigen::Isometry3d> body, site;
  std::vector<std::pair<std::string, std::string>> joints;
  std::map<std::string, Vec3<double>> joint_at;
  std::map<std::string, const TiXmlElement*> joint, inertial;
};

void walk(const TiXmlElement* body, const Eigen::Isometry3d& T_W_parent, Tree& tree) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = vec(body, "pos");
  if (body->Attribute("quat")) {
    const std::vector<double> q = numbers(body->Attribute("quat"));
    T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  }
  const Eigen::Isometry3d T_W = T_W_parent * T;
  const std::string name = body->Attribute("name") ? body->Attribute("name") : "";
  tree.body[name] = T_W;
  for (const TiXmlElement* e = body->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Value();
    if (tag == "joint") {
      tree.joints.emplace_back(e->Attribute("name"), e->Attribute("type"));
      tree.joint_at[e->Attribute("name")] = T_W * vec(e, "pos");
      tree.joint[e->Attribute("name")] = e;
    } else if (tag == "site") {
      Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
      S.translation() = vec(e, "pos");
      tree.site[e->Attribute("name")] = T_W * S;
    } else if (tag == "inertial") {
      tree.inertial[name] = e;
    } else if (tag == "body") {
      walk(e, T_W, tree);
    }
  }
}

struct Parsed {
  TiXmlDocument doc;
  Tree tree;
  const TiXmlElement* root{nullptr};
};

void parse(const std::string& text, Parsed& out) {
  out.doc.Parse(text.c_str());
  ASSERT_FALSE(out.doc.Error()) << out.doc.ErrorDesc();
  out.root = out.doc.RootElement();
  ASSERT_STREQ(out.root->Value(), "mujoco");
  const TiXmlElement* world = out.root->FirstChildElement("worldbody");
  ASSERT_TRUE(world);
  for (const TiXmlElement* b = world->FirstChildElement("body"); b; b = b->NextSiblingElement("body"))
    walk(b, Eigen::Isometry3d::Identity(), out.tree);
}

prs3::Parameters<double> shipped(const std::string& name) {
  return load_robot(test::source_path("config/robots/" + name + ".yaml")).prs3;
}

TEST(Mjcf, NamesAsTheContractSays) {
  Parsed m;
  parse(write_prs3_mjcf(shipped("huang2025"), "huang2025"), m);
  ASSERT_TRUE(m.tree.body.count("platform"));
  std::vector<std::string> slides, others;
  for (const auto& [name, type] : m.tree.joints) (type == "slide" ? slides : others).push_back(name + ":" + type);
  EXPECT_EQ(slides, (std::vector<std::string>{"slider_1:slide", "slider_2:slide", "slider_3:slide"}));
  EXPECT_EQ(others, (std::vector<std::string>{"rod_1:hinge", "leg_1_sphere:ball", "rod_2:hinge", "rod_3:hinge"}));
  std::vector<std::string> connects, motors;
  for (const TiXmlElement* c = m.root->FirstChildElement("equality")->FirstChildElement(); c;
       c = c->NextSiblingElement())
    connects.push_back(std::string(c->Value()) + ":" + c->Attribute("site1") + "-" + c->Attribute("site2"));
  EXPECT_EQ(connects, (std::vector<std::string>{"connect:rod_2_tip-platform_joint_2",
                                                "connect:rod_3_tip-platform_joint_3"}));
  for (const TiXmlElement* a = m.root->FirstChildElement("actuator")->FirstChildElement(); a;
       a = a->NextSiblingElement())
    motors.push_back(std::string(a->Value()) + ":" + a->Attribute("joint") + ":" + a->Attribute("gear"));
  EXPECT_EQ(motors, (std::vector<std::string>{"motor:slider_1:1", "motor:slider_2:1", "motor:slider_3:1"}));
  // The robot's name is XML-escaped (and kept out of the comment: "--").
  Parsed odd;
  parse(write_prs3_mjcf(shipped("huang2025"), "a\"b<c>&d--e"), odd);
  EXPECT_STREQ(odd.root->Attribute("model"), "a\"b<c>&d--e");
}

TEST(Mjcf, ZeroConfigurationIsTheAssembledHomePose) {
  for (const char* name : {"huang2025", "wang2016", "chen2021"}) {
    SCOPED_TRACE(name);
    const prs3::Parameters<double> p = shipped(name);
    Parsed m;
    parse(write_prs3_mjcf(p, name), m);
    // Independent: the inverse kinematics at the home pose z = −s √(l² − (R − r)²).
    const double s = p.slider_branch == prs3::SliderBranch::kAbove ? 1 : -1;
    const double gap = p.base_radius_m - p.platform_radius_m;
    const double z_home = -s * std::sqrt(p.rod_length_m * p.rod_length_m - gap * gap);
    const prs3::Model<double> model(p);
    prs3::Configuration<double> config;
    ASSERT_EQ(prs3::compute_inverse_kinematics(model, Vec3<double>(z_home, 0, 0), config), KinematicsStatus::kOk);
    const Eigen::Isometry3d& T_W_platform = m.tree.body.at("platform");
    EXPECT_LE((T_W_platform.translation() - config.p_WP).norm(), kTol);
    EXPECT_LE((T_W_platform.linear() - config.R_WP).cwiseAbs().maxCoeff(), kTol);
    EXPECT_LE((m.tree.joint_at.at("leg_1_sphere") - config.p_WB[0]).norm(), kTol);
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      EXPECT_NEAR(config.h_m[i], 0.0, kTol);
      const Eigen::Isometry3d& T_W_rod = m.tree.body.at("rod_" + n);
      EXPECT_LE((m.tree.body.at("slider_" + n).translation() - config.p_WA[i]).norm(), kTol);
      EXPECT_LE((T_W_rod.translation() - config.p_WA[i]).norm(), kTol);
      // The slide axis is +Z, the hinge axis tᵢ = e_z × uᵢ, the rod frame's x along A → B.
      EXPECT_LE((m.tree.body.at("slider_" + n).linear() * vec(m.tree.joint.at("slider_" + n), "axis") -
                 Vec3<double>::UnitZ()).norm(), kTol);
      EXPECT_LE((T_W_rod.linear() * vec(m.tree.joint.at("rod_" + n), "axis") - model.hinge_axis(i)).norm(), kTol);
      EXPECT_LE((T_W_rod.linear().col(0) * p.rod_length_m - (config.p_WB[i] - config.p_WA[i])).norm(), kTol);
      // Loop closure: each rod tip meets its platform joint.
      EXPECT_LE((m.tree.site.at("rod_" + n + "_tip").translation() - config.p_WB[i]).norm(), kTol);
      EXPECT_LE((m.tree.site.at("platform_joint_" + n).translation() - config.p_WB[i]).norm(), kTol);
    }
  }
}

TEST(Mjcf, InertiaArmatureGravityAndLimitsAreTheRobots) {
  for (const char* name : {"huang2025", "wang2016"}) {
    SCOPED_TRACE(name);
    prs3::Parameters<double> p = shipped(name);
    p.gravity_W = Vec3<double>(0.5, -0.25, -9.0);
    p.payload.mass_kg = 1.5;
    p.payload.com_B_m = Vec3<double>(0.01, 0, 0.02);
    Parsed m;
    parse(write_prs3_mjcf(p, name), m);
    EXPECT_LE((vec(m.root->FirstChildElement("option"), "gravity") - p.gravity_W).norm(), 0.0);
    EXPECT_EQ(numbers(m.tree.inertial.at("platform")->Attribute("mass")), std::vector<double>{p.platform.mass_kg});
    EXPECT_EQ(numbers(m.tree.inertial.at("payload")->Attribute("mass")), std::vector<double>{1.5});
    EXPECT_LE((vec(m.tree.inertial.at("payload"), "pos") - p.payload.com_B_m).norm(), 0.0);
    const Mat3<double>& I = p.rod.inertia_com_L;
    for (int i = 1; i <= 3; ++i) {
      const std::string n = std::to_string(i);
      EXPECT_EQ(numbers(m.tree.inertial.at("slider_" + n)->Attribute("mass")), std::vector<double>{p.slider_mass_kg});
      const TiXmlElement* rod = m.tree.inertial.at("rod_" + n);
      EXPECT_EQ(numbers(rod->Attribute("mass")), std::vector<double>{p.rod.mass_kg});
      EXPECT_LE((vec(rod, "pos") - Vec3<double>(p.rod.com_from_slider_m, 0, 0)).norm(), 0.0);
      EXPECT_EQ(numbers(rod->Attribute("fullinertia")),
                (std::vector<double>{std::max(I(0, 0), kUrdfNegligibleInertiaKgm2), I(1, 1), I(2, 2), I(0, 1),
                                     I(0, 2), I(1, 2)}));
      // The rotor as a weightless mass J_m (2π/P)² on the slider (docs/dynamics.md §1).
      const double lead_factor = 2 * std::numbers::pi / p.actuator.screw_lead_m;
      const std::vector<double> armature = numbers(m.tree.joint.at("slider_" + n)->Attribute("armature"));
      if (p.actuator.rotor_inertia_kgm2 > 0) {
        ASSERT_EQ(armature.size(), 1u);
        EXPECT_NEAR(armature[0], p.actuator.rotor_inertia_kgm2 * lead_factor * lead_factor, 1e-12 * armature[0]);
      } else {
        EXPECT_TRUE(armature.empty());
      }
      EXPECT_EQ(numbers(m.tree.joint.at("slider_" + n)->Attribute("range")),
                (std::vector<double>{p.limits.slider_min_m, p.limits.slider_max_m}));
    }
    // Motor limits: ±force_max when the robot has one, none otherwise.
    const TiXmlElement* motor = m.root->FirstChildElement("actuator")->FirstChildElement("motor");
    if (std::isfinite(p.limits.force_max_N)) {
      EXPECT_EQ(numbers(motor->Attribute("ctrlrange")),
                (std::vector<double>{-p.limits.force_max_N, p.limits.force_max_N}));
    } else {
      EXPECT_EQ(motor->Attribute("ctrlrange"), nullptr);
    }
  }
}

TEST(Mjcf, UnlimitedStrokeAndRodAngleWriteNoRange) {
  prs3::Parameters<double> p = shipped("huang2025");
  p.limits.slider_min_m = -INFINITY;
  p.limits.rod_angle_max_rad = INFINITY;
  Parsed m;
  parse(write_prs3_mjcf(p, "x"), m);
  EXPECT_EQ(m.tree.joint.at("slider_2")->Attribute("range"), nullptr);
  EXPECT_EQ(m.tree.joint.at("rod_2")->Attribute("range"), nullptr);
}

}  // namespace
}  // namespace pkm::io
