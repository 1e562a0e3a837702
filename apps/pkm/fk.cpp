/// \file fk.cpp
/// `pkm fk`: forward kinematics of every row of a slider-heights file.

#include <memory>
#include <string>

#include "commands.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"

namespace pkm::app {

namespace {
struct FkOptions {
  std::string robot;
  std::string in;
  std::string out;
};
}  // namespace

Command add_fk_command(CLI::App& pkm) {
  auto options = std::make_shared<FkOptions>();
  CLI::App* fk = pkm.add_subcommand("fk", "Forward kinematics of every row of a slider-heights CSV");
  fk->add_option("--robot", options->robot, kRobotHelp)->required();
  fk->add_option("--in", options->in, "slider heights CSV (columns h1,h2,h3 in m)")->required();
  fk->add_option("--out", options->out, "output CSV (stdout when omitted or -)");
  fk->footer(
      "prs3: adds z,alpha,beta,x,y,gamma,iterations,reachable (Newton on h(q) = h, each row\n"
      "warm-started from the previous solution; cold start on the first row and after a\n"
      "failure). linear_delta3: adds x,y,z,theta1,theta2,theta3,reachable (closed form).\n"
      "Rows that do not converge, land in the other assembly mode or break a limit get\n"
      "reachable = 0, NaN results and a line 'row N: reason' on stderr.\n"
      "Exit 0 all rows ok, 1 some failed, 2 bad input.");
  return {fk, [options]() {
            const io::RobotDescription robot = load_robot_argument(options->robot);
            const io::CsvTable sliders = io::read_csv(options->in);
            const io::TableResult result = io::compute_fk_table(robot, sliders);
            write_table(result.table, options->out);
            return report_row_failures("pkm fk", result, options->out);
          }};
}

}  // namespace pkm::app
