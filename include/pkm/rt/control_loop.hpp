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
/// that), or request_stop() latches a stop reason (cycle_record.hpp); from then
/// on step() returns zero force (torque off) until start() is called again.
///
/// ControlLoop is the skeleton both mechanisms share (Prs3ControlLoop,
/// DeltaControlLoop): the configuration check, the watchdog and time
/// bookkeeping, counts → heights, and the tail of every cycle (non-finite
/// check, ActuatorLimiter, torque, record). A mechanism's step() fills in
/// only the estimate, the model terms and the law.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

#include "pkm/control/actuator_limits.hpp"
#include "pkm/control/computed_torque.hpp"
#include "pkm/control/pid.hpp"
#include "pkm/control/sliding_mode.hpp"
#include "pkm/control/joint_state_estimator.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/core/actuator.hpp"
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

/// Whether a control law needs a task-space model of the mechanism (the
/// 3-PRS's feedback linearisation); the joint-space laws serve every mechanism.
constexpr bool needs_task_space_model(ControllerKind kind) {
  return kind == ControllerKind::kSlidingMode || kind == ControllerKind::kDecoupling;
}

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
  /// Model-based laws: subtract the observer's estimate d̂ of the acceleration
  /// the model misses from the outer law's v (computed torque: v_h − d̂;
  /// FL + SMC and decoupling: v_q − J_h⁻¹ d̂), so the linearised plant is again
  /// q̈ = v under a constant mismatch (payload, inertia, friction). Needs the
  /// model observer with its disturbance state.
  bool disturbance_compensation{false};
  control::EstimatorConfig estimator{};
  control::ActuatorLimitsConfig limits{};
  Nanoseconds stall_timeout_ns{10'000'000};  ///< watchdog: > this between steps → safe stop
  Vec3<double> encoder_offset_m{Vec3<double>::Zero()};  ///< h = counts·lead/cpr + offset
  control::Trajectory trajectory{};
};

/// The first time a reference leaves the workspace (the pre-run check).
struct TrajectoryViolation {
  double t_s{0};
  std::string reason;  ///< the mechanism's describe(WorkspaceCheck), e.g. "rod angle limit (leg 2: …)"
};

/// Checks `config` for a loop on a mechanism named `mechanism` ("3-PRS",
/// "linear delta") that supports the task-space laws or not: a positive period
/// and watchdog, Hurwitz computed-torque gains (Minh 2020 eq. (37)), positive
/// sliding-mode gains, non-negative PID gains, a finite virtual input. Throws
/// std::invalid_argument naming the run-file key ("controller.gains: …").
/// The one gain validation of every mechanism's loop.
void validate_loop_config(const LoopConfig& config, std::string_view mechanism, bool supports_task_space_laws);

class ControlLoop {
 public:
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;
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
  /// `actuator`: the controller model's actuator block (counts → h, F → τ).
  ControlLoop(const LoopConfig& config, const ActuatorParameters<double>& actuator)
      : config_(config), actuator_(actuator), limiter_(config.limits),
        torque_per_force_m_(pkm::torque_per_force_m(actuator)),
        stroke_margin_m_(kStrokeMarginCounts * metres_per_count(actuator)) {}

  /// Where a cycle is in time: dt since the previous step (the period on the first), t since start().
  struct CycleTime {
    double dt_s;
    double t_s;
  };

  /// The head of every step(): watchdog and time bookkeeping, the record's
  /// cycle, time and cleared per-cycle fields.
  CycleTime begin_step(Nanoseconds now_ns) {
    double dt = to_seconds(config_.period_ns);
    if (has_previous_) {
      const Nanoseconds gap = now_ns - previous_ns_;
      if (gap > config_.stall_timeout_ns) stop_reason_ |= kStopWatchdog;
      if (gap > 0) dt = to_seconds(gap);
    }
    has_previous_ = true;
    previous_ns_ = now_ns;
    ++cycle_;
    record_.cycle = cycle_ - 1;
    record_.t_s = to_seconds(now_ns - t0_ns_);
    record_.limit_flags = 0;
    record_.surface.setZero();
    return {dt, record_.t_s};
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
  /// h from the sensor frame: the heights given, or the encoder counts through
  /// the controller model's actuator and the configured offsets (core/actuator.hpp).
  Vec3<double> heights(const SensorFrame& s) const {
    if (s.use_heights) return s.h_m;
    Vec3<double> h;
    for (int i = 0; i < 3; ++i) {
      h[i] = slider_height_from_counts(s.encoder_counts[i], actuator_, config_.encoder_offset_m[i]);
    }
    return h;
  }
  /// The measured heights into `h` and the record; false, with the reason
  /// latched, when a height or a given rate is not finite (kStopNonFiniteInput)
  /// or a height is outside the stroke [limits.slider_min, limits.slider_max]
  /// by more than kStrokeMarginCounts encoder counts (kStopStroke: the safety
  /// envelope stops the loop, torque off, on the cycle that measures it).
  bool measure_heights(const SensorFrame& sensors, Vec3<double>& h) {
    h = heights(sensors);
    record_.h_m = h;
    if (!h.allFinite() || (sensors.use_rates && !sensors.hd_m_s.allFinite())) {
      stop_reason_ |= kStopNonFiniteInput;
      return false;
    }
    // A margin of a few counts: encoder rounding and noise around a reference
    // that sits exactly at a stroke end are not a violation.
    for (int i = 0; i < 3; ++i) {
      if (h[i] < config_.limits.slider_min_m - stroke_margin_m_ || h[i] > config_.limits.slider_max_m + stroke_margin_m_) {
        stop_reason_ |= kStopStroke;
        return false;
      }
    }
    return true;
  }
  /// The safety envelope's speed check at run time: an estimated (or
  /// measured) slider speed above limits.slider_speed_max latches kStopSpeed
  /// (torque off on this cycle); false then.
  bool check_speed(const Vec3<double>& hd_m_s) {
    if (!(hd_m_s.cwiseAbs().maxCoeff() <= config_.limits.slider_speed_max_m_s)) {  // NaN too
      stop_reason_ |= kStopSpeed;
      return false;
    }
    return true;
  }
  /// The pre-run speed check of one reference sample: every slider speed of
  /// the reference within limits.slider_speed_max; the reason, or nothing.
  std::optional<std::string> speed_violation(const Vec3<double>& hd_ref) const {
    if (!hd_ref.allFinite()) return std::string("the reference's slider speeds are not finite (check its rates)");
    return over_limit(hd_ref, config_.limits.slider_speed_max_m_s,
                      "the reference moves slider %d at %.4g m/s, above limits.slider_speed_max = %.4g m/s");
  }
  /// The sentence `pattern` (printf arguments: slider number, value, limit;
  /// positional %1$d, %2$g, %3$g to reorder them) for the slider of
  /// `values` with the largest magnitude when it is above `limit`; else nothing.
  static std::optional<std::string> over_limit(const Vec3<double>& values, double limit, const char* pattern) {
    int worst = 0;
    values.cwiseAbs().maxCoeff(&worst);
    if (!(std::abs(values[worst]) > limit)) return std::nullopt;
    char text[160];
    std::snprintf(text, sizeof text, pattern, worst + 1, values[worst], limit);
    return std::string(text);
  }
  /// The run-time stroke check's tolerance, in encoder counts.
  static constexpr double kStrokeMarginCounts = 4;
  /// The tail of every step(): a non-finite force latches kStopNonFiniteOutput
  /// (zero force); otherwise the limiter (saturation, slew, stroke at the
  /// measured h), the motor torque τ = F P / (2π η) (Huang 2025 eq. (56)) and
  /// the record. Returns the command.
  const Vec3<double>& finish_step(Vec3<double> F, const Vec3<double>& h, double dt) {
    if (!F.allFinite()) {
      stop_reason_ |= kStopNonFiniteOutput;
      return output_stopped();
    }
    record_.limit_flags = limiter_.apply(F, h, dt);
    command_ = F;
    record_.force_N = F;
    record_.torque_Nm = torque_per_force_m_ * F;
    record_.stop_reason = stop_reason_;
    return command_;
  }
  /// The pre-run check's sampling, shared by both mechanisms: `check(t)` at
  /// every control instant t = k T of [0, duration]; the first violation it
  /// returns, or nothing.
  template <class CheckAt>
  std::optional<TrajectoryViolation> first_violation(double duration_s, const CheckAt& check) const {
    const double dt = to_seconds(config_.period_ns);
    const auto n = static_cast<long>(std::floor(duration_s / dt + 1e-9));
    for (long k = 0; k <= n; ++k) {
      if (std::optional<TrajectoryViolation> v = check(static_cast<double>(k) * dt)) return v;
    }
    return std::nullopt;
  }
  /// The safety envelope's force check of one reference sample: the slider
  /// forces `F_ref` the controller's model needs to follow the reference
  /// exactly (inverse dynamics of q_d, q̇_d, q̈_d) must be finite and within
  /// limits.force_max, or no law can track it; the reason, or nothing.
  std::optional<std::string> force_violation(const Vec3<double>& F_ref) const {
    if (!F_ref.allFinite()) return std::string("the reference's inverse dynamics is not finite (check its rates)");
    return over_limit(F_ref, config_.limits.force_max_N,
                      "the reference needs %2$.4g N on slider %1$d, above limits.force_max = %3$.4g N");
  }
  /// The safety envelope's stroke check of one reference sample: every slider
  /// height of the reference inside [limits.slider_min, limits.slider_max]
  /// (the run's stroke, which may be narrower than the robot file's); the
  /// reason, or nothing.
  std::optional<std::string> stroke_violation(const Vec3<double>& h_ref) const {
    for (int i = 0; i < 3; ++i) {
      if (h_ref[i] < config_.limits.slider_min_m || h_ref[i] > config_.limits.slider_max_m) {
        char text[160];
        std::snprintf(text, sizeof text, "the reference puts slider %d at h = %.4g m, outside the stroke [%.4g, %.4g] m",
                      i + 1, h_ref[i], config_.limits.slider_min_m, config_.limits.slider_max_m);
        return std::string(text);
      }
    }
    return std::nullopt;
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
  ActuatorParameters<double> actuator_;
  control::ActuatorLimiter limiter_;
  double torque_per_force_m_;
  double stroke_margin_m_;  ///< kStrokeMarginCounts encoder counts, m
  CycleRecord record_{};
  Vec3<double> command_{Vec3<double>::Zero()};
  Nanoseconds t0_ns_{0};
  Nanoseconds previous_ns_{0};
  bool has_previous_{false};
  std::uint16_t stop_reason_{kStopNone};
  std::uint64_t cycle_{0};
};

}  // namespace pkm::rt
