// Tests for include/pkm/io/robot_file.hpp: the shipped robot files load to
// the values of docs/paper-readings.md §5 (cross-checked against the reference data's own
// parameter record and against the workspaces the papers use), a minimal file
// loads with the documented defaults, and every error case names the file,
// the key and the reason.
#include "pkm/io/robot_file.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/prs3/parameter_check.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

RobotDescription load_shipped(const std::string& name) {
  return load_robot(test::source_path("config/robots/" + name + ".yaml"));
}

// ---------------------------------------------------------------------------
// Shipped robots

TEST(ShippedRobots, Huang2025MatchesTheReferenceDataParameters) {
  const RobotDescription robot = load_shipped("huang2025");
  ASSERT_EQ(robot.mechanism, Mechanism::kPrs3);
  EXPECT_EQ(robot.name, "huang2025");
  EXPECT_TRUE(robot.urdf_path.empty());
  const prs3::Parameters<double>& p = robot.prs3;
  // test/data/K1.json is the independent reference model's own parameter record.
  const YAML::Node ref = YAML::LoadFile(std::string(PKM_TEST_DATA_DIR) + "/K1.json")["params"];
  EXPECT_EQ(ref["conv"].as<std::string>(), "ZYX");
  EXPECT_EQ(p.rotation_chart, RotationChart::kZyx);
  EXPECT_EQ(ref["branch"].as<int>(), 1);
  EXPECT_EQ(p.slider_branch, prs3::SliderBranch::kAbove);
  EXPECT_NEAR(p.base_radius_m, ref["R"].as<double>(), 1e-15);
  EXPECT_NEAR(p.platform_radius_m, ref["r"].as<double>(), 1e-15);
  EXPECT_NEAR(p.rod_length_m, ref["l"].as<double>(), 1e-15);
  EXPECT_NEAR(p.column_azimuth_rad[0], ref["phi0"].as<double>(), 1e-15);
  EXPECT_NEAR(p.platform.mass_kg, ref["m_p"].as<double>(), 1e-15);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p.platform.inertia_com_B(k, k), ref["I_p"][k].as<double>(), 1e-15);
  EXPECT_NEAR(p.rod.mass_kg, ref["m_l"].as<double>(), 1e-15);
  EXPECT_NEAR(p.rod.inertia_com_L(1, 1), ref["I_l_cm"].as<double>(), 1e-15);
  EXPECT_NEAR(p.rod.inertia_com_L(2, 2), ref["I_l_cm"].as<double>(), 1e-15);
  EXPECT_NEAR(p.rod.inertia_com_L(0, 0), ref["I_ax"].as<double>(), 1e-15);
  EXPECT_NEAR(p.slider_mass_kg, ref["m_b"].as<double>(), 1e-15);
  EXPECT_NEAR(-p.gravity_W.z(), ref["g"].as<double>(), 1e-15);
  // The paper's I_l is the moment about the pivot: parallel axes give it back.
  EXPECT_NEAR(p.rod.inertia_com_L(1, 1) + p.rod.mass_kg * std::pow(p.rod.com_from_slider_m, 2),
              ref["I_l_pivot"].as<double>(), 1e-15);
  EXPECT_DOUBLE_EQ(p.rod.com_from_slider_m, p.rod_length_m / 2);
  EXPECT_TRUE((p.rod.inertia_com_L - p.rod.inertia_com_L.diagonal().asDiagonal().toDenseMatrix()).isZero(0));
  // force_max is the rated force of eq. (56): F = 2π η M / P.
  const auto& a = p.actuator;
  EXPECT_NEAR(p.limits.force_max_N, 2 * std::numbers::pi * a.efficiency * a.rated_torque_Nm / a.screw_lead_m, 0.05);
  EXPECT_EQ(a.encoder_counts_per_rev, 131072.0);
  EXPECT_EQ(a.encoder_noise_counts, 0.0);
}

/// Visits the pose and reports the slider heights and rod angles against the limits.
void expect_within_limits(const prs3::Model<double>& model, const Vec3<double>& q, const std::string& where) {
  prs3::Configuration<double> config;
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, q, config), KinematicsStatus::kOk) << where;
  const auto& lim = model.parameters().limits;
  const Vec3<double> rod_angle = prs3::compute_rod_angles(model, config);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(config.h_m[i], lim.slider_min_m) << where << " leg " << i;
    EXPECT_LE(config.h_m[i], lim.slider_max_m) << where << " leg " << i;
    EXPECT_LE(std::abs(rod_angle[i]), lim.rod_angle_max_rad) << where << " leg " << i;
  }
}

TEST(ShippedRobots, Huang2025LimitsCoverTheSlidingModeScenario) {
  const prs3::Model<double> model(load_shipped("huang2025").prs3);
  // Huang 2025 eq. (52) as docs/paper-readings.md §1 reads it, 0–3 s.
  for (double t = 0; t <= 3.0; t += 0.01) {
    expect_within_limits(model,
                         {0.05 * t * t, std::atan(std::sin(std::numbers::pi * t / 18)),
                          std::atan(std::cos(std::numbers::pi * t / 18))},
                         "t = " + std::to_string(t));
  }
}

TEST(ShippedRobots, Wang2016HasThePaperValuesAndCoversItsWorkspace) {
  const RobotDescription robot = load_shipped("wang2016");
  ASSERT_EQ(robot.mechanism, Mechanism::kPrs3);
  const prs3::Parameters<double>& p = robot.prs3;
  EXPECT_EQ(p.rotation_chart, RotationChart::kXyz);
  EXPECT_EQ(p.slider_branch, prs3::SliderBranch::kBelow);
  EXPECT_NEAR(p.column_azimuth_rad[0], 180 * kDeg, 1e-15);
  EXPECT_NEAR(p.column_azimuth_rad[1], 300 * kDeg, 1e-15);
  EXPECT_NEAR(p.column_azimuth_rad[2], 60 * kDeg, 1e-15);
  EXPECT_EQ(p.platform_joint_azimuth_rad, p.column_azimuth_rad);
  EXPECT_EQ(p.base_radius_m, 0.22);
  EXPECT_EQ(p.platform_radius_m, 0.201);
  EXPECT_EQ(p.rod_length_m, 0.487);
  EXPECT_EQ(p.platform.mass_kg, 298.782);
  EXPECT_EQ(p.platform.inertia_com_B(2, 2), 7.492);
  EXPECT_EQ(p.rod.mass_kg, 136.225);
  // Assumed uniform slender rod: m l²/12 about the COM at l/2.
  EXPECT_NEAR(p.rod.inertia_com_L(1, 1), p.rod.mass_kg * p.rod_length_m * p.rod_length_m / 12, 1e-12);
  EXPECT_NEAR(p.rod.com_from_slider_m, p.rod_length_m / 2, 1e-15);
  EXPECT_EQ(p.slider_mass_kg, 132.358);
  EXPECT_EQ(p.actuator.screw_lead_m, 0.03);
  EXPECT_EQ(p.actuator.rotor_inertia_kgm2, 0.0103);
  const prs3::Model<double> model(p);
  EXPECT_TRUE(model.equally_spaced());
  for (double z = 1.2; z <= 1.4 + 1e-9; z += 0.05) {
    for (double a = -45; a <= 45; a += 5) {
      for (double b = -45; b <= 45; b += 5) {
        expect_within_limits(model, {z, a * kDeg, b * kDeg},
                             "z " + std::to_string(z) + " α " + std::to_string(a) + " β " + std::to_string(b));
      }
    }
  }
}

TEST(ShippedRobots, Chen2021HasThePaperValuesAndCoversItsTrajectory) {
  const RobotDescription robot = load_shipped("chen2021");
  const prs3::Parameters<double>& p = robot.prs3;
  EXPECT_EQ(p.rotation_chart, RotationChart::kXyz);
  EXPECT_EQ(p.slider_branch, prs3::SliderBranch::kAbove);
  EXPECT_EQ(p.base_radius_m, 0.25);
  EXPECT_EQ(p.platform_radius_m, 0.15);
  EXPECT_EQ(p.rod_length_m, 0.25);
  EXPECT_EQ(p.platform.mass_kg, 1.164);
  EXPECT_EQ(p.platform.inertia_com_B(0, 0), 0.029);  // as printed
  EXPECT_EQ(p.rod.mass_kg, 0.459);
  EXPECT_EQ(p.rod.inertia_com_L(0, 0), 0.00012);  // axial first
  EXPECT_EQ(p.rod.inertia_com_L(1, 1), 0.0044);
  EXPECT_EQ(p.rod.inertia_com_L(2, 2), 0.0043);
  EXPECT_EQ(p.slider_mass_kg, 14.513);
  EXPECT_EQ(p.payload.mass_kg, 0.0);
  const prs3::Model<double> model(p);
  for (double t = 0; t <= 5; t += 0.01) {  // Chen 2021 eq. (1)
    expect_within_limits(model, {0, 0.3 * std::sin(0.4 * std::numbers::pi * t), 0.3 * std::cos(0.4 * std::numbers::pi * t)},
                         "t = " + std::to_string(t));
  }
}

TEST(ShippedRobots, Minh2020IsALinearDeltaWithThePaperValues) {
  const RobotDescription robot = load_shipped("minh2020");
  ASSERT_EQ(robot.mechanism, Mechanism::kLinearDelta3);
  const delta::Parameters<double>& p = robot.delta;
  EXPECT_EQ(p.rod_length_m, 0.242);
  EXPECT_EQ(p.base_radius_m, 0.16);
  EXPECT_EQ(p.platform_radius_m, 0.029);
  EXPECT_EQ(p.slider_mass_kg, 0.12);
  EXPECT_EQ(p.leg_mass_kg, 2 * 0.15);
  EXPECT_EQ(p.platform_mass_kg, 0.2);
  const double bar = p.leg_mass_kg * p.rod_length_m * p.rod_length_m / 12;
  EXPECT_EQ(p.leg_inertia_com_L(0, 0), 0.0);
  EXPECT_NEAR(p.leg_inertia_com_L(1, 1), bar, 1e-15);
  EXPECT_NEAR(p.leg_inertia_com_L(2, 2), bar, 1e-15);
  EXPECT_NEAR(p.column_azimuth_rad[1], 2 * std::numbers::pi / 3, 1e-15);
  // The §5 circle at a height inside the documented band: every slider within the
  // stroke (Minh 2020 eq. (4) solved for hᵢ = z + √(l² − ρᵢ²), sliders above).
  for (const double z : {-0.41, -0.2, 0.02}) {
    for (double t = 0; t < 1; t += 0.01) {
      const double x = -0.05 * std::cos(2 * std::numbers::pi * t), y = 0.05 * std::sin(2 * std::numbers::pi * t);
      for (int i = 0; i < 3; ++i) {
        const double c = p.base_radius_m - p.platform_radius_m;
        const double dx = c * std::cos(p.column_azimuth_rad[i]) - x, dy = c * std::sin(p.column_azimuth_rad[i]) - y;
        const double vertical = std::sqrt(p.rod_length_m * p.rod_length_m - dx * dx - dy * dy);
        const double h = z + vertical;
        EXPECT_GE(h, p.limits.slider_min_m);
        EXPECT_LE(h, p.limits.slider_max_m);
        EXPECT_LE(std::atan2(std::hypot(dx, dy), vertical), p.limits.rod_angle_max_rad);
      }
    }
  }
}

TEST(ShippedRobots, EveryShippedFilePassesTheSharedCheck) {
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("config/robots"))) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const RobotDescription robot = load_robot(entry.path().string());
    if (robot.mechanism == Mechanism::kPrs3) {
      EXPECT_FALSE(check_parameters(robot.prs3).has_value());
    }
  }
}

// ---------------------------------------------------------------------------
// Minimal files and defaults

const char* const kMinimal = R"(
mechanism: prs3
rotation_chart: zyx
slider_branch: above
base_radius: 0.310
platform_radius: 0.150
rod_length: 0.300
platform: {mass: 4.150, inertia: [0.0324, 0.0324, 0.0645, 0, 0, 0]}
rod:      {mass: 0.578, inertia: [1e-6, 0.004295, 0.004295, 0, 0, 0]}
slider:   {mass: 0.646}
)";

TEST(RobotFile, MinimalFileLoadsWithDocumentedDefaults) {
  const RobotDescription robot = load_robot_from_string(kMinimal, "minimal.yaml");
  const prs3::Parameters<double>& p = robot.prs3;
  EXPECT_EQ(robot.name, "minimal");
  EXPECT_EQ(p.column_azimuth_rad[0], 0.0);
  EXPECT_NEAR(p.column_azimuth_rad[1], 2 * std::numbers::pi / 3, 1e-15);
  EXPECT_NEAR(p.column_azimuth_rad[2], 4 * std::numbers::pi / 3, 1e-15);
  EXPECT_EQ(p.platform_joint_azimuth_rad, p.column_azimuth_rad);
  EXPECT_EQ(p.gravity_W, Vec3<double>(0, 0, -9.81));
  EXPECT_EQ(p.rod.com_from_slider_m, 0.15);
  EXPECT_TRUE(p.platform.com_B_m.isZero(0));
  EXPECT_EQ(p.payload.mass_kg, 0.0);
  EXPECT_TRUE(p.payload.inertia_com_B.isZero(0));
  EXPECT_EQ(p.actuator.encoder_noise_counts, 0.0);
  EXPECT_EQ(p.limits.min_jacobian_rcond, 1e-6);
  EXPECT_TRUE(std::isinf(p.limits.slider_max_m));
}

TEST(RobotFile, ParametricFileEqualsTheHandBuiltParameters) {
  // Products of inertia land in the matrix entries; azimuths are reduced to [0, 2π).
  const RobotDescription robot = load_robot_from_string(R"(
mechanism: prs3
rotation_chart: xyz
slider_branch: below
base_radius: 0.3
platform_radius: 0.1
rod_length: 0.4
column_azimuths_deg: [-120, 0, 120]
platform_joint_azimuths_deg: [-110, 10, 130]
gravity: [0.1, 0, -9.8]
platform: {mass: 2, com: [0.01, 0.02, 0.03], inertia: [0.3, 0.4, 0.5, 0.01, 0.02, 0.03]}
rod: {mass: 0.5, com_from_slider: 0.1, inertia: [0.002, 0.01, 0.011, 0.0001, 0.0002, 0.0003]}
slider: {mass: 1}
payload: {mass: 3, com: [0, 0, 0.1], inertia: [0.2, 0.2, 0.3, 0, 0, 0]}
actuator: {screw_lead: 0.01, efficiency: 0.8, rotor_inertia: 1e-4, rated_torque: 2, encoder_counts_per_rev: 4096, encoder_noise_counts: 1.5}
limits: {slider_min: -1, slider_max: 1, rod_angle_max_deg: 45, force_max: 500, min_jacobian_rcond: 1e-3}
)",
                                                        "full.yaml");
  const prs3::Parameters<double>& p = robot.prs3;
  EXPECT_EQ(p.rotation_chart, RotationChart::kXyz);
  EXPECT_EQ(p.slider_branch, prs3::SliderBranch::kBelow);
  EXPECT_NEAR(p.column_azimuth_rad[0], 240 * kDeg, 1e-15);
  EXPECT_NEAR(p.platform_joint_azimuth_rad[0], 250 * kDeg, 1e-15);
  EXPECT_NEAR(p.platform_joint_azimuth_rad[1], 10 * kDeg, 1e-15);
  EXPECT_EQ(p.platform.inertia_com_B, inertia_from_six(0.3, 0.4, 0.5, 0.01, 0.02, 0.03));
  EXPECT_EQ(p.platform.inertia_com_B(2, 0), 0.02);
  EXPECT_EQ(p.platform.com_B_m, Vec3<double>(0.01, 0.02, 0.03));
  EXPECT_EQ(p.rod.inertia_com_L(1, 2), 0.0003);
  EXPECT_EQ(p.rod.com_from_slider_m, 0.1);
  EXPECT_EQ(p.payload.mass_kg, 3.0);
  EXPECT_EQ(p.payload.com_B_m.z(), 0.1);
  EXPECT_EQ(p.actuator.encoder_noise_counts, 1.5);
  EXPECT_EQ(p.actuator.rotor_inertia_kgm2, 1e-4);
  EXPECT_NEAR(p.limits.rod_angle_max_rad, std::numbers::pi / 4, 1e-15);
  EXPECT_EQ(p.limits.min_jacobian_rcond, 1e-3);
  EXPECT_EQ(p.gravity_W.x(), 0.1);
}

// ---------------------------------------------------------------------------
// Errors: one test per case; each names the file, the key and the reason.

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// Loads `yaml` as "bad.yaml" and checks the error's parts and its message.
RobotFileError expect_error(const std::string& yaml, const std::string& key, const std::string& reason_fragment) {
  try {
    load_robot_from_string(yaml, "bad.yaml");
  } catch (const RobotFileError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.key(), key);
    EXPECT_NE(e.reason().find(reason_fragment), std::string::npos) << e.reason();
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    if (!key.empty()) {
      EXPECT_NE(what.find("'" + key + "'"), std::string::npos) << what;
    }
    EXPECT_NE(what.find(reason_fragment), std::string::npos) << what;
    return e;
  }
  ADD_FAILURE() << "no RobotFileError for key " << key;
  return RobotFileError("", "", "");
}

TEST(RobotFileErrors, MissingKey) {
  expect_error(replace(kMinimal, "rod_length: 0.300\n", ""), "rod_length", "missing required key");
}

TEST(RobotFileErrors, MissingNestedKey) {
  expect_error(replace(kMinimal, "slider:   {mass: 0.646}", "slider: {}"), "slider.mass", "missing required key");
}

TEST(RobotFileErrors, WrongType) {
  const auto e = expect_error(replace(kMinimal, "base_radius: 0.310", "base_radius: wide"), "base_radius",
                              "expected a number, got 'wide'");
  EXPECT_EQ(e.line(), 5);
}

TEST(RobotFileErrors, InertiaWithFiveNumbers) {
  const auto e = expect_error(replace(kMinimal, "[0.0324, 0.0324, 0.0645, 0, 0, 0]", "[0.0324, 0.0324, 0.0645, 0, 0]"),
                              "platform.inertia", "expected a sequence of 6 numbers");
  EXPECT_NE(e.reason().find("got a sequence of 5 entries"), std::string::npos) << e.reason();
  EXPECT_EQ(e.line(), 8);
}

TEST(RobotFileErrors, SectionThatIsNotAMapping) {
  expect_error(replace(kMinimal, "slider:   {mass: 0.646}", "slider: 0.646"), "slider", "expected a mapping");
}

TEST(RobotFileErrors, NegativeMass) {
  const auto e = expect_error(replace(kMinimal, "mass: 0.578", "mass: -0.578"), "rod.mass", "must be ≥ 0 kg, got -0.578");
  EXPECT_EQ(e.line(), 9);  // the line comes from where the key was read
}

TEST(RobotFileErrors, NonPositiveDefiniteInertia) {
  expect_error(replace(kMinimal, "[0.0324, 0.0324, 0.0645, 0, 0, 0]", "[0.0324, 0.0324, 0.0645, 0.05, 0, 0]"),
               "platform.inertia", "is not positive semi-definite");
}

// Issue #18, defect 16: a key with terminal escapes was echoed raw (found by
// scripts/hostile-inputs.py); every message is printable now.
TEST(RobotFileErrors, ControlBytesInAKeyAreEscapedInTheMessage) {
  try {
    load_robot_from_string(std::string(kMinimal) + "\x1b[31mred: 1\n", "bad.yaml");
    ADD_FAILURE() << "no error";
  } catch (const RobotFileError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\x1b'), std::string::npos) << what;
    EXPECT_NE(what.find("\\x1B[31mred"), std::string::npos) << what;
  }
}

// Issue #18, defect 16: a principal moment of 1e-300 was "not positive
// definite"; the message now says it is zero to the stated tolerance.
TEST(RobotFileErrors, TinyPrincipalMomentIsSingularWithTheTolerance) {
  const auto e = expect_error(replace(kMinimal, "[0.0324, 0.0324, 0.0645, 0, 0, 0]", "[1e-300, 0.0324, 0.0324, 0, 0, 0]"),
                              "platform.inertia", "is singular: smallest principal moment 1e-300 kg·m² is not above");
  EXPECT_NE(std::string(e.what()).find("1e-12 × (1 + largest)"), std::string::npos) << e.what();
}

TEST(RobotFileErrors, RodShorterThanRadiusGap) {
  expect_error(replace(kMinimal, "rod_length: 0.300", "rod_length: 0.15"), "rod_length",
               "is not longer than |R − r| = 0.16 m");
}

TEST(RobotFileErrors, UnknownChart) {
  expect_error(replace(kMinimal, "rotation_chart: zyx", "rotation_chart: zxy"), "rotation_chart",
               "unknown rotation chart 'zxy'");
}

TEST(RobotFileErrors, UnknownBranch) {
  expect_error(replace(kMinimal, "slider_branch: above", "slider_branch: over"), "slider_branch",
               "unknown slider branch 'over'");
}

TEST(RobotFileErrors, UnknownMechanism) {
  expect_error(replace(kMinimal, "mechanism: prs3", "mechanism: hexapod"), "mechanism",
               "unknown mechanism 'hexapod'");
}

TEST(RobotFileErrors, UnknownKeySuggestsTheNearestOne) {
  const auto e = expect_error(replace(kMinimal, "rod_length:", "rod_lenght:"), "rod_lenght",
                              "unknown key 'rod_lenght' (did you mean 'rod_length'?)");
  EXPECT_EQ(e.line(), 7);
}

TEST(RobotFileErrors, UnknownNestedKey) {
  expect_error(replace(kMinimal, "slider:   {mass: 0.646}", "slider: {mass: 0.646, mas: 1}"), "slider.mas",
               "did you mean 'slider.mass'?");
}

TEST(RobotFileErrors, UnknownKeyFarFromAnyListsTheAllowedOnes) {
  expect_error(std::string(kMinimal) + "colour: red\n", "colour", "allowed here:");
}

TEST(RobotFileErrors, DuplicateKey) {
  expect_error(std::string(kMinimal) + "base_radius: 0.2\n", "base_radius", "duplicate key");
}

TEST(RobotFileErrors, UnreadableFile) {
  const std::string path = "/nonexistent/dir/robot.yaml";
  try {
    load_robot(path);
    ADD_FAILURE() << "no error";
  } catch (const RobotFileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(e.reason().find("cannot read robot file: cannot open (No such file or directory)"), std::string::npos) << e.reason();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(RobotFileErrors, YamlSyntaxErrorCarriesTheLine) {
  const auto e = expect_error(replace(kMinimal, "slider:   {mass: 0.646}", "slider:   {mass: 0.646"), "",
                              "YAML syntax error");
  EXPECT_GE(e.line(), 10);  // the unclosed flow mapping is detected at its end
  EXPECT_NE(std::string(e.what()).find("bad.yaml:" + std::to_string(e.line()) + ":"), std::string::npos) << e.what();
}

TEST(RobotFileErrors, YamlSyntaxErrorOnAnEarlyLine) {
  const auto e = expect_error("mechanism: prs3\nrotation_chart: [zyx\nslider_branch: above\n", "",
                              "YAML syntax error");
  EXPECT_GE(e.line(), 2);
  EXPECT_LE(e.line(), 4);
}

TEST(RobotFileErrors, DeltaRejectsPlatformInertia) {
  expect_error(R"(
mechanism: linear_delta3
base_radius: 0.16
platform_radius: 0.029
rod_length: 0.242
platform: {mass: 0.2, inertia: [1, 1, 1, 0, 0, 0]}
slider: {mass: 0.12}
rod: {mass: 0.3, inertia: [0, 0.0014641, 0.0014641, 0, 0, 0]}
)",
               "platform.inertia", "the platform only translates");
}

TEST(RobotFileErrors, DeltaNegativeLegMassGoesThroughTheDeltaCheck) {
  expect_error(R"(
mechanism: linear_delta3
base_radius: 0.16
platform_radius: 0.029
rod_length: 0.242
platform: {mass: 0.2}
slider: {mass: 0.12}
rod: {mass: -0.3, inertia: [0, 0.0014641, 0.0014641, 0, 0, 0]}
)",
               "rod.mass", "must be ≥ 0 kg");
}

TEST(RobotFileErrors, UrdfRouteRejectsGeometryKeys) {
  expect_error("mechanism: prs3\nurdf: x.urdf\nrotation_chart: zyx\nbase_radius: 0.3\n", "base_radius",
               "is given by the URDF");
}

TEST(RobotFileErrors, UrdfRouteWithMissingUrdfFile) {
  expect_error("mechanism: prs3\nurdf: /nonexistent/x.urdf\nrotation_chart: zyx\n", "urdf", "cannot read URDF '/nonexistent/x.urdf': cannot open (No such file");
}

TEST(RobotFileErrors, UrdfRouteBranchMismatch) {
  std::string yaml = "mechanism: prs3\nurdf: " + test::source_path("config/robots/huang2025.urdf") +
                     "\nrotation_chart: zyx\nslider_branch: below\n";
  expect_error(yaml, "slider_branch", "puts the slider above");
}

TEST(RobotFileErrors, UrdfCarriedValueIsBlamedOnTheUrdf) {
  // A relative urdf: path resolves against the YAML file's directory.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pkm_io_test_urdf_route";
  std::filesystem::create_directories(dir);
  std::ifstream in(test::source_path("config/robots/huang2025.urdf"));
  std::stringstream text;
  text << in.rdbuf();
  std::ofstream(dir / "neg.urdf") << replace(text.str(), "<mass value=\"4.15\"/>", "<mass value=\"-4.15\"/>");
  std::ofstream(dir / "neg.yaml") << "mechanism: prs3\nurdf: neg.urdf\nrotation_chart: zyx\n";
  try {
    load_robot((dir / "neg.yaml").string());
    ADD_FAILURE() << "no error";
  } catch (const RobotFileError& e) {
    EXPECT_EQ(e.file(), (dir / "neg.urdf").string());
    EXPECT_EQ(e.key(), "link 'platform'");
    EXPECT_NE(e.reason().find("platform.mass"), std::string::npos) << e.reason();
    EXPECT_NE(e.reason().find("must be > 0 kg"), std::string::npos) << e.reason();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pkm::io

namespace pkm::io {
namespace {

TEST(RobotFileFriction, Chen2021CarriesThePaperFrictionValues) {
  const RobotDescription robot = load_robot(test::source_path("config/robots/chen2021.yaml"));
  const prs3::FrictionParameters<double>& f = robot.prs3.friction;
  for (const JointFriction<double>* joint : {&f.prismatic, &f.revolute, &f.spherical}) {
    EXPECT_EQ(joint->law, FrictionLaw::kCoulombViscousStatic);
    EXPECT_DOUBLE_EQ(joint->mu, 0.05);
    EXPECT_DOUBLE_EQ(joint->viscous_Ns_per_m, 0.01);
    EXPECT_DOUBLE_EQ(joint->mu_static, 0.1);
  }
  EXPECT_DOUBLE_EQ(f.revolute.radius_m, 0.010);   // r_Q
  EXPECT_DOUBLE_EQ(f.spherical.radius_m, 0.0125);  // r_N
  EXPECT_FALSE(load_robot(test::source_path("config/robots/huang2025.yaml")).prs3.friction.any());
}

TEST(RobotFileFriction, BadFrictionEntriesNameTheirKey) {
  const std::string base = std::string(kMinimal);
  auto with = [&](const std::string& friction) { return base + "friction:\n" + friction; };
  expect_error(with("  prismatic: {law: sticky}\n"), "friction.prismatic.law", "unknown friction law");
  expect_error(with("  revolute: {law: coulomb, mu: 0.05}\n"), "friction.revolute.radius", "radius > 0");
  expect_error(with("  prismatic: {law: coulomb, mu: -0.1}\n"), "friction.prismatic.mu", "≥ 0");
  expect_error(with("  prismatic: {law: coulomb_viscous_static, mu: 0.1, mu_static: 0.05}\n"),
               "friction.prismatic.mu_static", "≥ mu");
  expect_error(with("  prismatic: {law: coulomb, mu: 0.1, smooth: maybe}\n"), "friction.prismatic.smooth",
               "true or false");
  expect_error(with("  prizmatic: {law: coulomb}\n"), "friction.prizmatic", "unknown key");
}

}  // namespace
}  // namespace pkm::io
