#pragma once
/// \file socketcand_transport.hpp
/// A CAN bus reached through a socketcand server over TCP, raw mode
/// (socketcand_codec.hpp): the master can drive a remote bus (socketcand on
/// a board next to the drives) and, in tests, a third-party CANopen stack
/// behind a TCP hub. TCP_NODELAY (and TCP_QUICKACK after each read) on the
/// socket: without it Nagle + delayed ACK stall frames by ~40 ms.
///
/// connect() does the blocking handshake ("< hi >", "< open CH >" → "< ok >",
/// "< rawmode >" → "< ok >") and throws TransportError; afterwards
/// send/receive are non-blocking and allocation-free (fixed buffers; a
/// partial TCP write is kept and flushed first on the next call).

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "pkm/can/transport.hpp"
#include "pkm/can/transport_error.hpp"

namespace pkm::can {

class SocketcandTransport final : public Transport {
 public:
  /// Connects to host:port (IPv4 literal or name), opens `channel`. Throws TransportError.
  static std::unique_ptr<SocketcandTransport> connect(const std::string& host, std::uint16_t port,
                                                      const std::string& channel = "can0",
                                                      int timeout_ms = 2000);
  /// Adopts a connected stream socket that is already in raw mode (tests).
  explicit SocketcandTransport(int fd, std::string name = "fd");
  ~SocketcandTransport() override;
  SocketcandTransport(const SocketcandTransport&) = delete;
  SocketcandTransport& operator=(const SocketcandTransport&) = delete;

  TxStatus send(const Frame& frame) noexcept override;
  /// `timestamp_us`: the server's stamp (its clock), -1 if none.
  bool receive(Frame& frame, TimeUs* timestamp_us) noexcept override;
  BusState bus_state() const noexcept override { return state_; }
  /// poll() until readable or `timeout_ms`; not for the cycle.
  bool wait_readable(int timeout_ms) noexcept override;

  bool closed() const { return closed_; }
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t tx_dropped() const { return tx_dropped_; }
  int fd() const { return fd_; }

 private:
  bool fill() noexcept;
  bool flush() noexcept;

  int fd_{-1};
  std::string name_;
  BusState state_{BusState::kErrorActive};
  bool closed_{false};
  std::array<char, 8192> rx_{};
  std::size_t rx_begin_{0}, rx_end_{0};
  std::array<char, 16384> tx_{};
  std::size_t tx_size_{0};
  std::uint64_t malformed_{0}, tx_dropped_{0};
};

/// "socketcan://can0" → SocketCAN, "socketcand://host:port[/channel]" →
/// socketcand. Throws TransportError naming the URL and what is wrong.
std::unique_ptr<Transport> open_transport(const std::string& url);

}  // namespace pkm::can
