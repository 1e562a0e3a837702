#include "pkm/rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "allocation_counter.hpp"
#include "pkm/rt/cycle_record.hpp"

namespace pkm::rt {
namespace {

TEST(SpscRing, FifoOrderAndOverflowIsCountedNotBlocking) {
  SpscRing<int> ring(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));
  EXPECT_FALSE(ring.push(100));
  EXPECT_EQ(ring.drops(), 2u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.pop(v));
}

TEST(SpscRing, ConcurrentProducerConsumerLosesNothingButDrops) {
  SpscRing<CycleRecord> ring(64);
  constexpr std::uint64_t kN = 200000;
  std::uint64_t received = 0, expected_next = 0;
  bool ordered = true;
  std::atomic<bool> consumer_running{false};
  std::thread consumer([&] {
    CycleRecord r;
    consumer_running.store(true, std::memory_order_release);
    while (received + ring.drops() < kN || ring.size() > 0) {
      if (ring.pop(r)) {
        ordered = ordered && r.cycle >= expected_next;
        expected_next = r.cycle + 1;
        ++received;
      }
    }
  });
  // The counter is process-wide: start it once the consumer runs, so the
  // thread's own start-up (glibc, sanitizer bookkeeping) is not in the window.
  while (!consumer_running.load(std::memory_order_acquire)) std::this_thread::yield();
  test::AllocationCounter counter;
  CycleRecord r;
  for (std::uint64_t k = 0; k < kN; ++k) {
    r.cycle = k;
    ring.push(r);
  }
  const std::size_t allocations = counter.allocations();
  consumer.join();
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received + ring.drops(), kN);  // every record either arrived or was counted
}

}  // namespace
}  // namespace pkm::rt
