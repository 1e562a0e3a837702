/// \file io_consumer.cpp
/// Downstream use of pkm::io: the installed robot file
/// share/pkmcore/robots/huang2025.yaml loaded through find_package(pkmcore
/// COMPONENTS io), then inverse kinematics at the home pose.
/// Exits non-zero unless every slider sits at h = 0.2537715508 m.

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include <pkm/io/robot_file.hpp>
#include <pkm/prs3.hpp>

int main() {
  const std::string path = std::string(PKMCORE_ROBOTS_DIR) + "/huang2025.yaml";
  pkm::io::RobotDescription robot;
  try {
    robot = pkm::io::load_robot(path);
  } catch (const std::exception& e) {
    std::printf("pkm_consumer_io: cannot load %s: %s\n", path.c_str(), e.what());
    return 1;
  }
  if (robot.mechanism != pkm::io::Mechanism::kPrs3) {
    std::printf("pkm_consumer_io: %s is not a 3-PRS\n", path.c_str());
    return 1;
  }
  const pkm::prs3::Model<double> model(robot.prs3);
  pkm::prs3::Configuration<double> config;
  const pkm::Vec3<double> q_home = pkm::Vec3<double>::Zero();  // z = α = β = 0
  const pkm::KinematicsStatus status = pkm::prs3::compute_inverse_kinematics(model, q_home, config);
  if (status != pkm::KinematicsStatus::kOk) {
    std::printf("pkm_consumer_io: inverse kinematics failed: %s\n",
                std::string(pkm::to_string(status)).c_str());
    return 1;
  }
  const double h_expected_m = 0.2537715508;
  int failures = 0;
  for (int i = 0; i < 3; ++i) {
    const double error_m = std::fabs(config.h_m[i] - h_expected_m);
    std::printf("pkm_consumer_io: %s h%d = %.10f m (|error| %.1e)\n", robot.name.c_str(), i + 1,
                config.h_m[i], error_m);
    if (!(error_m < 1e-10)) ++failures;
  }
  if (failures != 0) return 1;
  std::puts("pkm_consumer_io: OK");
  return 0;
}
