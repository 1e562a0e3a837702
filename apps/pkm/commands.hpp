#pragma once
/// \file commands.hpp
/// The `pkm` subcommands: each adds its options to the CLI11 app and returns
/// the function that runs it. Commands are thin (STYLE.md §15): parse, call
/// pkm_io, write outputs. Exit codes: 0 every row succeeded, 1 some rows
/// failed (reported on stderr, marked in the output), 2 usage or input error.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "pkm/io/kinematics_table.hpp"
#include "pkm/io/robot_file.hpp"

namespace pkm::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRowsFailed = 1;
inline constexpr int kExitUsage = 2;

/// A bad argument the parser could not catch (e.g. a malformed range).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Command {
  CLI::App* app{nullptr};
  std::function<int()> run;
};

Command add_ik_command(CLI::App& pkm);
Command add_fk_command(CLI::App& pkm);
Command add_workspace_command(CLI::App& pkm);
Command add_urdf_command(CLI::App& pkm);  ///< model_export.cpp
Command add_mjcf_command(CLI::App& pkm);  ///< model_export.cpp
Command add_id_command(CLI::App& pkm);
Command add_traj_command(CLI::App& pkm);
Command add_ici_command(CLI::App& pkm);
Command add_sim_command(CLI::App& pkm);
Command add_drive_sim_command(CLI::App& pkm);
Command add_run_command(CLI::App& pkm);
Command add_can_scan_command(CLI::App& pkm);        ///< can_scan.cpp
Command add_check_command(CLI::App& pkm);           ///< check.cpp
Command add_info_command(CLI::App& pkm);            ///< info.cpp
Command add_firmware_header_command(CLI::App& pkm);  ///< firmware_header.cpp
#ifdef PKM_HAVE_IDENT
Command add_excite_command(CLI::App& pkm);    ///< ident.cpp
Command add_identify_command(CLI::App& pkm);  ///< ident.cpp
#endif

/// Text for --robot's help.
inline constexpr const char* kRobotHelp =
    "robot file (YAML), or the name of one shipped in config/robots (e.g. huang2025; an unknown name "
    "lists them)";

/// The last line of a help footer: the exit codes of a command whose output
/// has rows that can fail one by one (ik, fk, id).
inline constexpr const char* kRowExitCodes =
    "Exit codes: 0 every row succeeded, 1 some rows failed (listed on stderr, marked reachable = 0),\n"
    "2 usage or input error.";

/// `robot` if it names a file; else, for a bare name, <dir>/<name>.yaml in the
/// shipped robot directories when that exists; else `robot` unchanged (so
/// load_robot reports it).
std::string resolve_robot_path(const std::string& robot);

/// The shipped robot directories (source tree, install prefix) where a run
/// file's bare robot name is looked up.
std::vector<std::string> shipped_robot_dirs();


/// Loads the robot named by --robot (throws RobotFileError). A bare name that
/// is neither a file nor a shipped robot is a UsageError naming the closest
/// shipped robot and listing them all.
io::RobotDescription load_robot_argument(const std::string& robot);

/// Refuses (UsageError naming `option`) an output path that cannot be written,
/// before any work: a directory, a missing or unwritable parent directory,
/// and "-" unless `stdout_allowed`. Commands that compute for a while
/// (identify, excite, sim, run) check their outputs first.
void check_output_path(const std::string& option, const std::string& path, bool stdout_allowed);

/// check_output_path for a picture, and its type: .png or .svg (what
/// io::plot_lines and io::plot_heat_map draw), before any work.
void check_plot_path(const std::string& option, const std::string& path);

/// Refuses a 3-PRS start pose q = (z [m], α [rad], β [rad]) outside the
/// robot's workspace (prs3::check_pose: geometry, stroke, rod angle limit,
/// conditioning), naming `option`, the pose and the reason, before any work.
void check_start_pose(const prs3::Parameters<double>& parameters, const Vec3<double>& q, const std::string& option);

/// Refuses (UsageError) work whose output would have more rows than a CSV
/// may (io::kMaxCsvRows, docs/robustness.md): `rows` computed by the caller
/// in double (duration × rate + 1, or a grid's product), so an overflowing or
/// NaN count is refused too. `what` names the options, e.g. "--duration × --rate".
void check_output_rows(const std::string& what, double rows);

/// Writes `table` to `path`, or to stdout when `path` is empty or "-".
void write_table(const io::CsvTable& table, const std::string& path);

/// Prints "row N: reason" for each failure on stderr (the first 50, then a
/// count) and returns the exit code: 0 when none failed, else 1.
int report_row_failures(const std::string& command, const io::TableResult& result,
                        const std::string& out_path);

const char* mechanism_name(io::Mechanism mechanism);

}  // namespace pkm::app
