/// \file sim.cpp
/// `pkm sim`: open-loop forward dynamics of a 3-PRS (IDA on the GGL DAE or
/// RK4 on the minimal ODE, docs/forward-dynamics.md), output every period.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "values.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/plot.hpp"
#include "pkm/sim/force_table.hpp"
#include "pkm/sim/open_loop.hpp"

namespace pkm::app {

namespace {

struct SimOptions {
  std::string robot;
  double duration_s{0};
  std::string out;
  double gravity{0};
  bool gravity_given{false};
  std::vector<double> force;
  std::string force_csv;
  std::string friction{"off"};
  double payload_kg{0};
  std::string start{"0,0,0"};
  std::string start_rates{"0,0,0"};
  std::string method{"ida"};
  double rtol{1e-10};
  int substeps{1};
  std::string plot;
};

/// F(t) from a t,F1,F2,F3 table (sim/force_table.hpp: linear interpolation, held at the ends).
sim::ForceTable read_force_table(const std::string& path) {
  const io::CsvTable table = io::read_csv(path);
  const std::vector<std::size_t> cols = table.columns_of({"t", "F1", "F2", "F3"});
  sim::ForceTable out;
  for (std::size_t k = 0; k < table.row_count(); ++k) {
    const auto& row = table.rows[k];
    if (!std::isfinite(row[cols[0]])) {
      throw io::CsvError(path, "row " + std::to_string(k + 1) + ": column 't' is not finite");
    }
    if (!out.t_s.empty() && !(row[cols[0]] > out.t_s.back())) {
      throw io::CsvError(path, "row " + std::to_string(k + 1) + ": column 't' must increase strictly (got " +
                                   io::format_csv_number(row[cols[0]]) + " after " +
                                   io::format_csv_number(out.t_s.back()) + ")");
    }
    out.t_s.push_back(row[cols[0]]);
    out.force_N.emplace_back(row[cols[1]], row[cols[2]], row[cols[3]]);
    if (!out.force_N.back().allFinite()) {
      throw io::CsvError(path, "row " + std::to_string(k + 1) + ": non-finite force");
    }
  }
  if (out.t_s.empty()) throw io::CsvError(path, "no rows");
  return out;
}

Vec3<double> three(const std::vector<double>& v, const char* option) {
  if (v.size() != 3) throw UsageError(std::string(option) + " needs three comma-separated values");
  return {v[0], v[1], v[2]};
}

}  // namespace

Command add_sim_command(CLI::App& pkm) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sim = pkm.add_subcommand("sim", "Open-loop forward dynamics of a 3-PRS (IDA DAE or RK4 ODE)");
  sim->add_option("--robot", o->robot, kRobotHelp)->required();
  sim->add_option("--duration", o->duration_s, "simulated time, s")->required()->check(CLI::PositiveNumber);
  sim->add_option("--out", o->out, "trajectory CSV, one row per ms (stdout when -)")->required();
  sim->add_option("--gravity", o->gravity, "gravity magnitude along -Z, m/s² (overrides the robot file)")
      ->each([o](const std::string&) { o->gravity_given = true; });
  auto* force = sim->add_option("--force", o->force, "constant slider forces F1,F2,F3 in N (along +Z)")
                    ->delimiter(',')
                    ->expected(3);
  sim->add_option("--force-csv", o->force_csv, "slider forces t,F1,F2,F3 (linear interpolation, held at the ends)")
      ->excludes(force);
  sim->add_option("--friction", o->friction,
                  "on: the robot file's slider friction (its load-independent part); off or none: frictionless "
                  "(default off)")
      ->check(CLI::IsMember({"on", "off", "none"}));
  sim->add_option("--payload", o->payload_kg,
                  "point mass added at the platform centre, kg, on top of the robot file's payload (pkm id "
                  "--payload replaces that payload's mass instead)")->check(CLI::NonNegativeNumber);
  sim->add_option("--start", o->start, "start pose z,alpha,beta (m, rad; suffix deg for degrees, e.g. 0,5deg,0)");
  sim->add_option("--start-rates", o->start_rates, "start rates dz,dalpha,dbeta (m/s, rad/s)");
  sim->add_option("--method", o->method, "ida (GGL DAE, SUNDIALS IDA) or ode (RK4, minimal coordinates)")
      ->check(CLI::IsMember({"ida", "ode"}));
  sim->add_option("--rtol", o->rtol, "IDA relative tolerance")->check(CLI::PositiveNumber);
  sim->add_option("--substeps", o->substeps, "RK4 steps per 1 ms (ode)")->check(CLI::PositiveNumber);
  sim->add_option("--plot", o->plot, "picture of z (m) and alpha, beta (rad) over time, one panel per unit "
                                     "(.png or .svg)");
  sim->footer(
      "Forces act as a continuous function of time inside the integrator (constant, or the\n"
      "CSV interpolated linearly); the state is written every 1 ms. Columns (units): t (s),\n"
      "z (m), alpha, beta (rad), x, y (m), gamma (rad), h1,h2,h3 (m), dh1,dh2,dh3 (m/s),\n"
      "constraint_residual (m), kinetic_energy, potential_energy, work (J).\n"
      "Exit codes: 0 ok, 1 the simulation failed (status on stderr; rows up to the failure\n"
      "written), 2 usage or input error.");
  return {sim, [o]() {
            const Vec3<double> start_q =
                parse_triple(o->start, "--start", {Quantity::kLength, Quantity::kAngle, Quantity::kAngle});
            const Vec3<double> start_qd = parse_triple(o->start_rates, "--start-rates",
                                                       {Quantity::kNumber, Quantity::kNumber, Quantity::kNumber});
            check_output_rows("--duration (one row per ms)", o->duration_s * 1000 + 1);
            check_output_path("--out", o->out, true);
            check_plot_path("--plot", o->plot);
            const io::RobotDescription robot = load_robot_argument(o->robot);
            if (robot.mechanism != io::Mechanism::kPrs3) {
              throw UsageError(robot.source_path + ": pkm sim supports prs3 robots only (this one is " +
                               mechanism_name(robot.mechanism) + ")");
            }
            check_start_pose(robot.prs3, start_q, "--start");
            prs3::Parameters<double> p = robot.prs3;
            if (o->gravity_given) {
              // Checked, not ignored (issue #18, defect 10: nan was ignored, inf a start failure).
              if (!std::isfinite(o->gravity) || std::abs(o->gravity) > 1000) {
                throw UsageError("--gravity must be a finite magnitude within ±1000 m/s², got " +
                                 std::to_string(o->gravity));
              }
              p.gravity_W = Vec3<double>(0, 0, -o->gravity);
            }
            sim::ForceFunction force_fn;
            if (!o->force_csv.empty()) {
              auto table = std::make_shared<sim::ForceTable>(read_force_table(o->force_csv));
              force_fn = [table](double t) { return sim::interpolate_force(*table, t); };
            } else {
              const Vec3<double> F = o->force.empty() ? Vec3<double>::Zero() : three(o->force, "--force");
              force_fn = [F](double) { return F; };
            }
            sim::OpenLoopOptions opt;
            opt.duration_s = o->duration_s;
            opt.start_q = start_q;
            opt.start_qd = start_qd;
            opt.plant.method = o->method == "ode" ? sim::Method::kOde : sim::Method::kIda;
            opt.plant.ida.rtol = o->rtol;
            opt.plant.ode.substeps = o->substeps;
            opt.plant.friction = o->friction == "on";
            opt.plant.payload_kg = o->payload_kg;
            opt.plant.encoder_noise = false;
            opt.plant.clamp_force = false;  // open loop: the forces as given

            io::CsvTable table;
            table.source = o->out;
            table.columns = sim::open_loop_columns();
            table.rows.reserve(static_cast<std::size_t>(o->duration_s / 1e-3) + 2);
            ProgressLine progress("pkm sim");
            const sim::OpenLoopSummary sum =
                sim::simulate_open_loop(p, opt, force_fn, [&](const sim::MechanismState& s, double work) {
                  if (progress.enabled() && table.rows.size() % 64 == 0) {
                    char detail[64];
                    std::snprintf(detail, sizeof detail, "t = %.2f of %.2f s", s.t_s, o->duration_s);
                    progress.update(s.t_s / o->duration_s, detail);
                  }
                  const auto row = sim::open_loop_row(s, work);
                  table.rows.emplace_back(row.begin(), row.end());
                });
            progress.finish();
            write_table(table, o->out);
            std::ostream& info = (o->out == "-" ? std::cerr : std::cout);
            char line[512];
            std::snprintf(line, sizeof line,
                          "pkm sim: %s, method %s, %ld periods of 1 ms (t_end %.6g s), %ld integrator steps\n",
                          robot.name.c_str(), o->method.c_str(), sum.periods, sum.t_end_s, sum.integrator_steps);
            info << line;
            if (opt.plant.method == sim::Method::kIda) {
              std::snprintf(line, sizeof line,
                            "  IDA: %ld residual evaluations, %ld Jacobians, %ld error-test failures\n",
                            sum.ida.residual_evaluations, sum.ida.jacobian_evaluations,
                            sum.ida.error_test_failures);
              info << line;
            }
            std::snprintf(line, sizeof line, "  max constraint residual %.3e m, max |Phi_s v| %.3e m/s\n",
                          sum.max_constraint_residual_m, sum.max_velocity_residual_m_s);
            info << line;
            if (sum.conservative) {
              std::snprintf(line, sizeof line,
                            "  energy T + V - W: drift %.3e J (%.3e of max kinetic energy %.3e J)\n",
                            sum.max_energy_drift_J, sum.energy_drift_relative, sum.max_kinetic_J);
            } else {
              std::snprintf(line, sizeof line, "  energy: not conservative (%s), drift not checked\n",
                            sum.end_stop_contact ? "end-stop contact" : "friction on");
            }
            info << line;
            std::snprintf(line, sizeof line, "  wall time %.3f s, real-time factor %.0f\n", sum.wall_time_s,
                          sum.real_time_factor);
            info << line;
            if (!o->plot.empty()) {
              io::LinePlot plot;
              plot.title = robot.name + " open loop (" + o->method + ")";
              plot.x_column = "t";
              plot.x_label = "t [s]";
              plot.panels = {{{"z"}, "z [m]"}, {{"alpha", "beta"}, "alpha, beta [rad]"}};  // one panel per unit
              const io::PlotResult r = io::plot_lines(table, plot, o->plot);
              if (!r.rendered) std::cerr << "pkm sim: warning: no picture: " << r.message << "\n";
            }
            if (sum.status != sim::SimStatus::kOk && sum.status != sim::SimStatus::kSliderEndStop) {
              std::cerr << "pkm sim: stopped at t = " << sum.t_end_s << " s: " << sim::to_string(sum.status) << "\n";
              return kExitRowsFailed;
            }
            if (sum.end_stop_contact || sum.status == sim::SimStatus::kSliderEndStop) {
              const sim::EndStopParameters& stop = opt.plant.ode.end_stops;  // ode and ida: the same defaults
              std::snprintf(line, sizeof line,
                            "pkm sim: warning: a slider reached its end stop (compliant stop: k = %.3g N/m, "
                            "Hunt-Crossley damping %.3g s/m; docs/robustness.md)\n",
                            stop.stiffness_N_per_m, stop.damping_s_per_m);
              std::cerr << line;
            }
            return kExitOk;
          }};
}

}  // namespace pkm::app
