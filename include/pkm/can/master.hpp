#pragma once
/// \file master.hpp
/// The CANopen master for N CiA 402 drives in cyclic synchronous torque mode:
/// NMT, heartbeat producer and consumer, SDO start-up scripts (expedited and
/// segmented), static PDO configuration in the order drives enforce, SYNC
/// producer, EMCY consumer, one non-blocking 402 stepper per axis, and the
/// supervisor that turns faults into a safe stop of all axes.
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
      return std::snprintf(out, n, "%s: %.*s: 0x6061 = %d, expected %d (CST)", head, int(what.size()),
                           what.data(), static_cast<std::int8_t>(e.value), 10);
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
  std::uint8_t nmt_state{0xFF};       ///< last heartbeat state (0xFF: none yet)
  std::uint16_t last_emcy_code{0};
  std::uint32_t tpdos{0};             ///< TPDO1 frames received
  int cycles_since_tpdo{0};
  char device_name[32]{};             ///< 0x1008 (segmented upload), if the drive has it
};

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
      case 0x180:  // TPDO1 {0x6041, 0x6064, 0x6077}
        if (f.len >= 8) {
          a.fb.statusword = get_u16(&f.data[0]);
          a.fb.position_counts = static_cast<std::int32_t>(get_u32(&f.data[2]));
          a.fb.torque_actual_permille = static_cast<std::int16_t>(get_u16(&f.data[6]));
          ++a.fb.tpdos;
          a.fb.cycles_since_tpdo = 0;
          a.have_tpdo = true;
        }
        break;
      case 0x280:  // TPDO2 {0x606C}
        if (f.len >= 4) a.fb.velocity_counts_per_s = static_cast<std::int32_t>(get_u32(&f.data[0]));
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
          if (code != 0 && phase_ == MasterPhase::kRunning) {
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
        const std::int16_t torque = torque_ok ? a.target_permille : (preload ? a.enable_permille : 0);
        Frame f;
        f.id = 0x200u + a.node;
        f.len = 4;
        put_u16(&f.data[0], cw);
        put_u16(&f.data[2], static_cast<std::uint16_t>(torque));
        tx(f);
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

  /// Target torque for an axis, ‰ of rated, clamped to ±0x6072. Sent only
  /// while running and the axis is Operation enabled; else 0.
  void set_target_torque(int axis, std::int16_t permille) {
    const std::int16_t lim = static_cast<std::int16_t>(config_.drives[axis].max_torque_permille);
    axes_[axis].target_permille = permille > lim ? lim : (permille < -lim ? static_cast<std::int16_t>(-lim) : permille);
  }
  /// Torque (‰ of rated, clamped to ±0x6072) sent with Enable operation during
  /// start-up, until the master runs and set_target_torque() takes over: the
  /// holding torque of a vertical axis, so it does not drop in the cycles
  /// between its enable and the loop's first command. Default 0.
  void set_enable_torque(int axis, std::int16_t permille) {
    const std::int16_t lim = static_cast<std::int16_t>(config_.drives[axis].max_torque_permille);
    axes_[axis].enable_permille = permille > lim ? lim : (permille < -lim ? static_cast<std::int16_t>(-lim) : permille);
  }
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
  enum class StepKind : std::uint8_t { kWrite, kCheckDeviceType, kReadName, kWaitMode };
  struct Step {
    StepKind kind{StepKind::kWrite};
    std::uint16_t index{0};
    std::uint8_t sub{0};
    std::uint8_t bytes{0};
    std::uint32_t value{0};
  };
  static constexpr int kMaxSteps = 40;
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
    std::int16_t target_permille{0};
    std::int16_t enable_permille{0};
  };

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

  void build_script(int i) {
    Axis& a = axes_[i];
    const DriveConfig& d = config_.drives[i];
    auto w = [&a](std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t bytes) {
      a.script[a.steps++] = Step{StepKind::kWrite, index, sub, bytes, value};
    };
    a.steps = 0;
    a.script[a.steps++] = Step{StepKind::kCheckDeviceType, 0x1000, 0, 4, 0};
    a.script[a.steps++] = Step{StepKind::kReadName, 0x1008, 0, 0, 0};
    w(0x60C2, 1, 1, 1);                                      // interpolation period 1 · 10^−3 s
    w(0x60C2, 2, static_cast<std::uint8_t>(-3), 1);
    if (d.write_sync_period) w(0x1006, 0, config_.cycle_us, 4);
    w(0x6072, 0, d.max_torque_permille, 2);
    w(0x605A, 0, static_cast<std::uint16_t>(d.quick_stop_option), 2);
    w(0x6007, 0, static_cast<std::uint16_t>(d.abort_connection_option), 2);
    w(0x1017, 0, d.heartbeat_ms, 2);
    w(0x1016, 1, (std::uint32_t(config_.master_node_id) << 16) | d.master_heartbeat_timeout_ms, 4);
    // PDOs: disable (COB-ID bit 31) → clear mapping (count 0) → entries →
    // count → transmission type → enable (CANopenNode 301/CO_PDO.c order).
    const std::uint32_t rpdo = 0x200u + a.node, tpdo1 = 0x180u + a.node, tpdo2 = 0x280u + a.node;
    w(0x1400, 1, 0x80000000u | rpdo, 4);
    w(0x1600, 0, 0, 1);
    w(0x1600, 1, 0x60400010, 4);
    w(0x1600, 2, 0x60710010, 4);
    w(0x1600, 0, 2, 1);
    w(0x1400, 2, 1, 1);
    w(0x1400, 1, rpdo, 4);
    w(0x1800, 1, 0x80000000u | tpdo1, 4);
    w(0x1A00, 0, 0, 1);
    w(0x1A00, 1, 0x60410010, 4);
    w(0x1A00, 2, 0x60640020, 4);
    w(0x1A00, 3, 0x60770010, 4);
    w(0x1A00, 0, 3, 1);
    w(0x1800, 2, 1, 1);
    w(0x1800, 1, tpdo1, 4);
    w(0x1801, 1, 0x80000000u | tpdo2, 4);
    if (d.velocity_tpdo) {
      w(0x1A01, 0, 0, 1);
      w(0x1A01, 1, 0x606C0020, 4);
      w(0x1A01, 0, 1, 1);
      w(0x1801, 2, d.velocity_tpdo_every, 1);
      w(0x1801, 1, tpdo2, 4);
    }
    w(0x6060, 0, 10, 1);  // cyclic synchronous torque
    a.script[a.steps++] = Step{StepKind::kWaitMode, 0x6061, 0, 1, 10};
  }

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
        axes_[i].stepper.set_target(Cia402Target::kOperationEnabled, now);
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
            return;
          }
          a.sdo.start_read(s.index, s.sub, now);  // poll again next cycle
          return;
        }
        break;
      case StepKind::kWrite: break;
    }
    next_step(a);
    if (a.step < a.steps) {  // issue the next request in the same cycle
      a.step_started = true;
      a.step_since_us = now;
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
      case StepKind::kWaitMode: a.sdo.start_read(s.index, s.sub, now); break;
      case StepKind::kReadName:
        a.sdo.start_upload(s.index, s.sub, reinterpret_cast<std::uint8_t*>(a.fb.device_name),
                           sizeof a.fb.device_name - 1, now);
        break;
    }
  }

  void check_enabling(TimeUs now) {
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
    if (all) phase_ = MasterPhase::kRunning;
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
    return e;
  }
  void stop_all(Cia402Target target, TimeUs now) {
    for (int i = 0; i < config_.drive_count; ++i) {
      Axis& a = axes_[i];
      // Torque off wins over quick stop; never go back up from a stop.
      if (a.stepper.target() == Cia402Target::kDisableVoltage && phase_ == MasterPhase::kSafeStop) continue;
      a.stepper.set_target(target, now);
      a.target_permille = 0;
      a.enable_permille = 0;
    }
  }
  /// Safe stop of every axis with `target`; keeps the first error.
  MasterError& fail_all(MasterErrorCode code, int axis, Cia402Target target, TimeUs now) {
    MasterError& e = record(code, axis, now);
    if (phase_ == MasterPhase::kConfiguring) {
      phase_ = MasterPhase::kStartupFailed;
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
};

}  // namespace pkm::can
