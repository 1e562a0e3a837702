// Tests for include/pkm/delta/dynamics_model1.hpp (Minh 2020 Model 1, rigid
// bars): Mᵢ and gᵢ against Minh 2020 eq. (9), (11) as printed (mapped to h = −d),
// M against the kinetic energy of the bodies (general bar tensor), ∂M by Jets,
// the Christoffel C against the virtual-power C ṡ, Ṁ − 2C skew, g as ∂V/∂s,
// the nine-constraint system solved for λ and F, and the energy balance.
#include "pkm/delta/dynamics_model1.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "delta_dynamics_fixtures.hpp"
#include "pkm/delta/projected_dynamics.hpp"

namespace pkm::delta {
namespace {

using test::Jet1;
using Jet2 = ceres::Jet<double, 2>;
using Jet12 = ceres::Jet<double, 12>;

MotionState<double> random_state(const Model<double>& model, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MotionState<double> state;
  const Vec3<double> p = test::random_position(rng, -0.25 + 0.1 * u(rng), 0.05);
  EXPECT_EQ(compute_motion_state_at_position(model, p, Vec3<double>(u(rng), u(rng), u(rng)), state),
            KinematicsStatus::kOk);
  return state;
}

TEST(DeltaModel1, LegInertiaAndGravityMatchThePrintedEquationsWithSlidersAsDepths) {
  // Minh 2020 eq. (9), (11) in (d, θ, γ) with d = −h: Mᵢ_paper = T Mᵢ T, gᵢ_paper = T gᵢ,
  // T = diag(−1, 1, 1); the paper's I_c is diagonal. Random θ, γ, random inertia.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 50; ++n) {
    Parameters<double> par = test::minh2020_parameters();
    par.leg_inertia_com_L.diagonal() << 1e-4 * (1 + u(rng)), 1e-3 * (4 + u(rng)), 1e-3 * (4 + u(rng));
    const Model<double> model(par);
    const double th = u(rng), ga = 0.5 * u(rng);
    Model1LegInertia<double> leg;
    compute_model1_leg_inertia(par, par.slider_mass_kg, th, ga, leg);
    const double m1 = par.slider_mass_kg, m2 = par.leg_mass_kg, l = par.rod_length_m, g = 9.81;
    const double Icx = par.leg_inertia_com_L(0, 0), Icy = par.leg_inertia_com_L(1, 1), Icz = par.leg_inertia_com_L(2, 2);
    Mat3<double> M_paper;
    M_paper << m1 + m2, 0.5 * m2 * l * std::cos(th) * std::cos(ga), -0.5 * m2 * l * std::sin(th) * std::sin(ga),  //
        0.5 * m2 * l * std::cos(th) * std::cos(ga), Icx + (Icy - Icx + 0.25 * m2 * l * l) * std::pow(std::cos(ga), 2), 0,
        -0.5 * m2 * l * std::sin(th) * std::sin(ga), 0, 0.25 * m2 * l * l + Icz;
    const Vec3<double> T(-1, 1, 1);
    const Mat3<double> mapped = T.asDiagonal() * leg.M * T.asDiagonal();
    EXPECT_LE((mapped - M_paper).cwiseAbs().maxCoeff(), 1e-15);

    // gᵢ: put a leg at these angles through the full dynamics.
    MotionState<double> state;
    state.config.theta_rad.setConstant(th);
    state.config.gamma_rad.setConstant(ga);
    for (int i = 0; i < 3; ++i) {
      compute_leg_direction(model.column_direction(i), th, ga, state.vel.leg_direction[i]);
    }
    Model1Dynamics<double> dyn;
    compute_model1_dynamics(model, state, dyn);
    Vec3<double> g_paper(-(m1 + m2) * g, -0.5 * m2 * g * l * std::cos(th) * std::cos(ga),
                         0.5 * m2 * g * l * std::sin(th) * std::sin(ga));
    EXPECT_LE((T.cwiseProduct(dyn.g.head<3>()) - g_paper).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LE((dyn.g.tail<3>() - Vec3<double>(0, 0, par.platform_mass_kg * g)).norm(), 1e-15);  // g_p
  }
}

TEST(DeltaModel1, MassMatrixGivesTheKineticEnergyOfTheBodies) {
  // ½ ṡᵀ M ṡ = Σ ½ m_s ḣ² + ½ m₂ |v_C|² + ½ ωᵀ I_W ω + ½ m_P |ṗ|², with the bar COM
  // velocity ½(ṗ + ḣ e_z) and the Cardan ω from the kinematics, I_W = R_WL I_c R_WLᵀ,
  // R_WL = [e, ∂e/∂γ, γ axis]; a general I_c tensor, products of inertia included.
  std::mt19937_64 rng(7);
  for (int robot = 0; robot < test::test_volume(20); ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const MotionState<double> state = random_state(model, rng);
    Model1Dynamics<double> dyn;
    compute_model1_dynamics(model, state, dyn);
    double T = 0.5 * dyn.platform_mass_kg * state.rates.pd.squaredNorm();
    for (int i = 0; i < 3; ++i) {
      const LegDirection<double>& d = state.vel.leg_direction[i];
      Mat3<double> R_WL;
      R_WL << d.e, d.e_gamma, d.axis_gamma;
      EXPECT_LE((R_WL.transpose() * R_WL - Mat3<double>::Identity()).norm(), 1e-14);
      EXPECT_NEAR(R_WL.determinant(), 1.0, 1e-14);
      const Mat3<double> I_W = R_WL * par.leg_inertia_com_L * R_WL.transpose();
      const Vec3<double>& w = state.rates.w_cardan[i];
      T += 0.5 * dyn.slider_mass_kg * state.rates.hd[i] * state.rates.hd[i];
      T += 0.5 * par.leg_mass_kg * state.rates.v_leg[i].squaredNorm() + 0.5 * w.dot(I_W * w);
    }
    EXPECT_NEAR(model1_kinetic_energy(dyn), T, 1e-13 * T);
    EXPECT_LE((dyn.M - dyn.M.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(DeltaModel1, ClosedFormMassDerivativesMatchJets) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 30; ++n) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const double th = u(rng), ga = 0.5 * u(rng);
    Model1LegInertia<double> leg;
    compute_model1_leg_inertia(par, par.slider_mass_kg, th, ga, leg);
    Model1LegInertia<Jet2> lj;
    compute_model1_leg_inertia(par.cast<Jet2>(), Jet2(par.slider_mass_kg), Jet2(th, 0), Jet2(ga, 1), lj);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(lj.M(i, j).a, leg.M(i, j), 1e-16);
        EXPECT_NEAR(lj.M(i, j).v[0], leg.dM_dtheta(i, j), 1e-15);
        EXPECT_NEAR(lj.M(i, j).v[1], leg.dM_dgamma(i, j), 1e-15);
      }
  }
}

TEST(DeltaModel1, ChristoffelMatrixReproducesVirtualPowerAndMdotMinus2CIsSkew) {
  // C (Christoffel symbols of the closed-form ∂M) times ṡ equals the virtual-power
  // C ṡ (chart second derivatives, gyroscopic term); Ṁ, exact by Jets in time along
  // the motion, makes Ṁ − 2C skew-symmetric.
  std::mt19937_64 rng(13);
  double worst_c = 0, worst_skew = 0;
  for (int robot = 0; robot < test::test_volume(20); ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const Model<Jet1> jm(par.cast<Jet1>());
    const MotionState<double> state = random_state(model, rng);
    Model1Dynamics<double> dyn;
    compute_model1_dynamics(model, state, dyn);
    worst_c = std::max(worst_c, (dyn.C * dyn.sd - dyn.C_sd).norm() / dyn.C_sd.norm());
    MotionState<Jet1> sj;
    ASSERT_EQ(compute_motion_state_at_position(jm, test::in_time(state.config.p_WP, state.rates.pd),
                                               state.rates.pd.cast<Jet1>().eval(), sj),
              KinematicsStatus::kOk);
    Model1Dynamics<Jet1> dj;
    compute_model1_dynamics(jm, sj, dj);
    const Mat12<double> Md = test::derivative_of(dj.M);
    const Mat12<double> N = Md - 2 * dyn.C;
    worst_skew = std::max(worst_skew, (N + N.transpose()).cwiseAbs().maxCoeff() / Md.cwiseAbs().maxCoeff());
    // The Jet-in-time ṡ equals the R ḣ the dynamics uses.
    EXPECT_LE((test::derivative_of(dj.s) - dyn.sd).norm(), 1e-12 * dyn.sd.norm());
  }
  EXPECT_LE(worst_c, 1e-13);
  EXPECT_LE(worst_skew, 1e-13);
}

TEST(DeltaModel1, GravityIsTheGradientOfThePotential) {
  // V(s) = −Σ [m₁ g·Bᵢ + m₂ g·(Bᵢ + ½ l eᵢ(θᵢ, γᵢ))] − m_P g·p on the 12 free
  // coordinates, differentiated by a 12-component Jet.
  std::mt19937_64 rng(19);
  for (int robot = 0; robot < 10; ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const MotionState<double> state = random_state(model, rng);
    Model1Dynamics<double> dyn;
    compute_model1_dynamics(model, state, dyn);
    Eigen::Matrix<Jet12, 12, 1> s;
    for (int k = 0; k < 12; ++k) s[k] = Jet12(dyn.s[k], k);
    const Vec3<Jet12> g = par.gravity_W.cast<Jet12>();
    Jet12 V = -Jet12(par.platform_mass_kg + par.payload_mass_kg) * g.dot(s.tail<3>());
    for (int i = 0; i < 3; ++i) {
      const Vec3<Jet12> u = model.column_direction(i).cast<Jet12>();
      LegDirection<Jet12> d;
      compute_leg_direction(u, s[3 * i + 1], s[3 * i + 2], d);
      Vec3<Jet12> B = Jet12(par.base_radius_m) * u;
      B[2] = s[3 * i];
      V -= Jet12(par.slider_mass_kg) * g.dot(B);
      V -= Jet12(par.leg_mass_kg) * g.dot(B + Jet12(0.5 * par.rod_length_m) * d.e);
    }
    for (int k = 0; k < 12; ++k) EXPECT_NEAR(dyn.g[k], V.v[k], 1e-13);
    EXPECT_NEAR(model1_potential_energy(model, dyn, state), V.a, 1e-13);
  }
}

TEST(DeltaModel1, MultipliersSolveTheNineConstraintSystem) {
  // f(s) ≈ 0 at the IK state; s̈ = R ḧ + Ṙ ḣ satisfies Φ s̈ + Φ̇ ṡ = 0 (Φ̇ by Jets);
  // with λ (9) and F the twelve rows of Minh 2020 eq. (7) hold; F equals the projected
  // minimal form; λ splits into axial μᵢ eᵢ plus a part ⊥ eᵢ.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_residual = 0, worst_constraint = 0, worst_force = 0;
  for (int robot = 0; robot < test::test_volume(20); ++robot) {
    const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral);
    const Model<double> model(par);
    const Model<Jet1> jm(par.cast<Jet1>());
    const MotionState<double> state = random_state(model, rng);
    const Vec3<double> hdd(5 * u(rng), 5 * u(rng), 5 * u(rng));
    Model1Dynamics<double> dyn;
    compute_model1_dynamics(model, state, dyn);
    EXPECT_LE(dyn.f.cwiseAbs().maxCoeff(), 1e-15);
    Vec12<double> sdd;
    Vec9<double> lambda;
    Vec3<double> F, mu;
    compute_model1_multipliers(model, state, dyn, hdd, sdd, lambda, F, mu);
    Vec12<double> tau = Vec12<double>::Zero();
    for (int i = 0; i < 3; ++i) tau[3 * i] = F[i];
    const Vec12<double> residual = dyn.M * sdd + dyn.C_sd + dyn.g + dyn.Phi.transpose() * lambda - tau;
    worst_residual = std::max(worst_residual, residual.norm() / (dyn.g.norm() + F.norm()));
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(lambda.segment<3>(3 * i).dot(state.vel.leg_direction[i].e), mu[i], 1e-12 * (1 + lambda.norm()));
    }
    MotionState<Jet1> sj;
    ASSERT_EQ(compute_motion_state_at_position(jm, test::in_time(state.config.p_WP, state.rates.pd),
                                               state.rates.pd.cast<Jet1>().eval(), sj),
              KinematicsStatus::kOk);
    const Mat912<double> Phi_dot = test::derivative_of(sj.vel.Phi_s12);
    worst_constraint =
        std::max(worst_constraint, (dyn.Phi * sdd + Phi_dot * dyn.sd).norm() / ((dyn.Phi * sdd).norm() + 1e-12));
    ProjectedDynamics<double> proj;
    project_model1_dynamics(state, dyn, proj);
    worst_force = std::max(worst_force, (joint_space_forces(proj, hdd) - F).norm() / F.norm());
  }
  EXPECT_LE(worst_residual, 1e-13);
  EXPECT_LE(worst_constraint, 1e-11);
  EXPECT_LE(worst_force, 1e-12);
}

TEST(DeltaModel1, PowerOfDriveForcesEqualsRateOfTotalEnergy) {
  // Fᵀḣ = d(T + V)/dt, exact time derivative by Jets; general bar tensors, rotor,
  // payload, tilted gravity, both branches.
  std::mt19937_64 rng(31);
  double worst = 0;
  for (SliderBranch branch : {SliderBranch::kAbove, SliderBranch::kBelow}) {
    for (int robot = 0; robot < test::test_volume(15); ++robot) {
      const Parameters<double> par = test::random_dynamic_parameters(rng, test::BarInertia::kGeneral, branch);
      const Model<double> model(par);
      const Model<Jet1> jm(par.cast<Jet1>());
      const test::SmoothTrajectory traj = test::random_trajectory(rng);
      for (double t : {0.0, 0.3, 0.77, 1.5}) {
        const Vec3<double> p = traj.p(t), pd = traj.pd(t), pdd = traj.pdd(t);
        DeltaDynamicsData<double> data;
        Vec3<double> F = Vec3<double>::Zero();
        ASSERT_EQ(compute_inverse_dynamics(model, DeltaDynamicsModel::kModel1RigidBars, p, pd, pdd, data, F),
                  KinematicsStatus::kOk);
        const double power = F.dot(data.state.rates.hd);
        MotionState<Jet1> sj;
        ASSERT_EQ(compute_motion_state_at_position(jm, test::in_time(p, pd), test::in_time(pd, pdd), sj),
                  KinematicsStatus::kOk);
        Model1Dynamics<Jet1> dj;
        compute_model1_dynamics(jm, sj, dj);
        const Jet1 energy = model1_kinetic_energy(dj) + model1_potential_energy(jm, dj, sj);
        worst = std::max(worst, std::abs(energy.v[0] - power) / (std::abs(power) + std::abs(energy.v[0]) + 1e-3));
      }
    }
  }
  EXPECT_LE(worst, 1e-9);
}

}  // namespace
}  // namespace pkm::delta
