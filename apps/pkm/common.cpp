/// \file common.cpp
/// Helpers shared by the `pkm` subcommands (see commands.hpp).

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/robot_names.hpp"
#include "pkm/prs3/workspace.hpp"

namespace pkm::app {

namespace {

bool is_file(const std::string& path) {
  struct stat s {};
  return ::stat(path.c_str(), &s) == 0 && S_ISREG(s.st_mode);
}

/// Where shipped robot files live: the source tree, then the install prefix.
std::vector<std::string> robot_directories() {
  std::vector<std::string> dirs;
#ifdef PKM_SOURCE_ROBOT_DIR
  dirs.emplace_back(PKM_SOURCE_ROBOT_DIR);
#endif
#ifdef PKM_INSTALL_ROBOT_DIR
  dirs.emplace_back(PKM_INSTALL_ROBOT_DIR);
#endif
  return dirs;
}

}  // namespace

std::vector<std::string> shipped_robot_dirs() {
  std::vector<std::string> d;
#ifdef PKM_SOURCE_ROBOT_DIR
  d.emplace_back(PKM_SOURCE_ROBOT_DIR);
#endif
#ifdef PKM_INSTALL_ROBOT_DIR
  d.emplace_back(PKM_INSTALL_ROBOT_DIR);
#endif
  return d;
}

std::string resolve_robot_path(const std::string& robot) {
  if (is_file(robot) || robot.find('/') != std::string::npos) return robot;
  const std::string file = robot.ends_with(".yaml") ? robot : robot + ".yaml";
  for (const std::string& dir : robot_directories()) {
    if (is_file(dir + "/" + file)) return dir + "/" + file;
  }
  return robot;
}

io::RobotDescription load_robot_argument(const std::string& robot) {
  const std::string path = resolve_robot_path(robot);
  // A bare name that is no file and no shipped robot: say which ones exist.
  if (path == robot && robot.find('/') == std::string::npos && !is_file(robot)) {
    struct stat s {};
    if (::stat(robot.c_str(), &s) != 0) {
      throw UsageError("--robot: " + io::unknown_robot_message(robot, robot_directories()));
    }
  }
  return io::load_robot(path);
}

void check_output_path(const std::string& option, const std::string& path, bool stdout_allowed) {
  if (path.empty()) return;
  if (path == "-") {
    if (!stdout_allowed) throw UsageError(option + ": give a file, not '-'");
    return;
  }
  const std::filesystem::path p(path);
  std::error_code error;
  if (std::filesystem::is_directory(p, error)) throw UsageError(option + ": " + path + " is a directory");
  const std::filesystem::path parent = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(parent, error)) {
    throw UsageError(option + ": the directory of " + path + " does not exist");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    throw UsageError(option + ": cannot write in " + parent.string() + " (" + std::strerror(errno) + ")");
  }
}

void check_plot_path(const std::string& option, const std::string& path) {
  if (path.empty()) return;
  check_output_path(option, path, false);
  const std::string extension = std::filesystem::path(path).extension().string();
  std::string lower;
  for (const char c : extension) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower != ".png" && lower != ".svg") {
    throw UsageError(option + ": " + path + ": unknown image type '" + extension + "' (use .png or .svg)");
  }
}

void check_output_rows(const std::string& what, double rows) {
  if (!(rows >= 0 && rows <= static_cast<double>(io::kMaxCsvRows))) {
    char text[64];
    std::snprintf(text, sizeof text, "%.6g", rows);
    throw UsageError(what + " gives " + text + " rows, above the limit of " + std::to_string(io::kMaxCsvRows) +
                     " (the CSV row cap, docs/robustness.md)");
  }
}

void write_table(const io::CsvTable& table, const std::string& path) {
  if (path.empty() || path == "-") {
    io::write_csv(table, std::cout);
    std::cout.flush();
    if (!std::cout) throw io::CsvError("<stdout>", "write error");
  } else {
    io::write_csv(table, path);
  }
}

int report_row_failures(const std::string& command, const io::TableResult& result,
                        const std::string& out_path) {
  constexpr std::size_t kListed = 50;
  const std::size_t failed = result.failures.size();
  for (std::size_t k = 0; k < failed && k < kListed; ++k) {
    std::cerr << "row " << result.failures[k].row << ": " << result.failures[k].reason << "\n";
  }
  if (failed == 0) return kExitOk;
  const std::string where = out_path.empty() || out_path == "-" ? "the output" : out_path;
  std::cerr << command << ": " << failed << " of " << result.table.row_count() << " rows failed"
            << (failed > kListed ? " (first " + std::to_string(kListed) + " listed)" : "")
            << "; marked reachable = 0 with NaN results in " << where << "\n";
  return kExitRowsFailed;
}

const char* mechanism_name(io::Mechanism mechanism) {
  return mechanism == io::Mechanism::kLinearDelta3 ? "linear_delta3" : "prs3";
}

void check_start_pose(const prs3::Parameters<double>& parameters, const Vec3<double>& q, const std::string& option) {
  const prs3::Model<double> model(parameters);
  prs3::Configuration<double> config;
  prs3::VelocityKinematics<double> vel;
  const prs3::WorkspaceCheck check = prs3::check_pose(model, q, config, vel);
  if (check.reason == prs3::Reachability::kReachable) return;
  char pose[160];
  std::snprintf(pose, sizeof pose, "(z, alpha, beta) = (%.6g m, %.6g rad, %.6g rad)", q[0], q[1], q[2]);
  throw UsageError(option + ": the start pose " + pose + " is outside the workspace: " + prs3::describe(check) +
                   " (angles are rad unless written with deg, e.g. 5deg)");
}

}  // namespace pkm::app
