#pragma once
/// \file can_rig.hpp
/// The CAN side of a run: the link, the CANopen master with its three CiA 402
/// slider drives, and the rt::Plant the loop sees (can/rt_plant.hpp), brought
/// up with the start-up policy of `pkm run --plant can` (docs/canopen.md):
///   - 0x6072 max torque just above the loop's force limit, so the drive
///     clamps where the loop's limiter saturates (DriveUnits::permille_limit_for_force);
///   - the encoder offsets of the run file, as the loop reads the counts;
///   - the enable preload: the forces that hold the pose the encoders report,
///     on the controller's model (can::holding_force_preload, core/actuator.hpp);
///   - bounded waits: 2 s connect, 10 s start-up; stop_can_rig quick-stops
///     within 1 s and never throws.
/// Setup time: allocates and throws (can::TransportError, can::DriveStartupError,
/// RunSetupError for a loop the master cannot run).

#include <memory>
#include <string>

#include "pkm/can/can_drives.hpp"
#include "pkm/can/drive_startup.hpp"
#include "pkm/can/rt_plant.hpp"
#include "pkm/can/transport.hpp"
#include "pkm/core/actuator.hpp"
#include "pkm/runs/run_config.hpp"

namespace pkm::runs {

struct CanRig {
  std::string url;
  std::unique_ptr<can::Transport> transport;
  std::unique_ptr<can::CanDrives> drives;
  std::unique_ptr<can::CanDrivesPlant> plant;
  can::DriveCycleOptions cycle;
  can::StartupReport startup;
};

/// Opens `url`, starts the drives (NMT, SDO scripts, CiA 402 enable with the
/// `preload`, may be empty) for the actuator of the controller's model and the
/// run file `cfg`; returns the rig with every drive in Operation enabled.
std::unique_ptr<CanRig> open_can_rig(const RunConfig& cfg, const ActuatorParameters<double>& actuator,
                                     const can::HoldForce& preload, const std::string& url, bool lockstep);

/// Quick stop on every drive (bounded: 1 s); true when every drive left
/// Operation enabled. Never throws.
bool stop_can_rig(CanRig& rig);

}  // namespace pkm::runs
