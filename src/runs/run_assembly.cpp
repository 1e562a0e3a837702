/// \file run_assembly.cpp
/// Run file → loop, plant, consistent start, session (run_assembly.hpp).
#include "pkm/runs/run_assembly.hpp"

#include <cstdio>
#include <string>

#include "pkm/delta/model.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "pkm/rt/delta_loop.hpp"
#include "pkm/rt/prs3_loop.hpp"
#include "pkm/runs/sim_plant_adapter.hpp"
#include "pkm/sim/delta_plant.hpp"
#include "pkm/sim/plant.hpp"

namespace pkm::runs {

struct AssembledRun::SimulatedPlants {
  std::unique_ptr<sim::Plant> prs3;
  std::unique_ptr<sim::DeltaPlant> delta;
  std::unique_ptr<rt::Plant> adapter;
};

AssembledRun::AssembledRun(const RunConfig& config) : config_(config) {}
AssembledRun::~AssembledRun() = default;

namespace {

/// The pre-run check's refusal, with the first offending time.
[[noreturn]] void throw_violation(const RunConfig& cfg, const rt::TrajectoryViolation& v) {
  char t[64];
  std::snprintf(t, sizeof t, "%.3f", v.t_s);
  // The safety envelope's own sentences start with "the reference …"; the
  // workspace check's are the mechanism's describe().
  const bool envelope = v.reason.rfind("the reference", 0) == 0;
  throw RunSetupError(cfg.source_path + (envelope ? ": at t = " + std::string(t) + " s " + v.reason
                                                  : ": the reference leaves the workspace at t = " + std::string(t) +
                                                        " s: " + v.reason) +
                      " (checked at the control rate before the run)");
}

sim::PlantOptions prs3_plant_options(const RunConfig& cfg, sim::Method method) {
  sim::PlantOptions po;
  po.method = method;
  po.ida = sim::held_command_options();  // the loop's command is a 1 kHz zero-order hold
  const InertiaMismatch& m = cfg.plant.mismatch;
  po.mismatch = {m.platform_mass, m.platform_inertia, m.rod_mass, m.rod_inertia, m.slider_mass, m.rotor_inertia};
  po.friction = cfg.plant.friction;
  po.encoder_noise = cfg.plant.encoder_noise_counts > 0;
  po.clamp_force = false;  // the loop's limiter saturates
  po.seed = cfg.plant.seed;
  po.ode.end_stops = cfg.plant.end_stops;
  po.ida.end_stops = cfg.plant.end_stops;
  return po;
}

/// The first command of a loop like `loop_config` on `model` at the encoder
/// readings of the plant at rest at q0: a probe loop, started and stepped once
/// at t = 0 (the run's own loop is started by the session). False when the
/// probe stops (the plant then starts holding its pose instead). The probe
/// computes in the run's controller scalar.
template <class ControllerScalar>
bool first_command(const prs3::Model<double>& controller, const rt::LoopConfig& loop_config,
                   const prs3::Model<double>& plant_model, const Vec3<double>& q0, Vec3<double>& F) {
  prs3::Configuration<double> c;
  if (prs3::compute_inverse_kinematics(plant_model, q0, c) != KinematicsStatus::kOk) return false;
  rt::SensorFrame first;
  const ActuatorParameters<double>& a = plant_model.parameters().actuator;
  for (int i = 0; i < 3; ++i) first.encoder_counts[i] = encoder_counts_from_height(c.h_m[i], a);
  rt::Prs3ControlLoopTpl<ControllerScalar> probe(controller, loop_config);
  probe.start(first, 0);
  F = probe.step(first, 0);
  return !probe.stopped();
}

}  // namespace

/// The linear delta: its loop, the run file's sim::DeltaPlant at rest at initial_pose.
void AssembledRun::assemble_delta(const RunOptions& options) {
  const RunConfig& cfg = config_;
  if (options.plant != PlantChoice::kFromRunFile) {
    throw RunSetupError(cfg.source_path + ": the linear delta " + cfg.robot.name +
                        " runs on its simulated plant only (ida, ode and can are 3-PRS plants)");
  }
  const delta::Model<double> controller(cfg.robot.delta);
  const delta::DeltaDynamicsModel which =
      cfg.delta_model2 ? delta::DeltaDynamicsModel::kModel2PointMasses : delta::DeltaDynamicsModel::kModel1RigidBars;
  std::unique_ptr<rt::ControlLoop> loop;
  if (cfg.controller_scalar == ControllerScalar::kFloat) {
    auto l = std::make_unique<rt::DeltaControlLoopTpl<float>>(controller, cfg.loop, which);
    if (const auto v = l->find_workspace_violation(cfg.duration_s)) throw_violation(cfg, *v);
    loop = std::move(l);
  } else {
    auto l = std::make_unique<rt::DeltaControlLoop>(controller, cfg.loop, which);
    if (const auto v = l->find_workspace_violation(cfg.duration_s)) throw_violation(cfg, *v);
    loop = std::move(l);
  }
  sim::DeltaPlantOptions po;
  po.dynamics = delta::DeltaDynamicsModel::kModel1RigidBars;
  po.inertia_scale = cfg.plant.mismatch.platform_mass;
  po.disturbance_scale = cfg.plant.disturbance == Disturbance::kMinh2020 ? cfg.plant.disturbance_scale : 0.0;
  po.substeps = cfg.plant.substeps;
  po.end_stops = cfg.plant.end_stops;
  sim_->delta = std::make_unique<sim::DeltaPlant>(cfg.robot.delta, po);
  if (!sim_->delta->reset(cfg.initial_pose)) throw RunSetupError(cfg.source_path + ": initial_pose is out of reach");
  sim_->adapter = std::make_unique<DeltaSimPlantAdapter>(*sim_->delta);
  plant_ = sim_->adapter.get();
  loop_ = std::move(loop);
}

/// The 3-PRS: its loop, then the CAN rig or the simulated plant with the consistent start.
void AssembledRun::assemble_prs3(const RunOptions& options) {
  const RunConfig& cfg = config_;
  const prs3::Model<double> controller(cfg.robot.prs3);
  std::unique_ptr<rt::ControlLoop> loop;
  if (cfg.controller_scalar == ControllerScalar::kFloat) {
    auto l = std::make_unique<rt::Prs3ControlLoopTpl<float>>(controller, cfg.loop);
    if (const auto v = l->find_workspace_violation(cfg.duration_s, cfg.initial_pose)) throw_violation(cfg, *v);
    loop = std::move(l);
  } else {
    auto l = std::make_unique<rt::Prs3ControlLoop>(controller, cfg.loop);
    if (const auto v = l->find_workspace_violation(cfg.duration_s, cfg.initial_pose)) throw_violation(cfg, *v);
    loop = std::move(l);
  }
  if (options.plant == PlantChoice::kCan) {
    // Start-up (NMT, SDO scripts, CiA 402 enable) before the loop starts; the
    // loop then starts from wherever the encoders say the machine is.
    // The preload and the start-up check run inside open_can_rig only, on the controller's model.
    can_rig_ = open_can_rig(cfg, bus_for_run(cfg, options.bus_file), controller, options.can_url, !options.realtime);
    plant_ = can_rig_->plant.get();
    loop_ = std::move(loop);
    return;
  }
  const bool ida = options.plant == PlantChoice::kIda ||
                   (options.plant == PlantChoice::kFromRunFile && cfg.plant.method == PlantMethod::kIda);
  // The plant's robot (plant.robot, else the controller's), the run file's
  // mismatch factors on top (prs3_plant_options).
  prs3::Parameters<double> pp = cfg.plant.robot ? cfg.plant.robot->prs3 : cfg.robot.prs3;
  pp.actuator.encoder_noise_counts = cfg.plant.encoder_noise_counts;
  sim_->prs3 = std::make_unique<sim::Plant>(pp, prs3_plant_options(cfg, ida ? sim::Method::kIda : sim::Method::kOde));
  sim::Plant& plant = *sim_->prs3;
  // Consistent start: at rest at initial_pose, holding the loop's first
  // command (IDA needs consistent accelerations for the forces it starts with).
  // Without one (the probe stopped, or the plant cannot start with it), the
  // forces that hold the start pose.
  Vec3<double> F0;
  sim::SimStatus st = sim::SimStatus::kInconsistentStart;
  const bool probed = cfg.controller_scalar == ControllerScalar::kFloat
                          ? first_command<float>(controller, cfg.loop, plant.model(), cfg.initial_pose, F0)
                          : first_command<double>(controller, cfg.loop, plant.model(), cfg.initial_pose, F0);
  if (probed) {
    st = plant.reset(cfg.initial_pose, Vec3<double>::Zero(), F0);
  }
  if (!sim::is_usable(st)) {
    prs3::DynamicsData<double> data;
    if (prs3::compute_holding_forces_at_pose(plant.model(), cfg.initial_pose, data, F0) != KinematicsStatus::kOk) {
      F0.setZero();
    }
    st = plant.reset(cfg.initial_pose, Vec3<double>::Zero(), F0);
  }
  if (!sim::is_usable(st)) {
    throw RunSetupError(cfg.source_path + ": plant cannot start at initial_pose: " + std::string(sim::to_string(st)));
  }
  auto adapter = std::make_unique<SimPlantAdapter>(plant, DrivePathModel{cfg.plant.permille_torque, cfg.plant.feedback_latency});
  adapter->prime();
  sim_->adapter = std::move(adapter);
  plant_ = sim_->adapter.get();
  loop_ = std::move(loop);
}

std::unique_ptr<AssembledRun> assemble_run(const RunConfig& cfg, const RunOptions& options) {
  std::unique_ptr<AssembledRun> run(new AssembledRun(cfg));
  run->session_.mode = options.realtime ? rt::ClockMode::kRealtime : rt::ClockMode::kLockstep;
  run->session_.schedule = cfg.schedule;
  run->session_.duration_s = cfg.duration_s;
  run->session_.realtime = cfg.realtime;
  run->session_.plant_watchdog_ns = cfg.loop.stall_timeout_ns;
  run->session_.lockstep_overrun_every = cfg.inject_overrun_every;
  run->session_.stop_request = options.stop_request;
  run->sim_ = std::make_unique<AssembledRun::SimulatedPlants>();
  if (run->is_delta()) {
    run->assemble_delta(options);
  } else {
    run->assemble_prs3(options);
  }
  return run;
}

RunOutcome execute_run(AssembledRun& run, const rt::RecordConsumer& consumer) {
  RunOutcome out;
  out.session = rt::run_session(run.loop(), run.plant(), run.session_options(), consumer);
  // Bring the drives down (quick stop) whatever ended the run; bounded, never throws.
  if (CanRig* rig = run.can_rig()) out.drives_stopped = stop_can_rig(*rig);
  return out;
}

}  // namespace pkm::runs
