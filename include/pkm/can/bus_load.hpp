#pragma once
/// \file bus_load.hpp
/// Worst-case CAN bus time per control cycle for the cyclic CANopen traffic
/// of N CiA 402 drives, so a configuration can be rejected before start-up
/// when it does not fit the cycle.
///
/// Frame time (classic CAN, 11-bit identifier, s data bytes), worst-case
/// bit stuffing (Davis, Burns, Bril, Lukkien 2007, "Controller Area Network
/// (CAN) schedulability analysis: Refuted, revisited and revised", eq. (1)):
///   C(s) = 47 + 8 s + ⌊(34 + 8 s − 1) / 4⌋  bit times,
/// of which 34 + 8 s bits (SOF … CRC) are subject to stuffing, 13 are not
/// (CRC delimiter, ACK, EOF, 3-bit interframe space). Without stuffing
/// C = 47 + 8 s. Setup-time code; constexpr, no allocation.

#include <cstdint>

namespace pkm::can {

/// Bits on the wire for one standard data frame of `bytes` data bytes.
constexpr int frame_bits_worst_case(int bytes) { return 47 + 8 * bytes + (34 + 8 * bytes - 1) / 4; }
constexpr int frame_bits_no_stuffing(int bytes) { return 47 + 8 * bytes; }

/// The cyclic traffic of one configuration.
struct BusTraffic {
  int drives{3};
  std::uint32_t bitrate_bps{1'000'000};
  std::uint32_t cycle_us{1000};
  int rpdo_bytes{4};         ///< per drive per cycle: 0x6040 (2) + 0x6071 (2)
  int tpdo_bytes{8};         ///< per drive per cycle: 0x6041 (2) + 0x6064 (4) + 0x6077 (2)
  int slow_tpdo_bytes{0};    ///< per drive every `slow_tpdo_every` cycles (0x606C: 4), 0 = none
  int slow_tpdo_every{1};
  std::uint32_t heartbeat_ms{100};  ///< producer time of the master and of each drive
  double max_utilisation{0.9};      ///< the rest is left for SDO, EMCY, NMT and retransmissions
};

struct BusLoad {
  double worst_case_us{0};    ///< cyclic traffic per cycle, worst-case stuffing
  double no_stuffing_us{0};   ///< the same without stuff bits (the best case)
  double utilisation{0};      ///< worst_case_us / cycle_us
  bool fits{false};           ///< utilisation ≤ max_utilisation
};

constexpr BusLoad compute_bus_load(const BusTraffic& t) {
  const double bit_us = 1e6 / static_cast<double>(t.bitrate_bps);
  auto per_cycle = [&](auto bits) {
    double b = bits(0);                                  // SYNC, no data (0x1019 = 0)
    b += t.drives * bits(t.rpdo_bytes);                  // RPDO per drive
    b += t.drives * bits(t.tpdo_bytes);                  // TPDO per drive
    if (t.slow_tpdo_bytes > 0) b += t.drives * bits(t.slow_tpdo_bytes) / double(t.slow_tpdo_every);
    // Heartbeats (1 byte) of master + drives, averaged over their period.
    if (t.heartbeat_ms > 0)
      b += (t.drives + 1) * bits(1) * (double(t.cycle_us) / (1000.0 * t.heartbeat_ms));
    return b * bit_us;
  };
  BusLoad r;
  r.worst_case_us = per_cycle([](int s) { return double(frame_bits_worst_case(s)); });
  r.no_stuffing_us = per_cycle([](int s) { return double(frame_bits_no_stuffing(s)); });
  r.utilisation = r.worst_case_us / double(t.cycle_us);
  r.fits = r.utilisation <= t.max_utilisation;
  return r;
}

}  // namespace pkm::can
