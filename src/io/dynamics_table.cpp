/// \file dynamics_table.cpp
/// Row-by-row inverse dynamics, the inertia-coupling map and the analytic
/// reproduction trajectories (see dynamics_table.hpp).

#include "pkm/io/dynamics_table.hpp"

#include "pkm/control/trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "pkm/prs3.hpp"

namespace pkm::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = std::numbers::pi;

std::string format(const char* pattern, double a, double b) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, pattern, a, b);
  return buffer;
}

void require_prs3(const RobotDescription& robot, const char* what) {
  if (robot.mechanism != Mechanism::kPrs3) {
    throw std::invalid_argument(robot.source_path + ": " + what +
                                " needs a prs3 robot (the dynamics are 3-PRS only)");
  }
}

/// Column names `prefix1, prefix2, prefix3`.
void add_triplet(std::vector<std::string>& names, const char* prefix) {
  for (int i = 1; i <= 3; ++i) names.push_back(prefix + std::to_string(i));
}

void check_axis(const GridAxis& axis, const char* name) {
  if (axis.count < 1 || !std::isfinite(axis.start) || !std::isfinite(axis.stop)) {
    throw std::invalid_argument(std::string("ici grid axis ") + name +
                                " needs a count >= 1 and finite bounds (got " +
                                format("%g:%g:", axis.start, axis.stop) + std::to_string(axis.count) + ")");
  }
}

}  // namespace

std::vector<std::string> inverse_dynamics_input_columns() {
  return {"z", "alpha", "beta", "dz", "dalpha", "dbeta", "ddz", "ddalpha", "ddbeta"};
}

std::vector<std::string> inverse_dynamics_output_columns() {
  std::vector<std::string> names;
  for (const char* prefix : {"F", "tau", "P", "R", "S", "MP", "MR", "fricP", "fricR", "fricS"}) {
    add_triplet(names, prefix);
  }
  names.emplace_back("friction_iterations");
  names.emplace_back("friction_converged");
  return names;
}

RobotDescription apply_dynamics_options(const RobotDescription& robot,
                                        const InverseDynamicsOptions& options) {
  require_prs3(robot, "inverse dynamics");
  RobotDescription out = robot;
  if (options.payload_mass_kg) {
    const double m = *options.payload_mass_kg;
    if (!std::isfinite(m) || m < 0) {
      throw std::invalid_argument("payload mass must be finite and >= 0 kg (got " +
                                  format("%g", m, 0) + ")");
    }
    out.prs3.payload.mass_kg = m;
  }
  if (!options.friction) out.prs3.friction = prs3::FrictionParameters<double>{};
  if (options.max_iterations < 1 || !(options.tolerance_N > 0)) {
    throw std::invalid_argument("friction iteration needs max_iterations >= 1 and tolerance > 0");
  }
  return out;
}

TableResult compute_inverse_dynamics_table(const RobotDescription& robot, const CsvTable& trajectory,
                                           const InverseDynamicsOptions& options) {
  const RobotDescription dyn_robot = apply_dynamics_options(robot, options);
  const std::vector<std::size_t> in = trajectory.columns_of(inverse_dynamics_input_columns());
  TableResult result;
  result.table = trajectory;
  CsvTable& out = result.table;
  std::vector<std::size_t> c;
  for (const std::string& name : inverse_dynamics_output_columns()) c.push_back(out.add_column(name, kNaN));
  const std::size_t reachable_column = out.add_column("reachable", 0);

  const prs3::Model<double> model(dyn_robot.prs3);
  prs3::Configuration<double> config;
  prs3::VelocityKinematics<double> vel;
  prs3::DynamicsData<double> data;
  prs3::JointReactions<double> jr;
  prs3::ReactionOptions reaction_options;
  reaction_options.friction = options.friction;
  reaction_options.max_iterations = options.max_iterations;
  reaction_options.tolerance_N = options.tolerance_N;
  const prs3::PlatformWrench<double> no_wrench{};

  for (std::size_t k = 0; k < out.rows.size(); ++k) {
    std::vector<double>& row = out.rows[k];
    const Vec3<double> q(row[in[0]], row[in[1]], row[in[2]]);
    const Vec3<double> qd(row[in[3]], row[in[4]], row[in[5]]);
    const Vec3<double> qdd(row[in[6]], row[in[7]], row[in[8]]);
    std::string failure;
    const prs3::WorkspaceCheck check = prs3::check_pose(model, q, config, vel);
    if (!check.reachable()) {
      failure = prs3::describe(check);
    } else if (!qd.allFinite() || !qdd.allFinite()) {
      failure = "non-finite rate or acceleration";
    } else {
      const KinematicsStatus status =
          prs3::compute_joint_reactions(model, q, qd, qdd, no_wrench, reaction_options, data, jr);
      if (status != KinematicsStatus::kOk) {
        failure = std::string(to_string(status));
      } else {
        // Finite but extreme inputs (ddz = 1e160 … 1e308, a 1e308 kg platform)
        // overflow: a failed row, never a non-finite value marked reachable
        // (issue #18, defect 9). Every value the row gets is checked.
        bool finite = jr.F_N.allFinite();
        for (int i = 0; i < 3 && finite; ++i) {
          finite = jr.f_P_W[i].allFinite() && jr.f_R_W[i].allFinite() && jr.f_S_W[i].allFinite() &&
                   jr.m_P_W[i].allFinite() && jr.m_R_W[i].allFinite() && std::isfinite(jr.friction_P_N[i]) &&
                   std::isfinite(jr.friction_R_Nm[i]) && jr.friction_S_W[i].allFinite() &&
                   std::isfinite(jr.f_P_W[i].norm()) && std::isfinite(jr.f_R_W[i].norm()) &&
                   std::isfinite(jr.f_S_W[i].norm()) && std::isfinite(jr.m_P_W[i].norm()) &&
                   std::isfinite(jr.m_R_W[i].norm()) && std::isfinite(jr.friction_S_W[i].norm());
        }
        if (!finite) failure = "the dynamics overflow (a non-finite force, reaction or moment)";
      }
    }
    row[reachable_column] = failure.empty() ? 1 : 0;
    if (!failure.empty()) {
      for (const std::size_t column : c) row[column] = kNaN;
      result.failures.push_back({k + 1, failure});
      continue;
    }
    std::size_t j = 0;
    auto put3 = [&](auto value_of_leg) {
      for (int i = 0; i < 3; ++i) row[c[j++]] = value_of_leg(i);
    };
    put3([&](int i) { return jr.F_N[i]; });
    // Huang 2025 eq. (56): τ = F P / (2π η).
    put3([&](int i) { return prs3::motor_torque_from_force(model, jr.F_N[i]); });
    put3([&](int i) { return jr.f_P_W[i].norm(); });
    put3([&](int i) { return jr.f_R_W[i].norm(); });
    put3([&](int i) { return jr.f_S_W[i].norm(); });
    put3([&](int i) { return jr.m_P_W[i].norm(); });
    put3([&](int i) { return jr.m_R_W[i].norm(); });
    put3([&](int i) { return jr.friction_P_N[i]; });
    put3([&](int i) { return jr.friction_R_Nm[i]; });
    put3([&](int i) { return jr.friction_S_W[i].norm(); });
    row[c[j++]] = jr.iterations;
    row[c[j++]] = jr.converged ? 1 : 0;
  }
  return result;
}

TrajectoryKind parse_trajectory_kind(const std::string& name) {
  if (name == "chen2021") return TrajectoryKind::kChen2021;
  if (name == "id1") return TrajectoryKind::kId1;
  throw std::invalid_argument("unknown trajectory kind '" + name + "' (known: chen2021, id1)");
}

CsvTable generate_trajectory(TrajectoryKind kind, double duration_s, double rate_hz) {
  if (!std::isfinite(duration_s) || duration_s < 0) {
    throw std::invalid_argument("trajectory duration must be finite and >= 0 s (got " +
                                format("%g", duration_s, 0) + ")");
  }
  if (!std::isfinite(rate_hz) || rate_hz <= 0) {
    throw std::invalid_argument("trajectory rate must be finite and > 0 Hz (got " +
                                format("%g", rate_hz, 0) + ")");
  }
  const double samples = std::round(duration_s * rate_hz);
  if (samples > 1e7) throw std::invalid_argument("trajectory would have more than 10^7 rows");
  const long n = static_cast<long>(samples);

  CsvTable table;
  table.source = kind == TrajectoryKind::kChen2021 ? "chen2021 trajectory" : "id1 trajectory";
  table.columns = {"t"};
  for (const std::string& name : inverse_dynamics_input_columns()) table.columns.push_back(name);
  table.rows.reserve(static_cast<std::size_t>(n) + 1);
  const double w = 0.4 * kPi;
  for (long k = 0; k <= n; ++k) {
    const double t = double(k) / rate_hz;
    const double s = std::sin(w * t), co = std::cos(w * t);
    double z = 0, zd = 0, zdd = 0, a, ad, add, b, bd, bdd;
    if (kind == TrajectoryKind::kChen2021) {
      // Chen 2021 eq. (1), the one definition in control/trajectory.hpp.
      const control::TrajectorySample c = control::Chen2021Cone{}.sample(t);
      a = c.q[1], ad = c.qd[1], add = c.qdd[1];
      b = c.q[2], bd = c.qd[2], bdd = c.qdd[2];
    } else {
      // test/data/ID1.json: z = 0.02 sin(πt), α = 0.1 sin(0.4πt), β = 0.1 cos(0.4πt) − 0.1.
      z = 0.02 * std::sin(kPi * t), zd = 0.02 * kPi * std::cos(kPi * t),
      zdd = -0.02 * kPi * kPi * std::sin(kPi * t);
      a = 0.1 * s, ad = 0.1 * w * co, add = -0.1 * w * w * s;
      b = 0.1 * co - 0.1, bd = -0.1 * w * s, bdd = -0.1 * w * w * co;
    }
    table.rows.push_back({t, z, a, b, zd, ad, bd, zdd, add, bdd});
  }
  return table;
}

TableResult compute_ici_map(const RobotDescription& robot, const IciScan& scan,
                            const ProgressCallback& progress) {
  require_prs3(robot, "the inertia coupling index");
  check_axis(scan.alpha, "alpha");
  check_axis(scan.beta, "beta");
  check_axis(scan.z, "z");
  TableResult result;
  CsvTable& out = result.table;
  out.source = robot.source_path;
  out.columns = {"alpha", "beta", "z", "ici1", "ici2", "ici3", "reachable"};
  const std::size_t total = std::size_t(scan.alpha.count) * std::size_t(scan.beta.count) *
                            std::size_t(scan.z.count);
  out.rows.reserve(total);

  const prs3::Model<double> model(robot.prs3);
  prs3::Configuration<double> config;
  prs3::VelocityKinematics<double> vel;
  prs3::DynamicsData<double> data;
  const Vec3<double> at_rest = Vec3<double>::Zero();
  for (int ia = 0; ia < scan.alpha.count; ++ia) {
    for (int ib = 0; ib < scan.beta.count; ++ib) {
      for (int iz = 0; iz < scan.z.count; ++iz) {
        const double a = scan.alpha.value(ia), b = scan.beta.value(ib), z = scan.z.value(iz);
        const Vec3<double> q(z, a, b);
        const prs3::WorkspaceCheck check = prs3::check_pose(model, q, config, vel);
        std::string failure;
        if (!check.reachable()) {
          failure = prs3::describe(check);
        } else {
          const KinematicsStatus status = prs3::compute_dynamics_terms(model, q, at_rest, data);
          if (status != KinematicsStatus::kOk) failure = std::string(to_string(status));
        }
        if (!failure.empty()) {
          out.rows.push_back({a, b, z, kNaN, kNaN, kNaN, 0.0});
          result.failures.push_back({out.rows.size(), failure});
          continue;
        }
        // Wang 2016 eq. (25) M_I = (P/2π) M_h and eq. (27) ICIᵢ = Σ_{k≠i} |M_I[i,k]|.
        const Vec3<double> ici = prs3::inertia_coupling_index(prs3::motor_side_inertia(model, data));
        out.rows.push_back({a, b, z, ici[0], ici[1], ici[2], 1.0});
      }
    }
    if (progress) progress(out.rows.size(), total);
  }
  return result;
}

}  // namespace pkm::io
