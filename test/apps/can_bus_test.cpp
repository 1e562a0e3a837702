/// \file can_bus_test.cpp
/// `pkm run --plant can --bus FILE` and `pkm drive-sim --bus FILE` as an
/// integrator uses them (issue #17): the shipped bus files other than today's
/// — three CSP drives at nodes 11–13 (config/buses/drive-sim-csp.yaml) and
/// three CSV drives at nodes 21–23 with incremental encoders that home on a
/// switch (drive-sim-csv-homing.yaml) — end to end in lock-step, and the
/// start-up refusals: a drive that lacks the configured mode, a homing that
/// times out, encoder heights that are not the run's start, an encoder offset
/// that makes no assembled pose. Each refusal is a clear message, exit 2, in
/// bounded time. And `pkm can-scan` on the CSP bus lists nodes 11–13.
///
/// What "tracks" means here is the bound of the CST test (can_run_test.cpp,
/// claim 3): against the pure simulation of the same run file the RMS error per
/// axis differs by at most 2·max_k |e_k+1 − e_k| of the simulated error. The
/// CSP/CSV drives add one more rounding (the set-point in counts) and the
/// velocity prediction of the set-point conversion (can/inner_loop.hpp), both
/// below that bound. The homed machine is switched on 0.5 mm below the run's
/// start and homes up onto switches at the start's slider heights.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "drive_sim_process.hpp"
#include "pkm/io/csv.hpp"
#include "run_pkm.hpp"
#include "test_data.hpp"

namespace pkm::app {
namespace {

namespace fs = std::filesystem;

const std::string kRunFile = pkm::test::source_path("config/runs/huang2025-smc.yaml");
const std::string kCspBus = pkm::test::source_path("config/buses/drive-sim-csp.yaml");
const std::string kCsvBus = pkm::test::source_path("config/buses/drive-sim-csv-homing.yaml");

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(PKM_APP_TEST_WORK_DIR) / "can_bus" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

test::RunResult pkm(const std::vector<std::string>& args, const fs::path& dir) {
  return test::run_binary(PKM_BINARY, args, dir, "timeout 60 ");
}

/// drive-sim at the run file's start (z = 1 mm, level) with `extra` arguments.
test::DriveSimProcess drive_sim(const std::vector<std::string>& extra) {
  std::vector<std::string> args{"--z", "0.001"};
  args.insert(args.end(), extra.begin(), extra.end());
  return test::DriveSimProcess(PKM_BINARY, args);
}

const std::array<std::string, 3> kAxes{"z", "alpha", "beta"};

/// RMS of e_<axis> over the rows with t ≥ t0, and max |e_k+1 − e_k| there.
struct ErrorStats {
  double rms{0}, max_step{0};
};
ErrorStats stats(const io::CsvTable& t, int axis, double t0) {
  const std::size_t c = t.column("e_" + kAxes[axis]), tc = t.column("t");
  ErrorStats s;
  std::size_t n = 0;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    if (t.rows[k][tc] < t0 - 1e-9) continue;
    s.rms += t.rows[k][c] * t.rows[k][c];
    ++n;
    if (k + 1 < t.rows.size()) s.max_step = std::max(s.max_step, std::abs(t.rows[k + 1][c] - t.rows[k][c]));
  }
  s.rms = std::sqrt(s.rms / static_cast<double>(n));
  return s;
}

/// The pure simulation of the run file (ode plant, lock-step, 3 s), once.
const io::CsvTable& simulated() {
  static const io::CsvTable table = [] {
    const fs::path dir = work_dir("simulated");
    const test::RunResult r = pkm({"run", "--config", kRunFile, "--plant", "ode", "--lockstep", "--duration", "3",
                                   "--out", (dir / "sim.csv").string()},
                                  dir);
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    return io::read_csv((dir / "sim.csv").string());
  }();
  return table;
}

void expect_tracks_like_the_simulation(const io::CsvTable& can, double t0, const std::string& what) {
  ASSERT_EQ(can.rows.size(), 3001u);
  const std::size_t stop = can.column("stop_reason");
  for (const auto& row : can.rows) ASSERT_EQ(row[stop], 0);
  for (int a = 0; a < 3; ++a) {
    const ErrorStats c = stats(can, a, t0), s = stats(simulated(), a, t0);
    const double bound = 2 * s.max_step;
    std::printf("%s RMS e_%-5s (t >= %.1f s) CAN %.6g, simulation %.6g, difference %+.3g, bound %.3g (SI)\n",
                what.c_str(), kAxes[a].c_str(), t0, c.rms, s.rms, c.rms - s.rms, bound);
    EXPECT_LE(std::abs(c.rms - s.rms), bound) << what << " " << kAxes[a];
  }
}

TEST(CanBus, TheDriveSimBusFileIsTodaysSetupBitForBit) {
  // config/buses/drive-sim.yaml spells out the default bus: the same run, every
  // column but the wall-clock ones equal.
  const std::string bus = pkm::test::source_path("config/buses/drive-sim.yaml");
  std::array<io::CsvTable, 2> csv;
  for (int with_bus = 0; with_bus < 2; ++with_bus) {
    const fs::path dir = work_dir(with_bus ? "cst_bus" : "cst_default");
    const test::DriveSimProcess sim = drive_sim(with_bus ? std::vector<std::string>{"--bus", bus} : std::vector<std::string>{});
    ASSERT_GT(sim.port(), 0) << sim.banner();
    std::vector<std::string> args{"run", "--config", kRunFile, "--plant", "can", "--can", sim.url(), "--lockstep",
                                  "--duration", "1", "--out", (dir / "can.csv").string()};
    if (with_bus) args.insert(args.end(), {"--bus", bus});
    const test::RunResult r = pkm(args, dir);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    csv[with_bus] = io::read_csv((dir / "can.csv").string());
  }
  ASSERT_EQ(csv[0].columns, csv[1].columns);
  ASSERT_EQ(csv[0].rows.size(), csv[1].rows.size());
  std::size_t compared = 0;
  for (std::size_t c = 0; c < csv[0].columns.size(); ++c) {
    const std::string& name = csv[0].columns[c];
    if (name == "wake_latency_us" || name == "compute_us") continue;
    for (std::size_t k = 0; k < csv[0].rows.size(); ++k) {
      const double a = csv[0].rows[k][c], b = csv[1].rows[k][c];
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << name << " at row " << k << ": " << a << " vs " << b;
      ++compared;
    }
  }
  EXPECT_GT(compared, 30'000u);
}

TEST(CanBus, CspDrivesAtNodes11To13TrackLikeThePureSimulation) {
  const fs::path dir = work_dir("csp");
  const test::DriveSimProcess sim = drive_sim({"--bus", kCspBus});
  ASSERT_GT(sim.port(), 0) << sim.banner();
  EXPECT_NE(sim.banner().find("nodes 11, 12, 13; csp, csp, csp"), std::string::npos) << sim.banner();
  const test::RunResult r = pkm({"run", "--config", kRunFile, "--plant", "can", "--bus", kCspBus, "--can", sim.url(),
                                 "--lockstep", "--out", (dir / "can.csv").string()},
                                dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("slider 0: node 11, csp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("slider 2: node 13, csp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("start-up check passed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("dropped cycles: 0"), std::string::npos) << r.out;
  expect_tracks_like_the_simulation(io::read_csv((dir / "can.csv").string()), 0.0, "csp");
}

TEST(CanBus, CsvDrivesHomeOnTheirSwitchesThenTrackLikeThePureSimulation) {
  const fs::path dir = work_dir("csv_homing");
  const test::DriveSimProcess sim(PKM_BINARY, {"--bus", kCsvBus, "--z", "0.0005"});  // 0.5 mm below the switches
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const test::RunResult r = pkm({"run", "--config", kRunFile, "--plant", "can", "--bus", kCsvBus, "--can", sim.url(),
                                 "--lockstep", "--out", (dir / "can.csv").string()},
                                dir);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("slider 1: node 22, csv, homed (0x6098 method 19)"), std::string::npos) << r.out;
  // Homed onto the switches: the encoders give the run's start, z = 1 mm (to the search's last step).
  const std::smatch m = [&] {
    std::smatch s;
    std::regex_search(r.out, s, std::regex("start pose from the encoders: z ([0-9.]+) mm"));
    return s;
  }();
  ASSERT_EQ(m.size(), 2u) << r.out;
  EXPECT_NEAR(std::stod(m[1]), 1.0, 0.01) << r.out;
  expect_tracks_like_the_simulation(io::read_csv((dir / "can.csv").string()), 0.0, "csv+homing");
}

TEST(CanBus, ADriveWithoutTheConfiguredModeIsRefusedNamingTheDriveAndTheObject) {
  const test::DriveSimProcess sim = drive_sim({"--bus", kCspBus, "--supported-modes", "0x200"});
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const test::RunResult r =
      pkm({"run", "--config", kRunFile, "--plant", "can", "--bus", kCspBus, "--can", sim.url()}, work_dir("mode"));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("axis [012] \\(node 1[123]\\): mode of operation not supported by "
                                                 "the drive: 0x6502 = 0x00000200 lacks bit 7")))
      << r.err;
  EXPECT_NE(r.err.find("CSP"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanBus, AHomingThatTimesOutIsRefusedWithTheReason) {
  // The CSV bus with a 0.5 s homing timeout, and drives whose home switch never triggers.
  const fs::path dir = work_dir("homing_timeout");
  std::ifstream in(kCsvBus);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex("timeout_s: 5"), "timeout_s: 0.5");
  text = std::regex_replace(text, std::regex("\\.\\./eds/"), pkm::test::source_path("config/eds") + "/");
  const fs::path bus = dir / "bus.yaml";
  std::ofstream(bus) << text;
  const test::DriveSimProcess sim = drive_sim({"--bus", bus.string(), "--no-home-switch"});
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const test::RunResult r =
      pkm({"run", "--config", kRunFile, "--plant", "can", "--bus", bus.string(), "--can", sim.url()}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("homing not attained in time (0x6098 method 19"), std::string::npos) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("axis [012] \\(node 2[123]\\): homing not attained"))) << r.err;
  EXPECT_GT(r.seconds, 0.5);
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanBus, HeightsThatAreNotTheRunsStartAreRefusedBeforeAnyEnable) {
  // drive-sim's machine stands 20 mm higher than the run file's initial pose.
  const test::DriveSimProcess sim(PKM_BINARY, {"--z", "0.021"});
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const test::RunResult r = pkm({"run", "--config", kRunFile, "--plant", "can", "--can", sim.url()}, work_dir("pose"));
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("CAN start-up refused before enabling"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("20.000 mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the machine is not where the run starts"), std::string::npos) << r.err;
  // Every drive is listed in Switch on disabled: none was enabled.
  std::size_t disabled = 0;
  for (std::size_t at = r.err.find("402 'Switch on disabled'"); at != std::string::npos;
       at = r.err.find("402 'Switch on disabled'", at + 1))
    ++disabled;
  EXPECT_EQ(disabled, 3u) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanBus, AnOffsetThatGivesNoAssembledPoseIsRefused) {
  // The run's bus puts slider 0 half a metre off what its drive reports.
  const fs::path dir = work_dir("offset");
  const fs::path bus = dir / "bus.yaml";
  std::ofstream(bus) << "axes:\n"
                        "  - {node_id: 1, slider: 0, mode: cst, position_offset_m: 0.5}\n"
                        "  - {node_id: 2, slider: 1, mode: cst}\n"
                        "  - {node_id: 3, slider: 2, mode: cst}\n";
  const test::DriveSimProcess sim = drive_sim({});
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const test::RunResult r =
      pkm({"run", "--config", kRunFile, "--plant", "can", "--bus", bus.string(), "--can", sim.url()}, dir);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("CAN start-up refused before enabling"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the encoder offsets or homing in " + bus.string()), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanBus, CanScanListsTheNodesOfTheCspBus) {
  const test::DriveSimProcess sim = drive_sim({"--bus", kCspBus});
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const test::RunResult r = pkm({"can-scan", "--can", sim.url()}, work_dir("scan"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  std::vector<std::string> nodes;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("node ", 0) == 0) nodes.push_back(line.substr(0, line.find(':')));
  EXPECT_EQ(nodes, (std::vector<std::string>{"node 11", "node 12", "node 13"})) << r.out;
  EXPECT_NE(r.out.find("modes csp csv cst hm"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pkm::app
