#pragma once
/// \file sdo_client.hpp
/// CANopen SDO client (CiA 301 §7.2.4) for one server node: expedited and
/// segmented upload and download, abort codes, a response timeout. One
/// transfer at a time, non-blocking: start_*() sends the first request,
/// on_frame() consumes the server's answers and sends the next segment,
/// poll() turns a missing answer into an abort 0x05040000. The data buffers
/// belong to the caller and must outlive the transfer; nothing allocates.
///
/// Byte layout (command byte, index LE, subindex, 4 data bytes) as in python
/// canopen sdo/constants.py and CANopenNode 301/CO_SDOclient.c.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "pkm/can/frame.hpp"
#include "pkm/can/transport.hpp"

namespace pkm::can {

/// SDO abort codes used here (CiA 301 Table 22).
namespace sdo_abort {
inline constexpr std::uint32_t kToggleBit = 0x05030000;
inline constexpr std::uint32_t kTimeout = 0x05040000;
inline constexpr std::uint32_t kCommandSpecifier = 0x05040001;
inline constexpr std::uint32_t kOutOfMemory = 0x05040005;
inline constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kWriteOnly = 0x06010001;
inline constexpr std::uint32_t kReadOnly = 0x06010002;
inline constexpr std::uint32_t kNoObject = 0x06020000;
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kLengthTooHigh = 0x06070012;
inline constexpr std::uint32_t kLengthTooLow = 0x06070013;
inline constexpr std::uint32_t kNoSubindex = 0x06090011;
inline constexpr std::uint32_t kValueRange = 0x06090030;
inline constexpr std::uint32_t kGeneral = 0x08000000;
inline constexpr std::uint32_t kDeviceState = 0x08000022;
}  // namespace sdo_abort

constexpr std::string_view describe_sdo_abort(std::uint32_t code) {
  switch (code) {
    case sdo_abort::kToggleBit: return "toggle bit not alternated";
    case sdo_abort::kTimeout: return "SDO protocol timed out";
    case sdo_abort::kCommandSpecifier: return "command specifier not valid or unknown";
    case sdo_abort::kOutOfMemory: return "out of memory";
    case sdo_abort::kUnsupportedAccess: return "unsupported access to an object";
    case sdo_abort::kWriteOnly: return "attempt to read a write only object";
    case sdo_abort::kReadOnly: return "attempt to write a read only object";
    case sdo_abort::kNoObject: return "object does not exist in the object dictionary";
    case sdo_abort::kLengthMismatch: return "data type does not match, length of service parameter does not match";
    case sdo_abort::kLengthTooHigh: return "data type does not match, length too high";
    case sdo_abort::kLengthTooLow: return "data type does not match, length too low";
    case sdo_abort::kNoSubindex: return "sub-index does not exist";
    case sdo_abort::kValueRange: return "invalid value for parameter";
    case sdo_abort::kGeneral: return "general error";
    case sdo_abort::kDeviceState: return "data cannot be transferred because of the present device state";
    default: return "abort code not in the table";
  }
}

enum class [[nodiscard]] SdoStatus : std::uint8_t {
  kIdle,      ///< no transfer started
  kBusy,      ///< waiting for the server
  kDone,      ///< finished; for an upload, size() bytes are in the buffer
  kAborted,   ///< the server (or this client, on a protocol error/timeout) aborted: abort_code()
  kTxFailed,  ///< a request could not be sent (transport status kept)
};

class SdoClient {
 public:
  static constexpr std::uint32_t kRequestBase = 0x600;   ///< client → server, + node id
  static constexpr std::uint32_t kResponseBase = 0x580;  ///< server → client, + node id

  SdoClient() = default;
  SdoClient(std::uint8_t node_id, FrameSink* sink, TimeUs timeout_us)
      : node_id_(node_id), sink_(sink), timeout_us_(timeout_us) {}

  /// Read index:sub into `buffer` (capacity bytes). Returns false if busy.
  bool start_upload(std::uint16_t index, std::uint8_t sub, std::uint8_t* buffer,
                    std::size_t capacity, TimeUs now) {
    if (status_ == SdoStatus::kBusy) return false;
    begin(index, sub, now);
    upload_ = true;
    rx_ = buffer;
    capacity_ = capacity;
    Frame f = request();
    f.data[0] = 0x40;  // ccs = 2: initiate upload
    send(f);
    phase_ = Phase::kInitiate;
    return true;
  }

  /// Write `size` bytes to index:sub: expedited up to 4 bytes, else segmented.
  bool start_download(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                      std::size_t size, TimeUs now) {
    if (status_ == SdoStatus::kBusy) return false;
    begin(index, sub, now);
    upload_ = false;
    tx_ = data;
    size_ = size;
    Frame f = request();
    if (size <= 4) {
      // ccs = 1, n = 4 − size unused bytes, e = 1, s = 1 (0x2F/0x2B/0x27/0x23).
      f.data[0] = static_cast<std::uint8_t>(0x23 | ((4 - size) << 2));
      std::memcpy(&f.data[4], data, size);
    } else {
      f.data[0] = 0x21;  // ccs = 1, s = 1, size in bytes 4..7
      put_u32(&f.data[4], static_cast<std::uint32_t>(size));
    }
    send(f);
    phase_ = Phase::kInitiate;
    return true;
  }

  /// Expedited write of an integer of `bytes` bytes (1, 2 or 4), little-endian.
  bool start_write(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::size_t bytes,
                   TimeUs now) {
    put_u32(scratch_, value);
    return start_download(index, sub, scratch_, bytes, now);
  }
  /// Expedited/segmented read into the internal 8-byte scratch (value()).
  bool start_read(std::uint16_t index, std::uint8_t sub, TimeUs now) {
    std::memset(scratch_, 0, sizeof scratch_);
    return start_upload(index, sub, scratch_, sizeof scratch_, now);
  }
  /// The integer read by start_read (little-endian, zero-extended).
  std::uint32_t value() const { return get_u32(scratch_); }

  /// Feed every received frame; returns true if it was this client's response.
  bool on_frame(const Frame& f, TimeUs now) {
    if (f.is_error() || f.id != kResponseBase + node_id_ || f.len < 1) return false;
    if (status_ != SdoStatus::kBusy) return true;
    last_us_ = now;
    const std::uint8_t cmd = f.data[0];
    if (cmd == 0x80) {
      abort_code_ = f.len >= 8 ? get_u32(&f.data[4]) : sdo_abort::kGeneral;
      status_ = SdoStatus::kAborted;
      return true;
    }
    if (upload_) {
      handle_upload(f, cmd);
    } else {
      handle_download(f, cmd);
    }
    return true;
  }

  /// Timeout check; call every cycle while busy.
  void poll(TimeUs now) {
    if (status_ == SdoStatus::kBusy && now - last_us_ > timeout_us_) abort(sdo_abort::kTimeout);
  }

  SdoStatus status() const { return status_; }
  std::uint32_t abort_code() const { return abort_code_; }
  /// Bytes received by an upload (may exceed the capacity: then it aborted).
  std::size_t size() const { return size_; }
  std::uint16_t index() const { return index_; }
  std::uint8_t subindex() const { return sub_; }
  bool is_upload() const { return upload_; }
  std::uint8_t node_id() const { return node_id_; }
  TxStatus tx_status() const { return tx_status_; }

 private:
  enum class Phase : std::uint8_t { kInitiate, kSegments };

  void begin(std::uint16_t index, std::uint8_t sub, TimeUs now) {
    index_ = index;
    sub_ = sub;
    status_ = SdoStatus::kBusy;
    abort_code_ = 0;
    toggle_ = 0;
    offset_ = 0;
    size_ = 0;
    last_us_ = now;
  }
  Frame request() const {
    Frame f;
    f.id = kRequestBase + node_id_;
    f.len = 8;
    put_u16(&f.data[1], index_);
    f.data[3] = sub_;
    return f;
  }
  void send(const Frame& f) {
    tx_status_ = sink_->send(f);
    if (tx_status_ != TxStatus::kOk) status_ = SdoStatus::kTxFailed;
  }
  /// Client-side abort: tell the server, finish with `code`.
  void abort(std::uint32_t code) {
    Frame f = request();
    f.data[0] = 0x80;
    put_u32(&f.data[4], code);
    // The transfer ends aborted either way; a failed send is kept in tx_status().
    tx_status_ = sink_->send(f);
    abort_code_ = code;
    status_ = SdoStatus::kAborted;
  }
  bool store(const std::uint8_t* p, std::size_t n) {
    if (offset_ + n > capacity_) {
      abort(sdo_abort::kOutOfMemory);
      return false;
    }
    std::memcpy(rx_ + offset_, p, n);
    offset_ += n;
    return true;
  }
  void request_segment() {
    Frame f;
    f.id = kRequestBase + node_id_;
    f.len = 8;
    f.data[0] = static_cast<std::uint8_t>(0x60 | toggle_);  // ccs = 3: upload segment
    send(f);
  }

  void handle_upload(const Frame& f, std::uint8_t cmd) {
    if (phase_ == Phase::kInitiate) {
      if ((cmd & 0xE0) != 0x40 || f.len < 8 || get_u16(&f.data[1]) != index_ ||
          f.data[3] != sub_) {
        abort(sdo_abort::kCommandSpecifier);
        return;
      }
      if (cmd & 0x02) {  // expedited: n = unused bytes if s is set
        const std::size_t n = (cmd & 0x01) ? 4 - ((cmd >> 2) & 0x03) : 4;
        if (!store(&f.data[4], n)) return;
        size_ = n;
        status_ = SdoStatus::kDone;
        return;
      }
      size_ = (cmd & 0x01) ? get_u32(&f.data[4]) : 0;  // 0: size not indicated
      if (size_ > capacity_) {
        abort(sdo_abort::kOutOfMemory);
        return;
      }
      phase_ = Phase::kSegments;
      request_segment();
      return;
    }
    // Upload segment response: scs = 0, toggle bit 4, n bits 3..1, c bit 0.
    if ((cmd & 0xE0) != 0x00) {
      abort(sdo_abort::kCommandSpecifier);
      return;
    }
    if ((cmd & 0x10) != toggle_) {
      abort(sdo_abort::kToggleBit);
      return;
    }
    const std::size_t n = 7 - ((cmd >> 1) & 0x07);
    if (!store(&f.data[1], n)) return;
    if (cmd & 0x01) {
      if (size_ != 0 && offset_ != size_) {
        abort(sdo_abort::kLengthMismatch);
        return;
      }
      size_ = offset_;
      status_ = SdoStatus::kDone;
      return;
    }
    toggle_ ^= 0x10;
    request_segment();
  }

  void handle_download(const Frame& f, std::uint8_t cmd) {
    if (phase_ == Phase::kInitiate) {
      if (cmd != 0x60 || get_u16(&f.data[1]) != index_ || f.data[3] != sub_) {
        abort(sdo_abort::kCommandSpecifier);
        return;
      }
      if (size_ <= 4) {
        status_ = SdoStatus::kDone;
        return;
      }
      phase_ = Phase::kSegments;
      send_segment();
      return;
    }
    // Download segment response: scs = 1, toggle bit 4.
    if ((cmd & 0xE0) != 0x20) {
      abort(sdo_abort::kCommandSpecifier);
      return;
    }
    if ((cmd & 0x10) != toggle_) {
      abort(sdo_abort::kToggleBit);
      return;
    }
    if (offset_ >= size_) {
      status_ = SdoStatus::kDone;
      return;
    }
    toggle_ ^= 0x10;
    send_segment();
  }

  void send_segment() {
    const std::size_t n = (size_ - offset_) < 7 ? size_ - offset_ : 7;
    const bool last = offset_ + n >= size_;
    Frame f;
    f.id = kRequestBase + node_id_;
    f.len = 8;
    // ccs = 0, toggle, n = 7 − bytes, c = last.
    f.data[0] = static_cast<std::uint8_t>(toggle_ | ((7 - n) << 1) | (last ? 1 : 0));
    std::memcpy(&f.data[1], tx_ + offset_, n);
    offset_ += n;
    send(f);
  }

  std::uint8_t node_id_{0};
  FrameSink* sink_{nullptr};
  TimeUs timeout_us_{20'000};
  SdoStatus status_{SdoStatus::kIdle};
  Phase phase_{Phase::kInitiate};
  bool upload_{false};
  std::uint16_t index_{0};
  std::uint8_t sub_{0};
  std::uint8_t toggle_{0};
  std::uint32_t abort_code_{0};
  std::uint8_t* rx_{nullptr};
  const std::uint8_t* tx_{nullptr};
  std::size_t capacity_{0}, size_{0}, offset_{0};
  TimeUs last_us_{0};
  TxStatus tx_status_{TxStatus::kOk};
  std::uint8_t scratch_[8]{};
};

}  // namespace pkm::can
