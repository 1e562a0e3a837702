// Tests for include/pkm/core/rotation.hpp: the charts, E(Θ) and Ė(Θ, Θ̇)
// against finite differences of the rotation matrix itself.
#include "pkm/core/rotation.hpp"

#include <gtest/gtest.h>

#include <random>

namespace pkm {
namespace {

Mat3<double> rotation(RotationChart chart, const Vec3<double>& th) {
  return rotation_from_angles(chart, th[0], th[1], th[2]);
}

class RotationChartTest : public ::testing::TestWithParam<RotationChart> {};

TEST_P(RotationChartTest, ChartsComposeElementaryRotationsInTheirOrder) {
  const RotationChart chart = GetParam();
  const Vec3<double> th(0.3, -0.2, 0.7);
  const Mat3<double> expected = chart == RotationChart::kZyx
                                    ? Mat3<double>(rotation_z(th[2]) * rotation_y(th[1]) * rotation_x(th[0]))
                                    : Mat3<double>(rotation_x(th[0]) * rotation_y(th[1]) * rotation_z(th[2]));
  EXPECT_LE((rotation(chart, th) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST_P(RotationChartTest, AngularVelocityMapMatchesFiniteDifferenceOfR) {
  const RotationChart chart = GetParam();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3<double> th(u(rng), u(rng), u(rng));
    const Vec3<double> thd(u(rng), u(rng), u(rng));
    const double eps = 1e-6;
    // Ṙ Rᵀ = [ω]× (world-frame angular velocity).
    const Mat3<double> Rd = (rotation(chart, th + eps * thd) - rotation(chart, th - eps * thd)) / (2 * eps);
    const Mat3<double> w_hat = Rd * rotation(chart, th).transpose();
    const Vec3<double> w_fd(w_hat(2, 1), w_hat(0, 2), w_hat(1, 0));
    const Vec3<double> w = angular_velocity_map(chart, th[0], th[1], th[2]) * thd;
    EXPECT_LE((w - w_fd).norm(), 1e-9 * (1 + w.norm()));
  }
}

TEST_P(RotationChartTest, AngularVelocityMapDerivativeMatchesFiniteDifference) {
  const RotationChart chart = GetParam();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3<double> th(u(rng), u(rng), u(rng));
    const Vec3<double> thd(u(rng), u(rng), u(rng));
    const double eps = 1e-6;
    const Vec3<double> a = th + eps * thd, b = th - eps * thd;
    const Mat3<double> Ed_fd = (angular_velocity_map(chart, a[0], a[1], a[2]) -
                                angular_velocity_map(chart, b[0], b[1], b[2])) /
                               (2 * eps);
    const Mat3<double> Ed =
        angular_velocity_map_derivative(chart, th[0], th[1], th[2], thd[0], thd[1], thd[2]);
    EXPECT_LE((Ed - Ed_fd).cwiseAbs().maxCoeff(), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(BothCharts, RotationChartTest,
                         ::testing::Values(RotationChart::kZyx, RotationChart::kXyz));

}  // namespace
}  // namespace pkm
