#pragma once
// A test link for the lock-step paths: the master's end of a loopback bus
// whose simulated drives (nodes 1–3) answer only while the master blocks in
// wait_readable(), like `pkm drive-sim` behind TCP. The clock advances 20 µs
// per reading, so a wait that is never answered runs into its timeout.
#include <array>

#include "pkm/can/loopback.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/can/transport.hpp"

namespace pkm::can::fake {

inline TimeUs g_now_us = 0;
inline TimeUs clock_us() noexcept { return g_now_us += 20; }

class AnsweringLink final : public Transport {
 public:
  explicit AnsweringLink(const std::array<SimulatedDriveOptions, 3>& options = {}) {
    for (int i = 0; i < 3; ++i) {
      drives[i] = SimulatedDrive(static_cast<std::uint8_t>(i + 1), &bus.endpoint(1), options[i]);
      drives[i].start(g_now_us);
      drives[i].set_position_counts(1000 * (i + 1));
    }
    Frame f;
    while (bus.endpoint(0).receive(f, nullptr)) {}  // boot-up messages before the master runs
  }
  TxStatus send(const Frame& f) noexcept override { return bus.endpoint(0).send(f); }
  bool receive(Frame& f, TimeUs* t) noexcept override { return bus.endpoint(0).receive(f, t); }
  BusState bus_state() const noexcept override { return BusState::kErrorActive; }
  bool wait_readable(int timeout_ms) noexcept override {
    (void)timeout_ms;
    Frame f;
    if (answering) {
      while (bus.endpoint(1).receive(f, nullptr))
        for (auto& d : drives) d.on_frame(f, g_now_us);
      for (auto& d : drives) d.poll(g_now_us);
    } else {
      while (bus.endpoint(1).receive(f, nullptr)) {}  // nobody on the bus
    }
    return bus.endpoint(0).pending() > 0;
  }

  LoopbackBus<2> bus;
  std::array<SimulatedDrive, 3> drives;
  bool answering{true};
};

}  // namespace pkm::can::fake
