// The redundant-coordinate force balance against the library's independent
// minimal-coordinate dynamics: projected with the null-space map
// N = [I; J_h] it must give M q̈ + C q̇ + G − J_hᵀ F − J_Vᵀ w; Φ_s against
// finite differences of Φ; energies against prs3::kinetic/potential_energy.
#include "pkm/sim/redundant_dynamics.hpp"

#include <gtest/gtest.h>

#include <ceres/jet.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <random>

#include "dynamics_fixtures.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/sim/consistent_state.hpp"
#include "prs3_fixtures.hpp"

namespace pkm::sim {
namespace {

using Mat36d = Eigen::Matrix<double, 3, 6>;

struct Sample {
  prs3::Model<double> model;
  Vec3<double> q, qd, qdd;
};

std::vector<Sample> samples() {
  std::mt19937_64 rng(20250711);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Sample> out;
  out.push_back({prs3::Model<double>(test::huang2025_reference_parameters()), {0.01, 0.1, -0.05},
                 {0.02, 0.3, -0.2}, {0.5, 1.0, -2.0}});
  for (int n = 0; out.size() < 40 && n < 400; ++n) {
    const bool irregular = n % 3 == 0;
    const prs3::Model<double> model(test::random_dynamic_parameters(rng, irregular));
    const Vec3<double> q = test::random_pose(rng, 0.3);
    prs3::Configuration<double> c;
    if (prs3::compute_inverse_kinematics(model, q, c) != KinematicsStatus::kOk) continue;
    prs3::VelocityKinematics<double> vel;
    if (prs3::compute_velocity_kinematics(model, c, vel) != KinematicsStatus::kOk) continue;
    if (vel.J_h_q.jacobiSvd().singularValues().minCoeff() < 0.05) continue;
    out.push_back({model, q, Vec3<double>(0.1 * u(rng), u(rng), u(rng)), Vec3<double>(u(rng), 3 * u(rng), 3 * u(rng))});
  }
  return out;
}

TEST(RedundantDynamics, ProjectionEqualsMinimalCoordinateDynamics) {
  int checked = 0;
  for (const Sample& smp : samples()) {
    const prs3::Model<double>& model = smp.model;
    prs3::DynamicsData<double> dd;
    ASSERT_EQ(prs3::compute_dynamics_terms(model, smp.q, smp.qd, dd), KinematicsStatus::kOk);
    // Consistent redundant state and acceleration from the library's kinematics.
    Vec6<double> s, v, vd;
    s << smp.q, dd.config.h_m;
    v << smp.qd, dd.rates.hd;
    vd << smp.qdd, dd.vel.J_h_q * smp.qdd + dd.rates.hdd_bias;
    AppliedLoads<double> loads;
    loads.slider_force_N << 3.0, -2.0, 5.0;
    loads.wrench.force_W_N << 1.0, -0.5, 2.0;
    loads.wrench.couple_W_Nm << 0.2, 0.1, -0.3;
    RedundantData<double> data;
    ASSERT_EQ(compute_redundant_configuration(model, s, data), KinematicsStatus::kOk);
    ASSERT_EQ(compute_redundant_velocity(model, v, data), KinematicsStatus::kOk);
    EXPECT_LT(data.phi.cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT(data.phi_v.cwiseAbs().maxCoeff(), 1e-13);
    const Vec6<double> r = compute_force_balance(model, v, vd, loads, FrictionSwitch{}, data);
    Eigen::Matrix<double, 6, 3> N;
    N << Mat3<double>::Identity(), dd.vel.J_h_q;
    EXPECT_LT((data.Phi_s * N).cwiseAbs().maxCoeff(), 1e-12);
    const Vec3<double> projected = N.transpose() * r;
    const Vec3<double> expected = dd.M * smp.qdd + dd.C_qd + dd.G - dd.vel.J_h_q.transpose() * loads.slider_force_N -
                                  prs3::generalized_wrench(dd, loads.wrench);
    const double scale = 1.0 + expected.cwiseAbs().maxCoeff() + (dd.M * smp.qdd).cwiseAbs().maxCoeff();
    EXPECT_LT((projected - expected).cwiseAbs().maxCoeff() / scale, 1e-12) << "q = " << smp.q.transpose();
    // The consistent acceleration satisfies Φ_s v̇ + Φ̇_s v = 0.
    EXPECT_LT(std::abs((data.Phi_s * vd + constraint_acceleration_bias(model, data)).maxCoeff()),
              1e-11 * (1 + vd.norm()));
    // Energies from the redundant body velocities equal the library's.
    double T = 0, V = 0;
    compute_redundant_energy(model, v, data, T, V);
    EXPECT_NEAR(T, prs3::kinetic_energy(dd), 1e-12 * (1 + T));
    EXPECT_NEAR(V, prs3::potential_energy(model, dd), 1e-12 * (1 + std::abs(V)));
    ++checked;
  }
  EXPECT_GE(checked, 30);
}

TEST(RedundantDynamics, ConstraintJacobianMatchesFiniteDifferences) {
  for (const Sample& smp : samples()) {
    const prs3::Model<double>& model = smp.model;
    prs3::Configuration<double> c;
    ASSERT_EQ(prs3::compute_inverse_kinematics(model, smp.q, c), KinematicsStatus::kOk);
    Vec6<double> s;
    s << smp.q, c.h_m + Vec3<double>(1e-3, -2e-3, 0.5e-3);  // off the manifold too
    RedundantData<double> data, dp, dm;
    ASSERT_EQ(compute_redundant_configuration(model, s, data), KinematicsStatus::kOk);
    ASSERT_EQ(compute_redundant_velocity(model, Vec6<double>::Zero().eval(), data), KinematicsStatus::kOk);
    Mat36d fd;
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      Vec6<double> sp = s, sm = s;
      sp[k] += h;
      sm[k] -= h;
      ASSERT_EQ(compute_redundant_configuration(model, sp, dp), KinematicsStatus::kOk);
      ASSERT_EQ(compute_redundant_configuration(model, sm, dm), KinematicsStatus::kOk);
      fd.col(k) = (dp.phi - dm.phi) / (2 * h);
    }
    EXPECT_LT((fd - data.Phi_s).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST(RedundantDynamics, MassMatrixIsSymmetricPositiveDefiniteAndJetAgrees) {
  using Jet = ceres::Jet<double, 6>;
  for (const Sample& smp : samples()) {
    const prs3::Model<double>& model = smp.model;
    prs3::DynamicsData<double> dd;
    ASSERT_EQ(prs3::compute_dynamics_terms(model, smp.q, smp.qd, dd), KinematicsStatus::kOk);
    Vec6<double> s, v;
    s << smp.q, dd.config.h_m;
    v << smp.qd, dd.rates.hd;
    RedundantData<double> data;
    ASSERT_EQ(compute_redundant_configuration(model, s, data), KinematicsStatus::kOk);
    ASSERT_EQ(compute_redundant_velocity(model, v, data), KinematicsStatus::kOk);
    Vec6<double> r0;
    const Mat6<double> M = redundant_mass_matrix(model, v, AppliedLoads<double>{}, FrictionSwitch{}, data, r0);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat6<double>>(M).eigenvalues().minCoeff(), 0.0);
    // Nᵀ M N is the library's task-space inertia.
    Eigen::Matrix<double, 6, 3> N;
    N << Mat3<double>::Identity(), dd.vel.J_h_q;
    EXPECT_LT((N.transpose() * M * N - dd.M).cwiseAbs().maxCoeff(), 1e-11 * dd.M.cwiseAbs().maxCoeff());
    // The Jet derivative ∂r/∂v̇ (what the IDA Jacobian uses) is the same M.
    const prs3::Model<Jet> jm = model.cast<Jet>();
    RedundantData<Jet> dj;
    Vec6<Jet> sj = s.cast<Jet>(), vj = v.cast<Jet>(), vdj;
    for (int k = 0; k < 6; ++k) vdj[k] = Jet(0.0, k);
    ASSERT_EQ(compute_redundant_configuration(jm, sj, dj), KinematicsStatus::kOk);
    ASSERT_EQ(compute_redundant_velocity(jm, vj, dj), KinematicsStatus::kOk);
    const Vec6<Jet> rj = compute_force_balance(jm, vj, vdj, AppliedLoads<Jet>{}, FrictionSwitch{}, dj);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(rj[i].a, r0[i], 1e-12 * (1 + std::abs(r0[i])));
      for (int k = 0; k < 6; ++k) EXPECT_NEAR(rj[i].v[k], M(i, k), 1e-12 * M.cwiseAbs().maxCoeff());
    }
  }
}

TEST(RedundantDynamics, RejectsNonFiniteCoordinates) {
  const prs3::Model<double> model(test::huang2025_reference_parameters());
  RedundantData<double> data;
  Vec6<double> s = Vec6<double>::Zero();
  s[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(compute_redundant_configuration(model, s, data), KinematicsStatus::kNonFiniteInput);
}

}  // namespace
}  // namespace pkm::sim
