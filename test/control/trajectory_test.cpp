// Tests for include/pkm/control/trajectory.hpp: every analytic trajectory's
// rates against central differences of its positions.
#include "pkm/control/trajectory.hpp"

#include <gtest/gtest.h>

namespace pkm::control {
namespace {

void expect_consistent_derivatives(const Trajectory& traj, double t0, double t1) {
  const double eps = 1e-5;
  for (double t = t0; t <= t1; t += (t1 - t0) / 37) {
    const TrajectorySample s = traj.sample(t);
    const TrajectorySample a = traj.sample(t + eps), b = traj.sample(t - eps);
    EXPECT_LE(((a.q - b.q) / (2 * eps) - s.qd).cwiseAbs().maxCoeff(), 1e-7) << "t = " << t;
    EXPECT_LE(((a.qd - b.qd) / (2 * eps) - s.qdd).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
  }
}

TEST(Trajectory, PaperTrajectoriesHaveExactDerivatives) {
  expect_consistent_derivatives({Huang2025SlidingMode{}}, 0.01, 3.0);
  expect_consistent_derivatives({Huang2025Experiment54{}}, 0.01, 2.0);
  expect_consistent_derivatives({Huang2025Experiment55{}}, 0.01, 2.0);
  expect_consistent_derivatives({Chen2021Cone{}}, 0.01, 5.0);
  expect_consistent_derivatives({Minh2020Circle{}}, 0.01, 2.0);
  expect_consistent_derivatives({QuinticMove{Vec3<double>(0, 0, 0), Vec3<double>(0.01, 0.1, -0.1), 0.5, 1.0}}, 0.51, 1.49);
}

TEST(Trajectory, HuangSlidingModeStartsAlphaOnTargetAndBetaAt45Degrees) {
  const TrajectorySample s = Trajectory{Huang2025SlidingMode{}}.sample(0.0);
  EXPECT_DOUBLE_EQ(s.q[0], 0.0);
  EXPECT_DOUBLE_EQ(s.q[1], 0.0);
  EXPECT_NEAR(s.q[2], std::numbers::pi / 4, 1e-15);
}

TEST(Trajectory, QuinticIsRestToRest) {
  const QuinticMove m{Vec3<double>(0, 0, 0), Vec3<double>(0.02, 0.1, -0.1), 1.0, 2.0};
  const TrajectorySample start = m.sample(1.0), end = m.sample(3.0), mid = m.sample(2.0);
  EXPECT_LE(start.qd.norm() + start.qdd.norm() + end.qd.norm() + end.qdd.norm(), 1e-15);
  EXPECT_LE((end.q - m.goal).norm(), 1e-15);
  EXPECT_LE((mid.q - 0.5 * (m.start + m.goal)).norm(), 1e-15);
}

TEST(Trajectory, TableInterpolatesAndHoldsAtTheEnds) {
  std::vector<double> t;
  std::vector<Vec3<double>> q;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.01 * k);
    q.emplace_back(0.01 * k * 0.01 * k, 0, 0);  // z = t²
  }
  const Trajectory traj{TableTrajectory::from_positions(t, q)};
  EXPECT_NEAR(traj.sample(0.505).q[0], 0.5 * (0.25 + 0.2601), 1e-15);
  EXPECT_NEAR(traj.sample(0.5).qd[0], 1.0, 1e-12);   // central difference of t² is exact
  EXPECT_NEAR(traj.sample(0.5).qdd[0], 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(traj.sample(5.0).q[0], 1.0);
  EXPECT_DOUBLE_EQ(traj.sample(-1.0).q[0], 0.0);
}

}  // namespace
}  // namespace pkm::control
