#pragma once
/// \file master.hpp
/// The CANopen master for N CiA 402 drives in a cyclic synchronous mode
/// (torque CST, position CSP or velocity CSV, per drive): NMT, heartbeat
/// producer and consumer, SDO start-up scripts (expedited and segmented; the
/// supported-modes check 0x6502, limits, optional CiA 402 homing, extra
/// writes), static PDO configuration in the order drives enforce with the
/// mapping of the configuration, SYNC producer, EMCY consumer, one
/// non-blocking 402 stepper per axis, and the supervisor that turns faults
/// into a safe stop of all axes.
///
/// Clocking (CANopenNode style, no OS calls): on_frame(frame, now) for each
/// received frame, then once per cycle update(now) (SDO scripts, supervisor)
/// and transmit(now) (402 steppers → RPDOs → SYNC → heartbeat). One SYNC per
/// transmit(): the caller's loop is the SYNC clock (config.cycle_us is the
/// period it must keep; it is written to the drives as 0x1006).
/// After the constructor nothing allocates or throws.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "pkm/can/cia402.hpp"
#include "pkm/can/frame.hpp"
#include "pkm/can/master_config.hpp"
#include "pkm/can/sdo_client.hpp"
#include "pkm/can/transport.hpp"

namespace pkm::can {

enum class MasterPhase : std::uint8_t {
  kIdle,           ///< start() not called
  kConfiguring,    ///< SDO start-up scripts running (drives pre-operational)
  kEnabling,       ///< NMT start sent; SYNC/PDO running; 402 steppers → Operation enabled
  kRunning,        ///< every axis Operation enabled; target torques pass through
  kSafeStop,       ///< a fault stopped every axis (quick stop or torque off): see error()
  kStartupFailed,  ///< start-up did not complete: see error()
};

constexpr std::string_view to_string(MasterPhase p) {
  switch (p) {
    case MasterPhase::kIdle: return "idle";
    case MasterPhase::kConfiguring: return "configuring";
    case MasterPhase::kEnabling: return "enabling";
    case MasterPhase::kRunning: return "running";
    case MasterPhase::kSafeStop: return "safe stop";
    case MasterPhase::kStartupFailed: return "start-up failed";
  }
  return "unknown";
}

enum class MasterErrorCode : std::uint8_t {
  kNone,
  kSdoAbort,         ///< a start-up SDO was aborted (abort_code; 0x05040000 = timeout)
  kSdoTxFailed,      ///< a start-up SDO request could not be sent
  kWrongDeviceType,  ///< 0x1000 is not a CiA 402 device (value)
  kModeNotReached,   ///< 0x6061 did not follow 0x6060 (value = last 0x6061)
  kEnableTimeout,    ///< the axis did not reach Operation enabled (state = where it stuck)
  kDriveFault,       ///< statusword Fault / Fault reaction active (state)
  kEmergency,        ///< EMCY from the drive (emcy_code, emcy_register)
  kHeartbeatLost,    ///< no heartbeat for heartbeat_timeout_ms, or the drive rebooted
  kTpdoTimeout,      ///< no TPDO for tpdo_timeout_cycles
  kBusOff,           ///< the controller went bus-off
  kStopRequested,    ///< request_quick_stop() / request_torque_off() by the application
  kForeignSync,      ///< a SYNC (0x080) this master did not send: a second SYNC producer
  kStaleFeedback,    ///< no TPDO for more than stale_limit_cycles cycles in a row (value = cycles)
  kModeNotSupported,  ///< 0x6502 lacks the configured mode (value = 0x6502, abort_code = the mode)
  kHomingError,       ///< homing: statusword bit 13 "homing error" (value = statusword)
  kHomingTimeout,     ///< homing not attained within HomingConfig::timeout_us (value = statusword)
};

constexpr std::string_view to_string(MasterErrorCode c) {
  switch (c) {
    case MasterErrorCode::kNone: return "none";
    case MasterErrorCode::kSdoAbort: return "SDO abort";
    case MasterErrorCode::kSdoTxFailed: return "SDO request not sent";
    case MasterErrorCode::kWrongDeviceType: return "not a CiA 402 device";
    case MasterErrorCode::kModeNotReached: return "mode of operation not reached";
    case MasterErrorCode::kEnableTimeout: return "Operation enabled not reached";
    case MasterErrorCode::kDriveFault: return "drive fault";
    case MasterErrorCode::kEmergency: return "emergency message";
    case MasterErrorCode::kHeartbeatLost: return "heartbeat lost";
    case MasterErrorCode::kTpdoTimeout: return "TPDO missing";
    case MasterErrorCode::kBusOff: return "bus-off";
    case MasterErrorCode::kStopRequested: return "stop requested";
    case MasterErrorCode::kForeignSync: return "second SYNC producer on the bus";
    case MasterErrorCode::kStaleFeedback: return "stale feedback";
    case MasterErrorCode::kModeNotSupported: return "mode of operation not supported by the drive";
    case MasterErrorCode::kHomingError: return "homing error";
    case MasterErrorCode::kHomingTimeout: return "homing not attained in time";
  }
  return "unknown";
}

/// The first error (later ones are counted, not kept).
struct MasterError {
  MasterErrorCode code{MasterErrorCode::kNone};
  int axis{-1};
  std::uint8_t node_id{0};
  std::uint16_t index{0};
  std::uint8_t subindex{0};
  bool write{false};
  std::uint32_t abort_code{0};
  std::uint32_t value{0};
  Cia402State state{Cia402State::kUnknown};
  std::uint16_t emcy_code{0};
  std::uint8_t emcy_register{0};
  TimeUs time_us{0};
};

/// The name of a mode of operation (0x6060), for messages.
constexpr const char* mode_name(std::int8_t mode) {
  switch (mode) {
    case 1: return "profile position";
    case 3: return "profile velocity";
    case 4: return "profile torque";
    case 6: return "homing";
    case 8: return "CSP";
    case 9: return "CSV";
    case 10: return "CST";
    default: return "mode";
  }
}

/// "axis 1 (node 2): SDO abort 0x06020000 (object does not exist …) writing 0x6060:00";
/// an error of no single axis (bus-off, a requested stop) reads "all drives: bus-off".
inline int format_error(const MasterError& e, char* out, std::size_t n) {
  const std::string_view what = to_string(e.code);
  char head[40];
  if (e.axis >= 0) {
    std::snprintf(head, sizeof head, "axis %d (node %u)", e.axis, e.node_id);
  } else {
    std::snprintf(head, sizeof head, "all drives");  // bus-off, application stop, foreign SYNC
  }
  switch (e.code) {
    case MasterErrorCode::kSdoAbort:
    case MasterErrorCode::kSdoTxFailed: {
      const std::string_view reason = describe_sdo_abort(e.abort_code);
      return std::snprintf(out, n, "%s: %.*s 0x%08X (%.*s) %s 0x%04X:%02X", head, int(what.size()),
                           what.data(), e.abort_code, int(reason.size()), reason.data(),
                           e.write ? "writing" : "reading", e.index, e.subindex);
    }
    case MasterErrorCode::kWrongDeviceType:
      return std::snprintf(out, n, "%s: %.*s: 0x1000 = 0x%08X, expected profile 0x0192", head,
                           int(what.size()), what.data(), e.value);
    case MasterErrorCode::kModeNotReached:
      return std::snprintf(out, n, "%s: %.*s: 0x6061 = %d, expected %d (%s)", head, int(what.size()),
                           what.data(), static_cast<std::int8_t>(e.value), static_cast<int>(e.abort_code),
                           mode_name(static_cast<std::int8_t>(e.abort_code)));
    case MasterErrorCode::kModeNotSupported:
      return std::snprintf(out, n, "%s: %.*s: 0x6502 = 0x%08X lacks bit %d (%s, 0x6060 = %d)", head,
                           int(what.size()), what.data(), e.value, static_cast<int>(e.abort_code) - 1,
                           mode_name(static_cast<std::int8_t>(e.abort_code)), static_cast<int>(e.abort_code));
    case MasterErrorCode::kHomingError:
    case MasterErrorCode::kHomingTimeout:
      return std::snprintf(out, n, "%s: %.*s (0x6098 method %d, statusword 0x%04X)", head, int(what.size()),
                           what.data(), static_cast<int>(static_cast<std::int8_t>(e.abort_code)), e.value);
    case MasterErrorCode::kEnableTimeout:
    case MasterErrorCode::kDriveFault: {
      const std::string_view st = to_string(e.state);
      return std::snprintf(out, n, "%s: %.*s, drive in state '%.*s' (statusword 0x%04X)", head,
                           int(what.size()), what.data(), int(st.size()), st.data(), e.value);
    }
    case MasterErrorCode::kEmergency:
      return std::snprintf(out, n, "%s: %.*s, error code 0x%04X, error register 0x%02X", head,
                           int(what.size()), what.data(), e.emcy_code, e.emcy_register);
    case MasterErrorCode::kStaleFeedback:
      return std::snprintf(out, n, "%s: %.*s, no TPDO for %u cycles in a row", head, int(what.size()), what.data(),
                           e.value);
    default:
      return std::snprintf(out, n, "%s: %.*s", head, int(what.size()), what.data());
  }
}

/// What the master knows about one axis (updated from TPDOs, heartbeat, EMCY).
struct AxisFeedback {
  std::uint16_t statusword{0};
  std::int32_t position_counts{0};
  std::int16_t torque_actual_permille{0};
  std::int32_t velocity_counts_per_s{0};
  std::int32_t following_error_counts{0};  ///< 0x60F4, if mapped
  std::int8_t mode_display{0};             ///< 0x6061, if mapped
  std::uint32_t supported_modes{0};        ///< 0x6502 as read at start-up (0: not read)
  std::uint8_t nmt_state{0xFF};       ///< last heartbeat state (0xFF: none yet)
  std::uint16_t last_emcy_code{0};
  std::uint32_t tpdos{0};             ///< TPDO1 frames received
  int cycles_since_tpdo{0};
  char device_name[32]{};             ///< 0x1008 (segmented upload), if the drive has it
};

/// One step of a drive's SDO start-up script (build_startup_script).
enum class StartupStepKind : std::uint8_t {
  kWrite,
  kCheckDeviceType,
  kReadName,
  kWaitMode,             ///< poll 0x6061 until it equals value (mode_timeout_us)
  kCheckSupportedModes,  ///< read 0x6502; every bit of value must be set
  kWaitStatus,           ///< poll 0x6041 until (sw & value >> 16) == (value & 0xFFFF) (enable_timeout_us)
  kWaitHoming,           ///< poll 0x6041 until bits 12 and 10 (attained, reached); bit 13 = error
};
/// Step flags: where homing takes the axis to Operation enabled, and where it is back.
inline constexpr std::uint8_t kStepPowersUp = 1, kStepPowersDown = 2;
struct StartupStep {
  StartupStepKind kind{StartupStepKind::kWrite};
  std::uint16_t index{0};
  std::uint8_t sub{0};
  std::uint8_t bytes{0};
  std::uint32_t value{0};
  std::uint8_t flags{0};
};
inline constexpr int kMaxStartupSteps = 96;

/// The SDO start-up script of drive `axis` (docs/canopen.md §Start-up), in
/// order: what the master reads, waits for and writes. Also what a bus
/// description checks against the drive's EDS (runs/bus_config.cpp), so the
/// check is of the script the master runs. Returns the number of steps.
inline int build_startup_script(const MasterConfig& config, int axis,
                              std::array<StartupStep, kMaxStartupSteps>& script) {
const DriveConfig& d = config.drives[axis];
const std::uint8_t node = d.node_id;
int n = 0;
auto add = [&](StartupStep st) {
  if (n < kMaxStartupSteps) script[n++] = st;
};
auto w = [&](std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t bytes,
             std::uint8_t flags = 0) { add({StartupStepKind::kWrite, index, sub, bytes, value, flags}); };
auto step = [&](StartupStepKind kind, std::uint16_t index, std::uint32_t value) {
  add({kind, index, 0, 0, value, 0});
};
using StepKind = StartupStepKind;
const auto mode = static_cast<std::int8_t>(d.mode);
step(StepKind::kCheckDeviceType, 0x1000, 0);
step(StepKind::kReadName, 0x1008, 0);
  if (d.check_supported_modes)
    step(StepKind::kCheckSupportedModes, 0x6502,
         supported_mode_bit(mode) | (d.homing.method != 0 ? supported_mode_bit(kHomingModeOfOperation) : 0));
  w(0x60C2, 1, 1, 1);                                      // interpolation period 1 · 10^−3 s
  w(0x60C2, 2, static_cast<std::uint8_t>(-3), 1);
  if (d.write_sync_period) w(0x1006, 0, config.cycle_us, 4);
  w(0x6072, 0, d.max_torque_permille, 2);
  if (d.software_limits) {
    w(0x607D, 1, static_cast<std::uint32_t>(d.min_position_counts), 4);
    w(0x607D, 2, static_cast<std::uint32_t>(d.max_position_counts), 4);
  }
  if (d.max_motor_speed > 0) w(0x6080, 0, d.max_motor_speed, 4);
  w(0x605A, 0, static_cast<std::uint16_t>(d.quick_stop_option), 2);
  w(0x6007, 0, static_cast<std::uint16_t>(d.abort_connection_option), 2);
  w(0x1017, 0, d.heartbeat_ms, 2);
  w(0x1016, 1, (std::uint32_t(config.master_node_id) << 16) | d.master_heartbeat_timeout_ms, 4);
  for (int k = 0; k < d.sdo_write_count; ++k)
    w(d.sdo_writes[k].index, d.sdo_writes[k].sub, d.sdo_writes[k].value, d.sdo_writes[k].bytes);
  // PDOs: disable (COB-ID bit 31) → clear mapping (count 0) → entries →
  // count → transmission type → enable (CANopenNode 301/CO_PDO.c order).
  auto pdo = [&](std::uint16_t comm, std::uint32_t cob, const PdoMap& map, std::uint8_t transmission) {
    const std::uint16_t mapping = static_cast<std::uint16_t>(comm + 0x200);
    w(comm, 1, 0x80000000u | cob, 4);
    if (map.count == 0) return;  // left disabled
    w(mapping, 0, 0, 1);
    for (std::uint8_t k = 0; k < map.count; ++k)
      w(mapping, static_cast<std::uint8_t>(k + 1), map.entries[k].mapping_value(), 4);
    w(mapping, 0, map.count, 1);
    w(comm, 2, transmission, 1);
    w(comm, 1, cob, 4);
  };
  pdo(0x1400, 0x200u + node, d.rpdo_map(), 1);
  pdo(0x1800, 0x180u + node, d.tpdo1_map(), 1);
  pdo(0x1801, 0x280u + node, d.tpdo2_map(), d.tpdo2_transmission());
  if (d.homing.method != 0) {
    // CiA 402 §9 homing, by SDO before NMT start: mode 6, method, offset,
    // speeds; to Operation enabled (each transition confirmed in 0x6041);
    // bit 4 starts it; 0x6041 bits 12 + 10 say attained; back to Ready to
    // switch on for the cyclic mode.
    w(0x6060, 0, static_cast<std::uint8_t>(kHomingModeOfOperation), 1);
    step(StepKind::kWaitMode, 0x6061, static_cast<std::uint8_t>(kHomingModeOfOperation));
    w(0x6098, 0, static_cast<std::uint8_t>(d.homing.method), 1);
    w(0x607C, 0, static_cast<std::uint32_t>(d.homing.home_offset_counts), 4);
    if (d.homing.switch_speed > 0) w(0x6099, 1, d.homing.switch_speed, 4);
    if (d.homing.zero_speed > 0) w(0x6099, 2, d.homing.zero_speed, 4);
    if (d.homing.acceleration > 0) w(0x609A, 0, d.homing.acceleration, 4);
    w(0x6040, 0, controlword::kShutdown, 2);
    step(StepKind::kWaitStatus, 0x6041, (0x6Fu << 16) | 0x21);  // Ready to switch on
    w(0x6040, 0, controlword::kSwitchOn, 2);
    step(StepKind::kWaitStatus, 0x6041, (0x6Fu << 16) | 0x23);  // Switched on
    w(0x6040, 0, controlword::kEnableOperation, 2, kStepPowersUp);  // from here the axis may move
    step(StepKind::kWaitStatus, 0x6041, (0x6Fu << 16) | 0x27);  // Operation enabled
    w(0x6040, 0, controlword::kEnableOperation | 0x10, 2);      // bit 4: homing operation start
    step(StepKind::kWaitHoming, 0x6041, static_cast<std::uint8_t>(d.homing.method));
    w(0x6040, 0, controlword::kShutdown, 2);
    add({StepKind::kWaitStatus, 0x6041, 0, 0, (0x6Fu << 16) | 0x21, kStepPowersDown});  // back, not enabled
  }
  w(0x6060, 0, static_cast<std::uint8_t>(mode), 1);
  step(StepKind::kWaitMode, 0x6061, static_cast<std::uint8_t>(mode));
return n;
}


class CanopenMaster {
 public:
  struct Counters {
    std::uint64_t cycles{0};
    std::uint64_t syncs{0};
    std::uint64_t frames_in{0};
    std::uint64_t error_frames{0};
    std::uint64_t tx_failures{0};
    std::uint64_t emcy{0};
    std::uint64_t later_errors{0};
    std::uint64_t foreign_syncs{0};  ///< SYNCs received that this master did not send
  };

  /// `config` must pass validate() (it is not checked again here).
  CanopenMaster(const MasterConfig& config, FrameSink& sink) : config_(config), sink_(&sink) {
    for (int i = 0; i < config_.drive_count; ++i) {
      Axis& a = axes_[i];
      a.node = config_.drives[i].node_id;
      a.sdo = SdoClient(a.node, sink_, config_.sdo_timeout_us);
      a.stepper = Cia402Stepper(config_.enable_timeout_us, 1);
      a.rx1 = config_.drives[i].tpdo1_map();
      a.rx2 = config_.drives[i].tpdo2_map();
      a.tx = config_.drives[i].rpdo_map();
      build_script(i);
    }
  }

  /// Begin start-up: NMT pre-operational to all, then the SDO scripts.
  void start(TimeUs now) {
    nmt(0x80, 0);
    phase_ = MasterPhase::kConfiguring;
    for (int i = 0; i < config_.drive_count; ++i) {
      axes_[i].step = 0;
      axes_[i].step_started = false;
      axes_[i].script_done = false;
    }
    next_hb_us_ = now;
  }

  void on_frame(const Frame& f, TimeUs now) {
    ++counters_.frames_in;
    if (f.is_error()) {
      ++counters_.error_frames;
      if (f.id & error_class::kBusOff) {
        bus_off_ = true;
        fail_all(MasterErrorCode::kBusOff, -1, Cia402Target::kDisableVoltage, now);
      }
      return;
    }
    if (f.id == 0x080 && !f.is_extended()) {
      on_sync_received(now);
      return;
    }
    const std::uint32_t fn = f.id & 0x780;
    const std::uint8_t node = static_cast<std::uint8_t>(f.id & 0x7F);
    const int i = axis_of(node);
    if (i < 0) return;
    Axis& a = axes_[i];
    switch (fn) {
      case 0x180:  // TPDO1, mapping rx1 (CST default {0x6041, 0x6064, 0x6077})
        if (f.len >= a.rx1.bytes()) {
          unpack(a.rx1, f, a.fb);
          ++a.fb.tpdos;
          a.fb.cycles_since_tpdo = 0;
          a.have_tpdo = true;
        }
        break;
      case 0x280:  // TPDO2, mapping rx2 (CSP/CSV default {0x606C, 0x6077})
        if (a.rx2.count > 0 && f.len >= a.rx2.bytes()) unpack(a.rx2, f, a.fb);
        break;
      case 0x580: a.sdo.on_frame(f, now); break;
      case 0x700:
        if (f.len >= 1) {
          a.fb.nmt_state = f.data[0];
          a.last_hb_us = now;
          if (f.data[0] == 0x00 && running_phase())  // a boot-up: the drive reset itself
            fail_all(MasterErrorCode::kHeartbeatLost, i, Cia402Target::kDisableVoltage, now);
        }
        break;
      case 0x080:
        if (f.len >= 3) {
          ++counters_.emcy;
          const std::uint16_t code = get_u16(&f.data[0]);
          a.fb.last_emcy_code = code;
          if (code != 0 && phase_ == MasterPhase::kConfiguring && a.powered) {
            // A drive that homes (in Operation enabled, by SDO) reports a fault:
            // the start-up fails at once, every homing axis is disabled.
            MasterError& e = fail_all(MasterErrorCode::kEmergency, i, Cia402Target::kDisableVoltage, now);
            if (e.axis == i && e.code == MasterErrorCode::kEmergency) {
              e.emcy_code = code;
              e.emcy_register = f.data[2];
            }
          } else if (code != 0 && phase_ == MasterPhase::kRunning) {
            MasterError& e = fail_all(MasterErrorCode::kEmergency, i, Cia402Target::kQuickStop, now);
            if (e.axis == i && e.code == MasterErrorCode::kEmergency) {
              e.emcy_code = code;
              e.emcy_register = f.data[2];
            }
          }
        }
        break;
      default: break;
    }
  }

  /// SDO scripts, timeouts and the supervisor. Call once per cycle, after
  /// the received frames and before the controller.
  void update(TimeUs now) {
    ++counters_.cycles;
    if (phase_ == MasterPhase::kConfiguring) run_scripts(now);
    if (phase_ == MasterPhase::kStartupFailed) disable_powered_axes(now);
    if (!running_phase() && phase_ != MasterPhase::kSafeStop) return;
    for (int i = 0; i < config_.drive_count; ++i) {
      Axis& a = axes_[i];
      ++a.fb.cycles_since_tpdo;
      // Communication loss → torque off on all axes (also after a quick stop).
      const bool hb_lost = now - a.last_hb_us > TimeUs(config_.heartbeat_timeout_ms) * 1000;
      if (hb_lost && !a.hb_lost) fail_all(MasterErrorCode::kHeartbeatLost, i, Cia402Target::kDisableVoltage, now);
      a.hb_lost = hb_lost;
      const bool tpdo_lost = config_.tpdo_timeout_cycles > 0 && a.fb.cycles_since_tpdo > config_.tpdo_timeout_cycles;
      if (tpdo_lost && !a.tpdo_lost) fail_all(MasterErrorCode::kTpdoTimeout, i, Cia402Target::kDisableVoltage, now);
      a.tpdo_lost = tpdo_lost;
      // cycles_since_tpdo is 1 on a cycle whose TPDO came in (this update counts itself).
      const int stale_cycles = a.fb.cycles_since_tpdo - 1;
      const bool stale = config_.stale_limit_cycles > 0 && stale_cycles > config_.stale_limit_cycles;
      if (stale && !a.stale && running_phase()) {
        MasterError& e = fail_all(MasterErrorCode::kStaleFeedback, i, Cia402Target::kQuickStop, now);
        if (e.axis == i && e.code == MasterErrorCode::kStaleFeedback) e.value = static_cast<std::uint32_t>(stale_cycles);
      }
      a.stale = stale;
      const Cia402State s = decode_statusword(a.fb.statusword);
      if (phase_ == MasterPhase::kRunning &&
          (s == Cia402State::kFault || s == Cia402State::kFaultReactionActive)) {
        MasterError& e = fail_all(MasterErrorCode::kDriveFault, i, Cia402Target::kQuickStop, now);
        if (e.axis == i && e.code == MasterErrorCode::kDriveFault) {
          e.state = s;
          e.value = a.fb.statusword;
        }
      }
    }
    if (phase_ == MasterPhase::kEnabling) check_enabling(now);
  }

  /// 402 steppers → RPDOs → SYNC → heartbeat. Call once per cycle, after the controller.
  void transmit(TimeUs now) {
    if (pdo_started_ && phase_ != MasterPhase::kIdle) {
      for (int i = 0; i < config_.drive_count; ++i) {
        Axis& a = axes_[i];
        const std::uint16_t cw = a.have_tpdo ? a.stepper.step(a.fb.statusword, now)
                                             : controlword::kDisableVoltage;
        const bool torque_ok = phase_ == MasterPhase::kRunning &&
                               a.stepper.state() == Cia402State::kOperationEnabled;
        // While enabling, the RPDO that carries Enable operation carries the
        // preload: the drive applies it from the SYNC it enters Operation enabled at.
        const bool preload = phase_ == MasterPhase::kEnabling && cw == controlword::kEnableOperation;
        tx(rpdo_frame(i, cw, torque_ok ? a.target : hold_target(i, preload)));
      }
      Frame sync;
      sync.id = 0x080;
      sync.len = 0;
      tx(sync);
      ++counters_.syncs;
      if (config_.own_frames_echoed && own_sync_echoes_ < 2) ++own_sync_echoes_;
    }
    if (config_.heartbeat_ms > 0 && now >= next_hb_us_) {
      Frame hb;
      hb.id = 0x700u + config_.master_node_id;
      hb.len = 1;
      hb.data[0] = 0x05;
      tx(hb);
      next_hb_us_ = now + TimeUs(config_.heartbeat_ms) * 1000;
    }
  }

  void poll(TimeUs now) {
    update(now);
    transmit(now);
  }

  /// The set-point of an axis in the units of its mode: CST ‰ of rated torque
  /// (clamped to ±0x6072), CSP counts (clamped to the software limits when
  /// they are configured), CSV counts/s. Sent only while running and the axis
  /// is Operation enabled; otherwise the RPDO carries the hold set-point
  /// (CST 0 ‰, CSP the position the drive last reported, CSV 0 counts/s).
  void set_target(int axis, std::int32_t value) { axes_[axis].target = clamp_target(axis, value); }
  /// CST: target torque, ‰ of rated, clamped to ±0x6072 (set_target of a CST axis).
  void set_target_torque(int axis, std::int16_t permille) { set_target(axis, permille); }
  /// The set-point sent with Enable operation during start-up, until the
  /// master runs and set_target() takes over: the holding torque of a
  /// vertical axis in CST (or the set-point that makes the drive's inner
  /// loop produce it in CSP/CSV, can/inner_loop.hpp), so it does not drop in
  /// the cycles between its enable and the loop's first command. Without one:
  /// the hold set-point (see set_target).
  void set_enable_target(int axis, std::int32_t value) {
    axes_[axis].enable_target = clamp_target(axis, value);
    axes_[axis].has_enable_target = true;
  }
  /// CST: the enable torque, ‰ (set_enable_target of a CST axis).
  void set_enable_torque(int axis, std::int16_t permille) { set_enable_target(axis, permille); }
  /// The enable gate: while closed, start-up runs to PDOs but no axis is
  /// taken beyond Switch on disabled (the application checks the first
  /// positions: drive_startup.hpp, StartupCheck). Open by default; open_enable()
  /// lets the steppers go on to Operation enabled.
  void close_enable() { enable_open_ = false; }
  void open_enable(TimeUs now) {
    if (enable_open_) return;
    enable_open_ = true;
    if (phase_ == MasterPhase::kEnabling)
      for (int i = 0; i < config_.drive_count; ++i) axes_[i].stepper.set_target(Cia402Target::kOperationEnabled, now);
  }
  bool enable_open() const { return enable_open_; }
  /// Application stop: quick stop (or torque off) on every axis.
  void request_quick_stop(TimeUs now) {
    fail_all(MasterErrorCode::kStopRequested, -1, Cia402Target::kQuickStop, now);
  }
  void request_torque_off(TimeUs now) {
    fail_all(MasterErrorCode::kStopRequested, -1, Cia402Target::kDisableVoltage, now);
  }
  /// NMT to one node (0 = all): 0x01 start, 0x02 stop, 0x80 pre-op, 0x81/0x82 reset.
  void nmt(std::uint8_t command, std::uint8_t node) {
    Frame f;
    f.id = 0x000;
    f.len = 2;
    f.data[0] = command;
    f.data[1] = node;
    tx(f);
  }

  MasterPhase phase() const { return phase_; }
  const MasterError& error() const { return error_; }
  bool bus_off() const { return bus_off_; }
  int axis_count() const { return config_.drive_count; }
  const AxisFeedback& feedback(int axis) const { return axes_[axis].fb; }
  Cia402State state(int axis) const { return decode_statusword(axes_[axis].fb.statusword); }
  const Cia402Stepper& stepper(int axis) const { return axes_[axis].stepper; }
  std::uint16_t last_controlword(int axis) const { return axes_[axis].stepper.last_controlword(); }
  /// The SDO client of an axis, for application transfers once running
  /// (the start-up scripts own it before).
  SdoClient& sdo(int axis) { return axes_[axis].sdo; }
  const Counters& counters() const { return counters_; }
  const MasterConfig& config() const { return config_; }
  /// Number of start-up script steps of an axis (for tests).
  int script_length(int axis) const { return axes_[axis].steps; }

 private:
  using StepKind = StartupStepKind;
  using Step = StartupStep;
  static constexpr int kMaxSteps = kMaxStartupSteps;
  struct Axis {
    std::uint8_t node{0};
    SdoClient sdo{};
    Cia402Stepper stepper{};
    std::array<Step, kMaxSteps> script{};
    int steps{0};
    int step{0};
    bool step_started{false};
    bool script_done{false};
    TimeUs step_since_us{0};
    AxisFeedback fb{};
    bool have_tpdo{false};
    TimeUs last_hb_us{0};
    bool hb_lost{false};
    bool tpdo_lost{false};
    bool stale{false};
    PdoMap rx1{}, rx2{}, tx{};  ///< TPDO1, TPDO2 (drive → master) and RPDO1 (master → drive) mappings
    std::int32_t target{0};
    std::int32_t enable_target{0};
    bool has_enable_target{false};
    bool powered{false};          ///< homing may have it in Operation enabled (by SDO, before NMT start)
    bool disable_pending{false};  ///< start-up failed while powered: Disable voltage by SDO, then re-read 0x6041
    int disable_phase{0};
  };

  /// A start-up that fails while homing has drives in Operation enabled (by
  /// SDO, before any PDO runs) takes every such drive to Switch on disabled by
  /// SDO — 0x6040 = Disable voltage, then 0x6041 read back so the wind-down
  /// sees the state — each after its SDO client's transfer in flight ends.
  void mark_powered_axes_for_disable() {
    for (int i = 0; i < config_.drive_count; ++i)
      if (axes_[i].powered) axes_[i].disable_pending = true;
  }
  void disable_powered_axes(TimeUs now) {
    for (int i = 0; i < config_.drive_count; ++i) {
      Axis& a = axes_[i];
      if (!a.disable_pending) continue;
      a.sdo.poll(now);
      if (a.sdo.status() == SdoStatus::kBusy) continue;
      if (a.disable_phase == 0) {
        a.sdo.start_write(0x6040, 0, controlword::kDisableVoltage, 2, now);
        a.disable_phase = 1;
      } else if (a.disable_phase == 1) {
        a.sdo.start_read(0x6041, 0, now);
        a.disable_phase = 2;
      } else {
        if (a.sdo.status() == SdoStatus::kDone) {
          a.fb.statusword = static_cast<std::uint16_t>(a.sdo.value());
          a.powered = decode_statusword(a.fb.statusword) == Cia402State::kOperationEnabled;
        }
        a.disable_phase = a.powered ? 0 : 3;  // still enabled: try again
        a.disable_pending = a.powered;
      }
    }
  }

  std::int32_t clamp_target(int axis, std::int32_t v) const {
    const DriveConfig& d = config_.drives[axis];
    if (d.mode == DriveMode::kCst) {
      const std::int32_t lim = d.max_torque_permille;
      return v > lim ? lim : (v < -lim ? -lim : v);
    }
    if (d.mode == DriveMode::kCsp && d.software_limits)
      return v > d.max_position_counts ? d.max_position_counts : (v < d.min_position_counts ? d.min_position_counts : v);
    return v;
  }
  /// The set-point while the axis is not (yet) under the loop's command.
  std::int32_t hold_target(int i, bool preload) const {
    const Axis& a = axes_[i];
    if (preload && a.has_enable_target) return a.enable_target;
    return config_.drives[i].mode == DriveMode::kCsp ? clamp_target(i, a.fb.position_counts) : 0;
  }
  /// RPDO1 of axis i: each mapped object little-endian in mapping order.
  Frame rpdo_frame(int i, std::uint16_t cw, std::int32_t target) const {
    const Axis& a = axes_[i];
    const std::uint16_t target_index = target_object(config_.drives[i].mode);
    Frame f;
    f.id = 0x200u + a.node;
    std::uint8_t off = 0;
    for (int k = 0; k < a.tx.count; ++k) {
      const PdoEntry& e = a.tx.entries[k];
      std::uint32_t v = 0;
      if (e.index == 0x6040) v = cw;
      else if (e.index == target_index) v = static_cast<std::uint32_t>(target);
      for (int b = 0; b < e.bits / 8; ++b) f.data[off++] = static_cast<std::uint8_t>(v >> (8 * b));
    }
    f.len = off;
    return f;
  }
  /// A TPDO into the feedback, by the mapping the master wrote.
  static void unpack(const PdoMap& map, const Frame& f, AxisFeedback& fb) {
    std::uint8_t off = 0;
    for (int k = 0; k < map.count; ++k) {
      const PdoEntry& e = map.entries[k];
      std::uint32_t raw = 0;
      for (int b = 0; b < e.bits / 8; ++b) raw |= std::uint32_t{f.data[off++]} << (8 * b);
      switch (e.index) {
        case 0x6041: fb.statusword = static_cast<std::uint16_t>(raw); break;
        case 0x6064: fb.position_counts = static_cast<std::int32_t>(raw); break;
        case 0x606C: fb.velocity_counts_per_s = static_cast<std::int32_t>(raw); break;
        case 0x6077: fb.torque_actual_permille = static_cast<std::int16_t>(raw); break;
        case 0x6061: fb.mode_display = static_cast<std::int8_t>(raw); break;
        case 0x60F4: fb.following_error_counts = static_cast<std::int32_t>(raw); break;
        default: break;
      }
    }
  }

  bool running_phase() const { return phase_ == MasterPhase::kEnabling || phase_ == MasterPhase::kRunning; }
  int axis_of(std::uint8_t node) const {
    for (int i = 0; i < config_.drive_count; ++i)
      if (axes_[i].node == node) return i;
    return -1;
  }
  /// The master is the only SYNC producer (CiA 301: one SYNC producer per network): a SYNC it did not
  /// send means a second producer (another master, a stuck tool) stepping the
  /// drives at its own rate, so the drives' PDOs no longer follow this loop.
  /// With config.own_frames_echoed the link hands back the master's own
  /// frames: each SYNC sent may come back once (at most two outstanding),
  /// any SYNC beyond that is foreign.
  void on_sync_received(TimeUs now) {
    if (phase_ == MasterPhase::kIdle) return;  // not on the bus yet
    if (config_.own_frames_echoed && own_sync_echoes_ > 0) {
      --own_sync_echoes_;
      return;
    }
    ++counters_.foreign_syncs;
    fail_all(MasterErrorCode::kForeignSync, -1, Cia402Target::kQuickStop, now);
  }
  void tx(const Frame& f) {
    if (sink_->send(f) != TxStatus::kOk) ++counters_.tx_failures;
  }

  void build_script(int i) { axes_[i].steps = build_startup_script(config_, i, axes_[i].script); }

  void run_scripts(TimeUs now) {
    bool all_done = true;
    for (int i = 0; i < config_.drive_count && phase_ == MasterPhase::kConfiguring; ++i) {
      Axis& a = axes_[i];
      a.sdo.poll(now);
      if (!a.script_done) advance_script(i, now);
      all_done = all_done && a.script_done;
    }
    if (phase_ == MasterPhase::kConfiguring && all_done) {
      nmt(0x01, 0);  // start all: PDOs run from now on
      phase_ = MasterPhase::kEnabling;
      pdo_started_ = true;
      for (int i = 0; i < config_.drive_count; ++i) {
        axes_[i].last_hb_us = now;  // the consumer's grace starts here
        axes_[i].fb.cycles_since_tpdo = 0;
        if (enable_open_) axes_[i].stepper.set_target(Cia402Target::kOperationEnabled, now);
      }
    }
  }

  void advance_script(int i, TimeUs now) {
    Axis& a = axes_[i];
    if (a.step >= a.steps) {
      a.script_done = true;
      return;
    }
    const Step& s = a.script[a.step];
    if (!a.step_started) {
      a.step_started = true;
      a.step_since_us = now;
      if (s.flags & kStepPowersUp) a.powered = true;
      issue(a, s, now);
      return;
    }
    const SdoStatus st = a.sdo.status();
    if (st == SdoStatus::kBusy) return;
    if (st == SdoStatus::kTxFailed) {
      startup_error(i, MasterErrorCode::kSdoTxFailed, s, 0, now);
      return;
    }
    if (st == SdoStatus::kAborted) {
      if (s.kind == StepKind::kReadName) {  // 0x1008 is optional
        next_step(a);
        return;
      }
      startup_error(i, MasterErrorCode::kSdoAbort, s, a.sdo.abort_code(), now);
      return;
    }
    // kDone
    switch (s.kind) {
      case StepKind::kCheckDeviceType:
        if ((a.sdo.value() & 0xFFFF) != 0x0192) {
          MasterError& e = startup_error(i, MasterErrorCode::kWrongDeviceType, s, 0, now);
          e.value = a.sdo.value();
          return;
        }
        break;
      case StepKind::kReadName: {
        const std::size_t n = a.sdo.size() < sizeof a.fb.device_name - 1 ? a.sdo.size()
                                                                          : sizeof a.fb.device_name - 1;
        a.fb.device_name[n] = '\0';
        break;
      }
      case StepKind::kWaitMode:
        if (static_cast<std::int8_t>(a.sdo.value() & 0xFF) != static_cast<std::int8_t>(s.value)) {
          if (now - a.step_since_us > config_.mode_timeout_us) {
            MasterError& e = startup_error(i, MasterErrorCode::kModeNotReached, s, 0, now);
            e.value = a.sdo.value() & 0xFF;
            e.abort_code = s.value;  // the mode expected
            return;
          }
          a.sdo.start_read(s.index, s.sub, now);  // poll again next cycle
          return;
        }
        break;
      case StepKind::kCheckSupportedModes:
        a.fb.supported_modes = a.sdo.value();
        if ((a.sdo.value() & s.value) != s.value) {
          const std::uint32_t missing = s.value & ~a.sdo.value();
          MasterError& e = startup_error(i, MasterErrorCode::kModeNotSupported, s, 0, now);
          e.value = a.sdo.value();
          // The mode whose bit is missing (the cyclic mode before homing).
          const auto cyclic = static_cast<std::int8_t>(config_.drives[i].mode);
          e.abort_code = (missing & supported_mode_bit(cyclic)) ? static_cast<std::uint32_t>(cyclic)
                                                                  : std::uint32_t{kHomingModeOfOperation};
          return;
        }
        break;
      case StepKind::kWaitStatus: {
        const std::uint16_t sw = static_cast<std::uint16_t>(a.sdo.value());
        a.fb.statusword = sw;
        if ((sw & (s.value >> 16)) != (s.value & 0xFFFF)) {
          if (now - a.step_since_us > config_.enable_timeout_us) {
            MasterError& e = startup_error(i, MasterErrorCode::kEnableTimeout, s, 0, now);
            e.state = decode_statusword(sw);
            e.value = sw;
            return;
          }
          a.sdo.start_read(s.index, s.sub, now);
          return;
        }
        break;
      }
      case StepKind::kWaitHoming: {
        const std::uint16_t sw = static_cast<std::uint16_t>(a.sdo.value());
        a.fb.statusword = sw;
        // Bit 13 homing error, or the drive left Operation enabled (a fault, a
        // quick stop, a disable) while homing: an error at once, not a timeout.
        const Cia402State st = decode_statusword(sw);
        const bool error = (sw & (1u << 13)) || st != Cia402State::kOperationEnabled;
        const bool attained = (sw & (1u << 12)) && (sw & (1u << 10));
        const bool late = now - a.step_since_us > config_.drives[i].homing.timeout_us;
        if (error || (!attained && late)) {
          MasterError& e = startup_error(i, error ? MasterErrorCode::kHomingError : MasterErrorCode::kHomingTimeout,
                                         s, 0, now);
          e.value = sw;
          e.state = st;
          e.abort_code = s.value;  // the method
          return;  // startup_error disables every powered axis (disable_powered_axes)
        }
        if (!attained) {
          a.sdo.start_read(s.index, s.sub, now);
          return;
        }
        break;
      }
      case StepKind::kWrite: break;
    }
    if (s.flags & kStepPowersDown) a.powered = false;  // back at Ready to switch on
    next_step(a);
    if (a.step < a.steps) {  // issue the next request in the same cycle
      a.step_started = true;
      a.step_since_us = now;
      if (a.script[a.step].flags & kStepPowersUp) a.powered = true;
      issue(a, a.script[a.step], now);
    } else {
      a.script_done = true;
    }
  }
  static void next_step(Axis& a) {
    ++a.step;
    a.step_started = false;
  }
  void issue(Axis& a, const Step& s, TimeUs now) {
    switch (s.kind) {
      case StepKind::kWrite: a.sdo.start_write(s.index, s.sub, s.value, s.bytes, now); break;
      case StepKind::kCheckDeviceType:
      case StepKind::kWaitMode:
      case StepKind::kCheckSupportedModes:
      case StepKind::kWaitStatus:
      case StepKind::kWaitHoming: a.sdo.start_read(s.index, s.sub, now); break;
      case StepKind::kReadName:
        a.sdo.start_upload(s.index, s.sub, reinterpret_cast<std::uint8_t*>(a.fb.device_name),
                           sizeof a.fb.device_name - 1, now);
        break;
    }
  }

  void check_enabling(TimeUs now) {
    if (!enable_open_) return;  // the steppers wait at Switch on disabled (close_enable)
    bool all = true;
    for (int i = 0; i < config_.drive_count; ++i) {
      const Axis& a = axes_[i];
      if (a.stepper.status() == Cia402StepStatus::kTimeout || a.stepper.status() == Cia402StepStatus::kFault) {
        MasterError& e = record(MasterErrorCode::kEnableTimeout, i, now);
        if (e.axis == i && e.code == MasterErrorCode::kEnableTimeout) {
          e.state = a.stepper.state();
          e.value = a.fb.statusword;
        }
        stop_all(Cia402Target::kDisableVoltage, now);
        phase_ = MasterPhase::kStartupFailed;
        return;
      }
      all = all && a.stepper.status() == Cia402StepStatus::kReached;
    }
    if (all) {
      // The first set-points of the running phase, until the application sets
      // its own: what the enable carried (a CSP drive must not see target 0).
      for (int i = 0; i < config_.drive_count; ++i) axes_[i].target = hold_target(i, true);
      phase_ = MasterPhase::kRunning;
    }
  }

  MasterError& record(MasterErrorCode code, int axis, TimeUs now) {
    if (error_.code != MasterErrorCode::kNone) {
      ++counters_.later_errors;
      return error_;
    }
    error_ = MasterError{};
    error_.code = code;
    error_.axis = axis;
    error_.node_id = axis >= 0 ? axes_[axis].node : 0;
    error_.time_us = now;
    return error_;
  }
  MasterError& startup_error(int axis, MasterErrorCode code, const Step& s, std::uint32_t abort_code, TimeUs now) {
    MasterError& e = record(code, axis, now);
    if (e.axis == axis && e.code == code) {
      e.index = s.index;
      e.subindex = s.sub;
      e.write = s.kind == StepKind::kWrite;
      e.abort_code = abort_code;
    }
    phase_ = MasterPhase::kStartupFailed;
    mark_powered_axes_for_disable();
    return e;
  }
  void stop_all(Cia402Target target, TimeUs now) {
    for (int i = 0; i < config_.drive_count; ++i) {
      Axis& a = axes_[i];
      // Torque off wins over quick stop; never go back up from a stop.
      if (a.stepper.target() == Cia402Target::kDisableVoltage && phase_ == MasterPhase::kSafeStop) continue;
      a.stepper.set_target(target, now);
      a.target = 0;
      a.has_enable_target = false;
    }
  }
  /// Safe stop of every axis with `target`; keeps the first error.
  MasterError& fail_all(MasterErrorCode code, int axis, Cia402Target target, TimeUs now) {
    MasterError& e = record(code, axis, now);
    if (phase_ == MasterPhase::kConfiguring) {
      phase_ = MasterPhase::kStartupFailed;
      mark_powered_axes_for_disable();
      return e;
    }
    if (phase_ == MasterPhase::kIdle) return e;
    stop_all(target, now);
    if (phase_ == MasterPhase::kStartupFailed) return e;
    phase_ = MasterPhase::kSafeStop;
    return e;
  }

  MasterConfig config_;
  FrameSink* sink_;
  std::array<Axis, kMaxDrives> axes_{};
  MasterPhase phase_{MasterPhase::kIdle};
  MasterError error_{};
  Counters counters_{};
  TimeUs next_hb_us_{0};
  bool bus_off_{false};
  bool pdo_started_{false};  ///< NMT start sent: RPDO + SYNC every cycle from then on
  int own_sync_echoes_{0};   ///< own_frames_echoed: SYNCs sent whose echo has not come back yet
  bool enable_open_{true};   ///< close_enable() / open_enable()
};

}  // namespace pkm::can
