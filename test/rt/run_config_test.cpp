#include "pkm/io/run_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "pkm/rt/delta_loop.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

const std::vector<std::string> kRobots{test::source_path("config/robots")};

TEST(RunConfig, EveryShippedRunFileLoadsBuildsItsLoopAndStaysInTheWorkspace) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("config/runs"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    SCOPED_TRACE(entry.path().string());
    const RunConfig c = load_run_config(entry.path().string(), kRobots);
    if (c.robot.mechanism == Mechanism::kPrs3) {
      rt::Prs3ControlLoop loop(prs3::Model<double>(c.robot.prs3), c.loop);
      const auto v = loop.find_workspace_violation(c.duration_s, c.initial_pose);
      EXPECT_FALSE(v.has_value()) << (v ? v->reason : "");
    } else {
      rt::DeltaControlLoop loop(delta::Model<double>(c.robot.delta), c.loop);
      const auto v = loop.find_workspace_violation(c.duration_s);
      EXPECT_FALSE(v.has_value()) << (v ? v->reason : "");
    }
  }
  EXPECT_GE(n, 7);
}

TEST(RunConfig, SmcFileCarriesThePapersGains) {
  const RunConfig c = load_run_config(test::source_path("config/runs/huang2025-smc.yaml"), kRobots);
  EXPECT_EQ(c.loop.controller, rt::ControllerKind::kSlidingMode);
  EXPECT_EQ(c.loop.sliding_mode.c, Vec3<double>::Constant(10));
  EXPECT_EQ(c.loop.sliding_mode.epsilon, Vec3<double>::Constant(1));
  EXPECT_EQ(c.loop.period_ns, 1'000'000);
  EXPECT_DOUBLE_EQ(c.initial_pose[0], 0.001);
  const RunConfig d = load_run_config(test::source_path("config/runs/huang2025-decoupling.yaml"), kRobots);
  EXPECT_NEAR(d.loop.virtual_input[1], std::numbers::pi / 360, 1e-15);
}

std::string with_robot(const std::string& body) {
  return "robot: huang2025\n" + body;
}

void expect_error(const std::string& yaml, const std::string& key, int line) {
  try {
    load_run_config_from_string(yaml, "bad.yaml", ".", kRobots);
    FAIL() << "expected RunConfigError for " << key;
  } catch (const RunConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml:" + std::to_string(line)), std::string::npos) << e.what();
  }
}

TEST(RunConfig, ErrorsNameFileLineAndKey) {
  expect_error(with_robot("trajectory: {type: hold}\ncontroller: {type: pid}\n"), "controller.type", 3);
  expect_error(with_robot("trajectory: {type: hold}\ncontroller:\n  type: sliding_mode\n  kapa: 1\n"),
               "controller.kapa", 5);
  expect_error(with_robot("duration: -1\ntrajectory: {type: hold}\ncontroller: {type: decoupling}\n"), "duration", 2);
  expect_error(with_robot("trajectory: {type: hold}\ncontroller: {type: decoupling}\nplant: {method: rk45}\n"),
               "plant.method", 4);
  expect_error(with_robot("trajectory: {type: spiral}\ncontroller: {type: decoupling}\n"), "trajectory.type", 2);
  expect_error(with_robot("trajectory: {type: hold}\ncontroller: {type: computed_torque, kp: [1, 2]}\n"),
               "controller.kp", 3);
}

}  // namespace
}  // namespace pkm::io
