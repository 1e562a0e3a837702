#pragma once
// The fault soak's bus (fault_soak_test.cpp): a simulated machine — three
// SimulatedDrives (nodes 1–3) on a simulated huang2025 (sim::Plant, RK4),
// stepped one 0x1006 period per SYNC with the torques the drives apply, as
// `pkm drive-sim` does (apps/pkm/drive_sim.cpp) — answering in-process and at
// once, and FaultLink, a decorator around the master's Transport that loses,
// repeats and injects frames and stalls the link, then reconnects it.
// Time is the virtual clock g_now_us (µs) the test advances.
#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "pkm/can/loopback.hpp"
#include "pkm/can/simulated_drive.hpp"
#include "pkm/can/transport.hpp"
#include "pkm/can/units.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/sim/plant.hpp"

namespace pkm::can::soak {

inline TimeUs g_now_us = 0;
/// The run's clock: the test advances it by one period per cycle.
inline TimeUs now_us() noexcept { return g_now_us; }
/// Start-up and wind-down: 20 µs per reading, so bounded waits run out.
inline TimeUs ticking_us() noexcept { return g_now_us += 20; }

/// The drives' side of the bus. send() of a SYNC makes the drives answer
/// before it returns (a real-time loop reads that answer in its next cycle);
/// wait_readable() lets them answer SDOs.
class SimulatedMachine final : public Transport {
 public:
  SimulatedMachine(const prs3::Parameters<double>& robot, const Vec3<double>& q0)
      : plant_(robot, plant_options()), units_(plant_.model()) {
    if (plant_.reset(q0) != sim::SimStatus::kOk) throw std::runtime_error("soak: the start pose is out of reach");
    for (int i = 0; i < 3; ++i) {
      drives[i] = SimulatedDrive(static_cast<std::uint8_t>(i + 1), &bus_.endpoint(1));
      drives[i].start(g_now_us);
    }
    publish();
    Frame f;
    while (bus_.endpoint(0).receive(f, nullptr)) {}  // boot-up messages before the master runs
  }
  TxStatus send(const Frame& f) noexcept override {
    const TxStatus st = bus_.endpoint(0).send(f);
    if (!f.is_error() && f.id == 0x080) service();
    return st;
  }
  bool receive(Frame& f, TimeUs* t) noexcept override { return bus_.endpoint(0).receive(f, t); }
  BusState bus_state() const noexcept override { return BusState::kErrorActive; }
  bool wait_readable(int timeout_ms) noexcept override {
    (void)timeout_ms;
    service();
    return bus_.endpoint(0).pending() > 0;
  }
  /// A frame another node puts on the bus: the drives hear it at their next service.
  void to_drives(const Frame& f) { bus_.inject(1, f); }

  std::array<SimulatedDrive, 3> drives;

 private:
  static sim::PlantOptions plant_options() {
    sim::PlantOptions o;
    o.method = sim::Method::kOde;
    o.encoder_noise = false;
    return o;
  }
  void publish() {
    const sim::MechanismState& s = plant_.state();
    for (int i = 0; i < 3; ++i) {
      drives[i].set_position_counts(units_.counts_from_position(s.h_m[i]));
      drives[i].set_velocity_counts(static_cast<std::int32_t>(s.hd_m_s[i] / units_.metres_per_count()));
    }
  }
  void service() noexcept {
    Frame f;
    while (bus_.endpoint(1).receive(f, nullptr)) {
      if (!f.is_error() && f.id == 0x080) {
        // One period per SYNC with the torques applied since the last one; held while not all enabled.
        bool enabled = true;
        Vec3<double> F;
        for (int i = 0; i < 3; ++i) {
          enabled = enabled && drives[i].state() == Cia402State::kOperationEnabled;
          F[i] = units_.force_from_permille(drives[i].torque_actual_permille());
        }
        const std::uint32_t period_us = drives[0].value(0x1006, 0);
        if (enabled) {
          if (plant_.step(F, (period_us > 0 ? period_us : 1000) * 1e-6, readings_) != sim::SimStatus::kOk) {
            for (auto& d : drives) d.inject_fault(0x6320, true);
          }
          publish();
        }
      }
      for (auto& d : drives) d.on_frame(f, g_now_us);
    }
    for (auto& d : drives) d.poll(g_now_us);
  }

  LoopbackBus<2> bus_;  // 0: the master's end, 1: the drives'
  sim::Plant plant_;
  DriveUnits units_;
  sim::SensorReadings readings_;
};

/// What the master sent in one cycle: each axis's RPDO (controlword, torque).
struct CycleTx {
  std::array<bool, 3> rpdo{};
  std::array<std::uint16_t, 3> controlword{};
  std::array<std::int16_t, 3> torque_permille{};
};

/// The master's Transport with faults. `cycle` is the cycle the session is in
/// (the RPDO log is indexed by it, while `logging`).
class FaultLink final : public Transport {
 public:
  FaultLink(SimulatedMachine& machine, const int& cycle, std::size_t max_cycles)
      : log(max_cycles), machine_(&machine), cycle_(&cycle) {}

  TxStatus send(const Frame& f) noexcept override {
    if (logging && !f.is_error() && (f.id & 0x780) == 0x200 && f.len == 4) {
      const int axis = static_cast<int>(f.id - 0x201);
      const auto c = static_cast<std::size_t>(*cycle_);
      if (axis >= 0 && axis < 3 && c < log.size()) {
        log[c].rpdo[axis] = true;
        log[c].controlword[axis] = get_u16(&f.data[0]);
        log[c].torque_permille[axis] = static_cast<std::int16_t>(get_u16(&f.data[2]));
      }
    }
    if (stalled()) return TxStatus::kWouldBlock;  // the socket's buffer is full: lost
    return machine_->send(f);
  }
  bool receive(Frame& f, TimeUs* t) noexcept override {
    if (injected_ > 0) {
      f = inject_[--injected_];
      if (t != nullptr) *t = -1;
      return true;
    }
    if (repeat_pending_) {
      repeat_pending_ = false;
      f = repeat_;
      return true;
    }
    while (machine_->receive(f, t)) {
      if (stalled()) continue;  // lost with the stalled connection
      if (!f.is_error() && drop_id_ == f.id && drop_left_ != 0) {
        if (drop_left_ > 0) --drop_left_;
        continue;
      }
      if (duplicate_until_cycle > *cycle_) {
        repeat_ = f;
        repeat_pending_ = true;
      }
      return true;
    }
    return false;
  }
  BusState bus_state() const noexcept override { return BusState::kErrorActive; }
  bool wait_readable(int timeout_ms) noexcept override {
    const bool any = machine_->wait_readable(timeout_ms);  // the machine goes on during a stall
    return any && !stalled();
  }

  /// Loses the next `count` frames with `id` (count < 0: all of them from now on).
  void drop(std::uint32_t id, int count) {
    drop_id_ = id;
    drop_left_ = count;
  }
  /// Puts `f` into the master's receive stream (as if a node had sent it).
  void inject(const Frame& f) {
    if (injected_ < inject_.size()) inject_[injected_++] = f;
  }
  /// No frame in or out from now until `until_us` on g_now_us; then the link is back (reconnected).
  void stall_until(TimeUs until_us) {
    stall_from_us_ = g_now_us;
    stall_until_us_ = until_us;
  }
  bool stalled() const { return g_now_us >= stall_from_us_ && g_now_us < stall_until_us_; }

  int duplicate_until_cycle{-1};  ///< every frame received before this cycle comes twice
  bool logging{false};
  std::vector<CycleTx> log;

 private:
  SimulatedMachine* machine_;
  const int* cycle_;
  std::array<Frame, 8> inject_{};
  std::size_t injected_{0};
  Frame repeat_{};
  bool repeat_pending_{false};
  std::uint32_t drop_id_{0xFFFFFFFFu};
  int drop_left_{0};
  TimeUs stall_from_us_{0}, stall_until_us_{0};
};

}  // namespace pkm::can::soak
