/// \file run.cpp
/// `pkm run`: a closed-loop run from a run file (config/runs/*.yaml,
/// docs/control.md): the 1 kHz loop (pkm::rt) against the simulated plant
/// (pkm::sim) or, with --plant can --can URL, against three CiA 402 slider
/// drives over CAN (pkm::can: `pkm drive-sim` over socketcand, or a real bus;
/// docs/canopen.md), in lock-step or real time; one CSV row per cycle, a
/// summary on stdout, and the tracking plot. The run itself is assembled and
/// executed by pkm::runs (run_assembly.hpp); this file parses the flags and
/// prints.

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "progress.hpp"
#include "values.hpp"
#include "stop_signals.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/plot.hpp"
#include "pkm/rt/session.hpp"
#include "pkm/rt/telemetry_csv.hpp"
#include "pkm/rt/tracking_summary.hpp"
#include "pkm/runs/run_assembly.hpp"
#include "pkm/runs/run_config.hpp"

namespace pkm::app {

namespace {

struct RunArgs {
  std::string config;
  bool realtime{false};
  bool lockstep{false};
  std::optional<double> duration;
  std::string out;
  std::string plot;
  std::string virtual_input;
  std::string plant_method;
  std::string can_url;
  std::string bus_file;
};

void print_can_summary(const runs::CanRig& rig, const rt::SessionResult& res, bool realtime, bool stopped,
                       const Vec3<double>& q_start, const Vec3<double>& initial_pose) {
  const can::CanPlantCounters& c = rig.plant->counters();
  const can::CanopenMaster& m = rig.drives->master();
  const double deg = 180 / std::numbers::pi;
  std::printf("CAN plant: %s, bus %s, %s; start-up %.3f s (%llu SYNCs while enabling)\n", rig.url.c_str(),
              rig.bus.source.empty() ? "default (nodes 1-3, cst)" : rig.bus.source.c_str(),
              realtime ? "SYNC paced by the 1 kHz runner" : "lock-step (each SYNC waits for its TPDOs)",
              static_cast<double>(rig.startup.elapsed_us) * 1e-6,
              static_cast<unsigned long long>(rig.startup.syncs));
  for (int i = 0; i < m.axis_count(); ++i) {
    const can::DriveConfig& d = m.config().drives[i];
    std::printf("  slider %d: node %u, %s%s%s\n", i, unsigned{d.node_id}, std::string(can::to_string(d.mode)).c_str(),
                d.homing.method != 0 ? ", homed (0x6098 method " : "",
                d.homing.method != 0 ? (std::to_string(d.homing.method) + ")").c_str() : "");
  }
  if (rig.startup.checked) std::printf("  start-up check passed: the encoders give an assembled pose at the run's start\n");
  const Vec3<double>& Fh = rig.startup.hold_force_N;
  if (rig.startup.preloaded) {
    std::printf("  enabled holding the start pose: F = %.2f, %.2f, %.2f N (0x6072 = %u permille)\n", Fh[0], Fh[1],
                Fh[2], unsigned{m.config().drives[0].max_torque_permille});
  } else {
    std::printf("  enabled with zero torque (no holding force: forward kinematics failed on the encoders)\n");
  }
  std::printf("  start pose from the encoders: z %.4f mm, alpha %.4f deg, beta %.4f deg "
              "(run file initial_pose: z %.4f mm, alpha %.4f deg, beta %.4f deg)\n",
              q_start[0] * 1000, q_start[1] * deg, q_start[2] * deg, initial_pose[0] * 1000, initial_pose[1] * deg,
              initial_pose[2] * deg);
  std::printf("  %llu cycles, %llu SYNCs; dropped cycles: %llu (stale feedback %llu, at most %llu in a row of the %d "
              "allowed; TPDO wait timeouts %llu, skipped slots %llu)\n",
              static_cast<unsigned long long>(res.cycles), static_cast<unsigned long long>(c.syncs),
              static_cast<unsigned long long>(c.stale_reads + c.feedback_timeouts + res.schedule.skipped_slots),
              static_cast<unsigned long long>(c.stale_reads), static_cast<unsigned long long>(c.longest_stale_run),
              m.config().stale_limit_cycles, static_cast<unsigned long long>(c.feedback_timeouts),
              static_cast<unsigned long long>(res.schedule.skipped_slots));
  if (!realtime) {
    const auto& w = rig.plant->feedback_wait();
    auto us = [](rt::Nanoseconds ns) { return static_cast<double>(ns) * 1e-3; };
    std::printf("  SYNC -> last TPDO us: p50 %.0f  p99 %.0f  max %.0f; run wall time %.3f s\n",
                us(w.percentile(0.5)), us(w.percentile(0.99)), us(w.max()),
                static_cast<double>(res.wall_time_ns) * 1e-9);
  }
  const auto& mc = m.counters();
  std::printf("  master: %llu frames in, %llu tx failures, %llu EMCY, %llu foreign SYNCs, %llu later errors; drives %s "
              "after the run\n",
              static_cast<unsigned long long>(mc.frames_in), static_cast<unsigned long long>(mc.tx_failures),
              static_cast<unsigned long long>(mc.emcy), static_cast<unsigned long long>(mc.foreign_syncs),
              static_cast<unsigned long long>(mc.later_errors),
              stopped ? "in quick stop" : "NOT confirmed stopped");
}

/// `from_truth`: plot the plant truth (`<axis>_true`), else the estimate (`<axis>`: the CAN plant has no truth).
void draw_plots(const std::string& csv_path, const std::string& png, bool is_delta, bool from_truth) {
  io::CsvTable t = io::read_csv(csv_path);
  const std::array<std::string, 3> ax = is_delta ? std::array<std::string, 3>{"x", "y", "z"}
                                                 : std::array<std::string, 3>{"z", "alpha", "beta"};
  // Display units: mm for lengths, degrees for angles; one panel per axis
  // (their scales differ by orders of magnitude: z moves 450 mm, β 45°).
  std::vector<io::PlotPanel> tracking, errors;
  for (int i = 0; i < 3; ++i) {
    const bool angle = !is_delta && i > 0;
    const double s = angle ? 180 / std::numbers::pi : 1000;
    const std::string unit = angle ? "_deg" : "_mm";
    const std::size_t cq = t.column(from_truth ? ax[i] + "_true" : ax[i]), cr = t.column(ax[i] + "_ref");
    const std::size_t a = t.add_column(ax[i] + unit, 0), b = t.add_column(ax[i] + "_ref" + unit, 0);
    const std::size_t e = t.add_column("e_" + ax[i] + unit, 0);
    for (auto& row : t.rows) {
      row[a] = row[cq] * s;
      row[b] = row[cr] * s;
      row[e] = (row[cq] - row[cr]) * s;
    }
    const std::string label = ax[i] + (angle ? " [deg]" : " [mm]");
    tracking.push_back({{ax[i] + unit, ax[i] + "_ref" + unit}, label});
    errors.push_back({{"e_" + ax[i] + unit}, "e_" + label});
  }
  io::LinePlot p;
  const std::string what = from_truth ? "plant truth" : "estimate from the encoders";
  p.title = "tracking (" + what + " and reference)";
  p.x_column = "t";
  p.x_label = "t [s]";
  p.panels = tracking;
  p.height_px = 900;
  const io::PlotResult r1 = io::plot_lines(t, p, png);
  if (!r1.rendered) std::cerr << "pkm run: warning: plot not drawn: " << r1.message << "\n";
  std::string err_png = png;
  const auto dot = err_png.rfind('.');
  err_png.insert(dot == std::string::npos ? err_png.size() : dot, "-error");
  p.title = "tracking error, " + what + " − reference";
  p.panels = errors;
  const io::PlotResult r2 = io::plot_lines(t, p, err_png);
  if (!r2.rendered) std::cerr << "pkm run: warning: plot not drawn: " << r2.message << "\n";
  if (r1.rendered) std::cout << "plots: " << png << ", " << err_png << "\n";
}

void print_summary(const runs::RunConfig& cfg, const rt::SessionResult& res, const rt::TrackingSummary& ts,
                   bool is_delta, bool realtime) {
  const std::array<const char*, 3> ax = is_delta ? std::array<const char*, 3>{"x", "y", "z"}
                                                 : std::array<const char*, 3>{"z", "alpha", "beta"};
  std::printf("run %s: %s, %s controller, %llu cycles at %.0f Hz (%s)\n", cfg.name.c_str(),
              cfg.robot.name.c_str(), std::string(rt::to_string(cfg.loop.controller)).c_str(),
              static_cast<unsigned long long>(res.cycles), cfg.rate_hz, realtime ? "real time" : "lock-step");
  if (ts.from_truth()) {
    std::printf("tracking error (plant truth - reference):\n");
  } else if (ts.truth_count() == 0) {
    std::printf("tracking error (ESTIMATE from the encoders - reference; this plant reports no truth):\n");
  } else {
    std::printf("tracking error (plant truth - reference in %zu of %zu cycles, else estimate - reference):\n",
                ts.truth_count(), ts.count());
  }
  for (int i = 0; i < 3; ++i) {
    const bool angle = !is_delta && i > 0;
    const double s = angle ? 180 / std::numbers::pi : 1000;
    const char* u = angle ? "deg" : "mm";
    char settling[48];
    if (ts.settled()[i]) {
      std::snprintf(settling, sizeof settling, "settling %.3f s", ts.settling_time()[i]);
    } else {
      std::snprintf(settling, sizeof settling, "not settled");  // outside the band at the end (issue #16)
    }
    std::printf("  %-5s RMS %.4g %s  max %.4g %s  initial %.4g %s  %s (band %.3g %s)\n", ax[i], ts.rms()[i] * s, u,
                ts.max_abs()[i] * s, u, ts.initial_error()[i] * s, u, settling, ts.band()[i] * s, u);
  }
  std::printf("  settling time: the last time |e| leaves max(2 %% of |e(0)|, 0.01 mm / 0.0057 deg); not settled: "
              "outside it at the end\n");
  std::printf("peak |slider force| %.4g N, peak |motor torque| %.4g N·m (Huang 2025 eq. (56))\n", ts.peak_force(),
              ts.peak_torque());
  auto us = [](rt::Nanoseconds ns) { return static_cast<double>(ns) * 1e-3; };
  if (realtime) {
    const auto& w = res.wake_latency;
    std::printf("wake-up latency us: p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f\n", us(w.percentile(0.5)),
                us(w.percentile(0.99)), us(w.percentile(0.999)), us(w.max()));
  }
  const auto& c = res.compute;
  std::printf("cycle compute us:   p50 %.2f  p99 %.2f  p99.9 %.2f  max %.2f\n", us(c.percentile(0.5)),
              us(c.percentile(0.99)), us(c.percentile(0.999)), us(c.max()));
  std::printf("deadline misses: %llu late cycles, %llu skipped slots, %llu caught up; ring drops %llu of capacity %zu\n",
              static_cast<unsigned long long>(res.schedule.late_cycles),
              static_cast<unsigned long long>(res.schedule.skipped_slots),
              static_cast<unsigned long long>(res.schedule.caught_up),
              static_cast<unsigned long long>(res.ring_drops), res.ring_capacity);
  if (res.stop_reason != rt::kStopNone) {
    std::printf("SAFE STOP at t = %.3f s: reason bits 0x%x", res.stop_time_s, unsigned{res.stop_reason});
    for (std::uint16_t b = 1; b != 0 && b <= rt::kStopHighestBit; b = static_cast<std::uint16_t>(b << 1)) {
      if (res.stop_reason & b) std::printf(" [%s]", std::string(rt::stop_reason_name(b)).c_str());
    }
    if (!res.plant_fault.empty()) std::printf(" plant: %s", res.plant_fault.c_str());
    std::printf("\n");
  }
  if (realtime && !res.setup.steps.empty()) std::printf("real-time setup:\n%s", res.setup.to_string().c_str());
}

int run_command(const RunArgs& a) {
  const StopSignals signals;
  // Every flag is checked before the run file is read and long before the run (issue #16).
  if (a.realtime && a.lockstep) throw UsageError("--realtime and --lockstep exclude each other");
  if (!a.plot.empty() && a.out.empty()) {
    throw UsageError("--plot needs --out (the plot is drawn from the telemetry CSV)");
  }
  const bool can_plant = a.plant_method == "can";
  if (!can_plant && !a.can_url.empty()) throw UsageError("--can URL is used only with --plant can");
  if (!can_plant && !a.bus_file.empty()) throw UsageError("--bus FILE is used only with --plant can");
  runs::RunConfig cfg = runs::load_run_config(a.config, shipped_robot_dirs());
  if (can_plant && a.can_url.empty()) {
    // The link: --can, else the bus description's url (checked here, before any work).
    const std::string url = a.bus_file.empty() ? (cfg.bus ? cfg.bus->url : std::string())
                                               : runs::bus_for_run(cfg, a.bus_file).url;
    if (url.empty())
      throw UsageError("--plant can needs --can URL (socketcand://HOST:PORT[/CHANNEL], e.g. the port of "
                       "`pkm drive-sim --listen`, or socketcan://IFACE) or a bus description with url:");
  }
  if (a.duration) {
    if (const std::string why = runs::run_length_problem(*a.duration, cfg.rate_hz); !why.empty()) {
      throw UsageError("--duration: " + why);
    }
    cfg.duration_s = *a.duration;
  }
  if (!a.virtual_input.empty()) {
    if (cfg.loop.controller != rt::ControllerKind::kDecoupling) {
      throw UsageError("--virtual-input needs a decoupling controller");
    }
    cfg.loop.virtual_input = parse_triple(a.virtual_input, "--virtual-input",
                                          {Quantity::kNumber, Quantity::kNumber, Quantity::kNumber});
  }
  runs::RunOptions options;
  options.realtime = a.realtime;
  options.can_url = a.can_url;
  options.bus_file = a.bus_file;
  if (!a.plant_method.empty()) {
    if (a.plant_method == "ida") {
      options.plant = runs::PlantChoice::kIda;
    } else if (a.plant_method == "ode") {
      options.plant = runs::PlantChoice::kOde;
    } else if (can_plant) {
      options.plant = runs::PlantChoice::kCan;
    } else {
      throw UsageError("--plant must be ida, ode or can");
    }
  }
  if (can_plant && cfg.robot.mechanism != io::Mechanism::kPrs3) {
    throw UsageError("--plant can drives the three slider drives of a 3-PRS; " + cfg.robot.name + " is not one");
  }
  const bool realtime = a.realtime;
  const bool is_delta = cfg.robot.mechanism == io::Mechanism::kLinearDelta3;
  // IDA plant on a delta run: the run file's delta plant, as before.
  if (is_delta && (options.plant == runs::PlantChoice::kIda || options.plant == runs::PlantChoice::kOde)) {
    options.plant = runs::PlantChoice::kFromRunFile;
  }

  if (a.out == "-") throw UsageError("--out: give a file (the summary goes to stdout)");
  check_output_path("--out", a.out, false);
  check_plot_path("--plot", a.plot);
  options.stop_request = &g_stop_requested;
  const std::unique_ptr<runs::AssembledRun> run = runs::assemble_run(cfg, options);
  if (g_stop_requested.load()) {
    // Stopped during start-up (the drives may be enabled): quick stop, no run.
    if (runs::CanRig* rig = run->can_rig()) (void)runs::stop_can_rig(*rig);
    std::printf("stopped by signal %d before the run\n", g_stop_signal.load());
    return 128 + g_stop_signal.load();
  }

  // The telemetry goes to a temporary beside --out, renamed when the run is
  // over and every row was written: a crash, a kill or a full disk never
  // leaves an existing output empty or cut.
  const std::string csv_path = a.out.empty() ? a.out : a.out + ".partial";
  std::unique_ptr<rt::CsvRecordWriter> csv;
  if (!a.out.empty()) {
    csv = std::make_unique<rt::CsvRecordWriter>(csv_path, is_delta ? rt::delta_axis_names() : rt::prs3_axis_names());
  }
  rt::TrackingSummary summary;
  if (is_delta) summary = rt::TrackingSummary(Vec3<double>::Constant(1e-5), 0.02);
  Vec3<double> q_start = Vec3<double>::Constant(std::numeric_limits<double>::quiet_NaN());
  ProgressLine progress("pkm run");
  const double duration_s = cfg.duration_s;
  const runs::RunOutcome outcome = runs::execute_run(*run, [&](const rt::CycleRecord& r) {
    if (summary.count() == 0) q_start = r.q;
    summary.add(r);
    if (csv) csv->write(r);
    if (progress.enabled() && (r.cycle & 63) == 0) {
      char detail[64];
      std::snprintf(detail, sizeof detail, "t = %.2f of %.2f s", r.t_s, duration_s);
      progress.update(duration_s > 0 ? r.t_s / duration_s : 1.0, detail);
    }
  });
  progress.finish();
  const rt::SessionResult& res = outcome.session;
  if (csv) {
    const std::string write_error = csv->close();
    csv.reset();
    if (!write_error.empty()) {
      throw std::runtime_error(write_error + " (" + a.out + " is left as it was)");
    }
    if (std::rename(csv_path.c_str(), a.out.c_str()) != 0) {
      throw std::runtime_error(a.out + ": cannot rename the telemetry from " + csv_path + ": " + std::strerror(errno));
    }
  }
  print_summary(cfg, res, summary, is_delta, realtime);
  if (const runs::CanRig* rig = run->can_rig()) {
    print_can_summary(*rig, res, realtime, outcome.drives_stopped, q_start, cfg.initial_pose);
  }
  if (!a.out.empty()) std::printf("telemetry: %s (%zu rows)\n", a.out.c_str(), summary.count());
  if (!a.plot.empty()) draw_plots(a.out, a.plot, is_delta, summary.from_truth());
  if ((res.stop_reason & rt::kStopRequested) != 0 && g_stop_signal.load() != 0) {
    std::printf("stopped by signal %d\n", g_stop_signal.load());
    return 128 + g_stop_signal.load();
  }
  return res.stop_reason == rt::kStopNone ? kExitOk : kExitRowsFailed;
}

}  // namespace

Command add_run_command(CLI::App& pkm) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* app = pkm.add_subcommand(
      "run", "closed-loop run from a run file (config/runs/*.yaml): simulated plant, or drives over CAN");
  app->add_option("--config", args->config, "run file (docs/control.md)")->required()->check(CLI::ExistingFile);
  app->add_flag("--realtime", args->realtime, "periodic executor on CLOCK_MONOTONIC at the run's rate");
  app->add_flag("--lockstep", args->lockstep,
                "as fast as possible on the virtual time grid (default); --plant can: each SYNC waits for the "
                "drives' TPDOs");
  app->add_option("--duration", args->duration, "override the run file's duration, s");
  app->add_option("--out", args->out, "telemetry CSV, one row per cycle");
  app->add_option("--plot", args->plot, "tracking plot (.png/.svg; also <name>-error.png); needs --out");
  app->add_option("--virtual-input", args->virtual_input, "decoupling: v = z̈,α̈,β̈ (m/s², rad/s²), e.g. 1,0,0");
  app->add_option("--plant", args->plant_method,
                  "override plant.method: ida or ode (3-PRS simulation), or can: three CiA 402 slider drives "
                  "reached through --can, as --bus (or the run file's can:) describes them, else nodes 1-3 in CST");
  app->add_option("--can", args->can_url,
                  "CAN link for --plant can: socketcand://HOST:PORT[/CHANNEL] (e.g. pkm drive-sim) or "
                  "socketcan://IFACE");
  app->add_option("--bus", args->bus_file,
                  "bus description for --plant can (config/buses/*.yaml, docs/canopen.md): node ids, modes, "
                  "encoders, homing, limits; overrides the run file's can:")
      ->check(CLI::ExistingFile);
  app->footer(
      "The run file names its robot (robot:), its controller, trajectory and plant (docs/control.md).\n"
      "Telemetry columns (units; prs3 axes z,alpha,beta, delta x,y,z): t (s); <axis>_ref, <axis>,\n"
      "e_<axis>, <axis>_true (m or rad: reference, estimate, estimate - reference, plant truth);\n"
      "h1..h3, h1_ref..h3_ref (m); F1..F3 (N); tau1..tau3 (N.m); s1..s3 (sliding variable, m/s or\n"
      "rad/s; 0 for other laws); wake_latency_us, compute_us (us); limit_flags, stop_reason (bits);\n"
      "late (1/0), skipped_before (slots), cycle (count). Settling: 'not settled' when the error is\n"
      "outside its band at the end. A progress line (elapsed time, fraction) is shown on a terminal.\n"
      "Exit codes: 0 the run completed, 1 it ended in a safe stop, 2 usage or input error, 130 / 143 stopped by\n"
      "SIGINT / SIGTERM (the loop stops at the next cycle, the drives get their quick stop, whole rows are\n"
      "flushed, the summary is printed). --out is written to <out>.partial and renamed at the end.");
  return {app, [args] { return run_command(*args); }};
}

}  // namespace pkm::app
