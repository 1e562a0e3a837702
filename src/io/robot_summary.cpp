/// \file robot_summary.cpp
/// summarize_robot (robot_summary.hpp): home pose, stroke, z range, drive scale, workspace extents.
#include "pkm/io/robot_summary.hpp"

#include <cmath>
#include <limits>

#include "pkm/core/actuator.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"

namespace pkm::io {

RobotSummary summarize_robot(const RobotDescription& robot) {
  RobotSummary s;
  s.name = robot.name;
  s.mechanism = robot.mechanism;
  const bool delta = robot.mechanism == Mechanism::kLinearDelta3;
  const auto& lim = delta ? robot.delta.limits : robot.prs3.limits;
  const auto& act = delta ? robot.delta.actuator : robot.prs3.actuator;
  s.slider_min_m = lim.slider_min_m;
  s.slider_max_m = lim.slider_max_m;
  s.force_max_N = lim.force_max_N;
  s.home_height_m = home_height_m(robot);
  s.home_pose = delta ? Vec3<double>(0, 0, s.home_height_m) : Vec3<double>(s.home_height_m, 0, 0);
  // z over the stroke, level and centred: z = h − s √(l² − (R − r)²) (home_height_m's relation).
  const double shift = 0.5 * (lim.slider_min_m + lim.slider_max_m) - s.home_height_m;
  s.z_min_m = lim.slider_min_m - shift;
  s.z_max_m = lim.slider_max_m - shift;
  s.torque_per_force_m = torque_per_force_m(act);  // Huang 2025 eq. (56)
  s.permille_per_newton = 1000.0 * s.torque_per_force_m / act.rated_torque_Nm;
  s.metres_per_count = metres_per_count(act);
  // The home pose's slider heights, by the library's inverse kinematics (as `pkm ik`).
  CsvTable pose;
  pose.columns = delta ? std::vector<std::string>{"x", "y", "z"} : std::vector<std::string>{"z", "alpha", "beta"};
  pose.rows.push_back({s.home_pose[0], s.home_pose[1], s.home_pose[2]});
  const TableResult ik = compute_ik_table(robot, pose);
  s.home_reachable = ik.failures.empty();
  for (int i = 0; i < 3; ++i)
    s.home_sliders_m[i] = ik.table.rows[0][ik.table.column("h" + std::to_string(i + 1))];
  // The default scan's reachable extents.
  const TableResult map = compute_workspace_map(robot, default_workspace_scan(robot));
  const std::size_t a = map.table.column(delta ? "x" : "alpha"), b = map.table.column(delta ? "y" : "beta"),
                    ok = map.table.column("reachable");
  double lo1 = std::numeric_limits<double>::infinity(), hi1 = -lo1, lo2 = lo1, hi2 = -lo1;
  std::size_t reachable = 0;
  for (const auto& row : map.table.rows) {
    if (row[ok] != 1) continue;
    ++reachable;
    lo1 = std::min(lo1, row[a]);
    hi1 = std::max(hi1, row[a]);
    lo2 = std::min(lo2, row[b]);
    hi2 = std::max(hi2, row[b]);
  }
  s.reachable_fraction = map.table.rows.empty() ? 0.0 : double(reachable) / double(map.table.rows.size());
  if (reachable > 0) {
    s.first_min = lo1;
    s.first_max = hi1;
    s.second_min = lo2;
    s.second_max = hi2;
  }
  return s;
}

}  // namespace pkm::io
