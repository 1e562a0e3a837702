/// \file dynamics_cli_test.cpp
/// `pkm traj`, `pkm id` and `pkm ici` run as a user runs them: files in, files
/// out, exit codes and stderr. Results are read back with pkm::io::read_csv
/// and checked against the reference table ID1, a force balance, and the
/// geometric symmetries of wang2016.

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pkm/io/csv.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/io/robot_summary.hpp"
#include "run_pkm.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

namespace fs = std::filesystem;

using test::RunResult;
using test::shell_quote;
using test::slurp;

class DynamicsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(PKM_APP_TEST_WORK_DIR) / "dynamics_cli" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  RunResult pkm(const std::vector<std::string>& args) const {
    return test::run_binary(PKM_BINARY, args, dir_);
  }

  /// `pkm traj --kind KIND --duration T --rate HZ --out NAME`, checked.
  std::string trajectory(const std::string& kind, const std::string& duration, const std::string& rate,
                         const std::string& name) const {
    const RunResult run = pkm({"traj", "--kind", kind, "--duration", duration, "--rate", rate, "--out", path(name)});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return path(name);
  }

  static std::string robot(const std::string& name) {
    return test::source_path("config/robots/" + name + ".yaml");
  }

  fs::path dir_;
};

TEST_F(DynamicsCli, IdReproducesID1) {
  const std::string in = trajectory("id1", "5", "100", "id1.csv");
  const RunResult run = pkm({"id", "--robot", robot("huang2025"), "--in", in, "--out", path("id.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const CsvTable out = read_csv(path("id.csv"));
  const test::CsvTable id1 = test::read_test_csv("ID1.csv");
  ASSERT_EQ(out.row_count(), id1.rows.size());
  EXPECT_EQ(out.columns[0], "t");  // input columns first
  const std::pair<const char*, const char*> pairs[] = {{"F", "F"},   {"P", "FP"},  {"R", "FR"},
                                                       {"S", "FS"},  {"MP", "MP"}, {"MR", "MR"}};
  for (const auto& [ours, theirs] : pairs) {
    for (int i = 1; i <= 3; ++i) {
      double worst = 0, scale = 0;
      for (std::size_t r = 0; r < out.row_count(); ++r) {
        const double ref = id1.at(r, theirs + std::to_string(i));
        worst = std::max(worst, std::abs(out.at(r, ours + std::to_string(i)) - ref));
        scale = std::max(scale, std::abs(ref));
      }
      EXPECT_LE(worst / scale, 1e-8) << ours << i;  // REFERENCE.md: forces ≤ 1e-8 relative
    }
  }
  for (std::size_t r = 0; r < out.row_count(); ++r) EXPECT_NEAR(out.at(r, "t"), id1.at(r, "t"), 1e-12);
}

TEST_F(DynamicsCli, FrictionSwitchAndPayload) {
  const std::string in = trajectory("chen2021", "5", "20", "chen.csv");
  const std::string chen = robot("chen2021");
  RunResult run = pkm({"id", "--robot", chen, "--in", in, "--payload", "60", "--out", path("on.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = pkm({"id", "--robot", chen, "--in", in, "--payload", "60", "--friction", "off", "--out", path("off.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = pkm({"id", "--robot", chen, "--in", in, "--payload", "20", "--friction", "off", "--out", path("off20.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // One --friction vocabulary (issue #16): none is off.
  run = pkm({"id", "--robot", chen, "--in", in, "--payload", "60", "--friction", "none", "--out", path("none.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(test::slurp(path("none.csv")), test::slurp(path("off.csv")));
  const CsvTable on = read_csv(path("on.csv")), off = read_csv(path("off.csv")), light = read_csv(path("off20.csv"));
  ASSERT_EQ(on.row_count(), 101u);
  double max_change = 0;
  for (std::size_t r = 0; r < on.row_count(); ++r) {
    double sum_heavy = 0, sum_light = 0;
    for (int i = 1; i <= 3; ++i) {
      const std::string leg = std::to_string(i);
      EXPECT_EQ(off.at(r, "fricP" + leg), 0.0);
      EXPECT_EQ(off.at(r, "fricR" + leg), 0.0);
      EXPECT_EQ(off.at(r, "fricS" + leg), 0.0);
      EXPECT_NE(on.at(r, "fricS" + leg), 0.0);
      max_change = std::max(max_change, std::abs(on.at(r, "F" + leg) / off.at(r, "F" + leg) - 1));
      sum_heavy += off.at(r, "F" + leg);
      sum_light += light.at(r, "F" + leg);
    }
    EXPECT_EQ(off.at(r, "friction_iterations"), 1.0);
    EXPECT_GT(on.at(r, "friction_iterations"), 1.0);
    EXPECT_EQ(on.at(r, "friction_converged"), 1.0);
    // Vertical balance of the whole machine; the payload sits at P, z̈ = 0: Δ Σ F = Δm g.
    EXPECT_NEAR(sum_heavy - sum_light, 40.0 * 9.81, 1e-9 * sum_heavy) << "row " << r + 1;
  }
  EXPECT_GT(max_change, 1e-3);
  EXPECT_LT(max_change, 0.1);

  // A robot file without a friction section: on and off give the same table.
  const std::string id1 = trajectory("id1", "0.5", "20", "id1.csv");
  run = pkm({"id", "--robot", robot("huang2025"), "--in", id1, "--out", path("h_on.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = pkm({"id", "--robot", robot("huang2025"), "--in", id1, "--friction", "off", "--out", path("h_off.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(slurp(path("h_on.csv")), slurp(path("h_off.csv")));
}

TEST_F(DynamicsCli, IdErrors) {
  const std::string chen = robot("chen2021");
  {
    std::ofstream(path("no_ddbeta.csv")) << "t,z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha\n0,0,0,0,0,0,0,0,0\n";
    const RunResult run = pkm({"id", "--robot", chen, "--in", path("no_ddbeta.csv"), "--out", path("o.csv")});
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_NE(run.err.find("missing column 'ddbeta'"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("no_ddbeta.csv"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(path("o.csv")));
  }
  const std::string in = trajectory("chen2021", "0.2", "20", "chen.csv");
  EXPECT_EQ(pkm({"id", "--robot", chen, "--in", in, "--friction", "maybe"}).exit_code, 2);
  RunResult run = pkm({"id", "--robot", chen, "--in", in, "--payload", "-3"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--payload"), std::string::npos) << run.err;
  run = pkm({"id", "--robot", robot("minh2020"), "--in", in});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("prs3"), std::string::npos) << run.err;
  {
    // Unreachable rows: exit 1, "row N: reason", NaN in the row.
    std::ofstream(path("bad.csv")) << "z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta\n"
                                      "0,0,0,0,0,0,0,0,0\n0,1.2,0,0,0,0,0,0,0\n0,0.1,0,0,0,0,0,0,0\n";
    run = pkm({"id", "--robot", chen, "--in", path("bad.csv"), "--out", path("bad_out.csv")});
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find("row 2: "), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find("row 3: "), std::string::npos) << run.err;
    const CsvTable out = read_csv(path("bad_out.csv"));
    EXPECT_TRUE(std::isnan(out.at(1, "F1")));
    EXPECT_EQ(out.at(1, "reachable"), 0.0);
    EXPECT_EQ(out.at(2, "reachable"), 1.0);
  }
  EXPECT_EQ(pkm({"traj", "--kind", "circle", "--duration", "1", "--rate", "10"}).exit_code, 2);
  run = pkm({"traj", "--kind", "id1", "--duration", "1", "--rate", "0"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("rate"), std::string::npos) << run.err;
}

// Issue #16: `pkm traj` wrote z = 0, so `pkm id --robot wang2016` (home z = 1.2 m) failed on
// every row; `--robot R` centres the trajectory on R's home height (io::summarize_robot).
TEST_F(DynamicsCli, TrajOnTheRobotsHomeHeight) {
  const std::string wang = robot("wang2016");
  const std::string at_zero = trajectory("chen2021", "1", "20", "at_zero.csv");
  RunResult run = pkm({"id", "--robot", wang, "--in", at_zero, "--out", path("id_zero.csv")});
  EXPECT_EQ(run.exit_code, 1) << "z = 0 is outside wang2016's workspace";

  run = pkm({"traj", "--kind", "chen2021", "--duration", "1", "--rate", "20", "--robot", wang, "--out",
             path("at_home.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const double z0 = io::summarize_robot(io::load_robot(wang)).home_pose[0];
  ASSERT_GT(z0, 1.0);
  const CsvTable zero = read_csv(at_zero);
  const CsvTable home = read_csv(path("at_home.csv"));
  ASSERT_EQ(home.row_count(), zero.row_count());
  for (std::size_t r = 0; r < home.row_count(); ++r) {
    EXPECT_EQ(home.at(r, "z"), zero.at(r, "z") + z0) << "row " << r;
    EXPECT_EQ(home.at(r, "alpha"), zero.at(r, "alpha")) << "row " << r;
    EXPECT_EQ(home.at(r, "dz"), zero.at(r, "dz")) << "row " << r;
  }
  run = pkm({"id", "--robot", wang, "--in", path("at_home.csv"), "--out", path("id_home.csv")});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const CsvTable forces = read_csv(path("id_home.csv"));
  for (std::size_t r = 0; r < forces.row_count(); ++r) EXPECT_EQ(forces.at(r, "reachable"), 1.0) << "row " << r;

  run = pkm({"traj", "--kind", "id1", "--duration", "1", "--rate", "10", "--robot", "minh2020"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("3-PRS"), std::string::npos) << run.err;
}

TEST_F(DynamicsCli, IciCsvPlotsAndSymmetry) {
  const std::string wang = robot("wang2016");
  RunResult run = pkm({"ici", "--robot", wang, "--alpha", "-0.5:0.5:11", "--beta", "0:0:1", "--z", "1.2:1.2:1",
                       "--out", path("alpha.csv"), "--plot", path("alpha.png")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const CsvTable a = read_csv(path("alpha.csv"));
  EXPECT_EQ(a.columns, (std::vector<std::string>{"alpha", "beta", "z", "ici1", "ici2", "ici3", "reachable"}));
  ASSERT_EQ(a.row_count(), 11u);
  EXPECT_NEAR(a.at(0, "alpha"), -0.5, 1e-16);  // radians
  EXPECT_EQ(a.at(5, "alpha"), 0.0);
  EXPECT_EQ(slurp(path("alpha.png")).rfind("\x89PNG", 0), 0u);
  double scale = 0;
  for (std::size_t r = 0; r < 11; ++r) scale = std::max(scale, a.at(r, "ici2"));
  for (std::size_t r = 0; r < 11; ++r) {
    // The mirror y → −y of the 180/300/60° layout (dynamics_table_test.cpp).
    EXPECT_NEAR(a.at(10 - r, "ici1"), a.at(r, "ici1"), 1e-12 * scale);
    EXPECT_NEAR(a.at(10 - r, "ici2"), a.at(r, "ici3"), 1e-12 * scale);
  }
  // Two ranges with N > 1: one heat map per index; degrees accepted with a suffix.
  run = pkm({"ici", "--robot", wang, "--alpha", "-20deg:20deg:5", "--beta", "-20deg:20deg:5", "--z", "1.3:1.3:1",
             "--out", path("ab.csv"), "--plot", path("ab.svg")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_csv(path("ab.csv")).row_count(), 25u);
  for (const char* suffix : {"-ici1.svg", "-ici2.svg", "-ici3.svg"}) {
    EXPECT_NE(slurp(path(std::string("ab") + suffix)).find("<svg"), std::string::npos) << suffix;
  }
  // Unreachable points: NaN, a count on stderr, exit 0.
  run = pkm({"ici", "--robot", wang, "--alpha", "0:0:1", "--beta", "0:0:1", "--z", "1.2:3:3", "--out", path("z.csv")});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("2 of 3 grid points unreachable"), std::string::npos) << run.err;
  EXPECT_TRUE(std::isnan(read_csv(path("z.csv")).at(2, "ici1")));
  // Usage errors.
  EXPECT_EQ(pkm({"ici", "--robot", wang, "--alpha", "0:1", "--beta", "0:0:1", "--z", "1.2:1.2:1"}).exit_code, 2);
  run = pkm({"ici", "--robot", wang, "--alpha", "0:0.1:2", "--beta", "0:0.1:2", "--z", "1.2:1.3:2",
             "--plot", path("x.png")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--plot"), std::string::npos) << run.err;
  EXPECT_EQ(pkm({"ici", "--robot", wang, "--alpha", "0:0:1", "--beta", "0:0:1", "--z", "1.2cm:1.3:2"}).exit_code, 2);
}

}  // namespace
}  // namespace pkm::io
