#pragma once
/// \file can_drives.hpp
/// The three slider drives of a 3-PRS as a plant for the 1 kHz loop:
/// read_sensors(now) drains the transport into the CANopen master and runs
/// its supervisor; the controller then computes slider forces;
/// write_forces(F, now) converts them to each drive's set-point — ‰ of rated
/// torque (CST), or through the model of the drive's own loop a position
/// (CSP) or velocity (CSV) set-point (inner_loop.hpp) — steps the 402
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
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "pkm/can/clock.hpp"
#include "pkm/can/inner_loop.hpp"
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
  Vec3<double> hd_mps{Vec3<double>::Zero()};          ///< from successive positions (the mean of the last period)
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

  /// `config.drive_count` must be 3; `units[i]` converts for slider i;
  /// `inner_loops[i]` models the loop of a CSP or CSV drive (kp > 0 for CSP,
  /// kv > 0 for CSV; unused for CST). Throws std::invalid_argument otherwise.
  CanDrives(const MasterConfig& config, Transport& transport, const std::array<DriveUnits, 3>& units,
            const std::array<InnerLoopModel, 3>& inner_loops = {})
      : transport_(&transport), master_(config, transport), units_(units), loops_(inner_loops),
        period_s_(config.cycle_us * 1e-6) {
    if (config.drive_count != kAxes) throw std::invalid_argument("CanDrives: drive_count must be 3");
    for (int i = 0; i < kAxes; ++i) {
      const std::uint16_t limit = config.drives[i].max_torque_permille;  // 0x6072, ≤ 32767 (validate)
      force_max_N_[i] = std::abs(units_[i].force_from_permille(static_cast<std::int16_t>(limit > 32767 ? 32767 : limit)));
      const DriveMode m = config.drives[i].mode;
      if (m == DriveMode::kCsp && !(loops_[i].kp_N_per_m > 0 && loops_[i].kd_N_s_per_m >= 0))
        throw std::invalid_argument("CanDrives: a CSP axis needs its drive's inner loop kp > 0, kd >= 0");
      if (m == DriveMode::kCsv && !(loops_[i].kv_N_s_per_m > 0))
        throw std::invalid_argument("CanDrives: a CSV axis needs its drive's inner loop kv > 0");
    }
  }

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
      estimate_velocity(i, fb);
      out.hd_mps[i] = velocity_mps(i);
      out.force_actual_N[i] = units_[i].force_from_permille(fb.torque_actual_permille);
      out.statusword[i] = fb.statusword;
      out.state[i] = decode_statusword(fb.statusword);
      out.fresh = out.fresh && fb.tpdos != last_tpdos_[i];
      last_tpdos_[i] = fb.tpdos;
      out.ok = out.ok && out.state[i] == Cia402State::kOperationEnabled;
    }
  }

  /// Slider forces → each drive's set-point (setpoint_for_force), steppers, RPDOs, SYNC.
  void write_forces(const Vec3<double>& force_N, TimeUs now) {
    for (int i = 0; i < kAxes; ++i) {
      master_.set_target(i, setpoint_for_force(i, force_N[i]));
      tpdos_at_sync_[i] = master_.feedback(i).tpdos;
    }
    master_.transmit(now);
  }

  /// The set-point that makes drive `axis` produce `force_N` over the next
  /// period, in its mode's units, from its latest feedback: CST ‰ of rated
  /// torque (clamped to 0x6072); CSP counts, CSV counts/s (inner_loop.hpp). A
  /// non-finite force gives the hold set-point (0 ‰, the last position, 0 counts/s).
  std::int32_t setpoint_for_force(int axis, double force_N) const {
    const AxisFeedback& fb = master_.feedback(axis);
    const DriveUnits& u = units_[axis];
    const InnerLoopModel& loop = loops_[axis];
    const bool finite = std::isfinite(force_N);
    // No set-point asks for more than the drive may give (0x6072): a CSP
    // target stays within (F_max + kd |ḣ|)/kp of the predicted position.
    const double f_max = force_max_N_[axis];
    force_N = force_N > f_max ? f_max : (force_N < -f_max ? -f_max : force_N);
    switch (master_.config().drives[axis].mode) {
      case DriveMode::kCst: return u.permille_from_force(force_N);
      case DriveMode::kCsp: {
        if (!finite) return fb.position_counts;
        const SliderPrediction p = prediction(axis, fb);
        return u.counts_from_position(loop.position_setpoint_m(force_N, p.h_m, p.hd_mps));
      }
      case DriveMode::kCsv: {
        if (!finite) return 0;
        return u.counts_from_velocity(loop.velocity_setpoint_mps(force_N, prediction(axis, fb).hd_mps));
      }
    }
    return 0;
  }
  /// The enable preload of an axis as a force (CanopenMaster::set_enable_target).
  void set_enable_force(int axis, double force_N) { master_.set_enable_target(axis, setpoint_for_force(axis, force_N)); }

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
  const InnerLoopModel& inner_loop(int axis) const { return loops_[axis]; }

 private:
  /// The slider velocity of an axis, counts/s, and its acceleration: the
  /// difference of the last two TPDO positions over the SYNCs between them,
  /// i.e. the mean velocity of that span, and the change of two of those over
  /// the time between their midpoints. A TPDO read now answers the last SYNC
  /// sent, so a position is stamped with the master's SYNC count at the read;
  /// a lost TPDO widens the span instead of doubling the velocity. (0x606C,
  /// when mapped, is only reported: the positions' differences stay the
  /// estimate, so that the set-point conversion has one timing whatever the mapping.)
  void estimate_velocity(int i, const AxisFeedback& fb) {
    if (fb.tpdos == velocity_tpdos_[i]) return;  // no new position
    const std::uint64_t sync = master_.counters().syncs;
    if (velocity_tpdos_[i] != 0 && sync > sample_sync_[i]) {
      const double span = static_cast<double>(sync - sample_sync_[i]) * period_s_;
      // The counts wrap at ±2³¹: the difference modulo 2³² (no signed overflow).
      const auto dc = static_cast<std::int32_t>(static_cast<std::uint32_t>(fb.position_counts) -
                                                static_cast<std::uint32_t>(velocity_position_[i]));
      const double v = static_cast<double>(dc) / span;
      if (velocity_samples_[i] > 0)
        acceleration_counts_per_s2_[i] = (v - velocity_counts_per_s_[i]) / (0.5 * (span + sample_span_s_[i]));
      velocity_counts_per_s_[i] = v;
      sample_span_s_[i] = span;
      if (velocity_samples_[i] < 2) ++velocity_samples_[i];
    }
    velocity_position_[i] = fb.position_counts;
    velocity_tpdos_[i] = fb.tpdos;
    sample_sync_[i] = sync;
  }
  double velocity_mps(int i) const {
    return units_[i].direction() * velocity_counts_per_s_[i] * units_[i].metres_per_count();
  }
  /// At the SYNC this cycle's transmit() sends: SYNCs since the position was sampled + 1 periods on.
  SliderPrediction prediction(int i, const AxisFeedback& fb) const {
    const DriveUnits& u = units_[i];
    const double a = u.direction() * acceleration_counts_per_s2_[i] * u.metres_per_count();
    const std::uint64_t sync = master_.counters().syncs;
    const double horizon = static_cast<double>(sync + 1 - (sync >= sample_sync_[i] ? sample_sync_[i] : sync)) * period_s_;
    const double span = sample_span_s_[i] > 0 ? sample_span_s_[i] : period_s_;
    return predict_at_application(u.position_from_counts_m(fb.position_counts), velocity_mps(i), a, span, horizon);
  }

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
  std::array<InnerLoopModel, 3> loops_;
  double period_s_;
  std::array<double, 3> force_max_N_{};  ///< the force 0x6072 allows, per axis (setpoint_for_force)
  std::array<double, 3> velocity_counts_per_s_{};
  std::array<double, 3> acceleration_counts_per_s2_{};
  std::array<int, 3> velocity_samples_{};
  std::array<std::uint64_t, 3> sample_sync_{};   ///< master SYNC count when the last position was read
  std::array<double, 3> sample_span_s_{};        ///< time between the last two positions
  std::array<std::int32_t, 3> velocity_position_{};
  std::array<std::uint32_t, 3> velocity_tpdos_{};
  std::array<std::uint32_t, 3> last_tpdos_{};
  std::array<std::uint32_t, 3> tpdos_at_sync_{};
};

}  // namespace pkm::can
