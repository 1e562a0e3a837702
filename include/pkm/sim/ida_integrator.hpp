#pragma once
/// \file ida_integrator.hpp
/// Forward dynamics of the 3-PRS as a stabilised index-2 (GGL) DAE integrated
/// by SUNDIALS IDA (docs/forward-dynamics.md):
///
///   ṡ = v + Φ_sᵀ μ,   M(s) v̇ = Q(s, v, F) − Φ_sᵀ λ,   Φ(s) = 0,   Φ_s(s) v = 0,
///
/// y = (s, v, λ, μ) ∈ ℝ¹⁸, λ and μ algebraic and out of the error test, an
/// analytic Jacobian (forward-mode ceres::Jet through the residual, M(s) for ∂/∂v̇), dense
/// LU, consistent start from consistent_state.hpp, slider end stops as roots.
/// The constructor allocates everything (SUNContext, vectors, matrix, solver);
/// initialize() and advance() allocate nothing and never throw.

#include <array>
#include <cstdint>
#include <memory>

#include "pkm/core/types.hpp"
#include "pkm/prs3/model.hpp"
#include "pkm/sim/end_stop.hpp"
#include "pkm/sim/loads.hpp"
#include "pkm/sim/redundant_dynamics.hpp"
#include "pkm/sim/state.hpp"
#include "pkm/sim/status.hpp"

namespace pkm::sim {

/// How a slider's friction is integrated (docs/forward-dynamics.md §6).
enum class SliderMotion : std::uint8_t {
  kSmoothLaw,    ///< friction off, or a smooth (tanh) law: no stick–slip events
  kSlidingUp,    ///< exact law, sliding with σ = +1
  kSlidingDown,  ///< exact law, sliding with σ = −1
  kStuck,        ///< exact law, held at rest by static friction (ḣ = 0)
};

/// The dense solver of IDA's Newton systems (both LU with partial pivoting).
enum class IdaLinearSolver : std::uint8_t {
  kFixedSizeLu,    ///< an 18 × 18 Eigen PartialPivLU behind SUNLinearSolver (default, fastest)
  kSundialsDense,  ///< SUNLinSol_Dense (SUNDIALS' own, any size)
};

struct IdaOptions {
  double rtol{1e-10};
  double atol_position_m{1e-12};    ///< z and hᵢ (scaled per component)
  double atol_angle_rad{1e-12};     ///< α, β
  double atol_velocity{1e-12};      ///< every velocity component (m/s, rad/s)
  long max_steps_per_call{500000};  ///< IDASetMaxNumSteps
  bool slider_end_stop_events{true};  ///< roots hᵢ − slider_min, slider_max − hᵢ (finite limits only)
  /// true: land exactly on every advance() time (IDASetStopTime) — needed when the
  /// held loads change there (a zero-order-hold command). false: step freely and
  /// return the interpolated solution (IDA_NORMAL); right, and much faster, when
  /// every load is a continuous function of time (open-loop batch runs).
  bool stop_at_samples{true};
  /// Re-initialise (IDAReInit with consistent v̇, λ) when the held loads change
  /// between advance() calls; false leaves the jump to IDA's error control.
  bool restart_on_load_change{false};
  /// IDASetDeltaCjLSetup: the iteration matrix ∂F/∂y + c_j ∂F/∂ẏ is re-formed
  /// when c_j (∝ 1/step) has changed by more than this fraction since it was
  /// last formed (SUNDIALS default 0.25); IDA scales the correction for the
  /// stale c_j in between. Larger: fewer Jacobians, more Newton iterations.
  double jacobian_delta_cj{0.25};
  /// Re-use of ∂F/∂y and M(s) between iteration-matrix updates (see
  /// ida_integrator.cpp): at most this far (max |Δs|, m or rad) from where they
  /// were evaluated and this long (s). 0 (default): evaluate them at every
  /// update. Re-use makes Newton converge a little less far within IDA's
  /// tolerance (energy drift ~4 % higher in the tests); held_command_options().
  double jacobian_reuse_distance{0};
  double jacobian_reuse_age_s{2e-2};
  IdaLinearSolver linear_solver{IdaLinearSolver::kFixedSizeLu};
  FrictionSwitch friction{};
  /// Compliant slider end stops at limits.slider_min/max (end_stop.hpp), in
  /// the force balance of the DAE (and its Jacobian, through the Jets).
  EndStopParameters end_stops{};
};

/// IDA tuned for a plant under a 1 kHz zero-order-hold command (the control
/// loop): a consistent restart at every command change (v̇ and λ jump there)
/// and Jacobian re-use across the restarts' small first steps
/// (docs/performance.md: ≈ 8× less work per cycle than the defaults).
inline IdaOptions held_command_options(IdaOptions o = {}) {
  o.restart_on_load_change = true;
  o.jacobian_reuse_distance = 1e-2;
  return o;
}

/// IDA counters (IDAGet*), summed over every (re)initialisation since construction.
struct IdaStats {
  long steps{0};
  long residual_evaluations{0};
  long jacobian_evaluations{0};
  long nonlinear_iterations{0};
  long error_test_failures{0};
  long convergence_failures{0};
  long root_events{0};  ///< slider end-stop crossings reported
  long stick_slip_events{0};      ///< slider mode switches (stop → stick, breakaway, reversal)
  long jacobian_reassemblies{0};  ///< iteration-matrix updates that re-used ∂F/∂y, M(s) (counted in jacobian_evaluations too)
  long restarts{0};     ///< consistent IDAReInit at an input jump (restart_on_load_change) or after a failed step there
  int last_flag{0};      ///< return value of the last IDASolve (IDA_SUCCESS = 0, IDA_TSTOP_RETURN = 1, < 0 error)
};

class IdaIntegrator {
 public:
  /// Builds the IDA memory for `model` (copied). Throws std::runtime_error if
  /// SUNDIALS cannot be set up. Call initialize() before advance().
  explicit IdaIntegrator(const prs3::Model<double>& model, const IdaOptions& options = {});
  ~IdaIntegrator();
  IdaIntegrator(IdaIntegrator&&) noexcept;
  IdaIntegrator& operator=(IdaIntegrator&&) noexcept;
  IdaIntegrator(const IdaIntegrator&) = delete;
  IdaIntegrator& operator=(const IdaIntegrator&) = delete;

  /// Consistent start at q₀, q̇₀ with `loads` held (IDAReInit; no allocation).
  SimStatus initialize(double t0_s, const Vec3<double>& q0, const Vec3<double>& qd0,
                       const AppliedLoads<double>& loads);
  /// Optional time-varying load added to the held one (set at setup).
  void set_load_function(LoadFunction function);
  /// Integrates to exactly t_stop_s (IDASetStopTime) with `held` loads.
  /// kSliderEndStop if a stop was crossed in the step (located as an IDA root,
  /// once per stop and run) or a slider is beyond a stop at t_stop; the
  /// integration still reaches t_stop (the stop is reported, not modelled).
  SimStatus advance(double t_stop_s, const AppliedLoads<double>& held);

  const MechanismState& state() const;
  /// Stick–slip mode of each slider. With an exact (non-smooth) slider law and
  /// friction on, the DAE is integrated event by event: a sliding slider keeps
  /// its σ; when ḣ falls to 0 (an IDA root) it sticks if its holding force is
  /// within breakaway; a stuck slider (ḣ = 0 replaces its force balance)
  /// breaks away when the holding force reaches it; each switch restarts IDA
  /// from a consistent state.
  std::array<SliderMotion, 3> slider_motion() const;
  Vec3<double> lambda() const;  ///< multipliers of Φ (N, generalised force per metre of Φ)
  Vec3<double> mu() const;      ///< GGL velocity-projection multipliers (≈ 0)
  IdaStats stats() const;
  const IdaOptions& options() const;
  /// The last message IDA reported (empty when none); IDA never prints.
  const char* last_error_message() const;
  /// Time of the last slider end-stop crossing located by IDA's root finder (NaN if none).
  double last_event_time() const;
  /// Time of the last stick–slip mode switch (NaN if none).
  double last_stick_slip_time() const;

 /// Implementation detail (SUNDIALS objects, workspaces); not for users.
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pkm::sim
