#pragma once
/// \file control_loop.hpp
/// One control cycle on a clock, independent of the OS: a pure,
/// allocation-free step(sensors, now) → slider forces, in the fixed order
/// read sensors → estimate state → reference → controller → limits → output
/// (the ros2_control read/update/write order; docs/control.md). Firmware and
/// tests drive it with their own clock; the Linux runner drives it from
/// CLOCK_MONOTONIC. Construction validates the configuration and throws
/// std::invalid_argument with the key and the reason; step() never throws.
///
/// The arithmetic of a cycle is the mechanism's controller step in the core
/// (control/prs3_controller.hpp, control/delta_controller.hpp, the same code a
/// firmware image runs in float); this layer adds what a clock and a run need:
/// the reference sampled at the cycle's time, the watchdog, the cycle record,
/// and the pre-run checks of a whole trajectory.
///
/// Safe stop: any non-finite sensor value or controller output, an estimator
/// failure, the stroke or speed envelope (the controller step's reasons), a
/// stall longer than stall_timeout (two calls further apart than that), or
/// request_stop() latches a stop reason (cycle_record.hpp); from then on
/// step() returns zero force (torque off) until start() is called again.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "pkm/control/controller_config.hpp"
#include "pkm/control/controller_signals.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/core/types.hpp"
#include "pkm/rt/cycle_record.hpp"
#include "pkm/rt/plant.hpp"
#include "pkm/rt/time.hpp"

namespace pkm::rt {

using ControllerKind = control::ControllerKind;
using control::needs_task_space_model;

std::string_view to_string(ControllerKind kind);

/// A loop's configuration: the controller step's (control/controller_config.hpp:
/// law, gains, estimator, limits, encoder offsets) and the cycle's.
struct LoopConfig : control::ControllerConfig {
  Nanoseconds period_ns{1'000'000};
  Nanoseconds stall_timeout_ns{10'000'000};  ///< watchdog: > this between steps → safe stop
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
  explicit ControlLoop(const LoopConfig& config) : config_(config) {}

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
    record_ = {};
  }
  /// The sensor frame as the controller step's input, in its scalar. Counts
  /// beyond the INT32 range of CiA 402 0x6064 saturate (far outside any
  /// stroke: the step's stroke check stops on them).
  template <class Scalar>
  static control::ControllerInputTpl<Scalar> controller_input(const SensorFrame& s) {
    control::ControllerInputTpl<Scalar> in;
    for (int i = 0; i < 3; ++i) {
      in.encoder_counts[i] = static_cast<std::int32_t>(
          std::clamp<std::int64_t>(s.encoder_counts[i], std::numeric_limits<std::int32_t>::min(),
                                   std::numeric_limits<std::int32_t>::max()));
    }
    in.use_heights = s.use_heights;
    in.h_m = s.h_m.cast<Scalar>();
    in.use_rates = s.use_rates;
    in.hd_m_s = s.hd_m_s.cast<Scalar>();
    return in;
  }
  /// The controller step's output into the record and the command (in
  /// double); its stop reasons join the loop's.
  template <class Scalar>
  const Vec3<double>& take_output(const control::ControllerOutputTpl<Scalar>& out) {
    stop_reason_ |= out.stop_reason;
    record_.h_m = out.h_m.template cast<double>();
    record_.h_ref_m = out.h_ref_m.template cast<double>();
    record_.q = out.q.template cast<double>();
    record_.error = out.error.template cast<double>();
    record_.surface = out.surface.template cast<double>();
    record_.limit_flags = out.limit_flags;
    record_.force_N = out.force_N.template cast<double>();
    record_.torque_Nm = out.torque_Nm.template cast<double>();
    record_.stop_reason = stop_reason_;
    command_ = out.force_N.template cast<double>();
    return command_;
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
  CycleRecord record_{};
  Vec3<double> command_{Vec3<double>::Zero()};
  Nanoseconds t0_ns_{0};
  Nanoseconds previous_ns_{0};
  bool has_previous_{false};
  std::uint16_t stop_reason_{kStopNone};
  std::uint64_t cycle_{0};
};

}  // namespace pkm::rt
