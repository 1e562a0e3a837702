#pragma once
/// \file format.hpp
/// A small fixed-buffer text builder for the firmware's summary lines: no
/// printf (newlib's pulls in its allocator and stdio), no heap, no locale.
/// Numbers in a form any parser reads: integers in decimal, reals as
/// d.ddddddddde±XX (10 significant digits), "nan", "inf", "-inf".

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace fw {

template <std::size_t N>
class Line {
 public:
  Line() { buf_[0] = '\0'; }
  Line& text(const char* s) {
    while (*s != '\0') put(*s++);
    return *this;
  }
  Line& integer(std::int64_t v) {
    if (v < 0) {
      put('-');
      return unsigned_integer(static_cast<std::uint64_t>(-(v + 1)) + 1u);
    }
    return unsigned_integer(static_cast<std::uint64_t>(v));
  }
  Line& unsigned_integer(std::uint64_t v) {
    char digits[24];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0);
    while (n > 0) put(digits[--n]);
    return *this;
  }
  Line& hex(std::uint32_t v) {
    text("0x");
    for (int shift = 28; shift >= 0; shift -= 4) put("0123456789abcdef"[(v >> shift) & 0xfu]);
    return *this;
  }
  /// A real number, 10 significant digits in scientific notation.
  Line& real(double v) {
    if (std::isnan(v)) return text("nan");
    if (std::isinf(v)) return text(v < 0 ? "-inf" : "inf");
    if (std::signbit(v)) {
      put('-');
      v = -v;
    }
    constexpr int kDigits = 10;
    if (v == 0) return text("0.000000000e+00");
    int e = static_cast<int>(std::floor(std::log10(v)));
    // mantissa digits m = round(v · 10^(kDigits − 1 − e)), 10^(kDigits−1) ≤ m < 10^kDigits
    auto scaled = [&](int exponent) {
      const int k = kDigits - 1 - exponent;
      // Two factors when one would overflow (|k| ≤ 2·280 covers every finite double).
      if (k > 280) return v * pow10(k - 280) * pow10(280);
      if (k < -280) return v / pow10(-k - 280) / pow10(280);
      return k >= 0 ? v * pow10(k) : v / pow10(-k);
    };
    std::uint64_t m = static_cast<std::uint64_t>(std::llround(scaled(e)));
    if (m >= 10'000'000'000ull) {
      ++e;
      m = static_cast<std::uint64_t>(std::llround(scaled(e)));
    } else if (m < 1'000'000'000ull) {
      --e;
      m = static_cast<std::uint64_t>(std::llround(scaled(e)));
    }
    char digits[kDigits];
    for (int i = kDigits - 1; i >= 0; --i) {
      digits[i] = static_cast<char>('0' + m % 10);
      m /= 10;
    }
    put(digits[0]);
    put('.');
    for (int i = 1; i < kDigits; ++i) put(digits[i]);
    put('e');
    put(e < 0 ? '-' : '+');
    const int a = e < 0 ? -e : e;
    if (a >= 100) put(static_cast<char>('0' + a / 100));
    put(static_cast<char>('0' + (a / 10) % 10));
    put(static_cast<char>('0' + a % 10));
    return *this;
  }
  /// " key=" then the value.
  Line& key(const char* k) {
    put(' ');
    return text(k).text("=");
  }
  const char* c_str() const { return buf_; }
  bool truncated() const { return truncated_; }

 private:
  static double pow10(int k) {
    double p = 1;
    double base = 10;
    while (k > 0) {  // exact up to 10^22
      if (k & 1) p *= base;
      base *= base;
      k >>= 1;
    }
    return p;
  }
  void put(char c) {
    if (len_ + 1 < N) {
      buf_[len_++] = c;
      buf_[len_] = '\0';
    } else {
      truncated_ = true;
    }
  }
  char buf_[N];
  std::size_t len_{0};
  bool truncated_{false};
};

}  // namespace fw
