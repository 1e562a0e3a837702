#pragma once
/// \file loopback.hpp
/// An in-process CAN bus for tests and for running the master against
/// simulated drives in one process: every frame sent on one endpoint is
/// queued on all other endpoints (like a real bus, a sender does not receive
/// its own frames). Fixed capacities, no allocation after construction.
/// Fault injection: inject() puts a frame (e.g. a bus-off error frame) on one
/// endpoint only; set_bus_off() makes sends fail like a bus-off controller;
/// set_drop_id() silently loses every frame with one identifier.

#include <array>
#include <cstddef>
#include <cstdint>

#include "pkm/can/transport.hpp"

namespace pkm::can {

template <std::size_t Endpoints = 4, std::size_t Capacity = 256>
class LoopbackBus {
 public:
  class Endpoint final : public Transport {
   public:
    TxStatus send(const Frame& frame) noexcept override { return bus_->broadcast(index_, frame); }
    bool receive(Frame& frame, TimeUs* timestamp_us) noexcept override {
      if (count_ == 0) return false;
      frame = ring_[head_];
      head_ = (head_ + 1) % Capacity;
      --count_;
      if (timestamp_us != nullptr) *timestamp_us = -1;
      return true;
    }
    BusState bus_state() const noexcept override {
      return bus_->bus_off_ ? BusState::kBusOff : BusState::kErrorActive;
    }
    /// In-process: nothing arrives while the caller blocks, so no wait.
    bool wait_readable(int timeout_ms) noexcept override {
      (void)timeout_ms;
      return count_ > 0;
    }
    /// Frames lost because this endpoint's queue was full.
    std::size_t overruns() const { return overruns_; }
    std::size_t pending() const { return count_; }

   private:
    friend class LoopbackBus;
    void push(const Frame& frame) {
      if (count_ == Capacity) {
        ++overruns_;
        return;
      }
      ring_[(head_ + count_) % Capacity] = frame;
      ++count_;
    }
    LoopbackBus* bus_{nullptr};
    std::size_t index_{0};
    std::array<Frame, Capacity> ring_{};
    std::size_t head_{0}, count_{0}, overruns_{0};
  };

  LoopbackBus() {
    for (std::size_t i = 0; i < Endpoints; ++i) {
      endpoints_[i].bus_ = this;
      endpoints_[i].index_ = i;
    }
  }
  LoopbackBus(const LoopbackBus&) = delete;
  LoopbackBus& operator=(const LoopbackBus&) = delete;

  Endpoint& endpoint(std::size_t i) { return endpoints_[i]; }

  /// Queue `frame` on endpoint `i` only (as if the controller reported it).
  void inject(std::size_t i, const Frame& frame) { endpoints_[i].push(frame); }
  void set_bus_off(bool off) { bus_off_ = off; }
  /// Frames with this identifier are lost (0xFFFFFFFF: none).
  void set_drop_id(std::uint32_t id) { drop_id_ = id; }
  std::size_t frames_sent() const { return frames_sent_; }

 private:
  TxStatus broadcast(std::size_t from, const Frame& frame) {
    if (bus_off_) return TxStatus::kBusOff;
    ++frames_sent_;
    if (!frame.is_error() && frame.id == drop_id_) return TxStatus::kOk;
    for (std::size_t i = 0; i < Endpoints; ++i) {
      if (i != from) endpoints_[i].push(frame);
    }
    return TxStatus::kOk;
  }

  std::array<Endpoint, Endpoints> endpoints_{};
  bool bus_off_{false};
  std::uint32_t drop_id_{0xFFFFFFFFu};
  std::size_t frames_sent_{0};
};

}  // namespace pkm::can
