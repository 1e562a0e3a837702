/// \file model_export.cpp
/// `pkm urdf` and `pkm mjcf`: a parametric 3-PRS robot written for other tools,
/// as URDF (io::write_prs3_urdf) or MuJoCo's MJCF (io::write_prs3_mjcf). One
/// command shape for both: --robot, --out (stdout when omitted or -), the file
/// written whole or not at all.

#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "pkm/io/mjcf.hpp"
#include "pkm/io/output_file.hpp"
#include "pkm/io/urdf.hpp"

namespace pkm::app {

namespace {

struct ExportOptions {
  std::string robot;
  std::string out;
};

using ModelWriter = std::string (*)(const prs3::Parameters<double>&, const std::string&);

/// `pkm NAME --robot R [--out FILE]`: `write(robot.prs3, robot name)` to FILE or stdout.
Command add_model_export_command(CLI::App& pkm, const std::string& name, const std::string& format,
                                 ModelWriter write) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* app = pkm.add_subcommand(name, "Write the " + format + " of a parametric 3-PRS robot");
  app->add_option("--robot", options->robot, kRobotHelp)->required();
  app->add_option("--out", options->out, format + " file to write (stdout when omitted or -)");
  return {app, [options, name, write]() {
            const io::RobotDescription robot = load_robot_argument(options->robot);
            if (robot.mechanism != io::Mechanism::kPrs3) {
              throw UsageError(robot.source_path + ": mechanism is " + mechanism_name(robot.mechanism) + "; pkm " +
                               name + " writes prs3 robots only");
            }
            const std::string text = write(robot.prs3, robot.name.empty() ? "pkm_robot" : robot.name);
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

}  // namespace

Command add_urdf_command(CLI::App& pkm) { return add_model_export_command(pkm, "urdf", "URDF", io::write_prs3_urdf); }

Command add_mjcf_command(CLI::App& pkm) {
  return add_model_export_command(pkm, "mjcf", "MuJoCo model (MJCF)", io::write_prs3_mjcf);
}

}  // namespace pkm::app
