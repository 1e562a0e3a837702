#pragma once
/// \file control_loop.hpp
/// The core of one control cycle, independent of the OS: a pure,
/// allocation-free step(sensors, now) → slider forces, in the fixed order
/// read sensors → estimate state → reference → controller → limits → output
/// (the ros2_control read/update/write order; docs/control.md). Firmware and
/// tests drive it with their own clock; the Linux runner drives it from
/// CLOCK_MONOTONIC. Construction validates the configuration and throws
/// std::invalid_argument with the key and the reason; step() never throws.
///
/// Safe stop: any non-finite sensor value or controller output, an estimator
/// failure, a stall longer than stall_timeout (two calls further apart than
/// that), or request_stop() latches a StopReason; from then on step() returns
/// zero force (torque off) until start() is called again.

#include <array>
#include <cstdint>

#include "pkm/control/actuator_limits.hpp"
#include "pkm/control/computed_torque.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/sliding_mode.hpp"
#include "pkm/control/state_estimator.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/core/types.hpp"
#include "pkm/rt/cycle_record.hpp"
#include "pkm/rt/plant.hpp"
#include "pkm/rt/time.hpp"

namespace pkm::rt {

enum class ControllerKind : std::uint8_t {
  kJointPid,        ///< PID per slider on h (pid.hpp), optional gravity / friction feed-forward
  kComputedTorque,  ///< joint-space computed-torque PD/PID on the model (computed_torque.hpp)
  kSlidingMode,     ///< feedback linearisation + sliding-mode outer law (Huang 2025 §4.1)
  kDecoupling,      ///< feedback linearisation driven by a constant virtual input v (Huang 2025 Fig. 6–9)
};

std::string_view to_string(ControllerKind kind);

struct LoopConfig {
  Nanoseconds period_ns{1'000'000};
  ControllerKind controller{ControllerKind::kComputedTorque};
  std::array<control::PidGains, 3> pid{};
  control::ComputedTorqueGains computed_torque{};
  control::SlidingModeGains sliding_mode{};
  /// kDecoupling: v = (z̈, α̈, β̈) (3-PRS); the reference is q₀ + ½ v t² (what
  /// three exact double integrators do), so the error measures the decoupling.
  Vec3<double> virtual_input{Vec3<double>::Zero()};
  bool gravity_feedforward{false};   ///< kJointPid: + J⁻ᵀ G(q) from the controller's model
  bool friction_feedforward{false};  ///< all laws: + the model's slider friction at ḣ_ref
  control::EstimatorConfig estimator{};
  control::ActuatorLimitsConfig limits{};
  Nanoseconds stall_timeout_ns{10'000'000};  ///< watchdog: > this between steps → safe stop
  Vec3<double> encoder_offset_m{Vec3<double>::Zero()};  ///< h = counts·lead/cpr + offset
  control::Trajectory trajectory{};
};

class ControlLoop {
 public:
  virtual ~ControlLoop() = default;

  /// (Re)starts at `t0_ns` with the first sensor frame (initialises the
  /// estimator, clears integrators and latched stops). Not real-time.
  virtual void start(const SensorFrame& sensors, Nanoseconds t0_ns) = 0;

  /// One cycle at time `now_ns`. Returns the slider force command (N),
  /// zero in safe stop. Allocation-free, never throws.
  virtual const Vec3<double>& step(const SensorFrame& sensors, Nanoseconds now_ns) = 0;

  /// What the last step did (timing fields are the caller's to fill).
  const CycleRecord& record() const { return record_; }
  CycleRecord& record() { return record_; }

  /// Latches a stop reason (e.g. kStopOverrun from the runner, kStopPlant).
  void request_stop(std::uint16_t reason) { stop_reason_ |= reason; }
  bool stopped() const { return stop_reason_ != kStopNone; }
  std::uint16_t stop_reason() const { return stop_reason_; }
  const LoopConfig& config() const { return config_; }

 protected:
  explicit ControlLoop(const LoopConfig& config) : config_(config), limiter_(config.limits) {}

  /// Common entry of step(): stall watchdog and time bookkeeping. Returns dt (s).
  double begin_cycle(Nanoseconds now_ns) {
    double dt = to_seconds(config_.period_ns);
    if (has_previous_) {
      const Nanoseconds gap = now_ns - previous_ns_;
      if (gap > config_.stall_timeout_ns) stop_reason_ |= kStopWatchdog;
      if (gap > 0) dt = to_seconds(gap);
    }
    has_previous_ = true;
    previous_ns_ = now_ns;
    ++cycle_;
    return dt;
  }
  void reset_common(Nanoseconds t0_ns) {
    t0_ns_ = t0_ns;
    has_previous_ = false;
    stop_reason_ = kStopNone;
    cycle_ = 0;
    command_.setZero();
    limiter_.reset();
    record_ = {};
  }
  /// h from the sensor frame; lead and counts/rev from the controller's model.
  Vec3<double> heights(const SensorFrame& s, double lead_m, double counts_per_rev) const {
    if (s.use_heights) return s.h_m;
    Vec3<double> h;
    for (int i = 0; i < 3; ++i) {
      h[i] = control::slider_height_from_counts(s.encoder_counts[i], lead_m, counts_per_rev,
                                                config_.encoder_offset_m[i]);
    }
    return h;
  }
  /// Safe stop output: zero force; the record keeps the stop reason.
  const Vec3<double>& output_stopped() {
    command_.setZero();
    record_.force_N.setZero();
    record_.torque_Nm.setZero();
    record_.stop_reason = stop_reason_;
    return command_;
  }

  LoopConfig config_;
  control::ActuatorLimiter limiter_;
  CycleRecord record_{};
  Vec3<double> command_{Vec3<double>::Zero()};
  Nanoseconds t0_ns_{0};
  Nanoseconds previous_ns_{0};
  bool has_previous_{false};
  std::uint16_t stop_reason_{kStopNone};
  std::uint64_t cycle_{0};
};

}  // namespace pkm::rt
