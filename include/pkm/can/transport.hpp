#pragma once
/// \file transport.hpp
/// The interface between the CANopen core and a CAN link. The core never
/// knows which link it talks to (SocketCAN, socketcand over TCP, the
/// in-process loopback). send and receive are non-blocking, never allocate and
/// never throw; opening a transport (its constructor) may do all three.
/// wait_readable blocks for a bounded time (set-up, and the lock-step wait
/// for the drives' answer to a SYNC; never in a real-time cycle).

#include <cstdint>
#include <string_view>

#include "pkm/can/frame.hpp"

namespace pkm::can {

enum class [[nodiscard]] TxStatus : std::uint8_t {
  kOk = 0,
  kWouldBlock,  ///< TX queue full (EAGAIN/ENOBUFS): frame dropped, counted
  kBusOff,      ///< the controller is bus-off: frame dropped
  kClosed,      ///< the link is gone (socket closed, peer hung up)
  kError,       ///< another OS error (errno kept by the transport)
};

constexpr std::string_view to_string(TxStatus s) {
  switch (s) {
    case TxStatus::kOk: return "ok";
    case TxStatus::kWouldBlock: return "tx queue full (frame dropped)";
    case TxStatus::kBusOff: return "bus-off";
    case TxStatus::kClosed: return "link closed";
    case TxStatus::kError: return "transport error";
  }
  return "unknown";
}

/// Where the core puts the frames it sends.
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual TxStatus send(const Frame& frame) noexcept = 0;
};

class Transport : public FrameSink {
 public:
  /// Takes one received frame if there is one; `timestamp_us` (may be null)
  /// gets the receive time when the link knows it (kernel or peer stamp),
  /// else -1. Error frames come through here too (Frame::kError).
  virtual bool receive(Frame& frame, TimeUs* timestamp_us) noexcept = 0;
  /// The controller state as far as the link knows it.
  virtual BusState bus_state() const noexcept = 0;
  /// Blocks until a frame may be received or `timeout_ms` has passed (poll()
  /// on an OS link); true when something is waiting. A link that cannot
  /// block returns at once (this default: false, the caller polls again).
  virtual bool wait_readable(int timeout_ms) noexcept {
    (void)timeout_ms;
    return false;
  }
};

}  // namespace pkm::can
