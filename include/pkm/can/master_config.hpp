#pragma once
/// \file master_config.hpp
/// Configuration of the CANopen master and its CiA 402 drives, and its
/// validation: node ids, timeouts, torque limits, and the bus load of the
/// cyclic traffic at the chosen bitrate (bus_load.hpp, worst-case stuffing)
/// against the cycle. Plain data; validate() reports the first problem in a
/// fixed buffer (no exceptions, usable in firmware).

#include <array>
#include <cstdint>
#include <cstdio>

#include "pkm/can/bus_load.hpp"
#include "pkm/can/frame.hpp"

namespace pkm::can {

inline constexpr int kMaxDrives = 6;

struct DriveConfig {
  std::uint8_t node_id{1};
  std::uint16_t heartbeat_ms{100};               ///< 0x1017 producer time of the drive
  std::uint16_t master_heartbeat_timeout_ms{300};  ///< 0x1016:1 consumer time on the drive
  std::uint16_t max_torque_permille{1000};       ///< 0x6072
  std::int16_t quick_stop_option{6};             ///< 0x605A: 6 = ramp, stay in Quick stop active
  std::int16_t abort_connection_option{3};       ///< 0x6007: 3 = quick stop on master loss
  bool velocity_tpdo{false};                     ///< TPDO2 {0x606C} every velocity_tpdo_every SYNCs
  std::uint8_t velocity_tpdo_every{10};
  bool write_sync_period{true};                  ///< write 0x1006 = cycle on the drive (SYNC watchdog)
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

/// The traffic of a configuration, for compute_bus_load.
inline BusTraffic bus_traffic(const MasterConfig& c) {
  BusTraffic t;
  t.drives = c.drive_count;
  t.bitrate_bps = c.bitrate_bps;
  t.cycle_us = c.cycle_us;
  t.rpdo_bytes = 4;
  t.tpdo_bytes = 8;
  int every = 0;
  for (int i = 0; i < c.drive_count; ++i) {
    if (c.drives[i].velocity_tpdo) every = c.drives[i].velocity_tpdo_every;
  }
  t.slow_tpdo_bytes = every > 0 ? 4 : 0;
  t.slow_tpdo_every = every > 0 ? every : 1;
  t.heartbeat_ms = c.heartbeat_ms;
  t.max_utilisation = c.max_bus_utilisation;
  return t;
}

struct [[nodiscard]] ConfigCheck {
  bool ok{true};
  char message[192]{};
};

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
    const DriveConfig& d = c.drives[i];
    if (d.node_id < 1 || d.node_id > 127) return fail("drives[%d].node_id %d: must be 1..127", i, d.node_id);
    if (d.node_id == c.master_node_id) return fail("drives[%d].node_id %d: equals the master's", i, d.node_id);
    for (int k = 0; k < i; ++k)
      if (c.drives[k].node_id == d.node_id) return fail("drives[%d].node_id %d: used twice", i, d.node_id);
    if (d.max_torque_permille == 0 || d.max_torque_permille > 32767)
      return fail("drives[%d].max_torque_permille %u: must be 1..32767", i, d.max_torque_permille);
    if (d.heartbeat_ms == 0 || d.heartbeat_ms >= c.heartbeat_timeout_ms)
      return fail("drives[%d].heartbeat_ms %u: must be 1..heartbeat_timeout_ms-1 (%u)", i, d.heartbeat_ms,
                  c.heartbeat_timeout_ms);
    if (d.velocity_tpdo && (d.velocity_tpdo_every < 1 || d.velocity_tpdo_every > 240))
      return fail("drives[%d].velocity_tpdo_every %u: transmission type must be 1..240", i,
                  d.velocity_tpdo_every);
  }
  const BusLoad load = compute_bus_load(bus_traffic(c));
  if (!load.fits)
    return fail("bus load %.1f %% (%.0f us of %u us worst case with bit stuffing, %u bit/s) exceeds %.0f %%",
                100 * load.utilisation, load.worst_case_us, c.cycle_us, c.bitrate_bps,
                100 * c.max_bus_utilisation);
  return r;
}

}  // namespace pkm::can
