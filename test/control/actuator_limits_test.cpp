// Tests for include/pkm/control/actuator_limits.hpp.
#include "pkm/control/actuator_limits.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace pkm::control {
namespace {

ActuatorLimitsConfig config() {
  ActuatorLimitsConfig c;
  c.force_max_N = 100;
  c.slew_rate_max_N_per_s = 1e5;  // 100 N per ms
  c.slider_min_m = 0.0;
  c.slider_max_m = 0.5;
  return c;
}

TEST(ActuatorLimits, SaturatesSlewsAndGuardsTheStroke) {
  ActuatorLimiter limiter(config());
  Vec3<double> F(250, -30, 10);
  std::uint8_t flags = limiter.apply(F, Vec3<double>(0.2, 0.2, 0.2), 1e-3);
  EXPECT_EQ(F, Vec3<double>(100, -30, 10));  // 250 → saturated to 100; slew allows 100 N in 1 ms
  EXPECT_TRUE(flags & kLimitSaturated);
  F << -100, -30, 10;  // a jump of 200 N on axis 1
  flags = limiter.apply(F, Vec3<double>(0.2, 0.2, 0.2), 1e-3);
  EXPECT_DOUBLE_EQ(F[0], 0.0);
  EXPECT_TRUE(flags & kLimitSlewed);
  // Beyond the top of the stroke, pushing further up is refused, pulling back is not.
  F << 10, -10, 0;
  flags = limiter.apply(F, Vec3<double>(0.6, 0.6, 0.2), 1e-3);
  EXPECT_DOUBLE_EQ(F[0], 0.0);
  EXPECT_DOUBLE_EQ(F[1], -10.0);
  EXPECT_TRUE(flags & kLimitStroke);
}

TEST(ActuatorLimits, NonFiniteCommandOrMeasurementIsASafeStop) {
  ActuatorLimiter limiter(config());
  Vec3<double> F(1, std::numeric_limits<double>::quiet_NaN(), 3);
  EXPECT_EQ(limiter.apply(F, Vec3<double>(0.2, 0.2, 0.2), 1e-3), kLimitNonFinite);
  EXPECT_EQ(F, Vec3<double>::Zero());
  F << 1, 2, 3;
  EXPECT_EQ(limiter.apply(F, Vec3<double>(0.2, INFINITY, 0.2), 1e-3), kLimitNonFinite);
  EXPECT_EQ(F, Vec3<double>::Zero());
}

}  // namespace
}  // namespace pkm::control
