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
#include <string>
#include <vector>

#include "pkm/io/csv.hpp"
#include "pkm/io/robot_file.hpp"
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
                         "--beta", "-10:10:3", "--out", path("small.csv"), "--plot", path("small.svg")});
  ASSERT_EQ(small.exit_code, 0) << small.err;
  const CsvTable s = read_csv(path("small.csv"));
  ASSERT_EQ(s.row_count(), 15u);
  EXPECT_EQ(s.at(0, "z"), 0.01);
  EXPECT_NEAR(s.at(0, "alpha"), -0.2, 1e-16);
  EXPECT_NEAR(s.at(0, "beta"), -10 * M_PI / 180, 1e-16);
  EXPECT_NE(slurp(path("small.svg")).find("<svg"), std::string::npos);
}

TEST_F(Cli, WorkspaceWithoutGnuplotStillWritesTheCsv) {
  const RunResult run = pkm({"workspace", "--robot", robot_, "--alpha", "-5:5:3", "--beta", "-5:5:3",
                       "--out", path("map.csv"), "--plot", path("map.png")},
                      "PATH=" + shell_quote(path("empty_bin")) + " ");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("warning: gnuplot not found"), std::string::npos) << run.err;
  EXPECT_EQ(read_csv(path("map.csv")).row_count(), 9u);
  EXPECT_FALSE(fs::exists(path("map.png")));
}

TEST_F(Cli, WorkspaceProgressForLargeGrids) {
  const RunResult run = pkm({"workspace", "--robot", robot_, "--alpha", "-30:30:101", "--beta", "-30:30:101",
                       "--out", path("map.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("pkm workspace: 100% (10201/10201 cells)"), std::string::npos) << run.err;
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

}  // namespace
}  // namespace pkm::io
