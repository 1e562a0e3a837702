/// \file session.cpp
#include "pkm/rt/session.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>

#include "pkm/rt/spsc_ring.hpp"
#include "pkm/rt/watchdog.hpp"

namespace pkm::rt {

namespace {

struct Shared {
  explicit Shared(std::size_t capacity) : ring(capacity) {}
  SpscRing<CycleRecord> ring;
  std::atomic<bool> done{false};
};

void drain(Shared& shared, const RecordConsumer& consumer) {
  CycleRecord r;
  for (;;) {
    const bool finished = shared.done.load(std::memory_order_acquire);
    bool any = false;
    while (shared.ring.pop(r)) {
      any = true;
      if (consumer) consumer(r);
    }
    if (finished) {
      while (shared.ring.pop(r)) {
        if (consumer) consumer(r);
      }
      return;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

/// The loop body, shared by both clock modes. Allocation-free per cycle.
void run_cycles(ControlLoop& loop, Plant& plant, const SessionOptions& o, Shared& shared, SessionResult& res,
                std::uint64_t last_slot) {
  const bool realtime = o.mode == ClockMode::kRealtime;
  const Nanoseconds T = o.schedule.period_ns;
  const double dt = to_seconds(T);
  CycleScheduler sched(o.schedule);
  const Nanoseconds t0 = realtime ? monotonic_now() + 2 * T : 0;
  sched.start(t0);
  res.first_deadline_ns = t0;
  SensorFrame sensors;
  plant.read(sensors);
  loop.start(sensors, t0);
  Watchdog plant_watchdog(o.plant_watchdog_ns);
  plant_watchdog.arm(t0);
  std::uint32_t skipped_before = 0;
  const Nanoseconds wall0 = monotonic_now();

  while (sched.slot() <= last_slot) {
    const Nanoseconds deadline = sched.deadline();
    Nanoseconds wake = deadline;
    if (realtime) {
      sleep_until(deadline);
      wake = monotonic_now();
      res.wake_latency.add(wake - deadline);
    }
    const Nanoseconds c0 = monotonic_now();
    if (o.stop_request != nullptr && o.stop_request->load(std::memory_order_relaxed)) loop.request_stop(kStopRequested);
    plant.read(sensors);
    const Vec3<double> F = loop.step(sensors, deadline);
    plant_watchdog.kick(deadline);
    plant.write(F);
    const Nanoseconds c1 = monotonic_now();
    res.compute.add(c1 - c0);

    CycleRecord& r = loop.record();
    r.wake_latency_us = to_microseconds(wake - deadline);
    r.compute_us = to_microseconds(c1 - c0);
    r.q_true = plant.true_pose();
    r.skipped_before = skipped_before;
    r.stop_reason = loop.stop_reason();
    res.last_deadline_ns = deadline;
    ++res.cycles;

    if (plant.advance(dt) != PlantStatus::kOk) {
      loop.request_stop(kStopPlant);
      res.plant_fault = plant.fault_message();
      r.stop_reason = loop.stop_reason();  // the log's last row says why the run ends
    }
    Nanoseconds end = realtime ? monotonic_now() : deadline;
    if (!realtime && o.lockstep_overrun_every > 0 && res.cycles % o.lockstep_overrun_every == 0) {
      end = deadline + T + 1;  // injected overrun: ends just after the next slot began
    }
    const CycleDecision d = sched.finish_cycle(end);
    r.late = d.late ? 1 : 0;
    shared.ring.push(r);
    if (d.stop) loop.request_stop(kStopOverrun);
    skipped_before = d.skipped;
    if (d.skipped > 0 && !plant.advances_itself()) {
      // The world kept going while the loop was away: held command until the
      // watchdog timeout, then torque off.
      const Nanoseconds away = static_cast<Nanoseconds>(d.skipped) * T;
      const Nanoseconds held = std::min(away, o.plant_watchdog_ns);
      if (held > 0 && plant.advance(to_seconds(held)) != PlantStatus::kOk) loop.request_stop(kStopPlant);
      if (away > held) {
        plant.write(plant_watchdog.filter(F, deadline + T + away));
        if (plant.advance(to_seconds(away - held)) != PlantStatus::kOk) loop.request_stop(kStopPlant);
      }
    }
    if (loop.stopped() && res.stop_time_s < 0) res.stop_time_s = r.t_s;
    if (loop.stopped() && o.stop_on_safe_stop) break;
  }
  res.wall_time_ns = monotonic_now() - wall0;
  res.schedule = sched.counters();
  res.stop_reason = loop.stop_reason();
}

}  // namespace

SessionResult run_session(ControlLoop& loop, Plant& plant, const SessionOptions& o, const RecordConsumer& consumer) {
  if (o.schedule.period_ns <= 0) throw std::invalid_argument("session: the period must be > 0");
  if (!(o.duration_s >= 0)) throw std::invalid_argument("session: duration must be >= 0");
  if (o.schedule.period_ns != loop.config().period_ns) {
    throw std::invalid_argument("session: the schedule period differs from the controller's period");
  }
  const auto last_slot = static_cast<std::uint64_t>(
      std::floor(o.duration_s / to_seconds(o.schedule.period_ns) + 1e-9));
  std::size_t capacity = o.ring_capacity;
  if (capacity == 0) capacity = static_cast<std::size_t>(std::min<std::uint64_t>(last_slot + 16, 1u << 20));
  auto shared = std::make_unique<Shared>(capacity);
  SessionResult res;
  res.ring_capacity = capacity;
  std::thread writer([&] { drain(*shared, consumer); });
  if (o.mode == ClockMode::kRealtime) {
    // The loop runs on its own thread so its scheduling policy does not leak into the caller.
    std::thread rt([&] {
      res.setup = apply_realtime_options(o.realtime);
      run_cycles(loop, plant, o, *shared, res, last_slot);
    });
    rt.join();
  } else {
    run_cycles(loop, plant, o, *shared, res, last_slot);
  }
  shared->done.store(true, std::memory_order_release);
  writer.join();
  res.ring_drops = shared->ring.drops();
  return res;
}

}  // namespace pkm::rt
