/// \file workspace.cpp
/// `pkm workspace`: the reachable (α, β) region of a 3-PRS at one height (or
/// the reachable (x, y) region of a linear delta), as a CSV and a heat map.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include "values.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/kinematics_table.hpp"
#include "pkm/io/plot.hpp"

namespace pkm::app {

namespace {

struct WorkspaceOptions {
  std::string robot;
  std::string out;
  std::string plot;
  std::optional<double> z_m;
  std::string alpha, beta;  ///< prs3 grid, rad (suffix deg)
  std::string x, y;         ///< delta grid, m
};

std::string fixed(double value, const char* pattern = "%.4g") {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace

Command add_workspace_command(CLI::App& pkm) {
  auto options = std::make_shared<WorkspaceOptions>();
  CLI::App* ws = pkm.add_subcommand(
      "workspace", "Reachable tilt (alpha, beta) region at one height, as a CSV and a heat map");
  ws->add_option("--robot", options->robot, kRobotHelp)->required();
  ws->add_option("--out", options->out, "output CSV (stdout when omitted or -)");
  ws->add_option("--plot", options->plot, "heat map of rcond: .png or .svg (needs gnuplot)");
  ws->add_option("--z", options->z_m,
                 "platform height in m (default: the level platform with the sliders at "
                 "mid-stroke; z = 0 when a stroke limit is infinite)")
      ->transform(si_number(Quantity::kLength));
  ws->add_option("--alpha", options->alpha,
                 "prs3: alpha grid START:STOP:N in rad (suffix deg for degrees, e.g. -45deg:45deg:91, the "
                 "default)");
  ws->add_option("--beta", options->beta,
                 "prs3: beta grid START:STOP:N in rad (suffix deg for degrees); default -45deg:45deg:91");
  ws->add_option("--x", options->x, "linear_delta3: x grid START:STOP:N in m; default -l/2:l/2:91");
  ws->add_option("--y", options->y, "linear_delta3: y grid START:STOP:N in m; default -l/2:l/2:91");
  ws->footer(
      "Columns (units): prs3 z (m), alpha, beta (rad), reachable (1/0), reason (code), rcond (1),\n"
      "h1,h2,h3 (m); linear_delta3 z, x, y (m), reachable, reason, rcond, h1,h2,h3 (m).\n"
      "A bare angle is in rad (before issue #16 workspace read degrees: -45:45:91 is now refused\n"
      "as more than a turn; write -45deg:45deg:91). reason codes, prs3:\n"
      "0 reachable, 1 non-finite pose, 2 rod too short, 3 slider below stroke, 4 slider\n"
      "above stroke, 5 rod angle limit, 6 actuation singularity, 7 constraint singularity,\n"
      "8 ill-conditioned Jacobian; linear_delta3: 0-4 the same, 5 leg angle limit,\n"
      "6 actuation singularity (leg horizontal), 7 ill-conditioned Jacobian (the summary\n"
      "on stderr names them). rcond: reciprocal condition number of the actuation\n"
      "Jacobian (prs3: dh/d(z,alpha,beta) with the angle columns divided by r; delta:\n"
      "dh/dp), NaN where not computed. The picture shows rcond over the grid in degrees, unreachable cells\n"
      "grey. Unreachable cells are expected.\n"
      "Exit codes: 0 the map is written (whatever is reachable), 2 usage or input error.");
  return {ws, [options]() {
            check_output_path("--out", options->out, true);
            check_plot_path("--plot", options->plot);
            const io::RobotDescription robot = load_robot_argument(options->robot);
            const bool delta_robot = robot.mechanism == io::Mechanism::kLinearDelta3;
            io::WorkspaceScan scan = io::default_workspace_scan(robot);
            if (options->z_m) scan.z_m = *options->z_m;
            if (delta_robot) {
              if (!options->alpha.empty() || !options->beta.empty()) {
                throw UsageError(robot.source_path +
                                 " is a linear_delta3 (translation only): use --x/--y, not "
                                 "--alpha/--beta");
              }
              if (!options->x.empty()) scan.first = parse_range(options->x, "--x", Quantity::kLength);
              if (!options->y.empty()) scan.second = parse_range(options->y, "--y", Quantity::kLength);
            } else {
              if (!options->x.empty() || !options->y.empty()) {
                throw UsageError(robot.source_path +
                                 " is a prs3 (x, y are parasitic): use --alpha/--beta, not --x/--y");
              }
              if (!options->alpha.empty()) scan.first = parse_range(options->alpha, "--alpha", Quantity::kAngle);
              if (!options->beta.empty()) scan.second = parse_range(options->beta, "--beta", Quantity::kAngle);
            }

            check_output_rows("the grid", double(scan.first.count) * double(scan.second.count));
            ProgressLine progress("pkm workspace");
            const io::TableResult result = io::compute_workspace_map(
                robot, scan, [&progress](std::size_t done, std::size_t total) {
                  progress.update(double(done) / double(total),
                                  std::to_string(done) + "/" + std::to_string(total) + " cells");
                });
            progress.finish();
            write_table(result.table, options->out);

            // Summary: how many cells for each reason.
            const io::CsvTable& table = result.table;
            const std::size_t reason_column = table.column("reason");
            std::map<int, std::size_t> counts;
            for (const std::vector<double>& row : table.rows) ++counts[int(row[reason_column])];
            std::cerr << "pkm workspace: z = " << fixed(scan.z_m, "%.6g") << " m, "
                      << counts[0] << " of " << table.row_count() << " cells reachable";
            for (const auto& [code, count] : counts) {
              if (code == 0) continue;
              std::cerr << "; " << io::reachability_name(robot.mechanism, code) << " (" << code
                        << "): " << count;
            }
            std::cerr << "\n";

            if (!options->plot.empty()) {
              const double to_plot = delta_robot ? 1.0 : 180.0 / std::numbers::pi;
              io::HeatMap map;
              const std::string name = robot.name.empty() ? robot.source_path : robot.name;
              map.title = name + " workspace at z = " + fixed(scan.z_m) +
                          " m: rcond of the actuation Jacobian (grey: unreachable)";
              map.x_label = delta_robot ? "x [m]" : "alpha [deg]";
              map.y_label = delta_robot ? "y [m]" : "beta [deg]";
              map.z_label = "rcond";
              const int nx = scan.first.count;
              const int ny = scan.second.count;
              for (int i = 0; i < nx; ++i) map.x.push_back(scan.first.value(i) * to_plot);
              for (int j = 0; j < ny; ++j) map.y.push_back(scan.second.value(j) * to_plot);
              map.z.assign(static_cast<std::size_t>(nx) * ny, 0.0);
              const std::size_t reachable_column = table.column("reachable");
              const std::size_t rcond_column = table.column("rcond");
              // Rows run first axis outer, second inner (compute_workspace_map).
              for (int i = 0; i < nx; ++i) {
                for (int j = 0; j < ny; ++j) {
                  const std::vector<double>& row = table.rows[std::size_t(i) * ny + j];
                  map.z[std::size_t(j) * nx + i] =
                      row[reachable_column] == 1.0 ? row[rcond_column] : std::nan("");
                }
              }
              const io::PlotResult plot = io::plot_heat_map(map, options->plot);
              if (!plot.rendered) {
                std::cerr << "pkm workspace: warning: " << plot.message
                          << " (the CSV is written)\n";
              }
            }
            return kExitOk;
          }};
}

}  // namespace pkm::app
