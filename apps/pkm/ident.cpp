/// \file ident.cpp
/// `pkm excite`: an optimised excitation trajectory to record for
/// identification; `pkm identify`: inertial and friction parameters from a
/// motion log, written as a robot file (docs/identification.md). Both are thin
/// over pkm::ident (STYLE.md §15).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "pkm/ident/excitation.hpp"
#include "pkm/ident/identify.hpp"
#include "pkm/ident/motion_data.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/plot.hpp"
#include "pkm/io/robot_writer.hpp"

namespace pkm::app {

namespace {

struct ExciteOptions {
  std::string robot;
  double duration_s{0};
  std::string out;
  double rate_hz{1000};
  double period_s{10};
  int harmonics{5};
  int iterations{400};
  std::uint64_t seed{1};
};

struct IdentifyOptions {
  std::string robot;
  std::vector<std::string> log;
  std::vector<double> payload_kg;  ///< one per log (empty: the robot file's payload for every log)
  std::string out;
  std::string friction{"load"};
  std::string smoothing{"data"};
  std::string validate;
  std::string plot;
  bool huber{false};
  double cutoff_hz{20};
};

const prs3::Parameters<double>& prs3_robot(const io::RobotDescription& robot, const std::string& command) {
  if (robot.mechanism != io::Mechanism::kPrs3) {
    throw UsageError(robot.source_path + " is a " + mechanism_name(robot.mechanism) + ": " + command +
                     " supports prs3 robots only");
  }
  return robot.prs3;
}

/// A log read as identify reads it: forces (τ converted with the file's
/// screw lead and efficiency when the log has torques only, Huang 2025 eq. (56)).
struct LoadedLog {
  ident::MotionLog log;
  std::vector<ident::TaskSample> motion;
  std::vector<Vec3<double>> force_N;
};

LoadedLog load_log(const std::string& path, const prs3::Parameters<double>& robot,
                   const ident::FilterOptions& filter) {
  LoadedLog out;
  out.log = ident::read_motion_log(io::read_csv(path), robot, filter);
  out.motion = ident::compute_task_motion(prs3::Model<double>(robot), out.log);
  out.force_N = out.log.F;
  if (out.force_N.empty()) {
    const double gain = 2 * std::numbers::pi * robot.actuator.efficiency / robot.actuator.screw_lead_m;
    for (const Vec3<double>& tau : out.log.tau) out.force_N.push_back(gain * tau);
  }
  return out;
}

std::string format(const char* fmt, double v) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, fmt, v);
  return buffer;
}

void print_estimate(const ident::ParameterEstimate& e) {
  const double rel = e.relative_sigma();
  std::printf("  %-52s %13.6g %13.6g %11s %8s  %s\n", e.name.c_str(), e.initial, e.value,
              std::isfinite(e.sigma) ? format("%.3g", e.sigma).c_str() : "-",
              std::isfinite(rel) && std::isfinite(e.sigma) ? format("%.2f%%", 100 * rel).c_str() : "-",
              e.identifiable ? "yes" : "no");
}

void draw_force_plot(const LoadedLog& data, const std::vector<Vec3<double>>& predicted, const std::string& what,
                     const std::string& png) {
  io::CsvTable t;
  t.source = png;
  t.columns = {"t", "F1", "F1_model", "F2", "F2_model", "F3", "F3_model"};
  for (std::size_t r = 0; r < predicted.size(); ++r) {
    t.rows.push_back({data.log.t[r], data.force_N[r][0], predicted[r][0], data.force_N[r][1], predicted[r][1],
                      data.force_N[r][2], predicted[r][2]});
  }
  io::LinePlot p;
  p.title = "drive forces on " + what + ": measured and predicted by the identified robot (N)";
  p.x_column = "t";
  p.x_label = "t [s]";
  p.y_label = "F [N]";
  p.y_columns = {"F1", "F1_model", "F2", "F2_model", "F3", "F3_model"};
  const io::PlotResult r = io::plot_lines(t, p, png);
  if (r.rendered) {
    std::printf("plot: %s\n", png.c_str());
  } else {
    std::cerr << "pkm identify: warning: plot not drawn: " << r.message << "\n";
  }
}

}  // namespace

Command add_excite_command(CLI::App& pkm) {
  auto options = std::make_shared<ExciteOptions>();
  CLI::App* excite = pkm.add_subcommand(
      "excite", "Optimised excitation trajectory for identification (Fourier series, prs3)");
  excite->add_option("--robot", options->robot, kRobotHelp)->required();
  excite->add_option("--duration", options->duration_s, "duration T in s (rows t = 0 .. T)")
      ->required()
      ->check(CLI::PositiveNumber);
  excite->add_option("--out", options->out, "output trajectory CSV (stdout when -)")->required();
  excite->add_option("--rate", options->rate_hz, "sample rate in Hz (default 1000)")->check(CLI::PositiveNumber);
  excite->add_option("--period", options->period_s, "period of the Fourier series in s (default 10)")
      ->check(CLI::PositiveNumber);
  excite->add_option("--harmonics", options->harmonics, "harmonics per coordinate (default 5)")
      ->check(CLI::Range(1, 20));
  excite->add_option("--iterations", options->iterations, "optimiser steps, (1+1)-ES (default 400)")
      ->check(CLI::Range(0, 100000));
  excite->add_option("--seed", options->seed, "optimiser seed (default 1)");
  excite->footer(
      "q = (z, alpha, beta) = q0 + sum_k a_k/(k w) sin(k w t) - b_k/(k w) cos(k w t) around the\n"
      "central pose (Swevers 1997), coefficients optimised for the condition number of the\n"
      "column-scaled base regressor plus slider Coulomb and viscous columns, inside the workspace\n"
      "(check_pose) and |F| <= force_max (docs/identification.md §5).\n"
      "Columns (units): t (s), z (m), alpha, beta (rad), dz (m/s), dalpha, dbeta (rad/s), ddz\n"
      "(m/s^2), ddalpha, ddbeta (rad/s^2), h1..h3 (m), dh1..dh3 (m/s), ddh1..ddh3 (m/s^2):\n"
      "input for `pkm id --in` and a `pkm run` trajectory {type: csv, file: TRAJ.csv}.\n"
      "Exit codes: 0 in the workspace, 1 the force or workspace check failed, 2 usage or input error.");
  return {excite, [options]() {
            check_output_rows("--duration × --rate", options->duration_s * options->rate_hz + 1);
            check_output_path("--out", options->out, true);
            const io::RobotDescription robot = load_robot_argument(options->robot);
            const prs3::Model<double> model(prs3_robot(robot, "pkm excite"));
            ident::ExcitationOptions o;
            o.period_s = options->period_s;
            o.harmonics = options->harmonics;
            o.iterations = options->iterations;
            o.seed = options->seed;
            const ident::BaseParameters base = ident::compute_base_parameters(model);
            ProgressLine progress("pkm excite");
            o.progress = [&progress](int done, int total) {
              progress.update(double(done) / double(total),
                              std::to_string(done) + "/" + std::to_string(total) + " optimiser steps");
            };
            const ident::ExcitationResult r = ident::optimise_excitation(model, base, o);
            progress.finish();
            const io::CsvTable table =
                ident::sample_trajectory(model, r.trajectory, options->duration_s, options->rate_hz);
            write_table(table, options->out);
            std::FILE* info = options->out == "-" ? stderr : stdout;
            std::fprintf(info, "excitation for %s: %d harmonics, period %.4g s, %zu rows at %.6g Hz\n",
                         robot.name.c_str(), o.harmonics, o.period_s, table.row_count(), options->rate_hz);
            std::fprintf(info, "condition number (column-scaled base regressor + Coulomb + viscous): %.4g\n",
                         r.condition_number);
            std::fprintf(info, "workspace check (%d samples of one period, check_pose and |F| <= %.6g N): %s\n",
                         4 * o.evaluation_samples, model.parameters().limits.force_max_N,
                         r.in_workspace ? "inside" : "FAILED");
            const std::vector<double>& row0 = table.rows.front();
            std::fprintf(info, "start pose for a run file: initial_pose: {z: %.9g, alpha: %.9g, beta: %.9g}\n",
                         row0[1], row0[2], row0[3]);
            if (!r.in_workspace) {
              std::cerr << "pkm excite: the trajectory leaves the workspace or exceeds force_max over one period\n";
              return kExitRowsFailed;
            }
            return kExitOk;
          }};
}

Command add_identify_command(CLI::App& pkm) {
  auto options = std::make_shared<IdentifyOptions>();
  CLI::App* identify = pkm.add_subcommand(
      "identify", "Identify inertial and friction parameters from a motion log; writes a robot file (prs3)");
  identify->add_option("--robot", options->robot, std::string(kRobotHelp) + "; geometry and initial guess")
      ->required();
  identify->add_option("--log", options->log,
                       "motion log CSV (columns below; a pkm run log as-is); repeat for several logs of the "
                       "same machine")
      ->required();
  identify->add_option("--payload", options->payload_kg,
                       "payload mass in kg carried in each log, in --log order (KG[,KG...]; replaces payload.mass "
                       "of the robot file, at payload.com; default: the file's payload in every log)")
      ->delimiter(',');
  identify->add_option("--out", options->out, "identified robot file (YAML)")->required();
  identify->add_option("--friction", options->friction,
                       "friction model to identify: none (or off) | viscous (slider Coulomb + viscous) | load "
                       "(+ mu |reaction| at P, R, S; default, also 'on') | static (+ slider static level, "
                       "Stribeck)");
  identify->add_option("--smoothing-velocity", options->smoothing,
                       "where v_eps of the slider friction's tanh(dh/v_eps) comes from: data (chosen by the "
                       "stage-1 residual; default) | file (the robot file's)")
      ->check(CLI::IsMember({"data", "file"}));
  identify->add_option("--validate", options->validate, "held-out log: force RMS against the noise floor");
  identify->add_option("--plot", options->plot,
                       "measured vs predicted forces (.png/.svg; on the --validate log when given)");
  identify->add_flag("--huber", options->huber, "Huber loss on the normalised residuals (outliers in real logs)");
  identify->add_option("--cutoff", options->cutoff_hz,
                       "low-pass -3 dB frequency in Hz for derivatives the log lacks (default 20)")
      ->check(CLI::PositiveNumber);
  identify->footer(
      "Log columns: t, h1,h2,h3 (m) or enc1,enc2,enc3 (counts), F1,F2,F3 (N) or tau1,tau2,tau3\n"
      "(N.m), optional dh1..dh3, ddh1..ddh3; other columns are ignored. Missing derivatives:\n"
      "zero-phase 4th-order Butterworth and central differences (docs/identification.md §4).\n"
      "Stage 1 linear WLS on the base parameters, stage 2 Ceres on the full model; sigma from\n"
      "the covariance; 'identifiable' = sigma/|value| <= 30 %. The output keeps the robot's\n"
      "geometry and payload; use it as --robot anywhere (pkm id --friction on).\n"
      "Two logs with different payloads (--log A.csv --log B.csv --payload 0,30) separate the\n"
      "load-dependent slider friction from the Coulomb level when the guide load hardly varies\n"
      "along one motion, and identify the drive gain (screw efficiency) from torque logs.\n"
      "The robot file is written only when it loads (re-loaded before it replaces --out).\n"
      "Exit codes: 0 identified and written, 1 Ceres did not converge (file written) or the\n"
      "identified file does not load (nothing written; the loader's message), 2 usage or input error.");
  return {identify, [options]() {
            const auto t0 = std::chrono::steady_clock::now();
            // The outputs are checked before minutes of computation, not after.
            check_output_path("--out", options->out, false);
            check_plot_path("--plot", options->plot);
            const io::RobotDescription robot = load_robot_argument(options->robot);
            const prs3::Parameters<double>& guess = prs3_robot(robot, "pkm identify");
            ident::IdentificationOptions o;
            try {
              // One --friction vocabulary (docs/cli.md): on = the default model, off = none.
              const std::string model = options->friction == "on"    ? std::string("load")
                                        : options->friction == "off" ? std::string("none")
                                                                     : options->friction;
              o.friction = ident::parse_friction_model(model);
            } catch (const std::invalid_argument& e) {
              throw UsageError(std::string("--friction: ") + e.what());
            }
            o.huber = options->huber;
            o.smoothing_velocity = options->smoothing == "file" ? ident::SmoothingVelocitySource::kFromRobotFile
                                                                : ident::SmoothingVelocitySource::kFromData;
            ident::FilterOptions filter;
            filter.cutoff_hz = options->cutoff_hz;
            if (!options->payload_kg.empty() && options->payload_kg.size() != options->log.size()) {
              throw UsageError("--payload: " + std::to_string(options->payload_kg.size()) + " masses for " +
                               std::to_string(options->log.size()) + " logs (give one per --log)");
            }
            for (double m : options->payload_kg) {
              if (!(std::isfinite(m) && m >= 0)) throw UsageError("--payload: each mass must be finite and >= 0 kg");
            }
            // Each log's motion and measurements move into its Experiment; the
            // first log is kept whole for the plot when there is no held-out log.
            std::optional<LoadedLog> first_log;
            std::vector<ident::Experiment> experiments;
            std::string sources;
            bool filtered = false;
            for (std::size_t k = 0; k < options->log.size(); ++k) {
              LoadedLog loaded = load_log(options->log[k], guess, filter);
              filtered = filtered || loaded.log.derivatives_filtered;
              ident::Experiment e;
              e.payload = guess.payload;
              if (!options->payload_kg.empty()) e.payload.mass_kg = options->payload_kg[k];
              if (k == 0 && options->validate.empty()) {
                e.motion = loaded.motion;
                e.force_N = loaded.log.F;
                e.tau_Nm = loaded.log.tau;
                first_log = std::move(loaded);
              } else {
                e.motion = std::move(loaded.motion);
                e.force_N = std::move(loaded.log.F);
                e.tau_Nm = std::move(loaded.log.tau);
              }
              experiments.push_back(std::move(e));
              sources += (k ? ", " : "") + options->log[k];
              if (options->log.size() > 1) sources += format(" (payload %.6g kg)", experiments.back().payload.mass_kg);
            }
            std::optional<LoadedLog> held_out;
            if (!options->validate.empty()) held_out = load_log(options->validate, guess, filter);
            ProgressLine progress("pkm identify");
            if (progress.enabled()) {
              o.progress = [&progress](double fraction, const std::string& stage) { progress.update(fraction, stage); };
            }
            const ident::IdentificationResult r = ident::identify(guess, experiments, o);
            progress.finish();

            std::printf("identification of %s from %s: %d samples, friction model %s%s\n", robot.name.c_str(),
                        sources.c_str(), r.samples, ident::to_string(o.friction),
                        filtered ? format(", derivatives filtered (Butterworth 4, %.3g Hz, zero phase)",
                                          filter.cutoff_hz).c_str()
                                 : "");
            std::printf("condition number (column-scaled stage-1 regressor): %.4g\n", r.condition_number);
            std::printf("slider friction tanh(dh/v_eps): v_eps = %.4g m/s (%s; robot file %.4g m/s)\n",
                        r.smoothing_velocity_m_s,
                        o.smoothing_velocity == ident::SmoothingVelocitySource::kFromRobotFile ? "the robot file's"
                        : r.smoothing_velocity_resolved                                        ? "chosen from the data"
                                                                        : "from the data, at the end of its range",
                        guess.friction.prismatic.smoothing_velocity_m_s);
            std::printf("  %-52s %13s %13s %11s %8s  %s\n", "base parameter", "initial", "identified", "sigma",
                        "sigma/|v|", "identifiable");
            for (const ident::ParameterEstimate& e : r.base_estimates) print_estimate(e);
            if (!r.friction_estimates.empty()) {
              std::printf("  %-52s %13s %13s %11s %8s  %s\n", "friction", "initial", "identified", "sigma",
                          "sigma/|v|", "identifiable");
              for (const ident::ParameterEstimate& e : r.friction_estimates) print_estimate(e);
            }
            if (r.efficiency) print_estimate(*r.efficiency);
            if (!r.not_identifiable.empty()) {
              std::printf("not identifiable:\n");
              for (const std::string& s : r.not_identifiable) std::printf("  %s\n", s.c_str());
            }
            std::printf("noise sigma per axis (N): %.4g %.4g %.4g; residual RMS (N): %.4g %.4g %.4g\n",
                        r.noise_sigma_N[0], r.noise_sigma_N[1], r.noise_sigma_N[2], r.rms_residual_N[0],
                        r.rms_residual_N[1], r.rms_residual_N[2]);
            std::printf("Ceres: %d iterations, %s (%s)\n", r.ceres_iterations, r.converged ? "converged" : "NOT converged",
                        r.ceres_report.c_str());
            if (r.converged) {
              std::printf("physically consistent bodies: %s (miss %.3g sigma)\n",
                          r.physically_consistent ? "yes" : "no", r.consistency_miss_sigma);
            } else {
              std::printf("physically consistent bodies: not assessed (Ceres did not converge)\n");
            }

            std::ostringstream comment;
            comment << "identified by pkm identify from " << sources << " (" << r.samples
                    << " samples, friction model " << ident::to_string(o.friction) << ")\n"
                    << "initial guess and geometry: " << robot.source_path;
            // Written only when it loads with the loader every command uses
            // (save_robot re-loads a temporary before renaming it onto --out).
            try {
              io::save_robot(r.parameters, options->out, comment.str());
            } catch (const io::RobotFileError& e) {
              std::cerr << "pkm identify: the identified robot does not load as a robot file; nothing written: "
                        << e.what() << "\n";
              return kExitRowsFailed;
            }
            std::printf("robot file: %s (re-loaded by the robot-file loader)\n", options->out.c_str());

            std::vector<Vec3<double>> predicted;
            const LoadedLog& shown = held_out ? *held_out : *first_log;
            const Vec3<double> rms = ident::prediction_rms(r.parameters, shown.motion, shown.force_N, &predicted);
            if (held_out) {
              std::printf("held-out %s: force RMS (N) %.4g %.4g %.4g = %.3f %.3f %.3f x the noise floor\n",
                          options->validate.c_str(), rms[0], rms[1], rms[2], rms[0] / r.noise_sigma_N[0],
                          rms[1] / r.noise_sigma_N[1], rms[2] / r.noise_sigma_N[2]);
            }
            if (!options->plot.empty()) {
              draw_force_plot(shown, predicted, held_out ? options->validate : options->log.front(), options->plot);
            }
            const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::printf("runtime: stage 1 %.2f s, stage 2 %.2f s, covariance %.2f s, identify %.2f s, command %.2f s\n",
                        r.stage1_seconds, r.stage2_seconds, r.covariance_seconds, r.total_seconds, total);
            if (!r.converged) {
              std::cerr << "pkm identify: Ceres did not converge: " << r.ceres_report << "\n";
              return kExitRowsFailed;
            }
            return kExitOk;
          }};
}

}  // namespace pkm::app
