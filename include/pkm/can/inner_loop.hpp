#pragma once
/// \file inner_loop.hpp
/// The drive's own loop in CSP and CSV as the master models it, so that a
/// controller that computes slider forces (PID, computed torque, sliding
/// mode) can run on a drive that takes position or velocity set-points
/// (docs/canopen.md §Modes). The drive closes its loop on its own encoder at
/// each SYNC and holds the resulting force over the period (zero-order hold,
/// the model `pkm drive-sim` plays):
///   CSP  F = kp (h_set − h) − kd ḣ          (0x607A target position)
///   CSV  F = kv (ḣ_set − ḣ)                  (0x60FF target velocity)
/// with h, ḣ the slider position and velocity at the SYNC the set-point is
/// applied. The master sees the position one period earlier (the TPDO of the
/// last SYNC, docs/canopen.md §Cycle), so it predicts ĥ, ḣ̂ at the SYNC of
/// application (SliderPrediction, below) and inverts the law for the force F
/// the controller wants:
///   CSP  h_set = ĥ + (F + kd ḣ̂) / kp
///   CSV  ḣ_set = ḣ̂ + F / kv.
/// The force the drive then produces differs from F by the prediction error —
/// with a constant-acceleration prediction, kp times the change of
/// acceleration over two periods times T² (CSP) or kv times it times T (CSV)
/// — plus one encoder count times kp (CSP) or one count/s times kv (CSV) of
/// rounding; and by however far the real drive's loop is from the model
/// (a cascaded P–PI loop at 8–16 kHz is not a zero-order-hold PD at 1 kHz).
/// O(1), noexcept, no allocation.

namespace pkm::can {

struct InnerLoopModel {
  double kp_N_per_m{0};    ///< CSP position gain, N/m (> 0 for a CSP axis)
  double kd_N_s_per_m{0};  ///< CSP velocity damping, N·s/m (≥ 0)
  double kv_N_s_per_m{0};  ///< CSV velocity gain, N·s/m (> 0 for a CSV axis)

  /// CSP: the slider position set-point, m, that makes the drive produce
  /// `force_N` when the slider is at (h_m, hd_mps) as the set-point is applied.
  double position_setpoint_m(double force_N, double h_m, double hd_mps) const {
    return h_m + (force_N + kd_N_s_per_m * hd_mps) / kp_N_per_m;
  }
  /// CSV: the slider velocity set-point, m/s.
  double velocity_setpoint_mps(double force_N, double hd_mps) const { return hd_mps + force_N / kv_N_s_per_m; }

  /// The drive's side (what `pkm drive-sim` plays): the force for a set-point.
  double csp_force_N(double h_set_m, double h_m, double hd_mps) const {
    return kp_N_per_m * (h_set_m - h_m) - kd_N_s_per_m * hd_mps;
  }
  double csv_force_N(double hd_set_mps, double hd_mps) const { return kv_N_s_per_m * (hd_set_mps - hd_mps); }
};

/// The slider's state at the SYNC a set-point computed now is applied, from
/// the last TPDO positions (constant-acceleration extrapolation). With p₁ the
/// last position, sampled at t₁, and p₀ the one before, Δ earlier, the mean
/// velocity v = (p₁ − p₀)/Δ belongs to t₁ − Δ/2; with a the acceleration (the
/// change of two such velocities over the time between their midpoints), the
/// state H after t₁ is (docs/canopen.md §Modes)
///   ĥ  = p₁ + H (v + a (H + Δ)/2)     (H times the velocity at t₁ + H/2)
///   ḣ̂  = v + a (H + Δ/2).
/// Fresh feedback (the TPDO of the last SYNC) has Δ = H = T: ĥ = p₁ + T (v + a T),
/// ḣ̂ = v + 1.5 a T; a lost TPDO makes H (and the next Δ) 2T. Exact for constant
/// acceleration. O(1), noexcept.
struct SliderPrediction {
  double h_m{0};
  double hd_mps{0};
};
inline SliderPrediction predict_at_application(double p1_m, double v_mps, double a_mps2, double sample_span_s,
                                               double horizon_s) {
  return {p1_m + horizon_s * (v_mps + 0.5 * a_mps2 * (horizon_s + sample_span_s)),
          v_mps + a_mps2 * (horizon_s + 0.5 * sample_span_s)};
}

}  // namespace pkm::can
