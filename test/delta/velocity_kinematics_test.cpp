// Velocity kinematics of the linear delta against central finite differences
// of IK / FK / the paper's constraint functions, written out independently
// here (Minh 2020 eq. (4) for Model 2, eq. (12) for Model 1), and the null-space
// identities Φ_s R = 0 (Minh 2020 eq. (18)).
#include "pkm/delta/velocity_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "delta_fixtures.hpp"
#include "pkm/delta/forward_kinematics.hpp"
#include "pkm/delta/inverse_kinematics.hpp"

namespace pkm::delta {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kStep = 1e-6;
constexpr double kRelTol = 1e-7;

// Central difference of a vector function of a vector.
MatrixXd central_difference(const std::function<VectorXd(const VectorXd&)>& f, const VectorXd& x,
                            double step = kStep) {
  const VectorXd f0 = f(x);
  MatrixXd J(f0.size(), x.size());
  for (int k = 0; k < x.size(); ++k) {
    VectorXd xp = x, xm = x;
    xp[k] += step;
    xm[k] -= step;
    J.col(k) = (f(xp) - f(xm)) / (2 * step);
  }
  return J;
}

void expect_close(const MatrixXd& analytic, const MatrixXd& numeric, const char* what) {
  const double scale = std::max(1.0, test::max_abs(analytic));
  EXPECT_LE(test::max_abs(analytic - numeric), kRelTol * scale)
      << what << "\nanalytic\n" << analytic << "\nnumeric\n" << numeric;
}

Configuration<double> ik(const Model<double>& model, const Vec3<double>& p) {
  Configuration<double> c;
  EXPECT_EQ(compute_inverse_kinematics(model, p, c), KinematicsStatus::kOk);
  return c;
}

Configuration<double> fk(const Model<double>& model, const Vec3<double>& h) {
  Configuration<double> c;
  EXPECT_EQ(compute_forward_kinematics(model, h, c).status, KinematicsStatus::kOk);
  return c;
}

// Minh 2020 eq. (4) in our coordinates s = (h₁, h₂, h₃, x, y, z), d = −h.
VectorXd model2_constraint(const Parameters<double>& par, const VectorXd& s) {
  VectorXd f(3);
  const double rr = par.base_radius_m - par.platform_radius_m, l = par.rod_length_m;
  for (int i = 0; i < 3; ++i) {
    const double a = par.column_azimuth_rad[i];
    f[i] = l * l - std::pow(std::cos(a) * rr - s[3], 2) - std::pow(std::sin(a) * rr - s[4], 2) -
           std::pow(-s[i] + s[5], 2);
  }
  return f;
}

// Minh 2020 eq. (12) as residuals, s = (h₁, θ₁, γ₁, h₂, θ₂, γ₂, h₃, θ₃, γ₃, x, y, z), d = −h.
VectorXd model1_constraint(const Parameters<double>& par, const VectorXd& s) {
  VectorXd f(9);
  const double rr = par.base_radius_m - par.platform_radius_m, l = par.rod_length_m;
  for (int i = 0; i < 3; ++i) {
    const double a = par.column_azimuth_rad[i], d = -s[3 * i], th = s[3 * i + 1], ga = s[3 * i + 2];
    f[3 * i + 0] = rr * std::cos(a) + l * std::cos(a) * std::cos(th) * std::cos(ga) -
                   l * std::sin(a) * std::sin(ga) - s[9];
    f[3 * i + 1] = rr * std::sin(a) + l * std::sin(a) * std::cos(th) * std::cos(ga) +
                   l * std::cos(a) * std::sin(ga) - s[10];
    f[3 * i + 2] = -d - l * std::sin(th) * std::cos(ga) - s[11];
  }
  return f;
}

VectorXd s12_of(const Configuration<double>& c) {
  VectorXd s(12);
  for (int i = 0; i < 3; ++i) s.segment<3>(3 * i) << c.h_m[i], c.theta_rad[i], c.gamma_rad[i];
  s.tail<3>() = c.p_WP;
  return s;
}

class DeltaVelocityKinematics : public ::testing::TestWithParam<SliderBranch> {};

TEST_P(DeltaVelocityKinematics, JacobiansMatchFiniteDifferences) {
  const Parameters<double> par = test::minh2020_parameters(GetParam());
  const Model<double> model(par);
  std::mt19937_64 rng(17);
  for (double z : test::kHeights_m) {
    for (int k = 0; k < test::test_volume(25); ++k) {
      const Vec3<double> p = test::random_position(rng, z);
      const Configuration<double> c = ik(model, p);
      VelocityKinematics<double> v;
      ASSERT_EQ(compute_velocity_kinematics(model, c, v), KinematicsStatus::kOk);

      // ḣ = J_h_p ṗ vs IK, ṗ = J_p_h ḣ vs FK.
      expect_close(v.J_h_p, central_difference([&](const VectorXd& x) -> VectorXd {
                     return ik(model, x).h_m;
                   }, p), "J_h_p");
      expect_close(v.J_p_h, central_difference([&](const VectorXd& x) -> VectorXd {
                     return fk(model, x).p_WP;
                   }, c.h_m), "J_p_h");
      EXPECT_LE(test::max_abs(v.J_p_h * v.J_h_p - Mat3<double>::Identity()), 1e-13);

      // Model-1 angle rates vs IK.
      expect_close(v.J_theta_p, central_difference([&](const VectorXd& x) -> VectorXd {
                     return ik(model, x).theta_rad;
                   }, p), "J_theta_p");
      expect_close(v.J_gamma_p, central_difference([&](const VectorXd& x) -> VectorXd {
                     return ik(model, x).gamma_rad;
                   }, p), "J_gamma_p");

      // Model 2: Φ_s vs Minh 2020 eq. (4), Φ_s R = 0 (eq. (18)), R = ∂s/∂h along FK (eq. (19)).
      Vec6<double> s6;
      s6 << c.h_m, p;
      expect_close(v.Phi_s, central_difference([&](const VectorXd& s) -> VectorXd {
                     return model2_constraint(par, s);
                   }, s6), "Phi_s");
      EXPECT_LE(test::max_abs(v.Phi_s * v.R_s_h), 1e-14);
      expect_close(v.R_s_h, central_difference([&](const VectorXd& h) -> VectorXd {
                     VectorXd s(6);
                     s << h, fk(model, h).p_WP;
                     return s;
                   }, c.h_m), "R_s_h");

      // Model 1: Φ vs Minh 2020 eq. (12), Φ R = 0, R = ∂s/∂h along FK.
      const VectorXd s12 = s12_of(c);
      EXPECT_LE(model1_constraint(par, s12).cwiseAbs().maxCoeff(), 1e-15);
      expect_close(v.Phi_s12, central_difference([&](const VectorXd& s) -> VectorXd {
                     return model1_constraint(par, s);
                   }, s12), "Phi_s12");
      EXPECT_LE(test::max_abs(v.Phi_s12 * v.R_s12_h), 1e-14);
      expect_close(v.R_s12_h, central_difference([&](const VectorXd& h) -> VectorXd {
                     return s12_of(fk(model, h));
                   }, c.h_m), "R_s12_h");

      for (int i = 0; i < 3; ++i) {
        // Leg vector and COM (bar midpoint) vs IK.
        expect_close(v.J_n_p[i], central_difference([&](const VectorXd& x) -> VectorXd {
                       return ik(model, x).n_BD_W[i];
                     }, p), "J_n_p");
        expect_close(v.J_vleg_p[i], central_difference([&](const VectorXd& x) -> VectorXd {
                       const Configuration<double> cx = ik(model, x);
                       return 0.5 * (cx.p_WB[i] + cx.p_WD[i]);
                     }, p), "J_vleg_p");
        // Leg angular velocity: ω ⊥ n and ω × n = ṅ for every ṗ (columns).
        for (int col = 0; col < 3; ++col) {
          const Vec3<double> w = v.J_wleg_p[i].col(col);
          EXPECT_NEAR(w.dot(c.n_BD_W[i]), 0.0, 1e-14);
          EXPECT_LE((w.cross(c.n_BD_W[i]) - Vec3<double>(v.J_n_p[i].col(col))).norm(),
                    1e-13 * std::max(1.0, v.J_n_p[i].norm()));
          // Cardan ω: its part ⊥ e is the leg ω; ω_cardan × e = ė.
          const Vec3<double> wc = v.J_wcardan_p[i].col(col);
          const Vec3<double>& e = v.leg_direction[i].e;
          EXPECT_LE((wc - wc.dot(e) * e - w).norm(), 1e-12 * std::max(1.0, w.norm()));
        }
        EXPECT_LE((v.leg_direction[i].e * par.rod_length_m - c.n_BD_W[i]).norm(), 1e-15);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Branches, DeltaVelocityKinematics,
                         ::testing::Values(SliderBranch::kAbove, SliderBranch::kBelow));

TEST(DeltaVelocityKinematicsSingular, HorizontalLegIsReported) {
  const Model<double> model(test::minh2020_parameters());
  const double l = model.parameters().rod_length_m;
  const double cx = model.leg_offset(0)[0];
  // Leg 1 with n_z = 1e-7 l (inside the 1e-6 tolerance), and 1e-3 l (outside).
  for (const double tilt : {1e-7, 1e-3}) {
    const Vec3<double> p(cx - std::sqrt(l * l - std::pow(tilt * l, 2)), 0, -0.2);
    Configuration<double> c;
    ASSERT_EQ(compute_inverse_kinematics(model, p, c), KinematicsStatus::kOk);
    VelocityKinematics<double> v;
    EXPECT_EQ(compute_velocity_kinematics(model, c, v),
              tilt < kLegHorizontalTolerance ? KinematicsStatus::kActuationSingular
                                             : KinematicsStatus::kOk);
  }
}

}  // namespace
}  // namespace pkm::delta
