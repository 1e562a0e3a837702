// Tests for pkm/can/socketcan_transport.hpp: the frame path (send, receive,
// error frames, bus-off) through an injected socketpair(AF_UNIX,
// SOCK_SEQPACKET) carrying struct can_frame, and open() failing clearly on a
// kernel without CAN.
#include "pkm/can/socketcan_transport.hpp"

#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "allocation_counter.hpp"

namespace pkm::can {
namespace {

struct Pair : ::testing::Test {
  int fds[2]{-1, -1};
  std::unique_ptr<SocketCanTransport> t;
  void SetUp() override {
    ASSERT_EQ(::socketpair(AF_UNIX, SOCK_SEQPACKET, 0, fds), 0);
    t = std::make_unique<SocketCanTransport>(fds[0], true, "pair");
  }
  void TearDown() override { ::close(fds[1]); }
  void peer_write(const can_frame& cf) { ASSERT_EQ(::write(fds[1], &cf, sizeof cf), ssize_t(sizeof cf)); }
};

TEST_F(Pair, SendWritesAStructCanFrame) {
  Frame f = make_frame(0x201, 4);
  f.data = {0x0F, 0x00, 0x34, 0x12};
  ASSERT_EQ(t->send(f), TxStatus::kOk);
  can_frame cf{};
  ASSERT_EQ(::read(fds[1], &cf, sizeof cf), ssize_t(sizeof cf));
  EXPECT_EQ(cf.can_id, 0x201u);
  EXPECT_EQ(cf.len, 4);
  EXPECT_EQ(cf.data[2], 0x34);
  Frame ext = make_frame(0x18FF1234, 1);
  ext.flags = Frame::kExtended;
  ASSERT_EQ(t->send(ext), TxStatus::kOk);
  ASSERT_EQ(::read(fds[1], &cf, sizeof cf), ssize_t(sizeof cf));
  EXPECT_EQ(cf.can_id, 0x18FF1234u | CAN_EFF_FLAG);
}

TEST_F(Pair, ReceiveDecodesDataAndExtendedFramesAndIsNonBlocking) {
  Frame f;
  EXPECT_FALSE(t->receive(f, nullptr));  // nothing there: returns at once
  can_frame cf{};
  cf.can_id = 0x181;
  cf.len = 8;
  for (int i = 0; i < 8; ++i) cf.data[i] = static_cast<std::uint8_t>(0xA0 + i);
  peer_write(cf);
  cf.can_id = 0x1234567 | CAN_EFF_FLAG;
  cf.len = 2;
  peer_write(cf);
  TimeUs ts = 0;
  ASSERT_TRUE(t->receive(f, &ts));
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(f.data[7], 0xA7);
  EXPECT_FALSE(f.is_extended());
  EXPECT_EQ(ts, -1);  // AF_UNIX has no kernel CAN timestamp
  ASSERT_TRUE(t->receive(f, nullptr));
  EXPECT_EQ(f.id, 0x1234567u);
  EXPECT_TRUE(f.is_extended());
  EXPECT_FALSE(t->receive(f, nullptr));
}

TEST_F(Pair, ErrorFramesSetTheBusStateAndBusOffBlocksSending) {
  can_frame cf{};
  cf.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL;
  cf.len = CAN_ERR_DLC;
  cf.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  peer_write(cf);
  Frame f;
  ASSERT_TRUE(t->receive(f, nullptr));
  EXPECT_TRUE(f.is_error());
  EXPECT_EQ(f.id, error_class::kController);
  EXPECT_EQ(t->bus_state(), BusState::kErrorPassive);
  cf.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  cf.data[1] = 0;
  peer_write(cf);
  ASSERT_TRUE(t->receive(f, nullptr));
  EXPECT_EQ(f.id & error_class::kBusOff, error_class::kBusOff);
  EXPECT_EQ(t->bus_state(), BusState::kBusOff);
  EXPECT_EQ(t->send(make_frame(0x080, 0)), TxStatus::kBusOff);
  cf.can_id = CAN_ERR_FLAG | CAN_ERR_RESTARTED;
  peer_write(cf);
  ASSERT_TRUE(t->receive(f, nullptr));
  EXPECT_EQ(t->bus_state(), BusState::kErrorActive);
  EXPECT_EQ(t->send(make_frame(0x080, 0)), TxStatus::kOk);
  EXPECT_EQ(t->error_frames(), 3u);
}

TEST_F(Pair, FullTxQueueIsWouldBlockNotABlockingWrite) {
  int sent = 0;
  TxStatus s = TxStatus::kOk;
  while (s == TxStatus::kOk && sent < 1'000'000) {
    s = t->send(make_frame(0x080, 0));
    ++sent;
  }
  EXPECT_EQ(s, TxStatus::kWouldBlock);
  EXPECT_EQ(t->tx_dropped(), 1u);
}

TEST_F(Pair, FramePathDoesNotAllocate) {
  can_frame cf{};
  cf.can_id = 0x181;
  cf.len = 8;
  Frame f;
  pkm::test::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    peer_write(cf);
    ASSERT_TRUE(t->receive(f, nullptr));
    ASSERT_EQ(t->send(f), TxStatus::kOk);
    can_frame back;
    ASSERT_EQ(::read(fds[1], &back, sizeof back), ssize_t(sizeof back));
  }
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(SocketCanOpen, FailsWithTheInterfaceAndTheReasonWhenThereIsNoCan) {
  // On this build machine the kernel has no AF_CAN (EAFNOSUPPORT); where it
  // has, "pkmnosuchcan0" does not exist (ENODEV). Either way: a clear error.
  try {
    auto t = SocketCanTransport::open("pkmnosuchcan0");
    FAIL() << "opened a CAN interface that does not exist";
  } catch (const TransportError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("SocketCAN pkmnosuchcan0"), std::string::npos) << what;
    EXPECT_TRUE(what.find("no CAN support") != std::string::npos ||
                what.find("no such CAN interface") != std::string::npos)
        << what;
  }
  EXPECT_THROW(SocketCanTransport::open(""), TransportError);
}

}  // namespace
}  // namespace pkm::can
