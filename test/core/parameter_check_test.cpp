// Tests for include/pkm/core/parameter_check.hpp: the checks every mechanism
// shares name the robot-file key and the offending value.
#include "pkm/core/parameter_check.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace pkm {
namespace {

TEST(SharedParameterCheck, InertiaMustBeSymmetricPositiveAndObeyTheTriangleInequality) {
  EXPECT_FALSE(detail::check_inertia(Vec3<double>(1, 1, 1).asDiagonal(), true).has_value());
  EXPECT_FALSE(detail::check_inertia(Vec3<double>(0, 1, 1).asDiagonal(), false).has_value());  // slender bar
  EXPECT_TRUE(detail::check_inertia(Vec3<double>(0, 1, 1).asDiagonal(), true).has_value());
  const auto triangle = detail::check_inertia(Vec3<double>(1, 1, 3).asDiagonal(), true);
  ASSERT_TRUE(triangle.has_value());
  EXPECT_NE(triangle->find("triangle"), std::string::npos) << *triangle;
  Mat3<double> skew = Mat3<double>::Identity();
  skew(0, 1) = 0.1;
  EXPECT_NE(detail::check_inertia(skew, true).value_or("").find("symmetric"), std::string::npos);
}

TEST(SharedParameterCheck, CoincidentColumnsAreNamed) {
  const auto p = check_column_azimuths({0.0, 2.0, 2.0 + 2 * std::numbers::pi});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->key, "column_azimuths_deg");
  EXPECT_NE(p->reason.find("columns 2 and 3"), std::string::npos) << p->reason;
}

TEST(SharedParameterCheck, ActuatorAndLimitsNameTheirKey) {
  ActuatorParameters<double> a;
  Limits<double> lim;
  EXPECT_FALSE(check_actuator_and_limits(a, lim).has_value());
  a.efficiency = 1.5;
  EXPECT_EQ(check_actuator_and_limits(a, lim).value().key, "actuator.efficiency");
  a.efficiency = 0.9;
  a.encoder_counts_per_rev = 0;
  EXPECT_EQ(check_actuator_and_limits(a, lim).value().key, "actuator.encoder_counts_per_rev");
  a.encoder_counts_per_rev = 4096;
  lim.slider_min_m = 0.5;
  lim.slider_max_m = 0.1;
  const auto p = check_actuator_and_limits(a, lim);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->key, "limits.slider_min");
  EXPECT_NE(p->reason.find("0.5"), std::string::npos) << p->reason;
}

// Issue #18, defect 2: counts per revolution checked as a whole number and
// against the 32-bit position object 0x6064 over the whole stroke.
TEST(SharedParameterCheck, EncoderCountsMustBeWholeAndFitThe32BitPositionOverTheStroke) {
  ActuatorParameters<double> a;
  a.screw_lead_m = 0.005;
  Limits<double> lim;
  lim.slider_min_m = -0.2;
  lim.slider_max_m = 1.0;
  a.encoder_counts_per_rev = 131072;  // 2^17: 1 m is 2.6e7 counts
  EXPECT_FALSE(check_actuator_and_limits(a, lim).has_value());
  a.encoder_counts_per_rev = 1.5;
  ASSERT_TRUE(check_actuator_and_limits(a, lim).has_value());
  EXPECT_EQ(check_actuator_and_limits(a, lim)->key, "actuator.encoder_counts_per_rev");
  for (double cpr : {134217728.0, 1e30}) {  // 2^27: 1 m is 2.7e10 counts; 1e30
    a.encoder_counts_per_rev = cpr;
    const auto p = check_actuator_and_limits(a, lim);
    ASSERT_TRUE(p.has_value()) << cpr;
    EXPECT_EQ(p->key, "actuator.encoder_counts_per_rev");
    EXPECT_NE(p->reason.find("0x6064"), std::string::npos) << p->reason;
  }
  a.encoder_counts_per_rev = 16777216;  // 2^24: 1 m is 3.4e9 counts > 2^31
  EXPECT_TRUE(check_actuator_and_limits(a, lim).has_value());
  lim.slider_max_m = 0.6;  // 2.0e9 counts: fits
  lim.slider_min_m = 0.0;
  EXPECT_FALSE(check_actuator_and_limits(a, lim).has_value());
}

}  // namespace
}  // namespace pkm
