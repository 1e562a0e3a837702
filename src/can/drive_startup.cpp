/// \file drive_startup.cpp
/// start_drives / stop_drives: the master's start-up and stop on the wall clock.
#include "pkm/can/drive_startup.hpp"

#include <chrono>
#include <cstdio>
#include <thread>

namespace pkm::can {

namespace {

const char* nmt_name(std::uint8_t state) {
  switch (state) {
    case 0x00: return "boot-up";
    case 0x04: return "stopped";
    case 0x05: return "operational";
    case 0x7F: return "pre-operational";
    case 0xFF: return "no heartbeat yet";
    default: return "unknown NMT state";
  }
}

std::string seconds(TimeUs us) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f s", static_cast<double>(us) * 1e-6);
  return buf;
}

std::string master_error_text(const CanDrives& drives) {
  char buf[256];
  format_error(drives.master().error(), buf, sizeof buf);
  return buf;
}

/// Waits for the next cycle: lock-step → the TPDOs of the SYNC just sent;
/// real time → sleep to `next_sync`. Returns false on a lock-step timeout.
bool finish_cycle(CanDrives& drives, const DriveCycleOptions& o, ClockUs clock, TimeUs& next_sync, int& missing,
                  bool while_stopped) {
  if (o.lockstep) {
    const FeedbackWait w = drives.await_feedback(o.feedback_timeout_us, clock, while_stopped);
    missing = w.missing_axis;
    return w.complete || w.master_stopped;
  }
  const TimeUs cycle = drives.master().config().cycle_us;
  next_sync += cycle;
  const TimeUs now = clock();
  if (next_sync > now) {
    std::this_thread::sleep_for(std::chrono::microseconds(next_sync - now));
  } else {
    next_sync = now;  // late: no burst of SYNCs to catch up
  }
  return true;
}

/// Keeps RPDOs + SYNCs going (targets as the master set them after a stop)
/// until no axis is in Operation enabled, or `timeout_us`. A lock-step wait
/// that runs out (a SYNC or its answer lost: a stalled link) does not end it:
/// the next SYNC carries the stop again.
bool wind_down(CanDrives& drives, const DriveCycleOptions& o, ClockUs clock, TimeUs timeout_us) {
  const CanopenMaster& m = drives.master();
  const TimeUs t0 = clock();
  TimeUs next_sync = t0;
  DriveSensors sensors;
  for (;;) {
    const TimeUs now = clock();
    drives.read_sensors(now, sensors);
    bool stopped = true;
    for (int i = 0; i < m.axis_count(); ++i) stopped = stopped && m.state(i) != Cia402State::kOperationEnabled;
    if (stopped) return true;
    if (now - t0 > timeout_us) return false;
    drives.write_forces(Vec3<double>::Zero(), now);
    int missing = -1;
    (void)finish_cycle(drives, o, clock, next_sync, missing, true);
  }
}

}  // namespace

std::string describe_drives(const CanDrives& drives) {
  std::string out;
  const CanopenMaster& m = drives.master();
  for (int i = 0; i < m.axis_count(); ++i) {
    const AxisFeedback& fb = m.feedback(i);
    char line[160];
    if (fb.tpdos == 0) {
      std::snprintf(line, sizeof line, "node %u: NMT %s, no TPDO yet", unsigned{m.config().drives[i].node_id},
                    nmt_name(fb.nmt_state));
    } else {
      const std::string_view st = to_string(decode_statusword(fb.statusword));
      std::snprintf(line, sizeof line, "node %u: NMT %s, 402 '%.*s' (statusword 0x%04X)",
                    unsigned{m.config().drives[i].node_id}, nmt_name(fb.nmt_state), int(st.size()), st.data(),
                    fb.statusword);
    }
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out;
}

StartupReport start_drives(CanDrives& drives, const DriveCycleOptions& o, const HoldForce& hold,
                           const StartupCheck& check) {
  const ClockUs clock = o.clock != nullptr ? o.clock : &monotonic_us;
  CanopenMaster& m = drives.master();
  const Vec3<double> zero = Vec3<double>::Zero();
  StartupReport report;
  const TimeUs t0 = clock();
  if (check) m.close_enable();  // no axis beyond Switch on disabled before the check passed
  bool checked = !check;
  drives.start(t0);
  TimeUs next_sync = t0;
  DriveSensors sensors;
  for (;;) {
    const TimeUs now = clock();
    drives.read_sensors(now, sensors);  // drain, SDO scripts, supervisor: once per cycle
    report.elapsed_us = now - t0;
    const MasterPhase phase = m.phase();
    if (phase == MasterPhase::kRunning) return report;
    if (phase == MasterPhase::kStartupFailed || phase == MasterPhase::kSafeStop) {
      const std::string what = "CAN start-up failed after " + seconds(now - t0) + ": " + master_error_text(drives) +
                               " [" + describe_drives(drives) + "]";
      wind_down(drives, o, clock, 500'000);  // axes already enabled get torque off
      throw DriveStartupError(what);
    }
    if (now - t0 > o.timeout_us) {
      const std::string what = "CAN start-up did not finish within " + seconds(o.timeout_us) + " (master phase '" +
                               std::string(to_string(phase)) + "') [" + describe_drives(drives) + "]";
      m.request_torque_off(now);
      wind_down(drives, o, clock, 500'000);
      throw DriveStartupError(what);
    }
    if (phase != MasterPhase::kEnabling) {
      // Configuring: SDO request/answer pairs; transmit() only sends the heartbeat.
      drives.write_forces(zero, now);
      drives.transport().wait_readable(1);
      continue;
    }
    // Enabling: RPDO (controlword; the preload with Enable operation) + SYNC per cycle.
    bool all_tpdos = true;
    for (int i = 0; i < m.axis_count(); ++i) all_tpdos = all_tpdos && m.feedback(i).tpdos > 0;
    if (!checked && all_tpdos) {
      const std::string why = check(sensors);
      if (!why.empty()) {
        const std::string what = "CAN start-up refused before enabling: " + why + " [" + describe_drives(drives) + "]";
        m.request_torque_off(now);
        wind_down(drives, o, clock, 500'000);
        throw DriveStartupError(what);
      }
      checked = true;
      report.checked = true;
      m.open_enable(now);
    }
    if (hold && all_tpdos && checked) {
      Vec3<double> F = Vec3<double>::Zero();
      report.preloaded = hold(sensors, F) && F.allFinite();
      if (!report.preloaded) F.setZero();
      report.hold_force_N = F;
      for (int i = 0; i < m.axis_count(); ++i) drives.set_enable_force(i, F[i]);
    }
    drives.write_forces(zero, now);
    ++report.syncs;
    int missing = -1;
    if (!finish_cycle(drives, o, clock, next_sync, missing, false)) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "axis %d (node %u) sent no TPDO within %lld ms of SYNC %llu", missing,
                    unsigned{m.config().drives[missing].node_id},
                    static_cast<long long>(o.feedback_timeout_us / 1000),
                    static_cast<unsigned long long>(report.syncs));
      const std::string what =
          "CAN start-up (lock-step, enabling): " + std::string(buf) + " [" + describe_drives(drives) + "]";
      m.request_torque_off(clock());
      wind_down(drives, o, clock, 500'000);
      throw DriveStartupError(what);
    }
  }
}

bool stop_drives(CanDrives& drives, const DriveCycleOptions& o) {
  const ClockUs clock = o.clock != nullptr ? o.clock : &monotonic_us;
  drives.master().request_quick_stop(clock());
  return wind_down(drives, o, clock, o.timeout_us);
}

}  // namespace pkm::can
