// Tests for pkm/can/sdo_client.hpp: byte-exact exchanges (the segmented
// upload recorded on the wire against python canopen, rt_can_anchors.md
// §2.3), aborts, timeouts, toggle errors, and round trips against the SDO
// server of SimulatedDrive (an independent implementation) for every length.
#include "pkm/can/sdo_client.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "pkm/can/loopback.hpp"
#include "allocation_counter.hpp"
#include "pkm/can/simulated_drive.hpp"

namespace pkm::can {
namespace {

struct Recorder final : FrameSink {
  std::vector<Frame> frames;
  TxStatus send(const Frame& f) noexcept override {
    frames.push_back(f);
    return TxStatus::kOk;
  }
};

Frame response(std::uint8_t node, std::vector<std::uint8_t> bytes) {
  Frame f = make_frame(0x580u + node, 8);
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

TEST(SdoClient, SegmentedUploadMatchesTheRecordedWireExchange) {
  Recorder rec;
  SdoClient sdo(5, &rec, 300'000);
  std::uint8_t buf[32]{};
  ASSERT_TRUE(sdo.start_upload(0x1008, 0, buf, sizeof buf, 0));
  ASSERT_EQ(rec.frames.size(), 1u);
  EXPECT_EQ(rec.frames[0].id, 0x605u);
  EXPECT_EQ(rec.frames[0].data[0], 0x40);
  EXPECT_EQ(get_u16(&rec.frames[0].data[1]), 0x1008);
  const std::string text = "PySim CiA402 drive v1";  // 21 bytes, as on the wire
  sdo.on_frame(response(5, {0x41, 0x08, 0x10, 0x00, 0x15, 0, 0, 0}), 1);
  ASSERT_EQ(rec.frames.size(), 2u);
  EXPECT_EQ(rec.frames[1].data[0], 0x60);
  sdo.on_frame(response(5, {0x00, 'P', 'y', 'S', 'i', 'm', ' ', 'C'}), 2);
  EXPECT_EQ(rec.frames[2].data[0], 0x70);
  sdo.on_frame(response(5, {0x10, 'i', 'A', '4', '0', '2', ' ', 'd'}), 3);
  EXPECT_EQ(rec.frames[3].data[0], 0x60);
  sdo.on_frame(response(5, {0x01, 'r', 'i', 'v', 'e', ' ', 'v', '1'}), 4);
  EXPECT_EQ(sdo.status(), SdoStatus::kDone);
  EXPECT_EQ(sdo.size(), 21u);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(buf), sdo.size()), text);
}

TEST(SdoClient, ExpeditedDownloadCommandBytes) {
  Recorder rec;
  SdoClient sdo(1, &rec, 1000);
  const std::uint8_t expected[] = {0x2F, 0x2B, 0x27, 0x23};
  for (std::size_t n = 1; n <= 4; ++n) {
    rec.frames.clear();
    ASSERT_TRUE(sdo.start_write(0x6060, 0, 0x0A0B0C0D, n, 0));
    EXPECT_EQ(rec.frames.at(0).data[0], expected[n - 1]) << n << " bytes";
    sdo.on_frame(response(1, {0x60, 0x60, 0x60, 0x00}), 1);
    EXPECT_EQ(sdo.status(), SdoStatus::kDone);
  }
}

TEST(SdoClient, ServerAbortKeepsTheCode) {
  Recorder rec;
  SdoClient sdo(3, &rec, 1000);
  sdo.start_read(0x2000, 1, 0);
  sdo.on_frame(response(3, {0x80, 0x00, 0x20, 0x01, 0x00, 0x00, 0x02, 0x06}), 1);
  EXPECT_EQ(sdo.status(), SdoStatus::kAborted);
  EXPECT_EQ(sdo.abort_code(), sdo_abort::kNoObject);
  EXPECT_EQ(describe_sdo_abort(sdo.abort_code()), "object does not exist in the object dictionary");
}

TEST(SdoClient, TimeoutAbortsWithTheProtocolTimeoutCodeAndTellsTheServer) {
  Recorder rec;
  SdoClient sdo(3, &rec, 20'000);
  sdo.start_read(0x1000, 0, 0);
  sdo.poll(20'000);
  EXPECT_EQ(sdo.status(), SdoStatus::kBusy);
  sdo.poll(20'001);
  EXPECT_EQ(sdo.status(), SdoStatus::kAborted);
  EXPECT_EQ(sdo.abort_code(), sdo_abort::kTimeout);
  ASSERT_EQ(rec.frames.size(), 2u);
  EXPECT_EQ(rec.frames[1].data[0], 0x80);
  EXPECT_EQ(get_u32(&rec.frames[1].data[4]), sdo_abort::kTimeout);
}

TEST(SdoClient, ToggleErrorAborts) {
  Recorder rec;
  SdoClient sdo(2, &rec, 1000);
  std::uint8_t buf[32];
  sdo.start_upload(0x1008, 0, buf, sizeof buf, 0);
  sdo.on_frame(response(2, {0x41, 0x08, 0x10, 0x00, 14, 0, 0, 0}), 1);
  sdo.on_frame(response(2, {0x10, 1, 2, 3, 4, 5, 6, 7}), 2);  // toggle 1 first: wrong
  EXPECT_EQ(sdo.status(), SdoStatus::kAborted);
  EXPECT_EQ(sdo.abort_code(), sdo_abort::kToggleBit);
}

TEST(SdoClient, UploadLargerThanTheBufferAborts) {
  Recorder rec;
  SdoClient sdo(2, &rec, 1000);
  std::uint8_t buf[8];
  sdo.start_upload(0x1008, 0, buf, sizeof buf, 0);
  sdo.on_frame(response(2, {0x41, 0x08, 0x10, 0x00, 21, 0, 0, 0}), 1);
  EXPECT_EQ(sdo.status(), SdoStatus::kAborted);
  EXPECT_EQ(sdo.abort_code(), sdo_abort::kOutOfMemory);
}

// Client against the simulated drive's server through a loopback bus.
struct Pair {
  LoopbackBus<2> bus;
  SdoClient sdo{4, &bus.endpoint(0), 10'000};
  SimulatedDrive drive{4, &bus.endpoint(1)};
  TimeUs now{0};
  Pair() { drive.start(0); }
  void run() {
    for (int k = 0; k < 100 && sdo.status() == SdoStatus::kBusy; ++k) {
      now += 100;
      Frame f;
      while (bus.endpoint(1).receive(f, nullptr)) drive.on_frame(f, now);
      while (bus.endpoint(0).receive(f, nullptr)) sdo.on_frame(f, now);
      sdo.poll(now);
    }
  }
};

TEST(SdoClient, SegmentedDownloadAndUploadRoundTripEveryLength) {
  std::mt19937 rng(7);
  for (std::size_t n = 1; n <= 64; ++n) {
    Pair p;
    std::vector<std::uint8_t> data(n);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng());
    ASSERT_TRUE(p.sdo.start_download(0x2000, 0, data.data(), n, p.now));
    p.run();
    ASSERT_EQ(p.sdo.status(), SdoStatus::kDone) << n << " bytes, abort 0x" << std::hex << p.sdo.abort_code();
    ASSERT_EQ(p.drive.domain_size(), n);
    EXPECT_TRUE(std::equal(data.begin(), data.end(), p.drive.domain()));
    std::vector<std::uint8_t> back(64, 0);
    ASSERT_TRUE(p.sdo.start_upload(0x2000, 0, back.data(), back.size(), p.now));
    p.run();
    ASSERT_EQ(p.sdo.status(), SdoStatus::kDone) << n;
    ASSERT_EQ(p.sdo.size(), n);
    EXPECT_TRUE(std::equal(data.begin(), data.end(), back.begin())) << n;
  }
}

TEST(SdoClient, ExpeditedReadOfTheDeviceTypeAndAbortOnUnknownObject) {
  Pair p;
  p.sdo.start_read(0x1000, 0, p.now);
  p.run();
  ASSERT_EQ(p.sdo.status(), SdoStatus::kDone);
  EXPECT_EQ(p.sdo.value(), SimulatedDrive::kDeviceType402);
  EXPECT_EQ(p.sdo.size(), 4u);
  p.sdo.start_write(0x5555, 0, 1, 1, p.now);
  p.run();
  EXPECT_EQ(p.sdo.status(), SdoStatus::kAborted);
  EXPECT_EQ(p.sdo.abort_code(), sdo_abort::kNoObject);
  p.sdo.start_write(0x6041, 0, 1, 2, p.now);
  p.run();
  EXPECT_EQ(p.sdo.abort_code(), sdo_abort::kReadOnly);
}

TEST(SdoClient, NoAllocationDuringATransfer) {
  Pair p;
  std::uint8_t data[40];
  for (int i = 0; i < 40; ++i) data[i] = static_cast<std::uint8_t>(i);
  pkm::test::AllocationCounter counter;
  p.sdo.start_download(0x2000, 0, data, sizeof data, p.now);
  p.run();
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(p.sdo.status(), SdoStatus::kDone);
}

}  // namespace
}  // namespace pkm::can
