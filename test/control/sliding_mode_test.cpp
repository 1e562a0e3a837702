// Tests for include/pkm/control/sliding_mode.hpp on the feedback-linearised
// plant (q̈ = v), as Huang 2025 §4.2 simulates it.
#include "pkm/control/sliding_mode.hpp"

#include <gtest/gtest.h>

#include "pkm/control/trajectory.hpp"

namespace pkm::control {
namespace {

TEST(SlidingMode, ReachesAndStaysOnTheSurfaceAndTracks) {
  SlidingModeOuterLoop smc{SlidingModeGains{}};  // c = 10, ε = κ = 1 (paper)
  const Trajectory ref{Huang2025SlidingMode{}};
  Vec3<double> q(1e-3, 0, 0), qd = Vec3<double>::Zero();  // Huang 2025 eq. (53)
  const double dt = 1e-4;
  // The reaching law ṡ = −ε sgn(s) − κ s reaches s = 0 from s₀ at
  // t* = ln(1 + κ|s₀|/ε)/κ; for β, s₀ = c (0 − π/4) (β̇_d(0) = 0): t* ≈ 2.18 s.
  const TrajectorySample r0 = ref.sample(0.0);
  const Vec3<double> s0 = (qd - r0.qd) + 10.0 * (q - r0.q);
  Vec3<double> expected_reach;
  for (int i = 0; i < 3; ++i) expected_reach[i] = std::log(1 + std::abs(s0[i]));
  Vec3<double> reach = Vec3<double>::Constant(-1);
  for (int k = 0; k < 40000; ++k) {
    const double t = k * dt;
    const TrajectorySample r = ref.sample(t);
    const Vec3<double> v = smc.update(q, qd, r.q, r.qd, r.qdd, dt);
    qd += v * dt;
    q += qd * dt;
    for (int i = 0; i < 3; ++i)
      if (reach[i] < 0 && std::abs(smc.surface()[i]) < 1e-4) reach[i] = t;
  }
  for (int i = 0; i < 3; ++i) {
    if (s0[i] == 0) continue;
    EXPECT_NEAR(reach[i], expected_reach[i], 2e-3) << "axis " << i;
  }
  // On the surface the error decays like e^{−ct}: at 4 s it is far below a micron.
  const TrajectorySample r = ref.sample(4.0);
  EXPECT_LE((q - r.q).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SlidingMode, BoundaryLayerMakesTheLawContinuous) {
  SlidingModeGains g;
  g.boundary_layer = Vec3<double>::Constant(0.1);
  SlidingModeOuterLoop smc(g);
  const Vec3<double> zero = Vec3<double>::Zero();
  const Vec3<double> v_plus = smc.update(Vec3<double>::Constant(1e-6), zero, zero, zero, zero, 1e-3);
  smc.reset();
  const Vec3<double> v_minus = smc.update(Vec3<double>::Constant(-1e-6), zero, zero, zero, zero, 1e-3);
  EXPECT_LE((v_plus - v_minus).cwiseAbs().maxCoeff(), 1e-3);
  SlidingModeOuterLoop sign_law{SlidingModeGains{}};
  const Vec3<double> s_plus = sign_law.update(Vec3<double>::Constant(1e-6), zero, zero, zero, zero, 1e-3);
  EXPECT_NEAR(s_plus[0], -1.0 - 1e-5, 1e-12);  // −ε sgn(s) − κ s with s = c e = 1e-5
}

}  // namespace
}  // namespace pkm::control
