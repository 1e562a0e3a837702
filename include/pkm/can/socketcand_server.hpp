#pragma once
/// \file socketcand_server.hpp
/// The server side of the socketcand raw-mode protocol on a TCP port, as a
/// Transport for the code behind it (the drive simulator): frames sent by any
/// client come out of receive(); send() goes to every client in raw mode.
/// Frames from one client are also forwarded to the others (a hub), so a bus
/// monitor can listen. TCP_NODELAY on every accepted socket.
///
/// Construction (bind/listen) throws TransportError; service(timeout_ms)
/// accepts, handshakes and reads; it may block up to `timeout_ms` in poll().

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pkm/can/transport.hpp"
#include "pkm/can/transport_error.hpp"

namespace pkm::can {

class SocketcandServer final : public Transport {
 public:
  static constexpr std::size_t kMaxClients = 8;

  /// Listens on host:port (port 0: any free port, see port()). Throws TransportError.
  SocketcandServer(const std::string& host, std::uint16_t port, std::string channel = "can0");
  ~SocketcandServer() override;
  SocketcandServer(const SocketcandServer&) = delete;
  SocketcandServer& operator=(const SocketcandServer&) = delete;

  /// Accept/handshake/read for up to `timeout_ms`; returns the frames queued.
  std::size_t service(int timeout_ms) noexcept;

  TxStatus send(const Frame& frame) noexcept override;
  bool receive(Frame& frame, TimeUs* timestamp_us) noexcept override;
  BusState bus_state() const noexcept override { return BusState::kErrorActive; }

  std::uint16_t port() const { return port_; }
  std::size_t clients() const;
  std::size_t raw_clients() const;

 private:
  struct Client {
    int fd{-1};
    bool raw{false};
    std::array<char, 8192> rx{};
    std::size_t rx_size{0};
  };
  void handle(Client& c, std::string_view inner) noexcept;
  void write_all(Client& c, const char* data, std::size_t n) noexcept;
  void drop(Client& c) noexcept;

  int listen_fd_{-1};
  std::uint16_t port_{0};
  std::string channel_;
  std::array<Client, kMaxClients> clients_{};
  std::array<Frame, 1024> queue_{};
  std::size_t q_head_{0}, q_count_{0};
  std::int64_t t0_ns_{0};
};

}  // namespace pkm::can
