#pragma once
/// \file spsc_ring.hpp
/// Lock-free single-producer/single-consumer ring of plain fixed-size
/// records (the real-time loop pushes, a non-real-time writer pops). Storage
/// is allocated once at construction and pre-touched; push() never blocks and
/// never allocates: when the ring is full the record is dropped and counted
/// (drops()). Two atomic indices, acquire/release (the realtime_tools /
/// data_tamer pattern, docs/control.md §Telemetry).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace pkm::rt {

template <class T>
class SpscRing {
  // Fixed-size Eigen members are not "trivially copyable" to the standard, but
  // copying them never allocates; a destructor with work to do would.
  static_assert(std::is_trivially_destructible_v<T>,
                "SpscRing holds plain fixed-size records");

 public:
  /// Room for `capacity` records (≥ 1). Allocates and touches the storage.
  explicit SpscRing(std::size_t capacity) : slots_(capacity + 1) {
    if (capacity == 0) throw std::invalid_argument("SpscRing: capacity must be >= 1");
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer side. False (and one more drop) when full.
  bool push(const T& record) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = head + 1 == slots_.size() ? 0 : head + 1;
    if (next == tail_.load(std::memory_order_acquire)) {
      drops_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head] = record;
    head_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer side. False when empty.
  bool pop(T& record) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    record = slots_[tail];
    tail_.store(tail + 1 == slots_.size() ? 0 : tail + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const { return slots_.size() - 1; }
  std::uint64_t drops() const { return drops_.load(std::memory_order_relaxed); }
  /// Approximate fill level (exact when called from either side while the other is idle).
  std::size_t size() const {
    const std::size_t h = head_.load(std::memory_order_acquire), t = tail_.load(std::memory_order_acquire);
    return h >= t ? h - t : h + slots_.size() - t;
  }

 private:
  std::vector<T> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};
  alignas(64) std::atomic<std::size_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> drops_{0};
};

}  // namespace pkm::rt
