#include "pkm/runs/run_config.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <limits>
#include <iterator>
#include <string>
#include <numbers>

#include "pkm/rt/delta_loop.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "test_data.hpp"

namespace pkm::runs {
namespace {

const std::vector<std::string> kRobots{test::source_path("config/robots")};

TEST(RunConfig, EveryShippedRunFileLoadsBuildsItsLoopAndStaysInTheWorkspace) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("config/runs"))) {
    if (entry.path().extension() != ".yaml") continue;
    ++n;
    SCOPED_TRACE(entry.path().string());
    std::string path = entry.path().string();
    if (entry.path().filename() == "huang2025-excite.yaml") {
      // Its trajectory is `pkm excite`'s output, generated beside a copy of
      // the file by scripts/identified-model-in-the-loop.sh (which the
      // IdentifiedModelInTheLoop app test runs): here a copy beside a
      // stand-in table that holds the pose (0, 0, 0).
      const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "shipped_excite";
      std::filesystem::create_directories(dir);
      std::filesystem::copy_file(entry.path(), dir / "huang2025-excite.yaml",
                                 std::filesystem::copy_options::overwrite_existing);
      std::ofstream(dir / "huang2025-excite.csv") << "t,z,alpha,beta\n0,0,0,0\n1,0,0,0\n";
      path = (dir / "huang2025-excite.yaml").string();
    }
    const RunConfig c = load_run_config(path, kRobots);
    if (c.robot.mechanism == io::Mechanism::kPrs3) {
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

// Issue #18: a run may narrow the robot's stroke, never widen it (the
// encoder-width check and the plant's end stops hold to the robot's); the
// speed limit and the end stops are checked keys.
TEST(RunConfig, LimitsNarrowTheRobotsAndEndStopsAreChecked) {
  const std::string head = "trajectory: {type: hold}\ncontroller: {type: decoupling}\n";
  expect_error(with_robot(head + "limits: {slider_max: 1.5}\n"), "limits.slider_max", 4);
  expect_error(with_robot(head + "limits: {slider_min: -0.5}\n"), "limits.slider_min", 4);
  expect_error(with_robot(head + "limits: {slider_speed_max: 0}\n"), "limits.slider_speed_max", 4);
  expect_error(with_robot(head + "limits: {slider_speed_max: .nan}\n"), "limits.slider_speed_max", 4);
  expect_error(with_robot(head + "plant: {end_stops: {stiffness: -1}}\n"), "plant.end_stops.stiffness", 4);
  expect_error(with_robot(head + "plant: {end_stops: {bounce: 1}}\n"), "plant.end_stops.bounce", 4);
  const RunConfig c = load_run_config_from_string(
      with_robot(head + "limits: {slider_min: 0.0, slider_max: 0.9, slider_speed_max: 1.5}\n"
                        "plant: {end_stops: {enabled: false}}\n"),
      "ok.yaml", ".", kRobots);
  EXPECT_EQ(c.loop.limits.slider_min_m, 0.0);
  EXPECT_EQ(c.loop.limits.slider_max_m, 0.9);
  EXPECT_EQ(c.loop.limits.slider_speed_max_m_s, 1.5);
  EXPECT_FALSE(c.plant.end_stops.enabled);
  const RunConfig d = load_run_config_from_string(with_robot(head), "ok.yaml", ".", kRobots);
  EXPECT_TRUE(std::isinf(d.loop.limits.slider_speed_max_m_s));  // huang2025 states no speed limit
  EXPECT_TRUE(d.plant.end_stops.enabled);
}

// Issue #18, defect 1: rate columns that contradict the positions (a ddz
// 10× too large) are refused with the row and column; consistent ones
// sampled at 100 per period pass.
TEST(RunConfig, CsvRatesThatContradictThePositionsAreRefused) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pkm_run_config_rates";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, double ddz_factor, double dbeta_offset, double last_ddz_offset = 0) {
    std::ofstream csv(dir / name);
    csv.precision(17);
    csv << "t,z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta\n";
    const double w = 2 * std::numbers::pi;  // 1 Hz, 100 samples per period
    for (int k = 0; k <= 200; ++k) {
      const double t = 0.01 * k;
      const double offset = k == 200 ? last_ddz_offset : 0.0;
      csv << t << "," << 0.01 * std::sin(w * t) << "," << 0.05 * std::cos(w * t) << ",0," << 0.01 * w * std::cos(w * t)
          << "," << -0.05 * w * std::sin(w * t) << "," << dbeta_offset << "," << -ddz_factor * 0.01 * w * w * std::sin(w * t) + offset
          << "," << -0.05 * w * w * std::cos(w * t) << ",0\n";
    }
  };
  write("good.csv", 1.0, 0.0);
  write("ddz.csv", 10.0, 0.0);
  write("dbeta.csv", 1.0, 0.3);
  // The last row's rates are what the reference holds after the table ends:
  // checked too (one-sided differences; found in review).
  write("last.csv", 1.0, 0.0, 1.0);  // 1 m/s² off in the last row only
  const auto run = [&](const std::string& csv) {
    return "robot: huang2025\ntrajectory: {type: csv, file: " + csv + "}\ncontroller: {type: decoupling}\n";
  };
  EXPECT_NO_THROW(load_run_config_from_string(run("good.csv"), "r.yaml", dir.string(), kRobots));
  for (const auto& [csv, column] :
       {std::pair{"ddz.csv", "'ddz'"}, std::pair{"dbeta.csv", "'dbeta'"}, std::pair{"last.csv", "'ddz'"}}) {
    try {
      load_run_config_from_string(run(csv), "r.yaml", dir.string(), kRobots);
      ADD_FAILURE() << csv << " accepted";
    } catch (const RunConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("column ") + column + " = "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("contradicts"), std::string::npos) << e.what();
    }
  }
}

// fuzz_run_file (on the merged code, 2026-12-22): a robot name the file system
// refuses (longer than NAME_MAX) let std::filesystem::filesystem_error escape
// the loader; it is the robot file's error naming the file now.
TEST(RunConfig, ARobotNameTheFileSystemRefusesIsARobotFileError) {
  const std::string name(5000, 'r');
  EXPECT_THROW(load_run_config_from_string("robot: " + name + "\ntrajectory: {type: hold}\ncontroller: {type: decoupling}\n",
                                           "r.yaml", ".", kRobots),
               io::RobotFileError);
}

// fuzz_run_file found that a bad number as the second or third value of
// initial_pose aborted a build with asserts on (the error unwound through an
// Eigen comma initializer, whose destructor asserts on too few coefficients)
// instead of naming the key. The asan stage runs this with asserts on.
TEST(RunConfig, BadInitialPoseNumberIsAnErrorNotAnAbort) {
  const std::string rest = "trajectory: {type: hold}\ncontroller: {type: decoupling}\n";
  expect_error(with_robot("initial_pose: {z: 0.15, alpha: 0.01, beta: 0.x1}\n" + rest), "initial_pose.beta", 2);
  expect_error(with_robot("initial_pose: {z: 0.15, alpha_deg: [1]}\n" + rest), "initial_pose.alpha_deg", 2);
  expect_error("robot: minh2020\ninitial_pose: {x: 0, y: oops, z: -0.3}\n" + rest, "initial_pose.y", 2);
}

// fuzz_run_file found `controller:` given a scalar escaping as yaml-cpp's
// BadSubscript (a key looked up in a scalar) instead of a RunConfigError.
TEST(RunConfig, ASectionThatIsNotAMappingIsAnError) {
  expect_error(with_robot("trajectory: {type: hold}\ncontroller: sliding_mode\n"), "controller", 3);
  expect_error(with_robot("trajectory: {type: hold}\ncontroller:\n  typed 8)\n  e C q + G)\n"), "controller", 4);
  expect_error(with_robot("trajectory: hold\ncontroller: {type: decoupling}\n"), "trajectory", 2);
  expect_error(with_robot("trajectory: [hold]\ncontroller: {type: decoupling}\n"), "trajectory", 2);
}

// fuzz_run_file (UBSan float-cast-overflow): an integer setting far outside its
// type (timing.max_catch_up: 1e300) was cast to int with undefined behaviour.
// The integer settings are whole numbers in a range now; the watchdog at most an hour.
TEST(RunConfig, IntegerSettingsAreWholeNumbersInTheirRange) {
  const std::string head = "robot: huang2025\ntrajectory: {type: hold}\n";
  const std::string controller = "controller: {type: decoupling}\n";
  const auto expect_key = [&](const std::string& body, const std::string& key, const std::string& words) {
    try {
      (void)load_run_config_from_string(head + body, "t.yaml", ".", kRobots);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const RunConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect_key(controller + "timing: {max_catch_up: 1e300}\n", "timing.max_catch_up", "whole number in 0..1000000");
  expect_key(controller + "timing: {cpu: -1e300}\n", "timing.cpu", "whole number in -1..1023");
  expect_key(controller + "timing: {fifo_priority: 1e10}\n", "timing.fifo_priority", "0..99");
  expect_key(controller + "timing: {fifo_priority: 2.5}\n", "timing.fifo_priority", "whole number");
  expect_key(controller + "plant: {substeps: 1e300}\n", "plant.substeps", "1..10000");
  expect_key(controller + "plant: {seed: -1}\n", "plant.seed", "whole number");
  expect_key("controller: {type: decoupling, watchdog_timeout: 1e300}\n", "controller.watchdog_timeout", "3600 s");
  const RunConfig c = load_run_config_from_string(
      head + controller + "plant: {substeps: 4, seed: 7}\ntiming: {cpu: 1, fifo_priority: 99, max_catch_up: 0}\n",
      "t.yaml", ".", kRobots);
  EXPECT_EQ(c.plant.substeps, 4);
  EXPECT_EQ(c.plant.seed, 7u);
  EXPECT_EQ(c.realtime.cpu, 1);
  EXPECT_EQ(c.realtime.fifo_priority, 99);
  EXPECT_EQ(c.schedule.max_catch_up, 0);
}

// trajectory {type: csv}: the table's own rates when it has them (a `pkm
// excite` output), central differences otherwise; a missing column is named.
TEST(RunConfig, CsvTrajectoryReadsTheTable) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pkm_run_config_csv";
  std::filesystem::create_directories(dir);
  {
    std::ofstream with_rates(dir / "rates.csv");
    with_rates << "t,z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta,h1\n";
    for (int k = 0; k <= 10; ++k) {
      const double t = 0.1 * k;
      // z = t², α = 0.1 t, β = 0: rates written exactly, then a junk column.
      with_rates << t << "," << t * t << "," << 0.1 * t << ",0," << 2 * t << ",0.1,0,2,0,0,7\n";
    }
    std::ofstream positions(dir / "positions.csv");
    positions << "t,z,alpha,beta\n";
    for (int k = 0; k <= 10; ++k) positions << 0.1 * k << "," << 0.5 * 0.1 * k << ",0,0\n";
    std::ofstream bad(dir / "bad.csv");
    bad << "t,z,beta\n0,0,0\n1,0,0\n";
  }
  const std::string body = "controller: {type: decoupling}\ntrajectory: {type: csv, file: ";
  const RunConfig a = load_run_config_from_string(with_robot(body + "rates.csv}\n"), "a.yaml", dir.string(), kRobots);
  EXPECT_EQ(a.trajectory_type, "csv");
  const control::TrajectorySample s = a.loop.trajectory.sample(0.55);
  EXPECT_NEAR(s.q[0], 0.5 * (0.25 + 0.36), 1e-12);  // linear between rows
  EXPECT_NEAR(s.qd[0], 1.1, 1e-12);
  EXPECT_NEAR(s.qdd[0], 2.0, 1e-12);
  EXPECT_NEAR(s.qd[1], 0.1, 1e-12);
  const RunConfig b =
      load_run_config_from_string(with_robot(body + "positions.csv}\n"), "b.yaml", dir.string(), kRobots);
  EXPECT_NEAR(b.loop.trajectory.sample(0.5).qd[0], 0.5, 1e-12);  // differentiated
  try {
    load_run_config_from_string(with_robot(body + "bad.csv}\n"), "c.yaml", dir.string(), kRobots);
    FAIL() << "expected RunConfigError";
  } catch (const RunConfigError& e) {
    EXPECT_EQ(e.key(), "trajectory.file");
    EXPECT_NE(std::string(e.what()).find("alpha"), std::string::npos) << e.what();
  }
  expect_error(with_robot("controller: {type: decoupling}\ntrajectory: {type: csv}\n"), "trajectory.file", 3);
}

// plant.robot: the simulated plant's robot file, resolved like `robot`
// (relative to the run file, then a name in config/robots); the controller
// keeps `robot`; the same geometry and drive units are required.
TEST(RunConfig, PlantRobotIsThePlantsTheControllerKeepsTheTopLevelRobot) {
  const std::string body = "trajectory: {type: hold}\ncontroller: {type: decoupling}\n";
  const RunConfig c =
      load_run_config_from_string(with_robot(body + "plant: {robot: huang2025-actual, friction: true}\n"), "a.yaml",
                                  ".", kRobots);
  ASSERT_TRUE(c.plant.robot.has_value());
  EXPECT_EQ(c.plant.robot->name, "huang2025-actual");
  EXPECT_DOUBLE_EQ(c.plant.robot->prs3.payload.mass_kg, 1.245);
  EXPECT_EQ(c.plant.robot->prs3.friction.prismatic.law, FrictionLaw::kCoulombViscousStatic);
  EXPECT_EQ(c.robot.name, "huang2025");
  EXPECT_EQ(c.robot.prs3.payload.mass_kg, 0.0);
  EXPECT_FALSE(load_run_config_from_string(with_robot(body), "b.yaml", ".", kRobots).plant.robot.has_value());

  // Relative to the run file first: a robot file beside it.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "plant_robot";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(test::source_path("config/robots/huang2025.yaml"), dir / "bench.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "bench.yaml", std::ios::app) << "# beside the run file\n";
  const RunConfig d = load_run_config_from_string(with_robot(body + "plant: {robot: bench.yaml}\n"), "c.yaml",
                                                  dir.string(), kRobots);
  ASSERT_TRUE(d.plant.robot.has_value());
  EXPECT_EQ(d.plant.robot->source_path, (dir / "bench.yaml").string());

  // Another machine: the first differing key is named, on plant.robot's line.
  std::string text;
  {
    std::ifstream in(test::source_path("config/robots/huang2025.yaml"));
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string rod = "rod_length: 0.300";
  ASSERT_NE(text.find(rod), std::string::npos);
  text.replace(text.find(rod), rod.size(), "rod_length: 0.310");
  std::ofstream(dir / "longer-rods.yaml") << text;
  try {
    (void)load_run_config_from_string(with_robot(body + "plant:\n  friction: true\n  robot: longer-rods.yaml\n"),
                                      "bad.yaml", dir.string(), kRobots);
    FAIL() << "a plant robot with other rods was accepted";
  } catch (const RunConfigError& e) {
    EXPECT_EQ(e.key(), "plant.robot");
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml:6"), std::string::npos) << what;
    EXPECT_NE(what.find("rod_length"), std::string::npos) << what;
    EXPECT_NE(what.find("0.31 m against 0.3 m"), std::string::npos) << what;
  }
  expect_error(with_robot(body + "plant: {robot: chen2021}\n"), "plant.robot", 4);  // rotation chart, radii, rods
  EXPECT_THROW((void)load_run_config_from_string(with_robot(body + "plant: {robot: no-such-robot}\n"), "x.yaml", ".",
                                                 kRobots),
               io::RobotFileError);
  // The delta has no plant robot.
  expect_error("robot: minh2020\ntrajectory: {type: hold}\ncontroller: {type: joint_pid}\nplant: {robot: minh2020}\n",
               "plant.robot", 4);
}

}  // namespace
}  // namespace pkm::runs

namespace pkm::runs {
namespace {

// estimator: {type, bandwidth, disturbance, latency_periods} (docs/control.md).
TEST(RunConfig, EstimatorSectionSelectsTheModelObserver) {
  const RunConfig ab = load_run_config_from_string(
      "robot: huang2025\ntrajectory: {type: hold}\ncontroller: {type: decoupling}\n", "t.yaml", ".", kRobots);
  EXPECT_EQ(ab.loop.estimator.kind, control::EstimatorKind::kAlphaBeta);
  const RunConfig mo = load_run_config_from_string(
      "robot: huang2025\ntrajectory: {type: hold}\ncontroller: {type: decoupling}\n"
      "estimator: {type: model_observer, bandwidth: 150, disturbance: true, latency_periods: 1}\n",
      "t.yaml", ".", kRobots);
  EXPECT_EQ(mo.loop.estimator.kind, control::EstimatorKind::kModelObserver);
  EXPECT_EQ(mo.loop.estimator.bandwidth_rad_s, 150.0);
  EXPECT_TRUE(mo.loop.estimator.estimate_disturbance);
  EXPECT_EQ(mo.loop.estimator.latency_periods, 1);
}

TEST(RunConfig, EstimatorErrorsNameTheKey) {
  const std::string head = "robot: huang2025\ntrajectory: {type: hold}\ncontroller: {type: decoupling}\n";
  const auto expect_key = [&](const std::string& tail, const std::string& key) {
    try {
      (void)load_run_config_from_string(head + tail, "t.yaml", ".", kRobots);
      ADD_FAILURE() << "accepted: " << tail;
    } catch (const RunConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  expect_key("estimator: {type: kalman}\n", "estimator.type");
  expect_key("estimator: {type: model_observer, latency_periods: 2}\n", "estimator.latency_periods");
  expect_key("estimator: {type: alpha_beta, disturbance: true}\n", "estimator.disturbance");
  expect_key("estimator: {type: model_observer, bandwidth: -1}\n", "estimator.bandwidth");
  expect_key("estimator: {type: model_observer, gain: 1}\n", "estimator.gain");
  expect_key("plant: {drive_path: {latency: true}}\n", "plant.drive_path.latency");
  expect_key("timing: {inject_overrun_every: 2.5}\n", "timing.inject_overrun_every");
}

// Issue #18, defects 3, 4 and 7: duplicate keys, an unbounded stack prefault,
// a run longer than the cycle count can hold.
TEST(RunConfig, DuplicateKeysOversizedPrefaultAndEndlessRunsAreRefused) {
  const std::string head = "robot: huang2025\ntrajectory: {type: hold}\n";
  const auto expect_key = [&](const std::string& body, const std::string& key, const std::string& words) {
    try {
      (void)load_run_config_from_string(head + body, "t.yaml", ".", kRobots);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const RunConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  expect_key("controller: {type: decoupling}\ncontroller: {type: joint_pid, kp: 1}\n", "controller",
             "duplicate key (first at line 3)");
  expect_key("controller:\n  type: sliding_mode\n  c: 10\n  c: 20\n", "controller.c", "duplicate key");
  expect_key("controller: {type: decoupling}\ntiming: {prefault_stack_kib: 8192}\n", "timing.prefault_stack_kib",
             "0..4096");
  expect_key("controller: {type: decoupling}\ntiming: {prefault_stack_kib: -1}\n", "timing.prefault_stack_kib",
             "0..4096");
  expect_key("controller: {type: decoupling}\nduration: 1e16\n", "duration", "cycles");
  expect_key("controller: {type: decoupling}\nduration: .nan\n", "duration", "finite");
  EXPECT_TRUE(run_length_problem(1e5, 1000).empty());
  EXPECT_FALSE(run_length_problem(1e5 + 1, 1000).empty());
  EXPECT_FALSE(run_length_problem(std::numeric_limits<double>::infinity(), 1000).empty());
}

// Issue #18, defect 11 (and a NaN in a table): rate columns are all or none,
// every value finite.
TEST(RunConfig, CsvTrajectoryRatesAreAllOrNoneAndEveryValueFinite) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "pkm_run_config_rates";
  std::filesystem::create_directories(dir);
  const auto load = [&](const std::string& csv_text) {
    std::ofstream(dir / "traj.csv") << csv_text;
    return load_run_config_from_string(
        "robot: huang2025\ntrajectory: {type: csv, file: traj.csv}\ncontroller: {type: decoupling}\n",
        (dir / "t.yaml").string(), dir.string(), kRobots);
  };
  EXPECT_NO_THROW(load("t,z,alpha,beta\n0,0,0,0\n1,0.001,0,0\n"));
  for (const char* bad : {"t,z,alpha,beta,dz,dalpha,dbeta\n0,0,0,0,nan,0,0\n1,0.001,0,0,0,0,0\n",
                          "t,z,alpha,beta,ddz\n0,0,0,0,1\n1,0.001,0,0,1\n",
                          "t,z,alpha,beta\n0,0,0,0\n1,nan,0,0\n",
                          "t,z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta\n0,0,0,0,nan,0,0,0,0,0\n"
                          "1,0.001,0,0,0,0,0,0,0,0\n"}) {
    try {
      (void)load(bad);
      ADD_FAILURE() << "accepted:\n" << bad;
    } catch (const RunConfigError& e) {
      EXPECT_EQ(e.key(), "trajectory.file") << e.what();
    }
  }
}

TEST(RunConfig, DrivePathAndInjectedOverrunsReachTheRun) {
  const RunConfig c = load_run_config_from_string(
      "robot: huang2025\ntrajectory: {type: hold}\ncontroller: {type: decoupling}\n"
      "plant: {drive_path: {permille_torque: true, feedback_latency: true}}\ntiming: {inject_overrun_every: 100}\n",
      "t.yaml", ".", kRobots);
  EXPECT_TRUE(c.plant.permille_torque);
  EXPECT_TRUE(c.plant.feedback_latency);
  EXPECT_EQ(c.inject_overrun_every, 100u);
}

}  // namespace
}  // namespace pkm::runs
