/// \file kinematics_table.cpp
/// Row-by-row kinematics and the workspace scan (see kinematics_table.hpp).

#include "pkm/io/kinematics_table.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "pkm/delta/forward_kinematics.hpp"
#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/delta/workspace.hpp"
#include "pkm/prs3.hpp"

namespace pkm::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Appends `names` to `table` (or finds them) and returns their indices.
std::vector<std::size_t> add_columns(CsvTable& table, const std::vector<std::string>& names) {
  std::vector<std::size_t> indices;
  indices.reserve(names.size());
  for (const std::string& name : names) indices.push_back(table.add_column(name, kNaN));
  return indices;
}

void set_nan(std::vector<double>& row, const std::vector<std::size_t>& indices) {
  for (const std::size_t c : indices) row[c] = kNaN;
}

Vec3<double> row_vector(const std::vector<double>& row, const std::vector<std::size_t>& in) {
  return Vec3<double>(row[in[0]], row[in[1]], row[in[2]]);
}

void require_known(const RobotDescription& robot) {
  if (robot.mechanism != Mechanism::kPrs3 && robot.mechanism != Mechanism::kLinearDelta3) {
    throw std::invalid_argument(robot.source_path + ": unknown mechanism");
  }
}

}  // namespace

std::vector<std::string> ik_input_columns(Mechanism mechanism) {
  if (mechanism == Mechanism::kLinearDelta3) return {"x", "y", "z"};
  return {"z", "alpha", "beta"};
}

std::vector<std::string> fk_input_columns(Mechanism /*mechanism*/) { return {"h1", "h2", "h3"}; }

TableResult compute_ik_table(const RobotDescription& robot, const CsvTable& poses) {
  require_known(robot);
  const std::vector<std::size_t> in = poses.columns_of(ik_input_columns(robot.mechanism));
  TableResult result;
  result.table = poses;
  CsvTable& out = result.table;

  if (robot.mechanism == Mechanism::kPrs3) {
    const std::vector<std::size_t> c = add_columns(
        out, {"x", "y", "gamma", "h1", "h2", "h3", "theta1", "theta2", "theta3"});
    const std::size_t reachable_column = out.add_column("reachable", 0);
    const prs3::Model<double> model(robot.prs3);
    prs3::Configuration<double> config;
    prs3::VelocityKinematics<double> vel;
    for (std::size_t k = 0; k < out.rows.size(); ++k) {
      std::vector<double>& row = out.rows[k];
      const prs3::WorkspaceCheck check = prs3::check_pose(model, row_vector(row, in), config, vel);
      row[reachable_column] = check.reachable() ? 1 : 0;
      if (!check.reachable()) {
        set_nan(row, c);
        result.failures.push_back({k + 1, prs3::describe(check)});
        continue;
      }
      const Vec3<double> theta = prs3::compute_rod_angles(model, config);
      const double values[9] = {config.x_m,    config.y_m,    config.gamma_rad,
                                config.h_m[0], config.h_m[1], config.h_m[2],
                                theta[0],      theta[1],      theta[2]};
      for (int j = 0; j < 9; ++j) row[c[j]] = values[j];
    }
  } else {
    const std::vector<std::size_t> c =
        add_columns(out, {"h1", "h2", "h3", "theta1", "theta2", "theta3"});
    const std::size_t reachable_column = out.add_column("reachable", 0);
    const delta::Model<double> model(robot.delta);
    delta::Configuration<double> config;
    delta::VelocityKinematics<double> vel;
    for (std::size_t k = 0; k < out.rows.size(); ++k) {
      std::vector<double>& row = out.rows[k];
      const delta::WorkspaceCheck check =
          delta::check_position(model, row_vector(row, in), config, vel);
      row[reachable_column] = check.reachable() ? 1 : 0;
      if (!check.reachable()) {
        set_nan(row, c);
        result.failures.push_back({k + 1, delta::describe(check)});
        continue;
      }
      for (int j = 0; j < 3; ++j) {
        row[c[j]] = config.h_m[j];
        row[c[3 + j]] = config.leg_angle_rad[j];
      }
    }
  }
  return result;
}

TableResult compute_fk_table(const RobotDescription& robot, const CsvTable& sliders,
                             const FkTableOptions& options) {
  require_known(robot);
  if (options.guess && robot.mechanism != Mechanism::kPrs3) {
    throw std::invalid_argument(robot.source_path +
                                ": a linear_delta3's forward kinematics is closed form: it takes no guess");
  }
  if (options.guess && !options.guess->allFinite()) {
    throw std::invalid_argument("forward kinematics guess: z, alpha, beta must be finite");
  }
  const std::vector<std::size_t> in = sliders.columns_of(fk_input_columns(robot.mechanism));
  TableResult result;
  result.table = sliders;
  CsvTable& out = result.table;

  if (robot.mechanism == Mechanism::kPrs3) {
    const std::vector<std::size_t> c =
        add_columns(out, {"z", "alpha", "beta", "x", "y", "gamma"});
    const std::size_t iterations_column = out.add_column("iterations", kNaN);
    const std::size_t reachable_column = out.add_column("reachable", 0);
    const prs3::Model<double> model(robot.prs3);
    prs3::Configuration<double> config;
    prs3::VelocityKinematics<double> vel;
    Mat3<double> J_h_q;
    bool warm = false;
    Vec3<double> q_previous = Vec3<double>::Zero();
    for (std::size_t k = 0; k < out.rows.size(); ++k) {
      std::vector<double>& row = out.rows[k];
      const Vec3<double> h = row_vector(row, in);
      const Vec3<double> guess = warm          ? q_previous
                                 : options.guess ? *options.guess
                                                 : prs3::forward_kinematics_cold_start(model, h);
      const prs3::ForwardKinematicsReport report =
          prs3::compute_forward_kinematics(model, h, guess, config, J_h_q);
      row[iterations_column] = report.iterations;
      std::string failure;
      if (report.status != KinematicsStatus::kOk) {
        failure = std::string(to_string(report.status)) +
                  detail::format_pair(" (residual %.3g m after %.0f iterations)", report.residual_m,
                         double(report.iterations));
      } else if (!report.platform_upright) {
        failure = "platform upside down (the other assembly mode)";
      } else {
        // The solved pose must also respect the limits, as for ik.
        const Vec3<double> q = config.q;
        const prs3::WorkspaceCheck check = prs3::check_pose(model, q, config, vel);
        if (!check.reachable()) failure = prs3::describe(check);
      }
      if (!failure.empty()) {
        row[reachable_column] = 0;
        set_nan(row, c);
        result.failures.push_back({k + 1, failure});
        warm = false;
        continue;
      }
      row[reachable_column] = 1;
      const double values[6] = {config.q[0], config.q[1], config.q[2],
                                config.x_m,  config.y_m,  config.gamma_rad};
      for (int j = 0; j < 6; ++j) row[c[j]] = values[j];
      q_previous = config.q;
      warm = true;
    }
  } else {
    const std::vector<std::size_t> c =
        add_columns(out, {"x", "y", "z", "theta1", "theta2", "theta3"});
    const std::size_t reachable_column = out.add_column("reachable", 0);
    const delta::Model<double> model(robot.delta);
    delta::Configuration<double> config;
    delta::VelocityKinematics<double> vel;
    for (std::size_t k = 0; k < out.rows.size(); ++k) {
      std::vector<double>& row = out.rows[k];
      const delta::ForwardKinematicsReport report =
          delta::compute_forward_kinematics(model, row_vector(row, in), config);
      std::string failure;
      if (report.status == KinematicsStatus::kActuationSingular && !report.on_configured_branch) {
        failure = "no solution on the configured slider branch (a leg would pass through horizontal)";
      } else if (report.status != KinematicsStatus::kOk) {
        failure = std::string(to_string(report.status));
      } else {
        // The solved position must also respect the limits, as for ik.
        const Vec3<double> p_WP = config.p_WP;
        const delta::WorkspaceCheck check = delta::check_position(model, p_WP, config, vel);
        if (!check.reachable()) failure = delta::describe(check);
      }
      if (!failure.empty()) {
        row[reachable_column] = 0;
        set_nan(row, c);
        result.failures.push_back({k + 1, failure});
        continue;
      }
      row[reachable_column] = 1;
      for (int j = 0; j < 3; ++j) {
        row[c[j]] = config.p_WP[j];
        row[c[3 + j]] = config.leg_angle_rad[j];
      }
    }
  }
  return result;
}

std::string reachability_name(Mechanism mechanism, int code) {
  if (mechanism == Mechanism::kLinearDelta3) {
    return std::string(delta::to_string(static_cast<delta::Reachability>(code)));
  }
  return std::string(prs3::to_string(static_cast<prs3::Reachability>(code)));
}

double home_height_m(const RobotDescription& robot) {
  const bool delta_robot = robot.mechanism == Mechanism::kLinearDelta3;
  const prs3::Limits<double>& lim = delta_robot ? robot.delta.limits : robot.prs3.limits;
  if (!std::isfinite(lim.slider_min_m) || !std::isfinite(lim.slider_max_m)) return 0.0;
  const double h_mid = 0.5 * (lim.slider_min_m + lim.slider_max_m);
  // Level, centred platform: every rod spans the horizontal distance R − r,
  // so hᵢ = z + s √(l² − (R − r)²) (Huang 2025 eq. (9), Minh 2020 eq. (4)).
  const double R = delta_robot ? robot.delta.base_radius_m : robot.prs3.base_radius_m;
  const double r = delta_robot ? robot.delta.platform_radius_m : robot.prs3.platform_radius_m;
  const double l = delta_robot ? robot.delta.rod_length_m : robot.prs3.rod_length_m;
  const prs3::SliderBranch branch =
      delta_robot ? robot.delta.slider_branch : robot.prs3.slider_branch;
  const double s = branch == prs3::SliderBranch::kAbove ? 1.0 : -1.0;
  const double horizontal = R - r;
  const double vertical = std::sqrt(std::max(0.0, l * l - horizontal * horizontal));
  return h_mid - s * vertical;
}

WorkspaceScan default_workspace_scan(const RobotDescription& robot) {
  WorkspaceScan scan;
  scan.z_m = home_height_m(robot);
  if (robot.mechanism == Mechanism::kLinearDelta3) {
    const double l = robot.delta.rod_length_m;
    scan.first = {-l / 2, l / 2, 91};
    scan.second = {-l / 2, l / 2, 91};
  } else {
    const double tilt = std::numbers::pi / 4;
    scan.first = {-tilt, tilt, 91};
    scan.second = {-tilt, tilt, 91};
  }
  return scan;
}

TableResult compute_workspace_map(const RobotDescription& robot, const WorkspaceScan& scan,
                                  const ProgressCallback& progress) {
  require_known(robot);
  for (const GridAxis* axis : {&scan.first, &scan.second}) {
    if (axis->count < 1 || !std::isfinite(axis->start) || !std::isfinite(axis->stop)) {
      throw std::invalid_argument("workspace grid axis needs a count >= 1 and finite bounds (got " +
                                  detail::format_pair("%g:%g:", axis->start, axis->stop) +
                                  std::to_string(axis->count) + ")");
    }
  }
  if (!std::isfinite(scan.z_m)) throw std::invalid_argument("workspace height z is not finite");
  const bool delta_robot = robot.mechanism == Mechanism::kLinearDelta3;
  TableResult result;
  CsvTable& out = result.table;
  out.source = robot.source_path;
  if (delta_robot) {
    out.columns = {"z", "x", "y", "reachable", "reason", "rcond", "h1", "h2", "h3"};
  } else {
    out.columns = {"z", "alpha", "beta", "reachable", "reason", "rcond", "h1", "h2", "h3"};
  }
  const std::size_t total =
      static_cast<std::size_t>(scan.first.count) * static_cast<std::size_t>(scan.second.count);
  out.rows.reserve(total);

  const prs3::Model<double> prs3_model(robot.prs3);
  prs3::Configuration<double> prs3_config;
  prs3::VelocityKinematics<double> vel;
  const delta::Model<double> delta_model(robot.delta);
  delta::Configuration<double> delta_config;
  delta::VelocityKinematics<double> delta_vel;
  for (int i = 0; i < scan.first.count; ++i) {
    for (int j = 0; j < scan.second.count; ++j) {
      const double a = scan.first.value(i);
      const double b = scan.second.value(j);
      bool ok = false;
      bool has_rcond = false;
      int reason = 0;
      double rcond = kNaN;
      Vec3<double> h;
      if (delta_robot) {
        const delta::WorkspaceCheck check =
            delta::check_position(delta_model, Vec3<double>(a, b, scan.z_m), delta_config, delta_vel);
        ok = check.reachable();
        has_rcond = ok || check.reason == delta::Reachability::kIllConditioned;
        reason = static_cast<int>(check.reason);
        rcond = check.jacobian_rcond;
        h = delta_config.h_m;
      } else {
        const prs3::WorkspaceCheck check =
            prs3::check_pose(prs3_model, Vec3<double>(scan.z_m, a, b), prs3_config, vel);
        ok = check.reachable();
        has_rcond = ok || check.reason == prs3::Reachability::kIllConditioned;
        reason = static_cast<int>(check.reason);
        rcond = check.jacobian_rcond;
        h = prs3_config.h_m;
      }
      out.rows.push_back({scan.z_m, a, b, ok ? 1.0 : 0.0, double(reason), has_rcond ? rcond : kNaN,
                          ok ? h[0] : kNaN, ok ? h[1] : kNaN, ok ? h[2] : kNaN});
    }
    if (progress) progress(out.rows.size(), total);
  }
  return result;
}

}  // namespace pkm::io
