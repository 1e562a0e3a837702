#pragma once
/// \file robot_summary.hpp
/// What a user asks of a robot file before using it (`pkm info --robot R`,
/// docs/robot-format.md): its home pose, the stroke and the platform heights
/// it allows, the drive scale (slider force ⇄ motor torque ⇄ ‰ of rated), and
/// how far the platform tilts (3-PRS) or reaches (delta) at the home height.
/// Setup-time (allocates); from the library's own functions only.

#include <string>

#include "pkm/core/types.hpp"
#include "pkm/io/robot_file.hpp"

namespace pkm::io {

struct RobotSummary {
  std::string name;
  Mechanism mechanism{Mechanism::kPrs3};
  double slider_min_m{0}, slider_max_m{0};  ///< the stroke
  double home_height_m{0};                  ///< z, level and centred, sliders at mid-stroke (home_height_m)
  Vec3<double> home_pose{Vec3<double>::Zero()};  ///< (z, α, β) or (x, y, z)
  Vec3<double> home_sliders_m{Vec3<double>::Zero()};  ///< h at the home pose (inverse kinematics)
  /// Platform heights over the stroke with the platform level and centred:
  /// h = z + s √(l² − (R − r)²) (Huang 2025 eq. (9), Minh 2020 eq. (4)), so z
  /// spans the stroke shifted by the rod's vertical span.
  double z_min_m{0}, z_max_m{0};
  double torque_per_force_m{0};    ///< τ/F = P / (2π η), Huang 2025 eq. (56)
  double permille_per_newton{0};   ///< ‰ of rated torque per N of slider force (CiA 402 0x6071)
  double metres_per_count{0};      ///< encoder resolution on the slider
  double force_max_N{0};           ///< the robot file's limit (may be infinite)
  /// The default workspace scan at home_height_m (io::default_workspace_scan):
  /// the extents of its reachable cells and their share of the grid.
  double first_min{0}, first_max{0}, second_min{0}, second_max{0};  ///< α, β [rad] or x, y [m]
  double reachable_fraction{0};
  bool home_reachable{false};
};

/// The summary of `robot`. Throws std::invalid_argument only for a robot the
/// loaders would not have returned.
RobotSummary summarize_robot(const RobotDescription& robot);

}  // namespace pkm::io
