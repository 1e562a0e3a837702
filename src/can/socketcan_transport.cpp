/// \file socketcan_transport.cpp
/// SocketCAN raw socket (linux/can.h, linux/can/raw.h, linux/can/error.h).

#include "pkm/can/socketcan_transport.hpp"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <vector>

namespace pkm::can {

static_assert(error_class::kBusOff == CAN_ERR_BUSOFF && error_class::kController == CAN_ERR_CRTL &&
                  error_class::kRestarted == CAN_ERR_RESTARTED && error_class::kNoAck == CAN_ERR_ACK,
              "frame.hpp error classes must equal linux/can/error.h");
static_assert(error_class::kCtrlRxPassive == CAN_ERR_CRTL_RX_PASSIVE &&
                  error_class::kCtrlTxPassive == CAN_ERR_CRTL_TX_PASSIVE &&
                  error_class::kCtrlRxWarning == CAN_ERR_CRTL_RX_WARNING &&
                  error_class::kCtrlTxWarning == CAN_ERR_CRTL_TX_WARNING,
              "frame.hpp controller details must equal linux/can/error.h");

namespace {
std::string os_error(const std::string& what, int err) {
  std::string s = what + ": " + std::strerror(err);
  if (err == EAFNOSUPPORT) s += " (this kernel has no CAN support: load can/can-raw, or use socketcand://)";
  if (err == ENODEV) s += " (no such CAN interface: check `ip link`)";
  return s;
}
}  // namespace

std::unique_ptr<SocketCanTransport> SocketCanTransport::open(const std::string& interface,
                                                             const std::uint8_t* node_ids,
                                                             std::size_t node_count) {
  const std::string label = "SocketCAN " + interface;
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw TransportError(label + ": interface name must be 1.." + std::to_string(IFNAMSIZ - 1) + " characters");
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) throw TransportError(os_error(label + ": socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno));
  auto transport = std::make_unique<SocketCanTransport>(fd, true, interface);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) throw TransportError(os_error(label + ": ioctl(SIOCGIFINDEX)", errno));
  // Receive filters: per node, the function codes a master consumes.
  if (node_count > 0) {
    std::vector<can_filter> filters;
    filters.push_back({0x080, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});  // SYNC (other producers)
    for (std::size_t i = 0; i < node_count; ++i) {
      for (canid_t base : {0x080u, 0x180u, 0x280u, 0x380u, 0x480u, 0x580u, 0x700u})
        filters.push_back({base + node_ids[i], CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                     static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0)
      throw TransportError(os_error(label + ": setsockopt(CAN_RAW_FILTER)", errno));
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0)
    throw TransportError(os_error(label + ": setsockopt(CAN_RAW_ERR_FILTER)", errno));
  const int one = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) < 0)
    throw TransportError(os_error(label + ": setsockopt(SO_TIMESTAMPNS)", errno));
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0)
    throw TransportError(os_error(label + ": bind", errno));
  return transport;
}

SocketCanTransport::SocketCanTransport(int fd, bool owns, std::string name)
    : fd_(fd), owns_(owns), name_(std::move(name)) {
  const int flags = ::fcntl(fd_, F_GETFL, 0);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
}

SocketCanTransport::~SocketCanTransport() {
  if (owns_ && fd_ >= 0) ::close(fd_);
}

TxStatus SocketCanTransport::send(const Frame& frame) noexcept {
  if (state_ == BusState::kBusOff) {
    ++tx_dropped_;
    return TxStatus::kBusOff;
  }
  can_frame cf{};
  cf.can_id = frame.is_extended() ? (frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG : (frame.id & CAN_SFF_MASK);
  if (frame.is_rtr()) cf.can_id |= CAN_RTR_FLAG;
  cf.len = frame.len;
  std::memcpy(cf.data, frame.data.data(), 8);
  const ssize_t n = ::send(fd_, &cf, sizeof cf, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof cf)) return TxStatus::kOk;
  last_errno_ = n < 0 ? errno : EMSGSIZE;
  ++tx_dropped_;
  if (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK || last_errno_ == ENOBUFS) return TxStatus::kWouldBlock;
  if (last_errno_ == EPIPE || last_errno_ == ECONNRESET || last_errno_ == ENOTCONN) return TxStatus::kClosed;
  return TxStatus::kError;
}

bool SocketCanTransport::receive(Frame& frame, TimeUs* timestamp_us) noexcept {
  can_frame cf{};
  iovec iov{&cf, sizeof cf};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno != EAGAIN && errno != EWOULDBLOCK) last_errno_ = errno;
    return false;
  }
  if (n != static_cast<ssize_t>(sizeof cf)) return false;  // not a classic frame (e.g. CAN FD): ignore
  TimeUs stamp = -1;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      stamp = TimeUs(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
    }
  }
  if (timestamp_us != nullptr) *timestamp_us = stamp;
  frame = Frame{};
  frame.len = cf.len > 8 ? 8 : cf.len;
  std::memcpy(frame.data.data(), cf.data, 8);
  if (cf.can_id & CAN_ERR_FLAG) {
    frame.flags = Frame::kError;
    frame.id = cf.can_id & CAN_ERR_MASK;
    ++error_frames_;
    if (frame.id & CAN_ERR_BUSOFF) {
      state_ = BusState::kBusOff;
    } else if (frame.id & CAN_ERR_RESTARTED) {
      state_ = BusState::kErrorActive;
    } else if (frame.id & CAN_ERR_CRTL) {
      const std::uint8_t d = cf.data[1];
      if (d & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) state_ = BusState::kErrorPassive;
      else if (d & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) state_ = BusState::kErrorWarning;
#ifdef CAN_ERR_CRTL_ACTIVE
      else if (d & CAN_ERR_CRTL_ACTIVE) state_ = BusState::kErrorActive;
#endif
    }
    return true;
  }
  if (cf.can_id & CAN_EFF_FLAG) {
    frame.flags |= Frame::kExtended;
    frame.id = cf.can_id & CAN_EFF_MASK;
  } else {
    frame.id = cf.can_id & CAN_SFF_MASK;
  }
  if (cf.can_id & CAN_RTR_FLAG) frame.flags |= Frame::kRtr;
  return true;
}

bool SocketCanTransport::wait_readable(int timeout_ms) noexcept {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN);
}

}  // namespace pkm::can
