/// \file ici.cpp
/// `pkm ici`: the inertia coupling index of Wang 2016 (eq. (25), (27)) over an
/// (alpha, beta, z) grid of a 3-PRS, as a CSV and as pictures.

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "values.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/dynamics_table.hpp"
#include "pkm/io/plot.hpp"

namespace pkm::app {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct IciOptions {
  std::string robot;
  std::string out;
  std::string plot;
  std::string alpha, beta, z;
};

std::string fixed(double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

/// `map.png` → `map-ici2.png`.
std::string with_suffix(const std::string& path, const std::string& suffix) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

struct AxisInfo {
  const char* column;
  const char* label;
  double scale;  ///< to the plotted unit
};

constexpr std::array<AxisInfo, 3> kAxes{{{"alpha", "alpha [deg]", kDegPerRad},
                                         {"beta", "beta [deg]", kDegPerRad},
                                         {"z", "z [m]", 1.0}}};

void warn_if_not_rendered(const io::PlotResult& plot) {
  if (!plot.rendered) std::cerr << "pkm ici: warning: " << plot.message << " (the CSV is written)\n";
}

/// Line plot when one range varies, one heat map per index when two do.
void draw(const io::RobotDescription& robot, const io::IciScan& scan, const io::CsvTable& table,
          const std::string& image) {
  const std::array<const io::GridAxis*, 3> axes{&scan.alpha, &scan.beta, &scan.z};
  std::vector<int> varying;
  for (int a = 0; a < 3; ++a) {
    if (axes[a]->count > 1) varying.push_back(a);
  }
  const std::string name = robot.name.empty() ? robot.source_path : robot.name;
  std::string fixed_text;
  for (int a = 0; a < 3; ++a) {
    if (axes[a]->count > 1) continue;
    fixed_text += std::string(fixed_text.empty() ? "" : ", ") + kAxes[a].column + " = " +
                  fixed(axes[a]->start * kAxes[a].scale) + (a == 2 ? " m" : " deg");
  }
  if (varying.size() == 1) {
    const AxisInfo& x = kAxes[varying[0]];
    io::LinePlot plot;
    plot.title = name + ": inertia coupling index along " + x.column + " (" + fixed_text + ")";
    plot.x_column = x.column;
    plot.x_label = x.label;
    plot.x_scale = x.scale;
    plot.y_columns = {"ici1", "ici2", "ici3"};
    plot.y_label = "ICI [kg m]";
    warn_if_not_rendered(io::plot_lines(table, plot, image));
    return;
  }
  const int ax = varying[0], ay = varying[1];
  const int nx = axes[ax]->count, ny = axes[ay]->count;
  const int nb = scan.beta.count, nz = scan.z.count;
  for (int index = 0; index < 3; ++index) {
    io::HeatMap map;
    const std::string column = "ici" + std::to_string(index + 1);
    map.title = name + ": ICI" + std::to_string(index + 1) + " [kg m] (" + fixed_text +
                "; grey: unreachable)";
    map.x_label = kAxes[ax].label;
    map.y_label = kAxes[ay].label;
    map.z_label = "ICI" + std::to_string(index + 1) + " [kg m]";
    for (int i = 0; i < nx; ++i) map.x.push_back(axes[ax]->value(i) * kAxes[ax].scale);
    for (int j = 0; j < ny; ++j) map.y.push_back(axes[ay]->value(j) * kAxes[ay].scale);
    map.z.assign(std::size_t(nx) * ny, 0.0);
    const std::size_t c = table.column(column);
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        std::array<int, 3> cell{0, 0, 0};
        cell[ax] = i;
        cell[ay] = j;
        // Rows: alpha outermost, then beta, z innermost (compute_ici_map).
        const std::size_t row = (std::size_t(cell[0]) * nb + cell[1]) * nz + cell[2];
        map.z[std::size_t(j) * nx + i] = table.rows[row][c];
      }
    }
    warn_if_not_rendered(io::plot_heat_map(map, with_suffix(image, "-" + column)));
  }
}

}  // namespace

Command add_ici_command(CLI::App& pkm) {
  auto options = std::make_shared<IciOptions>();
  CLI::App* ici = pkm.add_subcommand(
      "ici", "Inertia coupling index (Wang 2016 eq. (27)) over an (alpha, beta, z) grid (prs3)");
  ici->add_option("--robot", options->robot, kRobotHelp)->required();
  ici->add_option("--out", options->out, "output CSV (stdout when omitted or -)");
  ici->add_option("--alpha", options->alpha, "alpha range START:STOP:N in rad (suffix deg for degrees)")
      ->required();
  ici->add_option("--beta", options->beta, "beta range START:STOP:N in rad (suffix deg for degrees)")
      ->required();
  ici->add_option("--z", options->z, "platform height range START:STOP:N in m")->required();
  ici->add_option("--plot", options->plot,
                  "picture (.png or .svg; needs gnuplot): one range with N > 1 gives a line plot "
                  "of ici1..3 in this file; two give heat maps FILE-ici1, FILE-ici2, FILE-ici3");
  ici->footer(
      "Columns (units): alpha, beta (rad), z (m), ici1,ici2,ici3 (kg.m), reachable (1/0); rows alpha\n"
      "outermost, then beta, z innermost. ICIi = sum over k != i of |M_I[i,k]|, M_I =\n"
      "(P/2pi) M_h the motor-side inertia (Wang 2016 eq. (25)): motor torque per slider\n"
      "acceleration, kg.m. Unreachable grid points (prs3 check as for ik) get reachable = 0,\n"
      "NaN indices and a count on stderr; they are expected in a map.\n"
      "Exit codes: 0 the map is written, 2 usage or input error.");
  return {ici, [options]() {
            check_output_path("--out", options->out, true);
            check_plot_path("--plot", options->plot);
            const io::IciScan scan{parse_range(options->alpha, "--alpha", Quantity::kAngle),
                                   parse_range(options->beta, "--beta", Quantity::kAngle),
                                   parse_range(options->z, "--z", Quantity::kLength)};
            int varying = 0;
            for (const io::GridAxis* axis : {&scan.alpha, &scan.beta, &scan.z}) varying += axis->count > 1;
            if (!options->plot.empty() && (varying < 1 || varying > 2)) {
              throw UsageError("--plot needs one or two of --alpha/--beta/--z with N > 1 (got " +
                               std::to_string(varying) + ")");
            }
            const io::RobotDescription robot = load_robot_argument(options->robot);
            if (robot.mechanism != io::Mechanism::kPrs3) {
              throw UsageError(robot.source_path + " is a " + mechanism_name(robot.mechanism) +
                               ": pkm ici supports prs3 robots only");
            }
            check_output_rows("the grid --alpha × --beta × --z",
                              double(scan.alpha.count) * double(scan.beta.count) * double(scan.z.count));
            ProgressLine progress("pkm ici");
            const io::TableResult result =
                io::compute_ici_map(robot, scan, [&progress](std::size_t done, std::size_t total) {
                  progress.update(double(done) / double(total),
                                  std::to_string(done) + "/" + std::to_string(total) + " grid points");
                });
            progress.finish();
            write_table(result.table, options->out);
            if (!result.failures.empty()) {
              std::cerr << "pkm ici: " << result.failures.size() << " of " << result.table.row_count()
                        << " grid points unreachable (NaN); first: row " << result.failures[0].row
                        << ": " << result.failures[0].reason << "\n";
            }
            if (!options->plot.empty()) draw(robot, scan, result.table, options->plot);
            return kExitOk;
          }};
}

}  // namespace pkm::app
