// Tests for include/pkm/core/friction.hpp (Chen 2021 eq. (30)–(35)).
#include "pkm/core/friction.hpp"

#include <gtest/gtest.h>

namespace pkm {
namespace {

JointFriction<double> law(FrictionLaw l, bool smooth) {
  JointFriction<double> f;
  f.law = l;
  f.mu = 0.05;
  f.viscous_Ns_per_m = 0.01;
  f.mu_static = 0.1;
  f.stribeck_velocity_m_s = 0.01;
  f.smooth = smooth;
  f.smoothing_velocity_m_s = 1e-4;
  return f;
}

TEST(Friction, ExactLawsFollowChen2021) {
  const double fn = 100.0;
  EXPECT_DOUBLE_EQ(friction_force(law(FrictionLaw::kCoulomb, false), 0.3, fn), 5.0);       // (30)–(31)
  EXPECT_DOUBLE_EQ(friction_force(law(FrictionLaw::kCoulomb, false), -0.3, fn), -5.0);
  EXPECT_DOUBLE_EQ(friction_force(law(FrictionLaw::kCoulomb, false), 0.0, fn), 0.0);
  EXPECT_DOUBLE_EQ(friction_force(law(FrictionLaw::kCoulombViscous, false), 0.3, fn), 5.0 + 0.003);  // (33)
  // (35): at low speed the level approaches the static μ_s f_n, at high speed μ f_n.
  EXPECT_NEAR(friction_force(law(FrictionLaw::kCoulombViscousStatic, false), 1e-9, fn), 10.0, 1e-9);
  EXPECT_NEAR(friction_force(law(FrictionLaw::kCoulombViscousStatic, false), 1.0, fn), 5.0 + 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(friction_force(law(FrictionLaw::kNone, false), 1.0, fn), 0.0);
}

TEST(Friction, SmoothFormIsOddContinuousAndConvergesToExact) {
  for (FrictionLaw l : {FrictionLaw::kCoulomb, FrictionLaw::kCoulombViscous, FrictionLaw::kCoulombViscousStatic}) {
    const auto smooth = law(l, true), exact = law(l, false);
    EXPECT_DOUBLE_EQ(friction_force(smooth, 0.0, 50.0), 0.0);
    for (double v : {1e-3, 0.02, 0.5}) {
      EXPECT_DOUBLE_EQ(friction_force(smooth, -v, 50.0), -friction_force(smooth, v, 50.0));
      EXPECT_NEAR(friction_force(smooth, v, 50.0), friction_force(exact, v, 50.0), 1e-6 * 50.0);
    }
    // Resisting: the force has the sign of the velocity.
    EXPECT_GT(friction_force(smooth, 1e-5, 50.0), 0.0);
  }
}

}  // namespace
}  // namespace pkm
