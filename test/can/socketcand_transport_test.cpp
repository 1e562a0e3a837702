// Tests for pkm/can/socketcand_codec.hpp, socketcand_transport.hpp and
// socketcand_server.hpp: the codec against hand-written protocol lines (both
// data spellings of socketcand), the client against a scripted raw-socket
// server (exact handshake bytes, TCP_NODELAY), client ⇄ server round trips,
// and no allocation on the frame path.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <thread>

#include "allocation_counter.hpp"
#include "pkm/can/socketcand_codec.hpp"
#include "pkm/can/socketcand_server.hpp"
#include "pkm/can/socketcand_transport.hpp"

namespace pkm::can {
namespace {

TEST(SocketcandCodec, FormatsSendAndFrameLines) {
  Frame f = make_frame(0x601, 8);
  f.data = {0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0xAB};
  char buf[socketcand::kMaxMessage];
  EXPECT_EQ(std::string(buf, socketcand::format_send(f, buf)), "< send 601 8 40 00 10 00 00 00 00 AB >");
  Frame e = make_frame(0x1ABCDEF, 1);
  e.flags = Frame::kExtended;
  e.data[0] = 7;
  EXPECT_EQ(std::string(buf, socketcand::format_frame(e, 23'424'242, buf)), "< frame 01ABCDEF 23.424242 07 >");
  EXPECT_EQ(std::string(buf, socketcand::format_frame(make_frame(0x080, 0), 1'000'001, buf)), "< frame 080 1.000001  >");
}

TEST(SocketcandCodec, ParsesBothDataSpellingsAndSingleDigitBytes) {
  auto m = socketcand::parse(" frame 181 23.424242 11223344AABBCCDD ");
  ASSERT_EQ(m.kind, socketcand::Kind::kFrame);
  EXPECT_EQ(m.frame.id, 0x181u);
  EXPECT_EQ(m.frame.len, 8);
  EXPECT_EQ(m.frame.data[7], 0xDD);
  EXPECT_EQ(m.t_us, 23'424'242);
  m = socketcand::parse(" frame 181 5.5 11 22 33 ");  // newer socketcand: "%02X "
  ASSERT_EQ(m.kind, socketcand::Kind::kFrame);
  EXPECT_EQ(m.frame.len, 3);
  EXPECT_EQ(m.frame.data[2], 0x33);
  EXPECT_EQ(m.t_us, 5'500'000);
  m = socketcand::parse(" send 000 2 1 0 ");  // python-can writes "%X" bytes
  ASSERT_EQ(m.kind, socketcand::Kind::kSend);
  EXPECT_EQ(m.frame.len, 2);
  EXPECT_EQ(m.frame.data[0], 1);
  EXPECT_EQ(m.frame.data[1], 0);
  m = socketcand::parse(" error 040 1.0 ");
  EXPECT_EQ(m.kind, socketcand::Kind::kError);
  EXPECT_TRUE(m.frame.is_error());
  EXPECT_EQ(m.frame.id, error_class::kBusOff);
  EXPECT_EQ(socketcand::parse(" send 601 3 1 2 ").kind, socketcand::Kind::kMalformed);  // LEN ≠ bytes
  EXPECT_EQ(socketcand::parse(" frame XYZ 1.0 00 ").kind, socketcand::Kind::kMalformed);
  EXPECT_EQ(socketcand::parse(" open can0 ").argument, "can0");
}

// fuzz_socketcand_codec found "< frame f00 0 >" taken as the 11-bit identifier
// 0xF00 (which format_send writes back as 0x700); a timestamp of 20 digits
// wrapped to a negative time. Both are malformed messages now.
TEST(SocketcandCodec, RefusesIdentifiersWiderThanTheirFieldAndTimestampsThatOverflow) {
  EXPECT_EQ(socketcand::parse(" frame f00 0 ").kind, socketcand::Kind::kMalformed);
  EXPECT_EQ(socketcand::parse(" frame 800 1.0 00 ").kind, socketcand::Kind::kMalformed);
  EXPECT_EQ(socketcand::parse(" send 800 0 ").kind, socketcand::Kind::kMalformed);
  EXPECT_EQ(socketcand::parse(" frame 20000181 1.0 00 ").kind, socketcand::Kind::kMalformed);
  EXPECT_EQ(socketcand::parse(" frame 7FF 1.0 00 ").kind, socketcand::Kind::kFrame);  // the largest of each width
  const auto extended = socketcand::parse(" frame 1FFFFFFF 1.0 00 ");
  ASSERT_EQ(extended.kind, socketcand::Kind::kFrame);
  EXPECT_EQ(extended.frame.id, 0x1FFFFFFFu);
  EXPECT_TRUE(extended.frame.is_extended());
  // An error message's ID is the error classes, not an identifier.
  EXPECT_EQ(socketcand::parse(" error 840 1.0 ").kind, socketcand::Kind::kError);

  EXPECT_EQ(socketcand::parse(" frame 181 99999999999999999999.0 00 ").kind, socketcand::Kind::kMalformed);
  EXPECT_EQ(socketcand::parse(" error 040 18446744073709552.0 ").kind, socketcand::Kind::kMalformed);
  const std::string largest = " frame 181 " + std::to_string(socketcand::detail::kMaxSeconds) + ".999999 00 ";
  const auto late = socketcand::parse(largest);
  ASSERT_EQ(late.kind, socketcand::Kind::kFrame);
  EXPECT_EQ(late.t_us, static_cast<TimeUs>(socketcand::detail::kMaxSeconds * 1'000'000 + 999'999));
  EXPECT_GT(late.t_us, 0);
  const std::string one_more = " frame 181 " + std::to_string(socketcand::detail::kMaxSeconds + 1) + ".0 00 ";
  EXPECT_EQ(socketcand::parse(one_more).kind, socketcand::Kind::kMalformed);
}

TEST(SocketcandCodec, RoundTripsEveryLength) {
  char buf[socketcand::kMaxMessage];
  for (int len = 0; len <= 8; ++len) {
    Frame f = make_frame(0x7FF - len, static_cast<std::uint8_t>(len));
    for (int i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(17 * i + len);
    const std::size_t n = socketcand::format_send(f, buf);
    std::string_view inner;
    ASSERT_NE(socketcand::next_message(buf, buf + n, inner), nullptr);
    const auto m = socketcand::parse(inner);
    ASSERT_EQ(m.kind, socketcand::Kind::kSend);
    EXPECT_EQ(m.frame.id, f.id);
    EXPECT_EQ(m.frame.len, f.len);
    EXPECT_EQ(m.frame.data, f.data);
  }
}

/// A listening socket on 127.0.0.1, any port.
int listen_any(std::uint16_t& port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::listen(fd, 1);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  port = ntohs(a.sin_port);
  return fd;
}
std::string read_until(int fd, const std::string& end) {
  std::string s;
  char c;
  while (s.size() < end.size() || s.compare(s.size() - end.size(), end.size(), end) != 0) {
    if (::recv(fd, &c, 1, 0) != 1) break;
    s.push_back(c);
  }
  return s;
}

TEST(SocketcandTransport, HandshakeAndFramesAgainstAScriptedServer) {
  std::uint16_t port = 0;
  const int lfd = listen_any(port);
  std::string got_open, got_raw, got_send;
  int nodelay = -1;
  std::thread server([&] {
    const int c = ::accept(lfd, nullptr, nullptr);
    ::send(c, "< hi >", 6, 0);
    got_open = read_until(c, ">");
    ::send(c, "< ok >", 6, 0);
    got_raw = read_until(c, ">");
    // "< ok >" and the first frames in one segment, as a real server may do.
    const std::string burst = "< ok >< frame 181 1.000000 3702E8030000F401 >< frame 701 1.000100 05 >";
    ::send(c, burst.data(), burst.size(), 0);
    got_send = read_until(c, ">");
    ::send(c, "< frame 0", 9, 0);  // a message split across segments
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::send(c, "80 2.0  >", 9, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::close(c);
  });
  auto t = SocketcandTransport::connect("127.0.0.1", port, "can0");
  socklen_t len = sizeof nodelay;
  ::getsockopt(t->fd(), IPPROTO_TCP, TCP_NODELAY, &nodelay, &len);
  EXPECT_EQ(nodelay, 1);
  Frame f;
  ASSERT_TRUE(t->wait_readable(1000));
  TimeUs ts = 0;
  ASSERT_TRUE(t->receive(f, &ts));
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.len, 8);
  EXPECT_EQ(get_u16(&f.data[0]), 0x0237);
  EXPECT_EQ(ts, 1'000'000);
  ASSERT_TRUE(t->receive(f, nullptr));
  EXPECT_EQ(f.id, 0x701u);
  EXPECT_EQ(f.data[0], 5);
  Frame s = make_frame(0x000, 2);
  s.data[0] = 0x01;
  ASSERT_EQ(t->send(s), TxStatus::kOk);
  bool got = false;
  for (int k = 0; k < 100 && !got; ++k) {
    t->wait_readable(10);
    got = t->receive(f, nullptr);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(f.id, 0x080u);
  EXPECT_EQ(f.len, 0);
  server.join();
  ::close(lfd);
  EXPECT_EQ(got_open, "< open can0 >");
  EXPECT_EQ(got_raw, "< rawmode >");
  EXPECT_EQ(got_send, "< send 000 2 01 00 >");
  for (int k = 0; k < 50 && !t->closed(); ++k) {
    t->wait_readable(10);
    t->receive(f, nullptr);
  }
  EXPECT_TRUE(t->closed());
  EXPECT_EQ(t->send(s), TxStatus::kClosed);
}

TEST(SocketcandTransport, ConnectFailsClearly) {
  std::uint16_t port = 0;
  const int lfd = listen_any(port);
  ::close(lfd);  // nothing listens there now
  try {
    SocketcandTransport::connect("127.0.0.1", port, "can0", 200);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(port)), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_transport("tcp://x"), TransportError);
  EXPECT_THROW(open_transport("socketcand://127.0.0.1"), TransportError);
}

TEST(SocketcandServer, ClientServerRoundTripAndHubForwarding) {
  SocketcandServer server("127.0.0.1", 0);
  std::unique_ptr<SocketcandTransport> a, b;
  std::thread connector([&] {
    a = SocketcandTransport::connect("127.0.0.1", server.port());
    b = SocketcandTransport::connect("127.0.0.1", server.port());
  });
  for (int k = 0; k < 200 && server.raw_clients() < 2; ++k) server.service(10);
  connector.join();
  ASSERT_EQ(server.raw_clients(), 2u);
  Frame f = make_frame(0x201, 4);
  f.data = {1, 2, 3, 4};
  ASSERT_EQ(a->send(f), TxStatus::kOk);
  Frame got;
  bool ok = false;
  for (int k = 0; k < 100 && !ok; ++k) {
    server.service(10);
    ok = server.receive(got, nullptr);
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(got.id, 0x201u);
  EXPECT_EQ(got.data[3], 4);
  ok = false;
  for (int k = 0; k < 100 && !ok; ++k) {  // forwarded to the other client
    b->wait_readable(10);
    ok = b->receive(got, nullptr);
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(got.id, 0x201u);
  ASSERT_EQ(server.send(make_frame(0x181, 8)), TxStatus::kOk);
  ok = false;
  for (int k = 0; k < 100 && !ok; ++k) {
    a->wait_readable(10);
    ok = a->receive(got, nullptr);
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(got.id, 0x181u);  // the first frame `a` gets: its own 0x201 did not come back

  // A second SYNC producer: b's SYNC reaches a, and nobody hears its own
  // frames (what the master's foreign-SYNC check relies on, master.hpp).
  for (int k = 0; k < 5; ++k) {  // b has the server's 0x181 queued: take it first
    b->wait_readable(5);
    while (b->receive(got, nullptr)) {}
  }
  ASSERT_EQ(b->send(make_frame(0x080, 0)), TxStatus::kOk);
  ok = false;
  for (int k = 0; k < 100 && !ok; ++k) {
    server.service(10);
    a->wait_readable(1);
    ok = a->receive(got, nullptr);
  }
  ASSERT_TRUE(ok);
  EXPECT_EQ(got.id, 0x080u);
  for (int k = 0; k < 5; ++k) server.service(2);
  EXPECT_FALSE(b->receive(got, nullptr)) << "echoed own frame 0x" << std::hex << got.id;
  while (server.receive(got, nullptr)) {}

  // Frame path of the client: no allocation.
  pkm::test::AllocationCounter counter;
  int received = 0;
  for (int k = 0; k < 500; ++k) {
    EXPECT_EQ(a->send(f), TxStatus::kOk);
    server.service(0);
    while (server.receive(got, nullptr)) {}
    EXPECT_EQ(server.send(got), TxStatus::kOk);
    while (a->receive(got, nullptr)) ++received;
    while (b->receive(got, nullptr)) {}
  }
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_GT(received, 0);
}

}  // namespace
}  // namespace pkm::can
