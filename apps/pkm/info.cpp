/// \file info.cpp
/// `pkm info --robot R`: what a robot file allows before using it — home pose,
/// stroke, usable platform heights, drive scale, workspace extents
/// (io::summarize_robot).

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "pkm/io/robot_summary.hpp"

namespace pkm::app {
namespace {

struct InfoArgs {
  std::string robot;
};

int run_info(const InfoArgs& a) {
  const io::RobotDescription robot = load_robot_argument(a.robot);
  const io::RobotSummary s = io::summarize_robot(robot);
  const double deg = 180 / std::numbers::pi;
  const bool delta = s.mechanism == io::Mechanism::kLinearDelta3;
  std::printf("robot %s (%s), %s\n", s.name.c_str(), delta ? "linear delta" : "3-PRS", robot.source_path.c_str());
  std::printf("stroke            h in [%.6g, %.6g] m\n", s.slider_min_m, s.slider_max_m);
  if (delta) {
    std::printf("home pose         x 0 m, y 0 m, z %.6g m (level, centred, sliders at mid-stroke)\n", s.home_height_m);
  } else {
    std::printf("home pose         z %.6g m, alpha 0 rad, beta 0 rad (level, sliders at mid-stroke)\n", s.home_height_m);
  }
  std::printf("home sliders      h = %.6g, %.6g, %.6g m%s\n", s.home_sliders_m[0], s.home_sliders_m[1],
              s.home_sliders_m[2], s.home_reachable ? "" : " (home pose not reachable)");
  std::printf("usable z (level)  [%.6g, %.6g] m over the stroke\n", s.z_min_m, s.z_max_m);
  std::printf("drive scale       tau/F = %.6g m (N*m per N, Huang 2025 eq. (56)); %.6g permille of rated torque per N;"
              " %.6g m per encoder count\n",
              s.torque_per_force_m, s.permille_per_newton, s.metres_per_count);
  std::printf("force limit       %.6g N\n", s.force_max_N);
  if (delta) {
    std::printf("workspace at home z: x in [%.6g, %.6g] m, y in [%.6g, %.6g] m (%.1f %% of the default grid)\n",
                s.first_min, s.first_max, s.second_min, s.second_max, 100 * s.reachable_fraction);
  } else {
    std::printf("workspace at home z: alpha in [%.6g, %.6g] rad ([%.4g, %.4g] deg), beta in [%.6g, %.6g] rad "
                "(%.1f %% of the default +-45 deg grid)\n",
                s.first_min, s.first_max, s.first_min * deg, s.first_max * deg, s.second_min, s.second_max,
                100 * s.reachable_fraction);
  }
  return kExitOk;
}

}  // namespace

Command add_info_command(CLI::App& pkm) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* app = pkm.add_subcommand("info", "a robot's home pose, stroke, usable heights, drive scale and workspace");
  app->add_option("--robot", args->robot, kRobotHelp)->required();
  app->footer("Angles in rad (deg in brackets), lengths in m, forces in N.\nExit codes: 0 printed, 2 usage or robot file error.");
  return {app, [args] { return run_info(*args); }};
}

}  // namespace pkm::app
