// Tests for include/pkm/delta/dynamics_model2.hpp (Minh 2020 Model 2, point
// masses): M and g against Minh 2020 eq. (3) as printed (mapped to h = −d), g as the
// gradient of the potential, the constrained equations solved for λ and F,
// the acceleration-level constraint, and the energy balance with exact time
// derivatives (Jets).
#include "pkm/delta/dynamics_model2.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "delta_dynamics_fixtures.hpp"
#include "pkm/delta/projected_dynamics.hpp"

namespace pkm::delta {
namespace {

using test::Jet1;

TEST(DeltaModel2, MassMatrixAndGravityMatchThePrintedEquationsWithSlidersAsDepths) {
  // Minh 2020 eq. (3) in s_paper = (d, p) = T s, T = diag(−1,−1,−1,1,1,1):
  //   M_paper = T M T, g_paper = T g. The paper prints the platform row of g as
  //   −(m_p + 3m₂/2) g, the sign for a z axis pointing down; with z up (eq. (12):
  //   z_p = −dᵢ − l sθ cγ) it is +(m_p + 3m₂/2) g. We check ours with that sign.
  const Parameters<double> par = test::minh2020_parameters();
  const Model<double> model(par);
  MotionState<double> state;
  ASSERT_EQ(compute_motion_state_at_position(model, Vec3<double>(0.01, -0.02, -0.2), Vec3<double>(0.1, 0.2, 0.3), state),
            KinematicsStatus::kOk);
  Model2Dynamics<double> dyn;
  compute_model2_dynamics(model, state, dyn);
  const double g = 9.81, m1 = 0.12, m2 = 0.3, mp = 0.2;
  Vec6<double> T;
  T << -1, -1, -1, 1, 1, 1;
  Vec6<double> M_paper, g_paper;
  M_paper << m1 + m2 / 2, m1 + m2 / 2, m1 + m2 / 2, mp + 1.5 * m2, mp + 1.5 * m2, mp + 1.5 * m2;
  g_paper << -(m1 + m2 / 2) * g, -(m1 + m2 / 2) * g, -(m1 + m2 / 2) * g, 0, 0, (mp + 1.5 * m2) * g;
  const Mat6<double> M_mapped = T.asDiagonal() * dyn.M * T.asDiagonal();
  EXPECT_LE((M_mapped - Mat6<double>(M_paper.asDiagonal())).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE((T.cwiseProduct(dyn.g) - g_paper).cwiseAbs().maxCoeff(), 1e-14);
  // Constraint residual of the IK state, Minh 2020 eq. (4) as printed with d = −h.
  for (int i = 0; i < 3; ++i) {
    const double a = par.column_azimuth_rad[i], d = -state.config.h_m[i];
    const Vec3<double>& p = state.config.p_WP;
    const double Rr = par.base_radius_m - par.platform_radius_m;
    const double f = par.rod_length_m * par.rod_length_m - std::pow(std::cos(a) * Rr - p[0], 2) -
                     std::pow(std::sin(a) * Rr - p[1], 2) - std::pow(d + p[2], 2);
    EXPECT_NEAR(dyn.f[i], f, 1e-16);
    EXPECT_LE(std::abs(dyn.f[i]), 1e-15);
  }
}

TEST(DeltaModel2, GravityIsTheGradientOfThePotential) {
  // g = ∂V/∂s with V(s) = −Σ (m₁ + m₂/2) g·Bᵢ(hᵢ) − m_P g·p, differentiated by Jets
  // along each coordinate of s (moving h and p independently, off the constraint).
  std::mt19937_64 rng(3);
  for (int robot = 0; robot < 5; ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, test::random_position(rng, -0.2, 0.05), Vec3<double>::Zero().eval(),
                                               state),
              KinematicsStatus::kOk);
    Model2Dynamics<double> dyn;
    compute_model2_dynamics(model, state, dyn);
    for (int k = 0; k < 6; ++k) {
      Eigen::Matrix<Jet1, 6, 1> s;
      for (int j = 0; j < 6; ++j) s[j] = Jet1(dyn.s[j]);
      s[k].v[0] = 1;
      Jet1 V(0);
      for (int i = 0; i < 3; ++i) {
        const Vec3<Jet1> B(Jet1(par.base_radius_m * std::cos(par.column_azimuth_rad[i])),
                           Jet1(par.base_radius_m * std::sin(par.column_azimuth_rad[i])), s[i]);
        V -= (par.slider_mass_kg + par.leg_mass_kg / 2) * par.gravity_W.cast<Jet1>().dot(B);
      }
      V -= dyn.platform_mass_kg * par.gravity_W.cast<Jet1>().dot(s.tail<3>());
      EXPECT_NEAR(dyn.g[k], V.v[0], 1e-13);
      if (k == 0) {
        EXPECT_NEAR(model2_potential_energy(model, dyn, state), V.a, 1e-13);
      }
    }
  }
}

TEST(DeltaModel2, MultipliersSolveTheConstrainedEquations) {
  // For random motions (ḣ, ḧ): s̈ = R ḧ + Ṙ ḣ satisfies the acceleration-level
  // constraint Φ s̈ + Φ̇ ṡ = 0 (Φ̇ exactly by Jets in time), and with the
  // computed λ and F the six rows of Minh 2020 eq. (3) hold; F equals the projected
  // minimal-form force (Minh 2020 eq. (20)).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_residual = 0, worst_constraint = 0, worst_force = 0;
  for (int robot = 0; robot < test::test_volume(20); ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const Model<Jet1> jm(par.cast<Jet1>());
    const Vec3<double> p = test::random_position(rng, -0.25 + 0.1 * u(rng), 0.05);
    const Vec3<double> pd(u(rng), u(rng), u(rng)), hdd(5 * u(rng), 5 * u(rng), 5 * u(rng));
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, p, pd, state), KinematicsStatus::kOk);
    Model2Dynamics<double> dyn;
    compute_model2_dynamics(model, state, dyn);
    Vec6<double> sdd;
    Vec3<double> lambda, F;
    compute_model2_multipliers(dyn, hdd, sdd, lambda, F);
    Vec6<double> tau = Vec6<double>::Zero();
    tau.head<3>() = F;
    const Vec6<double> residual = dyn.M * sdd + dyn.g + dyn.Phi_s.transpose() * lambda - tau;
    worst_residual = std::max(worst_residual, residual.norm() / (dyn.g.norm() + F.norm()));

    MotionState<Jet1> sj;
    ASSERT_EQ(compute_motion_state_at_position(jm, test::in_time(p, pd), pd.cast<Jet1>().eval(), sj),
              KinematicsStatus::kOk);
    const Mat36<double> Phi_dot = test::derivative_of(sj.vel.Phi_s);
    worst_constraint = std::max(worst_constraint, (dyn.Phi_s * sdd + Phi_dot * dyn.sd).norm() /
                                                      ((dyn.Phi_s * sdd).norm() + 1e-12));

    ProjectedDynamics<double> proj;
    project_model2_dynamics(state, dyn, proj);
    worst_force = std::max(worst_force, (joint_space_forces(proj, hdd) - F).norm() / F.norm());
  }
  EXPECT_LE(worst_residual, 1e-13);
  EXPECT_LE(worst_constraint, 1e-11);
  EXPECT_LE(worst_force, 1e-12);
}

TEST(DeltaModel2, LegForceAtRestCarriesThePlatformWeight) {
  // At rest, Σ 2λᵢ nᵢ (the forces of the legs on the platform) holds m_P g.
  const Parameters<double> par = test::minh2020_parameters();
  const Model<double> model(par);
  MotionState<double> state;
  ASSERT_EQ(compute_motion_state_at_position(model, Vec3<double>(0.03, 0.01, -0.2), Vec3<double>::Zero().eval(), state),
            KinematicsStatus::kOk);
  Model2Dynamics<double> dyn;
  compute_model2_dynamics(model, state, dyn);
  Vec6<double> sdd;
  Vec3<double> lambda, F;
  compute_model2_multipliers(dyn, Vec3<double>::Zero().eval(), sdd, lambda, F);
  Vec3<double> sum = Vec3<double>::Zero();
  for (int i = 0; i < 3; ++i) {
    sum += 2 * lambda[i] * state.config.n_BD_W[i];
    EXPECT_LT(lambda[i], 0.0);  // hanging platform: legs in tension
  }
  EXPECT_LE((sum + dyn.platform_mass_kg * par.gravity_W).norm(), 1e-13);
  // Static slider forces hold everything: Σ F = total weight (0.12 + 0.15)·3 + 0.65 kg.
  EXPECT_NEAR(F.sum(), 9.81 * (3 * dyn.slider_weight_kg + dyn.platform_mass_kg), 1e-12);
}

TEST(DeltaModel2, PowerOfDriveForcesEqualsRateOfTotalEnergy) {
  // Fᵀḣ = d(T + V)/dt, the time derivative exact by Jets (state x + ẋ ε).
  std::mt19937_64 rng(2718);
  double worst = 0;
  for (int robot = 0; robot < test::test_volume(15); ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const Model<Jet1> jm(par.cast<Jet1>());
    const test::SmoothTrajectory traj = test::random_trajectory(rng);
    for (double t : {0.0, 0.3, 0.77, 1.5}) {
      const Vec3<double> p = traj.p(t), pd = traj.pd(t), pdd = traj.pdd(t);
      DeltaDynamicsData<double> data;
      Vec3<double> F = Vec3<double>::Zero();
      ASSERT_EQ(compute_inverse_dynamics(model, DeltaDynamicsModel::kModel2PointMasses, p, pd, pdd, data, F),
                KinematicsStatus::kOk);
      const double power = F.dot(data.state.rates.hd);
      MotionState<Jet1> sj;
      ASSERT_EQ(compute_motion_state_at_position(jm, test::in_time(p, pd), test::in_time(pd, pdd), sj),
                KinematicsStatus::kOk);
      Model2Dynamics<Jet1> dj;
      compute_model2_dynamics(jm, sj, dj);
      const Jet1 energy = model2_kinetic_energy(dj) + model2_potential_energy(jm, dj, sj);
      worst = std::max(worst, std::abs(energy.v[0] - power) / (std::abs(power) + std::abs(energy.v[0]) + 1e-3));
    }
  }
  EXPECT_LE(worst, 1e-9);
}

}  // namespace
}  // namespace pkm::delta
