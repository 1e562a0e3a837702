// Tests for include/pkm/runs/run_assembly.hpp: a run file becomes a loop, a
// plant and a consistent start; what cannot run is refused before any work.
#include "pkm/runs/run_assembly.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstdio>
#include <string>
#include <vector>

#include "pkm/prs3/holding_forces.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "pkm/runs/sim_plant_adapter.hpp"
#include "pkm/sim/plant.hpp"
#include "test_data.hpp"

namespace pkm::runs {
namespace {

const std::vector<std::string> kRobots{test::source_path("config/robots")};

RunConfig shipped(const std::string& name, double duration_s) {
  RunConfig c = load_run_config(test::source_path("config/runs/" + name + ".yaml"), kRobots);
  c.duration_s = duration_s;
  return c;
}

std::vector<rt::CycleRecord> execute(AssembledRun& run) {
  std::vector<rt::CycleRecord> records;
  const RunOutcome out = execute_run(run, [&](const rt::CycleRecord& r) { records.push_back(r); });
  EXPECT_EQ(out.session.stop_reason, rt::kStopNone);
  return records;
}

TEST(RunAssembly, Prs3RunStartsAtRestHoldingTheLoopsFirstCommand) {
  // The consistent start by hand, as a second formulation: the plant at rest
  // at initial_pose holding the first command a fresh loop computes there.
  const RunConfig cfg = shipped("huang2025-smc", 0.2);
  const auto run = assemble_run(cfg, {});
  ASSERT_FALSE(run->is_delta());
  const std::vector<rt::CycleRecord> records = execute(*run);
  ASSERT_EQ(records.size(), 201u);

  prs3::Parameters<double> pp = cfg.robot.prs3;
  pp.actuator.encoder_noise_counts = cfg.plant.encoder_noise_counts;
  sim::PlantOptions po;
  po.method = sim::Method::kOde;
  po.ida = sim::held_command_options();
  po.encoder_noise = cfg.plant.encoder_noise_counts > 0;
  po.clamp_force = false;
  po.seed = cfg.plant.seed;
  sim::Plant plant(pp, po);
  prs3::DynamicsData<double> data;
  Vec3<double> F_hold;
  ASSERT_EQ(prs3::compute_holding_forces_at_pose(plant.model(), cfg.initial_pose, data, F_hold), KinematicsStatus::kOk);
  ASSERT_EQ(plant.reset(cfg.initial_pose, Vec3<double>::Zero(), F_hold), sim::SimStatus::kOk);
  SimPlantAdapter adapter(plant);
  adapter.prime();
  rt::SensorFrame first;
  adapter.read(first);
  rt::Prs3ControlLoop probe(prs3::Model<double>(cfg.robot.prs3), cfg.loop);
  probe.start(first, 0);
  const Vec3<double> F1 = probe.step(first, 0);
  EXPECT_GT((F1 - F_hold).norm(), 1.0);  // the sliding-mode law does not just hold the start pose
  ASSERT_EQ(plant.reset(cfg.initial_pose, Vec3<double>::Zero(), F1), sim::SimStatus::kOk);
  adapter.prime();
  rt::SessionOptions so;
  so.duration_s = cfg.duration_s;
  so.schedule = cfg.schedule;
  std::vector<rt::CycleRecord> by_hand;
  rt::Prs3ControlLoop loop(prs3::Model<double>(cfg.robot.prs3), cfg.loop);
  const rt::SessionResult res =
      rt::run_session(loop, adapter, so, [&](const rt::CycleRecord& r) { by_hand.push_back(r); });
  ASSERT_EQ(res.stop_reason, rt::kStopNone);
  ASSERT_EQ(by_hand.size(), records.size());
  EXPECT_EQ(records.front().force_N, F1);
  for (std::size_t k = 0; k < records.size(); ++k) {
    ASSERT_EQ(records[k].q_true, by_hand[k].q_true) << "cycle " << k;
    ASSERT_EQ(records[k].force_N, by_hand[k].force_N) << "cycle " << k;
  }
}

TEST(RunAssembly, DeltaRunTracksOnItsSimulatedPlant) {
  const auto run = assemble_run(shipped("minh2020-pid-tuned", 3.0), {});
  ASSERT_TRUE(run->is_delta());
  const std::vector<rt::CycleRecord> records = execute(*run);
  ASSERT_EQ(records.size(), 3001u);
  double worst = 0;
  for (std::size_t k = 2000; k < records.size(); ++k) worst = std::max(worst, (records[k].q_true - records[k].q_ref).norm());
  EXPECT_LT(worst, 1e-4);  // docs/results/minh2020-control.md: 0.088 mm after 2 s
  EXPECT_GT(worst, 0.0);
}

TEST(RunAssembly, AReferenceOutOfTheWorkspaceIsRefusedWithItsTime) {
  RunConfig cfg = shipped("huang2025-smc", 3.0);
  cfg.loop.trajectory = control::Trajectory{};
  cfg.loop.trajectory.kind = control::HoldPose{Vec3<double>(5.0, 0, 0)};  // far above the stroke
  try {
    (void)assemble_run(cfg, {});
    FAIL() << "expected RunSetupError";
  } catch (const RunSetupError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("t = 0.000 s"), std::string::npos) << what;
    EXPECT_NE(what.find(cfg.source_path), std::string::npos) << what;
  }
}

// The safety envelope before the run (issue #18, defect 1): a CSV trajectory
// with one glitch (z jumps 1 mm in 1 ns) asks for a force no drive has; before,
// it ran, left the stroke by tens of metres and exited 0.
TEST(RunAssembly, AReferenceThatNeedsMoreThanTheForceLimitIsRefusedWithItsTime) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pkm_run_assembly_glitch";
  std::filesystem::create_directories(dir);
  {
    std::ofstream csv(dir / "glitch.csv");
    csv << "t,z,alpha,beta\n0,0.001,0,0\n1e-9,0.002,0,0\n2,0.001,0,0\n";
  }
  const RunConfig cfg = load_run_config_from_string(
      "robot: huang2025\nduration: 1.0\ntrajectory: {type: csv, file: glitch.csv}\n"
      "controller: {type: sliding_mode}\nplant: {method: ode}\nlimits: {force_max: 1000}\n",
      (dir / "glitch.yaml").string(), dir.string(), {test::source_path("config/robots")});
  try {
    (void)assemble_run(cfg, {});
    FAIL() << "expected RunSetupError";
  } catch (const RunSetupError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("t = 0.000 s"), std::string::npos) << what;
    EXPECT_NE(what.find("above limits.force_max = 1000 N"), std::string::npos) << what;
  }
}

TEST(RunAssembly, AReferenceOutsideTheRunsStrokeIsRefusedWithItsTime) {
  // The run's limits.slider_max (0.5 m) is below what trajectory (52) needs
  // (h up to 0.77 m) though the robot file's stroke (1.0 m) allows it.
  RunConfig cfg = shipped("huang2025-smc", 3.0);
  cfg.loop.limits.slider_max_m = 0.5;
  try {
    (void)assemble_run(cfg, {});
    FAIL() << "expected RunSetupError";
  } catch (const RunSetupError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("outside the stroke"), std::string::npos) << what;
    EXPECT_EQ(what.find("t = 0.000 s"), std::string::npos) << what;  // not at the start: later
  }
}

TEST(RunAssembly, AReferenceFasterThanTheSpeedLimitIsRefusedWithItsTime) {
  // The run's limits.slider_speed_max below what trajectory (52) needs.
  RunConfig cfg = shipped("huang2025-smc", 3.0);
  cfg.loop.limits.slider_speed_max_m_s = 0.05;
  try {
    (void)assemble_run(cfg, {});
    FAIL() << "expected RunSetupError";
  } catch (const RunSetupError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("above limits.slider_speed_max = 0.05 m/s"), std::string::npos) << what;
  }
  cfg.loop.limits.slider_speed_max_m_s = 10;  // far above: accepted
  EXPECT_NO_THROW((void)assemble_run(cfg, {}));
}

TEST(RunAssembly, TheDeltaHasNoIdaOrCanPlant) {
  const RunConfig cfg = shipped("minh2020-pd", 0.1);
  RunOptions o;
  o.plant = PlantChoice::kCan;
  o.can_url = "socketcand://127.0.0.1:1";
  EXPECT_THROW((void)assemble_run(cfg, o), RunSetupError);
  o.plant = PlantChoice::kIda;
  EXPECT_THROW((void)assemble_run(cfg, o), RunSetupError);
}

// plant.robot: the plant runs on its own robot file (here +1.245 kg payload),
// the controller on the top-level robot. Holding a pose with computed torque
// on the nominal model, the plant sags under the payload's weight; the same
// weight as a platform-mass mismatch (1.3 × 4.15 kg = 4.15 + 1.245 kg) gives
// the same sag at rest, and mismatch factors apply on top of plant.robot.
TEST(RunAssembly, ThePlantRunsOnPlantRobotTheControllerOnRobot) {
  auto hold = [](const std::string& plant) {
    const std::string yaml =
        "robot: huang2025\nduration: 1.0\ninitial_pose: {z: 0, alpha: 0, beta: 0}\n"
        "trajectory: {type: hold, pose: [0, 0, 0]}\ncontroller: {type: computed_torque, kp: 2500, kd: 100}\n"
        "plant: {method: ode" + plant + "}\n";
    const RunConfig cfg = load_run_config_from_string(yaml, "hold.yaml", ".", kRobots);
    const auto run = assemble_run(cfg, {});
    const std::vector<rt::CycleRecord> records = execute(*run);
    return records.back().q_true[0] - records.back().q_ref[0];  // z at 1 s, at rest
  };
  const double nominal = hold("");
  const double payload = hold(", robot: huang2025-actual");
  const double as_mismatch = hold(", mismatch: {platform_mass: 1.3}");
  const double both = hold(", robot: huang2025-actual, mismatch: {platform_mass: 1.3}");
  std::printf("z sag at rest: nominal %.4g m, plant.robot %.4g m, mismatch %.4g m, both %.4g m\n", nominal, payload,
              as_mismatch, both);
  EXPECT_LT(std::abs(nominal), 1e-7);
  EXPECT_LT(payload, -1e-4);  // 12.2 N the model does not know, against kp M ≈ 2500 s⁻² × ~10 kg
  EXPECT_NEAR(payload, as_mismatch, 1e-3 * std::abs(payload));
  EXPECT_LT(both, 1.5 * payload);  // 1.3 × (4.15 + 1.245) kg: more sag again
}

}  // namespace
}  // namespace pkm::runs
