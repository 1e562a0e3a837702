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
      "Columns (units): prs3 needs z (m), alpha, beta (rad); adds x, y (m), gamma (rad),\n"
      "h1,h2,h3 (m), theta1,theta2,theta3 (rad), reachable (1/0). linear_delta3 needs x,y,z (m);\n"
      "adds h1,h2,h3 (m), theta1,theta2,theta3 (rad), reachable (1/0).\n"
      "theta: rod angle from its column. Input columns are kept first, in order;\n"
      "one named like a computed column is overwritten. Unreachable rows (geometry,\n"
      "stroke, rod angle limit, singular Jacobian) get reachable = 0 and NaN results,\n"
      "and a line 'row N: reason' on stderr.\n"
      "Exit codes: 0 every row succeeded, 1 some rows failed, 2 usage or input error.");
  return {ik, [options]() {
            const io::RobotDescription robot = load_robot_argument(options->robot);
            const io::CsvTable poses = io::read_csv(options->in);
            const io::TableResult result = io::compute_ik_table(robot, poses);
            write_table(result.table, options->out);
            return report_row_failures("pkm ik", result, options->out);
          }};
}

}  // namespace pkm::app
