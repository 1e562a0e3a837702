// Tests for include/pkm/sim/force_table.hpp: F(t) of `pkm sim --force-csv`
// and the Python Robot.simulate(force=..., force_times=...): exact at the
// samples, linear between them, held at the ends, and every malformed table
// named with its sample.
#include "pkm/sim/force_table.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace pkm::sim {
namespace {

ForceTable three_samples() {
  ForceTable t;
  t.t_s = {0.0, 0.1, 0.3};
  t.force_N = {Vec3<double>(1, 2, 3), Vec3<double>(3, 2, -1), Vec3<double>(0, 0, 5)};
  return t;
}

TEST(ForceTable, ExactAtSamplesLinearBetweenHeldAtTheEnds) {
  const ForceTable t = three_samples();
  ASSERT_EQ(force_table_problem(t), "");
  for (std::size_t k = 0; k < t.t_s.size(); ++k) EXPECT_EQ(interpolate_force(t, t.t_s[k]), t.force_N[k]) << k;
  EXPECT_EQ(interpolate_force(t, -5.0), t.force_N.front());
  EXPECT_EQ(interpolate_force(t, 7.0), t.force_N.back());
  // Midpoints: the mean of the neighbours; a quarter of the way: 3/4 + 1/4.
  const Vec3<double> mid = interpolate_force(t, 0.05);
  EXPECT_NEAR(mid[0], 2.0, 1e-15);
  EXPECT_NEAR(mid[2], 1.0, 1e-15);
  const Vec3<double> quarter = interpolate_force(t, 0.15);
  EXPECT_NEAR(quarter[0], 0.75 * 3 + 0.25 * 0, 1e-15);
  EXPECT_NEAR(quarter[2], 0.75 * -1 + 0.25 * 5, 1e-15);
}

TEST(ForceTable, OneSampleIsAConstant) {
  ForceTable t;
  t.t_s = {0.3};
  t.force_N = {Vec3<double>(4, 5, 6)};
  ASSERT_EQ(force_table_problem(t), "");
  EXPECT_EQ(interpolate_force(t, 0.0), t.force_N[0]);
  EXPECT_EQ(interpolate_force(t, 1.0), t.force_N[0]);
}

TEST(ForceTable, ProblemsNameTheSample) {
  EXPECT_EQ(force_table_problem(ForceTable{}), "no samples");
  ForceTable t = three_samples();
  t.force_N.pop_back();
  EXPECT_EQ(force_table_problem(t), "3 times for 2 forces");
  t = three_samples();
  t.t_s[2] = 0.1;
  EXPECT_EQ(force_table_problem(t), "sample 3: times must increase strictly");
  t = three_samples();
  t.t_s[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(force_table_problem(t), "sample 1: time is not finite");
  t = three_samples();
  t.force_N[1][2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(force_table_problem(t), "sample 2: non-finite force");
}

}  // namespace
}  // namespace pkm::sim
