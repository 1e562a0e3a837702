/// \file plot.cpp
/// gnuplot scripts and data for the plot helpers (see plot.hpp).

#include "pkm/io/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

extern char** environ;

namespace pkm::io {

namespace {

struct Target {
  std::string terminal;  ///< gnuplot `set terminal` line
  std::string stem;      ///< image path without its extension
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Target target_for(const std::string& image_path, int width_px, int height_px) {
  const std::size_t dot = image_path.find_last_of('.');
  const std::size_t slash = image_path.find_last_of('/');
  const bool has_extension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string extension = has_extension ? lower(image_path.substr(dot + 1)) : "";
  const std::string size = " size " + std::to_string(width_px) + "," + std::to_string(height_px);
  Target target;
  target.stem = has_extension ? image_path.substr(0, dot) : image_path;
  if (extension == "png") {
    target.terminal = "set terminal pngcairo noenhanced" + size;
  } else if (extension == "svg") {
    target.terminal = "set terminal svg noenhanced background rgb 'white'" + size;
  } else {
    throw PlotError(image_path + ": unknown image type '" + extension +
                    "' (use .png or .svg)");
  }
  return target;
}

/// A gnuplot single-quoted string ('' stands for a quote inside).
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

std::string number(double value) {
  if (std::isnan(value)) return "NaN";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

/// Writes a file of the plot of `image_path` (its data or script beside it);
/// an error names the image the user asked for, then the file.
void write_file(const std::string& path, const std::string& text, const std::string& image_path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) {
    throw PlotError(image_path + ": cannot write the plot (its file " + path + " beside it: " +
                    std::strerror(errno) + ")");
  }
}

/// Runs `gnuplot script` with its output in `log_path`; fills result.
void run_gnuplot(const std::string& script_path, const std::string& image_path, PlotResult& result) {
  const std::string gnuplot = find_gnuplot();
  if (gnuplot.empty()) {
    result.message = "gnuplot not found on PATH (install gnuplot-nox); " + image_path +
                     " not drawn, its script is " + script_path;
    return;
  }
  const std::string log_path = script_path + ".log";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string arg0 = gnuplot;
  std::string arg1 = script_path;
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  const int spawn_error = posix_spawn(&pid, gnuplot.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0) {
    result.message = "cannot run " + gnuplot + ": " + std::strerror(spawn_error);
    return;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::ifstream log(log_path);
  std::string output((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  while (!output.empty() && std::isspace(static_cast<unsigned char>(output.back()))) output.pop_back();
  struct stat image_stat {};
  const bool image_written = ::stat(image_path.c_str(), &image_stat) == 0 && image_stat.st_size > 0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !image_written) {
    result.message = "gnuplot failed on " + script_path + (output.empty() ? "" : ": " + output);
    return;
  }
  std::remove(log_path.c_str());
  result.rendered = true;
}

}  // namespace

std::string find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

PlotResult plot_lines(const CsvTable& table, const LinePlot& plot, const std::string& image_path) {
  const Target target = target_for(image_path, plot.width_px, plot.height_px);
  const bool stacked = !plot.panels.empty();
  const std::vector<PlotPanel> panels = stacked ? plot.panels : std::vector<PlotPanel>{{plot.y_columns, plot.y_label}};
  // The data file: x, then every panel's columns in order.
  std::vector<std::string> wanted{plot.x_column};
  for (std::size_t p = 0; p < panels.size(); ++p) {
    if (panels[p].y_columns.empty()) {
      throw PlotError(image_path + (stacked ? ": panel " + std::to_string(p + 1) + " has no columns to plot"
                                            : std::string(": no columns to plot")));
    }
    wanted.insert(wanted.end(), panels[p].y_columns.begin(), panels[p].y_columns.end());
  }
  std::vector<std::size_t> indices;
  try {
    indices = table.columns_of(wanted);
  } catch (const CsvError& e) {
    throw PlotError(image_path + ": " + e.what());
  }

  PlotResult result;
  result.script_path = target.stem + ".gp";
  result.data_path = target.stem + ".dat";
  std::ostringstream data;
  data << '#';
  for (const std::string& name : wanted) data << ' ' << name;
  data << '\n';
  for (const std::vector<double>& row : table.rows) {
    data << number(row[indices[0]] * plot.x_scale);
    for (std::size_t k = 1; k < indices.size(); ++k) data << ' ' << number(row[indices[k]] * plot.y_scale);
    data << '\n';
  }
  write_file(result.data_path, data.str(), image_path);

  const std::string x_label = plot.x_label.empty() ? plot.x_column : plot.x_label;
  std::ostringstream script;
  script << target.terminal << "\n"
         << "set output " << quoted(image_path) << "\n"
         << "set datafile missing 'NaN'\n"
         << "set grid\nset key outside right top\n"
         << "set format y '%g'\n";  // distinct tick labels for tiny ranges (an error of 1e-6 mm)
  if (stacked) {
    // One row per panel; the x label under the bottom one only; fixed left and
    // right margins (characters; the right one holds the key) so every
    // panel's time axis lines up with the others.
    script << "set multiplot layout " << panels.size() << ",1 title " << quoted(plot.title) << "\n"
           << "set lmargin 12\nset rmargin 24\n";
  } else {
    script << "set title " << quoted(plot.title) << "\n";
  }
  std::size_t data_column = 2;  // gnuplot counts from 1; column 1 is x
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const bool bottom = p + 1 == panels.size();
    script << "set xlabel " << quoted(bottom ? x_label : std::string()) << "\n"
           << "set ylabel " << quoted(panels[p].y_label) << "\n"
           << "plot ";
    for (std::size_t k = 0; k < panels[p].y_columns.size(); ++k, ++data_column) {
      if (k > 0) script << ", \\\n     ";
      script << quoted(result.data_path) << " using 1:" << data_column << " with lines lw 1.5 title "
             << quoted(panels[p].y_columns[k]);
    }
    script << "\n";
  }
  if (stacked) script << "unset multiplot\n";
  write_file(result.script_path, script.str(), image_path);
  run_gnuplot(result.script_path, image_path, result);
  return result;
}

PlotResult plot_heat_map(const HeatMap& map, const std::string& image_path) {
  const Target target = target_for(image_path, map.width_px, map.height_px);
  const std::size_t nx = map.x.size();
  const std::size_t ny = map.y.size();
  if (nx == 0 || ny == 0 || map.z.size() != nx * ny) {
    throw PlotError(image_path + ": heat map needs z of size nx·ny = " + std::to_string(nx) + "·" +
                    std::to_string(ny) + ", got " + std::to_string(map.z.size()));
  }
  PlotResult result;
  result.script_path = target.stem + ".gp";
  result.data_path = target.stem + ".dat";
  // Scans of constant x separated by blank lines: gnuplot's grid format.
  std::ostringstream data;
  data << "# " << map.x_label << ' ' << map.y_label << ' ' << map.z_label << '\n';
  for (std::size_t ix = 0; ix < nx; ++ix) {
    for (std::size_t iy = 0; iy < ny; ++iy) {
      data << number(map.x[ix]) << ' ' << number(map.y[iy]) << ' ' << number(map.z[iy * nx + ix])
           << '\n';
    }
    data << '\n';
  }
  write_file(result.data_path, data.str(), image_path);

  const auto [x_min, x_max] = std::minmax_element(map.x.begin(), map.x.end());
  const auto [y_min, y_max] = std::minmax_element(map.y.begin(), map.y.end());
  // Pad by half a cell so the edge cells are drawn whole.
  const double dx = nx > 1 ? (*x_max - *x_min) / double(nx - 1) / 2 : 0.5;
  const double dy = ny > 1 ? (*y_max - *y_min) / double(ny - 1) / 2 : 0.5;
  std::ostringstream script;
  script << target.terminal << "\n"
         << "set output " << quoted(image_path) << "\n"
         << "set title " << quoted(map.title) << "\n"
         << "set xlabel " << quoted(map.x_label) << "\n"
         << "set ylabel " << quoted(map.y_label) << "\n"
         << "set cblabel " << quoted(map.z_label) << "\n"
         << "set xrange [" << number(*x_min - dx) << ":" << number(*x_max + dx) << "]\n"
         << "set yrange [" << number(*y_min - dy) << ":" << number(*y_max + dy) << "]\n"
         << "set size ratio -1\nset tics out\nunset key\n"
         << "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n"
         << "# grey background: NaN cells (no value) stay blank and show it\n"
         << "set object 1 rectangle from graph 0,0 to graph 1,1 behind "
            "fillcolor rgb '#c8c8c8' fillstyle solid noborder\n"
         << "plot " << quoted(result.data_path) << " using 1:2:3 with image\n";
  write_file(result.script_path, script.str(), image_path);
  run_gnuplot(result.script_path, image_path, result);
  return result;
}

}  // namespace pkm::io
