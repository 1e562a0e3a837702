/// \file can_run_test.cpp
/// `pkm run --plant can` as a user runs it: against `pkm drive-sim` on a free
/// loopback port (socketcand raw mode over TCP), in lock-step, on the
/// huang2025 sliding-mode run file; and the ways it must fail — no --can,
/// nothing listening, a bus without drives — each with a clear message, a
/// non-zero exit and in bounded time.
///
/// What the lock-step run must show, from its CSV:
///  1. no dropped cycles: 3001 rows, cycle 0…3000 and t = k·T without a gap,
///     no late cycle, no skipped slot, no stop; no plant truth (NaN);
///  2. it *is* the simulated loop seen through the drives, exactly: an
///     in-process run of the same loop on the same simulated machine as
///     drive-sim, with the drives' torque in ‰ of rated (rounded, clamped at
///     0x6072), int32 encoder counts and CiA 402 synchronous PDOs (the TPDO is
///     sampled at the SYNC that applies the new torque, so cycle k sees the
///     pose of cycle k − 1) and the enable preload reproduces every e_*, h*
///     and F* of the CSV to print precision — nothing else happens on the wire;
///  3. against the pure simulation (`pkm run --plant ode`, the run file as it
///     is) the RMS error per axis differs by at most 2·max_k |e_k+1 − e_k|
///     (simulated error): two periods of the error's fastest change — one for
///     the PDO feedback latency the pure simulation does not have, one for a
///     switching instant of the sign-function sliding mode moved by a ‰ of
///     torque or a count (first-order timing model, docs/canopen.md).

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "pkm/can/socketcand_server.hpp"
#include "pkm/can/units.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "pkm/rt/session.hpp"
#include "pkm/runs/run_config.hpp"
#include "drive_sim_process.hpp"
#include "pkm/sim/plant.hpp"
#include "run_pkm.hpp"
#include "test_data.hpp"

extern char** environ;

namespace pkm::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kRunFile = pkm::test::source_path("config/runs/huang2025-smc.yaml");

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(PKM_APP_TEST_WORK_DIR) / "can_run" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using test::RunResult;
using test::shell_quote;
using test::slurp;

/// Runs `pkm args...` to completion (killed after 60 s), stdout/stderr to files in `dir`.
RunResult pkm(const std::vector<std::string>& args, const fs::path& dir) {
  return test::run_binary(PKM_BINARY, args, dir, "timeout 60 ");
}

/// `pkm drive-sim` in the background on a free loopback port (drive_sim_process.hpp).
/// Started at the pose q0 (z m, alpha rad, beta rad).
class DriveSim : public test::DriveSimProcess {
 public:
  explicit DriveSim(const Vec3<double>& q0, const std::vector<std::string>& extra = {})
      : DriveSimProcess(PKM_BINARY, pose_arguments(q0, extra)) {}

 private:
  static std::vector<std::string> pose_arguments(const Vec3<double>& q0, const std::vector<std::string>& extra) {
    char z[64], a[64], b[64];
    std::snprintf(z, sizeof z, "%.17g", q0[0]);
    std::snprintf(a, sizeof a, "%.17g", q0[1] * 180 / std::numbers::pi);
    std::snprintf(b, sizeof b, "%.17g", q0[2] * 180 / std::numbers::pi);
    std::vector<std::string> args{"--z", z, "--alpha-deg", a, "--beta-deg", b};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
};

// --- the in-process model of the drive path (claim 2) ---------------------------

/// pkm::sim::Plant as `pkm drive-sim` runs it (RK4 on the minimal ODE, no
/// encoder noise), seen through CiA 402 CST drives on a SYNC bus the way
/// `pkm run --plant can` drives them: forces → ‰ of rated (rounded, clamped
/// at 0x6072) → force; positions → int32 counts; one SYNC per advance(),
/// which steps the machine with the torque applied at the previous SYNC, then
/// applies the new one and samples the TPDO; read() returns the last TPDO.
/// Start-up as the master does it: the enable SYNC applies the preload (the
/// holding force at the encoder pose, from the controller's model), then one
/// more enabling SYNC steps with it before the loop's first cycle.
/// `permille` / `latency` off give the ideal drive (force as commanded; the
/// pose after the step, i.e. no PDO latency) for the decomposition.
class DrivePathPlant final : public rt::Plant {
 public:
  DrivePathPlant(const runs::RunConfig& cfg, bool permille, bool latency)
      : controller_(cfg.robot.prs3), permille_(permille), latency_(latency) {
    sim::PlantOptions po;  // = drive_sim.cpp
    po.method = sim::Method::kOde;
    po.encoder_noise = false;
    plant_ = std::make_unique<sim::Plant>(cfg.robot.prs3, po);
    if (plant_->reset(cfg.initial_pose) != sim::SimStatus::kOk) throw std::runtime_error("model: reset");
    drive_ = can::DriveUnits(plant_->model());  // = drive_sim.cpp
    master_ = can::DriveUnits(controller_, can::DriveUnits::permille_limit_for_force(
                                               controller_, cfg.loop.limits.force_max_N));
    sample();
    if (latency_) {
      // Enable SYNC: preload applied, no step (the machine is held until then).
      applied_ = torque(hold_force());
      // One more enabling SYNC: a step with the preload, the preload again.
      step(applied_);
      sample();
    }
  }
  void read(rt::SensorFrame& s) override {
    s.encoder_counts = tpdo_;
    s.use_heights = false;
    s.use_rates = false;
  }
  void write(const Vec3<double>& F) override { pending_ = torque(F); }
  rt::PlantStatus advance(double dt_s) override {
    step(latency_ ? applied_ : pending_, dt_s);
    sample();
    applied_ = pending_;
    return rt::PlantStatus::kOk;
  }
  Vec3<double> true_pose() const override { return plant_->state().q; }

 private:
  void step(const Vec3<double>& F, double dt_s = 1e-3) {
    sim::SensorReadings r;
    if (!sim::is_usable(plant_->step(F, dt_s, r))) ADD_FAILURE() << "the drive-path model plant faulted";
  }
  void sample() {
    for (int i = 0; i < 3; ++i) tpdo_[i] = drive_.counts_from_position(plant_->state().h_m[i]);
  }
  Vec3<double> torque(const Vec3<double>& F) const {
    if (!permille_) return F;
    Vec3<double> G;
    for (int i = 0; i < 3; ++i) {
      const std::int16_t lim = static_cast<std::int16_t>(master_.max_torque_permille());
      std::int16_t pm = master_.permille_from_force(F[i]);
      pm = pm > lim ? lim : (pm < -lim ? static_cast<std::int16_t>(-lim) : pm);
      G[i] = drive_.force_from_permille(pm);
    }
    return G;
  }
  /// = the preload of `pkm run --plant can` (can::holding_force_preload): the
  /// forces that hold the controller's model at rest at the encoder heights.
  Vec3<double> hold_force() const {
    Vec3<double> h;
    for (int i = 0; i < 3; ++i) h[i] = master_.position_from_counts_m(static_cast<std::int32_t>(tpdo_[i]));
    Vec3<double> F = Vec3<double>::Zero();
    if (prs3::compute_holding_forces(controller_, h, F) != KinematicsStatus::kOk) F.setZero();
    return F;
  }

  prs3::Model<double> controller_;
  std::unique_ptr<sim::Plant> plant_;
  can::DriveUnits drive_, master_;
  bool permille_, latency_;
  std::array<std::int64_t, 3> tpdo_{};
  Vec3<double> applied_{Vec3<double>::Zero()}, pending_{Vec3<double>::Zero()};
};

std::vector<rt::CycleRecord> run_model(const runs::RunConfig& cfg, bool permille, bool latency) {
  rt::Prs3ControlLoop loop(prs3::Model<double>(cfg.robot.prs3), cfg.loop);
  DrivePathPlant plant(cfg, permille, latency);
  rt::SessionOptions so;
  so.schedule = cfg.schedule;
  so.duration_s = cfg.duration_s;
  std::vector<rt::CycleRecord> records;
  rt::run_session(loop, plant, so, [&](const rt::CycleRecord& r) { records.push_back(r); });
  return records;
}

const std::array<std::string, 3> kAxes{"z", "alpha", "beta"};
double display_scale(int axis) { return axis == 0 ? 1000 : 180 / std::numbers::pi; }  // mm, deg

Vec3<double> rms_error(const io::CsvTable& t) {
  Vec3<double> sum = Vec3<double>::Zero();
  for (int a = 0; a < 3; ++a) {
    const std::size_t c = t.column("e_" + kAxes[a]);
    for (const auto& row : t.rows) sum[a] += row[c] * row[c];
  }
  return (sum / static_cast<double>(t.rows.size())).cwiseSqrt();
}
Vec3<double> rms_error(const std::vector<rt::CycleRecord>& records) {
  Vec3<double> sum = Vec3<double>::Zero();
  for (const auto& r : records) sum += r.error.cwiseAbs2();
  return (sum / static_cast<double>(records.size())).cwiseSqrt();
}

// --- the lock-step run against drive-sim (claims 1–3) --------------------------

class CanRunLockstep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cfg_ = runs::load_run_config(kRunFile, {pkm::test::source_path("config/robots")});
    const fs::path dir = work_dir("lockstep");
    DriveSim sim(cfg_.initial_pose);
    ASSERT_GT(sim.port(), 0) << "drive-sim did not report its port: " << sim.banner();
    can_ = pkm({"run", "--config", kRunFile, "--plant", "can", "--can", sim.url(), "--lockstep", "--duration", "3",
                "--out", (dir / "can.csv").string()},
               dir);
    ASSERT_EQ(can_.exit_code, 0) << can_.out << can_.err;
    can_csv_ = io::read_csv((dir / "can.csv").string());
    const fs::path sdir = work_dir("simulated");
    sim_ = pkm({"run", "--config", kRunFile, "--plant", "ode", "--lockstep", "--duration", "3", "--out",
                (sdir / "sim.csv").string()},
               sdir);
    ASSERT_EQ(sim_.exit_code, 0) << sim_.out << sim_.err;
    sim_csv_ = io::read_csv((sdir / "sim.csv").string());
  }
  void SetUp() override {
    ASSERT_EQ(can_.exit_code, 0) << can_.out << can_.err;
    ASSERT_EQ(sim_.exit_code, 0) << sim_.out << sim_.err;
  }
  static runs::RunConfig cfg_;
  static RunResult can_, sim_;
  static io::CsvTable can_csv_, sim_csv_;
};
runs::RunConfig CanRunLockstep::cfg_;
RunResult CanRunLockstep::can_, CanRunLockstep::sim_;
io::CsvTable CanRunLockstep::can_csv_, CanRunLockstep::sim_csv_;

TEST_F(CanRunLockstep, HasNoDroppedCyclesAndNoPlantTruth) {
  const io::CsvTable& t = can_csv_;
  ASSERT_EQ(t.rows.size(), 3001u);
  const std::size_t cycle = t.column("cycle"), time = t.column("t"), late = t.column("late"),
                    skipped = t.column("skipped_before"), stop = t.column("stop_reason"), z_true = t.column("z_true");
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    ASSERT_EQ(t.rows[k][cycle], static_cast<double>(k));
    ASSERT_NEAR(t.rows[k][time], 1e-3 * static_cast<double>(k), 1e-9);
    ASSERT_EQ(t.rows[k][late], 0) << k;
    ASSERT_EQ(t.rows[k][skipped], 0) << k;
    ASSERT_EQ(t.rows[k][stop], 0) << k;
    ASSERT_TRUE(std::isnan(t.rows[k][z_true])) << k;
  }
  EXPECT_NE(can_.out.find("3001 cycles, 3001 SYNCs; dropped cycles: 0 (stale feedback 0, at most 0 in a row of the 2 "
                          "allowed; TPDO wait timeouts 0, skipped slots 0)"),
            std::string::npos)
      << can_.out;
  EXPECT_NE(can_.out.find("ESTIMATE from the encoders - reference"), std::string::npos) << can_.out;
  EXPECT_NE(can_.out.find("0 late cycles, 0 skipped slots"), std::string::npos) << can_.out;
  EXPECT_NE(can_.out.find("drives in quick stop after the run"), std::string::npos) << can_.out;
  std::printf("pkm run --plant can (lock-step, 3 s): %.2f s wall\n%s", can_.seconds, can_.out.c_str());
}

TEST_F(CanRunLockstep, IsTheSimulatedLoopThroughThePermilleTorqueCountsAndPdoLatencyExactly) {
  const std::vector<rt::CycleRecord> model = run_model(cfg_, true, true);
  const io::CsvTable& t = can_csv_;
  ASSERT_EQ(model.size(), t.rows.size());
  const std::array<std::string, 9> cols{"e_z", "e_alpha", "e_beta", "h1", "h2", "h3", "F1", "F2", "F3"};
  for (std::size_t k = 0; k < model.size(); ++k) {
    const rt::CycleRecord& r = model[k];
    const std::array<double, 9> want{r.error[0], r.error[1], r.error[2], r.h_m[0],    r.h_m[1],
                                     r.h_m[2],   r.force_N[0], r.force_N[1], r.force_N[2]};
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const double got = t.rows[k][t.column(cols[c])];
      // The CSV prints %.12g: equal to its last digit.
      ASSERT_NEAR(got, want[c], 1e-11 * std::max(1.0, std::abs(want[c]))) << cols[c] << " at cycle " << k;
    }
  }
  // What each ingredient does on its own (for the record; docs/canopen.md).
  const Vec3<double> ideal = rms_error(run_model(cfg_, false, false));
  const Vec3<double> permille = rms_error(run_model(cfg_, true, false));
  const Vec3<double> latency = rms_error(run_model(cfg_, false, true));
  const Vec3<double> both = rms_error(model);
  for (int a = 0; a < 3; ++a) {
    const double s = display_scale(a);
    std::printf("RMS e_%-5s ideal drives %.6g | ‰ + counts %.6g | PDO latency %.6g | both (= CAN) %.6g %s\n",
                kAxes[a].c_str(), ideal[a] * s, permille[a] * s, latency[a] * s, both[a] * s, a ? "deg" : "mm");
  }
}

TEST_F(CanRunLockstep, TracksLikeThePureSimulationWithinTwoPeriodsOfTiming) {
  const Vec3<double> rms_can = rms_error(can_csv_), rms_sim = rms_error(sim_csv_);
  for (int a = 0; a < 3; ++a) {
    const std::size_t c = sim_csv_.column("e_" + kAxes[a]);
    double max_step = 0;  // max_k |e_k+1 − e_k| of the simulated run = T · max |ė|
    for (std::size_t k = 0; k + 1 < sim_csv_.rows.size(); ++k)
      max_step = std::max(max_step, std::abs(sim_csv_.rows[k + 1][c] - sim_csv_.rows[k][c]));
    const double bound = 2 * max_step;
    const double s = display_scale(a);
    std::printf("RMS e_%-5s CAN %.6g, simulation %.6g, difference %+.3g (%+.2f %%), bound %.3g %s\n",
                kAxes[a].c_str(), rms_can[a] * s, rms_sim[a] * s, (rms_can[a] - rms_sim[a]) * s,
                100 * (rms_can[a] - rms_sim[a]) / rms_sim[a], bound * s, a ? "deg" : "mm");
    EXPECT_LE(std::abs(rms_can[a] - rms_sim[a]), bound) << kAxes[a];
  }
}

// --- failures: clear, non-zero, bounded -------------------------------------------

TEST(CanRunFails, WithoutCanUrl) {
  const RunResult r = pkm({"run", "--config", kRunFile, "--plant", "can"}, work_dir("no_url"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--plant can needs --can URL"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanRunFails, WhenNothingListensOnThePort) {
  // A port that is bound but not listening: connect() is refused, and nobody can take it meanwhile.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const std::string url = "socketcand://127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
  const RunResult r = pkm({"run", "--config", kRunFile, "--plant", "can", "--can", url}, work_dir("refused"));
  ::close(fd);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--can " + url), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("connect: Connection refused"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanRunFails, WhenTheBusHasNoDrivesNamingTheFirstDriveAndObject) {
  can::SocketcandServer hub("127.0.0.1", 0);
  std::atomic<bool> done{false};
  std::thread service([&] {
    can::Frame f;
    while (!done.load()) {
      hub.service(5);
      while (hub.receive(f, nullptr)) {}  // a bus with nobody on it
    }
  });
  const std::string url = "socketcand://127.0.0.1:" + std::to_string(hub.port());
  const RunResult r = pkm({"run", "--config", kRunFile, "--plant", "can", "--can", url}, work_dir("no_drives"));
  done = true;
  service.join();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("CAN start-up failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("axis 0 (node 1): SDO abort 0x05040000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reading 0x1000:00"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("node 1: NMT no heartbeat yet, no TPDO yet"), std::string::npos) << r.err;
  EXPECT_LT(r.seconds, 5.0);
}

TEST(CanRunFails, WhenTheDrivesGoAwayMidRunWithASafeStopNamingTheDrive) {
  // A minute of holding the start pose (the sliding-mode reference leaves the workspace after 3.7 s).
  const fs::path dir = work_dir("drives_gone");
  const std::string run_file = (dir / "hold.yaml").string();
  std::ofstream(run_file) << "robot: huang2025\nduration: 60\nrate: 1000\n"
                             "initial_pose: {z: 0.001, alpha_deg: 0, beta_deg: 0}\n"
                             "trajectory: {type: hold, pose: [0.001, 0, 0]}\n"
                             "controller: {type: sliding_mode, c: 10, epsilon: 1, kappa: 1}\n";
  const runs::RunConfig cfg = runs::load_run_config(run_file, {pkm::test::source_path("config/robots")});
  DriveSim sim(cfg.initial_pose, {"--duration-s", "0.5"});  // exits 0.5 s after it started
  ASSERT_GT(sim.port(), 0) << sim.banner();
  const RunResult r =
      pkm({"run", "--config", run_file, "--plant", "can", "--can", sim.url(), "--lockstep"}, dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("SAFE STOP"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("plant fault"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("lock-step: axis 0 (node 1) sent no TPDO within 100 ms"), std::string::npos) << r.out;
  EXPECT_LT(r.seconds, 10.0);
}

}  // namespace
}  // namespace pkm::app
