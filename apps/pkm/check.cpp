/// \file check.cpp
/// `pkm check FILE…`: validates robot files, run files, bus descriptions and
/// EDS/DCF files without running anything — the loaders the other commands
/// use (io::load_robot, runs::load_run_config, runs::load_bus_description,
/// can::EdsFile::load), so a file `check` passes is one they accept, and a
/// file it refuses gets the same file:line message they would give.
/// The kind is taken from the file: .eds/.dcf an EDS; YAML with `axes:` a bus
/// description; with `trajectory:` or `controller:` a run file; else a robot
/// file (--as overrides).

#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pkm/can/eds.hpp"
#include "pkm/io/input_file.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/runs/bus_config.hpp"
#include "pkm/runs/run_config.hpp"

namespace pkm::app {
namespace {

struct CheckArgs {
  std::vector<std::string> files;
  std::string as;     ///< robot | run | bus | eds, or "" (from the file)
  std::string robot;  ///< the robot a bus file is read against (its actuator block)
};

std::string kind_of(const std::string& path) {
  const auto ext = [&](const char* e) { return path.size() > 4 && path.ends_with(e); };
  if (ext(".eds") || ext(".EDS") || ext(".dcf") || ext(".DCF")) return "eds";
  // A top-level key at the start of a line (the loaders then check everything).
  std::string text;
  try {
    text = "\n" + io::read_input_file(path, io::kMaxYamlFileBytes);
  } catch (const std::exception&) {
    return "robot";  // the robot loader names what is wrong with the file
  }
  if (text.find("\naxes:") != std::string::npos) return "bus";
  if (text.find("\ntrajectory:") != std::string::npos || text.find("\ncontroller:") != std::string::npos) return "run";
  return "robot";
}

/// One line on what a file holds when it is valid.
std::string check_one(const std::string& path, const std::string& kind, const CheckArgs& a) {
  char buf[256];
  if (kind == "eds") {
    const can::EdsFile eds = can::EdsFile::load(path);
    std::snprintf(buf, sizeof buf, "EDS of '%s' (%s), %zu objects", eds.product_name().c_str(),
                  eds.vendor_name().c_str(), eds.size());
    return buf;
  }
  if (kind == "bus") {
    runs::BusContext context;
    if (!a.robot.empty()) context.actuator = load_robot_argument(a.robot).prs3.actuator;
    context.cycle_us = 0;  // any SYNC period: no run to match
    const runs::BusDescription b = runs::load_bus_description(path, context);
    std::string axes;
    for (int i = 0; i < 3; ++i) {
      const can::DriveConfig& d = b.master.drives[i];
      axes += (i ? ", " : "") + std::string("slider ") + std::to_string(i) + ": node " + std::to_string(d.node_id) +
              " " + std::string(can::to_string(d.mode)) + (d.homing.method != 0 ? " homed" : "");
    }
    return "bus description, " + axes + (a.robot.empty() ? " (drive units of the default actuator: give --robot)" : "");
  }
  if (kind == "run") {
    const runs::RunConfig cfg = runs::load_run_config(path, shipped_robot_dirs());
    std::snprintf(buf, sizeof buf, "run file: robot %s, trajectory %s, %.6g s at %.6g Hz%s", cfg.robot.name.c_str(),
                  cfg.trajectory_type.c_str(), cfg.duration_s, cfg.rate_hz,
                  cfg.bus ? (", bus " + (cfg.bus->source.empty() ? std::string("inline") : cfg.bus->source)).c_str() : "");
    return buf;
  }
  const io::RobotDescription r = io::load_robot(path);
  return "robot file: " + r.name + " (" + (r.mechanism == io::Mechanism::kPrs3 ? "3-PRS" : "linear delta") + ")";
}

int run_check(const CheckArgs& a) {
  if (!a.as.empty() && a.as != "robot" && a.as != "run" && a.as != "bus" && a.as != "eds")
    throw UsageError("--as must be robot, run, bus or eds (got '" + a.as + "')");
  int failed = 0;
  for (const std::string& path : a.files) {
    const std::string kind = a.as.empty() ? kind_of(path) : a.as;
    try {
      const std::string what = check_one(path, kind, a);
      std::printf("%s: ok: %s\n", path.c_str(), what.c_str());
    } catch (const std::exception& e) {
      ++failed;
      std::fflush(stdout);
      std::fprintf(stderr, "%s: not valid as a %s file: %s\n", path.c_str(), kind.c_str(), e.what());
    }
  }
  std::fflush(stdout);
  return failed == 0 ? kExitOk : kExitRowsFailed;
}

}  // namespace

Command add_check_command(CLI::App& pkm) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* app = pkm.add_subcommand("check", "validate robot, run, bus and EDS files without running anything");
  app->add_option("files", args->files,
                  "files to check: robot .yaml (a URDF robot through the .yaml that names it, urdf: key), "
                  "run .yaml, bus .yaml, .eds/.dcf")
      ->required();
  app->add_option("--as", args->as, "the kind of every file: robot, run, bus or eds (default: from the file)");
  app->add_option("--robot", args->robot, std::string("for a bus file: the robot its drive units come from; ") + kRobotHelp);
  app->footer(
      "Each file is read by the loader the other commands use; a valid one gets a line 'FILE: ok: …' on stdout,\n"
      "an invalid one 'FILE: not valid as a KIND file: FILE:LINE: …' on stderr.\n"
      "Exit codes: 0 every file is valid, 1 some are not, 2 usage error.");
  return {app, [args] { return run_check(*args); }};
}

}  // namespace pkm::app
