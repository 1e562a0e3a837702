#pragma once
/// \file socketcan_transport.hpp
/// Linux SocketCAN raw socket (AF_CAN, SOCK_RAW, CAN_RAW): receive filters
/// for the CANopen COB-IDs of the configured nodes, error frames
/// (CAN_RAW_ERR_FILTER = all classes), kernel receive timestamps
/// (SO_TIMESTAMPNS ancillary data), non-blocking send/receive (MSG_DONTWAIT;
/// EAGAIN/ENOBUFS → kWouldBlock, counted, frame dropped) and poll() for
/// waiting. A bus-off error frame sets bus_state() to kBusOff until a
/// CAN_ERR_RESTARTED frame.
///
/// open() throws TransportError with the interface and the OS reason (on a
/// kernel without CAN: EAFNOSUPPORT). The adopting constructor takes any
/// datagram fd carrying struct can_frame (tests use a socketpair).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "pkm/can/transport.hpp"
#include "pkm/can/transport_error.hpp"

namespace pkm::can {

class SocketCanTransport final : public Transport {
 public:
  /// Opens and binds a raw CAN socket on `interface` (e.g. "can0"), with
  /// receive filters accepting the function codes of `node_ids` (NMT-less
  /// set: SYNC/EMCY 0x080+id, TPDO1..4, SDO response, heartbeat). An empty
  /// node list accepts everything. Throws TransportError.
  static std::unique_ptr<SocketCanTransport> open(const std::string& interface,
                                                  const std::uint8_t* node_ids = nullptr,
                                                  std::size_t node_count = 0);

  /// Adopts `fd` (closed by the destructor when `owns`).
  SocketCanTransport(int fd, bool owns, std::string name = "fd");
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  TxStatus send(const Frame& frame) noexcept override;
  /// `timestamp_us`: kernel receive time (CLOCK_REALTIME µs) when available, else -1.
  bool receive(Frame& frame, TimeUs* timestamp_us) noexcept override;
  BusState bus_state() const noexcept override { return state_; }

  /// poll() for readability; true when a frame is waiting. Never call in the cycle.
  bool wait_readable(int timeout_ms) noexcept override;

  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  std::uint64_t tx_dropped() const { return tx_dropped_; }
  std::uint64_t error_frames() const { return error_frames_; }
  int last_errno() const { return last_errno_; }

 private:
  int fd_{-1};
  bool owns_{false};
  std::string name_;
  BusState state_{BusState::kErrorActive};
  std::uint64_t tx_dropped_{0}, error_frames_{0};
  int last_errno_{0};
};

}  // namespace pkm::can
