#pragma once
/// \file can_rig.hpp
/// The CAN side of a run: the link, the CANopen master with its three CiA 402
/// slider drives as a bus description says (bus_config.hpp: `--bus FILE`,
/// else the run file's `can:`, else today's nodes 1–3 in CST), and the
/// rt::Plant the loop sees (can/rt_plant.hpp), brought up with the start-up
/// policy of `pkm run --plant can` (docs/canopen.md §Start-up policy):
///   - 0x6072 max torque just above the loop's force limit (or the bus
///     file's), so the drive clamps where the loop's limiter saturates;
///   - each drive's mode, mapping, limits, homing and extra writes;
///   - the drives' heights (their encoders through the bus file's units)
///     handed to the loop as counts in the robot's units and the run's
///     encoder offsets, so the loop reads the true slider heights;
///   - before any enable, the start-up check (prs3_startup_check): the heights
///     must be an assembled pose of the robot, within the stroke, and near the
///     run's initial pose, or the start-up is refused with the reason;
///   - the enable preload: the forces that hold the pose the encoders report,
///     on the controller's model (can::holding_force_preload, core/actuator.hpp);
///   - bounded waits: 2 s connect, 10 s start-up (plus the homing timeouts);
///     stop_can_rig quick-stops within 1 s and never throws.
/// Setup time: allocates and throws (can::TransportError, can::DriveStartupError,
/// RunSetupError for a loop the master cannot run).

#include <memory>
#include <string>

#include "pkm/can/can_drives.hpp"
#include "pkm/can/drive_startup.hpp"
#include "pkm/can/rt_plant.hpp"
#include "pkm/can/transport.hpp"
#include "pkm/core/actuator.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/runs/bus_config.hpp"
#include "pkm/runs/run_config.hpp"

namespace pkm::runs {

struct CanRig {
  BusDescription bus;
  std::string url;
  std::unique_ptr<can::Transport> transport;
  std::unique_ptr<can::CanDrives> drives;
  std::unique_ptr<can::CanDrivesPlant> plant;
  can::DriveCycleOptions cycle;
  can::StartupReport startup;
};

/// The bus a run uses: `bus_file` if not empty, else the run file's `can:`,
/// else default_bus_description for the run's robot, force limit and period.
BusDescription bus_for_run(const RunConfig& cfg, const std::string& bus_file);

/// The start-up check of a 3-PRS (can::StartupCheck): the measured heights are
/// within the stroke, forward kinematics from the run's initial pose converges
/// to an upright assembly, and that pose is within `policy` of the initial pose.
can::StartupCheck prs3_startup_check(const prs3::Model<double>& model, const Vec3<double>& initial_pose,
                                     const StartupPolicy& policy, const std::string& bus_source);

/// Opens the link (`url`, else the bus's url), starts the drives of `bus`
/// (NMT, SDO scripts, homing, the start-up check prs3_startup_check against
/// the run's initial pose, CiA 402 enable with the holding preload; both on
/// `model`, the controller's) for the run `cfg`; returns the rig with every
/// drive in Operation enabled. The policy is not optional.
std::unique_ptr<CanRig> open_can_rig(const RunConfig& cfg, const BusDescription& bus, const prs3::Model<double>& model,
                                     const std::string& url, bool lockstep);

/// Quick stop on every drive (bounded: 1 s); true when every drive left
/// Operation enabled. Never throws.
bool stop_can_rig(CanRig& rig);

}  // namespace pkm::runs
