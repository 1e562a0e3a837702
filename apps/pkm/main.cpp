/// \file main.cpp
/// `pkm`: the pkmcore command-line tool. One binary, one subcommand per task.

#include <exception>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/plot.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/runs/run_setup_error.hpp"

#ifndef PKM_VERSION
#define PKM_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App pkm{"pkm: kinematics, dynamics and control of parallel kinematic machines (pkmcore)",
               "pkm"};
  pkm.set_version_flag("--version", "pkm (pkmcore) " PKM_VERSION);
  pkm.require_subcommand(1);
  pkm.footer(
      "Exit codes: 0 every row succeeded, 1 some rows failed (listed on stderr, marked\n"
      "reachable = 0 in the output), 2 usage or input error.");

  std::vector<pkm::app::Command> commands{
      pkm::app::add_ik_command(pkm), pkm::app::add_fk_command(pkm),
      pkm::app::add_workspace_command(pkm), pkm::app::add_urdf_command(pkm),
      pkm::app::add_id_command(pkm),        pkm::app::add_traj_command(pkm),
      pkm::app::add_ici_command(pkm),
      pkm::app::add_mjcf_command(pkm),
      pkm::app::add_sim_command(pkm),
      pkm::app::add_drive_sim_command(pkm),
      pkm::app::add_run_command(pkm),
      pkm::app::add_can_scan_command(pkm),
      pkm::app::add_check_command(pkm),
      pkm::app::add_info_command(pkm),
      pkm::app::add_firmware_header_command(pkm)};
#ifdef PKM_HAVE_IDENT
  commands.push_back(pkm::app::add_excite_command(pkm));
  commands.push_back(pkm::app::add_identify_command(pkm));
#endif

  try {
    pkm.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = pkm.exit(e);
    return code == 0 ? pkm::app::kExitOk : pkm::app::kExitUsage;
  }

  for (const pkm::app::Command& command : commands) {
    if (!command.app->parsed()) continue;
    const std::string name = "pkm " + command.app->get_name();
    try {
      return command.run();
    } catch (const pkm::io::RobotFileError& e) {
      std::cerr << name << ": robot file error: " << e.what() << "\n";
    } catch (const pkm::io::CsvError& e) {
      std::cerr << name << ": " << e.what() << "\n";
    } catch (const pkm::io::PlotError& e) {
      std::cerr << name << ": " << e.what() << "\n";
    } catch (const pkm::app::UsageError& e) {
      std::cerr << name << ": " << e.what() << "\n";
    } catch (const pkm::runs::RunSetupError& e) {
      std::cerr << name << ": " << e.what() << "\n";
    } catch (const std::exception& e) {
      std::cerr << name << ": error: " << e.what() << "\n";
    }
    return pkm::app::kExitUsage;
  }
  return pkm::app::kExitUsage;
}
