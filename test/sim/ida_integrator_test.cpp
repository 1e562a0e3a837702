// IDA on the GGL DAE against the independent reference trajectories
// (test/data/S1.csv, S2.csv: Huang 2025 eq. (31), (32)), constraint drift and
// energy conservation.
#include "pkm/sim/ida_integrator.hpp"

#include <gtest/gtest.h>

#include <array>
#include <string>
#include <vector>

#include "pkm/prs3/parasitic_motion.hpp"
#include "pkm/sim/plant.hpp"
#include "sim_fixtures.hpp"
#include "test_data.hpp"

namespace pkm::sim {
namespace {

struct Trajectory {
  std::vector<std::vector<double>> columns;  // z, alpha, beta, x, y, gamma, h1, h2, h3
  double max_residual_m{0};
};

const std::vector<std::string> kColumns{"z", "alpha", "beta", "x", "y", "gamma", "h1", "h2", "h3"};

Trajectory run_ida(const prs3::Parameters<double>& p, const Vec3<double>& F, std::size_t samples) {
  IdaIntegrator ida{prs3::Model<double>(p)};
  AppliedLoads<double> loads;
  loads.slider_force_N = F;
  EXPECT_EQ(ida.initialize(0.0, Vec3<double>::Zero(), Vec3<double>::Zero(), loads), SimStatus::kOk);
  Trajectory out;
  out.columns.assign(kColumns.size(), {});
  for (std::size_t k = 0; k < samples; ++k) {
    if (k > 0) {
      EXPECT_EQ(ida.advance(1e-3 * static_cast<double>(k), loads), SimStatus::kOk) << "k = " << k;
    }
    const MechanismState& s = ida.state();
    const double row[9] = {s.q[0], s.q[1], s.q[2], s.x_m, s.y_m, s.gamma_rad, s.h_m[0], s.h_m[1], s.h_m[2]};
    for (std::size_t c = 0; c < kColumns.size(); ++c) out.columns[c].push_back(row[c]);
    out.max_residual_m = std::max(out.max_residual_m, s.constraint_residual_m);
  }
  return out;
}

/// The reference integrates maximal coordinates, so its parasitic (x, y, γ)
/// satisfy the radial-plane property only to its own constraint tolerance.
/// This is that floor: max |ref − closed form of the reference's own (α, β)|.
std::array<double, 3> reference_parasitic_floor(const test::CsvTable& ref, const prs3::Parameters<double>& p) {
  const prs3::Model<double> model(p);
  std::array<double, 3> floor{0, 0, 0};
  for (std::size_t k = 0; k < ref.rows.size(); ++k) {
    const prs3::ParasiticMotion<double> pm =
        prs3::compute_parasitic_motion_closed_form(model, ref.at(k, "alpha"), ref.at(k, "beta"));
    floor[0] = std::max(floor[0], std::abs(pm.x_m - ref.at(k, "x")));
    floor[1] = std::max(floor[1], std::abs(pm.y_m - ref.at(k, "y")));
    floor[2] = std::max(floor[2], std::abs(pm.gamma_rad - ref.at(k, "gamma")));
  }
  return floor;
}

void compare_to_reference(const std::string& file, const prs3::Parameters<double>& p, const Vec3<double>& F) {
  const test::CsvTable ref = test::read_test_csv(file);
  const Trajectory ours = run_ida(p, F, ref.rows.size());
  const std::array<double, 3> floor = reference_parasitic_floor(ref, p);
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    std::vector<double> r;
    double lo = 1e300, hi = -1e300, abs_err = 0;
    for (std::size_t k = 0; k < ref.rows.size(); ++k) {
      ASSERT_NEAR(ref.at(k, "t"), 1e-3 * static_cast<double>(k), 1e-12);
      r.push_back(ref.at(k, kColumns[c]));
      lo = std::min(lo, r.back());
      hi = std::max(hi, r.back());
      abs_err = std::max(abs_err, std::abs(ours.columns[c][k] - r.back()));
    }
    const double e = test::error_over_range(ours.columns[c], r);
    const bool parasitic = c >= 3 && c <= 5;
    const double ref_floor = parasitic ? floor[c - 3] : 0.0;
    if (parasitic && 1e-7 * (hi - lo) < ref_floor) {
      // Below the reference's own precision: (x, y, γ) ∝ α² are ~1e-8 in S2
      // while the reference's plane residual is ~1e-13; agree to that floor.
      EXPECT_LE(abs_err, 1.5 * ref_floor) << file << " column " << kColumns[c];
      std::printf("[ %s ] %-5s error/range = %.3e (abs %.3e; reference self-consistency floor %.3e)\n",
                  file.c_str(), kColumns[c].c_str(), e, abs_err, ref_floor);
    } else {
      EXPECT_LE(e, 1e-7) << file << " column " << kColumns[c];
      std::printf("[ %s ] %-5s error/range = %.3e\n", file.c_str(), kColumns[c].c_str(), e);
    }
  }
  EXPECT_LE(ours.max_residual_m, 1e-10);
  std::printf("[ %s ] max constraint residual = %.3e m\n", file.c_str(), ours.max_residual_m);
}

TEST(IdaIntegrator, ReproducesReferenceS1ZeroGravity) {
  compare_to_reference("S1.csv", test::huang2025_with_gravity(0.0), test::force_eq31(0));
}

TEST(IdaIntegrator, ReproducesReferenceS2Gravity) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  // The reference's Fs (S2.json) is g (m_p/3 + m_b + m_l) to 7 digits.
  EXPECT_NEAR(test::static_share_N(p), 25.57794, 1e-5);
  const Vec3<double> F(25.57794 + 0.003, 25.57794 + 0.005, 25.57794 - 0.002);
  compare_to_reference("S2.csv", p, F);
}

TEST(IdaIntegrator, ConservesEnergyAndClosuresOverTenSecondsWithoutGravity) {
  // g = 0, no force, a start with rates: T must stay constant.
  IdaIntegrator ida{prs3::Model<double>(test::huang2025_with_gravity(0.0))};
  ASSERT_EQ(ida.initialize(0.0, Vec3<double>(0.0, 0.02, -0.01), Vec3<double>(0.002, 0.01, -0.008),
                           AppliedLoads<double>{}),
            SimStatus::kOk);
  const double T0 = ida.state().kinetic_J;
  ASSERT_GT(T0, 1e-5);
  double drift = 0, residual = 0, velocity_residual = 0;
  for (int k = 1; k <= 10000; ++k) {
    ASSERT_EQ(ida.advance(1e-3 * k, AppliedLoads<double>{}), SimStatus::kOk);
    const MechanismState& s = ida.state();
    drift = std::max(drift, std::abs(s.kinetic_J + s.potential_J - T0));
    residual = std::max(residual, s.constraint_residual_m);
    velocity_residual = std::max(velocity_residual, s.velocity_residual_m_s);
  }
  // The motion is non-trivial: the platform tilted by ~0.1 rad.
  EXPECT_GT(std::abs(ida.state().q[1] - 0.02), 0.05);
  EXPECT_LE(drift / T0, 1e-8);
  EXPECT_LE(residual, 1e-10);
  EXPECT_LE(velocity_residual, 1e-10);
  std::printf("[ energy g=0 10 s ] relative drift %.3e, max |Phi| %.3e m, max |Phi_s v| %.3e m/s\n",
              drift / T0, residual, velocity_residual);
}

TEST(IdaIntegrator, EnergyMinusWorkIsConservedWithGravityAndConstantForces) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  IdaIntegrator ida{prs3::Model<double>(p)};
  AppliedLoads<double> loads;
  loads.slider_force_N = test::force_eq32(p) + Vec3<double>(0.3, -0.2, 0.1);
  ASSERT_EQ(ida.initialize(0.0, Vec3<double>::Zero(), Vec3<double>(0.001, 0.02, 0.01), loads), SimStatus::kOk);
  const MechanismState s0 = ida.state();
  const double E0 = s0.kinetic_J + s0.potential_J;
  double drift = 0, T_max = 0;
  for (int k = 1; k <= 2000; ++k) {
    ASSERT_EQ(ida.advance(1e-3 * k, loads), SimStatus::kOk);
    const MechanismState& s = ida.state();
    const double W = loads.slider_force_N.dot(s.h_m - s0.h_m);
    drift = std::max(drift, std::abs(s.kinetic_J + s.potential_J - W - E0));
    T_max = std::max(T_max, s.kinetic_J);
  }
  EXPECT_LE(drift / T_max, 1e-8);
  std::printf("[ energy g=9.81 2 s ] drift/T_max %.3e\n", drift / T_max);
}

/// q after 1 s of the paper-000 eq. (33) forces held for 1 ms each (a 1 kHz
/// zero-order hold), from a moving start.
Vec3<double> held_eq33_run(const PlantOptions& o, IdaStats* stats = nullptr) {
  const prs3::Parameters<double> p = test::huang2025_with_gravity(9.81);
  Plant plant(p, o);
  EXPECT_EQ(plant.reset(Vec3<double>(0.01, 0.02, -0.01), Vec3<double>(0.0, 0.05, 0.02)), SimStatus::kOk);
  SensorReadings r;
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(plant.step(test::force_eq33(p, 1e-3 * k), 1e-3, r), SimStatus::kOk);
  if (stats != nullptr) *stats = plant.ida_stats();
  return plant.state().q;
}

// The speed options change how IDA gets there, not where: each against an
// independent reference (RK4 on the minimal coordinates, 64 substeps per
// period: it integrates a held force exactly to its 1e-12 level here).
TEST(IdaIntegrator, SpeedOptionsKeepTheHeldForceSolution) {
  PlantOptions reference;
  reference.method = Method::kOde;
  reference.ode.substeps = 64;
  const Vec3<double> q_ref = held_eq33_run(reference);

  PlantOptions dense;  // SUNDIALS' dense LU instead of the fixed-size one
  dense.ida.linear_solver = IdaLinearSolver::kSundialsDense;
  const Vec3<double> q_dense = held_eq33_run(dense);

  PlantOptions exact;  // defaults: a fresh Jacobian for every iteration matrix
  IdaStats exact_stats;
  const Vec3<double> q_exact = held_eq33_run(exact, &exact_stats);

  PlantOptions reuse;  // Jacobian re-use only
  reuse.ida.jacobian_reuse_distance = held_command_options().jacobian_reuse_distance;
  IdaStats reuse_stats;
  const Vec3<double> q_reuse = held_eq33_run(reuse, &reuse_stats);

  PlantOptions held;  // + a consistent restart at every command (the control loop's plant)
  held.ida = held_command_options();
  IdaStats held_stats;
  const Vec3<double> q_held = held_eq33_run(held, &held_stats);

  // Issue bound (IDA vs the minimal-coordinate ODE ≤ 1e-7), at rtol 1e-10.
  for (const Vec3<double>* q : {&q_dense, &q_exact, &q_reuse, &q_held}) {
    EXPECT_LT((*q - q_ref).cwiseAbs().maxCoeff(), 1e-7);
  }
  const double err = (q_exact - q_ref).cwiseAbs().maxCoeff();
  // The two LUs differ in rounding only, re-used Jacobians in the Newton
  // path (and so in IDA's step choices): both land well inside the error
  // they share.
  EXPECT_LT((q_dense - q_exact).cwiseAbs().maxCoeff(), 0.1 * err);
  EXPECT_LT((q_reuse - q_exact).cwiseAbs().maxCoeff(), 0.1 * err);
  // And they save work: most iteration matrices re-assembled, not re-evaluated;
  // restarts take fewer steps than IDA's error control across every jump.
  EXPECT_EQ(exact_stats.jacobian_reassemblies, 0);
  EXPECT_GT(reuse_stats.jacobian_reassemblies, 0.9 * reuse_stats.jacobian_evaluations);
  EXPECT_EQ(held_stats.restarts, 1000);  // every command differs from the one held before (reset holds 0)
  EXPECT_LT(held_stats.steps, reuse_stats.steps);
  std::printf("[ held eq33 1 s ] |q - ref|: dense %.2e, exact %.2e, reuse %.2e, held %.2e; steps %ld / %ld / %ld; "
              "Jacobians evaluated %ld / %ld / %ld\n",
              (q_dense - q_ref).cwiseAbs().maxCoeff(), err, (q_reuse - q_ref).cwiseAbs().maxCoeff(),
              (q_held - q_ref).cwiseAbs().maxCoeff(), exact_stats.steps, reuse_stats.steps, held_stats.steps,
              exact_stats.jacobian_evaluations - exact_stats.jacobian_reassemblies,
              reuse_stats.jacobian_evaluations - reuse_stats.jacobian_reassemblies,
              held_stats.jacobian_evaluations - held_stats.jacobian_reassemblies);
}

TEST(IdaIntegrator, ReportsErrorsAsStatus) {
  IdaIntegrator ida{prs3::Model<double>(test::huang2025_reference_parameters())};
  EXPECT_EQ(ida.advance(1e-3, AppliedLoads<double>{}), SimStatus::kNotInitialized);
  EXPECT_EQ(ida.initialize(0.0, Vec3<double>(0.0, std::nan(""), 0.0), Vec3<double>::Zero(), AppliedLoads<double>{}),
            SimStatus::kInvalidArgument);
  ASSERT_EQ(ida.initialize(0.0, Vec3<double>::Zero(), Vec3<double>::Zero(), AppliedLoads<double>{}), SimStatus::kOk);
  AppliedLoads<double> bad;
  bad.slider_force_N[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ida.advance(1e-3, bad), SimStatus::kInvalidArgument);
  EXPECT_EQ(ida.advance(0.0, AppliedLoads<double>{}), SimStatus::kInvalidArgument);
  EXPECT_EQ(ida.advance(1e-3, AppliedLoads<double>{}), SimStatus::kOk);
  // Rods shorter than R − r: no pose is reachable, the start is rejected.
  prs3::Parameters<double> p = test::huang2025_reference_parameters();
  p.rod_length_m = 0.155;
  IdaIntegrator short_rods{prs3::Model<double>(p)};
  EXPECT_EQ(short_rods.initialize(0.0, Vec3<double>::Zero(), Vec3<double>::Zero(), AppliedLoads<double>{}),
            SimStatus::kInconsistentStart);
}

TEST(IdaIntegrator, SliderEndStopIsReportedAsAnEvent) {
  prs3::Parameters<double> p = test::huang2025_with_gravity(0.0);
  p.limits.slider_min_m = 0.0;
  p.limits.slider_max_m = 0.2537715508089904 + 1e-4;  // 0.1 mm above the home height
  // The event alone: with the compliant end stops (end_stop.hpp) the 1 N push
  // would bounce the slider back inside; tested in end_stop_test.cpp.
  IdaOptions options;
  options.end_stops.enabled = false;
  IdaIntegrator ida{prs3::Model<double>(p), options};
  AppliedLoads<double> loads;
  loads.slider_force_N << 1.0, 1.3, 0.8;  // the platform rises, slider 2 first
  ASSERT_EQ(ida.initialize(0.0, Vec3<double>::Zero(), Vec3<double>::Zero(), loads), SimStatus::kOk);
  int first_event = -1;
  for (int k = 1; k <= 200; ++k) {
    const SimStatus st = ida.advance(1e-3 * k, loads);
    ASSERT_TRUE(is_usable(st)) << to_string(st) << " at k = " << k << " flag " << ida.stats().last_flag << ": " << ida.last_error_message();
    if (st == SimStatus::kSliderEndStop) {
      first_event = k;
      break;
    }
  }
  ASSERT_GT(first_event, 0);
  // It fires in the period where h crosses the limit, not before.
  EXPECT_GE(ida.state().h_m.maxCoeff(), p.limits.slider_max_m);
  EXPECT_EQ(ida.stats().root_events, 1);  // slider 2 only, so far
  // The crossing time lies inside the period that reported it.
  EXPECT_GT(ida.last_event_time(), 1e-3 * (first_event - 1));
  EXPECT_LE(ida.last_event_time(), 1e-3 * first_event);
  // Beyond the stop every following period reports it; integration goes on.
  for (int k = first_event + 1; k <= first_event + 20; ++k) {
    EXPECT_EQ(ida.advance(1e-3 * k, loads), SimStatus::kSliderEndStop);
  }
  // Each stop is located once; the other two sliders reach theirs later.
  EXPECT_GE(ida.stats().root_events, 1);
  EXPECT_LE(ida.stats().root_events, 3);
}

}  // namespace
}  // namespace pkm::sim
