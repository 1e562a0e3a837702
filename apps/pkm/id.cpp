/// \file id.cpp
/// `pkm id`: inverse dynamics with joint reactions and friction of every row
/// of a trajectory file; `pkm traj`: the analytic trajectories the paper
/// reproductions feed it.

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/dynamics_table.hpp"
#include "pkm/io/robot_summary.hpp"

namespace pkm::app {

namespace {

struct IdOptions {
  std::string robot;
  std::string in;
  std::string out;
  std::string friction{"on"};
  std::optional<double> payload_kg;
};

struct TrajOptions {
  std::string kind;
  double duration_s{0};
  double rate_hz{0};
  std::string robot;  ///< optional: z is offset by this robot's home height
  std::string out;
};

}  // namespace

Command add_id_command(CLI::App& pkm) {
  auto options = std::make_shared<IdOptions>();
  CLI::App* id = pkm.add_subcommand(
      "id", "Inverse dynamics: drive forces, motor torques, joint reactions and friction (prs3)");
  id->add_option("--robot", options->robot, kRobotHelp)->required();
  id->add_option("--in", options->in, "trajectory CSV (see below; pkm traj writes one)")->required();
  id->add_option("--out", options->out, "output CSV (stdout when omitted or -)");
  id->add_option("--friction", options->friction,
                 "on: the robot file's friction section (default; a file without one is frictionless); off or "
                 "none: frictionless")
      ->check(CLI::IsMember({"on", "off", "none"}));
  id->add_option("--payload", options->payload_kg,
                 "payload mass in kg, replacing payload.mass of the robot file (at payload.com)");
  id->footer(
      "Needs z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta (m, rad, per s, per s^2);\n"
      "other columns (t, ...) are kept first, in order. Adds, for legs i = 1..3:\n"
      "  Fi     N    drive force on slider i along +Z (incl. reflected rotor inertia)\n"
      "  taui   N.m  motor torque F P/(2 pi eta) (Huang 2025 eq. (56))\n"
      "  Pi     N    |f_P| on slider i from its column (normal to the guide)\n"
      "  Ri     N    |f_R| on rod i from slider i at the R joint\n"
      "  Si     N    |f_S| on the platform from rod i at the S joint\n"
      "  MPi    N.m  |m_P| couple on slider i from its column\n"
      "  MRi    N.m  |m_R| couple on rod i from slider i\n"
      "  fricPi N    guide friction force on slider i along +Z (signed)\n"
      "  fricRi N.m  hinge friction torque on rod i about its hinge axis (signed)\n"
      "  fricSi N.m  |ball friction couple| on the platform from rod i\n"
      "  friction_iterations, friction_converged (1/0), reachable (1/0).\n"
      "Newton-Euler with load-dependent friction iterated to a fixed point (Chen 2021\n"
      "eq. (36)-(52)). Unreachable rows get reachable = 0, NaN results and 'row N: reason'\n"
      "on stderr.\n"
      "Exit codes: 0 every row succeeded, 1 some rows failed, 2 usage or input error.");
  return {id, [options]() {
            const io::RobotDescription robot = load_robot_argument(options->robot);
            if (robot.mechanism != io::Mechanism::kPrs3) {
              throw UsageError(robot.source_path + " is a " + mechanism_name(robot.mechanism) +
                               ": pkm id supports prs3 robots only");
            }
            io::InverseDynamicsOptions id_options;
            id_options.friction = options->friction == "on";
            id_options.payload_mass_kg = options->payload_kg;
            if (options->payload_kg && !(std::isfinite(*options->payload_kg) && *options->payload_kg >= 0)) {
              throw UsageError("--payload: must be a finite mass >= 0 kg");
            }
            const io::CsvTable trajectory = io::read_csv(options->in);
            const io::TableResult result =
                io::compute_inverse_dynamics_table(robot, trajectory, id_options);
            write_table(result.table, options->out);
            const io::CsvTable& table = result.table;
            const std::size_t converged = table.column("friction_converged");
            const std::size_t reachable = table.column("reachable");
            std::size_t not_converged = 0;
            for (const std::vector<double>& row : table.rows) {
              if (row[reachable] == 1.0 && row[converged] == 0.0) ++not_converged;
            }
            if (not_converged > 0) {
              std::cerr << "pkm id: warning: the friction iteration did not converge in "
                        << not_converged << " rows (friction_converged = 0)\n";
            }
            return report_row_failures("pkm id", result, options->out);
          }};
}

Command add_traj_command(CLI::App& pkm) {
  auto options = std::make_shared<TrajOptions>();
  CLI::App* traj = pkm.add_subcommand(
      "traj", "Analytic test trajectories (pose, rates, accelerations) for pkm id");
  traj->add_option("--kind", options->kind, "chen2021 or id1")
      ->required()
      ->check(CLI::IsMember({"chen2021", "id1"}));
  traj->add_option("--duration", options->duration_s, "duration T in s (samples t = 0 .. T)")
      ->required();
  traj->add_option("--rate", options->rate_hz, "sample rate in Hz")->required();
  traj->add_option("--robot", options->robot,
                   "3-PRS robot whose home height z0 (pkm info) the trajectory is centred on: z = z0 + "
                   "the kind's z (without it z0 = 0, which suits huang2025 and chen2021 only)");
  traj->add_option("--out", options->out, "output CSV (stdout when omitted or -)");
  traj->footer(
      "Columns t,z,alpha,beta,dz,dalpha,dbeta,ddz,ddalpha,ddbeta (s, m, rad), derivatives\n"
      "analytic; rows t_k = k/rate for k = 0 .. round(T rate).\n"
      "  chen2021: alpha = 0.3 sin(0.4 pi t), beta = 0.3 cos(0.4 pi t), z = 0 (Chen 2021 eq. (1))\n"
      "  (--robot R adds R's home height z0 to z: a trajectory pkm id --robot R can follow)\n"
      "  id1:      z = 0.02 sin(pi t), alpha = 0.1 sin(0.4 pi t), beta = 0.1 cos(0.4 pi t) - 0.1\n"
      "            (the reference table test/data/ID1.csv)\n"
      "Units: t (s); z (m), alpha, beta (rad); dz (m/s), dalpha, dbeta (rad/s); ddz (m/s^2),\n"
      "ddalpha, ddbeta (rad/s^2).\n"
      "Exit codes: 0 written, 2 usage or input error.");
  return {traj, [options]() {
            check_output_rows("--duration × --rate", options->duration_s * options->rate_hz + 1);
            double z0_m = 0;  // the home height of --robot, checked before any work
            if (!options->robot.empty()) {
              const io::RobotDescription robot = load_robot_argument(options->robot);
              if (robot.mechanism != io::Mechanism::kPrs3) {
                throw UsageError("--robot: " + robot.source_path + " is a " + mechanism_name(robot.mechanism) +
                                 "; pkm traj writes 3-PRS poses (z, alpha, beta)");
              }
              z0_m = io::summarize_robot(robot).home_pose[0];
            }
            io::CsvTable table;
            try {
              table = io::generate_trajectory(io::parse_trajectory_kind(options->kind),
                                              options->duration_s, options->rate_hz);
            } catch (const std::invalid_argument& e) {
              throw UsageError(e.what());
            }
            if (z0_m != 0) {
              for (std::size_t c = 0; c < table.columns.size(); ++c) {
                if (table.columns[c] != "z") continue;
                for (auto& row : table.rows) row[c] += z0_m;
              }
            }
            write_table(table, options->out);
            return kExitOk;
          }};
}

}  // namespace pkm::app
