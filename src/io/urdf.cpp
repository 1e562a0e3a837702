/// \file urdf.cpp
/// Writing and reading a 3-PRS as URDF (docs/robot-format.md §URDF). The tree
/// part is read with urdfdom; the loop closures (<loop_joint>), the
/// transmissions and the one-parent-per-link rule with urdfdom's own XML
/// parser (TinyXML), since urdfdom ignores unknown elements and silently keeps
/// the last parent of a link that has two.

#include "pkm/io/urdf.hpp"

#include "urdf_xml_check.hpp"

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <locale>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace pkm::io {

namespace {

// ---------------------------------------------------------------------------
// Writing

/// Shortest text that reads back as the same double.
std::string num(double v) {
  if (v == 0) return "0";  // also turns -0 into 0
  char buffer[32];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

std::string triple(double a, double b, double c) { return num(a) + " " + num(b) + " " + num(c); }
std::string triple(const Vec3<double>& v) { return triple(v[0], v[1], v[2]); }

void write_inertial(std::ostringstream& out, double mass, const Vec3<double>& com,
                    const Mat3<double>& inertia) {
  out << "    <inertial>\n"
      << "      <origin xyz=\"" << triple(com) << "\" rpy=\"0 0 0\"/>\n"
      << "      <mass value=\"" << num(mass) << "\"/>\n"
      << "      <inertia ixx=\"" << num(inertia(0, 0)) << "\" ixy=\"" << num(inertia(0, 1)) << "\" ixz=\""
      << num(inertia(0, 2)) << "\" iyy=\"" << num(inertia(1, 1)) << "\" iyz=\"" << num(inertia(1, 2))
      << "\" izz=\"" << num(inertia(2, 2)) << "\"/>\n"
      << "    </inertial>\n";
}

void write_link(std::ostringstream& out, const std::string& name, const std::string& comment = "") {
  if (!comment.empty()) out << "  <!-- " << comment << " -->\n";
  out << "  <link name=\"" << name << "\"/>\n";
}

void write_joint(std::ostringstream& out, const std::string& name, const std::string& type,
                 const std::string& parent, const std::string& child, const std::string& xyz,
                 const std::string& rpy, const std::string& axis = "", const std::string& limit = "") {
  out << "  <joint name=\"" << name << "\" type=\"" << type << "\">\n"
      << "    <parent link=\"" << parent << "\"/>\n"
      << "    <child link=\"" << child << "\"/>\n"
      << "    <origin xyz=\"" << xyz << "\" rpy=\"" << rpy << "\"/>\n";
  if (!axis.empty()) out << "    <axis xyz=\"" << axis << "\"/>\n";
  if (!limit.empty()) out << "    " << limit << "\n";
  out << "  </joint>\n";
}

double finite_or(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

// ---------------------------------------------------------------------------
// Reading

using Pose = Eigen::Isometry3d;

Pose to_pose(const urdf::Pose& p) {
  Pose t = Pose::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() << p.position.x, p.position.y, p.position.z;
  return t;
}

Vec3<double> to_vec(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

double reduce_azimuth(double a) {
  double r = std::fmod(a, 2 * std::numbers::pi);
  if (r < 0) r += 2 * std::numbers::pi;
  if (r >= 2 * std::numbers::pi) r = 0;
  return r;
}

std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string fmt(const Vec3<double>& v) { return "(" + fmt(v[0]) + ", " + fmt(v[1]) + ", " + fmt(v[2]) + ")"; }

constexpr double kTol = 1e-9;  ///< geometric tolerance of the convention checks, m or unit vectors

struct LoopJoint {
  std::string name;
  std::string rod_side_link;
  Vec3<double> rod_side_xyz{Vec3<double>::Zero()};
  Vec3<double> platform_xyz{Vec3<double>::Zero()};
  int row{0};
};

class UrdfReader {
 public:
  // TinyXML 2.6.2 (under read_xml and urdfdom) steps over a UTF-8 lead byte's
  // whole length without looking for the end (TiXmlBase::GetChar): a cut
  // multi-byte character at the end made it parse on past the terminator.
  // Both parse a copy with NULs enough after the text to stop every such step.
  UrdfReader(const std::string& text, std::string file)
      : text_(text + std::string(8, '\0')), file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& element, const std::string& reason, int line = 0) const {
    throw RobotFileError(file_, element, reason, line);
  }

  void read(prs3::Parameters<double>& p, UrdfReadInfo& info) {
    read_xml();
    model_ = urdf::parseURDF(text_);
    if (!model_) fail("robot", "urdfdom rejected the URDF (its console message above says why)");
    const auto root = model_->getRoot();
    if (!root) fail("robot", "the URDF has no root link");

    // Legs: slider_i (prismatic from the root) → rod_i (revolute) → S point.
    std::array<Vec3<double>, 3> s_point_rod{};  // S joint in rod_i's link frame
    std::array<Pose, 3> T_W_rod{};              // rod_i link frame in the base frame at q = 0
    std::array<Vec3<double>, 3> b_P{};
    std::array<double, 3> column_radius{}, platform_radius{}, rod_length{};
    std::array<int, 3> branch{};
    std::array<double, 3> slider_mass{};
    std::array<prs3::RodInertia<double>, 3> rods{};
    const auto platform = link("platform");
    std::array<bool, 3> closed_by_tree{};

    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      // Column i: prismatic joint along +Z at the column foot.
      const auto slider = link("slider_" + n);
      const auto slider_joint = slider->parent_joint;
      const std::string sj = "joint '" + slider_joint->name + "'";
      if (slider_joint->type != urdf::Joint::PRISMATIC)
        fail(sj, "must be type=\"prismatic\" (the actuated slider of leg " + n + ")");
      if (slider_joint->parent_link_name != root->name)
        fail(sj, "parent must be the root link '" + root->name + "', got '" + slider_joint->parent_link_name + "'");
      const Pose T_W_slider = to_pose(slider_joint->parent_to_joint_origin_transform);
      const Vec3<double> axis_W = T_W_slider.linear() * to_vec(slider_joint->axis).normalized();
      if ((axis_W - Vec3<double>::UnitZ()).norm() > kTol)
        fail(sj, "axis must be +Z of the base frame (the column), got " + fmt(axis_W));
      const Vec3<double> foot = T_W_slider.translation();
      if (std::abs(foot.z()) > kTol)
        fail(sj, "origin must be at the column foot (z = 0, slider height h = 0), got z = " + fmt(foot.z()));
      column_radius[i] = std::hypot(foot.x(), foot.y());
      if (!(column_radius[i] > 0)) fail(sj, "origin must be off the Z axis (column radius R > 0)");
      // Column azimuth from the joint origin (docs/robot-format.md §URDF).
      p.column_azimuth_rad[i] = reduce_azimuth(std::atan2(foot.y(), foot.x()));
      const Vec3<double> u_W(std::cos(p.column_azimuth_rad[i]), std::sin(p.column_azimuth_rad[i]), 0);
      const Vec3<double> t_W = Vec3<double>::UnitZ().cross(u_W);
      slider_mass[i] = slider->inertial ? slider->inertial->mass : 0.0;

      // Rod i: revolute joint at the slider point, axis = hinge tᵢ = e_z × uᵢ.
      const auto rod = link("rod_" + n);
      const auto rod_joint = rod->parent_joint;
      const std::string rj = "joint '" + rod_joint->name + "'";
      if (rod_joint->type != urdf::Joint::REVOLUTE && rod_joint->type != urdf::Joint::CONTINUOUS)
        fail(rj, "must be type=\"revolute\" (the R joint of leg " + n + ")");
      if (rod_joint->parent_link_name != slider->name)
        fail(rj, "parent must be '" + slider->name + "', got '" + rod_joint->parent_link_name + "'");
      const Pose T_slider_rod = to_pose(rod_joint->parent_to_joint_origin_transform);
      if (T_slider_rod.translation().norm() > kTol)
        fail(rj, "origin must be at the slider point (xyz = 0), got " + fmt(T_slider_rod.translation()));
      T_W_rod[i] = T_W_slider * T_slider_rod;
      const Vec3<double> hinge_rod = to_vec(rod_joint->axis).normalized();
      const Vec3<double> hinge_W = T_W_rod[i].linear() * hinge_rod;
      if ((hinge_W - t_W).norm() > kTol)
        fail(rj, "axis must be the hinge axis t = e_z × u = " + fmt(t_W) + " of column " + n +
                     " (in the base frame), got " + fmt(hinge_W));

      // Rod inertia in the rod frame L: x along the rod (A→B), y = hinge, z = x × y.
      // The S point comes from the platform branch (leg hung in the tree) or a loop joint.
      closed_by_tree[i] = is_ancestor(rod->name, "platform");
      if (closed_by_tree[i]) {
        s_point_rod[i] = tree_s_point(rod->name, b_P[i]);
      } else {
        const LoopJoint& loop = loop_for_leg(i, rod->name);
        s_point_rod[i] = transform_to(rod->name, loop.rod_side_link) * loop.rod_side_xyz;
        b_P[i] = loop.platform_xyz;
      }
      rod_length[i] = s_point_rod[i].norm();
      const std::string rod_element = "link '" + rod->name + "'";
      if (!(rod_length[i] > 0)) fail(rod_element, "the S joint coincides with the R joint (rod length 0)");
      const Vec3<double> x_L = s_point_rod[i] / rod_length[i];
      if (std::abs(x_L.dot(hinge_rod)) > kTol)
        fail(rod_element, "the S joint is not in the plane perpendicular to the hinge axis (rod direction " +
                              fmt(x_L) + ", hinge " + fmt(hinge_rod) + ")");
      // Branch: which end of the rod is lower at the zero configuration.
      const double tip_z = (T_W_rod[i].linear() * x_L).z();
      if (std::abs(tip_z) < kTol)
        fail(rod_element, "the rod is horizontal at the zero configuration: cannot tell whether the slider is "
                          "above or below the platform joint");
      branch[i] = tip_z < 0 ? 1 : -1;
      Mat3<double> R_rod_L;
      R_rod_L.col(0) = x_L;
      R_rod_L.col(1) = hinge_rod;
      R_rod_L.col(2) = x_L.cross(hinge_rod);
      if (rod->inertial) {
        const auto& in = *rod->inertial;
        const Pose T_rod_I = to_pose(in.origin);
        const Mat3<double> I_I = inertia_from_six(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
        const Mat3<double> R_L_I = R_rod_L.transpose() * T_rod_I.linear();
        rods[i].mass_kg = in.mass;
        rods[i].inertia_com_L = R_L_I * I_I * R_L_I.transpose();
        // write_prs3_urdf lifts an axial moment below the negligible value to it.
        if (rods[i].inertia_com_L(0, 0) == kUrdfNegligibleInertiaKgm2) rods[i].inertia_com_L(0, 0) = 0;
        const Vec3<double> com = T_rod_I.translation();
        rods[i].com_from_slider_m = com.dot(x_L);
        const double off_axis = (com - rods[i].com_from_slider_m * x_L).norm();
        if (off_axis > kTol)
          fail(rod_element, "the centre of mass is " + fmt(off_axis) +
                                " m off the rod axis; pkmcore's rod model needs it on the axis");
      }
      const std::string platform_element = "S joint of leg " + n;
      if (std::abs(b_P[i].z()) > kTol)
        fail(platform_element, "the platform joint must lie in the platform frame's xy plane (z = 0), got z = " +
                                   fmt(b_P[i].z()));
      platform_radius[i] = std::hypot(b_P[i].x(), b_P[i].y());
      p.platform_joint_azimuth_rad[i] = reduce_azimuth(std::atan2(b_P[i].y(), b_P[i].x()));
    }

    // Every loop joint closes exactly one leg that the tree leaves open.
    for (const auto& loop : loops_) {
      int leg = -1;
      for (int i = 0; i < 3; ++i) {
        if (model_->getLink(loop.rod_side_link) && is_ancestor("rod_" + std::to_string(i + 1), loop.rod_side_link))
          leg = i;
      }
      if (leg < 0)
        fail("loop_joint '" + loop.name + "'", "its rod side '" + loop.rod_side_link + "' is on no rod", loop.row);
      if (closed_by_tree[leg])
        fail("loop_joint '" + loop.name + "'",
             "leg " + std::to_string(leg + 1) + " is already closed: the platform hangs from it", loop.row);
    }

    // One rod, one slider, one radius each: pkmcore's model has identical legs.
    auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * (1 + std::abs(a)); };
    for (int i = 1; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      auto differ = [&](const std::string& what, double a, double b) {
        fail("leg " + n, what + " " + fmt(b) + " differs from leg 1's " + fmt(a) +
                             ": pkmcore's 3-PRS model needs identical legs");
      };
      if (!same(column_radius[0], column_radius[i])) differ("column radius R", column_radius[0], column_radius[i]);
      if (!same(platform_radius[0], platform_radius[i]))
        differ("platform radius r", platform_radius[0], platform_radius[i]);
      if (!same(rod_length[0], rod_length[i])) differ("rod length l", rod_length[0], rod_length[i]);
      if (!same(slider_mass[0], slider_mass[i])) differ("slider mass", slider_mass[0], slider_mass[i]);
      if (!same(rods[0].mass_kg, rods[i].mass_kg)) differ("rod mass", rods[0].mass_kg, rods[i].mass_kg);
      if (!same(rods[0].com_from_slider_m, rods[i].com_from_slider_m))
        differ("rod centre of mass", rods[0].com_from_slider_m, rods[i].com_from_slider_m);
      if ((rods[0].inertia_com_L - rods[i].inertia_com_L).cwiseAbs().maxCoeff() >
          1e-9 * (1 + rods[0].inertia_com_L.norm()))
        fail("leg " + n, "rod inertia differs from leg 1's: pkmcore's 3-PRS model needs identical legs");
      if (branch[i] != branch[0])
        fail("leg " + n, "slider is on the other side of its platform joint than leg 1's");
    }
    p.base_radius_m = column_radius[0];
    p.platform_radius_m = platform_radius[0];
    p.rod_length_m = rod_length[0];
    p.slider_branch = branch[0] > 0 ? prs3::SliderBranch::kAbove : prs3::SliderBranch::kBelow;
    p.slider_mass_kg = slider_mass[0];
    p.rod = rods[0];

    // Platform: frame P at the joint-circle centre; inertia about the COM.
    p.platform = RigidBodyInertia<double>{};
    if (platform->inertial) p.platform = body_inertia(*platform->inertial, Pose::Identity());

    info.has_payload_link = static_cast<bool>(model_->getLink("payload"));
    if (info.has_payload_link) {
      const auto payload = model_->getLink("payload");
      const auto joint = payload->parent_joint;
      if (joint->type != urdf::Joint::FIXED || joint->parent_link_name != "platform")
        fail("joint '" + joint->name + "'", "the payload must hang from 'platform' by a fixed joint");
      p.payload = RigidBodyInertia<double>{};
      if (payload->inertial)
        p.payload = body_inertia(*payload->inertial, to_pose(joint->parent_to_joint_origin_transform));
    }

    // No mass where the model has no body.
    std::vector<urdf::LinkSharedPtr> links;
    model_->getLinks(links);
    const std::set<std::string> bodies{"slider_1", "slider_2", "slider_3", "rod_1",    "rod_2",
                                       "rod_3",    "platform", "payload"};
    // A link that is no body may carry the negligible inertia write_prs3_urdf
    // gives the moving dummy links (for MuJoCo); it is dropped.
    for (const auto& l : links) {
      if (!l->inertial || bodies.contains(l->name)) continue;
      const auto& in = *l->inertial;
      if (std::abs(in.mass) > kUrdfNegligibleMassKg)
        fail("link '" + l->name + "'", "has mass " + fmt(in.mass) +
                                           " kg but pkmcore's 3-PRS has no such body (cut links, dummy "
                                           "links and the base carry at most " +
                                           fmt(kUrdfNegligibleMassKg) + " kg)");
      const double largest = std::max({std::abs(in.ixx), std::abs(in.iyy), std::abs(in.izz), std::abs(in.ixy),
                                       std::abs(in.ixz), std::abs(in.iyz)});
      if (largest > kUrdfNegligibleInertiaKgm2)
        fail("link '" + l->name + "'", "has inertia " + fmt(largest) +
                                           " kg m² but pkmcore's 3-PRS has no such body (cut links, dummy "
                                           "links and the base carry at most " +
                                           fmt(kUrdfNegligibleInertiaKgm2) + " kg m²)");
    }

    // Actuation: exactly the three slider joints.
    std::set<std::string> sliders;
    for (int i = 0; i < 3; ++i) sliders.insert(link("slider_" + std::to_string(i + 1))->parent_joint->name);
    for (const auto& [joint, row] : transmitted_) {
      if (!sliders.contains(joint))
        fail("transmission for joint '" + joint + "'",
             "only the three slider (prismatic) joints are actuated in a 3-PRS", row);
    }
    for (const auto& s : sliders) {
      if (!transmitted_.contains(s))
        fail("joint '" + s + "'", "no <transmission> names this actuated slider joint");
    }
  }

 private:
  /// TinyXML pass: one parent per link, loop joints, transmissions.
  void read_xml() {
    if (const auto line = detail::find_excess_nesting(text_, detail::kMaxUrdfElementDepth)) {
      fail("xml", "elements nested deeper than " + std::to_string(detail::kMaxUrdfElementDepth) +
                      " levels (a URDF is flat; docs/robustness.md)", *line);
    }
    TiXmlDocument doc;
    doc.Parse(text_.c_str());
    if (doc.Error()) fail("xml", std::string("XML error: ") + doc.ErrorDesc(), doc.ErrorRow());
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    if (!robot) fail("robot", "no <robot> element");
    if (const auto bad = detail::find_bad_number(*robot)) fail(bad->element, bad->reason, bad->line);
    std::map<std::string, std::string> parent_of;
    std::map<std::string, std::string> parent_link_of;  // child link → parent link
    for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const char* name = j->Attribute("name");
      const TiXmlElement* child = j->FirstChildElement("child");
      const char* child_link = child ? child->Attribute("link") : nullptr;
      if (!name || !child_link) continue;  // urdfdom reports these
      const auto [it, inserted] = parent_of.emplace(child_link, name);
      if (!inserted)
        fail("link '" + std::string(child_link) + "'",
             "has two parent joints, '" + it->second + "' and '" + name +
                 "': a URDF is a tree; close the loop with a top-level <loop_joint> instead "
                 "(docs/robot-format.md §URDF)",
             j->Row());
      const TiXmlElement* parent = j->FirstChildElement("parent");
      if (const char* parent_link = parent ? parent->Attribute("link") : nullptr)
        parent_link_of.emplace(child_link, parent_link);
    }
    // Joints that form a loop (a link its own ancestor): urdfdom then finds no
    // root and leaks the links it built, which hold each other (fuzz_urdf).
    // Each link is walked up once: `in_tree` are links whose ancestors end at a root.
    std::set<std::string> in_tree;
    for (const auto& [start, unused] : parent_link_of) {
      std::set<std::string> walk;
      for (std::string l = start; !in_tree.contains(l);) {
        if (!walk.insert(l).second)
          fail("link '" + l + "'",
               "is its own ancestor: the joints form a loop; a URDF is a tree, close the loop with a "
               "top-level <loop_joint> instead (docs/robot-format.md §URDF)");
        const auto up = parent_link_of.find(l);
        if (up == parent_link_of.end()) break;
        l = up->second;
      }
      in_tree.insert(walk.begin(), walk.end());
    }
    for (const TiXmlElement* e = robot->FirstChildElement("loop_joint"); e;
         e = e->NextSiblingElement("loop_joint")) {
      LoopJoint loop;
      loop.row = e->Row();
      const char* name = e->Attribute("name");
      if (!name) fail("loop_joint", "needs a name attribute", loop.row);
      loop.name = name;
      const std::string element = "loop_joint '" + loop.name + "'";
      const char* type = e->Attribute("type");
      if (!type || std::string(type) != "spherical")
        fail(element, std::string("type must be \"spherical\" (the S joint), got \"") + (type ? type : "") + "\"",
             loop.row);
      const TiXmlElement* l1 = e->FirstChildElement("link1");
      const TiXmlElement* l2 = e->FirstChildElement("link2");
      if (!l1 || !l2 || !l1->Attribute("link") || !l2->Attribute("link"))
        fail(element, "needs <link1 link=\"...\" xyz=\"...\"/> and <link2 link=\"...\" xyz=\"...\"/>", loop.row);
      std::string n1 = l1->Attribute("link"), n2 = l2->Attribute("link");
      Vec3<double> x1 = xyz_attribute(l1, element), x2 = xyz_attribute(l2, element);
      if (n1 == "platform") {
        std::swap(n1, n2);
        std::swap(x1, x2);
      }
      if (n2 != "platform") fail(element, "one of link1/link2 must be 'platform'", loop.row);
      loop.rod_side_link = n1;
      loop.rod_side_xyz = x1;
      loop.platform_xyz = x2;
      loops_.push_back(loop);
    }
    for (const TiXmlElement* t = robot->FirstChildElement("transmission"); t;
         t = t->NextSiblingElement("transmission")) {
      for (const TiXmlElement* j = t->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
        if (const char* name = j->Attribute("name")) transmitted_[name] = j->Row();
      }
    }
  }

  Vec3<double> xyz_attribute(const TiXmlElement* e, const std::string& element) const {
    const char* xyz = e->Attribute("xyz");
    if (!xyz) return Vec3<double>::Zero();
    std::istringstream in(xyz);
    in.imbue(std::locale::classic());
    Vec3<double> v;
    if (!(in >> v[0] >> v[1] >> v[2]))
      fail(element, "xyz=\"" + std::string(xyz) + "\" is not three numbers", e->Row());
    std::string rest;
    if (in >> rest) fail(element, "xyz=\"" + std::string(xyz) + "\" has more than three numbers", e->Row());
    return v;
  }

  urdf::LinkConstSharedPtr link(const std::string& name) const {
    auto l = model_->getLink(name);
    if (!l) fail("link '" + name + "'", "missing (docs/robot-format.md §URDF names the links)");
    if (!l->parent_joint) fail("link '" + name + "'", "has no parent joint");
    return l;
  }

  bool is_ancestor(const std::string& ancestor, const std::string& name) const {
    for (auto l = model_->getLink(name); l; l = l->getParent()) {
      if (l->name == ancestor) return true;
    }
    return false;
  }

  /// Pose of `descendant`'s frame in `ancestor`'s frame at the zero
  /// configuration, through fixed joints only.
  Pose pose_through_fixed(const std::string& ancestor, const std::string& descendant,
                          const std::string& why) const {
    Pose T = Pose::Identity();
    for (auto l = model_->getLink(descendant); l && l->name != ancestor; l = l->getParent()) {
      if (!l->parent_joint) fail("link '" + descendant + "'", "is not fixed to '" + ancestor + "' (" + why + ")");
      if (l->parent_joint->type != urdf::Joint::FIXED)
        fail("joint '" + l->parent_joint->name + "'",
             "must be fixed: it lies between '" + ancestor + "' and '" + descendant + "' (" + why + ")");
      T = to_pose(l->parent_joint->parent_to_joint_origin_transform) * T;
    }
    return T;
  }

  Pose transform_to(const std::string& ancestor, const std::string& descendant) const {
    if (!model_->getLink(descendant))
      fail("link '" + descendant + "'", "named by a <loop_joint> but not defined");
    if (!is_ancestor(ancestor, descendant))
      fail("link '" + descendant + "'", "a loop joint's rod side must be '" + ancestor + "' or a link fixed to it");
    return pose_through_fixed(ancestor, descendant, "the cut link must be rigidly fixed to its rod");
  }

  const LoopJoint& loop_for_leg(int i, const std::string& rod) const {
    const LoopJoint* found = nullptr;
    for (const auto& loop : loops_) {
      if (model_->getLink(loop.rod_side_link) && is_ancestor(rod, loop.rod_side_link)) {
        if (found)
          fail("loop_joint '" + loop.name + "'", "leg " + std::to_string(i + 1) +
                                                     " is closed twice (also by '" + found->name + "')",
               loop.row);
        found = &loop;
      } else if (!model_->getLink(loop.rod_side_link)) {
        fail("loop_joint '" + loop.name + "'", "names link '" + loop.rod_side_link + "', which is not defined",
             loop.row);
      }
    }
    if (!found)
      fail("leg " + std::to_string(i + 1),
           "is not closed: no <loop_joint type=\"spherical\"> joins '" + rod +
               "' (or its cut link) to 'platform', and the platform does not hang from it");
    return *found;
  }

  /// The leg the platform hangs from: rod → (fixed)* → three revolute joints
  /// about axes through one point S → (fixed)* → platform. Returns S in the
  /// rod frame and writes it in the platform frame to `b_P`.
  Vec3<double> tree_s_point(const std::string& rod, Vec3<double>& b_P) const {
    std::vector<urdf::JointSharedPtr> path;  // from the platform up
    for (auto l = model_->getLink("platform"); l && l->name != rod; l = l->getParent()) path.push_back(l->parent_joint);
    Pose T_rod = Pose::Identity();  // child frame of the current joint, in the rod frame
    std::vector<Vec3<double>> origins, axes;
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      const auto& joint = *it;
      T_rod = T_rod * to_pose(joint->parent_to_joint_origin_transform);
      if (joint->type == urdf::Joint::FIXED) continue;
      if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS)
        fail("joint '" + joint->name + "'",
             "between '" + rod + "' and 'platform' only fixed joints and three revolute joints (the spherical "
             "joint) are allowed");
      origins.push_back(T_rod.translation());
      axes.push_back(T_rod.linear() * to_vec(joint->axis).normalized());
    }
    const std::string element = "joints from '" + rod + "' to 'platform'";
    if (origins.size() != 3)
      fail(element, "the spherical joint must be three revolute joints, found " + std::to_string(origins.size()));
    for (int k = 1; k < 3; ++k) {
      if ((origins[k] - origins[0]).norm() > kTol)
        fail(element, "the three revolute joints of the spherical joint must share one origin");
    }
    if (std::abs(axes[0].dot(axes[1])) > kTol || std::abs(axes[0].dot(axes[2])) > kTol ||
        std::abs(axes[1].dot(axes[2])) > kTol)
      fail(element, "the axes of the three revolute joints of the spherical joint must be orthogonal");
    // T_rod is now the platform frame in the rod frame (zero dummy angles; S
    // is fixed under rotations about axes through it, so any angles would do).
    b_P = T_rod.inverse() * origins[0];
    return origins[0];
  }

  /// Mass, COM and inertia about the COM of a body, expressed in a frame F
  /// given the body link's pose T_F_link in F.
  static RigidBodyInertia<double> body_inertia(const urdf::Inertial& in, const Pose& T_F_link) {
    RigidBodyInertia<double> b;
    const Pose T_F_I = T_F_link * to_pose(in.origin);
    const Mat3<double> I_I = inertia_from_six(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
    b.mass_kg = in.mass;
    b.com_B_m = T_F_I.translation();
    b.inertia_com_B = T_F_I.linear() * I_I * T_F_I.linear().transpose();
    return b;
  }

  const std::string text_;  ///< the URDF text, then the NULs above
  std::string file_;
  urdf::ModelInterfaceSharedPtr model_;
  std::vector<LoopJoint> loops_;
  std::map<std::string, int> transmitted_;
};

}  // namespace

namespace {

/// Sizes of the shapes written as <visual> and <collision> (docs/robot-format.md
/// §Geometry), all scaled by the rod length l so that every robot is drawn in
/// proportion; the collision shapes leave a clearance at every joint whose
/// bodies MuJoCo would otherwise let collide (rod ends, slider and column).
struct UrdfShapes {
  double rod_radius_m;          ///< rod cylinder, l/40
  double rod_end_clearance_m;   ///< rod cylinder stops this short of A and B, l/10
  double slider_side_m;         ///< slider cube centred on A, l/8
  double column_radius_m;       ///< column cylinder, slider side/4
  double column_offset_m;       ///< column axis radially outward of A: side/2 + side/8 gap + radius
  double column_bottom_m;       ///< column from slider_min − side/2 (−l without a finite stroke)
  double column_top_m;          ///< to slider_max + side/2 (+l without a finite stroke)
  double platform_radius_m;     ///< platform disc, 0.8 r
  double platform_thickness_m;  ///< platform disc, 2 × rod radius
};

UrdfShapes shapes_for(const prs3::Parameters<double>& p) {
  const double l = p.rod_length_m;
  UrdfShapes s{};
  s.rod_radius_m = l / 40;
  s.rod_end_clearance_m = l / 10;
  s.slider_side_m = l / 8;
  s.column_radius_m = s.slider_side_m / 4;
  s.column_offset_m = s.slider_side_m / 2 + s.slider_side_m / 8 + s.column_radius_m;
  const bool stroke = std::isfinite(p.limits.slider_min_m) && std::isfinite(p.limits.slider_max_m);
  s.column_bottom_m = stroke ? p.limits.slider_min_m - s.slider_side_m / 2 : -l;
  s.column_top_m = stroke ? p.limits.slider_max_m + s.slider_side_m / 2 : l;
  s.platform_radius_m = 0.8 * p.platform_radius_m;
  s.platform_thickness_m = 2 * s.rod_radius_m;
  return s;
}

/// One shape as a <visual> (coloured by a top-level material) and the same
/// shape as a <collision>.
void write_shape(std::ostringstream& out, const std::string& xyz, const std::string& rpy,
                 const std::string& geometry, const std::string& material) {
  const std::string origin = "<origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>";
  out << "    <visual>\n      " << origin << "\n      <geometry>" << geometry << "</geometry>\n"
      << "      <material name=\"" << material << "\"/>\n    </visual>\n"
      << "    <collision>\n      " << origin << "\n      <geometry>" << geometry << "</geometry>\n"
      << "    </collision>\n";
}

std::string cylinder(double radius, double length) {
  return "<cylinder radius=\"" + num(radius) + "\" length=\"" + num(length) + "\"/>";
}

std::string cube(double side) { return "<box size=\"" + triple(side, side, side) + "\"/>"; }

/// Mass and inertia of a link that moves but is no body of pkmcore's model.
void write_negligible_inertial(std::ostringstream& out) {
  write_inertial(out, kUrdfNegligibleMassKg, Vec3<double>::Zero(),
                 kUrdfNegligibleInertiaKgm2 * Mat3<double>::Identity());
}

std::string limit(double lower, double upper, double effort, double velocity) {
  return "<limit lower=\"" + num(lower) + "\" upper=\"" + num(upper) + "\" effort=\"" + num(effort) +
         "\" velocity=\"" + num(velocity) + "\"/>";
}

}  // namespace

std::string write_prs3_urdf(const prs3::Parameters<double>& p, const std::string& robot_name) {
  const double R = p.base_radius_m, r = p.platform_radius_m, l = p.rod_length_m;
  const double s = p.slider_branch == prs3::SliderBranch::kAbove ? 1.0 : -1.0;
  // Zero configuration = home pose: all sliders at h = 0, platform level and
  // centred at z = −s √(l² − (R − r)²), so each rod leans from A = R u to
  // B = r u: in the column frame its direction is ((r − R)/l, 0, −s √(…)/l)
  // = Ry(θ) e_x with θ = atan2(s √(l² − (R − r)²), r − R).
  const double vertical = std::sqrt(std::max(0.0, l * l - (R - r) * (R - r)));
  const double theta = std::atan2(s * vertical, r - R);
  // Joint limits (docs/robot-format.md §Limits). Sliders: the stroke, the
  // speed limit (kUrdfDefaultSliderSpeedMps without one) and the force limit
  // (without one the rated screw force 2π η τ_rated / P, Huang 2025 eq. (56)).
  // Rod joints: the rod angle limit, |θ| ≤ θ_max with θ = s (θ_h + q) − π/2
  // (compute_rod_angles; θ_h = the home pitch above). Passive joints carry no
  // actuator; their effort and speed are the nominal F·l and v/l.
  const double speed_mps = finite_or(p.limits.slider_speed_max_m_s, kUrdfDefaultSliderSpeedMps);
  const double force_N = finite_or(p.limits.force_max_N, 2 * std::numbers::pi * p.actuator.efficiency *
                                                             p.actuator.rated_torque_Nm / p.actuator.screw_lead_m);
  const double rod_angle_max = std::min(finite_or(p.limits.rod_angle_max_rad, std::numbers::pi), std::numbers::pi);
  const double rod_centre = s * std::numbers::pi / 2 - theta;
  const std::string slider_limit = limit(finite_or(p.limits.slider_min_m, -1000),
                                         finite_or(p.limits.slider_max_m, 1000), force_N, speed_mps);
  const std::string rod_limit =
      limit(rod_centre - rod_angle_max, rod_centre + rod_angle_max, force_N * l, speed_mps / l);
  const std::string sphere_limit =
      "<limit effort=\"" + num(force_N * l) + "\" velocity=\"" + num(speed_mps / l) + "\"/>";
  const UrdfShapes shape = shapes_for(p);
  // MuJoCo needs a positive definite inertia. A slender rod's axial moment
  // (x of L) may be 0; the rod turns only about its hinge (y of L), so that
  // moment enters no dynamics: below the negligible value it is written as it
  // (and read back as 0, docs/robot-format.md §Negligible inertia).
  Mat3<double> rod_inertia = p.rod.inertia_com_L;
  if (rod_inertia(0, 0) < kUrdfNegligibleInertiaKgm2) rod_inertia(0, 0) = kUrdfNegligibleInertiaKgm2;
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- 3-PRS '" << robot_name << "' written by pkmcore (write_prs3_urdf); convention:\n"
      << "     docs/robot-format.md §URDF. Zero configuration = home pose (sliders at h = 0, platform\n"
      << "     level at z = " << num(-s * vertical) << " m). Joint <limit>s and transmission reductions are\n"
      << "     informational: the robot YAML's limits/actuator keys are authoritative. Links that move\n"
      << "     but are no body of the model carry a negligible " << num(kUrdfNegligibleMassKg) << " kg and "
      << num(kUrdfNegligibleInertiaKgm2) << " kg m²\n"
      << "     (sliders: that rotational inertia, a slider only translates; rods: at least that axial\n"
      << "     moment, which enters no dynamics) so MuJoCo loads the file. -->\n"
      << "<robot name=\"" << robot_name << "\">\n"
      << "  <material name=\"column\"><color rgba=\"0.6 0.6 0.6 1\"/></material>\n"
      << "  <material name=\"slider\"><color rgba=\"0.2 0.4 0.8 1\"/></material>\n"
      << "  <material name=\"rod\"><color rgba=\"0.9 0.6 0.1 1\"/></material>\n"
      << "  <material name=\"platform\"><color rgba=\"0.3 0.7 0.3 1\"/></material>\n\n";
  out << "  <!-- base frame W: origin at the centre of the column circle, Z up; the three columns -->\n"
      << "  <link name=\"base\">\n";
  for (int i = 0; i < 3; ++i) {
    const double phi = p.column_azimuth_rad[i], at = R + shape.column_offset_m;
    write_shape(out, triple(at * std::cos(phi), at * std::sin(phi), (shape.column_bottom_m + shape.column_top_m) / 2),
                "0 0 0", cylinder(shape.column_radius_m, shape.column_top_m - shape.column_bottom_m), "column");
  }
  out << "  </link>\n";
  const double rod_cylinder = l - 2 * shape.rod_end_clearance_m;
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    const double phi = p.column_azimuth_rad[i];
    char degrees[32];
    std::snprintf(degrees, sizeof degrees, "%.10g", phi * 180 / std::numbers::pi);
    out << "\n  <!-- leg " << n << ": column at azimuth " << degrees << " deg -->\n";
    out << "  <link name=\"slider_" << n << "\">\n";
    write_inertial(out, p.slider_mass_kg, Vec3<double>::Zero(), kUrdfNegligibleInertiaKgm2 * Mat3<double>::Identity());
    write_shape(out, "0 0 0", "0 0 0", cube(shape.slider_side_m), "slider");
    out << "  </link>\n";
    write_joint(out, "slider_" + n + "_joint", "prismatic", "base", "slider_" + n,
                triple(R * std::cos(phi), R * std::sin(phi), 0), triple(0, 0, phi), "0 0 1", slider_limit);
    out << "  <link name=\"rod_" << n << "\">\n";
    write_inertial(out, p.rod.mass_kg, Vec3<double>(p.rod.com_from_slider_m, 0, 0), rod_inertia);
    write_shape(out, triple(l / 2, 0, 0), triple(0, std::numbers::pi / 2, 0),
                cylinder(shape.rod_radius_m, rod_cylinder), "rod");
    out << "  </link>\n";
    write_joint(out, "rod_" + n + "_joint", "revolute", "slider_" + n, "rod_" + n, "0 0 0", triple(0, theta, 0),
                "0 1 0", rod_limit);
    write_link(out, "rod_" + n + "_tip", "massless cut link at the spherical joint of leg " + n);
    write_joint(out, "rod_" + n + "_tip_joint", "fixed", "rod_" + n, "rod_" + n + "_tip", triple(l, 0, 0),
                triple(0, -theta, 0));
  }
  // The platform hangs from leg 1 through a spherical joint written as three
  // revolute joints about x, y, z of the base frame (at the home pose).
  const double phi1 = p.column_azimuth_rad[0];
  out << "\n  <!-- spherical joint of leg 1 as three revolute joints through one point; their links\n"
      << "       carry the negligible inertia -->\n";
  const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
  std::string parent = "rod_1_tip";
  for (int k = 0; k < 3; ++k) {
    const std::string child = std::string("rod_1_sphere_") + "xyz"[k];
    out << "  <link name=\"" << child << "\">\n";
    write_negligible_inertial(out);
    out << "  </link>\n";
    write_joint(out, "rod_1_sphere_" + std::string(1, "xyz"[k]) + "_joint", "continuous", parent, child, "0 0 0",
                k == 0 ? triple(0, 0, -phi1) : "0 0 0", axes[k], sphere_limit);
    parent = child;
  }
  const double psi1 = p.platform_joint_azimuth_rad[0];
  out << "  <link name=\"platform\">\n";
  write_inertial(out, p.platform.mass_kg, p.platform.com_B_m, p.platform.inertia_com_B);
  write_shape(out, "0 0 0", "0 0 0", cylinder(shape.platform_radius_m, shape.platform_thickness_m), "platform");
  out << "  </link>\n";
  write_joint(out, "platform_joint", "fixed", parent, "platform",
              triple(-r * std::cos(psi1), -r * std::sin(psi1), 0), "0 0 0");
  const bool has_payload = p.payload.mass_kg != 0 || !p.payload.com_B_m.isZero(0) ||
                           !p.payload.inertia_com_B.isZero(0);
  if (has_payload) {
    out << "  <link name=\"payload\">\n";
    write_inertial(out, p.payload.mass_kg, p.payload.com_B_m, p.payload.inertia_com_B);
    out << "  </link>\n";
    write_joint(out, "payload_joint", "fixed", "platform", "payload", "0 0 0", "0 0 0");
  }
  out << "\n  <!-- loop closures (not part of standard URDF; urdfdom ignores them) -->\n";
  for (int i = 1; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    const double psi = p.platform_joint_azimuth_rad[i];
    out << "  <loop_joint name=\"leg_" << n << "_sphere\" type=\"spherical\">\n"
        << "    <link1 link=\"rod_" << n << "_tip\" xyz=\"0 0 0\"/>\n"
        << "    <link2 link=\"platform\" xyz=\"" << triple(r * std::cos(psi), r * std::sin(psi), 0) << "\"/>\n"
        << "  </loop_joint>\n";
  }
  out << "\n  <!-- actuated joints: ball screws, motor angle = 2π/lead · h -->\n";
  for (int i = 0; i < 3; ++i) {
    const std::string n = std::to_string(i + 1);
    out << "  <transmission name=\"slider_" << n << "_transmission\">\n"
        << "    <type>transmission_interface/SimpleTransmission</type>\n"
        << "    <joint name=\"slider_" << n << "_joint\">\n"
        << "      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>\n"
        << "    </joint>\n"
        << "    <actuator name=\"motor_" << n << "\">\n"
        << "      <mechanicalReduction>" << num(2 * std::numbers::pi / p.actuator.screw_lead_m)
        << "</mechanicalReduction>\n"
        << "    </actuator>\n"
        << "  </transmission>\n";
  }
  out << "</robot>\n";
  return out.str();
}

void read_prs3_urdf(const std::string& urdf_text, const std::string& file_label,
                    prs3::Parameters<double>& parameters, UrdfReadInfo& info) {
  UrdfReader reader(urdf_text, file_label);
  prs3::Parameters<double> p = parameters;  // untouched on error
  reader.read(p, info);
  parameters = p;
}

void read_prs3_urdf(const std::string& urdf_text, const std::string& file_label,
                    prs3::Parameters<double>& parameters) {
  UrdfReadInfo info;
  read_prs3_urdf(urdf_text, file_label, parameters, info);
}

}  // namespace pkm::io
