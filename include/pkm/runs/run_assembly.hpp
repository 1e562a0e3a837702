#pragma once
/// \file run_assembly.hpp
/// From a run file to a running closed loop, for every mechanism and plant:
/// the layer that `pkm run`, the examples and the bindings call (a subcommand
/// is flag parsing plus these calls; docs/control.md, "Run assembly").
///
///   RunConfig (run_config.hpp) + RunOptions
///     → assemble_run: the controller's loop (rt::Prs3ControlLoop or
///       rt::DeltaControlLoop on the robot file's model), the pre-run check of
///       the reference against the workspace (first offending time), and the
///       plant: the simulated 3-PRS (sim::Plant on plant.robot or the robot file, IDA or RK4, with the run
///       file's mismatch, friction and encoder noise), the simulated delta
///       (sim::DeltaPlant), or the CAN drives (can_rig.hpp);
///     → the consistent start: the plant starts at rest at initial_pose
///       holding the loop's first command (a probe loop built from the same
///       model and configuration computes it), so IDA starts with consistent
///       accelerations; the plant is reset once and the run's loop is started
///       once, by the session;
///     → execute_run: rt::run_session, then the drives' quick stop.
/// Setup time: allocates and throws RunSetupError (or the CAN and robot-file
/// errors) with the file and the reason.

#include <atomic>
#include <memory>
#include <string>

#include "pkm/rt/control_loop.hpp"
#include "pkm/rt/plant.hpp"
#include "pkm/rt/session.hpp"
#include "pkm/runs/can_rig.hpp"
#include "pkm/runs/run_config.hpp"
#include "pkm/runs/run_setup_error.hpp"

namespace pkm::runs {

/// Which plant the loop drives.
enum class PlantChoice : std::uint8_t {
  kFromRunFile,  ///< the run file's plant.method (simulation)
  kIda,          ///< simulated 3-PRS, SUNDIALS IDA on the DAE
  kOde,          ///< simulated 3-PRS, RK4 on the minimal ODE
  kCan,          ///< CiA 402 slider drives over CAN at RunOptions::can_url
};

struct RunOptions {
  PlantChoice plant{PlantChoice::kFromRunFile};
  std::string can_url;  ///< kCan: socketcand://HOST:PORT[/CHANNEL] or socketcan://IFACE (else the bus's url)
  std::string bus_file; ///< kCan: a bus description overriding the run file's `can:` (bus_config.hpp)
  bool realtime{false};  ///< periodic executor on CLOCK_MONOTONIC, else lock-step
  /// Set (e.g. by a SIGINT/SIGTERM handler) to stop the run at the next cycle:
  /// kStopRequested, then the drives' quick stop (rt::SessionOptions::stop_request).
  const std::atomic<bool>* stop_request{nullptr};
};

/// A run ready to execute: loop, plant and session options. Not copyable.
class AssembledRun {
 public:
  AssembledRun(const AssembledRun&) = delete;
  AssembledRun& operator=(const AssembledRun&) = delete;
  ~AssembledRun();

  const RunConfig& config() const { return config_; }
  bool is_delta() const { return config_.robot.mechanism == io::Mechanism::kLinearDelta3; }
  rt::ControlLoop& loop() { return *loop_; }
  rt::Plant& plant() { return *plant_; }
  const rt::SessionOptions& session_options() const { return session_; }
  /// The CAN rig (drives, counters, start-up report), or null for a simulation.
  const CanRig* can_rig() const { return can_rig_.get(); }
  CanRig* can_rig() { return can_rig_.get(); }

 private:
  friend std::unique_ptr<AssembledRun> assemble_run(const RunConfig& config, const RunOptions& options);
  struct SimulatedPlants;
  explicit AssembledRun(const RunConfig& config);
  void assemble_delta(const RunOptions& options);
  void assemble_prs3(const RunOptions& options);

  RunConfig config_;
  rt::SessionOptions session_{};
  std::unique_ptr<rt::ControlLoop> loop_;
  std::unique_ptr<SimulatedPlants> sim_;  ///< the simulated plant and its adapter
  std::unique_ptr<CanRig> can_rig_;
  rt::Plant* plant_{nullptr};
};

/// Builds loop and plant for `config` (see the file comment). Throws
/// RunSetupError: a reference that leaves the workspace (at which time and
/// why), a start pose out of reach, a plant that cannot start, a plant
/// choice the mechanism has not got.
std::unique_ptr<AssembledRun> assemble_run(const RunConfig& config, const RunOptions& options);

/// What a run did.
struct RunOutcome {
  rt::SessionResult session;
  bool drives_stopped{false};  ///< CAN: every drive left Operation enabled after the run
};

/// Runs the session (every record to `consumer`, on the writer thread), then
/// quick-stops the CAN drives whatever ended the run. Throws only at setup.
RunOutcome execute_run(AssembledRun& run, const rt::RecordConsumer& consumer);

}  // namespace pkm::runs
