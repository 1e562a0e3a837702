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

}  // namespace
}  // namespace pkm::rt
