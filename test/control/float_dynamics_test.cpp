/// \file float_dynamics_test.cpp
/// The dynamics on the real-time path in float against double, on the
/// workspace grid of every shipped robot (float_test_support.hpp): the 3-PRS
/// inverse dynamics (virtual power, Huang 2025 eq. (28)–(29)), the
/// Newton–Euler joint reactions with load-dependent friction (Chen 2021
/// eq. (36)–(52)) and the forward dynamics; the delta's projected model
/// (Minh 2020 eq. (20)) on both leg models. Bound: slider forces within 1e-4
/// of their range over the grid (docs/firmware.md). The measured worst cases
/// are printed for the table in docs/firmware.md.

#include <gtest/gtest.h>

#include <cstdio>

#include "float_test_support.hpp"
#include "pkm/delta/projected_dynamics.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/joint_reactions.hpp"

namespace pkm {
namespace {

// A motion of the size the papers' trajectories have: 0.05 m/s, 0.3 rad/s, …
const Vec3<double> kQd(0.05, 0.3, -0.2);
const Vec3<double> kQdd(0.5, 2.0, -1.5);

TEST(FloatDynamics, Prs3InverseDynamicsReactionsAndForwardDynamicsOnEveryShippedRobot) {
  int robots = 0;
  for (const io::RobotDescription& robot : test::shipped_robots()) {
    if (robot.mechanism != io::Mechanism::kPrs3) continue;
    ++robots;
    const prs3::Model<double> model(robot.prs3);
    const prs3::Model<float> model_f(robot.prs3.cast<float>());
    const std::vector<Vec3<double>> grid = test::prs3_grid(model);
    ASSERT_GE(grid.size(), 100u) << robot.name;
    test::MaxError inverse, reactions, forward;
    int reaction_iterations_f = 0, reaction_iterations_d = 0;
    for (const Vec3<double>& q : grid) {
      prs3::DynamicsData<double> data;
      prs3::DynamicsData<float> data_f;
      Vec3<double> F = Vec3<double>::Zero();
      Vec3<float> F_f = Vec3<float>::Zero();
      ASSERT_EQ(prs3::compute_inverse_dynamics(model, q, kQd, kQdd, {}, data, F), KinematicsStatus::kOk);
      ASSERT_EQ(prs3::compute_inverse_dynamics(model_f, Vec3<float>(q.cast<float>()), Vec3<float>(kQd.cast<float>()),
                                               Vec3<float>(kQdd.cast<float>()), {}, data_f, F_f),
                KinematicsStatus::kOk)
          << robot.name << " q = " << q.transpose();
      inverse.add(F, F_f.cast<double>());

      prs3::JointReactions<double> r;
      prs3::JointReactions<float> r_f;
      ASSERT_EQ(prs3::compute_joint_reactions(model, q, kQd, kQdd, {}, {}, data, r), KinematicsStatus::kOk);
      ASSERT_EQ(prs3::compute_joint_reactions(model_f, Vec3<float>(q.cast<float>()), Vec3<float>(kQd.cast<float>()),
                                              Vec3<float>(kQdd.cast<float>()), {}, {}, data_f, r_f),
                KinematicsStatus::kOk);
      EXPECT_TRUE(r_f.converged) << robot.name << ": the float friction fixed point did not converge at q = "
                                 << q.transpose();
      reaction_iterations_f = std::max(reaction_iterations_f, r_f.iterations);
      reaction_iterations_d = std::max(reaction_iterations_d, r.iterations);
      reactions.add(r.F_N, r_f.F_N.cast<double>());

      // Forward dynamics for the forces just found: q̈ back (relative to its range).
      Vec3<double> qdd = Vec3<double>::Zero();
      Vec3<float> qdd_f = Vec3<float>::Zero();
      ASSERT_EQ(prs3::compute_forward_dynamics(model, q, kQd, F, {}, data, qdd), KinematicsStatus::kOk);
      ASSERT_EQ(prs3::compute_forward_dynamics(model_f, Vec3<float>(q.cast<float>()), Vec3<float>(kQd.cast<float>()),
                                               Vec3<float>(F.cast<float>()), {}, data_f, qdd_f),
                KinematicsStatus::kOk);
      forward.add(qdd, qdd_f.cast<double>());
    }
    std::printf("[ float    ] %-20s %3zu poses  inverse dynamics %.2e N (%.1e of range %.1f N)  reactions+friction "
                "%.2e N (%.1e, %d/%d iterations f/d)  forward dynamics %.1e of range\n",
                robot.name.c_str(), grid.size(), inverse.error, inverse.relative(), inverse.range.width(),
                reactions.error, reactions.relative(), reaction_iterations_f, reaction_iterations_d,
                forward.relative());
    EXPECT_LE(inverse.relative(), 1e-4) << robot.name;
    EXPECT_LE(reactions.relative(), 1e-4) << robot.name;
    EXPECT_LE(forward.relative(), 1e-4) << robot.name;
  }
  EXPECT_GE(robots, 5);
}

TEST(FloatDynamics, DeltaProjectedDynamicsOnBothLegModels) {
  int robots = 0;
  for (const io::RobotDescription& robot : test::shipped_robots()) {
    if (robot.mechanism != io::Mechanism::kLinearDelta3) continue;
    ++robots;
    const delta::Model<double> model(robot.delta);
    const delta::Model<float> model_f(robot.delta.cast<float>());
    const std::vector<Vec3<double>> grid = test::delta_grid(model);
    ASSERT_GE(grid.size(), 100u) << robot.name;
    const Vec3<double> pd(0.3, -0.2, 0.1), pdd(2.0, 1.0, -1.5);
    for (const delta::DeltaDynamicsModel which :
         {delta::DeltaDynamicsModel::kModel1RigidBars, delta::DeltaDynamicsModel::kModel2PointMasses}) {
      test::MaxError inverse;
      for (const Vec3<double>& p : grid) {
        delta::DeltaDynamicsData<double> data;
        delta::DeltaDynamicsData<float> data_f;
        Vec3<double> F = Vec3<double>::Zero();
        Vec3<float> F_f = Vec3<float>::Zero();
        ASSERT_EQ(delta::compute_inverse_dynamics(model, which, p, pd, pdd, data, F), KinematicsStatus::kOk);
        ASSERT_EQ(delta::compute_inverse_dynamics(model_f, which, Vec3<float>(p.cast<float>()),
                                                  Vec3<float>(pd.cast<float>()), Vec3<float>(pdd.cast<float>()),
                                                  data_f, F_f),
                  KinematicsStatus::kOk)
            << robot.name << " p = " << p.transpose();
        inverse.add(F, F_f.cast<double>());
      }
      std::printf("[ float    ] %-20s %3zu points model %d  inverse dynamics %.2e N (%.1e of range %.1f N)\n",
                  robot.name.c_str(), grid.size(), which == delta::DeltaDynamicsModel::kModel1RigidBars ? 1 : 2,
                  inverse.error, inverse.relative(), inverse.range.width());
      EXPECT_LE(inverse.relative(), 1e-4) << robot.name;
    }
  }
  EXPECT_GE(robots, 1);
}

}  // namespace
}  // namespace pkm
