// Tests for pkm/can/bus_scan.hpp: scan_bus against SimulatedDrives (and a
// bare node with nothing but 0x1000) on a loopback bus whose nodes answer
// only while the scan waits (ScanLink::wait_readable, as AnsweringLink does),
// on a test clock that advances 20 µs per reading; the lines describe_node
// prints; and that a scan sends SDO requests only (no NMT) in bounded time.
#include "pkm/can/bus_scan.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "pkm/can/loopback.hpp"
#include "pkm/can/sdo_client.hpp"
#include "pkm/can/simulated_drive.hpp"

namespace pkm::can {
namespace {

TimeUs g_now_us = 0;
TimeUs test_clock() noexcept { return g_now_us += 20; }

/// A node with 0x1000 = CiA 401 and no other object: every other read aborts "no object".
class BareNode {
 public:
  BareNode(std::uint8_t id, FrameSink* sink) : id_(id), sink_(sink) {}
  void on_frame(const Frame& f) {
    if (f.id != SdoClient::kRequestBase + id_ || f.len != 8 || (f.data[0] >> 5) != 2) return;
    Frame r = make_frame(SdoClient::kResponseBase + id_, 8);
    r.data[1] = f.data[1];
    r.data[2] = f.data[2];
    r.data[3] = f.data[3];
    if (get_u16(&f.data[1]) == 0x1000 && f.data[3] == 0) {
      r.data[0] = 0x43;  // expedited, 4 bytes
      put_u32(&r.data[4], 0x00000191);
    } else {
      r.data[0] = 0x80;
      put_u32(&r.data[4], sdo_abort::kNoObject);
    }
    (void)sink_->send(r);
  }

 private:
  std::uint8_t id_;
  FrameSink* sink_;
};

/// The scanner's end of a loopback bus; the nodes on endpoint 1 answer while it waits.
class ScanLink final : public Transport {
 public:
  void add_drive(std::uint8_t id, const SimulatedDriveOptions& options = {}) {
    drives.push_back(std::make_unique<SimulatedDrive>(id, &bus.endpoint(1), options));
    drives.back()->start(g_now_us);  // its boot-up frame waits for the scan
  }
  void add_bare_node(std::uint8_t id) { bare.emplace_back(id, &bus.endpoint(1)); }
  /// Discards what the nodes sent so far (their boot-up frames).
  void drain() {
    Frame f;
    while (bus.endpoint(0).receive(f, nullptr)) {}
  }

  TxStatus send(const Frame& f) noexcept override {
    if (refuse_sends > 0) {
      --refuse_sends;
      ++refused;
      return TxStatus::kWouldBlock;
    }
    sent.push_back(f);
    return bus.endpoint(0).send(f);
  }
  bool receive(Frame& f, TimeUs* t) noexcept override { return bus.endpoint(0).receive(f, t); }
  BusState bus_state() const noexcept override { return BusState::kErrorActive; }
  bool wait_readable(int timeout_ms) noexcept override {
    (void)timeout_ms;
    serve();
    return bus.endpoint(0).pending() > 0;
  }
  void serve() {
    Frame f;
    while (bus.endpoint(1).receive(f, nullptr)) {
      for (auto& d : drives) d->on_frame(f, g_now_us);
      for (auto& b : bare) b.on_frame(f);
    }
    for (auto& d : drives) d->poll(g_now_us);
  }

  LoopbackBus<2, 512> bus;
  std::vector<std::unique_ptr<SimulatedDrive>> drives;
  std::vector<BareNode> bare;
  std::vector<Frame> sent;
  int refuse_sends{0};  ///< the next n sends fail with a full TX queue
  int refused{0};
};

BusScanOptions on_the_test_clock() {
  BusScanOptions o;
  o.clock = &test_clock;
  return o;
}

/// Writes 0x1017 (heartbeat producer time, ms) of drive `id` through the link.
void set_heartbeat(ScanLink& link, std::uint8_t id, std::uint16_t ms) {
  SdoClient sdo(id, &link, 50'000);
  ASSERT_TRUE(sdo.start_write(0x1017, 0, ms, 2, test_clock()));
  Frame f;
  while (sdo.status() == SdoStatus::kBusy) {
    link.serve();
    while (link.receive(f, nullptr)) (void)sdo.on_frame(f, test_clock());
    sdo.poll(test_clock());
  }
  ASSERT_EQ(sdo.status(), SdoStatus::kDone);
}

TEST(ScanBus, FindsExactlyTheThreeDrivesWithWhatTheyAre) {
  ScanLink link;
  for (std::uint8_t id : {11, 12, 13}) link.add_drive(id);
  link.drain();
  const std::vector<ScannedNode> nodes = scan_bus(link, on_the_test_clock());
  ASSERT_EQ(nodes.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const ScannedNode& n = nodes[k];
    EXPECT_EQ(n.node_id, 11 + k);
    EXPECT_EQ(n.nmt_state, 0xFF);  // no heartbeat (0x1017 = 0), boot-up before the scan
    EXPECT_FALSE(n.boot_up_seen);
    ASSERT_TRUE(n.device_type.has_value());
    EXPECT_EQ(*n.device_type, SimulatedDrive::kDeviceType402);
    ASSERT_TRUE(n.identity[0] && n.identity[1] && n.identity[2] && n.identity[3]);
    EXPECT_EQ(*n.identity[0], 0x504B4D00u);
    EXPECT_EQ(*n.identity[1], 0x53494D31u);
    EXPECT_EQ(*n.identity[2], 0x00010000u);
    EXPECT_EQ(*n.identity[3], 11 + k);
    ASSERT_TRUE(n.supported_modes.has_value());
    EXPECT_EQ(*n.supported_modes, 0x3A0u);  // csp csv cst hm: the simulated drive's default
    EXPECT_TRUE(n.has_device_name);
    EXPECT_EQ(n.device_name, "pkm simulated CiA 402 drive");
    EXPECT_EQ(n.first_abort_code, 0u);
  }
  EXPECT_EQ(describe_node(nodes[0]),
            "node 11: NMT state unknown (no heartbeat; SDO answers, so pre-operational or operational), "
            "device type 0x00020192 (CiA 402 drive, servo), vendor 0x504B4D00 product 0x53494D31 "
            "revision 0x00010000 serial 0x0000000B, modes csp csv cst hm, name 'pkm simulated CiA 402 drive'");
}

TEST(ScanBus, SendsSdoRequestsOnlyNoNmtAndLeavesTheDrivesAsTheyWere) {
  ScanLink link;
  for (std::uint8_t id : {1, 2, 3}) link.add_drive(id);
  link.drain();
  (void)scan_bus(link, on_the_test_clock());
  ASSERT_FALSE(link.sent.empty());
  for (const Frame& f : link.sent) {
    EXPECT_GE(f.id, 0x601u) << std::hex << f.id;
    EXPECT_LE(f.id, 0x67Fu) << std::hex << f.id;
    EXPECT_NE(f.data[0] >> 5, 1) << "an SDO download (write) to " << std::hex << f.id;
  }
  for (const auto& d : link.drives) {
    EXPECT_EQ(d->nmt_state(), 0x7F);
    EXPECT_EQ(d->state(), Cia402State::kSwitchOnDisabled);
  }
}

TEST(ScanBus, ReportsHeartbeatStateAndBootUp) {
  ScanLink link;
  link.add_drive(5);
  link.add_drive(6);
  link.drain();
  set_heartbeat(link, 5, 100);
  link.drain();
  link.add_drive(7);  // powers on now: its boot-up frame is on the bus when the scan starts
  const std::vector<ScannedNode> nodes = scan_bus(link, on_the_test_clock());
  ASSERT_EQ(nodes.size(), 3u);
  EXPECT_EQ(nodes[0].nmt_state, 0x7F);
  EXPECT_FALSE(nodes[0].boot_up_seen);
  EXPECT_EQ(describe_node(nodes[0]).rfind("node 5: NMT pre-operational, device type", 0), 0u) << describe_node(nodes[0]);
  EXPECT_EQ(nodes[1].nmt_state, 0xFF);
  EXPECT_EQ(nodes[2].nmt_state, 0x00);
  EXPECT_TRUE(nodes[2].boot_up_seen);
  EXPECT_EQ(describe_node(nodes[2]).rfind("node 7: NMT pre-operational (boot-up seen), ", 0), 0u)
      << describe_node(nodes[2]);
}

TEST(ScanBus, ReportsMissingObjectsWithTheirAbortText) {
  ScanLink link;
  link.add_bare_node(20);
  SimulatedDriveOptions no_modes;
  no_modes.abort_index = 0x6502;
  no_modes.abort_code = sdo_abort::kNoObject;
  link.add_drive(21, no_modes);
  link.drain();
  const std::vector<ScannedNode> nodes = scan_bus(link, on_the_test_clock());
  ASSERT_EQ(nodes.size(), 2u);
  const ScannedNode& bare = nodes[0];
  EXPECT_EQ(bare.node_id, 20);
  ASSERT_TRUE(bare.device_type.has_value());
  EXPECT_EQ(*bare.device_type, 0x00000191u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(bare.identity[i].has_value());
    EXPECT_EQ(bare.identity_abort[i], sdo_abort::kNoObject);
  }
  EXPECT_FALSE(bare.supported_modes.has_value());
  EXPECT_FALSE(bare.has_device_name);
  EXPECT_EQ(bare.first_abort_code, sdo_abort::kNoObject);
  // 1018:1 missing: subs 2–4 are not asked.
  int identity_reads = 0;
  for (const Frame& f : link.sent)
    if (f.id == 0x600u + 20 && get_u16(&f.data[1]) == 0x1018) ++identity_reads;
  EXPECT_EQ(identity_reads, 1);
  EXPECT_EQ(describe_node(bare),
            "node 20: NMT state unknown (no heartbeat; SDO answers, so pre-operational or operational), "
            "device type 0x00000191 (CiA 401 device, additional information 0x0000), "
            "identity 0x1018 missing (object does not exist in the object dictionary, 0x06020000), "
            "modes 0x6502 missing (object does not exist in the object dictionary, 0x06020000), "
            "name 0x1008 missing (object does not exist in the object dictionary, 0x06020000)");
  const ScannedNode& drive = nodes[1];
  EXPECT_FALSE(drive.supported_modes.has_value());
  EXPECT_EQ(drive.modes_abort, sdo_abort::kNoObject);
  EXPECT_TRUE(drive.identity[3].has_value());
  EXPECT_EQ(drive.device_name, "pkm simulated CiA 402 drive");
  EXPECT_NE(describe_node(drive).find(", modes 0x6502 missing (object does not exist"), std::string::npos);
}

TEST(ScanBus, EmptyBusGivesNoNodesInAboutOneSdoTimeout) {
  ScanLink link;
  BusScanOptions o = on_the_test_clock();
  o.listen_us = 0;
  const TimeUs t0 = g_now_us;
  EXPECT_TRUE(scan_bus(link, o).empty());
  const TimeUs elapsed = g_now_us - t0;
  // 127 ids at once: one 50 ms timeout, not 127 of them.
  EXPECT_GT(elapsed, o.sdo_timeout_us);
  EXPECT_LT(elapsed, 2 * o.sdo_timeout_us);
}

TEST(ScanBus, TakesTheListeningWindowWithDrivesAndStaysBounded) {
  ScanLink link;
  for (std::uint8_t id : {11, 12, 13}) link.add_drive(id);
  link.drain();
  const BusScanOptions o = on_the_test_clock();
  const TimeUs t0 = g_now_us;
  EXPECT_EQ(scan_bus(link, o).size(), 3u);
  const TimeUs elapsed = g_now_us - t0;
  EXPECT_GE(elapsed, o.listen_us);
  EXPECT_LT(elapsed, o.listen_us + 2 * o.sdo_timeout_us);
}

TEST(ScanBus, HardBoundEndsTransfersStillRunning) {
  ScanLink link;
  link.add_drive(3);
  link.drain();
  BusScanOptions o = on_the_test_clock();
  o.first_node = o.last_node = 3;
  o.listen_us = 0;
  o.max_scan_us = 100;  // a few passes: 0x1000 may answer, the rest cannot
  const TimeUs t0 = g_now_us;
  const std::vector<ScannedNode> nodes = scan_bus(link, o);
  EXPECT_LT(g_now_us - t0, 1000);
  for (const ScannedNode& n : nodes) {
    EXPECT_FALSE(n.has_device_name);
    EXPECT_EQ(n.name_abort, sdo_abort::kTimeout);
  }
}

TEST(ScanBus, RetriesRequestsAFullTxQueueRefused) {
  ScanLink link;
  link.add_drive(12);
  link.drain();
  link.refuse_sends = 40;
  const std::vector<ScannedNode> nodes = scan_bus(link, on_the_test_clock());
  EXPECT_EQ(link.refused, 40);
  ASSERT_EQ(nodes.size(), 1u);
  EXPECT_EQ(nodes[0].node_id, 12);
  EXPECT_TRUE(nodes[0].device_type.has_value());
}

TEST(ScanBus, ProgressRisesToOne) {
  ScanLink link;
  link.add_drive(1);
  link.drain();
  BusScanOptions o = on_the_test_clock();
  std::vector<double> seen;
  o.progress = [&seen](double fraction) { seen.push_back(fraction); };
  (void)scan_bus(link, o);
  ASSERT_GE(seen.size(), 2u);
  for (std::size_t k = 1; k < seen.size(); ++k) EXPECT_GE(seen[k], seen[k - 1]);
  EXPECT_EQ(seen.back(), 1.0);
}

TEST(ScanBus, RefusesABadRange) {
  ScanLink link;
  BusScanOptions o = on_the_test_clock();
  o.first_node = 0;
  EXPECT_THROW((void)scan_bus(link, o), std::invalid_argument);
  o.first_node = 10;
  o.last_node = 9;
  EXPECT_THROW((void)scan_bus(link, o), std::invalid_argument);
  o.first_node = 1;
  o.last_node = 128;
  EXPECT_THROW((void)scan_bus(link, o), std::invalid_argument);
}

TEST(DescribeDriveModes, NamesTheCia402BitsCyclicModesFirst) {
  EXPECT_EQ(describe_drive_modes(0x200), "cst");
  EXPECT_EQ(describe_drive_modes(0x3A0), "csp csv cst hm");
  EXPECT_EQ(describe_drive_modes(0x3ED), "csp csv cst pp pv tq hm ip");
  EXPECT_EQ(describe_drive_modes(0x0), "none");
  EXPECT_EQ(describe_drive_modes(0x00030812), "vl bit4 bit11 vendor 0x00030000");
}

TEST(DescribeDeviceType, DecodesTheProfileAndTheCia402Type) {
  EXPECT_EQ(describe_device_type(0x00020192), "CiA 402 drive, servo");
  EXPECT_EQ(describe_device_type(0x00010192), "CiA 402 drive, frequency converter");
  EXPECT_EQ(describe_device_type(0x00030192), "CiA 402 drive, stepper");
  EXPECT_EQ(describe_device_type(0x10420192), "CiA 402 drive, type 0x42, mode bits 0x10");
  EXPECT_EQ(describe_device_type(0x000F0191), "CiA 401 device, additional information 0x000F");
  EXPECT_EQ(describe_device_type(0x00000000), "no standard device profile, additional information 0x0000");
}

}  // namespace
}  // namespace pkm::can
