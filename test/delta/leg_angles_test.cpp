// The Model-1 leg chart (Minh 2020 eq. (12), Fig. 3): the angles from IK reproduce
// eq. (12) as printed (with d = −h), the inverse chart inverts the chart, the
// derivatives match central finite differences, and the Cardan axes give
// ė = ω × e.
#include "pkm/delta/leg_angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "delta_fixtures.hpp"
#include "pkm/delta/inverse_kinematics.hpp"

namespace pkm::delta {
namespace {

TEST(DeltaLegAngles, InverseKinematicsAnglesReproducePaperEquation12) {
  std::mt19937_64 rng(12);
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Parameters<double> par = test::minh2020_parameters(branch);
    const Model<double> model(par);
    const double R = par.base_radius_m, r = par.platform_radius_m, l = par.rod_length_m;
    for (double z : test::kHeights_m) {
      for (int k = 0; k < test::test_volume(100); ++k) {
        const Vec3<double> p = test::random_position(rng, z);
        Configuration<double> c;
        ASSERT_EQ(compute_inverse_kinematics(model, p, c), KinematicsStatus::kOk);
        for (int i = 0; i < 3; ++i) {
          const double a = par.column_azimuth_rad[i];
          const double th = c.theta_rad[i], ga = c.gamma_rad[i];
          const double d = -c.h_m[i];
          // Minh 2020 eq. (12), term by term.
          const double x = (R - r) * std::cos(a) + l * std::cos(a) * std::cos(th) * std::cos(ga) -
                           l * std::sin(a) * std::sin(ga);
          const double y = (R - r) * std::sin(a) + l * std::sin(a) * std::cos(th) * std::cos(ga) +
                           l * std::cos(a) * std::sin(ga);
          const double zz = -d - l * std::sin(th) * std::cos(ga);
          EXPECT_NEAR(x, p[0], 1e-15);
          EXPECT_NEAR(y, p[1], 1e-15);
          EXPECT_NEAR(zz, p[2], 1e-15);
          // The documented ranges: γ ∈ [−π/2, π/2]; sin θ > 0 for sliders above.
          EXPECT_LE(std::abs(ga), std::numbers::pi / 2);
          EXPECT_GT((branch == SliderBranch::kAbove ? 1 : -1) * std::sin(th), 0.0);
          // Legs lean toward the axis in this workspace: cos θ < 0 (θ ∈ (π/2, π) above).
          EXPECT_LT(std::cos(th), 0.0);
        }
      }
    }
  }
}

TEST(DeltaLegAngles, InverseChartInvertsChart) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> theta(-3.1, 3.1), gamma(-1.5, 1.5), azimuth(-3.1, 3.1);
  for (int k = 0; k < test::test_volume(1000); ++k) {
    const double a = azimuth(rng);
    const Vec3<double> u(std::cos(a), std::sin(a), 0);
    const double th = theta(rng), ga = gamma(rng);
    LegDirection<double> d;
    compute_leg_direction(u, th, ga, d);
    EXPECT_NEAR(d.e.norm(), 1.0, 1e-15);
    double th2 = 0, ga2 = 0;
    compute_leg_angles(u, Vec3<double>(0.242 * d.e), th2, ga2);
    EXPECT_NEAR(th2, th, 1e-13);
    EXPECT_NEAR(ga2, ga, 1e-13);
  }
}

TEST(DeltaLegAngles, DerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> theta(-3.0, 3.0), gamma(-1.4, 1.4), azimuth(-3.1, 3.1);
  const double h = 1e-5;
  for (int k = 0; k < test::test_volume(200); ++k) {
    const double a = azimuth(rng);
    const Vec3<double> u(std::cos(a), std::sin(a), 0);
    const double th = theta(rng), ga = gamma(rng);
    LegDirection<double> d, tp, tm, gp, gm;
    compute_leg_direction(u, th, ga, d);
    compute_leg_direction(u, th + h, ga, tp);
    compute_leg_direction(u, th - h, ga, tm);
    compute_leg_direction(u, th, ga + h, gp);
    compute_leg_direction(u, th, ga - h, gm);
    EXPECT_LT((d.e_theta - (tp.e - tm.e) / (2 * h)).norm(), 1e-9);
    EXPECT_LT((d.e_gamma - (gp.e - gm.e) / (2 * h)).norm(), 1e-9);
    EXPECT_LT((d.e_theta_theta - (tp.e_theta - tm.e_theta) / (2 * h)).norm(), 1e-9);
    EXPECT_LT((d.e_theta_gamma - (gp.e_theta - gm.e_theta) / (2 * h)).norm(), 1e-9);
    EXPECT_LT((d.e_theta_gamma - (tp.e_gamma - tm.e_gamma) / (2 * h)).norm(), 1e-9);
    EXPECT_LT((d.e_gamma_gamma - (gp.e_gamma - gm.e_gamma) / (2 * h)).norm(), 1e-9);
    // The orthogonality the angle rates rely on.
    EXPECT_NEAR(d.e_theta.dot(d.e_gamma), 0.0, 1e-15);
    EXPECT_NEAR(d.e_theta.dot(d.e), 0.0, 1e-15);
    EXPECT_NEAR(d.e_gamma.dot(d.e), 0.0, 1e-15);
    EXPECT_NEAR(d.e_theta.norm(), std::abs(std::cos(ga)), 1e-15);
    EXPECT_NEAR(d.e_gamma.norm(), 1.0, 1e-15);
    // Cardan angular velocity: ė = ω × e for any (θ̇, γ̇).
    const double th_d = 0.7, ga_d = -1.3;
    const Vec3<double> e_dot = d.e_theta * th_d + d.e_gamma * ga_d;
    const Vec3<double> w = th_d * d.axis_theta + ga_d * d.axis_gamma;
    EXPECT_LT((w.cross(d.e) - e_dot).norm(), 1e-15);
    // Minh 2020 Model-1 kinetic energy structure (M_i in eq. (9)): body-frame ω has
    // |ω·e|² = θ̇² sin²γ and |ω ⊥ e|² = θ̇² cos²γ + γ̇².
    EXPECT_NEAR(std::pow(w.dot(d.e), 2), th_d * th_d * std::pow(std::sin(ga), 2), 1e-14);
    EXPECT_NEAR((w - w.dot(d.e) * d.e).squaredNorm(),
                th_d * th_d * std::pow(std::cos(ga), 2) + ga_d * ga_d, 1e-14);
  }
}

}  // namespace
}  // namespace pkm::delta
