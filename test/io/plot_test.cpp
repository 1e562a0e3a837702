/// \file plot_test.cpp
/// pkm/io/plot.hpp: gnuplot draws PNG and SVG files from the helpers'
/// scripts; a missing gnuplot is reported, not thrown. gnuplot is installed
/// by the set-up scripts, so its absence fails these tests.

#include "pkm/io/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace pkm::io {
namespace {

namespace fs = std::filesystem;

fs::path work_dir(const std::string& name) {
  const fs::path dir = fs::path(PKM_APP_TEST_WORK_DIR) / "plot" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool is_png(const fs::path& path) {
  return slurp(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0;
}

HeatMap small_map() {
  HeatMap map;
  map.title = "test's map";  // a quote in a title must not break the script
  map.x_label = "alpha [deg]";
  map.y_label = "beta [deg]";
  map.z_label = "rcond";
  for (int i = 0; i < 7; ++i) map.x.push_back(-30 + 10 * i);
  for (int j = 0; j < 5; ++j) map.y.push_back(-20 + 10 * j);
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 7; ++i) {
      map.z.push_back(i == 0 && j == 0 ? std::nan("") : std::hypot(map.x[i], map.y[j]));
    }
  }
  return map;
}

TEST(Plot, GnuplotIsInstalled) { EXPECT_FALSE(find_gnuplot().empty()); }

TEST(Plot, HeatMapPngAndSvg) {
  const fs::path dir = work_dir("heat");
  const PlotResult png = plot_heat_map(small_map(), (dir / "map.png").string());
  ASSERT_TRUE(png.rendered) << png.message;
  EXPECT_TRUE(is_png(dir / "map.png"));
  EXPECT_EQ(png.script_path, (dir / "map.gp").string());
  EXPECT_EQ(png.data_path, (dir / "map.dat").string());
  // Data: one line per cell plus a header and a blank line after each x scan.
  const std::string data = slurp(dir / "map.dat");
  EXPECT_EQ(std::count(data.begin(), data.end(), '\n'), 1 + 7 * 5 + 7);
  EXPECT_NE(data.find("-30 -20 NaN"), std::string::npos) << data;
  EXPECT_NE(data.find("30 20 36.05551275463989"), std::string::npos) << data;  // hypot(30, 20)
  const PlotResult svg = plot_heat_map(small_map(), (dir / "map.SVG").string());
  ASSERT_TRUE(svg.rendered) << svg.message;
  EXPECT_NE(slurp(dir / "map.SVG").find("<svg"), std::string::npos);
}

/// t on [0, 1] s, a = sin 6t, b = cos 6t, c = 450 t² (a scale apart from a, b).
CsvTable three_curves() {
  CsvTable table;
  table.source = "three curves";
  table.columns = {"t", "a", "b", "c"};
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    table.rows.push_back({t, std::sin(6 * t), std::cos(6 * t), 450 * t * t});
  }
  return table;
}

TEST(Plot, LinesOfColumns) {
  const fs::path dir = work_dir("lines");
  const CsvTable table = three_curves();  // c is not plotted
  LinePlot plot;
  plot.title = "sine";
  plot.x_column = "t";
  plot.y_columns = {"a", "b"};
  plot.y_scale = 2;
  const PlotResult result = plot_lines(table, plot, (dir / "lines.png").string());
  ASSERT_TRUE(result.rendered) << result.message;
  EXPECT_TRUE(is_png(dir / "lines.png"));
  const std::string data = slurp(dir / "lines.dat");
  EXPECT_EQ(data.rfind("# t a b\n0 0 2\n", 0), 0u) << data.substr(0, 40);  // b = 2 cos 0
  EXPECT_NE(slurp(dir / "lines.gp").find("using 1:3"), std::string::npos);
}

TEST(Plot, StackedPanelsShareTheXAxis) {
  const fs::path dir = work_dir("panels");
  const CsvTable table = three_curves();
  LinePlot plot;
  plot.title = "two panels";
  plot.x_column = "t";
  plot.x_label = "t [s]";
  plot.panels = {{{"a", "b"}, "a, b [1]"}, {{"c"}, "c [mm]"}};
  const PlotResult result = plot_lines(table, plot, (dir / "panels.png").string());
  ASSERT_TRUE(result.rendered) << result.message;
  EXPECT_TRUE(is_png(dir / "panels.png"));
  EXPECT_EQ(slurp(dir / "panels.dat").rfind("# t a b c\n0 0 1 0\n", 0), 0u);
  const std::string gp = slurp(dir / "panels.gp");
  EXPECT_NE(gp.find("set multiplot layout 2,1 title 'two panels'"), std::string::npos) << gp;
  // The second panel plots the data file's 4th column (c) alone, under the x label.
  const std::size_t second = gp.find("set ylabel 'c [mm]'");
  ASSERT_NE(second, std::string::npos) << gp;
  EXPECT_NE(gp.find("using 1:4 with lines lw 1.5 title 'c'", second), std::string::npos) << gp;
  EXPECT_EQ(gp.find("using 1:4", 0), gp.find("using 1:4", second)) << gp;
  const std::size_t x_label = gp.find("set xlabel 't [s]'");
  ASSERT_NE(x_label, std::string::npos) << gp;
  EXPECT_GT(x_label, gp.find("using 1:3")) << "x label only under the bottom panel";
  EXPECT_NE(gp.find("unset multiplot"), std::string::npos);
  plot.panels.push_back({{}, "empty"});
  try {
    plot_lines(table, plot, (dir / "panels.png").string());
    FAIL() << "no error";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("panel 3 has no columns"), std::string::npos) << e.what();
  }
  plot.panels = {{{"a", "d"}, "a, d"}};
  EXPECT_THROW(plot_lines(table, plot, (dir / "panels.png").string()), PlotError);
}

TEST(Plot, BadRequestsThrow) {
  const fs::path dir = work_dir("bad");
  try {
    plot_heat_map(small_map(), (dir / "map.jpg").string());
    FAIL() << "no error";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("map.jpg: unknown image type 'jpg'"), std::string::npos)
        << e.what();
  }
  HeatMap wrong = small_map();
  wrong.z.pop_back();
  EXPECT_THROW(plot_heat_map(wrong, (dir / "map.png").string()), PlotError);
  CsvTable table;
  table.source = "t.csv";
  table.columns = {"t"};
  LinePlot plot;
  plot.x_column = "t";
  plot.y_columns = {"z"};
  try {
    plot_lines(table, plot, (dir / "l.svg").string());
    FAIL() << "no error";
  } catch (const PlotError& e) {
    EXPECT_NE(std::string(e.what()).find("'z'"), std::string::npos) << e.what();
  }
}

/// Restores PATH when it goes out of scope.
class PathOverride {
 public:
  explicit PathOverride(const std::string& path) {
    if (const char* old = std::getenv("PATH")) saved_ = old;
    setenv("PATH", path.c_str(), 1);
  }
  ~PathOverride() { setenv("PATH", saved_.c_str(), 1); }

 private:
  std::string saved_;
};

TEST(Plot, MissingGnuplotIsReportedNotThrown) {
  const fs::path dir = work_dir("no_gnuplot");
  PlotResult result;
  {
    const PathOverride no_gnuplot((dir / "empty_bin").string());
    EXPECT_TRUE(find_gnuplot().empty());
    result = plot_heat_map(small_map(), (dir / "map.png").string());
  }
  EXPECT_FALSE(result.rendered);
  EXPECT_NE(result.message.find("gnuplot not found"), std::string::npos) << result.message;
  EXPECT_FALSE(fs::exists(dir / "map.png"));
  EXPECT_TRUE(fs::exists(dir / "map.gp"));  // the script is there to run later
  EXPECT_FALSE(find_gnuplot().empty());
}

}  // namespace
}  // namespace pkm::io
