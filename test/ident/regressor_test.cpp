// The regressor against the dynamics it was differentiated from, and against
// the independent virtual-power inverse dynamics; the friction fixed point
// against compute_joint_reactions.
#include <gtest/gtest.h>

#include <random>

#include "ident_fixtures.hpp"
#include "pkm/ident/friction_model.hpp"
#include "pkm/ident/regressor.hpp"
#include "pkm/prs3/dynamics.hpp"

namespace pkm::ident {
namespace {

class Regressor : public ::testing::TestWithParam<const char*> {};

TEST_P(Regressor, ReproducesInverseDynamicsAndReactionsAtOtherParameters) {
  const prs3::Parameters<double> truth = test::truth_robot(GetParam());
  std::mt19937_64 rng(5);
  // Expand at a perturbed π₀, evaluate at the truth: tests linearity too.
  const prs3::Model<double> expansion(test::perturbed(truth, rng));
  const prs3::Model<double> model(truth);
  const auto pi = standard_parameters(truth);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3<double> q0 = central_pose(model);
  int checked = 0;
  for (int n = 0; n < 300 && checked < 100; ++n) {
    const Vec3<double> q = q0 + Vec3<double>(0.03 * u(rng), 0.2 * u(rng), 0.2 * u(rng));
    const Vec3<double> qd(0.2 * u(rng), u(rng), u(rng)), qdd(2 * u(rng), 10 * u(rng), 10 * u(rng));
    SampleRegressor s;
    if (compute_sample_regressor(expansion, q, qd, qdd, s) != KinematicsStatus::kOk) continue;
    ++checked;
    prs3::DynamicsData<double> data;
    Vec3<double> F_vp = Vec3<double>::Zero();  // set by compute_inverse_dynamics (GCC 12 -Wmaybe-uninitialized)
    ASSERT_EQ(prs3::compute_inverse_dynamics(model, q, qd, qdd, prs3::PlatformWrench<double>{}, data, F_vp),
              KinematicsStatus::kOk);
    const Vec3<double> F_y = s.rows.block<3, kStandardCount>(kRowF, 0) * pi + s.rows.block<3, 1>(kRowF, kStandardCount);
    EXPECT_LE((F_y - F_vp).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, F_vp.cwiseAbs().maxCoeff()));
    // With friction: the fixed point on the affine maps equals the Newton–Euler reactions.
    prs3::JointReactions<double> ne;
    ASSERT_EQ(prs3::compute_joint_reactions(model, q, qd, qdd, prs3::PlatformWrench<double>{},
                                            prs3::ReactionOptions{}, data, ne),
              KinematicsStatus::kOk);
    const Vec3<double> F_f = compute_model_forces(s, pi.data(), truth.friction);
    EXPECT_LE((F_f - ne.F_N).cwiseAbs().maxCoeff(), 1e-9 * std::max(1.0, ne.F_N.cwiseAbs().maxCoeff()));
    // And the friction is not negligible there (the comparison could fail).
    EXPECT_GT((ne.F_N - F_vp).norm(), 1e-3);
  }
  EXPECT_EQ(checked, 100);
}

INSTANTIATE_TEST_SUITE_P(Robots, Regressor, ::testing::Values("huang2025", "chen2021"));

}  // namespace
}  // namespace pkm::ident
