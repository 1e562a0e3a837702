#pragma once
/// \file clock.hpp
/// The time source of the master when it runs against drives that live on
/// the wall clock (heartbeats, SDO timeouts, the lock-step wait): a plain
/// function pointer, so the header-only core stays free of OS calls and a test
/// can pass its own clock. monotonic_us() (CLOCK_MONOTONIC) is in the compiled
/// pkm::can (src/can/clock.cpp).

#include "pkm/can/frame.hpp"

namespace pkm::can {

/// A clock in µs that never goes backwards. Must not allocate or throw.
using ClockUs = TimeUs (*)() noexcept;

/// CLOCK_MONOTONIC in µs (pkm::can).
TimeUs monotonic_us() noexcept;

}  // namespace pkm::can
