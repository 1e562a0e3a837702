/// \file ident_cli_test.cpp
/// `pkm excite` and `pkm identify` run as a user runs them, on a robot with
/// known truth: excite → simulate (`pkm id` with the truth file, plus 1 %
/// Gaussian force noise) → identify from a file guessed ±15 % → the identified
/// file given to `pkm id --friction on` predicts the forces of a new motion.
/// Also: a `pkm run` log (CSV trajectory from `pkm excite`) is accepted as-is.

#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "pkm/io/csv.hpp"
#include "pkm/io/plot.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/io/robot_writer.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "ident_fixtures.hpp"
#include "run_pkm.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

namespace fs = std::filesystem;

using test::RunResult;
using test::shell_quote;
using test::slurp;

/// huang2025 with every identified quantity non-trivial: the truth of the
/// library's identification tests (test/ident/ident_fixtures.hpp).
prs3::Parameters<double> truth_robot() { return ident::test::truth_robot("huang2025"); }

/// The truth with each identified value off by a fixed factor in [0.85, 1.15]
/// (what a CAD model and a data sheet would give).
prs3::Parameters<double> guessed_robot(const prs3::Parameters<double>& truth) {
  prs3::Parameters<double> p = truth;
  p.platform.mass_kg *= 1.12;
  p.platform.com_B_m = Vec3<double>(0.0035, -0.0034, 0.0105);
  p.platform.inertia_com_B(0, 0) *= 0.88;
  p.platform.inertia_com_B(1, 1) *= 1.1;
  p.platform.inertia_com_B(2, 2) *= 0.9;
  p.rod.mass_kg *= 0.87;
  p.rod.com_from_slider_m *= 1.1;
  p.rod.inertia_com_L(1, 1) *= 1.13;
  p.rod.inertia_com_L(2, 2) *= 1.13;
  p.slider_mass_kg *= 1.14;
  p.actuator.rotor_inertia_kgm2 *= 0.86;
  p.friction.prismatic.coulomb_N *= 1.15;
  p.friction.prismatic.viscous_Ns_per_m *= 0.85;
  p.friction.prismatic.mu *= 1.13;
  p.friction.revolute.mu *= 0.87;
  p.friction.spherical.mu *= 1.14;
  return p;
}

class IdentCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(PKM_APP_TEST_WORK_DIR) / "ident_cli" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    save_robot(truth_, path("truth.yaml"), "test truth");
    save_robot(guessed_robot(truth_), path("guess.yaml"), "test guess");
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  RunResult pkm(const std::vector<std::string>& args, const std::string& prefix = "") const {
    return test::run_binary(PKM_BINARY, args, dir_, prefix);
  }

  /// `pkm excite` then `pkm id` with the truth: the trajectory with true forces.
  std::string simulate(const std::string& name, const std::string& seed, const std::string& duration) const {
    RunResult run = pkm({"excite", "--robot", path("truth.yaml"), "--duration", duration, "--seed", seed,
                         "--iterations", "60", "--out", path(name + "_traj.csv")});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("condition number"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("workspace check"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("inside"), std::string::npos) << run.out;
    run = pkm({"id", "--robot", path("truth.yaml"), "--friction", "on", "--in", path(name + "_traj.csv"), "--out",
               path(name + "_true.csv")});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return path(name + "_true.csv");
  }

  /// A copy of `in` with F_j + N(0, (0.01 RMS F_j)²); returns σ_j.
  static Vec3<double> add_noise(const std::string& in, const std::string& out, std::uint64_t seed) {
    CsvTable t = read_csv(in);
    const std::vector<std::size_t> F = t.columns_of({"F1", "F2", "F3"});
    Vec3<double> sigma = Vec3<double>::Zero();
    for (const auto& row : t.rows) {
      for (int i = 0; i < 3; ++i) sigma[i] += row[F[static_cast<std::size_t>(i)]] * row[F[static_cast<std::size_t>(i)]];
    }
    sigma = 0.01 * (sigma / static_cast<double>(t.row_count())).cwiseSqrt();
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0, 1);
    for (auto& row : t.rows) {
      for (int i = 0; i < 3; ++i) row[F[static_cast<std::size_t>(i)]] += sigma[i] * g(rng);
    }
    write_csv(t, out);
    return sigma;
  }

  /// Per-axis RMS of F_j(a) − F_j(b) over two tables of the same rows.
  static Vec3<double> force_rms(const std::string& a, const std::string& b) {
    const CsvTable ta = read_csv(a), tb = read_csv(b);
    EXPECT_EQ(ta.row_count(), tb.row_count());
    Vec3<double> ss = Vec3<double>::Zero();
    for (std::size_t r = 0; r < ta.row_count(); ++r) {
      for (int i = 0; i < 3; ++i) {
        const std::string c = "F" + std::to_string(i + 1);
        ss[i] += std::pow(ta.at(r, c) - tb.at(r, c), 2);
      }
    }
    return (ss / static_cast<double>(ta.row_count())).cwiseSqrt();
  }

  prs3::Parameters<double> truth_{truth_robot()};
  fs::path dir_;
};

TEST_F(IdentCli, ExciteSimulateIdentifyThenPkmIdPredictsANewMotion) {
  const std::string train = simulate("train", "3", "6");
  const std::string held = simulate("held", "17", "3");
  {
    const CsvTable t = read_csv(path("train_traj.csv"));
    EXPECT_EQ(t.row_count(), 6001u);  // t = 0 .. 6 s at the default 1 kHz
    for (const char* c : {"t", "z", "alpha", "beta", "dz", "ddbeta", "h1", "dh2", "ddh3"}) {
      EXPECT_TRUE(t.find_column(c).has_value()) << c;
    }
  }
  const Vec3<double> sigma = add_noise(train, path("train_log.csv"), 1);
  add_noise(held, path("held_log.csv"), 2);

  const RunResult run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("train_log.csv"), "--out",
                             path("identified.yaml"), "--validate", path("held_log.csv"), "--plot", path("fit.png")});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  for (const char* text : {"condition number", "sigma", "identifiable", "prismatic.coulomb", "held-out",
                           "x the noise floor", "runtime"}) {
    EXPECT_NE(run.out.find(text), std::string::npos) << text << "\n" << run.out;
  }
  if (!find_gnuplot().empty()) {
    EXPECT_TRUE(fs::exists(path("fit.png"))) << run.err;
  }

  // The identified file is a robot file: pkm id --friction on predicts the
  // held-out motion's true forces to well under the noise (parameter error
  // alone; σ √(p/N) ≈ 0.06 σ expected), which the ±15 % guess does not.
  RunResult id = pkm({"id", "--robot", path("identified.yaml"), "--friction", "on", "--in", path("held_traj.csv"),
                      "--out", path("held_identified.csv")});
  ASSERT_EQ(id.exit_code, 0) << id.err;
  id = pkm({"id", "--robot", path("guess.yaml"), "--friction", "on", "--in", path("held_traj.csv"), "--out",
            path("held_guess.csv")});
  ASSERT_EQ(id.exit_code, 0) << id.err;
  const Vec3<double> e_identified = force_rms(path("held_identified.csv"), held);
  const Vec3<double> e_guess = force_rms(path("held_guess.csv"), held);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(e_identified[i], 0.3 * sigma[i]) << "F" << i + 1;
    EXPECT_GT(e_guess[i], 0.3 * sigma[i]) << "F" << i + 1;  // the check can fail
  }
  // Slider friction (the issue's ≤ 3 % for Coulomb and viscous).
  const prs3::Parameters<double> p = load_robot(path("identified.yaml")).prs3;
  EXPECT_NEAR(p.friction.prismatic.coulomb_N / truth_.friction.prismatic.coulomb_N, 1.0, 0.03);
  EXPECT_NEAR(p.friction.prismatic.viscous_Ns_per_m / truth_.friction.prismatic.viscous_Ns_per_m, 1.0, 0.03);
  EXPECT_EQ(p.rod_length_m, truth_.rod_length_m);  // geometry kept
}

TEST_F(IdentCli, RunLogWithAnExcitationTrajectoryIsAcceptedAsIs) {
  RunResult run = pkm({"excite", "--robot", path("truth.yaml"), "--duration", "4", "--iterations", "40", "--out",
                       path("traj.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const CsvTable traj = read_csv(path("traj.csv"));
  {
    std::ofstream f(path("ident-run.yaml"));
    f << "robot: truth.yaml\nduration: 4.0\nrate: 1000\n"
      << "initial_pose: {z: " << traj.at(0, "z") << ", alpha: " << traj.at(0, "alpha")
      << ", beta: " << traj.at(0, "beta") << "}\n"
      << "trajectory: {type: csv, file: traj.csv}\n"
      << "controller: {type: computed_torque, kp: 2500, kd: 100, gravity_feedforward: true}\n"
      << "plant: {method: ode, encoder_noise: 0.5, friction: true}\n";
  }
  run = pkm({"run", "--config", path("ident-run.yaml"), "--out", path("run.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("run.csv"), "--out", path("from_run.yaml")},
            "PKM_PROGRESS=1 ");
  // Accepted as-is: no input error (2). Exit 1 means Ceres stopped at its
  // iteration cap on this closed-loop log; the file is written either way.
  EXPECT_NE(run.exit_code, 2) << run.out << run.err;
  // The progress line (forced on: stderr is a file here), through every stage (issue #16).
  for (const char* stage : {"\rpkm identify:   0% (reading the logs)", "\rpkm identify:  40% (stage 2: Ceres",
                            "\rpkm identify: 100% (done), "}) {
    EXPECT_NE(run.err.find(stage), std::string::npos) << stage << "\n" << run.err;
  }
  ASSERT_TRUE(fs::exists(path("from_run.yaml"))) << run.out << run.err;
  EXPECT_NE(run.out.find("samples, friction model load"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("derivatives filtered"), std::string::npos) << run.out;  // the log has no dh, ddh
  // Usable as --robot: loads (validated) and drives pkm id.
  EXPECT_EQ(load_robot(path("from_run.yaml")).mechanism, Mechanism::kPrs3);
  run = pkm({"id", "--robot", path("from_run.yaml"), "--in", path("traj.csv"), "--out", path("id.csv")});
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

TEST_F(IdentCli, TwoLogsWithDifferentPayloadsIdentifyTheSliderMu) {
  // One excitation recorded twice: empty, and with 5 kg (pkm id --payload).
  const std::string empty = simulate("empty", "3", "4");
  RunResult run = pkm({"id", "--robot", path("truth.yaml"), "--friction", "on", "--payload", "5", "--in",
                       path("empty_traj.csv"), "--out", path("loaded_true.csv")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  add_noise(empty, path("empty_log.csv"), 5);
  add_noise(path("loaded_true.csv"), path("loaded_log.csv"), 6);
  run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("empty_log.csv"), "--log",
             path("loaded_log.csv"), "--payload", "0,5", "--out", path("identified.yaml")});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("loaded_log.csv (payload 5 kg)"), std::string::npos) << run.out;
  const prs3::Parameters<double> p = load_robot(path("identified.yaml")).prs3;
  EXPECT_NEAR(p.friction.prismatic.mu / truth_.friction.prismatic.mu, 1.0, 0.05);
  EXPECT_EQ(p.payload.mass_kg, truth_.payload.mass_kg);  // the robot file's payload, not a log's
  // A payload list that does not match the logs is a usage error.
  run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("empty_log.csv"), "--log",
             path("loaded_log.csv"), "--payload", "5", "--out", path("x.yaml")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--payload: 1 masses for 2 logs"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(path("x.yaml")));
}

TEST_F(IdentCli, BadInputIsNamed) {
  {
    std::ofstream f(path("no_forces.csv"));
    f << "t,h1,h2,h3\n";
    for (int k = 0; k < 20; ++k) f << 0.001 * k << ",0.3,0.3,0.3\n";
  }
  RunResult run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("no_forces.csv"), "--out",
                       path("x.yaml")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no_forces.csv"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("F1,F2,F3"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(path("x.yaml")));
  run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("no_forces.csv"), "--out", path("x.yaml"),
             "--friction", "coulomb"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown friction model 'coulomb'"), std::string::npos) << run.err;
  run = pkm({"excite", "--robot", path("guess.yaml"), "--duration", "-1", "--out", path("x.csv")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--duration"), std::string::npos) << run.err;
}

// Issue #18, defect 13: a log of the machine holding still wrote an unusable
// file, printed "physically consistent bodies: yes" and 15.7 MB of Ceres
// NaN-Jacobian messages; --out was checked only after the computation.
TEST_F(IdentCli, ALogThatDoesNotExciteIsRefusedBeforeAnythingIsWritten) {
  prs3::Configuration<double> c;
  ASSERT_EQ(prs3::compute_inverse_kinematics(prs3::Model<double>(truth_), Vec3<double>(0.0, 0.0, 0.0), c),
            KinematicsStatus::kOk);
  {
    std::ofstream f(path("still.csv"));
    f.precision(17);
    f << "t,h1,h2,h3,F1,F2,F3\n";
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.05);
    for (int k = 0; k < 2000; ++k) {
      f << 0.001 * k << "," << c.h_m[0] << "," << c.h_m[1] << "," << c.h_m[2];
      for (int i = 0; i < 3; ++i) f << "," << 20.0 + noise(rng);
      f << "\n";
    }
  }
  RunResult run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("still.csv"), "--out",
                       path("still.yaml")});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("does not excite the robot"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("physically consistent bodies: yes"), std::string::npos) << run.out;
  EXPECT_LT(run.out.size() + run.err.size(), 10000u);  // a message, not pages of solver output
  EXPECT_FALSE(fs::exists(path("still.yaml")));
  // --out is checked before the computation: a directory that does not exist.
  run = pkm({"identify", "--robot", path("guess.yaml"), "--log", path("still.csv"), "--out",
             path("no/such/dir/x.yaml")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--out: the directory of"), std::string::npos) << run.err;
}

// `pkm identify` exits 0 only with a file that loads: a machine without a
// rotor (actuator.rotor_inertia 0) and 1 % force noise, where the free
// estimate of the rotor inertia scatters around 0 (before the fits' bounds
// and the re-load, 6 of 8 noise seeds exited 0 with a negative rotor_inertia
// in a file every command rejects: seeds 2, 4, 5 gave −7.2e-08, −1.1e-08,
// −2.6e-08 kg·m²).
TEST_F(IdentCli, ExitsZeroOnlyWithAFileThatLoads) {
  prs3::Parameters<double> truth = truth_;
  truth.actuator.rotor_inertia_kgm2 = 0;
  save_robot(truth, path("truth.yaml"), "test truth without a rotor");
  prs3::Parameters<double> guess = guessed_robot(truth);
  guess.actuator.rotor_inertia_kgm2 = 1e-7;  // a data-sheet value
  save_robot(guess, path("guess.yaml"), "test guess");
  const std::string train = simulate("train", "3", "6");
  for (const int seed : {2, 4, 5}) {
    SCOPED_TRACE("noise seed " + std::to_string(seed));
    add_noise(train, path("train_log.csv"), static_cast<std::uint64_t>(seed));
    const RunResult run = pkm(
        {"identify", "--robot", path("guess.yaml"), "--log", path("train_log.csv"), "--out", path("identified.yaml")});
    ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
    EXPECT_NE(run.out.find("re-loaded"), std::string::npos) << run.out;
    prs3::Parameters<double> p;
    try {
      p = load_robot(path("identified.yaml")).prs3;
    } catch (const RobotFileError& e) {
      ADD_FAILURE() << "pkm identify exited 0 with a file the loader rejects: " << e.what();
      continue;
    }
    std::printf("noise seed %d: rotor inertia %.6g kg m^2\n", seed, p.actuator.rotor_inertia_kgm2);
    EXPECT_GE(p.actuator.rotor_inertia_kgm2, 0.0);
    for (const auto& entry : fs::directory_iterator(dir_)) {
      EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();  // no temporary left
    }
  }
}

// The identified-model-in-the-loop workflow (docs/identification.md §8), its
// short variant (a 6 s excitation) as the script runs it: pkm excite → pkm run
// on the plant huang2025-actual → pkm identify from the run log → tracking
// with the nominal and with the identified file. Checked here from the files
// the script leaves, independently of its table: the identified file loads,
// its slider friction is the plant's (6 N, 40 N·s/m), and it tracks (52)
// better than the nominal file on every axis (RMS over t ≥ 0.5 s).
TEST(IdentifiedModelInTheLoop, ShortScriptIdentifiedFileLoadsAndTracksBetterOnEveryAxis) {
  const fs::path dir = fs::path(PKM_APP_TEST_WORK_DIR) / "identified_model_in_the_loop";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const RunResult run = test::run_binary("bash", {test::source_path("scripts/identified-model-in-the-loop.sh"),
                                                  "--short", PKM_BINARY},
                                         dir, "WORK_DIR=" + shell_quote(dir.string()) + " ");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("| z (µm) |"), std::string::npos) << run.out;
  EXPECT_TRUE(fs::exists(dir / "identified-model-in-the-loop.md"));
  prs3::Parameters<double> p;
  try {
    p = load_robot((dir / "huang2025-identified.yaml").string()).prs3;
  } catch (const RobotFileError& e) {
    FAIL() << e.what();
  }
  EXPECT_NEAR(p.friction.prismatic.coulomb_N / 6.0, 1.0, 0.02);
  EXPECT_NEAR(p.friction.prismatic.viscous_Ns_per_m / 40.0, 1.0, 0.02);
  auto rms = [&](const std::string& name) {
    const CsvTable t = read_csv((dir / name).string());
    Vec3<double> ss = Vec3<double>::Zero();
    int n = 0;
    for (std::size_t r = 0; r < t.row_count(); ++r) {
      if (t.at(r, "t") < 0.5) continue;
      ++n;
      int i = 0;
      for (const char* axis : {"z", "alpha", "beta"}) {
        ss[i++] += std::pow(t.at(r, std::string(axis) + "_true") - t.at(r, std::string(axis) + "_ref"), 2);
      }
    }
    EXPECT_GT(n, 2000) << name;
    return Vec3<double>((ss / n).cwiseSqrt());
  };
  const Vec3<double> nominal = rms("track-nominal.csv"), identified = rms("track-identified.csv");
  std::printf("RMS z, alpha, beta: nominal %.4g m %.4g rad %.4g rad, identified %.4g m %.4g rad %.4g rad\n",
              nominal[0], nominal[1], nominal[2], identified[0], identified[1], identified[2]);
  for (int i = 0; i < 3; ++i) EXPECT_LT(identified[i], nominal[i]) << "axis " << i;
}

}  // namespace
}  // namespace pkm::io
