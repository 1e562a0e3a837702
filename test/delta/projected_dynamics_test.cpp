// Tests for include/pkm/delta/projected_dynamics.hpp (Minh 2020 eq. (17)–(21)):
// Φ R = 0 and Ṙ exact; the Model-2 closed forms against the general products;
// M̄ symmetric positive definite; Ṁ̄ − 2C̄ skew; C̄ ḣ both ways; Model 1 against
// an independent rigid-body model; Model 2 against Model 1 with the equivalent
// bar inertia; the Minh 2020 circle; task-space form; forward ∘ inverse; Jets; no heap.
#include "pkm/delta/projected_dynamics.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "allocation_counter.hpp"
#include "delta_dynamics_fixtures.hpp"
#include "delta_rigid_body_reference.hpp"
#include "pkm/delta/minh2020_disturbance.hpp"

namespace pkm::delta {
namespace {

using test::Jet1;
using Jet3 = ceres::Jet<double, 3>;
constexpr DeltaDynamicsModel kModels[] = {DeltaDynamicsModel::kModel1RigidBars, DeltaDynamicsModel::kModel2PointMasses};

TEST(DeltaProjectedDynamics, NullSpaceAndItsRateAreExact) {
  // Φ R = 0 for both models; Ṙ equals the Jet time derivative of R; Ṙ ḣ = the bias.
  std::mt19937_64 rng(51);
  for (int robot = 0; robot < test::test_volume(20); ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const Model<Jet1> jm(par.cast<Jet1>());
    const Vec3<double> p = test::random_position(rng, -0.2, 0.05), pd(0.5, -0.3, 0.4);
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, p, pd, state), KinematicsStatus::kOk);
    Model1Dynamics<double> d1;
    Model2Dynamics<double> d2;
    compute_model1_dynamics(model, state, d1);
    compute_model2_dynamics(model, state, d2);
    EXPECT_LE((d1.Phi * d1.R).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((d2.Phi_s * d2.R).cwiseAbs().maxCoeff(), 1e-15);
    MotionState<Jet1> sj;
    ASSERT_EQ(compute_motion_state_at_position(jm, test::in_time(p, pd), pd.cast<Jet1>().eval(), sj),
              KinematicsStatus::kOk);
    Model1Dynamics<Jet1> j1;
    Model2Dynamics<Jet1> j2;
    compute_model1_dynamics(jm, sj, j1);
    compute_model2_dynamics(jm, sj, j2);
    const double s1 = 1 + d1.Rd.cwiseAbs().maxCoeff();
    EXPECT_LE((test::derivative_of(j1.R) - d1.Rd).cwiseAbs().maxCoeff(), 1e-12 * s1);
    EXPECT_LE((test::derivative_of(j2.R) - d2.Rd).cwiseAbs().maxCoeff(), 1e-12 * s1);
    EXPECT_LE((d1.Rd * state.rates.hd - d1.Rd_hd).norm(), 1e-12 * (1 + d1.Rd_hd.norm()));
    EXPECT_LE((d2.Rd * state.rates.hd - d2.Rd_hd).norm(), 1e-12 * (1 + d2.Rd_hd.norm()));
  }
}

TEST(DeltaProjectedDynamics, Model2ClosedFormsEqualTheGeneralProducts) {
  std::mt19937_64 rng(53);
  for (int robot = 0; robot < 10; ++robot) {
    const Model<double> model(test::random_dynamic_parameters(rng, test::BarInertia::kGeneral));
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, test::random_position(rng, -0.2, 0.05),
                                               Vec3<double>(0.2, 0.6, -0.4), state),
              KinematicsStatus::kOk);
    Model2Dynamics<double> d;
    compute_model2_dynamics(model, state, d);
    ProjectedDynamics<double> pd;
    project_model2_dynamics(state, d, pd);
    const double s = pd.M_bar.norm();
    EXPECT_LE((pd.M_bar - d.R.transpose() * d.M * d.R).norm(), 1e-14 * s);
    EXPECT_LE((pd.C_bar - d.R.transpose() * d.M * d.Rd).norm(), 1e-14 * (1 + pd.C_bar.norm()));
    EXPECT_LE((pd.C_bar_hd - d.R.transpose() * d.M * d.Rd_hd).norm(), 1e-14 * (1 + pd.C_bar_hd.norm()));
    EXPECT_LE((pd.g_bar - d.R.transpose() * d.g).norm(), 1e-14 * pd.g_bar.norm());
  }
}

TEST(DeltaProjectedDynamics, ReducedInertiaIsSymmetricPositiveDefiniteAndMdotMinus2CIsSkew) {
  // Ṁ̄ exact by Jets in time; C̄ = Rᵀ(MṘ + CR) (Model 1, Christoffel C), RᵀMṘ (Model 2).
  // Also C̄ ḣ (vector, virtual-power C ṡ) equals the matrix C̄ times ḣ.
  std::mt19937_64 rng(57);
  double worst_skew = 0, worst_cbar = 0;
  for (int robot = 0; robot < test::test_volume(20); ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const Model<Jet1> jm(par.cast<Jet1>());
    const Vec3<double> p = test::random_position(rng, -0.2, 0.05), pd(-0.4, 0.5, 0.6);
    for (DeltaDynamicsModel which : kModels) {
      DeltaDynamicsData<double> data;
      ASSERT_EQ(compute_projected_dynamics_at_position(model, which, p, pd, data), KinematicsStatus::kOk);
      const ProjectedDynamics<double>& P = data.projected;
      EXPECT_LE((P.M_bar - P.M_bar.transpose()).cwiseAbs().maxCoeff(), 1e-15 * P.M_bar.norm());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3<double>>(P.M_bar).eigenvalues().minCoeff(), 0.0);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3<double>>(P.M_x).eigenvalues().minCoeff(), 0.0);
      worst_cbar = std::max(worst_cbar, (P.C_bar * P.hd - P.C_bar_hd).norm() / (P.C_bar_hd.norm() + 1e-12));
      DeltaDynamicsData<Jet1> dj;
      ASSERT_EQ(compute_projected_dynamics_at_position(jm, which, test::in_time(p, pd), pd.cast<Jet1>().eval(), dj),
                KinematicsStatus::kOk);
      const Mat3<double> Md = test::derivative_of(dj.projected.M_bar);
      const Mat3<double> N = Md - 2 * P.C_bar;
      worst_skew = std::max(worst_skew, (N + N.transpose()).cwiseAbs().maxCoeff() / Md.cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LE(worst_skew, 1e-12);
  EXPECT_LE(worst_cbar, 1e-12);
}

TEST(DeltaProjectedDynamics, Model1EqualsAnIndependentRigidBodyModel) {
  // The reference (delta_rigid_body_reference.hpp) shares no kinematics with the
  // library: own IK, ω = n × ṅ / l², accelerations by Jets in time. Bars with no spin
  // inertia, I_c = diag(0, I_t, I_t) (the paper's form), random robots, both branches.
  std::mt19937_64 rng(61);
  double worst = 0;
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    for (int robot = 0; robot < test::test_volume(20); ++robot) {
      const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kTransverse, branch);
      const Model<double> model(par);
      const test::SmoothTrajectory traj = test::random_trajectory(rng);
      for (double t : {0.0, 0.21, 0.5, 1.3, 2.2}) {
        const Vec3<double> p = traj.p(t), pd = traj.pd(t), pdd = traj.pdd(t);
        DeltaDynamicsData<double> data;
        Vec3<double> F, F_ref;
        ASSERT_EQ(compute_inverse_dynamics(model, DeltaDynamicsModel::kModel1RigidBars, p, pd, pdd, data, F),
                  KinematicsStatus::kOk);
        ASSERT_TRUE(test::reference_drive_forces(par, p, pd, pdd, F_ref));
        worst = std::max(worst, (F - F_ref).cwiseAbs().maxCoeff() / F_ref.cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LE(worst, 1e-9);
  std::cout << "[ measured ] Model 1 vs rigid-body reference, max relative force difference " << worst << "\n";
}

TEST(DeltaProjectedDynamics, Model2IsModel1WithTheEquivalentBarInertia) {
  // Two point masses m₂/2 at the bar ends have the bar's mass and COM and the
  // transverse inertia 2 (m₂/2)(l/2)² = m₂ l²/4 about the COM, no spin inertia:
  // Model 1 with I_c = diag(0, m₂l²/4, m₂l²/4) is Model 2 exactly (M̄, C̄ ḣ, ḡ, F).
  std::mt19937_64 rng(67);
  double worst = 0;
  for (int robot = 0; robot < test::test_volume(20); ++robot) {
    Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kTransverse);
    const double quarter = par.leg_mass_kg * par.rod_length_m * par.rod_length_m / 4;
    par.leg_inertia_com_L.diagonal() << 0, quarter, quarter;
    const Model<double> model(par);
    const test::SmoothTrajectory traj = test::random_trajectory(rng);
    for (double t : {0.1, 0.9, 1.7}) {
      DeltaDynamicsData<double> a, b;
      Vec3<double> F1, F2;
      ASSERT_EQ(compute_inverse_dynamics(model, DeltaDynamicsModel::kModel1RigidBars, traj.p(t), traj.pd(t), traj.pdd(t),
                                         a, F1),
                KinematicsStatus::kOk);
      ASSERT_EQ(compute_inverse_dynamics(model, DeltaDynamicsModel::kModel2PointMasses, traj.p(t), traj.pd(t),
                                         traj.pdd(t), b, F2),
                KinematicsStatus::kOk);
      const ProjectedDynamics<double>& A = a.projected;
      const ProjectedDynamics<double>& B = b.projected;
      worst = std::max({worst, (A.M_bar - B.M_bar).norm() / B.M_bar.norm(),
                        (A.C_bar_hd - B.C_bar_hd).norm() / (B.C_bar_hd.norm() + 1e-12),
                        (A.g_bar - B.g_bar).norm() / B.g_bar.norm(), (F1 - F2).norm() / F2.norm()});
    }
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(DeltaProjectedDynamics, ModelDifferenceOnThe002CircleIsTheMissingBarInertia) {
  // minh2020 (paper I_c = m l²/12) on the §5 circle x = −0.05 cos 2πt, y = 0.05 sin 2πt
  // at z = −0.2 m (the printed −0.5 m is unreachable). The dynamics are linear in the
  // inertial parameters, so F₂ − F₁ must be exactly the forces of massless bars with
  // I_c = diag(0, m₂l²/6, m₂l²/6) (= m l²/4 − m l²/12) and no gravity.
  const Parameters<double> par = test::minh2020_parameters();
  Parameters<double> delta_par = par;
  delta_par.slider_mass_kg = delta_par.leg_mass_kg = delta_par.platform_mass_kg = 0;
  const double sixth = par.leg_mass_kg * par.rod_length_m * par.rod_length_m / 6;
  delta_par.leg_inertia_com_L.diagonal() << 0, sixth, sixth;
  const Model<double> model(par), delta_model(delta_par);
  const double w = 2 * std::numbers::pi;
  double max_diff = 0, max_F = 0, worst = 0, max_dyn = 0;
  for (int k = 0; k <= 200; ++k) {
    const double t = k / 200.0;
    const Vec3<double> p(-0.05 * std::cos(w * t), 0.05 * std::sin(w * t), -0.2);
    const Vec3<double> pd(0.05 * w * std::sin(w * t), 0.05 * w * std::cos(w * t), 0);
    const Vec3<double> pdd(0.05 * w * w * std::cos(w * t), -0.05 * w * w * std::sin(w * t), 0);
    DeltaDynamicsData<double> data;
    Vec3<double> F1, F2, dF;
    ASSERT_EQ(compute_inverse_dynamics(model, DeltaDynamicsModel::kModel1RigidBars, p, pd, pdd, data, F1),
              KinematicsStatus::kOk);
    const Vec3<double> g1 = data.projected.g_bar;
    ASSERT_EQ(compute_inverse_dynamics(model, DeltaDynamicsModel::kModel2PointMasses, p, pd, pdd, data, F2),
              KinematicsStatus::kOk);
    ASSERT_EQ(compute_inverse_dynamics(delta_model, DeltaDynamicsModel::kModel1RigidBars, p, pd, pdd, data, dF),
              KinematicsStatus::kOk);
    EXPECT_LE(data.projected.g_bar.norm(), 1e-15);
    worst = std::max(worst, (F2 - F1 - dF).norm() / F1.norm());
    max_diff = std::max(max_diff, (F2 - F1).cwiseAbs().maxCoeff());
    max_F = std::max(max_F, F1.cwiseAbs().maxCoeff());
    max_dyn = std::max(max_dyn, (F1 - g1).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-13);
  EXPECT_GT(max_diff, 0.0);
  std::cout << "[ measured ] Minh 2020 circle at z = -0.2 m: max |F2 - F1| = " << max_diff << " N, max |F1| = " << max_F
            << " N, max |F1 - g_bar| (inertial part) = " << max_dyn << " N\n";
}

TEST(DeltaProjectedDynamics, TaskSpaceFormAndForwardDynamicsAreConsistent) {
  // J_h_pᵀ F = M_x p̈ + c_x + g_x; ḧ from the forward dynamics reproduces the input;
  // joint-space entry (h, ḣ) gives the same terms as the task-space one.
  std::mt19937_64 rng(71);
  for (int robot = 0; robot < test::test_volume(10); ++robot) {
    const Model<double> model(test::random_dynamic_parameters(rng, test::BarInertia::kGeneral));
    const Vec3<double> p = test::random_position(rng, -0.2, 0.05), pd(0.3, -0.6, 0.2), pdd(2, -1, 3);
    for (DeltaDynamicsModel which : kModels) {
      DeltaDynamicsData<double> data, joints;
      Vec3<double> F = Vec3<double>::Zero();
      ASSERT_EQ(compute_inverse_dynamics(model, which, p, pd, pdd, data, F), KinematicsStatus::kOk);
      const ProjectedDynamics<double>& P = data.projected;
      const Vec3<double> lhs = P.M_x * pdd + P.c_x + P.g_x;
      EXPECT_LE((data.state.vel.J_h_p.transpose() * F - lhs).norm(), 1e-12 * lhs.norm());
      const Vec3<double> hdd = data.state.vel.J_h_p * pdd + data.state.rates.hdd_bias;
      EXPECT_LE((joint_space_accelerations(P, F) - hdd).norm(), 1e-10 * hdd.norm());
      ASSERT_EQ(compute_projected_dynamics_at_joints(model, which, data.state.config.h_m, data.state.rates.hd, joints),
                KinematicsStatus::kOk);
      EXPECT_LE((joints.projected.M_bar - P.M_bar).norm(), 1e-12 * P.M_bar.norm());
      EXPECT_LE((joints.projected.C_bar_hd - P.C_bar_hd).norm(), 1e-11 * (1 + P.C_bar_hd.norm()));
      EXPECT_LE((joints.projected.g_bar - P.g_bar).norm(), 1e-12 * P.g_bar.norm());
    }
  }
}

TEST(DeltaProjectedDynamics, JetInstantiationGivesPositionDerivatives) {
  // ∂M̄/∂p and ∂ḡ/∂p by Jet3 against central differences; values equal the doubles.
  const Parameters<double> par = test::minh2020_parameters();
  const Model<double> model(par);
  const Model<Jet3> jm(par.cast<Jet3>());
  const Vec3<double> p(0.02, -0.03, -0.2), pd(0.1, 0.2, -0.1);
  for (DeltaDynamicsModel which : kModels) {
    Vec3<Jet3> pj;
    for (int k = 0; k < 3; ++k) pj[k] = Jet3(p[k], k);
    DeltaDynamicsData<Jet3> dj;
    ASSERT_EQ(compute_projected_dynamics_at_position(jm, which, pj, pd.cast<Jet3>().eval(), dj), KinematicsStatus::kOk);
    DeltaDynamicsData<double> d0;
    ASSERT_EQ(compute_projected_dynamics_at_position(model, which, p, pd, d0), KinematicsStatus::kOk);
    const double eps = 1e-6;
    for (int k = 0; k < 3; ++k) {
      DeltaDynamicsData<double> a, b;
      ASSERT_EQ(compute_projected_dynamics_at_position(model, which, Vec3<double>(p + eps * Vec3<double>::Unit(k)), pd, a),
                KinematicsStatus::kOk);
      ASSERT_EQ(compute_projected_dynamics_at_position(model, which, Vec3<double>(p - eps * Vec3<double>::Unit(k)), pd, b),
                KinematicsStatus::kOk);
      const Mat3<double> dM = (a.projected.M_bar - b.projected.M_bar) / (2 * eps);
      const Vec3<double> dg = (a.projected.g_bar - b.projected.g_bar) / (2 * eps);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(dj.projected.g_bar[i].v[k], dg[i], 1e-6 * (1 + dg.cwiseAbs().maxCoeff()));
        for (int j = 0; j < 3; ++j) {
          EXPECT_NEAR(dj.projected.M_bar(i, j).a, d0.projected.M_bar(i, j), 1e-15 * d0.projected.M_bar.norm());
          EXPECT_NEAR(dj.projected.M_bar(i, j).v[k], dM(i, j), 1e-6 * (1 + dM.cwiseAbs().maxCoeff()));
        }
      }
    }
  }
}

TEST(DeltaProjectedDynamics, MultipliersInstantiateForJets) {
  // λ and F of both constrained models on Jet3 (derivatives along p) equal the doubles.
  const Parameters<double> par = test::minh2020_parameters();
  const Model<double> model(par);
  const Model<Jet3> jm(par.cast<Jet3>());
  const Vec3<double> p(0.02, -0.03, -0.2), pd(0.1, 0.2, -0.1), hdd(1, -2, 3);
  Vec3<Jet3> pj;
  for (int k = 0; k < 3; ++k) pj[k] = Jet3(p[k], k);
  DeltaDynamicsData<Jet3> dj;
  DeltaDynamicsData<double> d;
  for (DeltaDynamicsModel which : kModels) {
    ASSERT_EQ(compute_projected_dynamics_at_position(jm, which, pj, pd.cast<Jet3>().eval(), dj), KinematicsStatus::kOk);
    ASSERT_EQ(compute_projected_dynamics_at_position(model, which, p, pd, d), KinematicsStatus::kOk);
  }
  Vec12<Jet3> sdd12j;
  Vec9<Jet3> l9j;
  Vec3<Jet3> F1j, muj, l3j, F2j;
  Vec6<Jet3> sdd6j;
  compute_model1_multipliers(jm, dj.state, dj.model1, hdd.cast<Jet3>().eval(), sdd12j, l9j, F1j, muj);
  compute_model2_multipliers(dj.model2, hdd.cast<Jet3>().eval(), sdd6j, l3j, F2j);
  Vec12<double> sdd12;
  Vec9<double> l9;
  Vec3<double> F1, mu, l3, F2;
  Vec6<double> sdd6;
  compute_model1_multipliers(model, d.state, d.model1, hdd, sdd12, l9, F1, mu);
  compute_model2_multipliers(d.model2, hdd, sdd6, l3, F2);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(l9j[i].a, l9[i], 1e-13 * l9.norm());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(F1j[i].a, F1[i], 1e-13 * F1.norm());
    EXPECT_NEAR(F2j[i].a, F2[i], 1e-13 * F2.norm());
    EXPECT_NEAR(l3j[i].a, l3[i], 1e-13 * l3.norm());
    EXPECT_TRUE(std::isfinite(F1j[i].v[0]) && std::isfinite(F2j[i].v[2]));
  }
}

TEST(DeltaProjectedDynamics, HotPathDoesNotAllocate) {
  const Model<double> model(test::minh2020_parameters());
  DeltaDynamicsData<double> data;
  Vec3<double> F = Vec3<double>::Zero(), hdd = Vec3<double>::Zero();
  Vec12<double> sdd12;
  Vec6<double> sdd6;
  Vec9<double> lambda9;
  Vec3<double> lambda3, mu;
  const Vec3<double> p(0.02, -0.03, -0.2), pd(0.1, 0.2, -0.1), pdd(1, 2, 3);
  pkm::test::AllocationCounter counter;
  for (DeltaDynamicsModel which : kModels) {
    ASSERT_EQ(compute_inverse_dynamics(model, which, p, pd, pdd, data, F), KinematicsStatus::kOk);
    ASSERT_EQ(compute_projected_dynamics_at_joints(model, which, data.state.config.h_m, data.state.rates.hd, data),
              KinematicsStatus::kOk);
    hdd = joint_space_accelerations(data.projected, F);
  }
  compute_model1_multipliers(model, data.state, data.model1, hdd, sdd12, lambda9, F, mu);
  compute_model2_multipliers(data.model2, hdd, sdd6, lambda3, F);
  EXPECT_EQ(counter.allocations(), 0u);
  // The counter does fire.
  counter.reset();
  auto* leak = new Eigen::MatrixXd(4, 4);
  delete leak;
  EXPECT_GT(counter.allocations(), 0u);
}

static_assert(HoldingForceModel<Model<double>>, "the delta fills in the shared holding-force interface");

/// Model 1's potential energy at the position forward kinematics finds for h.
double potential_at_heights(const Model<double>& model, const Vec3<double>& h) {
  DeltaDynamicsData<double> data;
  EXPECT_EQ(compute_projected_dynamics_at_joints(model, DeltaDynamicsModel::kModel1RigidBars, h,
                                                 Vec3<double>(Vec3<double>::Zero()), data),
            KinematicsStatus::kOk);
  return model1_potential_energy(model, data.model1, data.state);
}

TEST(DeltaProjectedDynamics, HoldingForcesAreTheGradientOfThePotentialEnergy) {
  // F·δh = δV at rest (virtual work): an independent route to ḡ = Rᵀ g, by
  // central differences of V through forward kinematics; both models agree.
  std::mt19937_64 rng(77);
  for (int robot = 0; robot < test::test_volume(10); ++robot) {
    const Model<double> model(test::random_dynamic_parameters(rng, test::BarInertia::kGeneral));
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, test::random_position(rng, -0.2, 0.05),
                                               Vec3<double>(Vec3<double>::Zero()), state),
              KinematicsStatus::kOk);
    const Vec3<double> h = state.config.h_m;
    Vec3<double> F1 = Vec3<double>::Zero(), F2 = Vec3<double>::Zero();
    DeltaDynamicsData<double> data;
    ASSERT_EQ(compute_holding_forces(model, h, F1), KinematicsStatus::kOk);
    ASSERT_EQ(compute_holding_forces(model, DeltaDynamicsModel::kModel2PointMasses, h, data, F2), KinematicsStatus::kOk);
    const double eps = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Vec3<double> hp = h, hm = h;
      hp[i] += eps;
      hm[i] -= eps;
      const double dV_dh = (potential_at_heights(model, hp) - potential_at_heights(model, hm)) / (2 * eps);
      EXPECT_NEAR(F1[i], dV_dh, 1e-6 * (1 + F1.norm())) << "robot " << robot << " slider " << i;
    }
    EXPECT_LT((F1 - F2).norm(), 1e-9 * (1 + F1.norm()));  // gravity is linear in the mass positions
  }
}

TEST(DeltaProjectedDynamics, JointSpaceForcesAloneAreTheSameTermsAsTheFullProjection) {
  // What the loop and the plant ask for (kJointSpaceForces) is the full
  // projection's M̄, C̄ ḣ, ḡ to the bit, and F = M̄ ḧ + C̄ ḣ + ḡ from it too.
  std::mt19937_64 rng(79);
  for (int robot = 0; robot < test::test_volume(5); ++robot) {
    const Model<double> model(test::random_dynamic_parameters(rng, test::BarInertia::kGeneral));
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, test::random_position(rng, -0.2, 0.05),
                                               Vec3<double>(0.2, -0.1, 0.3), state),
              KinematicsStatus::kOk);
    for (DeltaDynamicsModel which : kModels) {
      DeltaDynamicsData<double> all, forces;
      ASSERT_EQ(compute_projected_dynamics_at_joints(model, which, state.config.h_m, state.rates.hd, all),
                KinematicsStatus::kOk);
      ASSERT_EQ(compute_projected_dynamics_at_joints(model, which, state.config.h_m, state.rates.hd, forces,
                                                     ProjectedTerms::kJointSpaceForces),
                KinematicsStatus::kOk);
      EXPECT_EQ(all.projected.M_bar, forces.projected.M_bar);
      EXPECT_EQ(all.projected.C_bar_hd, forces.projected.C_bar_hd);
      EXPECT_EQ(all.projected.g_bar, forces.projected.g_bar);
      EXPECT_LT((all.projected.C_bar * state.rates.hd - forces.projected.C_bar_hd).norm(),
                1e-10 * (1 + forces.projected.C_bar_hd.norm()));
    }
  }
}

TEST(DeltaProjectedDynamics, DisturbanceProjectionIsTheVirtualPowerOfD) {
  // Rᵀ d · ḣ = d · ṡ for every ḣ (ṡ = R ḣ): the projection keeps d's power.
  std::mt19937_64 rng(78);
  const Model<double> model(test::random_dynamic_parameters(rng, test::BarInertia::kGeneral));
  const Vec3<double> hd(0.2, -0.1, 0.35);
  for (DeltaDynamicsModel which : kModels) {
    MotionState<double> state;
    ASSERT_EQ(compute_motion_state_at_position(model, test::random_position(rng, -0.2, 0.05),
                                               Vec3<double>(Vec3<double>::Zero()), state),
              KinematicsStatus::kOk);
    DeltaDynamicsData<double> data;
    ASSERT_EQ(compute_projected_dynamics_at_joints(model, which, state.config.h_m, hd, data), KinematicsStatus::kOk);
    const Vec12<double> d = minh2020_disturbance(0.37, 2.0);
    const Vec3<double> d_bar = project_disturbance(which, data, d);
    const double power = which == DeltaDynamicsModel::kModel1RigidBars
                             ? d.dot(data.model1.R * hd)
                             : d.head<6>().dot(data.model2.R * hd);
    EXPECT_NEAR(d_bar.dot(hd), power, 1e-12 * (1 + std::abs(power)));
  }
}

}  // namespace
}  // namespace pkm::delta
