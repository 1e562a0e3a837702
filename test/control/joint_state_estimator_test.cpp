// Tests for include/pkm/control/joint_state_estimator.hpp: each kind is the
// estimator it names — the α–β filter bit for bit, or the model observer with
// the acceleration it is handed.
#include "pkm/control/joint_state_estimator.hpp"

#include <gtest/gtest.h>

namespace pkm::control {
namespace {

TEST(JointStateEstimator, AlphaBetaKindIsTheAlphaBetaFilterBitForBit) {
  EstimatorConfig c;
  c.bandwidth_rad_s = 250;
  JointStateEstimator est(c);
  AlphaBetaFilter<double> ab(250.0);
  const Vec3<double> h0(0.2, 0.21, 0.22);
  est.reset(h0);
  ab.reset(h0);
  EXPECT_FALSE(est.uses_model());
  for (int k = 1; k < 200; ++k) {
    const Vec3<double> y = h0 + Vec3<double>::Constant(0.5 * 0.3 * (k * 1e-3) * (k * 1e-3));
    est.update(y, 1e-3);
    est.set_applied_acceleration(Vec3<double>::Constant(0.3));  // ignored by the α–β filter
    ab.update(y, 1e-3);
    ASSERT_EQ(est.h(), ab.position());
    ASSERT_EQ(est.hd(), ab.rate());
  }
}

TEST(JointStateEstimator, ModelObserverKindPredictsWithTheAppliedAcceleration) {
  EstimatorConfig c;
  c.kind = EstimatorKind::kModelObserver;
  JointStateEstimator est(c);
  const Vec3<double> h0(0.2, 0.21, 0.22), a(0.3, -0.2, 0.1);
  est.reset(h0);
  EXPECT_TRUE(est.uses_model());
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    est.update(h0 + 0.5 * t * t * a, 1e-3);
    est.set_applied_acceleration(a);
  }
  EXPECT_LE((est.hd() - a).cwiseAbs().maxCoeff(), 1e-9);  // ḣ(1 s) = a · 1 s, no lag
  EXPECT_EQ(est.hd(), est.observer().hd());
}

}  // namespace
}  // namespace pkm::control
