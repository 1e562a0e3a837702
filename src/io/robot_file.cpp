/// \file robot_file.cpp
/// The robot YAML loader (docs/robot-format.md): schema walk with unknown-key
/// detection, mapping into prs3/delta Parameters, validation through the shared
/// check_parameters, and the URDF route.

#include "pkm/io/robot_file.hpp"

#include "pkm/io/input_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pkm/delta/parameter_check.hpp"
#include "pkm/io/urdf.hpp"
#include "pkm/prs3/parameter_check.hpp"

namespace pkm::io {

namespace {

std::string compose_message(const std::string& file, const std::string& key,
                            const std::string& reason, int line) {
  std::string m = file;
  if (line > 0) m += ":" + std::to_string(line);
  m += ": ";
  // A robot-file key is one word ("rod.inertia"); a URDF element already says
  // what it is ("joint 'rod_2_joint'").
  if (!key.empty()) m += key.find(' ') == std::string::npos ? "key '" + key + "': " : key + ": ";
  m += reason;
  // Keys and values come from the file: nothing but printable text reaches
  // the terminal (docs/robustness.md, echoes).
  return printable(m, 4096);
}

}  // namespace

RobotFileError::RobotFileError(std::string file, std::string key, std::string reason, int line)
    : std::runtime_error(compose_message(file, key, reason, line)),
      file_(std::move(file)),
      key_(std::move(key)),
      reason_(std::move(reason)),
      line_(line) {}

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// Azimuths are stored reduced to [0, 2π) so that the YAML and URDF routes
/// agree on the representation of the same column.
double reduce_azimuth(double a) {
  double r = std::fmod(a, 2 * std::numbers::pi);
  if (r < 0) r += 2 * std::numbers::pi;
  if (r >= 2 * std::numbers::pi) r = 0;  // fmod of a tiny negative number
  return r;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : mark.line + 1;
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a sequence of " + std::to_string(node.size()) + " entries";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "something else";
}

/// Shared state of one load: the file name and where each key was read (for
/// line numbers on problems found later by check_parameters).
struct Context {
  std::string file;
  std::map<std::string, int> key_lines;

  [[noreturn]] void fail(const std::string& key, const std::string& reason, int line = 0) const {
    if (line == 0) {
      const auto it = key_lines.find(key);
      if (it != key_lines.end()) line = it->second;
    }
    throw RobotFileError(file, key, reason, line);
  }
};

/// One YAML mapping of the schema, with the dotted path of its keys.
class Section {
 public:
  Section(Context& context, YAML::Node node, std::string path)
      : context_(context), node_(std::move(node)), path_(std::move(path)) {}

  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }

  /// Rejects duplicate keys, keys listed in `rejected` (with their reason) and
  /// keys not in `allowed` (suggesting the nearest allowed key).
  void check_keys(std::initializer_list<std::string_view> allowed,
                  std::initializer_list<std::pair<std::string_view, std::string_view>> rejected = {}) const {
    std::vector<std::string> seen;
    for (const auto& entry : node_) {
      if (!entry.first.IsScalar())
        context_.fail(path_.empty() ? "(top level)" : path_, "keys must be plain words", line_of(entry.first));
      const std::string key = entry.first.Scalar();
      const int line = line_of(entry.first);
      if (std::find(seen.begin(), seen.end(), key) != seen.end())
        context_.fail(key_path(key), "duplicate key", line);
      seen.push_back(key);
      for (const auto& [name, reason] : rejected) {
        if (key == name) context_.fail(key_path(key), std::string(reason), line);
      }
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) {
        context_.key_lines[key_path(key)] = line_of(entry.second);
        continue;
      }
      std::string_view best;
      std::size_t best_distance = std::string::npos;
      for (const auto& candidate : allowed) {
        const std::size_t d = edit_distance(key, candidate);
        if (d < best_distance) {
          best_distance = d;
          best = candidate;
        }
      }
      std::string reason = "unknown key '" + key + "'";
      if (best_distance <= std::max<std::size_t>(2, best.size() / 3)) {
        reason += " (did you mean '" + key_path(best) + "'?)";
      } else {
        reason += "; allowed here:";
        for (const auto& candidate : allowed) reason += " " + std::string(candidate);
      }
      context_.fail(key_path(key), reason, line);
    }
  }

  bool has(std::string_view key) const { return static_cast<bool>(node_[std::string(key)]); }

  YAML::Node get(std::string_view key) const {
    const YAML::Node value = node_[std::string(key)];
    if (!value) {
      context_.fail(key_path(key), "missing required key" + std::string(path_.empty() ? "" : " in '" + path_ + "'"),
                    line_of(node_));
    }
    return value;
  }

  double number(std::string_view key) const { return to_number(get(key), key_path(key)); }
  double number_or(std::string_view key, double fallback) const {
    return has(key) ? number(key) : fallback;
  }

  template <std::size_t N>
  std::array<double, N> numbers(std::string_view key, std::string_view meaning) const {
    const YAML::Node value = get(key);
    const std::string name = key_path(key);
    if (!value.IsSequence() || value.size() != N) {
      context_.fail(name,
                    "expected a sequence of " + std::to_string(N) + " numbers (" + std::string(meaning) +
                        "), got " + describe(value),
                    line_of(value));
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = to_number(value[i], name + "[" + std::to_string(i) + "]");
    return out;
  }

  Vec3<double> vec3(std::string_view key, std::string_view meaning) const {
    const auto a = numbers<3>(key, meaning);
    return {a[0], a[1], a[2]};
  }

  Mat3<double> inertia(std::string_view key) const {
    const auto a = numbers<6>(key, "Ixx Iyy Izz Ixy Ixz Iyz, kg·m²");
    return inertia_from_six(a[0], a[1], a[2], a[3], a[4], a[5]);
  }

  bool flag(std::string_view key) const {
    const YAML::Node value = get(key);
    try {
      if (value.IsScalar()) return value.as<bool>();
    } catch (const YAML::BadConversion&) {
    }
    context_.fail(key_path(key), "expected true or false, got " + describe(value), line_of(value));
  }

  std::string word(std::string_view key) const {
    const YAML::Node value = get(key);
    if (!value.IsScalar()) context_.fail(key_path(key), "expected a word, got " + describe(value), line_of(value));
    return value.Scalar();
  }

  Section section(std::string_view key) const {
    const YAML::Node value = get(key);
    if (!value.IsMap()) {
      context_.fail(key_path(key), "expected a mapping ({key: value, ...}), got " + describe(value),
                    line_of(value));
    }
    return Section(context_, value, key_path(key));
  }

  /// An optional sub-mapping: empty node when absent.
  std::optional<Section> optional_section(std::string_view key) const {
    if (!has(key)) return std::nullopt;
    return section(key);
  }

 private:
  double to_number(const YAML::Node& value, const std::string& name) const {
    if (!value.IsScalar()) context_.fail(name, "expected a number, got " + describe(value), line_of(value));
    try {
      return value.as<double>();
    } catch (const YAML::BadConversion&) {
      context_.fail(name, "expected a number, got " + describe(value), line_of(value));
    }
  }

  Context& context_;
  YAML::Node node_;
  std::string path_;
};

prs3::SliderBranch parse_branch(Context& context, const Section& top) {
  const std::string branch = top.word("slider_branch");
  if (branch == "above") return prs3::SliderBranch::kAbove;
  if (branch == "below") return prs3::SliderBranch::kBelow;
  context.fail("slider_branch", "unknown slider branch '" + branch +
                                    "': expected 'above' (slider above the platform joint, Huang 2025) or "
                                    "'below' (Wang 2016)");
}

RotationChart parse_chart(Context& context, const Section& top) {
  const std::string chart = top.word("rotation_chart");
  if (chart == "zyx") return RotationChart::kZyx;
  if (chart == "xyz") return RotationChart::kXyz;
  context.fail("rotation_chart", "unknown rotation chart '" + chart +
                                     "': expected 'zyx' (R = Rz(γ)Ry(β)Rx(α), Huang 2025) or "
                                     "'xyz' (R = Rx(α)Ry(β)Rz(γ), Wang 2016, Chen 2021)");
}

std::array<double, 3> parse_azimuths(const Section& top, std::string_view key) {
  const auto deg = top.numbers<3>(key, "degrees, one per column");
  std::array<double, 3> rad{};
  for (int i = 0; i < 3; ++i) rad[i] = reduce_azimuth(deg[i] * kDegToRad);
  return rad;
}

void parse_actuator(const Section& top, prs3::ActuatorParameters<double>& a) {
  const auto section = top.optional_section("actuator");
  if (!section) return;
  Section s = *section;
  s.check_keys({"screw_lead", "efficiency", "rotor_inertia", "rated_torque", "encoder_counts_per_rev",
                "encoder_noise_counts"});
  a.screw_lead_m = s.number_or("screw_lead", a.screw_lead_m);
  a.efficiency = s.number_or("efficiency", a.efficiency);
  a.rotor_inertia_kgm2 = s.number_or("rotor_inertia", a.rotor_inertia_kgm2);
  a.rated_torque_Nm = s.number_or("rated_torque", a.rated_torque_Nm);
  a.encoder_counts_per_rev = s.number_or("encoder_counts_per_rev", a.encoder_counts_per_rev);
  a.encoder_noise_counts = s.number_or("encoder_noise_counts", a.encoder_noise_counts);
}

void parse_limits(const Section& top, prs3::Limits<double>& lim) {
  const auto section = top.optional_section("limits");
  if (!section) return;
  Section s = *section;
  s.check_keys({"slider_min", "slider_max", "rod_angle_max_deg", "force_max", "min_jacobian_rcond", "slider_speed_max"});
  lim.slider_min_m = s.number_or("slider_min", lim.slider_min_m);
  lim.slider_max_m = s.number_or("slider_max", lim.slider_max_m);
  if (s.has("rod_angle_max_deg")) lim.rod_angle_max_rad = s.number("rod_angle_max_deg") * kDegToRad;
  lim.force_max_N = s.number_or("force_max", lim.force_max_N);
  lim.min_jacobian_rcond = s.number_or("min_jacobian_rcond", lim.min_jacobian_rcond);
  lim.slider_speed_max_m_s = s.number_or("slider_speed_max", lim.slider_speed_max_m_s);
}

/// friction: {prismatic: {...}, revolute: {...}, spherical: {...}} (docs/robot-format.md §friction).
void parse_friction(Context& context, const Section& top, prs3::FrictionParameters<double>& friction) {
  const auto section = top.optional_section("friction");
  if (!section) return;
  Section s = *section;
  s.check_keys({"prismatic", "revolute", "spherical"});
  auto parse_joint = [&](std::string_view name, JointFriction<double>& f) {
    const auto joint = s.optional_section(name);
    if (!joint) return;
    Section j = *joint;
    j.check_keys({"law", "mu", "coulomb", "viscous", "mu_static", "stribeck_velocity", "radius", "smooth",
                  "smoothing_velocity"});
    const std::string law = j.word("law");
    if (law == "none") {
      f.law = FrictionLaw::kNone;
    } else if (law == "coulomb") {
      f.law = FrictionLaw::kCoulomb;
    } else if (law == "coulomb_viscous") {
      f.law = FrictionLaw::kCoulombViscous;
    } else if (law == "coulomb_viscous_static") {
      f.law = FrictionLaw::kCoulombViscousStatic;
    } else {
      context.fail(j.key_path("law"), "unknown friction law '" + law +
                                          "': expected none, coulomb (Chen 2021 eq. (30)), coulomb_viscous "
                                          "(eq. (33)) or coulomb_viscous_static (eq. (35))");
    }
    f.mu = j.number_or("mu", f.mu);
    f.coulomb_N = j.number_or("coulomb", f.coulomb_N);
    f.viscous_Ns_per_m = j.number_or("viscous", f.viscous_Ns_per_m);
    f.mu_static = j.number_or("mu_static", f.mu_static);
    f.stribeck_velocity_m_s = j.number_or("stribeck_velocity", f.stribeck_velocity_m_s);
    f.radius_m = j.number_or("radius", f.radius_m);
    if (j.has("smooth")) f.smooth = j.flag("smooth");
    f.smoothing_velocity_m_s = j.number_or("smoothing_velocity", f.smoothing_velocity_m_s);
  };
  parse_joint("prismatic", friction.prismatic);
  parse_joint("revolute", friction.revolute);
  parse_joint("spherical", friction.spherical);
}

void parse_payload(const Section& top, RigidBodyInertia<double>& payload) {
  const auto section = top.optional_section("payload");
  if (!section) return;
  Section s = *section;
  s.check_keys({"mass", "com", "inertia"});
  payload.mass_kg = s.number_or("mass", 0.0);
  if (s.has("com")) payload.com_B_m = s.vec3("com", "x y z in the platform frame, m");
  if (s.has("inertia")) payload.inertia_com_B = s.inertia("inertia");
}

constexpr std::string_view kByUrdf =
    "is given by the URDF in this file's URDF route; remove it here (or remove 'urdf')";

void parse_prs3(Context& context, const Section& top, const std::string& yaml_dir,
                RobotDescription& robot) {
  prs3::Parameters<double>& p = robot.prs3;
  const bool urdf_route = top.has("urdf");
  if (urdf_route) {
    top.check_keys(
        {"mechanism", "urdf", "rotation_chart", "slider_branch", "gravity", "payload", "actuator", "limits",
         "friction"},
        {{"base_radius", kByUrdf},
         {"platform_radius", kByUrdf},
         {"rod_length", kByUrdf},
         {"column_azimuths_deg", kByUrdf},
         {"platform_joint_azimuths_deg", kByUrdf},
         {"platform", kByUrdf},
         {"rod", kByUrdf},
         {"slider", kByUrdf}});
  } else {
    top.check_keys({"mechanism", "rotation_chart", "slider_branch", "base_radius",
                                          "platform_radius", "rod_length", "column_azimuths_deg",
                                          "platform_joint_azimuths_deg", "gravity", "platform", "rod",
                                          "slider", "payload", "actuator", "limits", "urdf", "friction"});
  }
  p.rotation_chart = parse_chart(context, top);
  if (top.has("gravity")) p.gravity_W = top.vec3("gravity", "x y z in the base frame, m/s²");
  parse_actuator(top, p.actuator);
  parse_limits(top, p.limits);
  parse_friction(context, top, p.friction);

  if (urdf_route) {
    const std::string urdf_name = top.word("urdf");
    std::filesystem::path urdf_path(urdf_name);
    if (urdf_path.is_relative()) urdf_path = std::filesystem::path(yaml_dir) / urdf_path;
    robot.urdf_path = urdf_path.lexically_normal().string();
    std::string urdf_text;
    try {
      urdf_text = read_input_file(robot.urdf_path, kMaxUrdfFileBytes);
    } catch (const InputFileError& e) {
      context.fail("urdf", "cannot read URDF '" + robot.urdf_path + "': " + e.reason());
    }
    parse_payload(top, p.payload);
    UrdfReadInfo info;
    read_prs3_urdf(urdf_text, robot.urdf_path, p, info);
    if (info.has_payload_link && top.has("payload")) {
      context.fail("payload", "the URDF '" + robot.urdf_path +
                                  "' already has a 'payload' link; give the payload in one place only");
    }
    if (top.has("slider_branch")) {
      const prs3::SliderBranch stated = parse_branch(context, top);
      if (stated != p.slider_branch) {
        context.fail("slider_branch",
                     "says '" + top.word("slider_branch") + "' but the URDF '" + robot.urdf_path +
                         "' puts the slider " +
                         (p.slider_branch == prs3::SliderBranch::kAbove ? "above" : "below") +
                         " the platform joint (rod tip below/above the hinge at the zero configuration)");
      }
    }
    return;
  }

  p.slider_branch = parse_branch(context, top);
  p.base_radius_m = top.number("base_radius");
  p.platform_radius_m = top.number("platform_radius");
  p.rod_length_m = top.number("rod_length");
  if (top.has("column_azimuths_deg")) p.column_azimuth_rad = parse_azimuths(top, "column_azimuths_deg");
  p.platform_joint_azimuth_rad = top.has("platform_joint_azimuths_deg")
                                     ? parse_azimuths(top, "platform_joint_azimuths_deg")
                                     : p.column_azimuth_rad;
  {
    Section s = top.section("platform");
    s.check_keys({"mass", "com", "inertia"});
    p.platform.mass_kg = s.number("mass");
    if (s.has("com")) p.platform.com_B_m = s.vec3("com", "x y z in the platform frame, m");
    p.platform.inertia_com_B = s.inertia("inertia");
  }
  {
    Section s = top.section("rod");
    s.check_keys({"mass", "com_from_slider", "inertia"});
    p.rod.mass_kg = s.number("mass");
    p.rod.com_from_slider_m = s.number_or("com_from_slider", p.rod_length_m / 2);
    p.rod.inertia_com_L = s.inertia("inertia");
  }
  {
    Section s = top.section("slider");
    s.check_keys({"mass"});
    p.slider_mass_kg = s.number("mass");
  }
  parse_payload(top, p.payload);
}

void parse_delta(Context& context, const Section& top, RobotDescription& robot) {
  delta::Parameters<double>& p = robot.delta;
  top.check_keys(
      {"mechanism", "rotation_chart", "slider_branch", "base_radius", "platform_radius", "rod_length",
       "column_azimuths_deg", "gravity", "platform", "rod", "slider", "payload", "actuator", "limits"},
      {{"urdf", "the URDF route is implemented for mechanism 'prs3' only"},
       {"platform_joint_azimuths_deg",
        "not used by linear_delta3: its platform joints sit at the column azimuths (Minh 2020 eq. (4))"}});
  if (top.has("rotation_chart")) (void)parse_chart(context, top);  // validated, then ignored
  if (top.has("slider_branch")) p.slider_branch = parse_branch(context, top);
  p.base_radius_m = top.number("base_radius");
  p.platform_radius_m = top.number("platform_radius");
  p.rod_length_m = top.number("rod_length");
  if (top.has("column_azimuths_deg")) p.column_azimuth_rad = parse_azimuths(top, "column_azimuths_deg");
  if (top.has("gravity")) p.gravity_W = top.vec3("gravity", "x y z in the base frame, m/s²");
  constexpr std::string_view kTranslates =
      "not used by linear_delta3: the platform only translates, so only its mass enters";
  {
    Section s = top.section("platform");
    s.check_keys({"mass"}, {{"inertia", kTranslates}, {"com", kTranslates}});
    p.platform_mass_kg = s.number("mass");
  }
  if (const auto section = top.optional_section("payload")) {
    Section s = *section;
    s.check_keys({"mass"}, {{"inertia", kTranslates}, {"com", kTranslates}});
    p.payload_mass_kg = s.number_or("mass", 0.0);
  }
  {
    Section s = top.section("slider");
    s.check_keys({"mass"});
    p.slider_mass_kg = s.number("mass");
  }
  {
    Section s = top.section("rod");
    s.check_keys({"mass", "inertia"},
                 {{"com_from_slider",
                   "not used by linear_delta3: the leg's COM is at mid-length (Minh 2020 Model 1)"}});
    p.leg_mass_kg = s.number("mass");
    p.leg_inertia_com_L = s.inertia("inertia");
  }
  parse_actuator(top, p.actuator);
  parse_limits(top, p.limits);
}

RobotDescription parse_robot(const std::string& yaml_text, const std::string& file_label) {
  Context context{file_label, {}};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw RobotFileError(file_label, "", "YAML syntax error: " + e.msg, e.mark.is_null() ? 0 : e.mark.line + 1);
  }
  if (!root.IsMap()) {
    context.fail("", "a robot file must be a YAML mapping of keys (docs/robot-format.md), got " + describe(root),
                 line_of(root));
  }
  Section top(context, root, "");
  RobotDescription robot;
  robot.source_path = file_label;
  robot.name = std::filesystem::path(file_label).stem().string();
  const std::string mechanism = top.word("mechanism");
  const std::string yaml_dir = std::filesystem::path(file_label).parent_path().string();
  if (mechanism == "prs3") {
    robot.mechanism = Mechanism::kPrs3;
    parse_prs3(context, top, yaml_dir, robot);
    if (const auto problem = check_parameters(robot.prs3)) {
      // A problem in URDF-carried values belongs to the URDF file.
      const bool from_urdf = !robot.urdf_path.empty() && !context.key_lines.contains(problem->key) &&
                             problem->key.rfind("actuator", 0) != 0 && problem->key.rfind("limits", 0) != 0 &&
                             problem->key.rfind("friction", 0) != 0 &&
                             problem->key != "gravity";
      if (from_urdf) {
        // Name the URDF element that carries the value; keep the YAML spelling in the reason.
        const std::string& k = problem->key;
        std::string element = "joint origins";
        if (k.rfind("platform.", 0) == 0) element = "link 'platform'";
        if (k.rfind("rod.", 0) == 0) element = "link 'rod_1'";
        if (k.rfind("slider.", 0) == 0) element = "link 'slider_1'";
        if (k.rfind("payload.", 0) == 0) element = "link 'payload'";
        throw RobotFileError(robot.urdf_path, element, "(" + k + ") " + problem->reason);
      }
      context.fail(problem->key, problem->reason);
    }
  } else if (mechanism == "linear_delta3") {
    robot.mechanism = Mechanism::kLinearDelta3;
    parse_delta(context, top, robot);
    if (const auto problem = check_parameters(robot.delta)) context.fail(problem->key, problem->reason);
  } else {
    context.fail("mechanism", "unknown mechanism '" + mechanism + "': expected 'prs3' or 'linear_delta3'");
  }
  return robot;
}

}  // namespace

RobotDescription load_robot(const std::string& yaml_path) {
  std::string text;
  try {
    text = read_input_file(yaml_path, kMaxYamlFileBytes);
  } catch (const InputFileError& e) {
    throw RobotFileError(yaml_path, "", "cannot read robot file: " + e.reason());
  }
  return parse_robot(text, yaml_path);
}

RobotDescription load_robot_from_string(const std::string& yaml_text, const std::string& file_label) {
  return parse_robot(yaml_text, file_label);
}

}  // namespace pkm::io
