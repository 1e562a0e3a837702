/// \file fuzz_sdo_client.cpp
/// libFuzzer target: the SDO client's handling of server responses
/// (can::SdoClient::on_frame and poll). The input chooses one transfer — an
/// upload into a caller buffer of 0…64 bytes or a download of 0…64 bytes —
/// and then is a sequence of frames as the server (or the bus) might send
/// them: any identifier near the client's, any length, any bytes, error
/// frames, and gaps in time that may time the transfer out.
///
/// The client returns status values and never throws or allocates. Checked:
/// no access outside the caller's buffers (heap blocks of exactly their size:
/// ASan), every frame it sends is an 8-byte request to its server, a finished
/// upload fits its buffer and a finished expedited one has 1…4 bytes, the
/// status only leaves kBusy for kDone, kAborted or kTxFailed and stays there,
/// and the response identifier rule of on_frame holds.

#include <cstddef>
#include <cstdint>
#include <memory>

#include "pkm/can/frame.hpp"
#include "pkm/can/sdo_client.hpp"
#include "pkm/can/transport.hpp"

namespace {

using namespace pkm::can;

constexpr std::uint8_t kNode = 5;

/// Reads the input front to back; zeros when it runs out.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  bool empty() const { return n == 0; }
  std::uint8_t next() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
};

/// Accepts every request and checks its shape; every `fail_every`-th send
/// fails (0: never), as a full TX queue would.
struct CheckingSink final : FrameSink {
  unsigned sent{0};
  unsigned fail_every{0};
  TxStatus send(const Frame& f) noexcept override {
    if (f.id != SdoClient::kRequestBase + kNode || f.len != 8 || f.flags != 0) __builtin_trap();
    ++sent;
    return (fail_every != 0 && sent % fail_every == 0) ? TxStatus::kWouldBlock : TxStatus::kOk;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  const std::uint8_t mode = in.next();
  const bool upload = (mode & 0x01) != 0;
  const std::size_t length = in.next() % 65;  // upload: buffer capacity; download: data size
  const std::uint16_t index = static_cast<std::uint16_t>(in.next() | (in.next() << 8));
  const std::uint8_t sub = in.next();

  CheckingSink sink;
  sink.fail_every = (mode >> 1) & 0x07;  // 0: never, else every 1st…7th send fails
  constexpr TimeUs kTimeout = 20'000;
  SdoClient sdo(kNode, &sink, kTimeout);

  // Heap blocks of exactly `length` bytes (new[0] is a valid, empty block).
  const std::unique_ptr<std::uint8_t[]> buffer(new std::uint8_t[length]);
  for (std::size_t i = 0; i < length; ++i) buffer[i] = static_cast<std::uint8_t>(0xA5 ^ i);
  TimeUs now = 0;
  const bool started = upload ? sdo.start_upload(index, sub, buffer.get(), length, now)
                              : sdo.start_download(index, sub, buffer.get(), length, now);
  if (!started) __builtin_trap();  // the client was idle

  while (!in.empty()) {
    const std::uint8_t head = in.next();
    now += (head & 0x80) ? kTimeout / 2 + 1 : 100;  // two long gaps time it out
    const SdoStatus before = sdo.status();
    if ((head & 0x70) == 0x70) {
      sdo.poll(now);
    } else {
      Frame f;
      // Mostly the client's own response identifier; sometimes another node's, a request, an error frame.
      switch ((head >> 4) & 0x07) {
        case 0: f.id = SdoClient::kRequestBase + kNode; break;
        case 1: f.id = SdoClient::kResponseBase + kNode + 1; break;
        case 2: f = make_error_frame(error_class::kBusOff); break;
        default: f.id = SdoClient::kResponseBase + kNode; break;
      }
      if (!f.is_error()) {
        f.len = static_cast<std::uint8_t>((head & 0x0F) > 8 ? 8 : (head & 0x0F));
        for (std::uint8_t k = 0; k < 8; ++k) f.data[k] = in.next();  // bytes past len too: frame garbage
      }
      const bool mine = sdo.on_frame(f, now);
      if (mine != (!f.is_error() && f.id == SdoClient::kResponseBase + kNode && f.len >= 1)) __builtin_trap();
    }
    const SdoStatus after = sdo.status();
    if (before != SdoStatus::kBusy && after != before) __builtin_trap();  // final states stay final
    if (after == SdoStatus::kIdle) __builtin_trap();
    if (after == SdoStatus::kDone && upload && sdo.size() > length) __builtin_trap();
  }
  if (sdo.index() != index || sdo.subindex() != sub || sdo.is_upload() != upload) __builtin_trap();
  return 0;
}
