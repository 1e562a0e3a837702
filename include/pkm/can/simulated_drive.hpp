#pragma once
/// \file simulated_drive.hpp
/// A CiA 402 servo drive as a CANopen slave, for tests and `pkm drive-sim`:
/// NMT slave + boot-up + heartbeat producer (0x1017), master-heartbeat
/// consumer (0x1016:1) with the abort-connection reaction (0x6007), SDO
/// server (expedited + segmented upload and download), PDO mapping with the
/// disable → clear → map → count → enable order CANopenNode enforces
/// (301/CO_PDO.c OD_write_PDO_mapping), synchronous RPDO/TPDO on SYNC, the
/// 402 state machine driven by 0x6040, the cyclic modes with a stated inner
/// loop (can/inner_loop.hpp; torque clamped by 0x6072, set as 0x6077):
///   CST  torque = 0x6071 target torque
///   CSP  torque = kp (0x607A − 0x6064) − kd 0x606C, 0x607A clamped to 0x607D
///   CSV  torque = kv (0x60FF − 0x606C), 0x60FF clamped to 0x6080 (rpm)
/// evaluated when a SYNC applies the RPDO and held until the next; CiA 402
/// homing (mode 6): methods 35/37 (current position) and 19–22 (home switch,
/// searched at 0x6099:1 by the plant coupling: homing_velocity_counts_per_s);
/// 0x6502 supported modes as configured; EMCY (0x80 + id) on injected faults.
/// Positions: 0x6064 = the raw encoder counts the plant sets + the offset
/// homing establishes (0 before; an incremental encoder counts from 0 at power-on).
///
/// Frames in via on_frame(), timed work in poll(); the plant (position,
/// velocity) is set from outside between SYNCs. Fixed-size object
/// dictionary; no allocation after construction.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cmath>
#include <cstring>

#include "pkm/can/cia402.hpp"
#include "pkm/can/frame.hpp"
#include "pkm/can/sdo_client.hpp"
#include "pkm/can/transport.hpp"

namespace pkm::can {

/// Fault injection and quirks of one simulated drive.
struct SimulatedDriveOptions {
  int mode_display_delay_syncs_or_polls{3};  ///< polls until 0x6061 follows 0x6060
  bool ignore_switch_on{false};      ///< STO-like: stays in Ready to switch on
  std::uint16_t abort_index{0};      ///< any SDO access to this object aborts …
  std::uint8_t abort_sub{0};
  std::uint32_t abort_code{0};       ///< … with this code (0 = off)
  bool heartbeat_enabled{true};      ///< false: never produce heartbeats (to test the consumer)
  std::uint32_t supported_modes{0x000003A0};  ///< 0x6502: bit 5 hm, 7 csp, 8 csv, 9 cst
  /// The inner loop in drive units (can/inner_loop.hpp in SI; `pkm drive-sim` converts):
  double csp_kp_permille_per_count{0};          ///< CSP ‰ of rated torque per count of error
  double csp_kd_permille_per_count_per_s{0};    ///< CSP ‰ per count/s of velocity
  double csv_kv_permille_per_count_per_s{0};    ///< CSV ‰ per count/s of velocity error
  double counts_per_rev{131072};                ///< for 0x6080 (rpm) → counts/s
  bool has_home_switch{false};                  ///< a home switch at …
  std::int32_t home_switch_counts{0};           ///< … this raw encoder position
};

class SimulatedDrive {
 public:
  static constexpr std::uint32_t kDeviceType402 = 0x00020192;  ///< 0x1000: profile 402, servo

  SimulatedDrive() = default;
  SimulatedDrive(std::uint8_t node_id, FrameSink* sink, const SimulatedDriveOptions& options = {})
      : id_(node_id), sink_(sink), options_(options) {
    build_dictionary();
  }

  /// Power on: boot-up message, then pre-operational.
  void start(TimeUs now) {
    nmt_ = 0x7F;
    state_ = Cia402State::kSwitchOnDisabled;  // transitions 0 and 1 are immediate here
    update_statusword();
    send_heartbeat_frame(0x00);
    next_hb_us_ = now;
  }

  void on_frame(const Frame& f, TimeUs now) {
    if (f.is_error()) return;
    if (f.id == 0x000 && f.len >= 2) {
      on_nmt(f.data[0], f.data[1], now);
    } else if (f.id == 0x080) {
      if (nmt_ == 0x05) on_sync();
    } else if (f.id == SdoClient::kRequestBase + id_ && f.len == 8) {
      on_sdo(f);
    } else if (nmt_ == 0x05 && f.id == (value(0x1400, 1) & 0x7FF) && !(value(0x1400, 1) >> 31)) {
      rpdo_ = f;
      rpdo_pending_ = true;
    } else if (f.id == 0x700u + consumer_node() && f.len >= 1) {
      master_hb_us_ = now;
      master_hb_seen_ = true;
    }
  }

  void poll(TimeUs now) {
    const std::uint32_t hb_ms = value(0x1017, 0);
    if (hb_ms > 0 && options_.heartbeat_enabled && now >= next_hb_us_) {
      send_heartbeat_frame(nmt_);
      next_hb_us_ = now + TimeUs(hb_ms) * 1000;
    }
    if (mode_delay_ > 0 && --mode_delay_ == 0) set(0x6061, 0, value(0x6060, 0));
    // Master heartbeat consumer (0x1016:1 = node << 16 | time ms).
    const std::uint32_t consumer = value(0x1016, 1);
    const TimeUs consumer_us = TimeUs(consumer & 0xFFFF) * 1000;
    if (consumer_us > 0 && master_hb_seen_ && now - master_hb_us_ > consumer_us) {
      master_hb_seen_ = false;
      ++master_heartbeat_losses_;
      send_emcy(0x8130, 0x11);  // life guard / heartbeat error; register: generic + communication
      apply_abort_connection();
    }
  }

  // --- fault injection and plant coupling ------------------------------------
  /// A drive-internal fault: Fault reaction active now, Fault on the next
  /// SYNC; EMCY `code` is sent. Cleared by a fault-reset edge unless persistent.
  void inject_fault(std::uint16_t code, bool persistent = false) {
    state_ = Cia402State::kFaultReactionActive;
    homing_active_ = false;
    fault_persistent_ = persistent;
    set(0x603F, 0, code);
    set(0x1001, 0, 0x01);
    update_statusword();  // an SDO read of 0x6041 sees it at once (homing polls by SDO)
    send_emcy(code, 0x01);
  }
  /// A local quick stop (the drive's own stop input held active; `pkm
  /// drive-sim` on SIGINT/SIGTERM): Operation enabled → Quick stop active,
  /// torque 0 from now on, and no controlword enables it again (transition 16
  /// is refused); the next TPDO shows it. Other states stay as they are.
  void quick_stop() {
    local_stop_ = true;
    if (state_ == Cia402State::kOperationEnabled) state_ = Cia402State::kQuickStopActive;
    update_statusword();
  }
  /// The raw encoder position from the plant; 0x6064 reports it plus the homing offset.
  void set_position_counts(std::int32_t counts) {
    raw_counts_ = counts;
    set(0x6064, 0, static_cast<std::uint32_t>(counts + position_offset_));
    if (homing_active_) check_home_switch();
  }
  /// While a home-switch search runs: the velocity (raw counts/s) the drive
  /// moves its slider at, for the plant coupling to integrate; else 0.
  std::int32_t homing_velocity_counts_per_s() const { return homing_active_ ? homing_velocity_ : 0; }
  bool homing_attained() const { return homing_attained_; }
  std::int32_t position_offset_counts() const { return position_offset_; }
  void set_velocity_counts(std::int32_t counts_per_s) { set(0x606C, 0, static_cast<std::uint32_t>(counts_per_s)); }
  void set_options(const SimulatedDriveOptions& o) {
    options_ = o;
    set(0x6502, 0, o.supported_modes);
  }

  /// The torque the drive applies now, ‰ of rated (0 unless Operation enabled).
  std::int16_t torque_actual_permille() const { return static_cast<std::int16_t>(value(0x6077, 0)); }
  Cia402State state() const { return state_; }
  std::uint8_t nmt_state() const { return nmt_; }
  std::uint16_t statusword() const { return static_cast<std::uint16_t>(value(0x6041, 0)); }
  std::uint16_t controlword() const { return static_cast<std::uint16_t>(value(0x6040, 0)); }
  std::int8_t mode_display() const { return static_cast<std::int8_t>(value(0x6061, 0)); }
  std::uint8_t node_id() const { return id_; }
  std::size_t syncs() const { return syncs_; }
  std::size_t rpdos_applied() const { return rpdos_applied_; }
  std::size_t master_heartbeat_losses() const { return master_heartbeat_losses_; }
  /// Object value (zero-extended) or 0 when absent; for test assertions.
  std::uint32_t value(std::uint16_t index, std::uint8_t sub) const {
    const Entry* e = find(index, sub);
    return e != nullptr ? e->value : 0;
  }
  const std::uint8_t* domain() const { return domain_.data(); }
  std::size_t domain_size() const { return domain_size_; }

 /// Frames the sink refused (a full or broken link): the drive goes on, as a
  /// real drive whose CAN controller drops a frame does, and counts them.
  std::uint64_t tx_failures() const { return tx_failures_; }

 private:
  static constexpr std::uint8_t kRo = 1, kRw = 0;
  struct Entry {
    std::uint16_t index{0};
    std::uint8_t sub{0};
    std::uint8_t size{0};
    std::uint8_t access{kRw};
    std::uint32_t value{0};
  };
  static constexpr std::size_t kEntries = 96;
  static constexpr std::uint16_t kDomainIndex = 0x2000;  ///< 64-byte DOMAIN, segmented transfers
  static constexpr std::uint16_t kNameIndex = 0x1008;

  void add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, std::uint32_t v,
           std::uint8_t access = kRw) {
    if (count_ < kEntries) od_[count_++] = Entry{index, sub, size, access, v};
  }
  void build_dictionary() {
    add(0x1000, 0, 4, kDeviceType402, kRo);
    add(0x1001, 0, 1, 0, kRo);
    // Identity (0x1018), fictitious, not registered with CiA (as config/eds/pkm-sim-drive.eds): vendor
    // 0x504B4D00 ("PKM\0"), product 0x53494D31 ("SIM1"), revision 1.0 (0x00010000), serial = node id.
    add(0x1018, 0, 1, 4, kRo);
    add(0x1018, 1, 4, 0x504B4D00u, kRo);
    add(0x1018, 2, 4, 0x53494D31u, kRo);
    add(0x1018, 3, 4, 0x00010000u, kRo);
    add(0x1018, 4, 4, id_, kRo);
    add(0x1005, 0, 4, 0x80);  // COB-ID SYNC (consumer)
    add(0x1006, 0, 4, 0);     // communication cycle period, µs
    add(0x1016, 0, 1, 1, kRo);
    add(0x1016, 1, 4, 0);
    add(0x1017, 0, 2, 0);
    add(0x1400, 0, 1, 2, kRo);
    add(0x1400, 1, 4, 0x200u + id_);
    add(0x1400, 2, 1, 1);
    add(0x1600, 0, 1, 0);
    for (std::uint8_t s = 1; s <= 4; ++s) add(0x1600, s, 4, 0);
    for (std::uint16_t n = 0; n < 2; ++n) {
      add(0x1800 + n, 0, 1, 2, kRo);
      add(0x1800 + n, 1, 4, 0x80000000u | ((0x180u + 0x100u * n) + id_));
      add(0x1800 + n, 2, 1, 1);
      add(0x1A00 + n, 0, 1, 0);
      for (std::uint8_t s = 1; s <= 4; ++s) add(0x1A00 + n, s, 4, 0);
    }
    add(0x603F, 0, 2, 0, kRo);
    add(0x6007, 0, 2, 1);
    add(0x6040, 0, 2, 0);
    add(0x6041, 0, 2, 0x0240, kRo);
    add(0x605A, 0, 2, 2);
    add(0x6060, 0, 1, 0);
    add(0x6061, 0, 1, 0, kRo);
    add(0x6064, 0, 4, 0, kRo);
    add(0x606C, 0, 4, 0, kRo);
    add(0x6071, 0, 2, 0);
    add(0x6072, 0, 2, 1000);
    add(0x6076, 0, 4, 1000, kRo);  // rated torque, mN·m (informative)
    add(0x6077, 0, 2, 0, kRo);
    add(0x60C2, 0, 1, 2, kRo);
    add(0x60C2, 1, 1, 1);
    add(0x60C2, 2, 1, static_cast<std::uint8_t>(-2));
    add(0x6502, 0, 4, options_.supported_modes, kRo);
    add(0x607A, 0, 4, 0);  // target position, counts
    add(0x607C, 0, 4, 0);  // home offset, counts
    add(0x607D, 0, 1, 2, kRo);  // software position limits, counts (the INT32 range: none)
    add(0x607D, 1, 4, 0x80000000u);
    add(0x607D, 2, 4, 0x7FFFFFFFu);
    add(0x6080, 0, 4, 3000);  // max motor speed, rpm (0: none)
    add(0x6098, 0, 1, 0);  // homing method
    add(0x6099, 0, 1, 2, kRo);
    add(0x6099, 1, 4, 0);  // speed during search for switch, counts/s (the master writes it)
    add(0x6099, 2, 4, 0);  // speed during search for zero, counts/s
    add(0x609A, 0, 4, 0);      // homing acceleration
    add(0x60FF, 0, 4, 0);      // target velocity, counts/s
    static constexpr char kName[] = "pkm simulated CiA 402 drive";
    name_size_ = sizeof kName - 1;
    std::memcpy(name_.data(), kName, name_size_);
    update_statusword();
  }

  Entry* find(std::uint16_t index, std::uint8_t sub) {
    for (std::size_t i = 0; i < count_; ++i)
      if (od_[i].index == index && od_[i].sub == sub) return &od_[i];
    return nullptr;
  }
  const Entry* find(std::uint16_t index, std::uint8_t sub) const {
    for (std::size_t i = 0; i < count_; ++i)
      if (od_[i].index == index && od_[i].sub == sub) return &od_[i];
    return nullptr;
  }
  bool index_exists(std::uint16_t index) const {
    for (std::size_t i = 0; i < count_; ++i)
      if (od_[i].index == index) return true;
    return false;
  }
  void set(std::uint16_t index, std::uint8_t sub, std::uint32_t v) {
    if (Entry* e = find(index, sub)) {
      const std::uint32_t mask = e->size >= 4 ? 0xFFFFFFFFu : ((1u << (8 * e->size)) - 1u);
      e->value = v & mask;
    }
  }
  std::uint8_t consumer_node() const { return static_cast<std::uint8_t>((value(0x1016, 1) >> 16) & 0x7F); }

  // --- NMT, heartbeat, EMCY ---------------------------------------------------
  void on_nmt(std::uint8_t cs, std::uint8_t node, TimeUs now) {
    if (node != 0 && node != id_) return;
    switch (cs) {
      case 0x01: nmt_ = 0x05; break;
      case 0x02: nmt_ = 0x04; break;
      case 0x80: nmt_ = 0x7F; break;
      case 0x81:
      case 0x82: start(now); break;
      default: break;
    }
  }
  void send_heartbeat_frame(std::uint8_t state) {
    Frame f;
    f.id = 0x700u + id_;
    f.len = 1;
    f.data[0] = state;
    send(f);
  }
  void send_emcy(std::uint16_t code, std::uint8_t reg) {
    Frame f;
    f.id = 0x080u + id_;
    f.len = 8;
    put_u16(&f.data[0], code);
    f.data[2] = reg;
    send(f);
  }
  void apply_abort_connection() {
    // 0x6007: 1 fault, 2 disable voltage, 3 quick stop (CiA 402 §6.3.1).
    const auto option = static_cast<std::int16_t>(value(0x6007, 0));
    if (option == 1) {
      state_ = Cia402State::kFault;
      set(0x1001, 0, 0x11);
    } else if (option == 2) {
      state_ = Cia402State::kSwitchOnDisabled;
    } else if (option == 3 && state_ == Cia402State::kOperationEnabled) {
      state_ = Cia402State::kQuickStopActive;
    }
    update_statusword();
  }

  // --- 402 state machine --------------------------------------------------------
  void apply_controlword(std::uint16_t cw) {
    const bool reset_edge = (cw & 0x80) && !(last_cw_ & 0x80);
    const bool homing_edge = (cw & 0x10) && !(last_cw_ & 0x10);
    last_cw_ = cw;
    const bool shutdown = (cw & 0x87) == 0x06;
    const bool switch_on = (cw & 0x8F) == 0x07;
    const bool enable_op = (cw & 0x8F) == 0x0F;
    const bool disable_voltage = (cw & 0x82) == 0x00;
    const bool quick_stop = (cw & 0x86) == 0x02;
    using S = Cia402State;
    switch (state_) {
      case S::kNotReadyToSwitchOn: state_ = S::kSwitchOnDisabled; break;
      case S::kSwitchOnDisabled:
        if (shutdown) state_ = S::kReadyToSwitchOn;
        break;
      case S::kReadyToSwitchOn:
        if (disable_voltage || quick_stop) state_ = S::kSwitchOnDisabled;
        else if ((switch_on || enable_op) && !options_.ignore_switch_on) state_ = S::kSwitchedOn;
        break;
      case S::kSwitchedOn:
        if (disable_voltage || quick_stop) state_ = S::kSwitchOnDisabled;
        else if (shutdown) state_ = S::kReadyToSwitchOn;
        else if (enable_op && !local_stop_) state_ = S::kOperationEnabled;
        break;
      case S::kOperationEnabled:
        if (disable_voltage) state_ = S::kSwitchOnDisabled;
        else if (quick_stop) state_ = S::kQuickStopActive;
        else if (shutdown) state_ = S::kReadyToSwitchOn;
        else if (switch_on) state_ = S::kSwitchedOn;
        break;
      case S::kQuickStopActive: {
        const auto option = static_cast<std::int16_t>(value(0x605A, 0));
        if (disable_voltage) state_ = S::kSwitchOnDisabled;
        else if (option >= 5 && enable_op && !local_stop_) state_ = S::kOperationEnabled;  // 16
        else if (option < 5) state_ = S::kSwitchOnDisabled;  // ramp done → 12 (one step here)
        break;
      }
      case S::kFaultReactionActive: state_ = S::kFault; break;
      case S::kFault:
        if (reset_edge && !fault_persistent_) {
          state_ = S::kSwitchOnDisabled;
          set(0x603F, 0, 0);
          set(0x1001, 0, 0);
          send_emcy(0x0000, 0x00);  // error reset
        }
        break;
      case S::kUnknown: break;
    }
    if (state_ != S::kOperationEnabled) homing_active_ = false;  // a disable ends a search
    if (state_ == S::kOperationEnabled && homing_edge && static_cast<std::int8_t>(value(0x6061, 0)) == 6)
      start_homing();
    update_statusword();
  }
  void update_statusword() {
    using S = Cia402State;
    std::uint16_t sw = 0x0200;  // bit 9 remote
    switch (state_) {
      case S::kNotReadyToSwitchOn: break;
      case S::kSwitchOnDisabled: sw |= 0x40; break;
      case S::kReadyToSwitchOn: sw |= 0x21; break;
      case S::kSwitchedOn: sw |= 0x33; break;
      case S::kOperationEnabled: sw |= 0x37; break;
      case S::kQuickStopActive: sw |= 0x17; break;
      case S::kFaultReactionActive: sw |= 0x0F; break;
      case S::kFault: sw |= 0x08; break;
      case S::kUnknown: break;
    }
    const auto mode = static_cast<std::int8_t>(value(0x6061, 0));
    if (state_ == S::kOperationEnabled) {
      if (mode == 6) {
        if (homing_attained_) sw |= (1u << 12) | (1u << 10);  // homing attained, target reached
        if (homing_error_) sw |= 1u << 13;
      } else if (mode >= 8 && mode <= 10) {
        sw |= 1u << 12;  // the drive follows the cyclic set-point
      }
    }
    set(0x6041, 0, sw);
    // The cyclic torque path (file comment), clamped by 0x6072, when enabled; else no torque.
    double torque = 0;
    if (state_ == S::kOperationEnabled) {
      const auto position = static_cast<std::int32_t>(value(0x6064, 0));
      const auto velocity = static_cast<std::int32_t>(value(0x606C, 0));
      if (mode == 10) {
        torque = static_cast<std::int16_t>(value(0x6071, 0));
      } else if (mode == 8) {
        std::int32_t target = static_cast<std::int32_t>(value(0x607A, 0));
        const auto lo = static_cast<std::int32_t>(value(0x607D, 1)), hi = static_cast<std::int32_t>(value(0x607D, 2));
        if (lo < hi) target = target < lo ? lo : (target > hi ? hi : target);
        torque = options_.csp_kp_permille_per_count * (double(target) - double(position)) -
                 options_.csp_kd_permille_per_count_per_s * double(velocity);
      } else if (mode == 9) {
        double target = static_cast<std::int32_t>(value(0x60FF, 0));
        if (const std::uint32_t rpm = value(0x6080, 0); rpm > 0) {
          const double vmax = rpm * options_.counts_per_rev / 60.0;
          target = target > vmax ? vmax : (target < -vmax ? -vmax : target);
        }
        torque = options_.csv_kv_permille_per_count_per_s * (target - double(velocity));
      }
    }
    const double lim = static_cast<double>(value(0x6072, 0));
    torque = torque > lim ? lim : (torque < -lim ? -lim : torque);
    set(0x6077, 0, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(torque))));
  }

  // --- homing (mode 6) ------------------------------------------------------------
  /// Bit 4 rising in Operation enabled with 0x6061 = 6 starts the method of 0x6098.
  void start_homing() {
    homing_attained_ = false;
    homing_error_ = false;
    homing_active_ = false;
    const auto method = static_cast<std::int8_t>(value(0x6098, 0));
    const auto home_offset = static_cast<std::int32_t>(value(0x607C, 0));
    if (method == 35 || method == 37) {  // on the current position
      position_offset_ = home_offset - raw_counts_;
      set(0x6064, 0, static_cast<std::uint32_t>(raw_counts_ + position_offset_));
      homing_attained_ = true;
    } else if (method >= 19 && method <= 22) {  // home switch, no index pulse
      homing_active_ = true;
      const auto speed = static_cast<std::int32_t>(value(0x6099, 1));
      homing_velocity_ = method <= 20 ? speed : -speed;
      check_home_switch();
    } else {
      homing_error_ = true;  // a method this drive does not have
    }
  }
  void check_home_switch() {
    if (!options_.has_home_switch) return;  // searches until the master gives up
    const bool found = homing_velocity_ >= 0 ? raw_counts_ >= options_.home_switch_counts
                                             : raw_counts_ <= options_.home_switch_counts;
    if (!found) return;
    homing_active_ = false;
    position_offset_ = static_cast<std::int32_t>(value(0x607C, 0)) - options_.home_switch_counts;
    set(0x6064, 0, static_cast<std::uint32_t>(raw_counts_ + position_offset_));
    homing_attained_ = true;
    update_statusword();
  }

  // --- PDOs ----------------------------------------------------------------------
  void on_sync() {
    ++syncs_;
    if (rpdo_pending_) {  // synchronous RPDO: applied at SYNC
      rpdo_pending_ = false;
      unpack(0x1600, rpdo_);
      ++rpdos_applied_;
      apply_controlword(static_cast<std::uint16_t>(value(0x6040, 0)));
    } else if (state_ == Cia402State::kFaultReactionActive ||
               state_ == Cia402State::kNotReadyToSwitchOn) {
      apply_controlword(last_cw_);  // automatic transitions 1 and 14
    } else {
      update_statusword();
    }
    for (std::uint16_t n = 0; n < 2; ++n) {
      const std::uint32_t cob = value(0x1800 + n, 1);
      const std::uint32_t type = value(0x1800 + n, 2);
      if (cob >> 31 || type == 0 || type > 240) continue;
      if (syncs_ % type != 0) continue;
      Frame f;
      f.id = cob & 0x7FF;
      f.len = pack(0x1A00 + n, f);
      send(f);
    }
  }
  std::uint8_t pack(std::uint16_t map, Frame& f) const {
    std::uint8_t off = 0;
    const std::uint32_t n = value(map, 0);
    for (std::uint8_t s = 1; s <= n; ++s) {
      const std::uint32_t m = value(map, s);
      const std::uint8_t bytes = static_cast<std::uint8_t>((m & 0xFF) / 8);
      const std::uint32_t v = value(static_cast<std::uint16_t>(m >> 16), static_cast<std::uint8_t>(m >> 8));
      if (off + bytes > 8) break;
      for (std::uint8_t b = 0; b < bytes; ++b) f.data[off + b] = static_cast<std::uint8_t>(v >> (8 * b));
      off = static_cast<std::uint8_t>(off + bytes);
    }
    return off;
  }
  void unpack(std::uint16_t map, const Frame& f) {
    std::uint8_t off = 0;
    const std::uint32_t n = value(map, 0);
    for (std::uint8_t s = 1; s <= n; ++s) {
      const std::uint32_t m = value(map, s);
      const std::uint8_t bytes = static_cast<std::uint8_t>((m & 0xFF) / 8);
      if (off + bytes > f.len) break;
      std::uint32_t v = 0;
      for (std::uint8_t b = 0; b < bytes; ++b) v |= std::uint32_t(f.data[off + b]) << (8 * b);
      set(static_cast<std::uint16_t>(m >> 16), static_cast<std::uint8_t>(m >> 8), v);
      off = static_cast<std::uint8_t>(off + bytes);
    }
  }
  /// CANopenNode's order: mapping writable only while the PDO is disabled
  /// (COB-ID bit 31), count written after the entries, enable after the count.
  std::uint32_t check_pdo_write(std::uint16_t index, std::uint8_t sub, std::uint32_t v) const {
    if ((index >= 0x1600 && index <= 0x1601) || (index >= 0x1A00 && index <= 0x1A01)) {
      const std::uint16_t comm = static_cast<std::uint16_t>(index - 0x200);
      if (!(value(comm, 1) >> 31)) return sdo_abort::kUnsupportedAccess;  // PDO enabled
      if (sub == 0) {
        if (v > 4) return sdo_abort::kValueRange;
        int bits = 0;
        for (std::uint8_t s = 1; s <= v; ++s) {
          const std::uint32_t m = value(index, s);
          if (find(static_cast<std::uint16_t>(m >> 16), static_cast<std::uint8_t>(m >> 8)) == nullptr)
            return 0x06040041;  // object cannot be mapped to the PDO
          bits += static_cast<int>(m & 0xFF);
        }
        if (bits > 64) return 0x06040042;  // mapped objects exceed the PDO length
      } else if (value(index, 0) != 0) {
        return sdo_abort::kUnsupportedAccess;  // count must be 0 while mapping
      }
    }
    if ((index == 0x1400 || index == 0x1800 || index == 0x1801) && sub == 1 && !(v >> 31)) {
      const std::uint16_t map = static_cast<std::uint16_t>(index + 0x200);
      if (value(map, 0) == 0) return sdo_abort::kDeviceState;  // no mapping yet
    }
    if ((index == 0x1400 || index == 0x1800 || index == 0x1801) && sub == 2 && v > 240 && v < 254)
      return sdo_abort::kValueRange;  // 241..253 reserved
    return 0;
  }

  // --- SDO server -------------------------------------------------------------
  void sdo_reply(std::uint8_t cmd, std::uint16_t index, std::uint8_t sub, std::uint32_t data) {
    Frame r;
    r.id = 0x580u + id_;
    r.len = 8;
    r.data[0] = cmd;
    put_u16(&r.data[1], index);
    r.data[3] = sub;
    put_u32(&r.data[4], data);
    send(r);
  }
  void sdo_abort_reply(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
    seg_active_ = false;
    sdo_reply(0x80, index, sub, code);
  }
  bool is_buffer_object(std::uint16_t index) const { return index == kDomainIndex || index == kNameIndex; }

  void on_sdo(const Frame& f) {
    const std::uint8_t cmd = f.data[0];
    const std::uint8_t ccs = cmd >> 5;
    if (cmd == 0x80) {  // client abort
      seg_active_ = false;
      return;
    }
    if (ccs == 3 || ccs == 0) {  // segments
      on_segment(f, ccs);
      return;
    }
    const std::uint16_t index = get_u16(&f.data[1]);
    const std::uint8_t sub = f.data[3];
    if (options_.abort_code != 0 && index == options_.abort_index && sub == options_.abort_sub) {
      sdo_abort_reply(index, sub, options_.abort_code);
      return;
    }
    if (is_buffer_object(index)) {
      if (sub != 0) return sdo_abort_reply(index, sub, sdo_abort::kNoSubindex);
      seg_index_ = index;
      seg_toggle_ = 0;
      seg_offset_ = 0;
      if (ccs == 2) {  // upload of a string/domain: segmented
        seg_upload_ = true;
        seg_active_ = true;
        sdo_reply(0x41, index, sub, static_cast<std::uint32_t>(buffer_size(index)));
      } else if (ccs == 1) {
        if (index == kNameIndex) return sdo_abort_reply(index, sub, sdo_abort::kReadOnly);
        if (cmd & 0x02) {  // expedited into the domain
          const std::size_t n = (cmd & 0x01) ? 4 - ((cmd >> 2) & 3) : 4;
          std::memcpy(domain_.data(), &f.data[4], n);
          domain_size_ = n;
          sdo_reply(0x60, index, sub, 0);
        } else {
          const std::uint32_t size = get_u32(&f.data[4]);
          if (size > domain_.size()) return sdo_abort_reply(index, sub, sdo_abort::kLengthTooHigh);
          seg_upload_ = false;
          seg_active_ = true;
          seg_expected_ = size;
          sdo_reply(0x60, index, sub, 0);
        }
      } else {
        sdo_abort_reply(index, sub, sdo_abort::kCommandSpecifier);
      }
      return;
    }
    Entry* e = find(index, sub);
    if (e == nullptr) {
      sdo_abort_reply(index, sub, index_exists(index) ? sdo_abort::kNoSubindex : sdo_abort::kNoObject);
      return;
    }
    if (ccs == 2) {
      // Expedited upload response 0x43 | (4 − size) << 2.
      sdo_reply(static_cast<std::uint8_t>(0x43 | ((4 - e->size) << 2)), index, sub, e->value);
      return;
    }
    if (ccs != 1) return sdo_abort_reply(index, sub, sdo_abort::kCommandSpecifier);
    if (!(cmd & 0x02)) return sdo_abort_reply(index, sub, sdo_abort::kLengthTooHigh);
    if (e->access == kRo) return sdo_abort_reply(index, sub, sdo_abort::kReadOnly);
    const std::size_t n = (cmd & 0x01) ? 4 - ((cmd >> 2) & 3) : 4;
    if (n != e->size) return sdo_abort_reply(index, sub, sdo_abort::kLengthMismatch);
    const std::uint32_t v = get_u32(&f.data[4]);
    if (const std::uint32_t code = check_pdo_write(index, sub, v)) return sdo_abort_reply(index, sub, code);
    set(index, sub, v);
    if (index == 0x6060) mode_delay_ = options_.mode_display_delay_syncs_or_polls;
    if (index == 0x6040) apply_controlword(static_cast<std::uint16_t>(v));
    sdo_reply(0x60, index, sub, 0);
  }
  std::size_t buffer_size(std::uint16_t index) const { return index == kNameIndex ? name_size_ : domain_size_; }
  const std::uint8_t* buffer(std::uint16_t index) const {
    return index == kNameIndex ? name_.data() : domain_.data();
  }
  void on_segment(const Frame& f, std::uint8_t ccs) {
    const std::uint8_t cmd = f.data[0];
    if (!seg_active_) return sdo_abort_reply(0, 0, sdo_abort::kCommandSpecifier);
    if ((cmd & 0x10) != seg_toggle_) return sdo_abort_reply(seg_index_, 0, sdo_abort::kToggleBit);
    Frame r;
    r.id = 0x580u + id_;
    r.len = 8;
    if (ccs == 3 && seg_upload_) {
      const std::size_t total = buffer_size(seg_index_);
      const std::size_t n = total - seg_offset_ < 7 ? total - seg_offset_ : 7;
      const bool last = seg_offset_ + n >= total;
      r.data[0] = static_cast<std::uint8_t>(seg_toggle_ | ((7 - n) << 1) | (last ? 1 : 0));
      std::memcpy(&r.data[1], buffer(seg_index_) + seg_offset_, n);
      seg_offset_ += n;
      if (last) seg_active_ = false;
    } else if (ccs == 0 && !seg_upload_) {
      const std::size_t n = 7 - ((cmd >> 1) & 7);
      if (seg_offset_ + n > domain_.size()) return sdo_abort_reply(seg_index_, 0, sdo_abort::kLengthTooHigh);
      std::memcpy(domain_.data() + seg_offset_, &f.data[1], n);
      seg_offset_ += n;
      r.data[0] = static_cast<std::uint8_t>(0x20 | seg_toggle_);
      if (cmd & 0x01) {
        seg_active_ = false;
        if (seg_offset_ != seg_expected_) return sdo_abort_reply(seg_index_, 0, sdo_abort::kLengthMismatch);
        domain_size_ = seg_offset_;
      }
    } else {
      return sdo_abort_reply(seg_index_, 0, sdo_abort::kCommandSpecifier);
    }
    seg_toggle_ ^= 0x10;
    send(r);
  }

  std::uint8_t id_{1};
  void send(const Frame& f) {
    if (sink_->send(f) != TxStatus::kOk) ++tx_failures_;
  }

  FrameSink* sink_{nullptr};
  std::uint64_t tx_failures_{0};
  SimulatedDriveOptions options_{};
  std::array<Entry, kEntries> od_{};
  std::size_t count_{0};
  std::array<std::uint8_t, 64> domain_{};
  std::size_t domain_size_{0};
  std::array<std::uint8_t, 32> name_{};
  std::size_t name_size_{0};
  std::uint8_t nmt_{0x00};
  Cia402State state_{Cia402State::kNotReadyToSwitchOn};
  bool fault_persistent_{false};
  bool local_stop_{false};  ///< quick_stop(): held in Quick stop active
  std::uint16_t last_cw_{0};
  int mode_delay_{0};
  std::int32_t raw_counts_{0};
  std::int32_t position_offset_{0};  ///< set by homing
  bool homing_active_{false}, homing_attained_{false}, homing_error_{false};
  std::int32_t homing_velocity_{0};
  Frame rpdo_{};
  bool rpdo_pending_{false};
  std::size_t syncs_{0}, rpdos_applied_{0}, master_heartbeat_losses_{0};
  TimeUs next_hb_us_{0}, master_hb_us_{0};
  bool master_hb_seen_{false};
  bool seg_active_{false}, seg_upload_{false};
  std::uint16_t seg_index_{0};
  std::uint8_t seg_toggle_{0};
  std::size_t seg_offset_{0}, seg_expected_{0};
};

}  // namespace pkm::can
