/// \file socketcand.cpp
/// socketcand raw mode over TCP: the client transport, the server, and
/// open_transport(url).

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>

#include "pkm/can/socketcan_transport.hpp"
#include "pkm/can/socketcand_codec.hpp"
#include "pkm/can/socketcand_server.hpp"
#include "pkm/can/socketcand_transport.hpp"
#include "pkm/core/message_format.hpp"

namespace pkm::can {

namespace {

void set_nodelay(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}
void set_quickack(int fd) {
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_QUICKACK, &one, sizeof one);
}
void set_nonblocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}
std::string errno_text(int err) { return std::strerror(err); }

/// Reads one "< … >" message in blocking mode with a deadline (handshake only).
std::string read_message(int fd, const std::string& label, int timeout_ms) {
  std::string buf;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    const auto open = buf.find('<');
    const auto close = buf.find('>', open == std::string::npos ? 0 : open);
    if (open != std::string::npos && close != std::string::npos) return buf.substr(open, close - open + 1);
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      throw TransportError(label + ": no answer within " + std::to_string(timeout_ms) + " ms (got '" + printable(buf) +
                           "')");
    }
    // A handshake message is a few dozen bytes: a server that sends more
    // without a '>' is not a socketcand (the buffer stays bounded).
    if (buf.size() > 4096) throw TransportError(label + ": not a socketcand handshake (4 KiB without '< … >')");
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    // One byte at a time: the server may send frames right after "< ok >".
    char c;
    const ssize_t n = ::recv(fd, &c, 1, 0);
    if (n == 0) throw TransportError(label + ": server closed the connection during the handshake");
    if (n < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      throw TransportError(label + ": recv: " + errno_text(errno));
    }
    buf.push_back(c);
  }
}
void expect(int fd, const std::string& label, const std::string& want, int timeout_ms) {
  const std::string got = read_message(fd, label, timeout_ms);
  if (got != want) throw TransportError(label + ": expected '" + want + "', server said '" + printable(got) + "'");
}
void send_text(int fd, const std::string& label, const std::string& text) {
  if (::send(fd, text.data(), text.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(text.size()))
    throw TransportError(label + ": send '" + text + "': " + errno_text(errno));
}

}  // namespace

// --- client -------------------------------------------------------------------

std::unique_ptr<SocketcandTransport> SocketcandTransport::connect(const std::string& host, std::uint16_t port,
                                                                  const std::string& channel, int timeout_ms) {
  const std::string label = "socketcand " + host + ":" + std::to_string(port) + "/" + channel;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res); rc != 0)
    throw TransportError(label + ": cannot resolve host: " + gai_strerror(rc));
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    ::freeaddrinfo(res);
    throw TransportError(label + ": socket: " + errno_text(errno));
  }
  auto transport = std::make_unique<SocketcandTransport>(fd, label);
  // Non-blocking connect, completion awaited with poll (bounded by timeout_ms).
  int rc = ::connect(fd, res->ai_addr, res->ai_addrlen);
  int err = errno;
  ::freeaddrinfo(res);
  if (rc < 0 && err == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) throw TransportError(label + ": connect: timed out");
    socklen_t len = sizeof err;
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    rc = err == 0 ? 0 : -1;
  }
  if (rc < 0) throw TransportError(label + ": connect: " + errno_text(err));
  set_nodelay(fd);
  // The constructor made it non-blocking; the handshake polls.
  expect(fd, label, "< hi >", timeout_ms);
  send_text(fd, label, "< open " + channel + " >");
  expect(fd, label, "< ok >", timeout_ms);
  send_text(fd, label, "< rawmode >");
  expect(fd, label, "< ok >", timeout_ms);
  return transport;
}

SocketcandTransport::SocketcandTransport(int fd, std::string name) : fd_(fd), name_(std::move(name)) {
  set_nonblocking(fd_);
  set_nodelay(fd_);
}

SocketcandTransport::~SocketcandTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketcandTransport::flush() noexcept {
  while (tx_size_ > 0) {
    const ssize_t n = ::send(fd_, tx_.data(), tx_size_, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) return false;
      closed_ = true;
      return false;
    }
    std::memmove(tx_.data(), tx_.data() + n, tx_size_ - static_cast<std::size_t>(n));
    tx_size_ -= static_cast<std::size_t>(n);
  }
  return true;
}

TxStatus SocketcandTransport::send(const Frame& frame) noexcept {
  if (closed_) return TxStatus::kClosed;
  if (frame.is_error()) return TxStatus::kError;
  if (!flush() && tx_size_ + socketcand::kMaxMessage > tx_.size()) {
    ++tx_dropped_;
    return closed_ ? TxStatus::kClosed : TxStatus::kWouldBlock;
  }
  char msg[socketcand::kMaxMessage];
  const std::size_t len = socketcand::format_send(frame, msg);
  if (tx_size_ == 0) {
    const ssize_t n = ::send(fd_, msg, len, MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n == static_cast<ssize_t>(len)) return TxStatus::kOk;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      closed_ = true;
      return TxStatus::kClosed;
    }
    const std::size_t sent = n > 0 ? static_cast<std::size_t>(n) : 0;
    std::memcpy(tx_.data(), msg + sent, len - sent);  // keep the rest, in order
    tx_size_ = len - sent;
    return TxStatus::kOk;
  }
  if (tx_size_ + len > tx_.size()) {
    ++tx_dropped_;
    return TxStatus::kWouldBlock;
  }
  std::memcpy(tx_.data() + tx_size_, msg, len);
  tx_size_ += len;
  return TxStatus::kOk;
}

bool SocketcandTransport::fill() noexcept {
  if (rx_begin_ > 0) {
    std::memmove(rx_.data(), rx_.data() + rx_begin_, rx_end_ - rx_begin_);
    rx_end_ -= rx_begin_;
    rx_begin_ = 0;
  }
  if (rx_end_ == rx_.size()) {  // a message longer than the buffer: garbage, drop it
    rx_end_ = 0;
    ++malformed_;
  }
  const ssize_t n = ::recv(fd_, rx_.data() + rx_end_, rx_.size() - rx_end_, MSG_DONTWAIT);
  if (n == 0) {
    closed_ = true;
    return false;
  }
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) closed_ = true;
    return false;
  }
  set_quickack(fd_);
  rx_end_ += static_cast<std::size_t>(n);
  return true;
}

bool SocketcandTransport::receive(Frame& frame, TimeUs* timestamp_us) noexcept {
  if (tx_size_ > 0) flush();
  for (int attempt = 0; attempt < 2; ++attempt) {
    std::string_view inner;
    const char* begin = rx_.data() + rx_begin_;
    const char* end = rx_.data() + rx_end_;
    while (const char* after = socketcand::next_message(begin, end, inner)) {
      rx_begin_ = static_cast<std::size_t>(after - rx_.data());
      begin = after;
      const socketcand::Message m = socketcand::parse(inner);
      if (m.kind == socketcand::Kind::kFrame || m.kind == socketcand::Kind::kError) {
        frame = m.frame;
        if (m.kind == socketcand::Kind::kError && (frame.id & error_class::kBusOff)) state_ = BusState::kBusOff;
        if (timestamp_us != nullptr) *timestamp_us = m.t_us;
        return true;
      }
      if (m.kind == socketcand::Kind::kMalformed) ++malformed_;
    }
    if (attempt == 0 && !fill()) return false;
  }
  return false;
}

bool SocketcandTransport::wait_readable(int timeout_ms) noexcept {
  std::string_view inner;
  if (socketcand::next_message(rx_.data() + rx_begin_, rx_.data() + rx_end_, inner) != nullptr) return true;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

// --- server -------------------------------------------------------------------

SocketcandServer::SocketcandServer(const std::string& host, std::uint16_t port, std::string channel)
    : channel_(std::move(channel)) {
  const std::string label = "socketcand server " + host + ":" + std::to_string(port);
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listen_fd_ < 0) throw TransportError(label + ": socket: " + errno_text(errno));
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  if (::inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) {
    ::close(listen_fd_);
    throw TransportError(label + ": host must be an IPv4 address (e.g. 127.0.0.1)");
  }
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0 || ::listen(listen_fd_, 8) < 0) {
    const int err = errno;
    ::close(listen_fd_);
    throw TransportError(label + ": bind/listen: " + errno_text(err));
  }
  socklen_t len = sizeof addr;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  timespec ts;
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  t0_ns_ = std::int64_t(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

SocketcandServer::~SocketcandServer() {
  for (Client& c : clients_)
    if (c.fd >= 0) ::close(c.fd);
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

std::size_t SocketcandServer::clients() const {
  std::size_t n = 0;
  for (const Client& c : clients_) n += c.fd >= 0;
  return n;
}
std::size_t SocketcandServer::raw_clients() const {
  std::size_t n = 0;
  for (const Client& c : clients_) n += c.fd >= 0 && c.raw;
  return n;
}

void SocketcandServer::drop(Client& c) noexcept {
  ::close(c.fd);
  c.fd = -1;
  c.raw = false;
  c.rx_size = 0;
}

void SocketcandServer::write_all(Client& c, const char* data, std::size_t n) noexcept {
  std::size_t off = 0;
  int spins = 0;
  while (off < n && c.fd >= 0) {
    const ssize_t k = ::send(c.fd, data + off, n - off, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (k > 0) {
      off += static_cast<std::size_t>(k);
    } else if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK) && ++spins < 1000) {
      pollfd p{c.fd, POLLOUT, 0};
      ::poll(&p, 1, 1);
    } else {
      drop(c);
    }
  }
}

void SocketcandServer::handle(Client& c, std::string_view inner) noexcept {
  const socketcand::Message m = socketcand::parse(inner);
  switch (m.kind) {
    case socketcand::Kind::kOpen: write_all(c, "< ok >", 6); break;
    case socketcand::Kind::kRawMode:
      c.raw = true;
      write_all(c, "< ok >", 6);
      break;
    case socketcand::Kind::kSend: {
      if (q_count_ < queue_.size()) {
        queue_[(q_head_ + q_count_) % queue_.size()] = m.frame;
        ++q_count_;
      }
      // Hub: the other raw clients see it too.
      timespec ts;
      ::clock_gettime(CLOCK_REALTIME, &ts);
      char msg[socketcand::kMaxMessage];
      const std::size_t len = socketcand::format_frame(m.frame, TimeUs(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000, msg);
      for (Client& other : clients_)
        if (&other != &c && other.fd >= 0 && other.raw) write_all(other, msg, len);
      break;
    }
    default: break;
  }
}

std::size_t SocketcandServer::service(int timeout_ms) noexcept {
  std::array<pollfd, kMaxClients + 1> fds{};
  std::size_t n = 0;
  fds[n++] = pollfd{listen_fd_, POLLIN, 0};
  for (const Client& c : clients_)
    if (c.fd >= 0) fds[n++] = pollfd{c.fd, POLLIN, 0};
  if (::poll(fds.data(), n, timeout_ms) <= 0) return q_count_;
  if (fds[0].revents & POLLIN) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      Client* slot = nullptr;
      for (Client& c : clients_)
        if (c.fd < 0) {
          slot = &c;
          break;
        }
      if (slot == nullptr) {
        ::close(fd);
      } else {
        set_nodelay(fd);
        slot->fd = fd;
        slot->raw = false;
        slot->rx_size = 0;
        write_all(*slot, "< hi >", 6);
      }
    }
  }
  for (Client& c : clients_) {
    if (c.fd < 0) continue;
    for (;;) {
      if (c.rx_size == c.rx.size()) c.rx_size = 0;  // overlong garbage
      const ssize_t k = ::recv(c.fd, c.rx.data() + c.rx_size, c.rx.size() - c.rx_size, MSG_DONTWAIT);
      if (k == 0 || (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
        drop(c);
        break;
      }
      if (k < 0) break;
      set_quickack(c.fd);
      c.rx_size += static_cast<std::size_t>(k);
      const char* begin = c.rx.data();
      const char* end = c.rx.data() + c.rx_size;
      std::string_view inner;
      while (const char* after = socketcand::next_message(begin, end, inner)) {
        handle(c, inner);
        begin = after;
        if (c.fd < 0) break;
      }
      if (c.fd < 0) break;
      const std::size_t used = static_cast<std::size_t>(begin - c.rx.data());
      std::memmove(c.rx.data(), begin, c.rx_size - used);
      c.rx_size -= used;
    }
  }
  return q_count_;
}

TxStatus SocketcandServer::send(const Frame& frame) noexcept {
  timespec ts;
  ::clock_gettime(CLOCK_REALTIME, &ts);
  char msg[socketcand::kMaxMessage];
  const std::size_t len = frame.is_error()
                              ? 0
                              : socketcand::format_frame(frame, TimeUs(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000, msg);
  if (len == 0) return TxStatus::kError;
  for (Client& c : clients_)
    if (c.fd >= 0 && c.raw) write_all(c, msg, len);
  return TxStatus::kOk;
}

bool SocketcandServer::receive(Frame& frame, TimeUs* timestamp_us) noexcept {
  if (q_count_ == 0) return false;
  frame = queue_[q_head_];
  q_head_ = (q_head_ + 1) % queue_.size();
  --q_count_;
  if (timestamp_us != nullptr) *timestamp_us = -1;
  return true;
}

// --- URL ------------------------------------------------------------------------

std::unique_ptr<Transport> open_transport(const std::string& url) {
  const std::string sc = "socketcan://", scd = "socketcand://";
  if (url.rfind(sc, 0) == 0) return SocketCanTransport::open(url.substr(sc.size()));
  if (url.rfind(scd, 0) == 0) {
    std::string rest = url.substr(scd.size());
    std::string channel = "can0";
    if (const auto slash = rest.find('/'); slash != std::string::npos) {
      channel = rest.substr(slash + 1);
      rest = rest.substr(0, slash);
    }
    const auto colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      throw TransportError("CAN URL '" + url + "': expected socketcand://HOST:PORT[/CHANNEL]");
    const std::string host = rest.substr(0, colon);
    int port = 0;
    try {
      port = std::stoi(rest.substr(colon + 1));
    } catch (const std::exception&) {
      port = -1;
    }
    if (port <= 0 || port > 65535) throw TransportError("CAN URL '" + url + "': port must be 1..65535");
    return SocketcandTransport::connect(host, static_cast<std::uint16_t>(port), channel);
  }
  throw TransportError("CAN URL '" + url + "': scheme must be socketcan:// or socketcand://");
}

}  // namespace pkm::can
