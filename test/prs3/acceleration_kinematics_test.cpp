// Tests for include/pkm/prs3/acceleration_kinematics.hpp: a = J q̈ + bias
// against the time derivative (central differences) of J(q(t)) q̇(t) along
// smooth trajectories, on random robots of both charts and branches.
#include "pkm/prs3/acceleration_kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "pkm/prs3/inverse_kinematics.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::prs3 {
namespace {

struct Sample {
  Configuration<double> config;
  VelocityKinematics<double> vel;
  MotionRates<double> rates;
};

struct Trajectory {
  Vec3<double> q0, amplitude, omega;
  Vec3<double> q(double t) const { return q0 + amplitude.cwiseProduct((omega * t).array().sin().matrix()); }
  Vec3<double> qd(double t) const {
    return amplitude.cwiseProduct(omega).cwiseProduct((omega * t).array().cos().matrix());
  }
  Vec3<double> qdd(double t) const {
    return -amplitude.cwiseProduct(omega).cwiseProduct(omega).cwiseProduct((omega * t).array().sin().matrix());
  }
};

Sample evaluate(const Model<double>& model, const Trajectory& traj, double t) {
  Sample s;
  EXPECT_EQ(compute_inverse_kinematics(model, traj.q(t), s.config), KinematicsStatus::kOk);
  EXPECT_EQ(compute_velocity_kinematics(model, s.config, s.vel), KinematicsStatus::kOk);
  compute_motion_rates(model, s.config, s.vel, traj.qd(t), s.rates);
  return s;
}

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(AccelerationKinematics, BiasTermsMatchTimeDerivativeOfVelocities) {
  std::mt19937_64 rng(314);
  std::uniform_real_distribution<double> u(0.5, 3.0);
  const double eps = 1e-5;
  double worst = 0;
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 15; ++robot) {
      const Model<double> model(test::random_parameters(rng, irregular));
      Trajectory traj{test::random_pose(rng, 0.15), Vec3<double>(0.02, 0.15, 0.15), Vec3<double>(u(rng), u(rng), u(rng))};
      for (double t : {0.1, 0.7, 1.3}) {
        const Sample s = evaluate(model, traj, t);
        const Sample a = evaluate(model, traj, t + eps), b = evaluate(model, traj, t - eps);
        const Vec3<double> qdd = traj.qdd(t);
        auto fd = [&](auto get) { return Eigen::VectorXd((get(a) - get(b)) / (2 * eps)); };
        worst = std::max(worst, rel(s.vel.J_xi_q * qdd + s.rates.xi_dd_bias, fd([](const Sample& x) { return x.rates.xi_d; })));
        worst = std::max(worst, rel(s.vel.J_V_q * qdd + s.rates.Vd_bias, fd([](const Sample& x) { return x.rates.V; })));
        worst = std::max(worst, rel(s.vel.J_h_q * qdd + s.rates.hdd_bias, fd([](const Sample& x) { return x.rates.hd; })));
        worst = std::max(worst, rel(s.vel.J_theta_q * qdd + s.rates.theta_dd_bias,
                                    fd([](const Sample& x) { return Vec3<double>(x.vel.J_theta_q * x.rates.qd); })));
        for (int i = 0; i < 3; ++i) {
          worst = std::max(worst, rel(s.vel.J_B_q[i] * qdd + s.rates.Bdd_bias[i],
                                      fd([i](const Sample& x) { return Vec3<double>(x.vel.J_B_q[i] * x.rates.qd); })));
          worst = std::max(worst, rel(s.vel.J_wrod_q[i] * qdd + s.rates.wd_rod_bias[i],
                                      fd([i](const Sample& x) { return x.rates.w_rod[i]; })));
          worst = std::max(worst, rel(s.vel.J_vrod_q[i] * qdd + s.rates.vd_rod_bias[i],
                                      fd([i](const Sample& x) { return x.rates.v_rod[i]; })));
        }
      }
    }
  }
  EXPECT_LE(worst, 1e-7);
}

TEST(AccelerationKinematics, SliderAccelerationIsSecondDerivativeOfInverseKinematics) {
  // Independent of every Jacobian: ḧ from h(q(t)) by a second central difference.
  const Model<double> model(test::huang2025_reference_parameters());
  const Trajectory traj{Vec3<double>(0.01, 0.05, -0.05), Vec3<double>(0.02, 0.1, 0.1), Vec3<double>(1.0, 1.3, 0.7)};
  const double eps = 1e-4;
  for (double t : {0.2, 0.9, 2.1}) {
    const Sample s = evaluate(model, traj, t);
    Configuration<double> a, b;
    ASSERT_EQ(compute_inverse_kinematics(model, traj.q(t + eps), a), KinematicsStatus::kOk);
    ASSERT_EQ(compute_inverse_kinematics(model, traj.q(t - eps), b), KinematicsStatus::kOk);
    const Vec3<double> hdd_fd = (a.h_m - 2 * s.config.h_m + b.h_m) / (eps * eps);
    EXPECT_LE((s.vel.J_h_q * traj.qdd(t) + s.rates.hdd_bias - hdd_fd).cwiseAbs().maxCoeff(), 1e-6);
  }
}

}  // namespace
}  // namespace pkm::prs3
