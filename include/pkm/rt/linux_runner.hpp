#pragma once
/// \file linux_runner.hpp
/// The OS side of the periodic loop on Linux: CLOCK_MONOTONIC time, sleeping
/// to absolute deadlines with clock_nanosleep(TIMER_ABSTIME) (no relative-sleep
/// window, no drift), and the optional real-time setup of the calling thread —
/// SCHED_FIFO priority, mlockall, a pre-faulted stack, CPU affinity. Each
/// setup step reports what happened; a refusal (EPERM in a container, …) is
/// reported and the run carries on (realtime_tools' configure_sched_fifo /
/// lock_memory behaviour).

#include <cstddef>
#include <string>
#include <vector>

#include "pkm/rt/time.hpp"

namespace pkm::rt {

struct RealtimeOptions {
  int fifo_priority{0};                 ///< 1–99: SCHED_FIFO at this priority; 0: leave the policy
  bool lock_memory{false};              ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_stack_bytes{0};  ///< touch this much stack (e.g. 256 KiB) before the loop
  int cpu{-1};                          ///< pin to this CPU; −1: no affinity
};

struct SetupStep {
  std::string what;    ///< "SCHED_FIFO priority 80"
  bool ok{false};
  std::string detail;  ///< "refused: Operation not permitted (needs CAP_SYS_NICE or rtprio limit)"
};

struct SetupReport {
  std::vector<SetupStep> steps;
  bool all_ok() const {
    for (const auto& s : steps) {
      if (!s.ok) return false;
    }
    return true;
  }
  std::string to_string() const;  ///< one line per step
};

/// Applies `options` to the calling thread; never throws for an OS refusal.
SetupReport apply_realtime_options(const RealtimeOptions& options);

/// CLOCK_MONOTONIC in ns.
Nanoseconds monotonic_now();

/// Sleeps until the absolute CLOCK_MONOTONIC time `deadline_ns` (retries on EINTR).
void sleep_until(Nanoseconds deadline_ns);

}  // namespace pkm::rt
