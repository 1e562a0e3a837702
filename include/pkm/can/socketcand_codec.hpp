#pragma once
/// \file socketcand_codec.hpp
/// The socketcand raw-mode ASCII protocol (linux-can/socketcand, doc/protocol.md
/// and src/state_raw.c; python-can can/interfaces/socketcand/socketcand.py):
///   server → client  "< hi >", "< ok >", "< frame ID SEC.USEC DATA >",
///                    "< error CLASS SEC.USEC >"
///   client → server  "< open CHANNEL >", "< rawmode >", "< send ID LEN B0 B1 … >"
/// ID is 3 hex digits for an 11-bit identifier, 8 for a 29-bit one (parse:
/// up to 3 digits an 11-bit one ≤ 7FF, 4 to 8 a 29-bit one ≤ 1FFFFFFF; SEC at
/// most kMaxSeconds; anything else is kMalformed). DATA in
/// a frame is hex without separators in older socketcand and python-can,
/// "%02X " with spaces in newer socketcand: the parser accepts both.
/// No OS calls, no allocation: formats into and parses from caller buffers.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

#include "pkm/can/frame.hpp"

namespace pkm::can::socketcand {

namespace detail {
inline constexpr char kHex[] = "0123456789ABCDEF";
inline int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
inline char* put_hex(char* p, std::uint32_t v, int digits) {
  for (int i = digits - 1; i >= 0; --i) *p++ = kHex[(v >> (4 * i)) & 0xF];
  return p;
}
inline char* put_text(char* p, const char* s) {
  while (*s) *p++ = *s++;
  return p;
}
inline char* put_decimal(char* p, std::uint64_t v, int min_digits) {
  char tmp[24];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0 || n < min_digits);
  while (n > 0) *p++ = tmp[--n];
  return p;
}
}  // namespace detail

/// Longest message this codec writes ("< frame 1FFFFFFF 18446744073.999999 <16 hex> >").
inline constexpr std::size_t kMaxMessage = 64;

/// "< send ID LEN B0 … >" into `out` (≥ kMaxMessage bytes); returns the length.
inline std::size_t format_send(const Frame& f, char* out) {
  using namespace detail;
  char* p = put_text(out, "< send ");
  p = f.is_extended() ? put_hex(p, f.id & 0x1FFFFFFF, 8) : put_hex(p, f.id & 0x7FF, 3);
  *p++ = ' ';
  *p++ = kHex[f.len & 0xF];
  for (int i = 0; i < f.len && i < 8; ++i) {
    *p++ = ' ';
    p = put_hex(p, f.data[i], 2);
  }
  p = put_text(p, " >");
  return static_cast<std::size_t>(p - out);
}

/// "< frame ID SEC.USEC DATA >" (DATA without separators, as python-can reads it).
inline std::size_t format_frame(const Frame& f, TimeUs t_us, char* out) {
  using namespace detail;
  char* p = put_text(out, "< frame ");
  p = f.is_extended() ? put_hex(p, f.id & 0x1FFFFFFF, 8) : put_hex(p, f.id & 0x7FF, 3);
  *p++ = ' ';
  const std::uint64_t t = t_us < 0 ? 0 : static_cast<std::uint64_t>(t_us);
  p = put_decimal(p, t / 1'000'000, 1);
  *p++ = '.';
  p = put_decimal(p, t % 1'000'000, 6);
  *p++ = ' ';
  for (int i = 0; i < f.len && i < 8; ++i) p = put_hex(p, f.data[i], 2);
  p = put_text(p, " >");
  return static_cast<std::size_t>(p - out);
}

enum class Kind : std::uint8_t { kFrame, kError, kSend, kHi, kOk, kOpen, kRawMode, kOther, kMalformed };

struct Message {
  Kind kind{Kind::kOther};
  Frame frame{};      ///< kFrame, kSend, kError (error classes in id, Frame::kError)
  TimeUs t_us{-1};    ///< kFrame/kError timestamp
  std::string_view argument{};  ///< kOpen: the channel
};

namespace detail {
struct Cursor {
  const char* p;
  const char* end;
  void skip_spaces() {
    while (p < end && *p == ' ') ++p;
  }
  std::string_view token() {
    skip_spaces();
    const char* b = p;
    while (p < end && *p != ' ') ++p;
    return {b, static_cast<std::size_t>(p - b)};
  }
};
inline bool parse_hex(std::string_view s, std::uint32_t& v) {
  if (s.empty() || s.size() > 8) return false;
  v = 0;
  for (char c : s) {
    const int h = hex_value(c);
    if (h < 0) return false;
    v = (v << 4) | static_cast<std::uint32_t>(h);
  }
  return true;
}
/// The most seconds a timestamp may have: SEC × 10⁶ + USEC still fits TimeUs
/// (a longer one wrapped to a negative or arbitrary time).
inline constexpr std::uint64_t kMaxSeconds =
    (static_cast<std::uint64_t>(std::numeric_limits<TimeUs>::max()) - 999'999) / 1'000'000;
inline bool parse_time(std::string_view s, TimeUs& t) {
  std::uint64_t sec = 0, usec = 0;
  std::size_t i = 0;
  for (; i < s.size() && s[i] != '.'; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    sec = sec * 10 + static_cast<std::uint64_t>(s[i] - '0');
    if (sec > kMaxSeconds) return false;
  }
  int digits = 0;
  if (i < s.size()) {
    for (++i; i < s.size(); ++i, ++digits) {
      if (s[i] < '0' || s[i] > '9') return false;
      if (digits < 6) usec = usec * 10 + static_cast<std::uint64_t>(s[i] - '0');
    }
  }
  for (; digits < 6; ++digits) usec *= 10;
  t = static_cast<TimeUs>(sec * 1'000'000 + usec);
  return true;
}
/// Hex data bytes from the rest, with or without spaces between bytes.
inline bool parse_data(Cursor& c, Frame& f) {
  f.len = 0;
  int nibble = -1;
  for (; c.p < c.end; ++c.p) {
    if (*c.p == ' ') {
      if (nibble >= 0) {  // single-digit byte ("6 0 0 0", python-can's sender)
        if (f.len == 8) return false;
        f.data[f.len++] = static_cast<std::uint8_t>(nibble);
        nibble = -1;
      }
      continue;
    }
    const int h = hex_value(*c.p);
    if (h < 0) return false;
    if (nibble < 0) {
      nibble = h;
    } else {
      if (f.len == 8) return false;
      f.data[f.len++] = static_cast<std::uint8_t>((nibble << 4) | h);
      nibble = -1;
    }
  }
  if (nibble >= 0) {
    if (f.len == 8) return false;
    f.data[f.len++] = static_cast<std::uint8_t>(nibble);
  }
  return true;
}
}  // namespace detail

/// Parses one message: `text` is everything between '<' and '>' (exclusive).
inline Message parse(std::string_view text) {
  using namespace detail;
  Message m;
  Cursor c{text.data(), text.data() + text.size()};
  const std::string_view cmd = c.token();
  if (cmd == "hi") return m.kind = Kind::kHi, m;
  if (cmd == "ok") return m.kind = Kind::kOk, m;
  if (cmd == "rawmode") return m.kind = Kind::kRawMode, m;
  if (cmd == "open") {
    m.kind = Kind::kOpen;
    m.argument = c.token();
    return m;
  }
  if (cmd == "frame" || cmd == "error" || cmd == "send") {
    std::uint32_t id = 0;
    const std::string_view id_text = c.token();
    if (!parse_hex(id_text, id)) return m.kind = Kind::kMalformed, m;
    // A CAN identifier fits its width: 11 bits when written with up to 3
    // digits, 29 bits with more. Masking an out-of-range one instead would
    // alias it onto another node's identifier ("F81" → 0x781, "20000181" →
    // 0x181). An error message's ID is error classes, not an identifier.
    if (cmd != "error" && id > (id_text.size() > 3 ? 0x1FFFFFFFu : 0x7FFu)) return m.kind = Kind::kMalformed, m;
    m.frame.id = id & 0x1FFFFFFF;
    if (id_text.size() > 3) m.frame.flags = Frame::kExtended;
    if (cmd == "send") {
      std::uint32_t len = 0;
      if (!parse_hex(c.token(), len) || len > 8) return m.kind = Kind::kMalformed, m;
      if (!parse_data(c, m.frame) || m.frame.len != len) return m.kind = Kind::kMalformed, m;
      m.kind = Kind::kSend;
      return m;
    }
    if (!parse_time(c.token(), m.t_us)) return m.kind = Kind::kMalformed, m;
    if (cmd == "error") {
      m.kind = Kind::kError;
      m.frame.flags = Frame::kError;
      m.frame.len = 8;
      return m;
    }
    if (!parse_data(c, m.frame)) return m.kind = Kind::kMalformed, m;
    m.kind = Kind::kFrame;
    return m;
  }
  m.kind = Kind::kOther;
  return m;
}

/// Finds the next complete "< … >" in [begin, end): sets `inner` to the text
/// between the brackets and returns the position after '>', or nullptr when
/// no complete message is there yet.
inline const char* next_message(const char* begin, const char* end, std::string_view& inner) {
  const char* open = static_cast<const char*>(std::memchr(begin, '<', static_cast<std::size_t>(end - begin)));
  if (open == nullptr) return nullptr;
  const char* close = static_cast<const char*>(std::memchr(open, '>', static_cast<std::size_t>(end - open)));
  if (close == nullptr) return nullptr;
  inner = std::string_view(open + 1, static_cast<std::size_t>(close - open - 1));
  return close + 1;
}

}  // namespace pkm::can::socketcand
