/// \file urdf.cpp
/// `pkm urdf`: the URDF of a parametric 3-PRS robot.

#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "pkm/io/urdf.hpp"

namespace pkm::app {

namespace {
struct UrdfOptions {
  std::string robot;
  std::string out;
};
}  // namespace

Command add_urdf_command(CLI::App& pkm) {
  auto options = std::make_shared<UrdfOptions>();
  CLI::App* urdf = pkm.add_subcommand("urdf", "Write the URDF of a parametric 3-PRS robot");
  urdf->add_option("--robot", options->robot, kRobotHelp)->required();
  urdf->add_option("--out", options->out, "URDF file to write (stdout when omitted or -)");
  return {urdf, [options]() {
            const io::RobotDescription robot = load_robot_argument(options->robot);
            if (robot.mechanism != io::Mechanism::kPrs3) {
              throw UsageError(robot.source_path + ": mechanism is " +
                               mechanism_name(robot.mechanism) +
                               "; pkm urdf writes prs3 robots only");
            }
            const std::string name = robot.name.empty() ? "pkm_robot" : robot.name;
            const std::string text = io::write_prs3_urdf(robot.prs3, name);
            if (options->out.empty() || options->out == "-") {
              std::cout << text;
              std::cout.flush();
              return std::cout ? kExitOk : kExitUsage;
            }
            std::ofstream out(options->out, std::ios::binary | std::ios::trunc);
            out << text;
            out.flush();
            if (!out) throw UsageError(options->out + ": cannot write");
            return kExitOk;
          }};
}

}  // namespace pkm::app
