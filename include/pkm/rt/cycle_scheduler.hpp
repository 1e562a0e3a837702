#pragma once
/// \file cycle_scheduler.hpp
/// Deadlines of a periodic loop and what happens when a cycle overruns, as
/// pure logic on caller-supplied times (tested on a virtual clock; the Linux
/// runner feeds it CLOCK_MONOTONIC). Cycle k is due at t₀ + k·T: the grid is
/// kept in absolute time, so lateness never accumulates into drift
/// (ros2_control's sleep_for_periodic_cycle, realtime_tools; see
/// docs/control.md §Timing).
///
/// After each cycle the caller reports when it finished; the scheduler
/// returns the next deadline:
///  - on time (finished before the next slot): next = previous + T;
///  - overrun, policy kSkip: the missed slots are skipped forward,
///    next = the first slot after `now` (missed += number skipped);
///  - overrun, policy kCatchUp: the next slot runs at once (late), up to
///    max_catch_up consecutive late cycles, then it skips like kSkip;
///  - overrun, policy kStop: the decision says stop (the loop safe-stops).
/// Allocation-free, no exceptions.

#include <cstdint>

#include "pkm/rt/time.hpp"

namespace pkm::rt {

enum class OverrunPolicy : std::uint8_t { kSkip, kCatchUp, kStop };

struct ScheduleConfig {
  Nanoseconds period_ns{1'000'000};
  OverrunPolicy policy{OverrunPolicy::kSkip};
  int max_catch_up{10};  ///< kCatchUp: consecutive late cycles before skipping
};

struct ScheduleCounters {
  std::uint64_t cycles{0};          ///< cycles run
  std::uint64_t late_cycles{0};     ///< cycles that ended after the next slot began
  std::uint64_t skipped_slots{0};   ///< grid slots never run (kSkip, or kCatchUp beyond its bound)
  std::uint64_t caught_up{0};       ///< cycles run late on purpose (kCatchUp)
  Nanoseconds max_lateness_ns{0};   ///< max(end − next slot) over late cycles
};

struct CycleDecision {
  Nanoseconds next_deadline_ns{0};
  std::uint32_t skipped{0};  ///< slots skipped by this decision
  bool late{false};          ///< this cycle ended after the next slot began
  bool stop{false};          ///< kStop policy and an overrun
};

class CycleScheduler {
 public:
  CycleScheduler() = default;
  explicit CycleScheduler(const ScheduleConfig& config) : config_(config) {}

  /// First deadline = `t0_ns` (cycle 0 runs at once).
  void start(Nanoseconds t0_ns) {
    t0_ns_ = t0_ns;
    deadline_ns_ = t0_ns;
    slot_ = 0;
    streak_ = 0;
    counters_ = {};
  }

  /// The deadline (wake-up time) of the cycle about to run.
  Nanoseconds deadline() const { return deadline_ns_; }
  /// Its slot index k on the grid t₀ + k·T.
  std::uint64_t slot() const { return slot_; }
  Nanoseconds start_time() const { return t0_ns_; }

  /// The cycle due at deadline() finished at `end_ns`; decides the next one.
  CycleDecision finish_cycle(Nanoseconds end_ns) {
    ++counters_.cycles;
    CycleDecision d;
    const Nanoseconds T = config_.period_ns;
    Nanoseconds next = deadline_ns_ + T;
    std::uint64_t next_slot = slot_ + 1;
    if (end_ns > next) {
      d.late = true;
      ++counters_.late_cycles;
      if (end_ns - next > counters_.max_lateness_ns) counters_.max_lateness_ns = end_ns - next;
      const bool catch_up = config_.policy == OverrunPolicy::kCatchUp && streak_ < config_.max_catch_up;
      if (config_.policy == OverrunPolicy::kStop) {
        d.stop = true;
      } else if (catch_up) {
        ++streak_;
        ++counters_.caught_up;
      } else {
        // Skip forward onto the grid: the first slot strictly after end_ns.
        const std::uint64_t n = static_cast<std::uint64_t>((end_ns - next) / T) + 1;
        next += static_cast<Nanoseconds>(n) * T;
        next_slot += n;
        d.skipped = static_cast<std::uint32_t>(n);
        counters_.skipped_slots += n;
        streak_ = 0;
      }
    } else {
      streak_ = 0;
    }
    deadline_ns_ = next;
    slot_ = next_slot;
    d.next_deadline_ns = next;
    return d;
  }

  const ScheduleCounters& counters() const { return counters_; }
  const ScheduleConfig& config() const { return config_; }

 private:
  ScheduleConfig config_{};
  Nanoseconds t0_ns_{0};
  Nanoseconds deadline_ns_{0};
  std::uint64_t slot_{0};
  int streak_{0};
  ScheduleCounters counters_{};
};

}  // namespace pkm::rt
