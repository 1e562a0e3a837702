#pragma once
/// \file controller_base.hpp
/// The part of a controller step both mechanisms share (Prs3ControllerTpl,
/// DeltaControllerTpl): encoder counts → slider heights, the safety
/// envelope's run-time checks (non-finite input, stroke, speed), and the tail
/// of every cycle (non-finite output → safe stop, ActuatorLimiter, motor
/// torque, output). A stop reason, once latched, holds until start(): from
/// then on a step returns zero force (torque off). A mechanism's step fills in
/// only the estimate, the model terms and the law (docs/control.md).
/// Allocation-free, never throws, Scalar-templated; no double arithmetic in a
/// float instantiation (docs/firmware.md).

#include <cstdint>

#include "pkm/control/actuator_limits.hpp"
#include "pkm/control/controller_config.hpp"
#include "pkm/control/controller_signals.hpp"
#include "pkm/control/stop_reason.hpp"
#include "pkm/core/actuator.hpp"
#include "pkm/core/types.hpp"

namespace pkm::control {

template <class Scalar>
class ControllerBaseTpl {
 public:
  /// Latches a stop reason (an operator stop, a drive fault, a missed deadline).
  void request_stop(std::uint16_t reason) {
    stop_reason_ |= reason;
    output_.stop_reason = stop_reason_;
  }
  bool stopped() const { return stop_reason_ != kStopNone; }
  std::uint16_t stop_reason() const { return stop_reason_; }
  /// The last step's output (zero force in safe stop).
  const ControllerOutputTpl<Scalar>& output() const { return output_; }
  const ControllerConfigTpl<Scalar>& config() const { return config_; }

  /// h from the input: the heights given, or the encoder counts through the
  /// controller model's actuator and the configured offsets,
  /// h = counts · P / counts_per_rev + offset (core/actuator.hpp).
  Vec3<Scalar> heights(const ControllerInputTpl<Scalar>& in) const {
    if (in.use_heights) return in.h_m;
    Vec3<Scalar> h;
    for (int i = 0; i < 3; ++i) {
      h[i] = static_cast<Scalar>(in.encoder_counts[i]) * actuator_.screw_lead_m / actuator_.encoder_counts_per_rev +
             config_.encoder_offset_m[i];
    }
    return h;
  }

 protected:
  /// `actuator`: the controller model's actuator block (counts → h, F → τ).
  ControllerBaseTpl(const ControllerConfigTpl<Scalar>& config, const ActuatorParameters<Scalar>& actuator)
      : config_(config), actuator_(actuator), limiter_(config.limits),
        torque_per_force_m_(pkm::torque_per_force_m(actuator)),
        stroke_margin_m_(kStrokeMarginCounts * metres_per_count(actuator)) {}

  /// start(): running again, limiter and output cleared.
  void reset_common() {
    stop_reason_ = kStopNone;
    limiter_.reset();
    output_ = {};
  }
  /// The head of every step: the per-cycle output fields cleared.
  void begin_cycle() {
    output_.limit_flags = 0;
    output_.surface.setZero();
  }
  /// The measured heights into `h` and the output; false, with the reason
  /// latched, when a height or a given rate is not finite (kStopNonFiniteInput)
  /// or a height is outside the stroke [limits.slider_min, limits.slider_max]
  /// by more than kStrokeMarginCounts encoder counts (kStopStroke: the safety
  /// envelope stops the loop, torque off, on the cycle that measures it).
  bool measure_heights(const ControllerInputTpl<Scalar>& in, Vec3<Scalar>& h) {
    h = heights(in);
    output_.h_m = h;
    if (!h.allFinite() || (in.use_rates && !in.hd_m_s.allFinite())) {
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
  /// The safety envelope's speed check: an estimated (or measured) slider
  /// speed above limits.slider_speed_max latches kStopSpeed (torque off on
  /// this cycle); false then.
  bool check_speed(const Vec3<Scalar>& hd_m_s) {
    if (!(hd_m_s.cwiseAbs().maxCoeff() <= config_.limits.slider_speed_max_m_s)) {  // NaN too
      stop_reason_ |= kStopSpeed;
      return false;
    }
    return true;
  }
  /// The tail of every step: a non-finite force latches kStopNonFiniteOutput
  /// (zero force); otherwise the limiter (saturation, slew, stroke at the
  /// measured h), the motor torque τ = F P / (2π η) (Huang 2025 eq. (56)) and
  /// the output.
  const ControllerOutputTpl<Scalar>& finish_step(Vec3<Scalar> F, const Vec3<Scalar>& h, Scalar dt) {
    if (!F.allFinite()) {
      stop_reason_ |= kStopNonFiniteOutput;
      return output_stopped();
    }
    output_.limit_flags = limiter_.apply(F, h, dt);
    output_.force_N = F;
    output_.torque_Nm = torque_per_force_m_ * F;
    output_.stop_reason = stop_reason_;
    return output_;
  }
  /// Safe stop output: zero force and torque; the output keeps the stop reason.
  const ControllerOutputTpl<Scalar>& output_stopped() {
    output_.force_N.setZero();
    output_.torque_Nm.setZero();
    output_.stop_reason = stop_reason_;
    return output_;
  }

  /// The run-time stroke check's tolerance, in encoder counts.
  static constexpr Scalar kStrokeMarginCounts = Scalar(4);

  ControllerConfigTpl<Scalar> config_;
  ActuatorParameters<Scalar> actuator_;
  ActuatorLimiterTpl<Scalar> limiter_;
  Scalar torque_per_force_m_;
  Scalar stroke_margin_m_;  ///< kStrokeMarginCounts encoder counts, m
  ControllerOutputTpl<Scalar> output_{};
  std::uint16_t stop_reason_{kStopNone};
};

}  // namespace pkm::control
