#pragma once
/// \file master_config.hpp
/// Configuration of the CANopen master and its CiA 402 drives, and its
/// validation: node ids, timeouts, the cyclic mode of each drive (CST, CSP,
/// CSV) with its PDO mapping, homing, the limits written to the drive, extra
/// start-up SDO writes, and the bus load of the cyclic traffic at the chosen
/// bitrate (bus_load.hpp, worst-case stuffing) against the cycle. Plain data;
/// validate() reports the first problem in a fixed buffer (no exceptions,
/// usable in firmware). The YAML bus description that fills it is
/// runs/bus_config.hpp (docs/canopen.md §Bus description).

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <string_view>

#include "pkm/can/bus_load.hpp"
#include "pkm/can/frame.hpp"

namespace pkm::can {

inline constexpr int kMaxDrives = 6;

/// The cyclic synchronous modes of operation (0x6060 values, CiA 402 §8).
enum class DriveMode : std::int8_t {
  kCsp = 8,   ///< cyclic synchronous position: target 0x607A, counts
  kCsv = 9,   ///< cyclic synchronous velocity: target 0x60FF, counts/s
  kCst = 10,  ///< cyclic synchronous torque: target 0x6071, ‰ of rated torque
};

constexpr std::string_view to_string(DriveMode m) {
  switch (m) {
    case DriveMode::kCsp: return "csp";
    case DriveMode::kCsv: return "csv";
    case DriveMode::kCst: return "cst";
  }
  return "unknown";
}

/// The 0x6060 value of homing mode (CiA 402 §9).
inline constexpr std::int8_t kHomingModeOfOperation = 6;

/// The 0x6502 "supported drive modes" bit of a mode of operation 1..10
/// (bit 0 pp, 1 vl, 2 pv, 3 tq, 5 hm, 6 ip, 7 csp, 8 csv, 9 cst): bit mode − 1.
constexpr std::uint32_t supported_mode_bit(std::int8_t mode) {
  return mode >= 1 && mode <= 10 ? (std::uint32_t{1} << (mode - 1)) : 0;
}

/// One object in a PDO: index, sub-index, length in bits (the 0x1600/0x1A00
/// mapping entry index << 16 | sub << 8 | bits).
struct PdoEntry {
  std::uint16_t index{0};
  std::uint8_t sub{0};
  std::uint8_t bits{0};
  constexpr std::uint32_t mapping_value() const {
    return (std::uint32_t{index} << 16) | (std::uint32_t{sub} << 8) | bits;
  }
};

/// A PDO's mapping: up to four objects, at most 64 bits.
struct PdoMap {
  std::array<PdoEntry, 4> entries{};
  std::uint8_t count{0};
  constexpr int bits() const {
    int b = 0;
    for (int i = 0; i < count; ++i) b += entries[i].bits;
    return b;
  }
  constexpr int bytes() const { return (bits() + 7) / 8; }
  constexpr bool contains(std::uint16_t index) const {
    for (int i = 0; i < count; ++i)
      if (entries[i].index == index) return true;
    return false;
  }
  constexpr void add(PdoEntry e) {
    if (count < entries.size()) entries[count++] = e;
  }
};

/// The objects the master can put in or read from a PDO (CiA 402 data types),
/// with their lengths in bits; 0 for any other index.
constexpr std::uint8_t pdo_object_bits(std::uint16_t index) {
  switch (index) {
    case 0x6040: return 16;  // controlword
    case 0x6041: return 16;  // statusword
    case 0x6061: return 8;   // modes of operation display
    case 0x6064: return 32;  // position actual value, counts
    case 0x606C: return 32;  // velocity actual value, counts/s
    case 0x6071: return 16;  // target torque, ‰
    case 0x6077: return 16;  // torque actual value, ‰
    case 0x607A: return 32;  // target position, counts
    case 0x60B1: return 32;  // velocity offset, counts/s
    case 0x60B2: return 16;  // torque offset, ‰
    case 0x60F4: return 32;  // following error actual value, counts
    case 0x60FF: return 32;  // target velocity, counts/s
    default: return 0;
  }
}

/// The target object of a mode: 0x6071, 0x607A or 0x60FF.
constexpr std::uint16_t target_object(DriveMode m) {
  return m == DriveMode::kCst ? 0x6071 : (m == DriveMode::kCsp ? 0x607A : 0x60FF);
}

/// The default mappings per mode (docs/canopen.md §PDO mapping):
///   RPDO1  {0x6040, target of the mode}  (4 bytes CST, 6 bytes CSP/CSV)
///   TPDO1  {0x6041, 0x6064, 0x6077}      (8 bytes, every mode)
///   TPDO2  none (0x606C on request: velocity_tpdo, or a tpdo2 mapping).
/// Three drives at 1 kHz and 1 Mbit/s leave no room for a third PDO per
/// drive per cycle (worst-case stuffing: 109 %), so CSP/CSV take the slider
/// velocity their set-point conversion needs from successive positions
/// (CanDrives) unless 0x606C is mapped.
constexpr PdoMap default_rpdo(DriveMode m) {
  PdoMap p;
  p.add({0x6040, 0, 16});
  const std::uint16_t t = target_object(m);
  p.add({t, 0, pdo_object_bits(t)});
  return p;
}
constexpr PdoMap default_tpdo1(DriveMode m) {
  (void)m;
  PdoMap p;
  p.add({0x6041, 0, 16});
  p.add({0x6064, 0, 32});
  p.add({0x6077, 0, 16});
  return p;
}
constexpr PdoMap default_tpdo2(DriveMode) { return PdoMap{}; }

/// CiA 402 homing (mode 6) before the cyclic mode (docs/canopen.md §Homing).
struct HomingConfig {
  std::int8_t method{0};               ///< 0x6098; 0 = no homing (absolute encoder or stored offset)
  std::int32_t home_offset_counts{0};  ///< 0x607C: the position the drive reports at the home position
  std::uint32_t switch_speed{0};       ///< 0x6099:1, counts/s (0: not written)
  std::uint32_t zero_speed{0};         ///< 0x6099:2, counts/s (0: not written)
  std::uint32_t acceleration{0};       ///< 0x609A, counts/s² (0: not written)
  TimeUs timeout_us{10'000'000};       ///< homing attained (0x6041 bit 12) within this
};

/// Homing methods of CiA 402 §9.5 the master names (any 0x6098 value is written as given).
namespace homing_method {
inline constexpr std::int8_t kHomeSwitchPositive = 19;  ///< positive home switch, no index pulse
inline constexpr std::int8_t kHomeSwitchNegative = 21;  ///< negative home switch, no index pulse
inline constexpr std::int8_t kCurrentPosition = 37;     ///< homing on the current position (35 in older drives)
}  // namespace homing_method

/// An extra expedited SDO write at start-up (after the master's own, before the mode).
struct SdoWrite {
  std::uint16_t index{0};
  std::uint8_t sub{0};
  std::uint8_t bytes{4};  ///< 1, 2 or 4
  std::uint32_t value{0};
};
inline constexpr int kMaxSdoWrites = 8;

struct DriveConfig {
  std::uint8_t node_id{1};
  DriveMode mode{DriveMode::kCst};               ///< 0x6060
  std::uint16_t heartbeat_ms{100};               ///< 0x1017 producer time of the drive
  std::uint16_t master_heartbeat_timeout_ms{300};  ///< 0x1016:1 consumer time on the drive
  std::uint16_t max_torque_permille{1000};       ///< 0x6072
  std::int16_t quick_stop_option{6};             ///< 0x605A: 6 = ramp, stay in Quick stop active
  std::int16_t abort_connection_option{3};       ///< 0x6007: 3 = quick stop on master loss
  /// PDO mappings; empty (count 0) means the mode's default (default_rpdo …).
  PdoMap rpdo{}, tpdo1{}, tpdo2{};
  std::uint8_t tpdo2_every{1};                   ///< TPDO2 transmission type: every N SYNCs
  bool velocity_tpdo{false};                     ///< TPDO2 {0x606C} every velocity_tpdo_every SYNCs
  std::uint8_t velocity_tpdo_every{10};
  bool write_sync_period{true};                  ///< write 0x1006 = cycle on the drive (SYNC watchdog)
  bool check_supported_modes{true};              ///< read 0x6502 and refuse a mode the drive lacks
  bool software_limits{false};                   ///< write 0x607D:1/2 …
  std::int32_t min_position_counts{0}, max_position_counts{0};  ///< … with these, counts
  std::uint32_t max_motor_speed{0};              ///< 0x6080 (drive units, commonly rpm); 0: not written
  HomingConfig homing{};
  std::array<SdoWrite, kMaxSdoWrites> sdo_writes{};
  int sdo_write_count{0};

  /// The mappings as the master writes them: the configured ones, or the mode's defaults.
  constexpr PdoMap rpdo_map() const { return rpdo.count > 0 ? rpdo : default_rpdo(mode); }
  constexpr PdoMap tpdo1_map() const { return tpdo1.count > 0 ? tpdo1 : default_tpdo1(mode); }
  constexpr PdoMap tpdo2_map() const {
    if (tpdo2.count > 0) return tpdo2;
    if (velocity_tpdo) {
      PdoMap p;
      p.add({0x606C, 0, 32});
      return p;
    }
    return default_tpdo2(mode);
  }
  constexpr std::uint8_t tpdo2_transmission() const {
    return (velocity_tpdo && tpdo2.count == 0) ? velocity_tpdo_every : tpdo2_every;
  }
};

struct MasterConfig {
  std::uint8_t master_node_id{0x7F};   ///< heartbeat COB-ID 0x700 + id
  std::uint32_t bitrate_bps{1'000'000};
  std::uint32_t cycle_us{1000};        ///< SYNC period, 0x1006 (one SYNC per cycle call)
  std::uint16_t heartbeat_ms{100};     ///< master heartbeat producer time
  std::uint32_t heartbeat_timeout_ms{300};  ///< drive heartbeat lost after this → torque off
  TimeUs sdo_timeout_us{50'000};       ///< per SDO request (ros2_canopen default 20 ms)
  TimeUs mode_timeout_us{500'000};     ///< 0x6061 must match 0x6060 within this
  TimeUs enable_timeout_us{1'000'000}; ///< per 402 transition during start-up
  int tpdo_timeout_cycles{20};         ///< no TPDO for this many cycles → torque off (0 = off)
  /// Stale feedback (issue #18, defect 14): an axis whose TPDO did not come in
  /// for more than this many cycles in a row is quick-stopped with all the
  /// others (kStaleFeedback), so the loop never runs more than this many
  /// cycles on old positions. 2: one lost TPDO (or one late over a busy link)
  /// is a counted stale cycle, not a stop; the third stale cycle in a row
  /// stops, in that cycle's RPDOs — within 2 cycles of the first lost TPDO.
  /// 0 = off (then only tpdo_timeout_cycles).
  int stale_limit_cycles{2};
  /// The link hands the master's own frames back to it (a SocketCAN socket
  /// with CAN_RAW_RECV_OWN_MSGS). None of pkm's transports does (SocketCAN's
  /// default, socketcand's raw mode and the loopback bus deliver only other
  /// nodes' frames), so any SYNC received is a second producer; set this for a
  /// link that echoes, and each SYNC sent may come back once.
  bool own_frames_echoed{false};
  double max_bus_utilisation{0.9};
  int drive_count{3};
  std::array<DriveConfig, kMaxDrives> drives{};

  MasterConfig() {
    for (int i = 0; i < kMaxDrives; ++i) drives[i].node_id = static_cast<std::uint8_t>(i + 1);
  }
};

/// The traffic of a configuration, for compute_bus_load: the largest RPDO and
/// TPDO1 of any drive on every drive (an upper bound for mixed modes), TPDO2
/// at the most frequent transmission type any drive uses.
inline BusTraffic bus_traffic(const MasterConfig& c) {
  BusTraffic t;
  t.drives = c.drive_count;
  t.bitrate_bps = c.bitrate_bps;
  t.cycle_us = c.cycle_us;
  t.rpdo_bytes = 0;
  t.tpdo_bytes = 0;
  int slow_bytes = 0, every = 0;
  for (int i = 0; i < c.drive_count; ++i) {
    const DriveConfig& d = c.drives[i];
    t.rpdo_bytes = std::max(t.rpdo_bytes, d.rpdo_map().bytes());
    t.tpdo_bytes = std::max(t.tpdo_bytes, d.tpdo1_map().bytes());
    const PdoMap p2 = d.tpdo2_map();
    if (p2.count > 0) {
      slow_bytes = std::max(slow_bytes, p2.bytes());
      const int n = d.tpdo2_transmission();
      every = every == 0 ? n : std::min(every, n);
    }
  }
  t.slow_tpdo_bytes = slow_bytes;
  t.slow_tpdo_every = every > 0 ? every : 1;
  t.heartbeat_ms = c.heartbeat_ms;
  t.max_utilisation = c.max_bus_utilisation;
  return t;
}

struct [[nodiscard]] ConfigCheck {
  bool ok{true};
  int drive{-1};  ///< the drive (index into MasterConfig::drives) the problem is of, or -1
  char message[192]{};
};

namespace detail {
/// Why a mapping cannot be used in `direction` ("rpdo"/"tpdo1"/"tpdo2"), or null.
inline const char* pdo_map_problem(const PdoMap& p, bool receive) {
  if (p.bits() > 64) return "maps more than 64 bits";
  for (int k = 0; k < p.count; ++k) {
    const PdoEntry& e = p.entries[k];
    if (pdo_object_bits(e.index) == 0) return "maps an object the master does not know";
    if (pdo_object_bits(e.index) != e.bits) return "gives an object a length other than its data type's";
    const bool written = e.index == 0x6040 || e.index == 0x6071 || e.index == 0x607A || e.index == 0x60FF ||
                         e.index == 0x60B1 || e.index == 0x60B2;
    if (receive != written) return receive ? "maps an object the drive reports (RPDOs carry set-points)"
                                           : "maps a set-point (TPDOs carry what the drive reports)";
  }
  return nullptr;
}
}  // namespace detail

/// The first problem of `c`, or ok. Names the field and the offending value.
inline ConfigCheck validate(const MasterConfig& c) {
  ConfigCheck r;
  auto fail = [&r](auto... args) {
    r.ok = false;
    std::snprintf(r.message, sizeof r.message, args...);
    return r;
  };
  if (c.drive_count < 1 || c.drive_count > kMaxDrives)
    return fail("drive_count %d: must be 1..%d", c.drive_count, kMaxDrives);
  if (c.master_node_id < 1 || c.master_node_id > 127)
    return fail("master_node_id %d: must be 1..127", c.master_node_id);
  if (c.bitrate_bps < 10'000 || c.bitrate_bps > 1'000'000)
    return fail("bitrate %u bit/s: classic CAN is 10 kbit/s .. 1 Mbit/s", c.bitrate_bps);
  if (c.cycle_us < 100) return fail("cycle_us %u: below 100 us", c.cycle_us);
  if (c.heartbeat_timeout_ms <= c.heartbeat_ms && c.heartbeat_ms > 0)
    return fail("heartbeat_timeout_ms %u must exceed the producer time %u ms", c.heartbeat_timeout_ms,
                c.heartbeat_ms);
  if (c.tpdo_timeout_cycles < 0) return fail("tpdo_timeout_cycles %d: must be >= 0", c.tpdo_timeout_cycles);
  if (c.stale_limit_cycles < 0) return fail("stale_limit_cycles %d: must be >= 0", c.stale_limit_cycles);
  for (int i = 0; i < c.drive_count; ++i) {
    r.drive = i;  // every problem found in this iteration is drive i's
    const DriveConfig& d = c.drives[i];
    if (d.node_id < 1 || d.node_id > 127) return fail("drives[%d].node_id %d: must be 1..127", i, d.node_id);
    if (d.node_id == c.master_node_id) return fail("drives[%d].node_id %d: equals the master's", i, d.node_id);
    for (int k = 0; k < i; ++k)
      if (c.drives[k].node_id == d.node_id) return fail("drives[%d].node_id %d: used twice", i, d.node_id);
    if (d.mode != DriveMode::kCst && d.mode != DriveMode::kCsp && d.mode != DriveMode::kCsv)
      return fail("drives[%d].mode %d: must be 8 (csp), 9 (csv) or 10 (cst)", i, int(d.mode));
    if (d.max_torque_permille == 0 || d.max_torque_permille > 32767)
      return fail("drives[%d].max_torque_permille %u: must be 1..32767", i, d.max_torque_permille);
    if (d.heartbeat_ms == 0 || d.heartbeat_ms >= c.heartbeat_timeout_ms)
      return fail("drives[%d].heartbeat_ms %u: must be 1..heartbeat_timeout_ms-1 (%u)", i, d.heartbeat_ms,
                  c.heartbeat_timeout_ms);
    // The drive watches the master's heartbeat (0x1016:1): it must come, and more often than that.
    if (d.master_heartbeat_timeout_ms > 0 && (c.heartbeat_ms == 0 || d.master_heartbeat_timeout_ms <= c.heartbeat_ms))
      return fail("drives[%d].master_heartbeat_timeout_ms %u: the master's heartbeat comes every %u ms%s; the drive "
                  "would time out", i, d.master_heartbeat_timeout_ms, c.heartbeat_ms,
                  c.heartbeat_ms == 0 ? " (never)" : "");
    // A homing drive moves by itself before any PDO runs: it must stop when the master goes away.
    if (d.homing.method != 0 && (d.master_heartbeat_timeout_ms == 0 || d.abort_connection_option == 0))
      return fail("drives[%d]: homing needs the drive to watch the master (master_heartbeat_timeout_ms > 0) and to "
                  "stop when it is lost (abort_connection_option 1, 2 or 3)", i);
    if (d.velocity_tpdo && (d.velocity_tpdo_every < 1 || d.velocity_tpdo_every > 240))
      return fail("drives[%d].velocity_tpdo_every %u: transmission type must be 1..240", i,
                  d.velocity_tpdo_every);
    if (d.tpdo2_every < 1 || d.tpdo2_every > 240)
      return fail("drives[%d].tpdo2_every %u: transmission type must be 1..240", i, d.tpdo2_every);
    const PdoMap rp = d.rpdo_map(), t1 = d.tpdo1_map(), t2 = d.tpdo2_map();
    if (const char* why = detail::pdo_map_problem(rp, true)) return fail("drives[%d].rpdo: %s", i, why);
    if (const char* why = detail::pdo_map_problem(t1, false)) return fail("drives[%d].tpdo1: %s", i, why);
    if (const char* why = detail::pdo_map_problem(t2, false)) return fail("drives[%d].tpdo2: %s", i, why);
    if (!rp.contains(0x6040)) return fail("drives[%d].rpdo: must map the controlword 0x6040", i);
    if (!rp.contains(target_object(d.mode)))
      return fail("drives[%d].rpdo: mode %s needs its target 0x%04X mapped", i, to_string(d.mode).data(),
                  target_object(d.mode));
    if (!t1.contains(0x6041) || !t1.contains(0x6064))
      return fail("drives[%d].tpdo1: must map the statusword 0x6041 and the position 0x6064", i);
    if (d.software_limits && d.min_position_counts >= d.max_position_counts)
      return fail("drives[%d] software limits %d..%d counts: min must be below max", i, d.min_position_counts,
                  d.max_position_counts);
    if (d.homing.method != 0 && d.homing.timeout_us <= 0)
      return fail("drives[%d].homing.timeout_us: must be > 0", i);
    if (d.sdo_write_count < 0 || d.sdo_write_count > kMaxSdoWrites)
      return fail("drives[%d].sdo_write_count %d: at most %d", i, d.sdo_write_count, kMaxSdoWrites);
    for (int k = 0; k < d.sdo_write_count; ++k) {
      const SdoWrite& w = d.sdo_writes[k];
      if (w.bytes != 1 && w.bytes != 2 && w.bytes != 4)
        return fail("drives[%d].sdo_writes[%d] 0x%04X:%02X: size must be 1, 2 or 4 bytes", i, k, w.index, w.sub);
      if (w.bytes < 4 && w.value >> (8 * w.bytes) != 0)
        return fail("drives[%d].sdo_writes[%d] 0x%04X:%02X: value 0x%X does not fit in %u bytes", i, k, w.index,
                    w.sub, w.value, w.bytes);
    }
  }
  r.drive = -1;
  const BusLoad load = compute_bus_load(bus_traffic(c));
  if (!load.fits)
    return fail("bus load %.1f %% (%.0f us of %u us worst case with bit stuffing, %u bit/s) exceeds %.0f %%",
                100 * load.utilisation, load.worst_case_us, c.cycle_us, c.bitrate_bps,
                100 * c.max_bus_utilisation);
  return r;
}

}  // namespace pkm::can
