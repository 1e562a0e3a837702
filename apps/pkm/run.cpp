/// \file run.cpp
/// `pkm run`: a closed-loop simulated run from a run file (config/runs/*.yaml,
/// docs/control.md): the 1 kHz loop (pkm::rt) against the simulated plant
/// (pkm::sim for the 3-PRS, the projected-model RK4 plant for the delta), in
/// lock-step or real time; one CSV row per cycle, a summary on stdout, and
/// the tracking plot.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "pkm/io/csv.hpp"
#include "pkm/io/plot.hpp"
#include "pkm/io/run_config.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/rt/delta_loop.hpp"
#include "pkm/rt/delta_plant.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "pkm/rt/session.hpp"
#include "pkm/rt/sim_plant_adapter.hpp"
#include "pkm/rt/telemetry_csv.hpp"
#include "pkm/rt/tracking_summary.hpp"
#include "pkm/sim/plant.hpp"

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
};

Vec3<double> parse_vec3(const std::string& text, const std::string& option) {
  Vec3<double> v;
  std::stringstream ss(text);
  std::string item;
  int i = 0;
  while (std::getline(ss, item, ',')) {
    if (i >= 3) throw UsageError(option + ": expected three comma-separated numbers, got '" + text + "'");
    try {
      std::size_t used = 0;
      v[i] = std::stod(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError(option + ": '" + item + "' is not a number");
    }
    ++i;
  }
  if (i != 3) throw UsageError(option + ": expected three comma-separated numbers, got '" + text + "'");
  return v;
}

std::vector<std::string> robot_dirs() {
  std::vector<std::string> d;
#ifdef PKM_SOURCE_ROBOT_DIR
  d.emplace_back(PKM_SOURCE_ROBOT_DIR);
#endif
#ifdef PKM_INSTALL_ROBOT_DIR
  d.emplace_back(PKM_INSTALL_ROBOT_DIR);
#endif
  return d;
}

void draw_plots(const std::string& csv_path, const std::string& png, bool is_delta) {
  io::CsvTable t = io::read_csv(csv_path);
  const std::array<std::string, 3> ax = is_delta ? std::array<std::string, 3>{"x", "y", "z"}
                                                 : std::array<std::string, 3>{"z", "alpha", "beta"};
  // Display units: mm for lengths, degrees for angles.
  std::vector<std::string> tracking, errors;
  for (int i = 0; i < 3; ++i) {
    const bool angle = !is_delta && i > 0;
    const double s = angle ? 180 / std::numbers::pi : 1000;
    const std::string unit = angle ? "_deg" : "_mm";
    const std::size_t cq = t.column(ax[i] + "_true"), cr = t.column(ax[i] + "_ref");
    const std::size_t a = t.add_column(ax[i] + unit, 0), b = t.add_column(ax[i] + "_ref" + unit, 0);
    const std::size_t e = t.add_column("e_" + ax[i] + unit, 0);
    for (auto& row : t.rows) {
      row[a] = row[cq] * s;
      row[b] = row[cr] * s;
      row[e] = (row[cq] - row[cr]) * s;
    }
    tracking.push_back(ax[i] + unit);
    tracking.push_back(ax[i] + "_ref" + unit);
    errors.push_back("e_" + ax[i] + unit);
  }
  io::LinePlot p;
  p.title = "tracking (plant truth and reference; lengths mm, angles deg)";
  p.x_column = "t";
  p.x_label = "t [s]";
  p.y_columns = tracking;
  const io::PlotResult r1 = io::plot_lines(t, p, png);
  if (!r1.rendered) std::cerr << "pkm run: warning: plot not drawn: " << r1.message << "\n";
  std::string err_png = png;
  const auto dot = err_png.rfind('.');
  err_png.insert(dot == std::string::npos ? err_png.size() : dot, "-error");
  p.title = "tracking error, plant truth − reference (mm / deg)";
  p.y_columns = errors;
  const io::PlotResult r2 = io::plot_lines(t, p, err_png);
  if (!r2.rendered) std::cerr << "pkm run: warning: plot not drawn: " << r2.message << "\n";
  if (r1.rendered) std::cout << "plots: " << png << ", " << err_png << "\n";
}

void print_summary(const io::RunConfig& cfg, const rt::SessionResult& res, const rt::TrackingSummary& ts,
                   bool is_delta, bool realtime) {
  const std::array<const char*, 3> ax = is_delta ? std::array<const char*, 3>{"x", "y", "z"}
                                                 : std::array<const char*, 3>{"z", "alpha", "beta"};
  std::printf("run %s: %s, %s controller, %llu cycles at %.0f Hz (%s)\n", cfg.name.c_str(),
              cfg.robot.name.c_str(), std::string(rt::to_string(cfg.loop.controller)).c_str(),
              static_cast<unsigned long long>(res.cycles), cfg.rate_hz, realtime ? "real time" : "lock-step");
  std::printf("tracking error (plant truth - reference):\n");
  for (int i = 0; i < 3; ++i) {
    const bool angle = !is_delta && i > 0;
    const double s = angle ? 180 / std::numbers::pi : 1000;
    const char* u = angle ? "deg" : "mm";
    std::printf("  %-5s RMS %.4g %s  max %.4g %s  initial %.4g %s  settling %.3f s (band %.3g %s)\n", ax[i],
                ts.rms()[i] * s, u, ts.max_abs()[i] * s, u, ts.initial_error()[i] * s, u, ts.settling_time()[i],
                ts.band()[i] * s, u);
  }
  std::printf("  settling time: the last time |e| leaves max(2 %% of |e(0)|, 0.01 mm / 0.0057 deg), to the end\n");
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
    for (std::uint16_t b = 1; b != 0 && b <= rt::kStopRequested; b = static_cast<std::uint16_t>(b << 1)) {
      if (res.stop_reason & b) std::printf(" [%s]", std::string(rt::stop_reason_name(b)).c_str());
    }
    if (!res.plant_fault.empty()) std::printf(" plant: %s", res.plant_fault.c_str());
    std::printf("\n");
  }
  if (realtime && !res.setup.steps.empty()) std::printf("real-time setup:\n%s", res.setup.to_string().c_str());
}

int run_command(const RunArgs& a) {
  if (a.realtime && a.lockstep) throw UsageError("--realtime and --lockstep exclude each other");
  io::RunConfig cfg = io::load_run_config(a.config, robot_dirs());
  if (a.duration) {
    if (!(*a.duration > 0)) throw UsageError("--duration must be > 0");
    cfg.duration_s = *a.duration;
  }
  if (!a.virtual_input.empty()) {
    if (cfg.loop.controller != rt::ControllerKind::kDecoupling) {
      throw UsageError("--virtual-input needs a decoupling controller");
    }
    cfg.loop.virtual_input = parse_vec3(a.virtual_input, "--virtual-input");
  }
  if (!a.plant_method.empty()) {
    if (a.plant_method == "ida") {
      cfg.plant.method = io::PlantMethod::kIda;
    } else if (a.plant_method == "ode") {
      cfg.plant.method = io::PlantMethod::kOde;
    } else {
      throw UsageError("--plant must be ida or ode");
    }
  }
  const bool realtime = a.realtime;
  const bool is_delta = cfg.robot.mechanism == io::Mechanism::kLinearDelta3;

  rt::SessionOptions so;
  so.mode = realtime ? rt::ClockMode::kRealtime : rt::ClockMode::kLockstep;
  so.schedule = cfg.schedule;
  so.duration_s = cfg.duration_s;
  so.realtime = cfg.realtime;
  so.plant_watchdog_ns = cfg.loop.stall_timeout_ns;

  std::unique_ptr<rt::ControlLoop> loop;
  std::unique_ptr<sim::Plant> sim_plant;
  std::unique_ptr<rt::Plant> plant;
  std::optional<rt::TrajectoryViolation> violation;
  if (is_delta) {
    auto l = std::make_unique<rt::DeltaControlLoop>(
        delta::Model<double>(cfg.robot.delta), cfg.loop,
        cfg.delta_model2 ? rt::DeltaDynamicsModel::kModel2 : rt::DeltaDynamicsModel::kModel1);
    violation = l->find_workspace_violation(cfg.duration_s);
    rt::DeltaPlantOptions po;
    po.dynamics = rt::DeltaDynamicsModel::kModel1;
    po.inertia_scale = cfg.plant.mismatch.platform_mass;
    po.disturbance_scale = cfg.plant.disturbance == io::Disturbance::kMinh2020 ? cfg.plant.disturbance_scale : 0.0;
    po.substeps = cfg.plant.substeps;
    auto p = std::make_unique<rt::DeltaOdePlant>(cfg.robot.delta, po);
    if (!p->reset(cfg.initial_pose)) throw UsageError(cfg.source_path + ": initial_pose is out of reach");
    plant = std::move(p);
    loop = std::move(l);
  } else {
    auto l = std::make_unique<rt::Prs3ControlLoop>(prs3::Model<double>(cfg.robot.prs3), cfg.loop);
    violation = l->find_workspace_violation(cfg.duration_s, cfg.initial_pose);
    prs3::Parameters<double> pp = cfg.robot.prs3;
    pp.actuator.encoder_noise_counts = cfg.plant.encoder_noise_counts;
    sim::PlantOptions po;
    po.method = cfg.plant.method == io::PlantMethod::kIda ? sim::Method::kIda : sim::Method::kOde;
    po.ida = sim::held_command_options();  // the loop's command is a 1 kHz zero-order hold
    const auto& m = cfg.plant.mismatch;
    po.mismatch = {m.platform_mass, m.platform_inertia, m.rod_mass, m.rod_inertia, m.slider_mass, m.rotor_inertia};
    po.friction = cfg.plant.friction;
    po.encoder_noise = cfg.plant.encoder_noise_counts > 0;
    po.clamp_force = false;  // the loop's limiter saturates
    po.seed = cfg.plant.seed;
    sim_plant = std::make_unique<sim::Plant>(pp, po);
    // Start at rest holding the start pose (consistent initial accelerations).
    prs3::DynamicsData<double> data;
    Vec3<double> F0 = Vec3<double>::Zero();
    const Vec3<double> zero = Vec3<double>::Zero();
    prs3::compute_inverse_dynamics(sim_plant->model(), cfg.initial_pose, zero, zero, prs3::PlatformWrench<double>{},
                                   data, F0);
    const sim::SimStatus st = sim_plant->reset(cfg.initial_pose, Vec3<double>::Zero(), F0);
    if (!sim::is_usable(st)) {
      throw UsageError(cfg.source_path + ": plant cannot start at initial_pose: " + std::string(sim::to_string(st)));
    }
    auto adapter = std::make_unique<rt::SimPlantAdapter>(*sim_plant);
    adapter->prime();
    // IDA needs consistent start accelerations: restart the plant holding the
    // loop's first command (the session restarts the loop, which repeats it).
    rt::SensorFrame first;
    adapter->read(first);
    l->start(first, 0);
    const Vec3<double> F1 = l->step(first, 0);
    if (!l->stopped() && sim::is_usable(sim_plant->reset(cfg.initial_pose, Vec3<double>::Zero(), F1))) adapter->prime();
    plant = std::move(adapter);
    loop = std::move(l);
  }
  if (violation) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", violation->t_s);
    throw UsageError(cfg.source_path + ": the reference leaves the workspace at t = " + buf + " s: " +
                     violation->reason + " (checked at the control rate before the run)");
  }

  std::unique_ptr<rt::CsvRecordWriter> csv;
  if (!a.out.empty()) {
    csv = std::make_unique<rt::CsvRecordWriter>(a.out, is_delta ? rt::delta_axis_names() : rt::prs3_axis_names());
  }
  rt::TrackingSummary summary;
  if (is_delta) summary = rt::TrackingSummary(Vec3<double>::Constant(1e-5), 0.02);
  const rt::SessionResult res = rt::run_session(*loop, *plant, so, [&](const rt::CycleRecord& r) {
    summary.add(r);
    if (csv) csv->write(r);
  });
  csv.reset();
  print_summary(cfg, res, summary, is_delta, realtime);
  if (!a.out.empty()) std::printf("telemetry: %s (%zu rows)\n", a.out.c_str(), summary.count());
  if (!a.plot.empty()) {
    if (a.out.empty()) throw UsageError("--plot needs --out (the plot is drawn from the telemetry CSV)");
    draw_plots(a.out, a.plot, is_delta);
  }
  return res.stop_reason == rt::kStopNone ? kExitOk : kExitRowsFailed;
}

}  // namespace

Command add_run_command(CLI::App& pkm) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* app = pkm.add_subcommand("run", "closed-loop simulated run from a run file (config/runs/*.yaml)");
  app->add_option("--config", args->config, "run file (docs/control.md)")->required()->check(CLI::ExistingFile);
  app->add_flag("--realtime", args->realtime, "periodic executor on CLOCK_MONOTONIC at the run's rate");
  app->add_flag("--lockstep", args->lockstep, "as fast as possible on the virtual time grid (default)");
  app->add_option("--duration", args->duration, "override the run file's duration, s");
  app->add_option("--out", args->out, "telemetry CSV, one row per cycle");
  app->add_option("--plot", args->plot, "tracking plot (.png/.svg; also <name>-error.png); needs --out");
  app->add_option("--virtual-input", args->virtual_input, "decoupling: v = z̈,α̈,β̈ (m/s², rad/s²), e.g. 1,0,0");
  app->add_option("--plant", args->plant_method, "override plant.method: ida or ode (3-PRS)");
  app->footer("Exit codes: 0 the run completed, 1 it ended in a safe stop, 2 usage or input error.");
  return {app, [args] { return run_command(*args); }};
}

}  // namespace pkm::app
