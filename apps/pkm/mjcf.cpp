/// \file mjcf.cpp
/// `pkm mjcf`: the MuJoCo model (MJCF) of a parametric 3-PRS robot.

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "pkm/io/mjcf.hpp"
#include "pkm/io/output_file.hpp"

namespace pkm::app {

namespace {
struct MjcfOptions {
  std::string robot;
  std::string out;
};
}  // namespace

Command add_mjcf_command(CLI::App& pkm) {
  auto options = std::make_shared<MjcfOptions>();
  CLI::App* mjcf = pkm.add_subcommand("mjcf", "Write the MuJoCo model (MJCF) of a parametric 3-PRS robot");
  mjcf->add_option("--robot", options->robot, kRobotHelp)->required();
  mjcf->add_option("--out", options->out, "MJCF file to write (stdout when omitted or -)");
  return {mjcf, [options]() {
            const io::RobotDescription robot = load_robot_argument(options->robot);
            if (robot.mechanism != io::Mechanism::kPrs3) {
              throw UsageError(robot.source_path + ": mechanism is " +
                               mechanism_name(robot.mechanism) +
                               "; pkm mjcf writes prs3 robots only");
            }
            const std::string name = robot.name.empty() ? "pkm_robot" : robot.name;
            const std::string text = io::write_prs3_mjcf(robot.prs3, name);
            if (options->out.empty() || options->out == "-") {
              std::cout << text;
              std::cout.flush();
              return std::cout ? kExitOk : kExitUsage;
            }
            check_output_path("--out", options->out, true);
            try {
              io::write_file_replacing(options->out, text);  // whole or not at all
            } catch (const std::runtime_error& e) {
              throw UsageError(e.what());
            }
            return kExitOk;
          }};
}

}  // namespace pkm::app
