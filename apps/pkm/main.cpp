/// \file main.cpp
/// `pkm`: the pkmcore command-line tool. One binary, one subcommand per task.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "pkm/io/closest_name.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/plot.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/runs/run_setup_error.hpp"

#ifndef PKM_VERSION
#define PKM_VERSION "unknown"
#endif

namespace {

/// Every long name of `app`'s options ("--robot", ...) and "--help".
std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names{"--help"};
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  }
  return names;
}

/// "Did you mean" lines for a command line the parser refused: an unknown
/// subcommand, or an unknown --option of the subcommand given (issue #16).
std::string usage_hints(CLI::App& pkm, int argc, char** argv) {
  if (argc < 2) return {};
  const std::string first = argv[1];
  if (first.empty() || first[0] == '-') return {};
  std::vector<std::string> subcommands;
  for (const CLI::App* sub : pkm.get_subcommands({})) subcommands.push_back(sub->get_name());
  CLI::App* sub = nullptr;
  try {
    sub = pkm.get_subcommand(first);
  } catch (const CLI::OptionNotFound&) {
    const std::string guess = pkm::io::closest_name(first, subcommands);
    std::string list;
    for (const std::string& name : subcommands) list += (list.empty() ? "" : ", ") + name;
    return "subcommands: " + list + "\npkm: no subcommand '" + first + "'" +
           (guess.empty() ? "" : "; did you mean 'pkm " + guess + "'?") + "\n";
  }
  std::string hints;
  const std::vector<std::string> names = option_names(*sub);
  for (int k = 2; k < argc; ++k) {
    std::string token = argv[k];
    if (token.rfind("--", 0) != 0 || token == "--") continue;  // values, '-', negative numbers
    token = token.substr(0, token.find('='));
    bool known = false;
    for (const std::string& name : names) known = known || name == token;
    if (known) continue;
    const std::string guess = pkm::io::closest_name(token, names);
    hints += "pkm " + first + ": no option '" + token + "'" +
             (guess.empty() ? "" : "; did you mean '" + guess + "'?") + " (pkm " + first + " --help lists them)\n";
  }
  return hints;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App pkm{"pkm: kinematics, dynamics and control of parallel kinematic machines (pkmcore)",
               "pkm"};
  pkm.set_version_flag("--version", "pkm (pkmcore) " PKM_VERSION);
  pkm.require_subcommand(1);
  // Inherited by a subcommand that states no exit codes of its own.
  pkm.footer("Exit codes: 0 done, 2 usage or input error.");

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
  pkm.footer(
      "One vocabulary (docs/cli.md): --robot names a robot file or a shipped robot; a bare angle is\n"
      "in rad and a 'deg' suffix means degrees (20deg); ranges are START:STOP:N. Each subcommand's\n"
      "--help lists its CSV columns with their units and its exit codes (2: usage or input error).");

  try {
    pkm.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      (void)pkm.exit(e);  // --help, --version
      return pkm::app::kExitOk;
    }
    // An unknown subcommand or option is the error to report: CLI11 reports it
    // as what it then misses ("--robot is required", "A subcommand is
    // required"), which would send the user after the wrong thing. Without an
    // unknown name, CLI11's own message.
    const std::string hints = usage_hints(pkm, argc, argv);
    if (hints.empty()) (void)pkm.exit(e);
    std::cerr << hints;
    return pkm::app::kExitUsage;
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
