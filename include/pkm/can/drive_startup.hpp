#pragma once
/// \file drive_startup.hpp
/// Bringing the drives up before a control loop starts, and down after it
/// (setup time: may block, allocate and throw; pkm::can).
///
/// start_drives() runs the master's start-up (NMT pre-operational, the SDO
/// scripts, NMT start, CiA 402 to Operation enabled; docs/canopen.md
/// §Start-up) on the wall clock until every axis is Operation enabled, with
/// zero torque. Once PDOs run, SYNCs go out either in lock-step (each SYNC
/// waits, bounded, for its TPDOs — drives that move one period per SYNC,
/// `pkm drive-sim`) or every cycle_us. It returns when the master is in
/// kRunning, or throws DriveStartupError naming the drive, the step and the
/// state of every drive — bounded by the master's own timeouts and by
/// `timeout_us` overall; before it throws, axes that did enable are given
/// torque off (≤ 0.5 s more). With a `hold` function the drives are enabled with a
/// preload (CanopenMaster::set_enable_torque): the slider forces that hold the
/// pose the encoders report, so a vertical machine does not drop between its
/// enable and the loop's first command. With a `check` function no axis is
/// taken beyond Switch on disabled until the first positions of every axis
/// passed it (the heights are an assembled pose of the robot, near where the
/// run starts: runs/can_rig.hpp); a check that fails gives torque off and a
/// DriveStartupError with its reason.
///
/// stop_drives() requests a quick stop (0x605A) on every axis and keeps the
/// SYNCs going until every axis has left Operation enabled or the time is up;
/// it never throws (it runs after a run, also after a failed one).

#include <functional>
#include <stdexcept>
#include <string>

#include "pkm/can/can_drives.hpp"
#include "pkm/can/clock.hpp"
#include "pkm/core/actuator.hpp"

namespace pkm::can {

class DriveStartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DriveCycleOptions {
  bool lockstep{true};               ///< SYNC → wait for its TPDOs; else one SYNC per cycle_us
  TimeUs feedback_timeout_us{100'000};  ///< lock-step: longest wait for one SYNC's TPDOs
  TimeUs timeout_us{10'000'000};     ///< the whole start-up (or stop) at most this long
  ClockUs clock{&monotonic_us};
};

struct StartupReport {
  TimeUs elapsed_us{0};
  std::uint64_t syncs{0};       ///< SYNCs sent while enabling
  bool preloaded{false};        ///< the enable carried hold_force_N
  bool checked{false};          ///< the StartupCheck ran and passed
  Vec3<double> hold_force_N{Vec3<double>::Zero()};
};

/// The enable preload from the encoders (called once every axis has sent a
/// TPDO, each cycle until the drives run): slider forces in `force_N`; false
/// when there is none (the drives then enable with zero torque).
using HoldForce = std::function<bool(const DriveSensors& sensors, Vec3<double>& force_N)>;

/// The start-up check of the first positions (every axis has sent a TPDO,
/// no axis enabled yet): an empty string to go on, else why not.
using StartupCheck = std::function<std::string(const DriveSensors& sensors)>;

/// The preload of any mechanism (core/actuator.hpp, HoldingForceModel): the
/// slider forces that hold it at rest at the heights the encoders report, from
/// `model` (the controller's; it must outlive the returned function), as the
/// simulated plant starts at rest holding its start pose.
template <HoldingForceModel Model>
HoldForce holding_force_preload(const Model& model) {
  return [&model](const DriveSensors& sensors, Vec3<double>& force_N) {
    return compute_holding_forces(model, sensors.h_m, force_N) == KinematicsStatus::kOk;
  };
}

/// Runs the start-up to kRunning (see the file comment). Throws DriveStartupError.
StartupReport start_drives(CanDrives& drives, const DriveCycleOptions& options = {}, const HoldForce& hold = {},
                           const StartupCheck& check = {});

/// Quick stop on every axis; true when every axis left Operation enabled in time.
bool stop_drives(CanDrives& drives, const DriveCycleOptions& options = {});

/// One line per axis: "node 1: NMT pre-operational, 402 'switch on disabled' (statusword 0x0240)".
std::string describe_drives(const CanDrives& drives);

}  // namespace pkm::can
