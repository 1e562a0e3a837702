#pragma once
/// \file frame.hpp
/// A classic CAN 2.0 frame (11- or 29-bit identifier, up to 8 data bytes) as
/// the CANopen core sees it, the little-endian byte helpers CANopen uses
/// (CiA 301 §7.1: all numeric values are little-endian), and the error-frame
/// classes a transport maps bus errors onto. Plain data; no OS calls.
///
/// Error frames carry kError in `flags`; their `id` holds the error classes,
/// numerically the same as Linux's CAN_ERR_* (linux/can/error.h), so
/// SocketCanTransport passes them through and other transports synthesise them.

#include <array>
#include <cstdint>
#include <cstring>

namespace pkm::can {

/// Microseconds on the caller's monotonic clock (firmware and tests bring their own).
using TimeUs = std::int64_t;

struct Frame {
  static constexpr std::uint8_t kExtended = 0x01;  ///< 29-bit identifier
  static constexpr std::uint8_t kRtr = 0x02;       ///< remote transmission request
  static constexpr std::uint8_t kError = 0x04;     ///< error frame: id = error classes below

  std::uint32_t id{0};  ///< CAN identifier (COB-ID), without flag bits
  std::uint8_t len{0};  ///< data length 0..8
  std::uint8_t flags{0};
  std::array<std::uint8_t, 8> data{};

  bool is_error() const { return (flags & kError) != 0; }
  bool is_extended() const { return (flags & kExtended) != 0; }
  bool is_rtr() const { return (flags & kRtr) != 0; }
};

/// Error classes of an error frame (values of linux/can/error.h CAN_ERR_*).
namespace error_class {
inline constexpr std::uint32_t kTxTimeout = 0x001;
inline constexpr std::uint32_t kLostArbitration = 0x002;
inline constexpr std::uint32_t kController = 0x004;  ///< data[1]: kCtrl* below
inline constexpr std::uint32_t kProtocol = 0x008;
inline constexpr std::uint32_t kTransceiver = 0x010;
inline constexpr std::uint32_t kNoAck = 0x020;
inline constexpr std::uint32_t kBusOff = 0x040;
inline constexpr std::uint32_t kBusError = 0x080;
inline constexpr std::uint32_t kRestarted = 0x100;
/// data[1] bits of a kController error (CAN_ERR_CRTL_*).
inline constexpr std::uint8_t kCtrlRxOverflow = 0x01;
inline constexpr std::uint8_t kCtrlTxOverflow = 0x02;
inline constexpr std::uint8_t kCtrlRxWarning = 0x04;
inline constexpr std::uint8_t kCtrlTxWarning = 0x08;
inline constexpr std::uint8_t kCtrlRxPassive = 0x10;
inline constexpr std::uint8_t kCtrlTxPassive = 0x20;
}  // namespace error_class

/// Controller state as a transport reports it (linux/can/netlink.h can_state).
enum class BusState : std::uint8_t { kErrorActive, kErrorWarning, kErrorPassive, kBusOff };

/// Little-endian field access (CiA 301 §7.1.2). `offset + N ≤ 8` is the caller's duty.
inline std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

/// A frame with `len` bytes of `bytes`.
inline Frame make_frame(std::uint32_t id, std::uint8_t len, const std::uint8_t* bytes = nullptr) {
  Frame f;
  f.id = id;
  f.len = len > 8 ? 8 : len;
  if (bytes != nullptr) std::memcpy(f.data.data(), bytes, f.len);
  return f;
}

/// An error frame of the given classes (data[1] = controller detail).
inline Frame make_error_frame(std::uint32_t classes, std::uint8_t controller_detail = 0) {
  Frame f;
  f.id = classes;
  f.len = 8;
  f.flags = Frame::kError;
  f.data[1] = controller_detail;
  return f;
}

}  // namespace pkm::can
