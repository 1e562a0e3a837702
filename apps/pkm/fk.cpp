/// \file fk.cpp
/// `pkm fk`: forward kinematics of every row of a slider-heights file.

#include <memory>
#include <string>

#include "commands.hpp"
#include "values.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"

namespace pkm::app {

namespace {
struct FkOptions {
  std::string robot;
  std::string in;
  std::string out;
  std::string guess;
};
}  // namespace

Command add_fk_command(CLI::App& pkm) {
  auto options = std::make_shared<FkOptions>();
  CLI::App* fk = pkm.add_subcommand("fk", "Forward kinematics of every row of a slider-heights CSV");
  fk->add_option("--robot", options->robot, kRobotHelp)->required();
  fk->add_option("--in", options->in, "slider heights CSV (columns h1,h2,h3 in m)")->required();
  fk->add_option("--out", options->out, "output CSV (stdout when omitted or -)");
  fk->add_option("--guess", options->guess,
                 "prs3: start of the Newton iteration z,alpha,beta (m, rad; e.g. 0.25,1.2,0 or 0.25,60deg,0) on "
                 "the first row and after a failed row: picks the assembly (default: level platform at the mean "
                 "slider height)");
  fk->footer(
      "Columns (units): in h1,h2,h3 (m). prs3 adds z (m), alpha, beta (rad), x, y (m), gamma (rad),\n"
      "iterations (count), reachable (1/0); linear_delta3 adds x, y, z (m), theta1..theta3 (rad),\n"
      "reachable (1/0). theta: rod angle from its column.\n"
      "Which assembly (docs/kinematics.md §6): prs3 FK is Newton on h(q) = h with limited steps,\n"
      "so it returns the assembly its start leads to. Each row starts from the previous row's\n"
      "solution; the first row and a row after a failure start from --guess, else from the level\n"
      "platform at the mean slider height (the assembly around the home pose). Give --guess near\n"
      "the pose you expect to reach another one. linear_delta3: closed form on the configured\n"
      "branch (no --guess).\n"
      "Rows that do not converge, land upside down (the other assembly mode) or break a limit get\n"
      "reachable = 0, NaN results and a line 'row N: reason' on stderr.\n"
      "Exit codes: 0 every row succeeded, 1 some rows failed, 2 usage or input error.");
  return {fk, [options]() {
            io::FkTableOptions fk_options;
            if (!options->guess.empty()) {
              fk_options.guess = parse_triple(options->guess, "--guess",
                                              {Quantity::kLength, Quantity::kAngle, Quantity::kAngle});
            }
            const io::RobotDescription robot = load_robot_argument(options->robot);
            if (fk_options.guess && robot.mechanism != io::Mechanism::kPrs3) {
              throw UsageError("--guess: " + robot.source_path + " is a " + mechanism_name(robot.mechanism) +
                               ": its forward kinematics is closed form and takes no guess");
            }
            const io::CsvTable sliders = io::read_csv(options->in);
            const io::TableResult result = io::compute_fk_table(robot, sliders, fk_options);
            write_table(result.table, options->out);
            return report_row_failures("pkm fk", result, options->out);
          }};
}

}  // namespace pkm::app
