// Tests for include/pkm/prs3/dynamics.hpp: the reference inverse dynamics
// (ID1), energy balance with exact time derivatives (Jets), and the
// Christoffel-symbol form of C.
#include "pkm/prs3/dynamics.hpp"

#include <Eigen/Eigenvalues>
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "dynamics_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::prs3 {
namespace {

constexpr double kPi = std::numbers::pi;

/// ID1's trajectory (test/data/ID1.json).
void id1_trajectory(double t, Vec3<double>& q, Vec3<double>& qd, Vec3<double>& qdd) {
  const double w = 0.4 * kPi;
  q << 0.02 * std::sin(kPi * t), 0.1 * std::sin(w * t), 0.1 * std::cos(w * t) - 0.1;
  qd << 0.02 * kPi * std::cos(kPi * t), 0.1 * w * std::cos(w * t), -0.1 * w * std::sin(w * t);
  qdd << -0.02 * kPi * kPi * std::sin(kPi * t), -0.1 * w * w * std::sin(w * t), -0.1 * w * w * std::cos(w * t);
}

TEST(Dynamics, DriveForcesMatchReferenceID1) {
  Parameters<double> p = test::huang2025_reference_parameters();
  p.gravity_W << 0, 0, -9.81;
  const Model<double> model(p);
  const test::CsvTable id1 = test::read_test_csv("ID1.csv");
  double worst = 0, scale = 0;
  for (std::size_t n = 0; n < id1.rows.size(); ++n) {
    Vec3<double> q, qd, qdd, F;
    id1_trajectory(id1.at(n, "t"), q, qd, qdd);
    ASSERT_NEAR(q[1], id1.at(n, "alpha"), 1e-15);
    DynamicsData<double> data;
    ASSERT_EQ(compute_inverse_dynamics(model, q, qd, qdd, PlatformWrench<double>{}, data, F), KinematicsStatus::kOk);
    for (int i = 0; i < 3; ++i) {
      const double ref = id1.at(n, "F" + std::to_string(i + 1));
      worst = std::max(worst, std::abs(F[i] - ref));
      scale = std::max(scale, std::abs(ref));
    }
  }
  EXPECT_LE(worst / scale, 1e-8);  // measured ≈ 1e-13
}

TEST(Dynamics, StaticHoldingForceOfLevelPlatformSharesTheWeight) {
  // At rest and level, symmetry gives every slider a third of the platform, its own
  // rod's share and its slider weight: Huang 2025 eq. (32) uses g(m_p/3 + m_b + m_l),
  // exact only for a rod whose weight goes entirely to the slider. Check the exact split.
  const Parameters<double> p = test::huang2025_reference_parameters();
  const Model<double> model(p);
  Vec3<double> F;
  DynamicsData<double> data;
  ASSERT_EQ(compute_inverse_dynamics(model, Vec3<double>::Zero().eval(), Vec3<double>::Zero().eval(),
                                     Vec3<double>::Zero().eval(), PlatformWrench<double>{}, data, F),
            KinematicsStatus::kOk);
  const double total = 9.81 * (p.platform.mass_kg + 3 * (p.rod.mass_kg + p.slider_mass_kg));
  EXPECT_NEAR(F.sum(), total, 1e-12 * total);
  EXPECT_NEAR(F[0], F[1], 1e-12);
  EXPECT_NEAR(F[1], F[2], 1e-12);
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937_64 rng(17);
  for (int robot = 0; robot < 20; ++robot) {
    const Model<double> model(test::random_dynamic_parameters(rng));
    DynamicsData<double> data;
    ASSERT_EQ(compute_dynamics_terms(model, test::random_pose(rng), Vec3<double>(0.1, 0.2, -0.3), data),
              KinematicsStatus::kOk);
    EXPECT_LE((data.M - data.M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * data.M.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3<double>>(data.M).eigenvalues().minCoeff(), 0.0);
  }
}

using Jet1 = ceres::Jet<double, 1>;
using Jet3 = ceres::Jet<double, 3>;

TEST(Dynamics, PowerOfDriveForcesEqualsRateOfTotalEnergy) {
  // Without friction: Fᵀḣ + w_ext·V = d(T + V)/dt. The time derivative is exact:
  // the state is propagated as Jets in t (q = q(t) + q̇ε, q̇ = q̇(t) + q̈ε).
  std::mt19937_64 rng(2718);
  double worst = 0;
  for (bool irregular : {false, true}) {
    for (int robot = 0; robot < 15; ++robot) {
      const Parameters<double> p = test::random_dynamic_parameters(rng, irregular);
      const Model<double> model(p);
      const Model<Jet1> jet_model(p.cast<Jet1>());
      const test::SmoothTrajectory traj = test::random_trajectory(rng);
      PlatformWrench<double> wrench;
      wrench.force_W_N << 1.0, -2.0, 3.0;
      wrench.couple_W_Nm << 0.1, 0.2, -0.3;
      for (double t : {0.0, 0.3, 0.77, 1.5}) {
        const Vec3<double> q = traj.q(t), qd = traj.qd(t), qdd = traj.qdd(t);
        DynamicsData<double> data;
        Vec3<double> F;
        ASSERT_EQ(compute_inverse_dynamics(model, q, qd, qdd, wrench, data, F), KinematicsStatus::kOk);
        const double power = F.dot(data.rates.hd) + wrench.force_W_N.dot(data.rates.V.head<3>()) +
                             wrench.couple_W_Nm.dot(data.rates.V.tail<3>());
        Vec3<Jet1> qj, qdj;
        for (int k = 0; k < 3; ++k) {
          qj[k] = Jet1(q[k]);
          qj[k].v[0] = qd[k];
          qdj[k] = Jet1(qd[k]);
          qdj[k].v[0] = qdd[k];
        }
        DynamicsData<Jet1> jd;
        ASSERT_EQ(compute_dynamics_terms(jet_model, qj, qdj, jd), KinematicsStatus::kOk);
        const Jet1 energy = kinetic_energy(jd) + potential_energy(jet_model, jd);
        const double scale = std::abs(power) + std::abs(energy.v[0]) + 1e-3;
        worst = std::max(worst, std::abs(energy.v[0] - power) / scale);
      }
    }
  }
  EXPECT_LE(worst, 1e-9);
}

TEST(Dynamics, CoriolisTermEqualsChristoffelFormOfMassMatrix) {
  // C_ij = Σ_k ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k from ∂M/∂q by Jets
  // (checked against central differences of M), then C q̇ against the
  // virtual-power bias and Ṁ − 2C skew-symmetric.
  std::mt19937_64 rng(161);
  for (int robot = 0; robot < 15; ++robot) {
    const Parameters<double> p = test::random_dynamic_parameters(rng);
    const Model<double> model(p);
    const Model<Jet3> jm(p.cast<Jet3>());
    const Vec3<double> q = test::random_pose(rng, 0.25);
    const Vec3<double> qd(0.3, -0.8, 0.6);
    Vec3<Jet3> qj;
    for (int k = 0; k < 3; ++k) qj[k] = Jet3(q[k], k);
    DynamicsData<Jet3> jd;
    ASSERT_EQ(compute_dynamics_terms(jm, qj, qd.cast<Jet3>().eval(), jd), KinematicsStatus::kOk);
    double dM[3][3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) dM[i][j][k] = jd.M(i, j).v[k];
    // Jets against finite differences of M.
    const double eps = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vec3<double> dq = Vec3<double>::Zero();
      dq[k] = eps;
      DynamicsData<double> a, b;
      ASSERT_EQ(compute_dynamics_terms(model, Vec3<double>(q + dq), qd, a), KinematicsStatus::kOk);
      ASSERT_EQ(compute_dynamics_terms(model, Vec3<double>(q - dq), qd, b), KinematicsStatus::kOk);
      const Mat3<double> fd = (a.M - b.M) / (2 * eps);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(dM[i][j][k], fd(i, j), 1e-7 * (1 + fd.cwiseAbs().maxCoeff()));
    }
    Mat3<double> C = Mat3<double>::Zero(), Md = Mat3<double>::Zero();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) {
          C(i, j) += 0.5 * (dM[i][j][k] + dM[i][k][j] - dM[j][k][i]) * qd[k];
          Md(i, j) += dM[i][j][k] * qd[k];
        }
    DynamicsData<double> data;
    ASSERT_EQ(compute_dynamics_terms(model, q, qd, data), KinematicsStatus::kOk);
    const double scale = data.C_qd.norm() + 1e-6;
    EXPECT_LE((C * qd - data.C_qd).norm() / scale, 1e-10);
    const Mat3<double> N = Md - 2 * C;
    EXPECT_LE((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1 + Md.norm()));
  }
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  std::mt19937_64 rng(55);
  for (int robot = 0; robot < 10; ++robot) {
    const Model<double> model(test::random_dynamic_parameters(rng));
    const Vec3<double> q = test::random_pose(rng), qd(0.2, -0.4, 0.5), qdd(1.0, -2.0, 3.0);
    DynamicsData<double> data;
    Vec3<double> F, qdd_back;
    PlatformWrench<double> wrench;
    wrench.force_W_N << 0, 5, -3;
    ASSERT_EQ(compute_inverse_dynamics(model, q, qd, qdd, wrench, data, F), KinematicsStatus::kOk);
    ASSERT_EQ(compute_forward_dynamics(model, q, qd, F, wrench, data, qdd_back), KinematicsStatus::kOk);
    EXPECT_LE((qdd_back - qdd).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Dynamics, PayloadAtTheCentreWeighsLikeADownwardForce) {
  // A payload m at the platform centre, held still, needs the same drive forces as
  // an external force −m g at P.
  Parameters<double> p = test::huang2025_reference_parameters();
  Parameters<double> loaded = p;
  loaded.payload.mass_kg = 30.0;
  const Vec3<double> q(0.01, 0.1, -0.08);
  const Vec3<double> zero = Vec3<double>::Zero();
  DynamicsData<double> data;
  Vec3<double> F_payload, F_force;
  ASSERT_EQ(compute_inverse_dynamics(Model<double>(loaded), q, zero, zero, PlatformWrench<double>{}, data, F_payload),
            KinematicsStatus::kOk);
  PlatformWrench<double> weight;
  weight.force_W_N = 30.0 * p.gravity_W;
  ASSERT_EQ(compute_inverse_dynamics(Model<double>(p), q, zero, zero, weight, data, F_force), KinematicsStatus::kOk);
  EXPECT_LE((F_payload - F_force).cwiseAbs().maxCoeff(), 1e-11);
}

}  // namespace
}  // namespace pkm::prs3
