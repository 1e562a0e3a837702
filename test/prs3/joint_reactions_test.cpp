// Tests for include/pkm/prs3/joint_reactions.hpp: Newton–Euler with joint
// reactions against the reference data (ID1) and against the virtual-power
// formulation; friction against an energy balance.
#include "pkm/prs3/joint_reactions.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "dynamics_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::prs3 {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(JointReactions, MatchReferenceID1) {
  const Model<double> model(test::huang2025_reference_parameters());
  const test::CsvTable id1 = test::read_test_csv("ID1.csv");
  const char* names[] = {"F", "FP", "MP", "FR", "MR", "FS"};
  double worst[6] = {0}, scale[6] = {0};
  for (std::size_t n = 0; n < id1.rows.size(); ++n) {
    const double t = id1.at(n, "t"), w = 0.4 * kPi;
    const Vec3<double> q(0.02 * std::sin(kPi * t), 0.1 * std::sin(w * t), 0.1 * std::cos(w * t) - 0.1);
    const Vec3<double> qd(0.02 * kPi * std::cos(kPi * t), 0.1 * w * std::cos(w * t), -0.1 * w * std::sin(w * t));
    const Vec3<double> qdd(-0.02 * kPi * kPi * std::sin(kPi * t), -0.1 * w * w * std::sin(w * t),
                           -0.1 * w * w * std::cos(w * t));
    DynamicsData<double> data;
    JointReactions<double> jr;
    ASSERT_EQ(compute_joint_reactions(model, q, qd, qdd, PlatformWrench<double>{}, ReactionOptions{}, data, jr),
              KinematicsStatus::kOk);
    for (int i = 0; i < 3; ++i) {
      const double got[6] = {jr.F_N[i], jr.f_P_W[i].norm(), jr.m_P_W[i].norm(),
                             jr.f_R_W[i].norm(), jr.m_R_W[i].norm(), jr.f_S_W[i].norm()};
      for (int k = 0; k < 6; ++k) {
        const double ref = id1.at(n, names[k] + std::to_string(i + 1));
        worst[k] = std::max(worst[k], std::abs(got[k] - ref));
        scale[k] = std::max(scale[k], std::abs(ref));
      }
      // The slider's guide reaction is normal to the guide; the hinge carries no couple
      // about its axis without friction.
      EXPECT_NEAR(jr.f_P_W[i].z(), 0.0, 1e-15);
      EXPECT_NEAR(model.hinge_axis(i).dot(jr.m_R_W[i]), 0.0, 1e-12);
    }
  }
  // Relative to each signal's range (README: forces ≤ 1e-8 relative).
  for (int k = 0; k < 6; ++k) EXPECT_LE(worst[k] / scale[k], 1e-8) << names[k];
}

TEST(JointReactions, NewtonEulerAgreesWithVirtualPowerOnRandomRobots) {
  std::mt19937_64 rng(777);
  double worst = 0;
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 20; ++robot) {
      const Model<double> model(test::random_dynamic_parameters(rng, irregular));
      const test::SmoothTrajectory traj = test::random_trajectory(rng);
      PlatformWrench<double> wrench;
      wrench.force_W_N << 3.0, -1.0, -20.0;
      wrench.couple_W_Nm << 0.5, -0.2, 0.1;
      for (double t : {0.0, 0.41, 1.1, 2.3}) {
        DynamicsData<double> data;
        Vec3<double> F;
        JointReactions<double> jr;
        ASSERT_EQ(compute_inverse_dynamics(model, traj.q(t), traj.qd(t), traj.qdd(t), wrench, data, F),
                  KinematicsStatus::kOk);
        ASSERT_EQ(compute_joint_reactions(model, traj.q(t), traj.qd(t), traj.qdd(t), wrench,
                                          ReactionOptions{}, data, jr),
                  KinematicsStatus::kOk);
        worst = std::max(worst, (jr.F_N - F).cwiseAbs().maxCoeff() / std::max(1.0, F.cwiseAbs().maxCoeff()));
      }
    }
  }
  EXPECT_LE(worst, 1e-9);
}

/// chen2021 (Chen 2021 Table 1) with its friction values, payload at the centre.
Parameters<double> chen2021(double payload_kg) {
  Parameters<double> p;
  p.rotation_chart = RotationChart::kXyz;
  p.base_radius_m = 0.25;
  p.platform_radius_m = 0.15;
  p.rod_length_m = 0.25;
  p.platform.mass_kg = 1.164;
  p.platform.inertia_com_B = Vec3<double>(0.029, 0.0145, 0.0145).asDiagonal();
  p.rod.mass_kg = 0.459;
  p.rod.com_from_slider_m = 0.125;
  p.rod.inertia_com_L = Vec3<double>(0.00012, 0.0044, 0.0043).asDiagonal();
  p.slider_mass_kg = 14.513;
  p.payload.mass_kg = payload_kg;
  for (JointFriction<double>* f : {&p.friction.prismatic, &p.friction.revolute, &p.friction.spherical}) {
    f->law = FrictionLaw::kCoulombViscous;
    f->mu = 0.05;
    f->viscous_Ns_per_m = 0.01;
    f->mu_static = 0.1;
  }
  p.friction.revolute.radius_m = 0.010;
  p.friction.spherical.radius_m = 0.0125;
  return p;
}

TEST(JointReactions, FrictionPowerClosesTheEnergyBalance) {
  // With friction, Σ Fᵢḣᵢ = dE/dt − P_friction, where P_friction ≤ 0 is the power of
  // the friction forces and couples at their joints' relative velocities.
  for (FrictionLaw law : {FrictionLaw::kCoulomb, FrictionLaw::kCoulombViscous, FrictionLaw::kCoulombViscousStatic}) {
    Parameters<double> p = chen2021(40.0);
    for (JointFriction<double>* f : {&p.friction.prismatic, &p.friction.revolute, &p.friction.spherical}) f->law = law;
    const Model<double> model(p);
    const Model<ceres::Jet<double, 1>> jet_model(p.cast<ceres::Jet<double, 1>>());
    for (double t : {0.3, 1.1, 1.9, 3.3}) {
      const double w = 0.4 * kPi;
      const Vec3<double> q(0.0, 0.3 * std::sin(w * t), 0.3 * std::cos(w * t));
      const Vec3<double> qd(0.0, 0.3 * w * std::cos(w * t), -0.3 * w * std::sin(w * t));
      const Vec3<double> qdd(0.0, -0.3 * w * w * std::sin(w * t), -0.3 * w * w * std::cos(w * t));
      DynamicsData<double> data;
      JointReactions<double> jr;
      ASSERT_EQ(compute_joint_reactions(model, q, qd, qdd, PlatformWrench<double>{}, ReactionOptions{}, data, jr),
                KinematicsStatus::kOk);
      EXPECT_TRUE(jr.converged);
      EXPECT_LT(jr.iterations, 15);
      double friction_power = 0;
      const Vec3<double> w_P = data.rates.V.tail<3>();
      for (int i = 0; i < 3; ++i) {
        const double p_P = jr.friction_P_N[i] * data.rates.hd[i];
        const double p_R = jr.friction_R_Nm[i] * model.hinge_axis(i).dot(data.rates.w_rod[i]);
        const double p_S = jr.friction_S_W[i].dot(w_P - data.rates.w_rod[i]);
        EXPECT_LE(p_P, 1e-15);
        EXPECT_LE(p_R, 1e-15);
        EXPECT_LE(p_S, 1e-15);
        friction_power += p_P + p_R + p_S;
      }
      EXPECT_LT(friction_power, 0.0);
      using Jet1 = ceres::Jet<double, 1>;
      Vec3<Jet1> qj, qdj;
      for (int k = 0; k < 3; ++k) {
        qj[k] = Jet1(q[k]);
        qj[k].v[0] = qd[k];
        qdj[k] = Jet1(qd[k]);
        qdj[k].v[0] = qdd[k];
      }
      DynamicsData<Jet1> jd;
      ASSERT_EQ(compute_dynamics_terms(jet_model, qj, qdj, jd), KinematicsStatus::kOk);
      const double dEdt = (kinetic_energy(jd) + potential_energy(jet_model, jd)).v[0];
      const double drive_power = jr.F_N.dot(data.rates.hd);
      EXPECT_NEAR(drive_power, dEdt - friction_power, 1e-9 * (std::abs(drive_power) + std::abs(dEdt)));
    }
  }
}

TEST(JointReactions, FrictionOffEqualsFrictionless) {
  const Model<double> model(chen2021(60.0));
  const Vec3<double> q(0.0, 0.2, -0.1), qd(0.01, 0.3, 0.2), qdd(0.1, -1.0, 0.5);
  DynamicsData<double> data;
  JointReactions<double> off, on;
  Vec3<double> F;
  ReactionOptions no_friction;
  no_friction.friction = false;
  ASSERT_EQ(compute_joint_reactions(model, q, qd, qdd, PlatformWrench<double>{}, no_friction, data, off),
            KinematicsStatus::kOk);
  ASSERT_EQ(compute_inverse_dynamics(model, q, qd, qdd, PlatformWrench<double>{}, data, F), KinematicsStatus::kOk);
  EXPECT_LE((off.F_N - F).cwiseAbs().maxCoeff(), 1e-9 * F.norm());
  ASSERT_EQ(compute_joint_reactions(model, q, qd, qdd, PlatformWrench<double>{}, ReactionOptions{}, data, on),
            KinematicsStatus::kOk);
  // Friction changes the drive forces by a few percent at most for μ = 0.05 (Chen 2021 §4.1).
  EXPECT_GT((on.F_N - F).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((on.F_N - F).cwiseAbs().maxCoeff(), 0.1 * F.cwiseAbs().maxCoeff());
}

TEST(JointReactions, IterationBoundIsRespectedAndReported) {
  const Model<double> model(chen2021(60.0));
  ReactionOptions options;
  options.max_iterations = 2;
  options.tolerance_N = 0.0;
  DynamicsData<double> data;
  JointReactions<double> jr;
  ASSERT_EQ(compute_joint_reactions(model, Vec3<double>(0, 0.2, 0.1), Vec3<double>(0, 0.4, -0.3),
                                    Vec3<double>(0, 1, 1), PlatformWrench<double>{}, options, data, jr),
            KinematicsStatus::kOk);
  EXPECT_EQ(jr.iterations, 2);
  EXPECT_FALSE(jr.converged);
}

}  // namespace
}  // namespace pkm::prs3
