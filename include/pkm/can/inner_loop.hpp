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
/// applied. The master sees h and ḣ one period earlier (the TPDO of the last
/// SYNC, docs/canopen.md §Cycle), so it predicts them one period on,
///   ĥ = h + ḣ T,  ḣ̂ = ḣ,
/// and inverts the law for the force F the controller wants:
///   CSP  h_set = ĥ + (F + kd ḣ̂) / kp
///   CSV  ḣ_set = ḣ̂ + F / kv.
/// The force the drive then produces differs from F by the prediction error:
/// kp ½ a T² + kd a T (CSP) or kv a T (CSV) for a slider acceleration a, plus
/// one encoder count times kp (CSP) or one count/s times kv (CSV) of
/// rounding; and by however far the real drive's loop is from the model
/// (a cascaded P–PI loop at 8–16 kHz is not a zero-order-hold PD at 1 kHz).
/// O(1), noexcept, no allocation.

#include <cmath>

namespace pkm::can {

struct InnerLoopModel {
  double kp_N_per_m{0};    ///< CSP position gain, N/m (> 0 for a CSP axis)
  double kd_N_s_per_m{0};  ///< CSP velocity damping, N·s/m (≥ 0)
  double kv_N_s_per_m{0};  ///< CSV velocity gain, N·s/m (> 0 for a CSV axis)

  /// CSP: the slider position set-point, m, that makes the drive produce
  /// `force_N` one period (`period_s`) after the state (h_m, hd_mps) was sampled.
  double position_setpoint_m(double force_N, double h_m, double hd_mps, double period_s) const {
    const double h_next = h_m + hd_mps * period_s;
    return h_next + (force_N + kd_N_s_per_m * hd_mps) / kp_N_per_m;
  }
  /// CSV: the slider velocity set-point, m/s.
  double velocity_setpoint_mps(double force_N, double hd_mps) const { return hd_mps + force_N / kv_N_s_per_m; }

  /// The drive's side (what `pkm drive-sim` plays): the force for a set-point.
  double csp_force_N(double h_set_m, double h_m, double hd_mps) const {
    return kp_N_per_m * (h_set_m - h_m) - kd_N_s_per_m * hd_mps;
  }
  double csv_force_N(double hd_set_mps, double hd_mps) const { return kv_N_s_per_m * (hd_set_mps - hd_mps); }
};

}  // namespace pkm::can
