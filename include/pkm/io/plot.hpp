#pragma once
/// \file plot.hpp
/// Pictures through gnuplot: each helper writes a gnuplot script and its data
/// next to the image (`map.png` → `map.gp`, `map.dat`, so a user can edit and
/// re-run them) and runs `gnuplot` (found on PATH). The terminal follows the
/// image's extension: `.png` → pngcairo, `.svg` → svg.
///
/// When gnuplot is missing or fails, the helpers do not throw: they return a
/// PlotResult whose message says so, and the caller warns and carries on (the
/// computation and its CSV do not depend on the picture). A bad request (an
/// unknown extension, a missing column, mismatched sizes) throws PlotError.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "pkm/io/csv.hpp"

namespace pkm::io {

/// A plot request that cannot be drawn at all (names the image and the problem).
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlotResult {
  bool rendered{false};   ///< the image was written
  std::string script_path;
  std::string data_path;
  std::string message;    ///< why not, when !rendered (gnuplot missing, gnuplot's stderr)
};

/// One panel of a stacked line plot: its lines share one y axis.
struct PlotPanel {
  std::vector<std::string> y_columns;  ///< one line each, keyed by column name
  std::string y_label;
};

/// Line plot of columns of a table against one of its columns: one panel
/// (`y_columns`, `y_label`), or `panels` stacked one above the other on the
/// same x axis (gnuplot multiplot) — for quantities of different units or
/// scales, such as z in mm and β in degrees.
struct LinePlot {
  std::string title;
  std::string x_column;               ///< e.g. "t"
  std::vector<std::string> y_columns;  ///< one line each, keyed by column name (unused when `panels` is set)
  std::string x_label;                ///< defaults to x_column
  std::string y_label;                ///< (unused when `panels` is set)
  std::vector<PlotPanel> panels;      ///< when non-empty: these panels, top to bottom, instead of y_columns
  double x_scale{1};                  ///< multiplies x before plotting (e.g. 180/π for degrees)
  double y_scale{1};
  int width_px{900}, height_px{600};  ///< the whole image, every panel included
};

/// Heat map of z over a regular x–y grid; NaN cells are drawn blank on a grey
/// background (for example, unreachable poses).
struct HeatMap {
  std::string title;
  std::string x_label, y_label, z_label;
  std::vector<double> x;  ///< grid abscissae (nx)
  std::vector<double> y;  ///< grid ordinates (ny)
  std::vector<double> z;  ///< z[iy * nx + ix], size ny·nx; NaN = no value
  int width_px{800}, height_px{700};
};

/// Draws `plot` of `table` into `image_path` (.png or .svg).
PlotResult plot_lines(const CsvTable& table, const LinePlot& plot, const std::string& image_path);

/// Draws `map` into `image_path` (.png or .svg).
PlotResult plot_heat_map(const HeatMap& map, const std::string& image_path);

/// The gnuplot executable on PATH, or empty when there is none.
std::string find_gnuplot();

}  // namespace pkm::io
