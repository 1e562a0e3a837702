// Tests for pkm/can/bus_load.hpp: the closed-form frame times against an
// explicit CAN 2.0A bit stream (fields, CRC-15, stuffing) built here, and
// the figures for three drives.
#include "pkm/can/bus_load.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

namespace pkm::can {
namespace {

// The bits from SOF to the end of the CRC of a standard data frame (ISO 11898-1).
std::vector<int> stuffable_bits(std::uint16_t id, const std::vector<std::uint8_t>& data) {
  std::vector<int> b;
  auto put = [&b](std::uint32_t v, int n) {
    for (int i = n - 1; i >= 0; --i) b.push_back((v >> i) & 1);
  };
  put(0, 1);                        // SOF
  put(id, 11);                      // identifier
  put(0, 1);                        // RTR
  put(0, 1);                        // IDE
  put(0, 1);                        // r0
  put(static_cast<std::uint32_t>(data.size()), 4);
  for (std::uint8_t d : data) put(d, 8);
  std::uint32_t crc = 0;  // CRC-15, polynomial 0x4599
  for (int bit : b) {
    const int next = bit ^ ((crc >> 14) & 1);
    crc = (crc << 1) & 0x7FFF;
    if (next) crc ^= 0x4599;
  }
  put(crc, 15);
  return b;
}

int count_stuff_bits(const std::vector<int>& bits) {
  int run = 0, last = -1, stuffed = 0;
  for (int bit : bits) {
    if (bit == last) {
      ++run;
    } else {
      run = 1;
      last = bit;
    }
    if (run == 5) {  // insert the complement; it starts a new run
      ++stuffed;
      last = 1 - bit;
      run = 1;
    }
  }
  return stuffed;
}

TEST(BusLoad, UnstuffedLengthIsTheSumOfTheFields) {
  for (int s = 0; s <= 8; ++s) {
    const std::vector<std::uint8_t> data(static_cast<std::size_t>(s), 0x55);
    const int fields = static_cast<int>(stuffable_bits(0x181, data).size()) + 1 + 2 + 7 + 3;  // + CRC del, ACK, EOF, IFS
    EXPECT_EQ(frame_bits_no_stuffing(s), fields) << s;
  }
}

TEST(BusLoad, WorstCaseBoundsRealStuffingOfManyFrames) {
  std::mt19937 rng(3);
  for (int s = 0; s <= 8; ++s) {
    int worst_seen = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      std::vector<std::uint8_t> data(static_cast<std::size_t>(s));
      // Long runs stuff most: bias the data towards 0x00/0xFF/0x0F/0xF0 patterns.
      for (auto& d : data) {
        const std::uint8_t pats[] = {0x00, 0xFF, 0x0F, 0xF0, 0x78, 0x87, 0xE1, 0x1E};
        d = (rng() % 2) ? pats[rng() % 8] : static_cast<std::uint8_t>(rng());
      }
      const std::uint16_t id = static_cast<std::uint16_t>((rng() % 2) ? 0 : rng() % 0x800);
      const int stuffed = count_stuff_bits(stuffable_bits(id, data));
      worst_seen = std::max(worst_seen, stuffed);
      ASSERT_LE(frame_bits_no_stuffing(s) + stuffed, frame_bits_worst_case(s)) << s;
    }
    EXPECT_GT(worst_seen, 0);
  }
  // The published figures (Davis et al. 2007): 135 bits for 8 bytes, 55 for 0.
  EXPECT_EQ(frame_bits_worst_case(8), 135);
  EXPECT_EQ(frame_bits_worst_case(0), 55);
}

TEST(BusLoad, ThreeDrivesAtOneMegabitFitTheMillisecond) {
  BusTraffic t;  // 3 drives, 1 Mbit/s, 1 ms, RPDO 4 B, TPDO 8 B, heartbeats 100 ms
  const BusLoad load = compute_bus_load(t);
  // SYNC 55 + 3 × 95 + 3 × 135 = 745 µs, plus 4 heartbeats of 65 bits per 100 ms.
  EXPECT_NEAR(load.worst_case_us, 745.0 + 4 * 65 / 100.0, 1e-9);
  EXPECT_NEAR(load.no_stuffing_us, 47 + 3 * 79 + 3 * 111 + 4 * 55 / 100.0, 1e-9);
  EXPECT_TRUE(load.fits);
  t.bitrate_bps = 500'000;
  EXPECT_FALSE(compute_bus_load(t).fits);
  t.bitrate_bps = 1'000'000;
  t.slow_tpdo_bytes = 4;
  t.slow_tpdo_every = 1;
  EXPECT_FALSE(compute_bus_load(t).fits);  // velocity at the full rate: 1030 µs
  t.slow_tpdo_every = 10;
  EXPECT_TRUE(compute_bus_load(t).fits);
}

}  // namespace
}  // namespace pkm::can
