// Closed-form forward kinematics of the linear delta: FK∘IK = id and IK∘FK = id
// over the workspace on both branches, the equal-height case against its own
// closed form, wrong-branch, unreachable, singular and non-finite inputs.
#include "pkm/delta/forward_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "delta_fixtures.hpp"
#include "pkm/delta/inverse_kinematics.hpp"

namespace pkm::delta {
namespace {

TEST(DeltaForwardKinematics, RoundTripFromPositionOnBothBranches) {
  std::mt19937_64 rng(42);
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Model<double> model(test::minh2020_parameters(branch));
    double worst = 0;
    for (double z : test::kHeights_m) {
      for (int k = 0; k < test::test_volume(250); ++k) {
        const Vec3<double> p = test::random_position(rng, z);
        Configuration<double> ik, fk;
        ASSERT_EQ(compute_inverse_kinematics(model, p, ik), KinematicsStatus::kOk);
        const ForwardKinematicsReport rep = compute_forward_kinematics(model, ik.h_m, fk);
        ASSERT_EQ(rep.status, KinematicsStatus::kOk) << to_string(rep.status);
        EXPECT_TRUE(rep.on_configured_branch);
        EXPECT_TRUE(rep.branch_consistent);
        EXPECT_EQ(rep.branch_found, branch);
        EXPECT_LT(rep.residual_m, 1e-15);
        EXPECT_GT(rep.root_separation_m, 0.0);
        const double err = (fk.p_WP - p).cwiseAbs().maxCoeff();
        worst = std::max(worst, err);
        EXPECT_LE(err, 1e-12) << "p = " << p.transpose();
        EXPECT_EQ(fk.h_m, ik.h_m);
        for (int i = 0; i < 3; ++i) {
          EXPECT_LE((fk.n_BD_W[i] - ik.n_BD_W[i]).cwiseAbs().maxCoeff(), 1e-12);
          EXPECT_NEAR(fk.theta_rad[i], ik.theta_rad[i], 1e-11);
          EXPECT_NEAR(fk.gamma_rad[i], ik.gamma_rad[i], 1e-11);
        }
      }
    }
    std::ostringstream worst_text;
    worst_text << std::scientific << worst;
    RecordProperty(branch == SliderBranch::kAbove ? "worst_above_m" : "worst_below_m",
                   worst_text.str());
  }
}

TEST(DeltaForwardKinematics, RoundTripFromArbitraryHeights) {
  // Random slider heights (not produced by IK): FK then IK must give them back.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> spread(-0.06, 0.06);
  const Model<double> model(test::minh2020_parameters());
  for (int k = 0; k < test::test_volume(1000); ++k) {
    const Vec3<double> h(spread(rng), spread(rng), spread(rng));
    Configuration<double> fk, ik;
    const ForwardKinematicsReport rep = compute_forward_kinematics(model, h, fk);
    ASSERT_EQ(rep.status, KinematicsStatus::kOk) << h.transpose();
    ASSERT_EQ(compute_inverse_kinematics(model, fk.p_WP, ik), KinematicsStatus::kOk);
    EXPECT_LE((ik.h_m - h).cwiseAbs().maxCoeff(), 1e-13) << h.transpose();
  }
}

TEST(DeltaForwardKinematics, EqualHeightsGiveCentredPlatform) {
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    const Parameters<double> par = test::minh2020_parameters(branch);
    const Model<double> model(par);
    const double rr = par.base_radius_m - par.platform_radius_m;
    const double drop = std::sqrt(par.rod_length_m * par.rod_length_m - rr * rr);
    for (double h : {-0.3, 0.0, 0.17}) {
      Configuration<double> fk;
      const ForwardKinematicsReport rep = compute_forward_kinematics(model, Vec3<double>(h, h, h), fk);
      ASSERT_EQ(rep.status, KinematicsStatus::kOk);
      EXPECT_NEAR(fk.p_WP[0], 0.0, 1e-16);
      EXPECT_NEAR(fk.p_WP[1], 0.0, 1e-16);
      EXPECT_NEAR(fk.p_WP[2], h - model.branch_sign() * drop, 1e-15);
      EXPECT_NEAR(rep.root_separation_m, 2 * drop, 1e-15);
      // The mirror root is on the other side of every slider.
      EXPECT_FALSE(rep.other_root_on_branch);
    }
  }
}

TEST(DeltaForwardKinematics, RootBeyondALegHorizontalIsReported) {
  // Platform at the origin with leg 1 pointing up (slider below) and legs 2, 3
  // down. The lower root is this point (it lies below the plane of the sphere
  // centres), so a sliders-above machine would need leg 1 to pass horizontal.
  const Parameters<double> par = test::minh2020_parameters();
  const Model<double> model(par);
  const double rr = par.base_radius_m - par.platform_radius_m;
  const double v = std::sqrt(par.rod_length_m * par.rod_length_m - rr * rr);
  Configuration<double> fk;
  const ForwardKinematicsReport rep = compute_forward_kinematics(model, Vec3<double>(-v, v, v), fk);
  EXPECT_EQ(rep.status, KinematicsStatus::kActuationSingular);
  EXPECT_FALSE(rep.on_configured_branch);
  EXPECT_FALSE(rep.branch_consistent);
  EXPECT_LE(fk.p_WP.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(fk.n_BD_W[0][2], 0.0);
  EXPECT_LT(fk.n_BD_W[1][2], 0.0);
  EXPECT_LT(rep.residual_m, 1e-15);
}

// Circumradius by the independent formula abc / (4 area).
double circumradius(const Model<double>& model, const Vec3<double>& h) {
  Vec3<double> a[3];
  for (int i = 0; i < 3; ++i) a[i] = model.leg_offset(i) + Vec3<double>(0, 0, h[i]);
  const double A = (a[1] - a[2]).norm(), B = (a[2] - a[0]).norm(), C = (a[0] - a[1]).norm();
  const double area = 0.5 * (a[1] - a[0]).cross(a[2] - a[0]).norm();
  return A * B * C / (4 * area);
}

TEST(DeltaForwardKinematics, SpheresThatDoNotMeetAndForwardSingularity) {
  const Model<double> model(test::minh2020_parameters());
  const double l = model.parameters().rod_length_m;
  // Find H with circumradius(0, 0, H) = l by bisection on the independent formula.
  double lo = 0, hi = 1;
  ASSERT_LT(circumradius(model, Vec3<double>(0, 0, lo)), l);
  ASSERT_GT(circumradius(model, Vec3<double>(0, 0, hi)), l);
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (circumradius(model, Vec3<double>(0, 0, mid)) < l ? lo : hi) = mid;
  }
  Configuration<double> fk;
  // At the singular height the two roots meet.
  const ForwardKinematicsReport singular = compute_forward_kinematics(model, Vec3<double>(0, 0, lo), fk);
  EXPECT_EQ(singular.status, KinematicsStatus::kConstraintSingular);
  EXPECT_LT(singular.root_separation_m, 2 * kForwardSingularTolerance * l);
  // Beyond it the spheres do not meet.
  const ForwardKinematicsReport apart = compute_forward_kinematics(model, Vec3<double>(0, 0, lo + 1e-6), fk);
  EXPECT_EQ(apart.status, KinematicsStatus::kRodTooShort);
  EXPECT_EQ(compute_forward_kinematics(model, Vec3<double>(0, 0, 1.0), fk).status,
            KinematicsStatus::kRodTooShort);
  // Before it the roots are distinct and FK is back to normal.
  const ForwardKinematicsReport fine = compute_forward_kinematics(model, Vec3<double>(0, 0, lo - 1e-2), fk);
  EXPECT_NE(fine.status, KinematicsStatus::kConstraintSingular);
  EXPECT_GT(fine.root_separation_m, 1e-3);
}

TEST(DeltaForwardKinematics, NonFiniteInput) {
  const Model<double> model(test::minh2020_parameters());
  Configuration<double> fk;
  fk.p_WP << 1, 2, 3;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3; ++i) {
    Vec3<double> h(0.1, 0.1, 0.1);
    h[i] = i == 2 ? std::numeric_limits<double>::infinity() : nan;
    EXPECT_EQ(compute_forward_kinematics(model, h, fk).status, KinematicsStatus::kNonFiniteInput);
    EXPECT_EQ(fk.p_WP, Vec3<double>(1, 2, 3));
  }
}

}  // namespace
}  // namespace pkm::delta
