/// \file cli_test.cpp
/// The `pkm` binary run as a user runs it: files in, files out, exit codes and
/// stderr. Results are read back with pkm::io::read_csv and checked against
/// the reference table K1 and against each other (ik → fk round trip).

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "pkm/io/csv.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "run_pkm.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

namespace fs = std::filesystem;

using test::RunResult;
using test::shell_quote;
using test::slurp;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(PKM_APP_TEST_WORK_DIR) / "cli" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// Runs `prefix pkm args...` (prefix: e.g. an environment change).
  RunResult pkm(const std::vector<std::string>& args, const std::string& prefix = "") const {
    return test::run_binary(PKM_BINARY, args, dir_, prefix);
  }

  /// A poses file with columns id,z,alpha,beta.
  std::string write_poses(const std::string& name, const std::vector<std::array<double, 3>>& poses) const {
    CsvTable table;
    table.columns = {"id", "z", "alpha", "beta"};
    for (std::size_t k = 0; k < poses.size(); ++k) {
      table.rows.push_back({double(k + 1), poses[k][0], poses[k][1], poses[k][2]});
    }
    write_csv(table, path(name));
    return path(name);
  }

  fs::path dir_;
  const std::string robot_ = PKM_APP_TEST_ROBOT;
};

TEST_F(Cli, IkReproducesK1) {
  const test::CsvTable k1 = test::read_test_csv("K1.csv");
  std::vector<std::array<double, 3>> poses;
  for (std::size_t r = 0; r < k1.rows.size(); ++r) {
    poses.push_back({k1.at(r, "z"), k1.at(r, "alpha"), k1.at(r, "beta")});
  }
  const std::string in = write_poses("k1_poses.csv", poses);
  const RunResult run = pkm({"ik", "--robot", robot_, "--in", in, "--out", path("k1_ik.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const CsvTable out = read_csv(path("k1_ik.csv"));
  ASSERT_EQ(out.row_count(), k1.rows.size());
  EXPECT_EQ(out.columns[0], "id");  // input columns first, in order
  EXPECT_EQ(out.columns[3], "beta");
  for (std::size_t r = 0; r < out.row_count(); ++r) {
    EXPECT_EQ(out.at(r, "id"), double(r + 1));
    for (const char* name : {"x", "y", "gamma", "h1", "h2", "h3"}) {
      EXPECT_NEAR(out.at(r, name), k1.at(r, name), 1e-12) << "row " << r + 1 << " " << name;
    }
  }
}

TEST_F(Cli, IkThenFkRoundTrip) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> z(-0.04, 0.04), tilt(-0.3, 0.3);
  std::vector<std::array<double, 3>> poses;
  for (int k = 0; k < 300; ++k) {
    // A smooth path with random jumps: exercises warm and far starts.
    const double t = 0.02 * k;
    poses.push_back(k % 50 == 0 ? std::array<double, 3>{z(rng), tilt(rng), tilt(rng)}
                                : std::array<double, 3>{0.03 * std::sin(t), 0.25 * std::sin(1.3 * t),
                                                        0.25 * std::cos(0.7 * t)});
  }
  const std::string in = write_poses("poses.csv", poses);
  RunResult run = pkm({"ik", "--robot", robot_, "--in", in, "--out", path("ik.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // fk reads the ik output as is: h1,h2,h3 in, z,alpha,beta,... overwritten.
  run = pkm({"fk", "--robot", robot_, "--in", path("ik.csv"), "--out", path("fk.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CsvTable fk = read_csv(path("fk.csv"));
  const CsvTable ik = read_csv(path("ik.csv"));
  ASSERT_EQ(fk.row_count(), poses.size());
  EXPECT_EQ(fk.columns.back(), "iterations");
  for (std::size_t r = 0; r < poses.size(); ++r) {
    EXPECT_NEAR(fk.at(r, "z"), poses[r][0], 1e-12) << "row " << r + 1;
    EXPECT_NEAR(fk.at(r, "alpha"), poses[r][1], 1e-12) << "row " << r + 1;
    EXPECT_NEAR(fk.at(r, "beta"), poses[r][2], 1e-12) << "row " << r + 1;
    for (const char* name : {"x", "y", "gamma"}) {
      EXPECT_NEAR(fk.at(r, name), ik.at(r, name), 1e-12) << "row " << r + 1 << " " << name;
    }
    EXPECT_EQ(fk.at(r, "reachable"), 1.0);
  }
  // Stdout when --out is left out: the same table.
  run = pkm({"fk", "--robot", robot_, "--in", path("ik.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, slurp(path("fk.csv")));
}

TEST_F(Cli, UnreachableRowsGiveExitOneAndTheRowNumber) {
  const std::string in = write_poses("poses.csv", {{0, 0, 0}, {0, 0.1, 0}, {0, 1.4, 0}, {0, 0, 0.2},
                                                   {0, 0, -1.5}});
  const RunResult run = pkm({"ik", "--robot", robot_, "--in", in, "--out", path("ik.csv")});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("row 3: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("row 5: "), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("row 2: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("2 of 5 rows failed"), std::string::npos) << run.err;
  const CsvTable out = read_csv(path("ik.csv"));  // written all the same
  ASSERT_EQ(out.row_count(), 5u);
  EXPECT_EQ(out.at(2, "reachable"), 0.0);
  EXPECT_TRUE(std::isnan(out.at(2, "h1")));
  EXPECT_EQ(out.at(3, "reachable"), 1.0);
}

TEST_F(Cli, InputErrorsGiveExitTwo) {
  {
    CsvTable table;
    table.columns = {"z", "alpha"};
    table.rows = {{0, 0}};
    write_csv(table, path("no_beta.csv"));
    const RunResult run = pkm({"ik", "--robot", robot_, "--in", path("no_beta.csv"), "--out", path("o.csv")});
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("missing column 'beta'"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("no_beta.csv"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
  }
  {
    std::ofstream(path("sliders.csv")) << "h1,h2,h3\n0.2,0.2,oops\n";
    const RunResult run = pkm({"fk", "--robot", robot_, "--in", path("sliders.csv")});
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("sliders.csv: data row 1, column 'h3': 'oops' is not a number"),
              std::string::npos)
        << run.err;
  }
  {
    // A robot-file error names the file and the key.
    std::string yaml = slurp(robot_);
    const std::size_t at = yaml.find("rod_length:");
    ASSERT_NE(at, std::string::npos);
    yaml.replace(at, std::string("rod_length:").size(), "rod_lenght:");
    std::ofstream(path("typo.yaml")) << yaml;
    const RunResult run = pkm({"workspace", "--robot", path("typo.yaml"), "--out", path("w.csv")});
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("typo.yaml"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("rod_len"), std::string::npos) << run.err;
  }
}

TEST_F(Cli, WorkspaceWritesMapAndPicture) {
  const RunResult run = pkm({"workspace", "--robot", robot_, "--out", path("map.csv"), "--plot", path("map.png")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err.find("warning"), std::string::npos) << run.err;
  const CsvTable map = read_csv(path("map.csv"));
  EXPECT_EQ(map.columns, (std::vector<std::string>{"z", "alpha", "beta", "reachable", "reason", "rcond",
                                                   "h1", "h2", "h3"}));
  ASSERT_EQ(map.row_count(), 91u * 91u);
  const std::size_t centre = 45 * 91 + 45;
  EXPECT_EQ(map.at(centre, "alpha"), 0.0);
  EXPECT_EQ(map.at(centre, "beta"), 0.0);
  EXPECT_EQ(map.at(centre, "reachable"), 1.0);
  EXPECT_NEAR(map.at(0, "alpha"), -M_PI / 4, 1e-15);
  EXPECT_NEAR(map.at(centre, "h1"), 0.4, 1e-12);  // home height: mid-stroke of [-0.2, 1]
  EXPECT_EQ(slurp(path("map.png")).rfind("\x89PNG", 0), 0u);
  EXPECT_NE(run.err.find("cells reachable"), std::string::npos) << run.err;

  // Options: a small grid in rad at a given height, an SVG.
  const RunResult small = pkm({"workspace", "--robot", robot_, "--z", "0.01", "--alpha", "-0.2rad:0.2rad:5",
                         "--beta", "-10deg:10deg:3", "--out", path("small.csv"), "--plot", path("small.svg")});
  ASSERT_EQ(small.exit_code, 0) << small.err;
  const CsvTable s = read_csv(path("small.csv"));
  ASSERT_EQ(s.row_count(), 15u);
  EXPECT_EQ(s.at(0, "z"), 0.01);
  EXPECT_NEAR(s.at(0, "alpha"), -0.2, 1e-16);
  EXPECT_NEAR(s.at(0, "beta"), -10 * M_PI / 180, 1e-16);
  EXPECT_NE(slurp(path("small.svg")).find("<svg"), std::string::npos);
}

TEST_F(Cli, WorkspaceWithoutGnuplotStillWritesTheCsv) {
  const RunResult run = pkm({"workspace", "--robot", robot_, "--alpha", "-5deg:5deg:3", "--beta", "-5deg:5deg:3",
                       "--out", path("map.csv"), "--plot", path("map.png")},
                      "PATH=" + shell_quote(path("empty_bin")) + " ");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("warning: gnuplot not found"), std::string::npos) << run.err;
  EXPECT_EQ(read_csv(path("map.csv")).row_count(), 9u);
  EXPECT_FALSE(fs::exists(path("map.png")));
}

// Issue #16: progress is one status line, drawn only on a terminal (or with
// PKM_PROGRESS=1); a pipe or a file gets none.
TEST_F(Cli, WorkspaceProgressOnlyWhereItIsWanted) {
  const std::vector<std::string> args{"workspace", "--robot", robot_, "--alpha", "-30deg:30deg:101",
                                      "--beta",    "-30deg:30deg:101", "--out", path("map.csv")};
  RunResult run = pkm(args, "PKM_PROGRESS=1 ");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("\rpkm workspace: 100% (10201/10201 cells), "), std::string::npos) << run.err;
  run = pkm(args);  // stdout and stderr are files here
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err.find("10201 cells)"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << run.err;
}

// On a terminal (script(1) gives the command a pty) a scan that runs over half
// a second shows the line and clears it at the end; the summary follows.
TEST_F(Cli, WorkspaceProgressOnATerminal) {
  // script(1) is util-linux's (Debian's essential bsdutils): its absence is a failure, not a skip.
  ASSERT_EQ(std::system("command -v script >/dev/null 2>&1"), 0) << "script(1) (bsdutils) not found";
  const std::string command = test::shell_quote(PKM_BINARY) + " workspace --robot " + test::shell_quote(robot_) +
                              " --alpha -45deg:45deg:401 --beta -45deg:45deg:401 --out " +
                              test::shell_quote(path("map.csv"));
  const std::string typescript = path("typescript.txt");
  const int status = std::system(("PKM_PROGRESS= script -qec " + test::shell_quote(command) + " " +
                                  test::shell_quote(typescript) + " >/dev/null 2>&1")
                                     .c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  const std::string screen = slurp(typescript);
  EXPECT_NE(screen.find("\rpkm workspace: "), std::string::npos) << screen;
  EXPECT_NE(screen.find("/160801 cells), "), std::string::npos) << screen;
  EXPECT_NE(screen.find("cells reachable"), std::string::npos) << screen;
}

TEST_F(Cli, LinearDeltaIkThenFk) {
  const std::string robot = std::string(PKM_SOURCE_DIR) + "/config/robots/minh2020.yaml";
  std::ofstream(path("p.csv")) << "t,x,y,z\n0,0,0,-0.2\n0.1,0.05,0.02,-0.2\n0.2,-0.03,0.04,-0.15\n"
                                  "0.3,0.3,0,-0.2\n";
  RunResult run = pkm({"ik", "--robot", robot, "--in", path("p.csv"), "--out", path("ik.csv")});
  EXPECT_EQ(run.exit_code, 1);  // the last row is 0.3 m off centre
  EXPECT_NE(run.err.find("row 4: leg too short"), std::string::npos) << run.err;
  const CsvTable ik = read_csv(path("ik.csv"));
  CsvTable sliders;
  sliders.columns = {"h1", "h2", "h3"};
  for (std::size_t r = 0; r < 3; ++r) sliders.rows.push_back({ik.at(r, "h1"), ik.at(r, "h2"), ik.at(r, "h3")});
  write_csv(sliders, path("h.csv"));
  run = pkm({"fk", "--robot", robot, "--in", path("h.csv"), "--out", path("fk.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CsvTable fk = read_csv(path("fk.csv"));
  for (std::size_t r = 0; r < 3; ++r) {
    for (const char* name : {"x", "y", "z"}) EXPECT_NEAR(fk.at(r, name), ik.at(r, name), 1e-12);
  }
  run = pkm({"workspace", "--robot", robot, "--x", "-0.05:0.05:11", "--y", "-0.05:0.05:11", "--out",
             path("map.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CsvTable map = read_csv(path("map.csv"));
  EXPECT_EQ(map.columns[1], "x");
  EXPECT_EQ(map.at(60, "x"), 0.0);
  EXPECT_EQ(map.at(60, "reachable"), 1.0);
  run = pkm({"workspace", "--robot", robot, "--alpha", "-5:5:3"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("use --x/--y"), std::string::npos) << run.err;
}

TEST_F(Cli, Urdf) {
  const RunResult out = pkm({"urdf", "--robot", "huang2025"});  // a shipped robot by name
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_NE(out.out.find("<robot"), std::string::npos);
  EXPECT_NE(out.out.find("prismatic"), std::string::npos);
  const RunResult file = pkm({"urdf", "--robot", robot_, "--out", path("robot.urdf")});
  ASSERT_EQ(file.exit_code, 0) << file.err;
  EXPECT_EQ(slurp(path("robot.urdf")), out.out);
}

// Issue #18, defect 16: `pkm sim` had no end stops (z = 4230 m after 1000 s);
// a push far above the holding force now rests against the top stop.
TEST_F(Cli, SimStopsASliderAtItsEndStop) {
  const RunResult run = pkm({"sim", "--robot", "huang2025", "--duration", "3", "--force", "300,300,300",
                             "--method", "ode", "--out", path("sim.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("reached its end stop (compliant stop"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("not conservative (end-stop contact)"), std::string::npos) << run.out;
  const CsvTable sim = read_csv(path("sim.csv"));
  const double slider_max = load_robot(robot_).prs3.limits.slider_max_m;
  double highest = -INFINITY;
  for (std::size_t r = 0; r < sim.row_count(); ++r) {
    for (const char* h : {"h1", "h2", "h3"}) highest = std::max(highest, sim.at(r, h));
  }
  // The stop's own numbers (k = 2e5 N/m): the excess over the static share,
  // F = 300 − g (m_p/3 + m_b + m_l) ≈ 274 N per slider, after ≈ 0.75 m of free
  // travel gives at most the undamped δ of ½ k δ² = F (d + δ), ≈ 46 mm; at
  // rest the penetration is F / k ≈ 1.4 mm.
  const io::RobotDescription huang = load_robot(robot_);
  const prs3::Parameters<double>& p = huang.prs3;
  const double share = 9.81 * (p.platform.mass_kg / 3 + p.slider_mass_kg + p.rod.mass_kg);
  const double excess = 300 - share, k = 2e5;
  const double d = slider_max - sim.at(0, "h1");
  const double undamped = (excess + std::sqrt(excess * excess + 2 * k * excess * d)) / k;
  EXPECT_GT(highest, slider_max);                 // it hit the stop…
  EXPECT_LT(highest, slider_max + undamped);      // …within what the stop allows…
  const std::size_t last = sim.row_count() - 1;   // …and rests against it
  EXPECT_NEAR(sim.at(last, "h1") - slider_max, excess / k, 0.3 * excess / k);
}

// Issue #18, defects 12 and 16: inputs that are not regular files, `--in -`,
// and runaway sizes get a clear error before any work.
TEST_F(Cli, InputPolicyOnFilesAndSizes) {
  RunResult run = pkm({"ik", "--robot", "/dev/zero", "--in", "-"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is a character device, not a regular file"), std::string::npos) << run.err;
  // `--in -` reads standard input (as `--out -` writes standard output), a UTF-8 BOM dropped.
  {
    std::ofstream poses(path("bom.csv"));
    poses << "\xEF\xBB\xBFz,alpha,beta\n0,0,0\n";
  }
  run = pkm({"ik", "--robot", robot_, "--in", "-"}, "cat " + test::shell_quote(path("bom.csv")) + " | ");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("h1"), std::string::npos) << run.out;
  run = pkm({"ik", "--robot", path("."), "--in", path("bom.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is a directory"), std::string::npos) << run.err;
  run = pkm({"ik", "--robot", robot_, "--in", fs::temp_directory_path().string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is a directory"), std::string::npos) << run.err;
  run = pkm({"ik", "--robot", robot_, "--in", "/dev/zero"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is a character device"), std::string::npos) << run.err;
  run = pkm({"sim", "--robot", "huang2025", "--duration", "1e300", "--out", path("x.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("rows, above the limit of 10000000"), std::string::npos) << run.err;
  run = pkm({"excite", "--robot", "huang2025", "--duration", "10", "--rate", "1e12", "--out", path("x.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--duration × --rate gives"), std::string::npos) << run.err;
  run = pkm({"workspace", "--robot", robot_, "--alpha", "-5:5:100000", "--beta", "-5:5:100000", "--out",
             path("w.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("the grid gives 1e+10 rows"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(path("x.csv")));
  EXPECT_FALSE(fs::exists(path("w.csv")));
}


// Issue #16: `fk` from the heights of a valid pose can return another assembly
// (ik of (0.25, 1.2, 0) on huang2025 → fk (0.2175, 0.789, −0.390), reachable).
// --guess starts Newton near the pose and returns it; without one the
// documented rule holds (docs/kinematics.md §6): Newton from the level
// platform at the mean slider height.
TEST_F(Cli, FkGuessPicksTheAssembly) {
  const std::array<double, 3> pose{0.25, 1.2, 0.0};
  RunResult run = pkm({"ik", "--robot", robot_, "--in", write_poses("p.csv", {pose, pose}), "--out",
                       path("ik.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CsvTable ik = read_csv(path("ik.csv"));
  const Vec3<double> h(ik.at(0, "h1"), ik.at(0, "h2"), ik.at(0, "h3"));
  const prs3::Model<double> model(load_robot(robot_).prs3);

  // Without a guess: a valid assembly, but not the pose; the one Newton reaches from the cold start.
  run = pkm({"fk", "--robot", robot_, "--in", path("ik.csv"), "--out", path("fk.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CsvTable fk = read_csv(path("fk.csv"));
  const Vec3<double> other(fk.at(0, "z"), fk.at(0, "alpha"), fk.at(0, "beta"));
  EXPECT_GT((other - Vec3<double>(pose[0], pose[1], pose[2])).norm(), 0.1) << other.transpose();
  prs3::Configuration<double> config;
  Mat3<double> J;
  const prs3::ForwardKinematicsReport cold = prs3::compute_forward_kinematics(
      model, h, prs3::forward_kinematics_cold_start(model, h), config, J);
  ASSERT_EQ(cold.status, KinematicsStatus::kOk);
  EXPECT_LT((config.q - other).norm(), 1e-12) << config.q.transpose() << " vs " << other.transpose();
  ASSERT_EQ(prs3::compute_inverse_kinematics(model, other, config), KinematicsStatus::kOk);
  EXPECT_LT((config.h_m - h).cwiseAbs().maxCoeff(), 1e-12);  // it is an assembly of these heights

  // With a guess near the pose (in rad, or in degrees): the pose, on both rows (the second warm-started).
  for (const char* guess : {"0.24,1.1,0.05", "0.25,65deg,0"}) {
    run = pkm({"fk", "--robot", robot_, "--in", path("ik.csv"), "--guess", guess, "--out", path("g.csv")});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const CsvTable g = read_csv(path("g.csv"));
    for (std::size_t r = 0; r < 2; ++r) {
      EXPECT_NEAR(g.at(r, "z"), pose[0], 1e-9) << guess;
      EXPECT_NEAR(g.at(r, "alpha"), pose[1], 1e-9) << guess;
      EXPECT_NEAR(g.at(r, "beta"), pose[2], 1e-9) << guess;
      EXPECT_NEAR(g.at(r, "x"), ik.at(0, "x"), 1e-9) << guess;
      EXPECT_EQ(g.at(r, "reachable"), 1.0);
    }
  }
  // A guess for a delta (closed form) and a malformed guess are refused.
  run = pkm({"fk", "--robot", "minh2020", "--in", path("ik.csv"), "--guess", "0,0,0"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("closed form"), std::string::npos) << run.err;
  run = pkm({"fk", "--robot", "huang2025", "--in", path("ik.csv"), "--guess", "0.25,1.2"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--guess: expected three comma-separated values"), std::string::npos) << run.err;
}

// Issue #16, "one command line": a mistyped subcommand, option or robot name
// gets the closest right one, and an unknown robot the list of shipped ones.
TEST_F(Cli, DidYouMean) {
  RunResult run = pkm({"wrokspace", "--robot", "huang2025"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no subcommand 'wrokspace'; did you mean 'pkm workspace'?"), std::string::npos) << run.err;
  run = pkm({"ik", "--robto", "huang2025", "--in", "x.csv"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("pkm ik: no option '--robto'; did you mean '--robot'?"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("is required"), std::string::npos) << "not CLI11's misleading '--robot is required'\n"
                                                            << run.err;
  run = pkm({"sim", "--robot", "huang2025", "--duraton=1", "--out", path("s.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no option '--duraton'; did you mean '--duration'?"), std::string::npos) << run.err;
  run = pkm({"info", "--robot", "huang205"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'huang205' is neither a file nor a shipped robot; did you mean 'huang2025'?"),
            std::string::npos)
      << run.err;
  // Every shipped robot is listed, read from config/robots itself.
  std::vector<std::string> shipped;
  for (const auto& entry : fs::directory_iterator(std::string(PKM_SOURCE_DIR) + "/config/robots")) {
    if (entry.path().extension() == ".yaml") shipped.push_back(entry.path().stem().string());
  }
  ASSERT_GE(shipped.size(), 4u);
  EXPECT_NE(run.err.find("shipped robots: "), std::string::npos) << run.err;
  for (const std::string& name : shipped) EXPECT_NE(run.err.find(name), std::string::npos) << name;
  // Nothing close: no guess, still the list.
  run = pkm({"fk", "--robot", "zzzzzzzz", "--in", "x.csv"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.find("did you mean"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("shipped robots: "), std::string::npos) << run.err;
}

// One value parser: a bare angle is rad, `deg` marks degrees, in every command;
// a bare angle beyond a turn (a degree value from before issue #16) is refused.
TEST_F(Cli, OneParserForAnglesAndRanges) {
  RunResult run = pkm({"workspace", "--robot", robot_, "--alpha", "-0.2:0.2:3", "--beta", "-5deg:5deg:3", "--out",
                       path("w.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CsvTable w = read_csv(path("w.csv"));
  EXPECT_NEAR(w.at(0, "alpha"), -0.2, 1e-16);
  EXPECT_NEAR(w.at(0, "beta"), -5 * M_PI / 180, 1e-16);
  run = pkm({"workspace", "--robot", robot_, "--alpha", "-45:45:91", "--out", path("old.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--alpha: '-45' is more than a full turn; a bare angle is in rad (write -45deg"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(path("old.csv")));
  // A length may carry its unit, as the docs say: --z 0.15m is --z 0.15.
  run = pkm({"workspace", "--robot", robot_, "--z", "0.15m", "--alpha", "0:0:1", "--beta", "0:0:1", "--out",
             path("wm.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_csv(path("wm.csv")).at(0, "z"), 0.15);
  run = pkm({"workspace", "--robot", robot_, "--alpha", "-5grad:5:3"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unit 'grad'"), std::string::npos) << run.err;
  // The same syntax in sim --start: 2deg is 2 · π/180 rad in the first row.
  run = pkm({"sim", "--robot", "huang2025", "--duration", "0.002", "--method", "ode", "--start", "0,2deg,0",
             "--out", path("sim.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NEAR(read_csv(path("sim.csv")).at(0, "alpha"), 2 * M_PI / 180, 1e-12);
  run = pkm({"sim", "--robot", "huang2025", "--duration", "0.002", "--start", "0,2,0", "--start-rates", "0,0",
             "--out", path("sim2.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--start-rates: expected three comma-separated values"), std::string::npos) << run.err;
  run = pkm({"sim", "--robot", "huang2025", "--duration", "0.002", "--start", "0,0,0,1", "--out", path("sim3.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--start: expected three comma-separated values, got '0,0,0,1'"), std::string::npos)
      << run.err;
  run = pkm({"sim", "--robot", "huang2025", "--duration", "0.002", "--start", "0,,0", "--out", path("sim3.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--start: '' is not a number"), std::string::npos) << run.err;
  // drive-sim: --alpha-deg (degrees, the earlier spelling) and --alpha exclude each other.
  run = pkm({"drive-sim", "--robot", "huang2025", "--alpha", "1deg", "--alpha-deg", "1", "--duration", "0.1"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("excludes"), std::string::npos) << run.err;
  // A small angle in degrees written bare (5 = 5 rad) passes the full-turn guard; the start
  // pose check refuses it before any work, naming the reason.
  run = pkm({"sim", "--robot", "huang2025", "--duration", "0.002", "--start", "0,5,0", "--out", path("s5.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--start: the start pose (z, alpha, beta) = (0 m, 5 rad, 0 rad) is outside the workspace: "),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("angles are rad unless written with deg"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(path("s5.csv")));
  run = pkm({"drive-sim", "--robot", "huang2025", "--alpha", "5", "--duration", "0.1"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("the start pose (z, alpha, beta) = (0 m, 5 rad, 0 rad) is outside the workspace"),
            std::string::npos)
      << run.err;
  // Beyond a turn with a unit (or in degrees already): too large, and no "write …deg" hint.
  run = pkm({"drive-sim", "--robot", "huang2025", "--alpha", "400deg", "--duration", "0.1"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--alpha: '400deg' is more than a full turn (|angle| <= 360deg)"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("for degrees"), std::string::npos) << run.err;
  run = pkm({"sim", "--robot", "huang2025", "--duration", "0.002", "--start", "0,45rad,0", "--out", path("s4.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'45rad' is more than a full turn (|angle| <= 360deg)"), std::string::npos) << run.err;
  run = pkm({"drive-sim", "--robot", "huang2025", "--alpha-deg", "400", "--duration", "0.1"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("'400' is more than a full turn (|angle| <= 360deg)"), std::string::npos) << run.err;
}

// Help footers: each command states its own exit codes and the units of its
// columns; the row-failure codes only where there are rows.
TEST_F(Cli, HelpFootersAreTheCommandsOwn) {
  for (const char* sub : {"urdf", "drive-sim", "workspace", "ici", "sim", "run", "traj", "firmware-header"}) {
    const RunResult run = pkm({sub, "--help"});
    EXPECT_EQ(run.exit_code, 0) << sub;
    EXPECT_NE(run.out.find("Exit codes: 0"), std::string::npos) << sub << "\n" << run.out;
    EXPECT_EQ(run.out.find("rows failed"), std::string::npos) << sub << "\n" << run.out;
  }
  for (const char* sub : {"ik", "fk", "id"}) {
    const RunResult run = pkm({sub, "--help"});
    EXPECT_NE(run.out.find("Exit codes: 0 every row succeeded, 1 some rows failed"), std::string::npos)
        << sub << "\n" << run.out;
  }
  EXPECT_NE(pkm({"ik", "--help"}).out.find("h1,h2,h3 (m), theta1,theta2,theta3 (rad), reachable (1/0)"),
            std::string::npos);
  EXPECT_NE(pkm({"sim", "--help"}).out.find("dh1,dh2,dh3 (m/s)"), std::string::npos);
  EXPECT_NE(pkm({"run", "--help"}).out.find("F1..F3 (N); tau1..tau3 (N.m)"), std::string::npos);
  EXPECT_NE(pkm({"ici", "--help"}).out.find("ici1,ici2,ici3 (kg.m)"), std::string::npos);

  // Every subcommand `pkm --help` lists states its exit codes, and every one that writes a
  // CSV the unit of each of its columns (a unit-bearing column named in its help).
  const RunResult top = pkm({"--help"});
  ASSERT_EQ(top.exit_code, 0);
  std::vector<std::string> subcommands;
  std::istringstream lines(top.out.substr(top.out.find("Subcommands:")));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line.starts_with("  ") && line.size() > 2 && line[2] != ' ') {
    subcommands.push_back(line.substr(2, line.find(' ', 2) - 2));
  }
  EXPECT_GE(subcommands.size(), 15u) << top.out;
  for (const std::string& sub : subcommands) {
    const RunResult run = pkm({sub, "--help"});
    EXPECT_EQ(run.exit_code, 0) << sub;
    EXPECT_NE(run.out.find("Exit codes: 0"), std::string::npos) << sub << "\n" << run.out;
  }
  const std::vector<std::pair<std::string, std::string>> units{
      {"fk", "in h1,h2,h3 (m). prs3 adds z (m), alpha, beta (rad)"},
      {"workspace", "reason (code), rcond (1)"},
      {"traj", "ddz (m/s^2)"},
      {"excite", "ddh1..ddh3 (m/s^2)"},
      {"id", "fricRi N.m"},
  };
  for (const auto& [sub, text] : units) {
    if (std::find(subcommands.begin(), subcommands.end(), sub) == subcommands.end()) continue;  // excite: ident off
    EXPECT_NE(pkm({sub, "--help"}).out.find(text), std::string::npos) << sub << ": " << text;
  }
}

// Every input checked before the work: run --plot without --out is refused
// before the run file's run (a 30 s real-time run here) starts.
TEST_F(Cli, RunRefusesAPlotWithoutOutAtOnce) {
  const RunResult run = pkm({"run", "--config", std::string(PKM_SOURCE_DIR) + "/test/apps/data/hold-run.yaml",
                             "--realtime", "--plot", path("p.png")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--plot needs --out"), std::string::npos) << run.err;
  EXPECT_LT(run.seconds, 5.0);  // the run is 30 s long
}

// A picture of an unknown type is refused before the scan, nothing written.
TEST_F(Cli, PlotTypeCheckedBeforeWork) {
  for (const char* sub : {"workspace", "ici"}) {
    std::vector<std::string> args{sub, "--robot", "wang2016", "--out", path("w.csv"), "--plot", path("w.jpg")};
    if (std::string(sub) == "ici") {
      for (const char* a : {"--alpha", "0:0.1:3", "--beta", "0:0:1", "--z", "1.2:1.2:1"}) args.push_back(a);
    }
    const RunResult run = pkm(args);
    EXPECT_EQ(run.exit_code, 2) << sub;
    EXPECT_NE(run.err.find("--plot: " + path("w.jpg") + ": unknown image type '.jpg' (use .png or .svg)"),
              std::string::npos)
        << run.err;
    EXPECT_FALSE(fs::exists(path("w.csv"))) << sub;
  }
}

// `pkm sim --plot`: metres and radians in separate panels (issue #16).
TEST_F(Cli, SimPlotsOnePanelPerUnit) {
  const RunResult run = pkm({"sim", "--robot", "huang2025", "--duration", "0.05", "--method", "ode", "--out",
                             path("sim.csv"), "--plot", path("sim.svg")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string svg = slurp(path("sim.svg"));
  ASSERT_NE(svg.find("<svg"), std::string::npos) << run.err;
  EXPECT_NE(svg.find(">z [m]<"), std::string::npos);
  EXPECT_NE(svg.find(">alpha, beta [rad]<"), std::string::npos);
  EXPECT_EQ(svg.find("z [m], alpha"), std::string::npos);
}

}  // namespace
}  // namespace pkm::io
