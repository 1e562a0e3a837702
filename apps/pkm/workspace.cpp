/// \file workspace.cpp
/// `pkm workspace`: the reachable (α, β) region of a 3-PRS at one height (or
/// the reachable (x, y) region of a linear delta), as a CSV and a heat map.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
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
  std::string alpha, beta;  ///< prs3 grid, degrees by default
  std::string x, y;         ///< delta grid, m
};

/// A number with an optional unit suffix, converted to rad or m.
double parse_bound(const std::string& text, const std::string& option, bool angle) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw UsageError(option + ": '" + text + "' is not a number");
  }
  const std::string unit = text.substr(used);
  if (angle) {
    if (unit.empty() || unit == "deg") return value * std::numbers::pi / 180.0;
    if (unit == "rad") return value;
    throw UsageError(option + ": unit '" + unit + "' in '" + text + "' (use deg or rad)");
  }
  if (unit.empty() || unit == "m") return value;
  throw UsageError(option + ": unit '" + unit + "' in '" + text + "' (lengths are in m)");
}

/// START:STOP:N → GridAxis.
io::GridAxis parse_axis(const std::string& text, const std::string& option, bool angle) {
  const std::size_t first = text.find(':');
  const std::size_t second = first == std::string::npos ? first : text.find(':', first + 1);
  if (second == std::string::npos) {
    throw UsageError(option + ": '" + text + "' is not START:STOP:N");
  }
  io::GridAxis axis;
  axis.start = parse_bound(text.substr(0, first), option, angle);
  axis.stop = parse_bound(text.substr(first + 1, second - first - 1), option, angle);
  const std::string count = text.substr(second + 1);
  char* end = nullptr;
  const long n = std::strtol(count.c_str(), &end, 10);
  if (count.empty() || *end != '\0' || n < 1 || n > 100000) {
    throw UsageError(option + ": N = '" + count + "' must be an integer from 1 to 100000");
  }
  axis.count = static_cast<int>(n);
  if (!std::isfinite(axis.start) || !std::isfinite(axis.stop)) {
    throw UsageError(option + ": bounds must be finite");
  }
  return axis;
}

/// Percent lines on stderr once the scan has run > 1 s, or from the start
/// for more than 10 000 cells.
io::ProgressCallback progress_printer() {
  const auto start = std::chrono::steady_clock::now();
  auto last_decile = std::make_shared<int>(-1);
  return [start, last_decile](std::size_t done, std::size_t total) {
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (total <= 10000 && elapsed_s <= 1.0) return;
    const int percent = static_cast<int>(100.0 * double(done) / double(total));
    if (percent / 10 == *last_decile) return;
    *last_decile = percent / 10;
    std::cerr << "pkm workspace: " << percent << "% (" << done << "/" << total << " cells)\n";
  };
}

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
                 "mid-stroke; z = 0 when a stroke limit is infinite)");
  ws->add_option("--alpha", options->alpha,
                 "prs3: alpha grid START:STOP:N, degrees (suffix rad for radians); default -45:45:91");
  ws->add_option("--beta", options->beta, "prs3: beta grid START:STOP:N; default -45:45:91");
  ws->add_option("--x", options->x, "linear_delta3: x grid START:STOP:N in m; default -l/2:l/2:91");
  ws->add_option("--y", options->y, "linear_delta3: y grid START:STOP:N in m; default -l/2:l/2:91");
  ws->footer(
      "Columns: z,alpha,beta,reachable,reason,rcond,h1,h2,h3 (prs3; rad, m) or\n"
      "z,x,y,reachable,reason,rcond,h1,h2,h3 (linear_delta3). reason codes, prs3:\n"
      "0 reachable, 1 non-finite pose, 2 rod too short, 3 slider below stroke, 4 slider\n"
      "above stroke, 5 rod angle limit, 6 actuation singularity, 7 constraint singularity,\n"
      "8 ill-conditioned Jacobian; linear_delta3: 0-4 the same, 5 leg angle limit,\n"
      "6 actuation singularity (leg horizontal), 7 ill-conditioned Jacobian (the summary\n"
      "on stderr names them). rcond: reciprocal condition number of the actuation\n"
      "Jacobian (prs3: dh/d(z,alpha,beta) with the angle columns divided by r; delta:\n"
      "dh/dp), NaN where not computed. The picture shows rcond over the grid in degrees, unreachable cells\n"
      "grey. Unreachable cells are expected: exit 0 unless the input is bad (2).");
  return {ws, [options]() {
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
              if (!options->x.empty()) scan.first = parse_axis(options->x, "--x", false);
              if (!options->y.empty()) scan.second = parse_axis(options->y, "--y", false);
            } else {
              if (!options->x.empty() || !options->y.empty()) {
                throw UsageError(robot.source_path +
                                 " is a prs3 (x, y are parasitic): use --alpha/--beta, not --x/--y");
              }
              if (!options->alpha.empty()) scan.first = parse_axis(options->alpha, "--alpha", true);
              if (!options->beta.empty()) scan.second = parse_axis(options->beta, "--beta", true);
            }

            check_output_rows("the grid", double(scan.first.count) * double(scan.second.count));
            const io::TableResult result =
                io::compute_workspace_map(robot, scan, progress_printer());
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
