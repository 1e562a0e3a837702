#pragma once
/// \file time.hpp
/// Time in the real-time layer: signed 64-bit nanoseconds on a monotonic
/// clock whose origin the caller chooses (CLOCK_MONOTONIC on Linux, a
/// virtual clock in tests, a hardware timer in firmware). No OS calls here.

#include <cstdint>

namespace pkm::rt {

using Nanoseconds = std::int64_t;

inline constexpr Nanoseconds kNanosecondsPerSecond = 1'000'000'000;

/// Period of a loop at `rate_hz`, rounded to the nearest ns (1 kHz → 1 000 000 ns).
constexpr Nanoseconds period_from_rate(double rate_hz) {
  return static_cast<Nanoseconds>(1e9 / rate_hz + 0.5);
}

constexpr double to_seconds(Nanoseconds t) { return static_cast<double>(t) * 1e-9; }
constexpr double to_microseconds(Nanoseconds t) { return static_cast<double>(t) * 1e-3; }

}  // namespace pkm::rt
