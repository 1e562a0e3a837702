/// \file ik.cpp
/// `pkm ik`: inverse kinematics of every row of a poses file.

#include <memory>
#include <string>

#include "commands.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"

namespace pkm::app {

namespace {
struct IkOptions {
  std::string robot;
  std::string in;
  std::string out;
};
}  // namespace

Command add_ik_command(CLI::App& pkm) {
  auto options = std::make_shared<IkOptions>();
  CLI::App* ik = pkm.add_subcommand("ik", "Inverse kinematics of every row of a poses CSV");
  ik->add_option("--robot", options->robot, kRobotHelp)->required();
  ik->add_option("--in", options->in, "poses CSV")->required();
  ik->add_option("--out", options->out, "output CSV (stdout when omitted or -)");
  ik->footer(
      "prs3: needs z,alpha,beta (m, rad); adds x,y,gamma,h1,h2,h3,theta1,theta2,theta3,reachable.\n"
      "linear_delta3: needs x,y,z (m); adds h1,h2,h3,theta1,theta2,theta3,reachable.\n"
      "theta: rod angle from its column (rad). Input columns are kept first, in order;\n"
      "one named like a computed column is overwritten. Unreachable rows (geometry,\n"
      "stroke, rod angle limit, singular Jacobian) get reachable = 0 and NaN results,\n"
      "and a line 'row N: reason' on stderr. Exit 0 all rows ok, 1 some failed, 2 bad input.");
  return {ik, [options]() {
            const io::RobotDescription robot = load_robot_argument(options->robot);
            const io::CsvTable poses = io::read_csv(options->in);
            const io::TableResult result = io::compute_ik_table(robot, poses);
            write_table(result.table, options->out);
            return report_row_failures("pkm ik", result, options->out);
          }};
}

}  // namespace pkm::app
