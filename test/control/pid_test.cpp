// Tests for include/pkm/control/pid.hpp on a unit mass (ẍ = u / m).
#include "pkm/control/pid.hpp"

#include <gtest/gtest.h>

namespace pkm::control {
namespace {

struct Mass {
  Vec3<double> x{Vec3<double>::Zero()}, v{Vec3<double>::Zero()};
  void step(const Vec3<double>& u, double m, double dt) {
    v += u / m * dt;  // semi-implicit Euler
    x += v * dt;
  }
};

std::array<PidGains, 3> gains(double kp, double ki, double kd, double limit = INFINITY) {
  PidGains g;
  g.kp = kp;
  g.ki = ki;
  g.kd = kd;
  g.output_limit = limit;
  return {g, g, g};
}

TEST(JointPid, SettlesOnAStepWithoutSteadyStateError) {
  JointPid pid(gains(400, 2000, 40));
  Mass plant;
  const Vec3<double> ref(0.01, -0.02, 0.005);
  const Vec3<double> disturbance(1.0, 1.0, 1.0);  // constant load: the integrator must absorb it
  for (int k = 0; k < 5000; ++k) {
    const Vec3<double> u = pid.update(ref, Vec3<double>::Zero(), plant.x, Vec3<double>::Zero(), 1e-3);
    plant.step(u - disturbance, 1.0, 1e-3);
  }
  EXPECT_LE((plant.x - ref).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(JointPid, AntiWindupLimitsOvershootAfterSaturation) {
  // A large step that saturates the output for a long time: with clamping, the
  // integrator does not charge up, so the overshoot stays small.
  JointPid pid(gains(200, 400, 30, 5.0));
  Mass plant;
  const Vec3<double> ref = Vec3<double>::Constant(0.5);
  double peak = 0;
  for (int k = 0; k < 8000; ++k) {
    const Vec3<double> u = pid.update(ref, Vec3<double>::Zero(), plant.x, Vec3<double>::Zero(), 1e-3);
    EXPECT_LE(u.cwiseAbs().maxCoeff(), 5.0 + 1e-12);
    plant.step(u, 1.0, 1e-3);
    peak = std::max(peak, plant.x[0]);
  }
  EXPECT_LT(peak, 0.5 * 1.15);
  EXPECT_NEAR(plant.x[0], 0.5, 1e-3);
}

TEST(JointPid, DerivativeActsOnTheMeasurementSoAReferenceStepDoesNotKick) {
  PidGains g;
  g.kd = 100;
  JointPid pid({g, g, g});
  const Vec3<double> u0 = pid.update(Vec3<double>::Zero(), Vec3<double>::Zero(), Vec3<double>::Zero(), Vec3<double>::Zero(), 1e-3);
  const Vec3<double> u1 = pid.update(Vec3<double>::Constant(1.0), Vec3<double>::Zero(), Vec3<double>::Zero(), Vec3<double>::Zero(), 1e-3);
  EXPECT_DOUBLE_EQ(u0[0], 0.0);
  EXPECT_DOUBLE_EQ(u1[0], 0.0);  // pure D on a reference step: nothing
}

TEST(JointPid, DerivativeFilterIsAFirstOrderLowPass) {
  PidGains g;
  g.kd = 1.0;
  g.derivative_filter_s = 0.01;
  JointPid pid({g, g, g});
  // Measurement ramp at 1 m/s: the filtered rate approaches 1 with time constant 10 ms.
  for (int k = 0; k <= 10; ++k) {
    pid.update(Vec3<double>::Zero(), Vec3<double>::Zero(), Vec3<double>::Constant(1e-3 * k), Vec3<double>::Zero(), 1e-3);
  }
  EXPECT_NEAR(pid.filtered_rate()[0], 1 - std::exp(-1.0), 1e-12);
}

}  // namespace
}  // namespace pkm::control
