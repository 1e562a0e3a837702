#pragma once
/// \file watchdog.hpp
/// A stall detector: the control loop kicks it every cycle; whoever applies
/// the commands (a drive, the simulated plant's input stage) asks it before
/// using them. When the last kick is older than the timeout the commands are
/// replaced by zero force (torque off / quick stop) and the trip is latched
/// until re-armed. Pure logic on caller-supplied times; allocation-free.

#include <cstdint>

#include "pkm/core/types.hpp"
#include "pkm/rt/time.hpp"

namespace pkm::rt {

class Watchdog {
 public:
  Watchdog() = default;
  explicit Watchdog(Nanoseconds timeout_ns) : timeout_ns_(timeout_ns) {}

  void arm(Nanoseconds now_ns) {
    last_kick_ns_ = now_ns;
    armed_ = true;
    tripped_ = false;
  }
  void kick(Nanoseconds now_ns) { last_kick_ns_ = now_ns; }

  /// True (and latched) once now − last kick > timeout.
  bool expired(Nanoseconds now_ns) {
    if (armed_ && !tripped_ && now_ns - last_kick_ns_ > timeout_ns_) {
      tripped_ = true;
      ++trips_;
    }
    return tripped_;
  }

  /// `command` if the loop is alive, else zero (and the trip is latched).
  Vec3<double> filter(const Vec3<double>& command, Nanoseconds now_ns) {
    return expired(now_ns) ? Vec3<double>::Zero() : command;
  }

  bool tripped() const { return tripped_; }
  std::uint32_t trips() const { return trips_; }
  Nanoseconds timeout() const { return timeout_ns_; }

 private:
  Nanoseconds timeout_ns_{10'000'000};
  Nanoseconds last_kick_ns_{0};
  bool armed_{false};
  bool tripped_{false};
  std::uint32_t trips_{0};
};

}  // namespace pkm::rt
