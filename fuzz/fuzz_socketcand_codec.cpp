/// \file fuzz_socketcand_codec.cpp
/// libFuzzer target: the socketcand raw-mode codec (can/socketcand_codec.hpp)
/// on a byte stream as a transport receives it: socketcand::next_message
/// splits it into "< … >" messages, socketcand::parse decodes each, as
/// SocketcandTransport::receive and SocketcandServer do.
///
/// The codec returns status values (Kind::kMalformed), never throws. Checked
/// for every message it accepts as a frame or a send: at most 8 data bytes,
/// an identifier that fits its width, a timestamp ≥ 0, and the round trip
/// format_frame / format_send → parse gives the same frame (and time), written
/// into a buffer of exactly kMaxMessage bytes (ASan sees a longer write).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string_view>

#include "pkm/can/frame.hpp"
#include "pkm/can/socketcand_codec.hpp"

namespace {

using pkm::can::Frame;
namespace sc = pkm::can::socketcand;

bool same_frame(const Frame& a, const Frame& b) {
  return a.id == b.id && a.len == b.len && a.flags == b.flags &&
         std::memcmp(a.data.data(), b.data.data(), a.len) == 0;
}

/// The text between '<' and '>' of a message this codec wrote.
std::string_view inner_of(const char* text, std::size_t length) {
  std::string_view inner;
  if (sc::next_message(text, text + length, inner) != text + length) __builtin_trap();
  return inner;
}

void check_frame(const sc::Message& m) {
  const Frame& f = m.frame;
  if (f.len > 8) __builtin_trap();
  if (f.id > (f.is_extended() ? 0x1FFFFFFFu : 0x7FFu)) __builtin_trap();
  if (m.t_us < 0) __builtin_trap();
  const std::unique_ptr<char[]> out(new char[sc::kMaxMessage]);
  const std::size_t n = sc::format_frame(f, m.t_us, out.get());
  if (n > sc::kMaxMessage) __builtin_trap();
  const sc::Message back = sc::parse(inner_of(out.get(), n));
  if (back.kind != sc::Kind::kFrame || !same_frame(back.frame, f) || back.t_us != m.t_us) __builtin_trap();
}

void check_send(const sc::Message& m) {
  const Frame& f = m.frame;
  if (f.len > 8) __builtin_trap();
  if (f.id > (f.is_extended() ? 0x1FFFFFFFu : 0x7FFu)) __builtin_trap();
  const std::unique_ptr<char[]> out(new char[sc::kMaxMessage]);
  const std::size_t n = sc::format_send(f, out.get());
  if (n > sc::kMaxMessage) __builtin_trap();
  const sc::Message back = sc::parse(inner_of(out.get(), n));
  if (back.kind != sc::Kind::kSend || !same_frame(back.frame, f)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A heap copy of exactly `size` bytes: a read past the stream is an ASan report.
  const std::unique_ptr<char[]> stream(new char[size]);
  if (size > 0) std::memcpy(stream.get(), data, size);
  const char* begin = stream.get();
  const char* const end = stream.get() + size;
  std::string_view inner;
  while (const char* after = sc::next_message(begin, end, inner)) {
    if (after <= begin || after > end) __builtin_trap();  // progress, inside the stream
    const sc::Message m = sc::parse(inner);
    switch (m.kind) {
      case sc::Kind::kFrame: check_frame(m); break;
      case sc::Kind::kSend: check_send(m); break;
      case sc::Kind::kError:
        if (!m.frame.is_error() || m.t_us < 0) __builtin_trap();
        break;
      case sc::Kind::kOpen:
        if (!m.argument.empty() && (m.argument.data() < inner.data() ||
                                    m.argument.data() + m.argument.size() > inner.data() + inner.size()))
          __builtin_trap();
        break;
      default: break;
    }
    begin = after;
  }
  return 0;
}
