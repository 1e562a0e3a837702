// Zero-phase filter and differentiation against analytic signals; log reading.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ident_fixtures.hpp"
#include "pkm/ident/motion_data.hpp"

namespace pkm::ident {
namespace {

TEST(MotionData, ButterworthPassesSlowSineWithoutPhaseAndStopsFastOne) {
  const double fs = 1000;
  std::vector<double> slow(4000), fast(4000);
  for (std::size_t k = 0; k < slow.size(); ++k) {
    const double t = k / fs;
    slow[k] = std::sin(2 * std::numbers::pi * 1.0 * t);
    fast[k] = std::sin(2 * std::numbers::pi * 200.0 * t);
  }
  const auto ys = filtfilt_butterworth(slow, fs, {4, 20});
  const auto yf = filtfilt_butterworth(fast, fs, {4, 20});
  double err = 0, amp = 0;
  for (std::size_t k = 500; k < 3500; ++k) {
    err = std::max(err, std::abs(ys[k] - slow[k]));
    amp = std::max(amp, std::abs(yf[k]));
  }
  EXPECT_LT(err, 1e-5);   // |H(1 Hz)|² ≈ 1 − 1e-10, zero phase
  EXPECT_LT(amp, 1e-7);   // (20/200)^8 twice
  EXPECT_THROW(filtfilt_butterworth(slow, fs, {3, 20}), std::invalid_argument);
  EXPECT_THROW(filtfilt_butterworth(slow, fs, {4, 600}), std::invalid_argument);
}

TEST(MotionData, LogWithoutDerivativesGivesTaskRatesCloseToTruth) {
  const prs3::Parameters<double> robot = test::truth_robot("huang2025");
  const prs3::Model<double> model(robot);
  const test::Data d = test::simulate(robot, test::excitation(robot, 2, 5), 3.0, 1000, 0.0, 1);
  io::CsvTable log;
  log.source = "sim.csv";
  log.columns = {"t", "h1", "h2", "h3", "F1", "F2", "F3", "other"};
  for (std::size_t k = 0; k < d.motion.size(); ++k) {
    const auto& row = d.table.rows[k];
    log.rows.push_back({row[0], row[10], row[11], row[12], d.F[k][0], d.F[k][1], d.F[k][2], 42.0});
  }
  const MotionLog m = read_motion_log(log, robot, {4, 20});
  EXPECT_TRUE(m.derivatives_filtered);
  const std::vector<TaskSample> s = compute_task_motion(model, m);
  double eq = 0, eqd = 0, eqdd = 0, sq = 0, sqdd = 0;
  for (std::size_t k = 500; k + 500 < s.size(); ++k) {  // away from the filter's end effects
    eq = std::max(eq, (s[k].q - d.motion[k].q).cwiseAbs().maxCoeff());
    eqd = std::max(eqd, (s[k].qd - d.motion[k].qd).cwiseAbs().maxCoeff());
    eqdd = std::max(eqdd, (s[k].qdd - d.motion[k].qdd).cwiseAbs().maxCoeff());
    sq = std::max(sq, d.motion[k].qd.cwiseAbs().maxCoeff());
    sqdd = std::max(sqdd, d.motion[k].qdd.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(eq, 1e-8);
  EXPECT_LT(eqd, 1e-4 * sq);
  EXPECT_LT(eqdd, 1e-2 * sqdd);
  // Missing force columns: a clear error naming the file.
  io::CsvTable bad = log;
  bad.columns = {"t", "h1", "h2", "h3", "X1", "X2", "X3", "other"};
  try {
    read_motion_log(bad, robot);
    FAIL();
  } catch (const io::CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.csv"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("F1"), std::string::npos);
  }
}

}  // namespace
}  // namespace pkm::ident
