#pragma once
/// \file can_drives.hpp
/// The three slider drives of a 3-PRS as a plant for the 1 kHz loop:
/// read_sensors(now) drains the transport into the CANopen master and runs
/// its supervisor; the controller then computes slider forces;
/// write_forces(F, now) converts them to ‰ of rated torque, steps the 402
/// state machines and sends RPDOs + SYNC. That is the cycle order
/// drain → supervisor → (controller) → 402 steppers → RPDOs → SYNC → telemetry.
///
/// Lock-step (a simulated machine that moves one period per SYNC, `pkm
/// drive-sim`): await_feedback() after write_forces() blocks, bounded, until
/// every axis has sent the TPDO1 of that SYNC, so the master cannot run ahead
/// of the drives. In real time the 1 kHz runner paces the SYNCs instead.
///
/// Units from the robot file (units.hpp). No allocation or exceptions after
/// the constructor. rt_plant.hpp adapts CanDrives to pkm::rt::Plant.

#include <array>
#include <cstddef>
#include <cstdint>

#include "pkm/can/clock.hpp"
#include "pkm/can/master.hpp"
#include "pkm/can/transport.hpp"
#include "pkm/can/units.hpp"
#include "pkm/core/types.hpp"

namespace pkm::can {

/// What the drives report, in SI and raw, per slider.
struct DriveSensors {
  TimeUs t_us{0};
  std::array<std::int32_t, 3> encoder_counts{};
  Vec3<double> h_m{Vec3<double>::Zero()};             ///< slider positions
  Vec3<double> hd_mps{Vec3<double>::Zero()};          ///< from 0x606C if mapped, else 0
  Vec3<double> force_actual_N{Vec3<double>::Zero()};  ///< from 0x6077 torque actual
  std::array<std::uint16_t, 3> statusword{};
  std::array<Cia402State, 3> state{};
  MasterPhase phase{MasterPhase::kIdle};
  bool fresh{false};      ///< every axis delivered a TPDO since the last read
  bool ok{false};         ///< running, every axis Operation enabled
};

/// The outcome of a lock-step wait for the TPDOs of the last SYNC.
struct FeedbackWait {
  bool complete{false};   ///< every axis answered
  int missing_axis{-1};   ///< the first axis still missing (complete = false)
  bool master_stopped{false};  ///< gave up early: the master went to safe stop / start-up failed
  TimeUs waited_us{0};
};

class CanDrives {
 public:
  static constexpr int kAxes = 3;
  static constexpr std::size_t kMaxFramesPerCycle = 256;  ///< bound on the drain loop

  /// `config.drive_count` must be 3; `units[i]` converts for slider i.
  CanDrives(const MasterConfig& config, Transport& transport, const std::array<DriveUnits, 3>& units)
      : transport_(&transport), master_(config, transport), units_(units) {}

  void start(TimeUs now) { master_.start(now); }

  /// Drain received frames (bounded), run the supervisor, report the sensors.
  void read_sensors(TimeUs now, DriveSensors& out) {
    drain(now);
    master_.update(now);
    out.t_us = now;
    out.phase = master_.phase();
    out.fresh = true;
    out.ok = master_.phase() == MasterPhase::kRunning;
    for (int i = 0; i < kAxes; ++i) {
      const AxisFeedback& fb = master_.feedback(i);
      out.encoder_counts[i] = fb.position_counts;
      out.h_m[i] = units_[i].position_from_counts_m(fb.position_counts);
      out.hd_mps[i] = units_[i].velocity_from_counts(fb.velocity_counts_per_s);
      out.force_actual_N[i] = units_[i].force_from_permille(fb.torque_actual_permille);
      out.statusword[i] = fb.statusword;
      out.state[i] = decode_statusword(fb.statusword);
      out.fresh = out.fresh && fb.tpdos != last_tpdos_[i];
      last_tpdos_[i] = fb.tpdos;
      out.ok = out.ok && out.state[i] == Cia402State::kOperationEnabled;
    }
  }

  /// Slider forces → target torque (‰, clamped to 0x6072), steppers, RPDOs, SYNC.
  void write_forces(const Vec3<double>& force_N, TimeUs now) {
    for (int i = 0; i < kAxes; ++i) {
      master_.set_target_torque(i, units_[i].permille_from_force(force_N[i]));
      tpdos_at_sync_[i] = master_.feedback(i).tpdos;
    }
    master_.transmit(now);
  }

  /// Lock-step: drains frames as they come (on_frame only; the supervisor
  /// runs in the next read_sensors) until every axis has delivered a TPDO1
  /// since the last write_forces(), for at most `timeout_us` on `clock`
  /// (blocking in Transport::wait_readable, ≤ 10 ms at a time). Gives up at
  /// once when the master is in safe stop or start-up failed, unless
  /// `while_stopped` (bringing the drives down after a stop). Only meaningful
  /// once PDOs run. Allocation-free; `clock` must advance.
  FeedbackWait await_feedback(TimeUs timeout_us, ClockUs clock, bool while_stopped = false) {
    FeedbackWait w;
    const TimeUs t0 = clock();
    for (;;) {
      const TimeUs now = clock();
      drain(now);
      w.waited_us = now - t0;
      w.missing_axis = -1;
      for (int i = 0; i < kAxes && w.missing_axis < 0; ++i)
        if (master_.feedback(i).tpdos == tpdos_at_sync_[i]) w.missing_axis = i;
      if (w.missing_axis < 0) {
        w.complete = true;
        return w;
      }
      const MasterPhase p = master_.phase();
      if (!while_stopped && (p == MasterPhase::kSafeStop || p == MasterPhase::kStartupFailed)) {
        w.master_stopped = true;
        return w;
      }
      if (w.waited_us >= timeout_us) return w;
      const TimeUs left_ms = (timeout_us - w.waited_us + 999) / 1000;
      transport_->wait_readable(static_cast<int>(left_ms < 10 ? left_ms : 10));
    }
  }

  CanopenMaster& master() { return master_; }
  const CanopenMaster& master() const { return master_; }
  Transport& transport() { return *transport_; }
  const DriveUnits& units(int axis) const { return units_[axis]; }

 private:
  void drain(TimeUs now) {
    Frame f;
    for (std::size_t n = 0; n < kMaxFramesPerCycle && transport_->receive(f, nullptr); ++n)
      master_.on_frame(f, now);
    if (transport_->bus_state() == BusState::kBusOff && !master_.bus_off())
      master_.on_frame(make_error_frame(error_class::kBusOff), now);
  }

  Transport* transport_;
  CanopenMaster master_;
  std::array<DriveUnits, 3> units_;
  std::array<std::uint32_t, 3> last_tpdos_{};
  std::array<std::uint32_t, 3> tpdos_at_sync_{};
};

}  // namespace pkm::can
