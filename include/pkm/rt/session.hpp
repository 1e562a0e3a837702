#pragma once
/// \file session.hpp
/// A closed-loop run: a ControlLoop against a Plant, in real time (periodic
/// executor on CLOCK_MONOTONIC with absolute deadlines) or in lock-step (as
/// fast as possible on the virtual grid). Both feed the loop the grid time
/// t₀ + k·T and advance the plant by T per cycle, so with no skipped slot
/// they produce the same trajectory bit for bit (test/rt/session_test.cpp).
///
/// Per cycle: [real time: sleep to the deadline; wake latency = wake −
/// deadline] → plant.read → loop.step → plant.write → timing + truth into the
/// record → push to the telemetry ring (drop and count when full) →
/// plant.advance(T) → scheduler decision. Skipped slots (kSkip) advance the
/// plant over the missed time with the held command, zero once the watchdog
/// timeout has passed (a stalled loop's drive goes torque-off); the loop's
/// own stall check then latches kStopWatchdog. A plant that advances itself
/// (drives on a bus, Plant::advances_itself) is not replayed: it has moved.
/// Such a plant's advance() may block, bounded, in lock-step (it waits for
/// the drives' answer to its SYNC); that wait is not part of compute time. A non-real-time writer thread
/// drains the ring into a RecordConsumer (CSV, statistics).
///
/// The session allocates at setup (ring, threads); the cycle does not.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "pkm/rt/control_loop.hpp"
#include "pkm/rt/cycle_scheduler.hpp"
#include "pkm/rt/latency_histogram.hpp"
#include "pkm/rt/linux_runner.hpp"
#include "pkm/rt/plant.hpp"

namespace pkm::rt {

enum class ClockMode : std::uint8_t { kLockstep, kRealtime };

struct SessionOptions {
  ClockMode mode{ClockMode::kLockstep};
  ScheduleConfig schedule{};
  double duration_s{1.0};           ///< cycles at t = 0, T, …, ⌊duration/T⌋·T
  RealtimeOptions realtime{};       ///< applied to the loop thread (real time only)
  std::size_t ring_capacity{0};     ///< 0: room for the whole run (capped at 2²⁰ records)
  Nanoseconds plant_watchdog_ns{10'000'000};  ///< held command → zero after this much stall
  bool stop_on_safe_stop{true};     ///< end the run once the loop latched a stop (after one record)
  /// Lock-step fault injection: every N-th cycle (N > 0) overruns into the
  /// next slot, which the overrun policy then handles (kSkip: one skipped
  /// slot, the plant advanced over it with the held command). 0: off.
  std::uint32_t lockstep_overrun_every{0};
  /// A stop from outside the loop (a signal handler, an operator): read once
  /// per cycle (a lock-free atomic load); when true the loop latches
  /// kStopRequested, outputs zero force and the session ends after that
  /// cycle's record. Null: none.
  const std::atomic<bool>* stop_request{nullptr};
};

/// Receives every record the writer thread drains (non-real-time context).
using RecordConsumer = std::function<void(const CycleRecord&)>;

struct SessionResult {
  std::uint64_t cycles{0};
  ScheduleCounters schedule{};
  LatencyHistogram wake_latency{1000};  ///< 1 µs bins
  LatencyHistogram compute{100};        ///< 0.1 µs bins
  std::uint64_t ring_drops{0};
  std::size_t ring_capacity{0};
  std::uint16_t stop_reason{kStopNone};
  double stop_time_s{-1};
  std::string plant_fault;
  SetupReport setup{};
  Nanoseconds first_deadline_ns{0}, last_deadline_ns{0};
  Nanoseconds wall_time_ns{0};
};

/// Runs the session. `sensors` at t₀ come from plant.read; the loop is
/// started with them. Throws only at setup (bad options).
SessionResult run_session(ControlLoop& loop, Plant& plant, const SessionOptions& options,
                          const RecordConsumer& consumer);

}  // namespace pkm::rt
