/// \file dynamics_table_test.cpp
/// pkm/io/dynamics_table.hpp: batch inverse dynamics against the reference
/// table ID1 and against the virtual-power formulation, friction on/off and
/// the payload override against a whole-machine force balance, the analytic
/// trajectories against finite differences, and the inertia-coupling map
/// against a closed form and the symmetries the geometry of wang2016 implies.

#include "pkm/io/dynamics_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pkm/io/robot_file.hpp"
#include "pkm/prs3.hpp"
#include "test_data.hpp"

namespace pkm::io {
namespace {

constexpr double kPi = std::numbers::pi;

RobotDescription robot(const char* name) {
  return load_robot(test::source_path(std::string("config/robots/") + name + ".yaml"));
}

/// Largest |a − b| over a column pair, divided by the largest |b|.
double relative_error(const CsvTable& a, const std::string& column_a, const test::CsvTable& b,
                      const std::string& column_b) {
  double worst = 0, scale = 0;
  for (std::size_t r = 0; r < b.rows.size(); ++r) {
    worst = std::max(worst, std::abs(a.at(r, column_a) - b.at(r, column_b)));
    scale = std::max(scale, std::abs(b.at(r, column_b)));
  }
  return worst / scale;
}

TEST(DynamicsTable, InverseDynamicsReproducesID1) {
  const test::CsvTable id1 = test::read_test_csv("ID1.csv");
  const CsvTable trajectory = generate_trajectory(TrajectoryKind::kId1, 5.0, 100.0);
  ASSERT_EQ(trajectory.row_count(), id1.rows.size());
  const TableResult result = compute_inverse_dynamics_table(robot("huang2025"), trajectory);
  ASSERT_TRUE(result.all_rows_ok()) << result.failures.front().reason;
  const CsvTable& out = result.table;
  for (std::size_t r = 0; r < out.row_count(); ++r) {
    ASSERT_NEAR(out.at(r, "t"), id1.at(r, "t"), 1e-12);
    for (const char* name : {"z", "alpha", "beta"}) ASSERT_NEAR(out.at(r, name), id1.at(r, name), 1e-15);
    EXPECT_EQ(out.at(r, "reachable"), 1.0);
    EXPECT_EQ(out.at(r, "friction_iterations"), 1.0);  // huang2025 has no friction section
  }
  // ID1 names the reaction magnitudes FP, FR, FS; ours are P, R, S (README: forces ≤ 1e-8 relative).
  const std::pair<const char*, const char*> pairs[] = {{"F", "F"},   {"P", "FP"},  {"R", "FR"},
                                                       {"S", "FS"},  {"MP", "MP"}, {"MR", "MR"}};
  for (const auto& [ours, theirs] : pairs) {
    for (int i = 1; i <= 3; ++i) {
      EXPECT_LE(relative_error(out, ours + std::to_string(i), id1, theirs + std::to_string(i)), 1e-8)
          << ours << i;
    }
  }
}

TEST(DynamicsTable, FrictionOffAgreesWithVirtualPowerAndOnAddsFriction) {
  const RobotDescription chen = robot("chen2021");
  ASSERT_TRUE(chen.prs3.friction.any());
  const CsvTable trajectory = generate_trajectory(TrajectoryKind::kChen2021, 5.0, 20.0);
  InverseDynamicsOptions off;
  off.friction = false;
  off.payload_mass_kg = 45.0;
  InverseDynamicsOptions on = off;
  on.friction = true;
  const TableResult r_off = compute_inverse_dynamics_table(chen, trajectory, off);
  const TableResult r_on = compute_inverse_dynamics_table(chen, trajectory, on);
  ASSERT_TRUE(r_off.all_rows_ok());
  ASSERT_TRUE(r_on.all_rows_ok());

  // Independent formulation: virtual power (dynamics.hpp), with the same payload.
  RobotDescription loaded = chen;
  loaded.prs3.payload.mass_kg = 45.0;
  const prs3::Model<double> model(loaded.prs3);
  prs3::DynamicsData<double> data;
  double worst_vp = 0, max_relative_change = 0;
  for (std::size_t r = 0; r < trajectory.row_count(); ++r) {
    const std::vector<double>& row = trajectory.rows[r];
    Vec3<double> F;
    ASSERT_EQ(prs3::compute_inverse_dynamics(model, Vec3<double>(row[1], row[2], row[3]),
                                             Vec3<double>(row[4], row[5], row[6]),
                                             Vec3<double>(row[7], row[8], row[9]),
                                             prs3::PlatformWrench<double>{}, data, F),
              KinematicsStatus::kOk);
    for (int i = 0; i < 3; ++i) {
      const std::string leg = std::to_string(i + 1);
      worst_vp = std::max(worst_vp, std::abs(r_off.table.at(r, "F" + leg) - F[i]) / std::abs(F[i]));
      for (const char* name : {"fricP", "fricR", "fricS"}) EXPECT_EQ(r_off.table.at(r, name + leg), 0.0);
      EXPECT_EQ(r_off.table.at(r, "friction_iterations"), 1.0);
      // With friction: the guide friction opposes the slider velocity ḣ = J_h q̇.
      const double hd = data.vel.J_h_q.row(i).dot(Vec3<double>(row[4], row[5], row[6]));
      EXPECT_LE(r_on.table.at(r, "fricP" + leg) * hd, 0.0) << "row " << r + 1;
      EXPECT_GT(r_on.table.at(r, "fricS" + leg), 0.0);
      max_relative_change = std::max(
          max_relative_change, std::abs(r_on.table.at(r, "F" + leg) - F[i]) / std::abs(F[i]));
      // Torque: τ = F P / (2π η) (Huang 2025 eq. (56)).
      EXPECT_NEAR(r_on.table.at(r, "tau" + leg),
                  r_on.table.at(r, "F" + leg) * chen.prs3.actuator.screw_lead_m /
                      (2 * kPi * chen.prs3.actuator.efficiency),
                  1e-12);
    }
    EXPECT_EQ(r_on.table.at(r, "friction_converged"), 1.0);
    EXPECT_GT(r_on.table.at(r, "friction_iterations"), 1.0);
  }
  EXPECT_LE(worst_vp, 1e-9);
  EXPECT_GT(max_relative_change, 1e-3);  // friction changes the drive forces
}

TEST(DynamicsTable, PayloadEntersTheWholeMachineForceBalance) {
  // The columns take only horizontal reactions, so Σ Fᵢ = Σ_b m_b (a_bz + g).
  // A payload at the platform centre P with z̈_P = 0 (chen2021 trajectory)
  // therefore adds exactly m g to Σ Fᵢ, without friction.
  const RobotDescription chen = robot("chen2021");
  const CsvTable trajectory = generate_trajectory(TrajectoryKind::kChen2021, 2.5, 10.0);
  InverseDynamicsOptions light, heavy;
  light.friction = heavy.friction = false;
  light.payload_mass_kg = 30.0;
  heavy.payload_mass_kg = 60.0;
  const CsvTable a = compute_inverse_dynamics_table(chen, trajectory, light).table;
  const CsvTable b = compute_inverse_dynamics_table(chen, trajectory, heavy).table;
  for (std::size_t r = 0; r < trajectory.row_count(); ++r) {
    const double sum_a = a.at(r, "F1") + a.at(r, "F2") + a.at(r, "F3");
    const double sum_b = b.at(r, "F1") + b.at(r, "F2") + b.at(r, "F3");
    EXPECT_NEAR(sum_b - sum_a, 30.0 * 9.81, 1e-9 * sum_b) << "row " << r + 1;
  }
  InverseDynamicsOptions bad;
  bad.payload_mass_kg = -1.0;
  EXPECT_THROW(compute_inverse_dynamics_table(chen, trajectory, bad), std::invalid_argument);
}

TEST(DynamicsTable, BadInputIsReported) {
  const RobotDescription huang = robot("huang2025");
  CsvTable trajectory = generate_trajectory(TrajectoryKind::kId1, 0.05, 100.0);
  // An unreachable row: NaN results, reachable = 0, a reason.
  trajectory.rows[2][2] = 1.4;  // alpha
  const TableResult result = compute_inverse_dynamics_table(huang, trajectory);
  ASSERT_EQ(result.failures.size(), 1u);
  EXPECT_EQ(result.failures[0].row, 3u);
  EXPECT_FALSE(result.failures[0].reason.empty());
  EXPECT_EQ(result.table.at(2, "reachable"), 0.0);
  EXPECT_TRUE(std::isnan(result.table.at(2, "F1")));
  EXPECT_TRUE(std::isnan(result.table.at(2, "fricS3")));
  EXPECT_EQ(result.table.at(3, "reachable"), 1.0);

  // A missing column names itself.
  CsvTable missing = trajectory;
  missing.columns.back() = "dd_beta";
  try {
    (void)compute_inverse_dynamics_table(huang, missing);
    FAIL() << "no CsvError";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("ddbeta"), std::string::npos) << e.what();
  }
  // The dynamics are 3-PRS only.
  RobotDescription delta = huang;
  delta.mechanism = Mechanism::kLinearDelta3;
  EXPECT_THROW(compute_inverse_dynamics_table(delta, trajectory), std::invalid_argument);
  EXPECT_THROW(compute_ici_map(delta, IciScan{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}}), std::invalid_argument);
  EXPECT_THROW(parse_trajectory_kind("circle"), std::invalid_argument);
  EXPECT_THROW(generate_trajectory(TrajectoryKind::kId1, -1.0, 100.0), std::invalid_argument);
  EXPECT_THROW(generate_trajectory(TrajectoryKind::kId1, 1.0, 0.0), std::invalid_argument);
}

TEST(DynamicsTable, TrajectoryDerivativesMatchFiniteDifferences) {
  for (const TrajectoryKind kind : {TrajectoryKind::kChen2021, TrajectoryKind::kId1}) {
    const double rate = 1000.0, h = 1.0 / rate;
    const CsvTable t = generate_trajectory(kind, 2.0, rate);
    ASSERT_EQ(t.row_count(), 2001u);
    EXPECT_EQ(t.columns, (std::vector<std::string>{"t", "z", "alpha", "beta", "dz", "dalpha", "dbeta",
                                                   "ddz", "ddalpha", "ddbeta"}));
    EXPECT_EQ(t.at(0, "t"), 0.0);
    EXPECT_NEAR(t.at(2000, "t"), 2.0, 1e-15);
    // Central differences: error h² f‴/6 ≤ 1e-6 · (0.02 π³, 0.3 (0.4π)³) ≈ 1e-7.
    double worst = 0;
    for (std::size_t r = 1; r + 1 < t.row_count(); ++r) {
      for (int k = 1; k <= 6; ++k) {
        const double fd = (t.rows[r + 1][k] - t.rows[r - 1][k]) / (2 * h);
        worst = std::max(worst, std::abs(fd - t.rows[r][k + 3]));
      }
    }
    EXPECT_LE(worst, 1e-6);
    EXPECT_GT(worst, 0.0);
  }
  // The values themselves (Chen 2021 eq. (1)).
  const CsvTable chen = generate_trajectory(TrajectoryKind::kChen2021, 1.0, 4.0);
  EXPECT_DOUBLE_EQ(chen.at(1, "alpha"), 0.3 * std::sin(0.4 * kPi * 0.25));
  EXPECT_DOUBLE_EQ(chen.at(1, "beta"), 0.3 * std::cos(0.4 * kPi * 0.25));
  EXPECT_EQ(chen.at(1, "z"), 0.0);
}

TEST(IciMap, ShapeAndRowOrder) {
  const IciScan scan{{-0.2, 0.2, 3}, {-0.1, 0.3, 2}, {1.2, 1.4, 4}};
  const TableResult result = compute_ici_map(robot("wang2016"), scan);
  const CsvTable& t = result.table;
  EXPECT_EQ(t.columns, (std::vector<std::string>{"alpha", "beta", "z", "ici1", "ici2", "ici3", "reachable"}));
  ASSERT_EQ(t.row_count(), 24u);
  EXPECT_TRUE(result.failures.empty());
  for (int ia = 0; ia < 3; ++ia) {
    for (int ib = 0; ib < 2; ++ib) {
      for (int iz = 0; iz < 4; ++iz) {
        const std::size_t r = (std::size_t(ia) * 2 + ib) * 4 + iz;
        EXPECT_EQ(t.at(r, "alpha"), scan.alpha.value(ia));
        EXPECT_EQ(t.at(r, "beta"), scan.beta.value(ib));
        EXPECT_EQ(t.at(r, "z"), scan.z.value(iz));
        EXPECT_EQ(t.at(r, "reachable"), 1.0);
      }
    }
  }
  // Unreachable: far outside the stroke.
  const TableResult far = compute_ici_map(robot("wang2016"), IciScan{{0, 0, 1}, {0, 0, 1}, {1.2, 3.0, 2}});
  ASSERT_EQ(far.failures.size(), 1u);
  EXPECT_EQ(far.failures[0].row, 2u);
  EXPECT_TRUE(std::isnan(far.table.at(1, "ici1")));
  EXPECT_EQ(far.table.at(1, "reachable"), 0.0);
  EXPECT_THROW(compute_ici_map(robot("wang2016"), IciScan{{0, 0, 0}, {0, 0, 1}, {0, 0, 1}}),
               std::invalid_argument);
}

TEST(IciMap, LevelPlatformMatchesClosedForm) {
  // With R = r the rods are vertical at the level pose: B moves vertically
  // (ω × b is vertical for ω ⟂ e_z, b in the platform plane) and the parasitic
  // motion is second order, so rods and sliders move with their slider only
  // (diagonal of M_h) and h = z + r (α sin ψᵢ − β cos ψᵢ) to first order. Then
  //   M_h[i,k] = m_p/9 + (4 / 9r²)(I_x sin ψᵢ sin ψ_k + I_y cos ψᵢ cos ψ_k),  i ≠ k,
  // and ICIᵢ = (P/2π) Σ_{k≠i} |M_h[i,k]| (Wang 2016 eq. (25), (27)).
  RobotDescription wang = robot("wang2016");
  wang.prs3.base_radius_m = wang.prs3.platform_radius_m;
  const double m = wang.prs3.platform.mass_kg, r = wang.prs3.platform_radius_m;
  const double Ix = wang.prs3.platform.inertia_com_B(0, 0), Iy = wang.prs3.platform.inertia_com_B(1, 1);
  const TableResult result = compute_ici_map(wang, IciScan{{0, 0, 1}, {0, 0, 1}, {1.3, 1.3, 1}});
  ASSERT_TRUE(result.failures.empty()) << result.failures[0].reason;
  for (int i = 0; i < 3; ++i) {
    double expected = 0;
    for (int k = 0; k < 3; ++k) {
      if (k == i) continue;
      const double psi_i = wang.prs3.platform_joint_azimuth_rad[i], psi_k = wang.prs3.platform_joint_azimuth_rad[k];
      expected += std::abs(m / 9 + 4 / (9 * r * r) *
                                       (Ix * std::sin(psi_i) * std::sin(psi_k) + Iy * std::cos(psi_i) * std::cos(psi_k)));
    }
    expected *= wang.prs3.actuator.screw_lead_m / (2 * kPi);
    EXPECT_NEAR(result.table.at(0, "ici" + std::to_string(i + 1)), expected, 1e-12 * expected);
  }
}

TEST(IciMap, Wang2016SymmetriesThatFollowFromTheGeometry) {
  // Columns at 180°, 300°, 60°: the mirror y → −y maps column 1 to itself and
  // swaps 2 and 3. It maps R = Rx(α)Ry(β)Rz(γ) to Rx(−α)Ry(β)Rz(−γ) and
  // leaves the diagonal inertias unchanged, so
  //   ICI₁(−α, β) = ICI₁(α, β),  ICI₂(−α, β) = ICI₃(α, β)   (hence ICI₂ = ICI₃ at α = 0).
  // At the level pose the 120° rotation about z permutes the legs: ICI₁ = ICI₂ = ICI₃.
  // A vertical translation changes no direction in the mechanism, only every
  // slider height by the same amount: M (hence ICI) does not depend on z.
  const RobotDescription wang = robot("wang2016");
  ASSERT_EQ(wang.prs3.rotation_chart, RotationChart::kXyz);
  const double tilt = 45 * kPi / 180;
  const IciScan scan{{-tilt, tilt, 19}, {-tilt, tilt, 19}, {1.2, 1.4, 3}};
  const TableResult result = compute_ici_map(wang, scan);
  ASSERT_TRUE(result.failures.empty()) << result.failures[0].reason;
  const CsvTable& t = result.table;
  auto at = [&](int ia, int ib, int iz, int index) {
    return t.rows[(std::size_t(ia) * 19 + ib) * 3 + iz][3 + index];
  };
  double scale = 0;
  for (const std::vector<double>& row : t.rows) scale = std::max({scale, row[3], row[4], row[5]});
  const double tol = 1e-12 * scale;
  for (int ia = 0; ia < 19; ++ia) {
    for (int ib = 0; ib < 19; ++ib) {
      for (int iz = 0; iz < 3; ++iz) {
        EXPECT_NEAR(at(18 - ia, ib, iz, 0), at(ia, ib, iz, 0), tol);
        EXPECT_NEAR(at(18 - ia, ib, iz, 1), at(ia, ib, iz, 2), tol);
        for (int index = 0; index < 3; ++index) EXPECT_NEAR(at(ia, ib, iz, index), at(ia, ib, 0, index), tol);
      }
    }
  }
  EXPECT_NEAR(at(9, 9, 1, 0), at(9, 9, 1, 1), tol);
  EXPECT_NEAR(at(9, 9, 1, 0), at(9, 9, 1, 2), tol);
  // Not a symmetry of this layout: along α, ICI₂ ≠ ICI₃ away from α = 0.
  EXPECT_GT(std::abs(at(14, 9, 0, 1) - at(14, 9, 0, 2)), 1e-3 * scale);
}

}  // namespace
}  // namespace pkm::io
