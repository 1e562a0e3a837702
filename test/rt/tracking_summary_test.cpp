// Tests for pkm/rt/tracking_summary.hpp: the error it summarises is plant
// truth − reference when the record has a truth, else estimate − reference
// (a plant on a bus has only its encoders), and it says which.
#include "pkm/rt/tracking_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pkm::rt {
namespace {

CycleRecord record(double t, const Vec3<double>& estimate_error, const Vec3<double>& q_true) {
  CycleRecord r;
  r.t_s = t;
  r.q_ref = Vec3<double>(1, 2, 3);
  r.error = estimate_error;
  r.q_true = q_true;
  return r;
}

TEST(TrackingSummary, UsesTheTruthWhenThereIsOneAndSaysSo) {
  TrackingSummary s;
  s.add(record(0.0, Vec3<double>(9, 9, 9), Vec3<double>(1.5, 2, 3)));
  s.add(record(0.001, Vec3<double>(9, 9, 9), Vec3<double>(0.5, 2, 3)));
  EXPECT_TRUE(s.from_truth());
  EXPECT_EQ(s.truth_count(), 2u);
  EXPECT_DOUBLE_EQ(s.rms()[0], 0.5);
  EXPECT_DOUBLE_EQ(s.max_abs()[0], 0.5);
}

TEST(TrackingSummary, FallsBackToTheEstimateWithoutTruth) {
  const Vec3<double> nan = Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  TrackingSummary s;
  s.add(record(0.0, Vec3<double>(0.3, 0, -0.4), nan));
  s.add(record(0.001, Vec3<double>(-0.3, 0, 0.4), nan));
  EXPECT_FALSE(s.from_truth());
  EXPECT_EQ(s.truth_count(), 0u);
  EXPECT_DOUBLE_EQ(s.rms()[0], 0.3);
  EXPECT_DOUBLE_EQ(s.rms()[2], 0.4);
  EXPECT_DOUBLE_EQ(s.initial_error()[2], -0.4);
}

// Issue #16: an error that never comes back into its band has no settling
// time; settled() says so instead of a settling time equal to the run length.
TEST(TrackingSummary, SaysWhenAnAxisHasNotSettled) {
  const Vec3<double> nan = Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  TrackingSummary s(Vec3<double>::Constant(1e-3), 0.02);  // band: max(2 % |e(0)|, 1 mm)
  // Axis 0 decays into its band at t = 0.002 and stays; axis 1 leaves its band
  // and is still outside at the end; axis 2 never leaves it.
  s.add(record(0.000, Vec3<double>(1.0, 0.0, 0.0), nan));
  s.add(record(0.001, Vec3<double>(0.5, 0.0, 0.0), nan));
  s.add(record(0.002, Vec3<double>(0.01, 0.5, 0.0), nan));
  s.add(record(0.003, Vec3<double>(0.005, 0.6, 0.0), nan));
  EXPECT_DOUBLE_EQ(s.band()[0], 0.02);
  EXPECT_TRUE(s.settled()[0]);
  EXPECT_DOUBLE_EQ(s.settling_time()[0], 0.002);  // last outside at 0.001, plus one period
  EXPECT_FALSE(s.settled()[1]);
  EXPECT_DOUBLE_EQ(s.settling_time()[1], 0.004);  // the run length: not a settling time
  EXPECT_TRUE(s.settled()[2]);
  EXPECT_DOUBLE_EQ(s.settling_time()[2], 0.0);
}

}  // namespace
}  // namespace pkm::rt
