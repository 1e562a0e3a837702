// SUNDIALS IDA integration of the 3-PRS GGL DAE (docs/forward-dynamics.md §3–§5).
#include "pkm/sim/ida_integrator.hpp"

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <ceres/jet.h>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "pkm/sim/consistent_state.hpp"

namespace pkm::sim {

namespace {

constexpr int kN = 18;  // y = (s, v, λ, μ)
using Jet = ceres::Jet<double, 12>;  // seeds: s (0–5), v (6–11); ∂/∂v̇ = M(s) separately

/// The GGL residual (docs/forward-dynamics.md eq. (F7)):
///   F_s = ṡ − v − Φ_sᵀ μ,  F_v = r(s, v, v̇) + Φ_sᵀ λ,  F_λ = Φ(s),  F_μ = Φ_s v.
/// Stick–slip state of the sliders (docs/forward-dynamics.md §6): off, or per
/// slider the sign σ of its sliding phase (+1 up, −1 down) or 0 while stuck.
struct StickSlip {
  bool enabled{false};
  std::array<int, 3> sign{1, 1, 1};
};

/// Slider friction in the force balance under the stick–slip modes: a sliding
/// slider gets the exact law with its phase's σ; a stuck one has no force-
/// balance row — ḣᵢ = 0 replaces it, and the friction that holds it is what
/// that row would need (stuck_friction()).
template <class Scalar>
void apply_stick_slip(const prs3::Model<Scalar>& model, const Vec6<Scalar>& v, const StickSlip& modes,
                      Eigen::Matrix<Scalar, kN, 1>& F) {
  const auto& law = model.parameters().friction.prismatic;
  for (int i = 0; i < 3; ++i) {
    if (modes.sign[i] == 0) {
      F[9 + i] = v[3 + i];
    } else {
      F[9 + i] += friction_force_with_sign(law, v[3 + i], Scalar(0), Scalar(modes.sign[i]));
    }
  }
}

template <class Scalar>
KinematicsStatus dae_residual(const prs3::Model<Scalar>& model, const Vec6<Scalar>& s, const Vec6<Scalar>& v,
                              const Vec6<double>& sd, const Vec6<Scalar>& vd, const Vec3<double>& lambda,
                              const Vec3<double>& mu, const AppliedLoads<Scalar>& loads, FrictionSwitch friction,
                              const StickSlip& modes, const EndStopParameters& stops, double h_min_m, double h_max_m,
                              RedundantData<Scalar>& data, Eigen::Matrix<Scalar, kN, 1>& F) {
  KinematicsStatus st = compute_redundant_configuration(model, s, data);
  if (st != KinematicsStatus::kOk) return st;
  st = compute_redundant_velocity(model, v, data);
  if (st != KinematicsStatus::kOk) return st;
  const Vec6<Scalar> r = compute_force_balance(model, v, vd, loads, modes.enabled ? FrictionSwitch{} : friction, data);
  const Vec3<Scalar> lam = lambda.template cast<Scalar>();
  const Vec3<Scalar> m = mu.template cast<Scalar>();
  F.template segment<6>(0) = sd.template cast<Scalar>() - v - data.Phi_s.transpose() * m;
  F.template segment<6>(6) = r + data.Phi_s.transpose() * lam;
  if (modes.enabled) {
    apply_stick_slip(model, v, modes, F);
    // A stuck slider's height is held, not projected: the GGL correction Φ_sᵀμ
    // moves only the coordinates that are free.
    for (int i = 0; i < 3; ++i) {
      if (modes.sign[i] == 0) F[3 + i] = Scalar(sd[3 + i]) - v[3 + i];
    }
  }
  // The end stops (end_stop.hpp) push on every slider whose force-balance row
  // is in use (a stuck slider's row is ḣᵢ = 0); r_h has the drive force with
  // a minus sign (redundant_dynamics.hpp), so the stop force enters as −f.
  for (int i = 0; i < 3; ++i) {
    if (modes.enabled && modes.sign[i] == 0) continue;
    F[9 + i] -= end_stop_force(s[3 + i], v[3 + i], h_min_m, h_max_m, stops);
  }
  F.template segment<3>(12) = data.phi;
  F.template segment<3>(15) = data.phi_v;
  return KinematicsStatus::kOk;
}

int ida_residual(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user_data);
int ida_jacobian(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix J,
                 void* user_data, N_Vector, N_Vector, N_Vector);
int ida_roots(sunrealtype t, N_Vector yy, N_Vector yp, sunrealtype* gout, void* user_data);
/// Keeps IDA quiet (no printing on the real-time path); the last message is
/// kept in a fixed buffer for diagnosis (IdaIntegrator::last_error_message).
void ida_quiet_errors(int, const char*, const char*, char* msg, void* user_data) {
  char* buffer = static_cast<char*>(user_data);
  std::size_t n = 0;
  for (; msg != nullptr && msg[n] != '\0' && n + 1 < 256; ++n) buffer[n] = msg[n];
  buffer[n] = '\0';
}

/// IDA's linear solver for the 18 × 18 iteration matrix: LU with partial
/// pivoting on a fixed-size Eigen matrix (unrolled, no heap) behind the
/// SUNLinearSolver interface, as a "direct" solver — IDA then treats it like
/// SUNLinSol_Dense (matrix-based, solution scaled for a stale c_j).
/// SUNDIALS' dense LU is written for any size and here costs more than the
/// residuals and the Jacobian together (docs/performance.md).
struct FixedSizeLu {
  Eigen::Matrix<double, kN, kN> A{};
  Eigen::PartialPivLU<Eigen::Matrix<double, kN, kN>> lu{kN};
  sunindextype last_flag{0};
};
FixedSizeLu& fixed_lu(SUNLinearSolver S) { return *static_cast<FixedSizeLu*>(S->content); }
SUNLinearSolver_Type fixed_lu_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID fixed_lu_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int fixed_lu_initialize(SUNLinearSolver S) {
  fixed_lu(S).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
int fixed_lu_setup(SUNLinearSolver S, SUNMatrix A) {
  FixedSizeLu& c = fixed_lu(S);
  c.A = Eigen::Map<const Eigen::Matrix<double, kN, kN>>(SUNDenseMatrix_Data(A));
  c.lu.compute(c.A);
  // A zero pivot: singular (recoverable, IDA retries with a smaller step).
  const bool singular = !(c.lu.matrixLU().diagonal().cwiseAbs().minCoeff() > 0.0) || !c.lu.matrixLU().allFinite();
  c.last_flag = singular ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
  return static_cast<int>(c.last_flag);
}
int fixed_lu_solve(SUNLinearSolver S, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  FixedSizeLu& c = fixed_lu(S);
  Eigen::Map<Eigen::Matrix<double, kN, 1>>(N_VGetArrayPointer(x)) =
      c.lu.solve(Eigen::Map<const Eigen::Matrix<double, kN, 1>>(N_VGetArrayPointer(b)));
  c.last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
sunindextype fixed_lu_last_flag(SUNLinearSolver S) { return fixed_lu(S).last_flag; }
int fixed_lu_free(SUNLinearSolver S) {
  if (S == nullptr) return SUNLS_SUCCESS;
  delete static_cast<FixedSizeLu*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}
/// Allocates at setup; nullptr on failure.
SUNLinearSolver new_fixed_size_lu(SUNContext context) {
  SUNLinearSolver S = SUNLinSolNewEmpty(context);
  if (S == nullptr) return nullptr;
  S->ops->gettype = fixed_lu_type;
  S->ops->getid = fixed_lu_id;
  S->ops->initialize = fixed_lu_initialize;
  S->ops->setup = fixed_lu_setup;
  S->ops->solve = fixed_lu_solve;
  S->ops->lastflag = fixed_lu_last_flag;
  S->ops->free = fixed_lu_free;
  S->content = new FixedSizeLu();
  return S;
}

}  // namespace

struct IdaIntegrator::Impl {
  prs3::Model<double> model;
  prs3::Model<Jet> model_jet;
  IdaOptions options;
  SUNContext context{nullptr};
  void* ida{nullptr};
  N_Vector y{nullptr}, yp{nullptr}, atol{nullptr}, id{nullptr};
  SUNMatrix A{nullptr};
  SUNLinearSolver LS{nullptr};
  int root_count{0};
  long root_events{0};
  long restarts{0};  // consistent re-initialisations after a failed step (input jumps)
  int last_flag{0};
  int roots_found[9]{};
  bool root_fired[6]{};  // disarmed after its crossing until initialize() (see ida_roots)
  double last_event_t{std::numeric_limits<double>::quiet_NaN()};
  char last_error[256]{};
  bool initialized{false};
  double t{0};          // time of the state in y (the last advance() target)
  double t_reached{0};  // IDA's internal time t_n (free stepping: ≥ t)
  AppliedLoads<double> held{};
  LoadFunction load_function{};
  RedundantData<double> data{};
  RedundantData<Jet> data_jet{};
  StickSlip modes{};           // IdaOptions: exact slider law with stick–slip events
  int end_stop_roots{0};       // 6 when the slider end stops are roots, else 0
  long stick_slip_events{0};
  double last_stick_slip_t{std::numeric_limits<double>::quiet_NaN()};
  MechanismState state{};

  Impl(const prs3::Model<double>& m, const IdaOptions& o) : model(m), model_jet(m.cast<Jet>()), options(o) {}
  ~Impl() {
    if (ida != nullptr) IDAFree(&ida);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    for (N_Vector* v : {&y, &yp, &atol, &id}) {
      if (*v != nullptr) N_VDestroy(*v);
    }
    if (context != nullptr) SUNContext_Free(&context);
  }

  // Jacobian reuse (IdaOptions::jacobian_reuse_*): ∂F/∂y and the M(s) block
  // of ∂F/∂ẏ at the last evaluation, re-assembled with each new c_j.
  Eigen::Matrix<double, kN, kN> dF_dy{Eigen::Matrix<double, kN, kN>::Zero()};
  Mat6<double> M_cached{Mat6<double>::Zero()};
  Vec6<double> s_cached{Vec6<double>::Zero()};
  int contacts_cached{0};  // end_stop_contacts() where dF_dy was evaluated
  double t_cached{0};
  long convergence_failures_cached{-1};
  bool jacobian_cached{false};
  long jacobian_reassemblies{0};

  IdaStats counters_before_reinit{};  // IDA's counters summed over earlier IDAReInit calls

  /// IDA's counters since the last IDAReInit.
  IdaStats ida_counters() const {
    IdaStats c;
    IDAGetNumSteps(ida, &c.steps);
    IDAGetNumResEvals(ida, &c.residual_evaluations);
    IDAGetNumJacEvals(ida, &c.jacobian_evaluations);
    IDAGetNumNonlinSolvIters(ida, &c.nonlinear_iterations);
    IDAGetNumErrTestFails(ida, &c.error_test_failures);
    IDAGetNumNonlinSolvConvFails(ida, &c.convergence_failures);
    return c;
  }
  void accumulate_counters() {
    const IdaStats c = ida_counters();
    IdaStats& b = counters_before_reinit;
    b.steps += c.steps;
    b.residual_evaluations += c.residual_evaluations;
    b.jacobian_evaluations += c.jacobian_evaluations;
    b.nonlinear_iterations += c.nonlinear_iterations;
    b.error_test_failures += c.error_test_failures;
    b.convergence_failures += c.convergence_failures;
  }

  AppliedLoads<double> loads_at(double time) const {
    AppliedLoads<double> loads = held;
    if (load_function) load_function(time, loads);
    return loads;
  }

  /// loads_at(t) with the end-stop forces at slider heights h and rates ḣ
  /// added (end_stop.hpp): what the consistent states (v̇, λ at a restart, the
  /// holding friction of a stuck slider) must balance, as the residual does.
  AppliedLoads<double> loads_with_end_stops(double time, const Vec3<double>& h, const Vec3<double>& hd) const {
    AppliedLoads<double> loads = loads_at(time);
    const prs3::Limits<double>& lim = model.parameters().limits;
    for (int i = 0; i < 3; ++i) {
      loads.slider_force_N[i] += end_stop_force(h[i], hd[i], lim.slider_min_m, lim.slider_max_m, options.end_stops);
    }
    return loads;
  }

  /// loads_at(t) with the end stops at the pose q, rates q̇ (the slider
  /// heights from IK, their rates J_h q̇); loads_at(t) if IK fails there (the
  /// consistent-state solve that follows reports it).
  AppliedLoads<double> loads_with_end_stops_at_pose(double time, const Vec3<double>& q, const Vec3<double>& qd) const {
    prs3::Configuration<double> config;
    Mat3<double> J_h_q;
    if (!options.end_stops.enabled || prs3::compute_inverse_kinematics(model, q, config) != KinematicsStatus::kOk ||
        prs3::compute_slider_jacobian(model, config, J_h_q) != KinematicsStatus::kOk) {
      return loads_at(time);
    }
    return loads_with_end_stops(time, config.h_m, J_h_q * qd);
  }

  /// Which stops a state presses (bit 2i: lower stop of slider i, 2i + 1:
  /// upper): a Jacobian evaluated with one pattern is not reused with another.
  int end_stop_contacts(const double* Y) const {
    const prs3::Limits<double>& lim = model.parameters().limits;
    int mask = 0;
    for (int i = 0; i < 3; ++i) {
      if (Y[3 + i] < lim.slider_min_m) mask |= 1 << (2 * i);
      if (Y[3 + i] > lim.slider_max_m) mask |= 1 << (2 * i + 1);
    }
    return mask;
  }

  void update_state() {
    const double* Y = N_VGetArrayPointer(y);
    const Eigen::Map<const Vec6<double>> s(Y), v(Y + 6);
    state.t_s = t;
    state.q = s.head<3>();
    state.qd = v.head<3>();
    state.h_m = s.tail<3>();
    state.hd_m_s = v.tail<3>();
    if (compute_redundant_configuration(model, Vec6<double>(s), data) != KinematicsStatus::kOk ||
        compute_redundant_velocity(model, Vec6<double>(v), data) != KinematicsStatus::kOk) {
      state.constraint_residual_m = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    state.x_m = data.config.x_m;
    state.y_m = data.config.y_m;
    state.gamma_rad = data.config.gamma_rad;
    state.constraint_residual_m = data.phi.cwiseAbs().maxCoeff();
    state.velocity_residual_m_s = data.phi_v.cwiseAbs().maxCoeff();
    compute_redundant_energy(model, Vec6<double>(v), data, state.kinetic_J, state.potential_J);
  }
};

namespace {

int ida_residual(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user_data) {
  auto& impl = *static_cast<IdaIntegrator::Impl*>(user_data);
  const double* Y = N_VGetArrayPointer(yy);
  const double* YP = N_VGetArrayPointer(yp);
  const Vec6<double> s = Eigen::Map<const Vec6<double>>(Y);
  const Vec6<double> v = Eigen::Map<const Vec6<double>>(Y + 6);
  const Vec3<double> lambda = Eigen::Map<const Vec3<double>>(Y + 12);
  const Vec3<double> mu = Eigen::Map<const Vec3<double>>(Y + 15);
  const Vec6<double> sd = Eigen::Map<const Vec6<double>>(YP);
  const Vec6<double> vd = Eigen::Map<const Vec6<double>>(YP + 6);
  Eigen::Matrix<double, kN, 1> F;
  const auto& lim = impl.model.parameters().limits;
  const KinematicsStatus st =
      dae_residual(impl.model, s, v, sd, vd, lambda, mu, impl.loads_at(t), impl.options.friction, impl.modes,
                   impl.options.end_stops, lim.slider_min_m, lim.slider_max_m, impl.data, F);
  if (st != KinematicsStatus::kOk) return 1;  // recoverable: IDA retries with a smaller step
  Eigen::Map<Eigen::Matrix<double, kN, 1>>(N_VGetArrayPointer(rr)) = F;
  return F.allFinite() ? 0 : 1;
}

/// dF/dy + c_j dF/dẏ, exact (docs/forward-dynamics.md §5):
///  - the s and v columns by forward-mode Jets (12 seeds) through the residual;
///  - the v̇ columns: r is linear in v̇ (the DAE's friction is load-independent,
///    FrictionSwitch), so ∂F_v/∂v̇ = M(s), column k = r(eₖ) − r(0) from six
///    double force balances at the same (s, v) — a third of the cost of seeding v̇;
///  - the λ and μ columns (±Φ_sᵀ) from the Jet values; ∂F_s/∂ṡ = I.
/// Evaluates ∂F/∂y into impl.dF_dy and M(s) into impl.M_cached at (y, ẏ).
bool evaluate_jacobian_parts(IdaIntegrator::Impl& impl, sunrealtype t, const double* Y, const double* YP) {
  Vec6<Jet> s, v, vd;
  for (int k = 0; k < 6; ++k) {
    s[k] = Jet(Y[k], k);
    v[k] = Jet(Y[6 + k], 6 + k);
    vd[k] = Jet(YP[6 + k]);
  }
  const Vec3<double> lambda = Eigen::Map<const Vec3<double>>(Y + 12);
  const Vec3<double> mu = Eigen::Map<const Vec3<double>>(Y + 15);
  const Vec6<double> sd = Eigen::Map<const Vec6<double>>(YP);
  const AppliedLoads<double> loads = impl.loads_at(t);
  Eigen::Matrix<Jet, kN, 1> F;
  const auto& lim = impl.model.parameters().limits;
  if (dae_residual(impl.model_jet, s, v, sd, vd, lambda, mu, loads.cast<Jet>(), impl.options.friction, impl.modes,
                   impl.options.end_stops, lim.slider_min_m, lim.slider_max_m, impl.data_jet, F) !=
      KinematicsStatus::kOk) {
    return false;
  }
  // M(s) at the same (s, v), from the double force balance.
  const Vec6<double> s0 = Eigen::Map<const Vec6<double>>(Y);
  const Vec6<double> v0 = Eigen::Map<const Vec6<double>>(Y + 6);
  if (compute_redundant_configuration(impl.model, s0, impl.data) != KinematicsStatus::kOk ||
      compute_redundant_velocity(impl.model, v0, impl.data) != KinematicsStatus::kOk) {
    return false;
  }
  Vec6<double> r0;
  impl.M_cached = redundant_mass_matrix(impl.model, v0, loads, impl.options.friction, impl.data, r0);
  for (int i = 0; i < 3; ++i) {
    if (impl.modes.enabled && impl.modes.sign[i] == 0) impl.M_cached.row(3 + i).setZero();  // the row is ḣᵢ = 0
  }
  auto& A = impl.dF_dy;
  for (int row = 0; row < kN; ++row) {
    for (int k = 0; k < 12; ++k) A(row, k) = F[row].v[k];
    for (int k = 12; k < kN; ++k) A(row, k) = 0.0;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double phi_s = impl.data_jet.Phi_s(i, j).a;
      A(6 + j, 12 + i) = phi_s;   // ∂F_v/∂λ = Φ_sᵀ
      A(j, 15 + i) = -phi_s;      // ∂F_s/∂μ = −Φ_sᵀ
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (impl.modes.enabled && impl.modes.sign[k] == 0) {  // stuck: ḣ = v, v = 0 (no λ, no μ)
      A.block<1, 3>(9 + k, 12).setZero();
      A.block<1, 3>(3 + k, 15).setZero();
    }
  }
  impl.s_cached = s0;
  impl.contacts_cached = impl.end_stop_contacts(Y);
  impl.t_cached = t;
  impl.jacobian_cached = A.allFinite() && impl.M_cached.allFinite();
  return impl.jacobian_cached;
}

/// The iteration matrix ∂F/∂y + c_j ∂F/∂ẏ, exact at the point where it was
/// last evaluated (docs/forward-dynamics.md §5):
///  - the s and v columns by forward-mode Jets (12 seeds) through the residual;
///  - the v̇ columns: r is linear in v̇ (the DAE's friction is load-independent,
///    FrictionSwitch), so ∂F_v/∂v̇ = M(s), column k = r(eₖ) − r(0) from six
///    double force balances — a third of the cost of seeding v̇ too;
///  - the λ and μ columns (±Φ_sᵀ); ∂F_s/∂ṡ = I.
/// IDA asks for a new matrix whenever c_j (∝ 1/step) changes by 25 %, which at
/// a restart is every step. ∂F/∂y and M(s) depend on the state only, so they
/// are re-used and only re-assembled with the new c_j while the state stays
/// within `jacobian_reuse_distance` of where they were evaluated, for at most
/// `jacobian_reuse_age_s`, and never after a Newton convergence failure —
/// the policy of CVODE's Jacobian-evaluation frequency (modified Newton; the
/// solution's accuracy is IDA's tolerance either way).
int ida_jacobian(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector, SUNMatrix J,
                 void* user_data, N_Vector, N_Vector, N_Vector) {
  auto& impl = *static_cast<IdaIntegrator::Impl*>(user_data);
  const double* Y = N_VGetArrayPointer(yy);
  const double* YP = N_VGetArrayPointer(yp);
  long convergence_failures = 0;
  IDAGetNumNonlinSolvConvFails(impl.ida, &convergence_failures);
  const double moved = (Eigen::Map<const Vec6<double>>(Y) - impl.s_cached).cwiseAbs().maxCoeff();
  const bool reuse = impl.jacobian_cached && convergence_failures == impl.convergence_failures_cached &&
                     moved <= impl.options.jacobian_reuse_distance &&
                     impl.end_stop_contacts(Y) == impl.contacts_cached &&
                     std::abs(t - impl.t_cached) <= impl.options.jacobian_reuse_age_s;
  impl.convergence_failures_cached = convergence_failures;
  if (reuse) {
    ++impl.jacobian_reassemblies;
  } else if (!evaluate_jacobian_parts(impl, t, Y, YP)) {
    return 1;
  }
  Eigen::Map<Eigen::Matrix<double, kN, kN>> Jm(SUNDenseMatrix_Data(J));  // column-major, lda = 18
  Jm = impl.dF_dy;
  Jm.block<6, 6>(6, 6) += cj * impl.M_cached;  // ∂F_v/∂v̇ = M(s)
  for (int k = 0; k < 6; ++k) Jm(k, k) += cj;  // ∂F_s/∂ṡ = I
  return 0;
}

KinematicsStatus consistent_state_with_modes(IdaIntegrator::Impl& m, double t, const Vec3<double>& q,
                                             const Vec3<double>& qd_in, ConsistentState& out, Vec3<double>& f_stuck);

/// The friction each stuck slider needs to stay at rest at the state in Y,
/// from the constrained dynamics there (the KKT system of
/// consistent_state_with_modes) rather than from IDA's ẏ: at rest IDA takes
/// long steps, and its interpolated accelerations are too rough for a
/// breakaway test. Sign convention of friction_force: f > 0 resists upward
/// motion, so a released slider moves toward sign(f). Allocation-free.
bool stuck_friction(IdaIntegrator::Impl& impl, double t, const double* Y, Vec3<double>& f) {
  ConsistentState cs;
  return consistent_state_with_modes(impl, t, Vec3<double>(Y[0], Y[1], Y[2]), Vec3<double>(Y[6], Y[7], Y[8]), cs, f) ==
             KinematicsStatus::kOk &&
         f.allFinite();
}

int ida_roots(sunrealtype t, N_Vector yy, N_Vector, sunrealtype* gout, void* user_data) {
  auto& impl = *static_cast<IdaIntegrator::Impl*>(user_data);
  const double* Y = N_VGetArrayPointer(yy);
  const prs3::Limits<double>& lim = impl.model.parameters().limits;
  // A stop that has fired is disarmed (constant −1): at the root the difference
  // h − limit is zero to the last bit, and IDA's restart check would otherwise
  // see "a root at and very near t" and stop. Whether a slider is beyond its
  // stop is checked after every period instead (advance()).
  if (impl.end_stop_roots > 0) {
    for (int i = 0; i < 3; ++i) {
      gout[2 * i] = impl.root_fired[2 * i] ? -1.0 : Y[3 + i] - lim.slider_min_m;
      gout[2 * i + 1] = impl.root_fired[2 * i + 1] ? -1.0 : lim.slider_max_m - Y[3 + i];
    }
  }
  if (impl.modes.enabled) {
    // Stick–slip (IDASetRootDirection −1 on these): a sliding slider stops when
    // σ ḣ falls through 0; a stuck one breaks away when the friction it needs
    // reaches the breakaway level, F_s − |f| falls through 0.
    double* g = gout + impl.end_stop_roots;
    Vec3<double> f = Vec3<double>::Zero();
    const bool any_stuck = impl.modes.sign[0] == 0 || impl.modes.sign[1] == 0 || impl.modes.sign[2] == 0;
    if (any_stuck && !stuck_friction(impl, t, Y, f)) return 1;
    const double f_s = breakaway_force(impl.model.parameters().friction.prismatic, 0.0);
    for (int i = 0; i < 3; ++i) {
      g[i] = impl.modes.sign[i] == 0 ? f_s - std::abs(f[i]) : impl.modes.sign[i] * Y[9 + i];
    }
  }
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("pkm::sim::IdaIntegrator: ") + what + " failed (" +
                                         std::to_string(flag) + ")");
}
template <class T>
T* check_ptr(T* p, const char* what) {
  if (p == nullptr) throw std::runtime_error(std::string("pkm::sim::IdaIntegrator: ") + what + " returned NULL");
  return p;
}

}  // namespace

IdaIntegrator::IdaIntegrator(const prs3::Model<double>& model, const IdaOptions& options)
    : impl_(std::make_unique<Impl>(model, options)) {
  Impl& m = *impl_;
  if (!(options.jacobian_delta_cj > 0) || !(options.jacobian_reuse_distance >= 0) ||
      !(options.jacobian_reuse_age_s >= 0) || !(options.rtol > 0) || !(options.atol_position_m > 0) || !(options.atol_angle_rad > 0) ||
      !(options.atol_velocity > 0)) {
    throw std::invalid_argument("pkm::sim::IdaIntegrator: rtol and every atol must be > 0 (rtol " +
                                std::to_string(options.rtol) + ")");
  }
  check(SUNContext_Create(nullptr, &m.context), "SUNContext_Create");
  m.y = check_ptr(N_VNew_Serial(kN, m.context), "N_VNew_Serial");
  m.yp = check_ptr(N_VNew_Serial(kN, m.context), "N_VNew_Serial");
  m.atol = check_ptr(N_VNew_Serial(kN, m.context), "N_VNew_Serial");
  m.id = check_ptr(N_VNew_Serial(kN, m.context), "N_VNew_Serial");
  N_VConst(0.0, m.y);
  N_VConst(0.0, m.yp);
  double* a = N_VGetArrayPointer(m.atol);
  double* id = N_VGetArrayPointer(m.id);
  for (int k = 0; k < kN; ++k) {
    id[k] = k < 12 ? 1.0 : 0.0;  // s, v differential; λ, μ algebraic
    a[k] = 1.0;                  // λ, μ: out of the error test (IDASetSuppressAlg)
  }
  a[0] = a[3] = a[4] = a[5] = options.atol_position_m;
  a[1] = a[2] = options.atol_angle_rad;
  for (int k = 6; k < 12; ++k) a[k] = options.atol_velocity;

  m.ida = check_ptr(IDACreate(m.context), "IDACreate");
  check(IDASetErrHandlerFn(m.ida, ida_quiet_errors, m.last_error), "IDASetErrHandlerFn");
  check(IDAInit(m.ida, ida_residual, 0.0, m.y, m.yp), "IDAInit");
  check(IDASVtolerances(m.ida, options.rtol, m.atol), "IDASVtolerances");
  check(IDASetUserData(m.ida, &m), "IDASetUserData");
  check(IDASetId(m.ida, m.id), "IDASetId");
  check(IDASetSuppressAlg(m.ida, SUNTRUE), "IDASetSuppressAlg");
  check(IDASetMaxNumSteps(m.ida, options.max_steps_per_call), "IDASetMaxNumSteps");
  m.A = check_ptr(SUNDenseMatrix(kN, kN, m.context), "SUNDenseMatrix");
  m.LS = options.linear_solver == IdaLinearSolver::kFixedSizeLu
             ? check_ptr(new_fixed_size_lu(m.context), "SUNLinSolNewEmpty")
             : check_ptr(SUNLinSol_Dense(m.y, m.A, m.context), "SUNLinSol_Dense");
  check(IDASetLinearSolver(m.ida, m.LS, m.A), "IDASetLinearSolver");
  check(IDASetJacFn(m.ida, ida_jacobian), "IDASetJacFn");
  check(IDASetDeltaCjLSetup(m.ida, options.jacobian_delta_cj), "IDASetDeltaCjLSetup");
  const prs3::Limits<double>& lim = model.parameters().limits;
  if (options.slider_end_stop_events && std::isfinite(lim.slider_min_m) && std::isfinite(lim.slider_max_m)) {
    m.end_stop_roots = 6;
  }
  // An exact (non-smooth) slider law is integrated event by event: stick–slip.
  const auto& law = model.parameters().friction.prismatic;
  m.modes.enabled = options.friction.slider && law.law != FrictionLaw::kNone && !law.smooth;
  m.root_count = m.end_stop_roots + (m.modes.enabled ? 3 : 0);
  if (m.root_count > 0) {
    check(IDARootInit(m.ida, m.root_count, ida_roots), "IDARootInit");
    check(IDASetNoInactiveRootWarn(m.ida), "IDASetNoInactiveRootWarn");
    int direction[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // end stops: either way
    for (int k = m.end_stop_roots; k < m.root_count; ++k) direction[k] = -1;  // stick–slip: falling through 0
    check(IDASetRootDirection(m.ida, direction), "IDASetRootDirection");
  }
}

IdaIntegrator::~IdaIntegrator() = default;
IdaIntegrator::IdaIntegrator(IdaIntegrator&&) noexcept = default;
IdaIntegrator& IdaIntegrator::operator=(IdaIntegrator&&) noexcept = default;

namespace {
/// IDAReInit at t from a consistent (s, v, v̇, λ), μ = 0; at a restart the
/// first step is chosen from v̇, at the start IDA picks it. Allocation-free.
bool reinit_from(IdaIntegrator::Impl& m, double t, const ConsistentState& cs, bool restart) {
  double* Y = N_VGetArrayPointer(m.y);
  double* YP = N_VGetArrayPointer(m.yp);
  Eigen::Map<Vec6<double>>{Y} = cs.s;
  Eigen::Map<Vec6<double>>(Y + 6) = cs.v;
  Eigen::Map<Vec3<double>>(Y + 12) = cs.lambda;
  Eigen::Map<Vec3<double>>(Y + 15).setZero();  // μ = 0
  Eigen::Map<Vec6<double>>{YP} = cs.v;         // ṡ = v
  Eigen::Map<Vec6<double>>(YP + 6) = cs.vd;
  Eigen::Map<Vec6<double>>(YP + 12).setZero();
  m.t = t;
  m.t_reached = t;
  m.accumulate_counters();  // IDAReInit zeroes IDA's own
  if (IDAReInit(m.ida, t, m.y, m.yp) < 0) return false;
  // IDA restarts at order 1 (backward Euler), whose local error in s is
  // ≈ ½ h² v̇. Its own first-step guess (0.1 % of the distance to the output
  // time) ignores that v̇ is known exactly here; start at half the step whose
  // error meets the tolerance (IDA's masked WRMS norm ≤ 1) instead
  // (docs/forward-dynamics.md §5).
  const double* A = N_VGetArrayPointer(m.atol);
  double sum = 0;
  for (int k = 0; k < 6; ++k) {
    const double w = 1.0 / (m.options.rtol * std::abs(cs.s[k]) + A[k]);
    sum += (w * cs.vd[k]) * (w * cs.vd[k]);
  }
  const double wrms = std::sqrt(sum / kN);
  const double h0 = restart && wrms > 0 && std::isfinite(wrms) ? 0.5 * std::sqrt(2.0 / wrms) : 0.0;  // 0: IDA's guess
  return IDASetInitStep(m.ida, h0) >= 0;
}

/// Consistent (s, v, v̇, λ) at (q, q̇) under the stick–slip modes (§4 and §6):
/// a stuck slider gets ḣᵢ = 0 (q̇ = J_h⁻¹ ḣ with that rate zeroed, the other
/// sliders' rates kept) and v̇ᵢ = 0, whose multiplier is the friction holding
/// it, `f_stuck` (0 for sliding sliders):
///   [M Φ_sᵀ Eᵀ; Φ_s 0 0; E 0 0] [v̇; λ; f] = [−r₀; −Φ̇_s v; 0],
/// r₀ the force balance at v̇ = 0 with each sliding slider's friction (its σ),
/// E the rows e_{3+i}ᵀ of the stuck sliders (identity rows f_i = 0 otherwise).
KinematicsStatus consistent_state_with_modes(IdaIntegrator::Impl& m, double t, const Vec3<double>& q,
                                             const Vec3<double>& qd_in, ConsistentState& out, Vec3<double>& f_stuck) {
  const std::array<bool, 3> stuck{m.modes.sign[0] == 0, m.modes.sign[1] == 0, m.modes.sign[2] == 0};
  const KinematicsStatus st = compute_redundant_start(m.model, q, qd_in, stuck, m.data, out);
  if (st != KinematicsStatus::kOk) return st;
  Vec6<double> r0;
  // The end stops are in the balance (stuck sliders too: the stop carries its
  // share and the holding friction only the rest), as in the residual.
  const AppliedLoads<double> loads =
      m.loads_with_end_stops(t, Vec3<double>(out.s.tail<3>()), Vec3<double>(out.v.tail<3>()));
  const Mat6<double> M = redundant_mass_matrix(m.model, out.v, loads, FrictionSwitch{}, m.data, r0);
  const auto& law = m.model.parameters().friction.prismatic;
  Eigen::Matrix<double, 12, 12> kkt = Eigen::Matrix<double, 12, 12>::Zero();
  Eigen::Matrix<double, 12, 1> rhs = Eigen::Matrix<double, 12, 1>::Zero();
  kkt.topLeftCorner<6, 6>() = M;
  kkt.block<6, 3>(0, 6) = m.data.Phi_s.transpose();
  kkt.block<3, 6>(6, 0) = m.data.Phi_s;
  for (int i = 0; i < 3; ++i) {
    if (m.modes.sign[i] == 0) {
      kkt(3 + i, 9 + i) = 1.0;  // the holding friction acts on slider i
      kkt(9 + i, 3 + i) = 1.0;  // v̇ᵢ = 0
    } else {
      r0[3 + i] += friction_force_with_sign(law, out.v[3 + i], 0.0, double(m.modes.sign[i]));
      kkt(9 + i, 9 + i) = 1.0;  // f_i = 0
    }
  }
  rhs.head<6>() = -r0;
  rhs.segment<3>(6) = -constraint_acceleration_bias(m.model, m.data);
  const Eigen::PartialPivLU<Eigen::Matrix<double, 12, 12>> lu(kkt);
  if (!(std::abs(lu.determinant()) > 0.0) || !std::isfinite(lu.determinant())) {
    return KinematicsStatus::kConstraintSingular;
  }
  const Eigen::Matrix<double, 12, 1> x = lu.solve(rhs);
  out.vd = x.head<6>();
  out.lambda = x.segment<3>(6);
  f_stuck = x.tail<3>();
  return KinematicsStatus::kOk;
}

/// Stick–slip modes at rest-or-moving (q, q̇): a stuck slider whose holding
/// friction would exceed the breakaway level slides toward sign(f); repeated
/// until no slider changes (at most three releases). Then the consistent state.
KinematicsStatus settle_modes(IdaIntegrator::Impl& m, double t, const Vec3<double>& q, const Vec3<double>& qd,
                              ConsistentState& cs) {
  const double f_s = breakaway_force(m.model.parameters().friction.prismatic, 0.0);
  for (int pass = 0; pass < 4; ++pass) {
    Vec3<double> f;
    const KinematicsStatus st = consistent_state_with_modes(m, t, q, qd, cs, f);
    if (st != KinematicsStatus::kOk) return st;
    bool changed = false;
    for (int i = 0; i < 3; ++i) {
      if (m.modes.sign[i] == 0 && std::abs(f[i]) > f_s) {
        m.modes.sign[i] = f[i] > 0 ? 1 : -1;
        changed = true;
      }
    }
    if (!changed) return KinematicsStatus::kOk;
  }
  return KinematicsStatus::kOk;
}

/// A restart at time t from the (s, v) in m.y: v̇, λ from the KKT system for
/// the loads at t (the same construction as initialize()).
bool restart_consistently(IdaIntegrator::Impl& m, double t) {
  const double* Y = N_VGetArrayPointer(m.y);
  const Vec3<double> q(Y[0], Y[1], Y[2]);
  const Vec3<double> qd(Y[6], Y[7], Y[8]);
  ConsistentState cs;
  const KinematicsStatus st = m.modes.enabled
                                  ? settle_modes(m, t, q, qd, cs)
                                  : compute_consistent_state(m.model, q, qd, m.loads_with_end_stops_at_pose(t, q, qd),
                                                             m.options.friction, m.data, cs);
  if (st != KinematicsStatus::kOk) return false;
  return reinit_from(m, t, cs, /*restart=*/true);
}

/// A stick–slip root at t (m.y, m.yp there): a slider that stopped sticks, a
/// stuck one that reached breakaway slides toward its holding force; then the
/// modes settle (a stopped slider pushed beyond breakaway slides on, the other
/// way) and IDA restarts from a consistent state.
bool switch_stick_slip(IdaIntegrator::Impl& m, double t) {
  Vec3<double> f = Vec3<double>::Zero();
  if (!stuck_friction(m, t, N_VGetArrayPointer(m.y), f)) return false;
  for (int i = 0; i < 3; ++i) {
    if (m.roots_found[m.end_stop_roots + i] == 0) continue;
    m.modes.sign[i] = m.modes.sign[i] != 0 ? 0 : (f[i] > 0 ? 1 : -1);
  }
  ++m.stick_slip_events;
  m.last_stick_slip_t = t;
  m.jacobian_cached = false;  // the equations changed
  return restart_consistently(m, t);
}
}  // namespace

SimStatus IdaIntegrator::initialize(double t0_s, const Vec3<double>& q0, const Vec3<double>& qd0,
                                    const AppliedLoads<double>& loads) {
  Impl& m = *impl_;
  m.initialized = false;
  if (!std::isfinite(t0_s) || !q0.allFinite() || !qd0.allFinite()) return SimStatus::kInvalidArgument;
  m.held = loads;
  ConsistentState cs;
  if (m.modes.enabled) {
    // Sliders moving at the start slide their way; those at rest start stuck
    // unless the start needs more than breakaway to hold them.
    prs3::Configuration<double> config;
    Mat3<double> J_h_q;
    if (prs3::compute_inverse_kinematics(m.model, q0, config) != KinematicsStatus::kOk ||
        prs3::compute_slider_jacobian(m.model, config, J_h_q) != KinematicsStatus::kOk) {
      return SimStatus::kInconsistentStart;
    }
    const Vec3<double> hd = J_h_q * qd0;
    for (int i = 0; i < 3; ++i) m.modes.sign[i] = hd[i] > 0 ? 1 : (hd[i] < 0 ? -1 : 0);
    if (settle_modes(m, t0_s, q0, qd0, cs) != KinematicsStatus::kOk) return SimStatus::kInconsistentStart;
    m.jacobian_cached = false;
  } else if (compute_consistent_state(m.model, q0, qd0, m.loads_with_end_stops_at_pose(t0_s, q0, qd0),
                                      m.options.friction, m.data, cs) != KinematicsStatus::kOk) {
    return SimStatus::kInconsistentStart;
  }
  if (!reinit_from(m, t0_s, cs, /*restart=*/false)) return SimStatus::kIntegratorError;
  for (bool& f : m.root_fired) f = false;
  m.t = t0_s;
  m.initialized = true;
  m.update_state();
  return SimStatus::kOk;
}

void IdaIntegrator::set_load_function(LoadFunction function) { impl_->load_function = std::move(function); }


SimStatus IdaIntegrator::advance(double t_stop_s, const AppliedLoads<double>& held) {
  Impl& m = *impl_;
  if (!m.initialized) return SimStatus::kNotInitialized;
  if (!(t_stop_s > m.t) || !held.slider_force_N.allFinite() || !held.wrench.force_W_N.allFinite() ||
      !held.wrench.couple_W_Nm.allFinite()) {
    return SimStatus::kInvalidArgument;
  }
  const bool loads_jump = (held.slider_force_N - m.held.slider_force_N).cwiseAbs().maxCoeff() > 0 ||
                          (held.wrench.force_W_N - m.held.wrench.force_W_N).cwiseAbs().maxCoeff() > 0 ||
                          (held.wrench.couple_W_Nm - m.held.wrench.couple_W_Nm).cwiseAbs().maxCoeff() > 0;
  m.held = held;
  // A held input that changes is a discontinuity in v̇ and λ (s and v stay
  // continuous): restart IDA there with consistent values ("mode switch by
  // IDAReInit") instead of letting the BDF history fail on it.
  if (loads_jump && m.options.restart_on_load_change) {
    if (!restart_consistently(m, m.t)) return SimStatus::kIntegratorError;
    ++m.restarts;
  }
  bool event = false;
  bool restarted = false;
  // A root: an end stop is reported (and disarmed); a stick–slip root switches
  // the slider's mode and restarts IDA there. false: the restart failed.
  auto handle_roots = [&](double t_root) {
    if (IDAGetRootInfo(m.ida, m.roots_found) != IDA_SUCCESS) return false;
    bool stick_slip = false;
    for (int k = 0; k < m.root_count; ++k) {
      if (m.roots_found[k] == 0) continue;
      if (k < m.end_stop_roots) {
        m.root_fired[k] = true;
        event = true;
        ++m.root_events;
        m.last_event_t = t_root;
      } else {
        stick_slip = true;
      }
    }
    if (!stick_slip) return true;
    if (!switch_stick_slip(m, t_root)) return false;
    return !m.options.stop_at_samples || IDASetStopTime(m.ida, t_stop_s) >= 0;
  };
  if (!m.options.stop_at_samples) {
    // Free stepping (every load a continuous function of t): IDA takes its own
    // steps (IDA_ONE_STEP) until its internal time t_n passes t_stop, and the
    // output is its interpolating polynomial there (IDAGetDky) — one cheap
    // evaluation per sample instead of an IDASolve call with its root and
    // output bookkeeping. Several samples usually share one step.
    while (m.t_reached < t_stop_s) {
      sunrealtype t_ret = m.t_reached;
      const int flag = IDASolve(m.ida, t_stop_s, &t_ret, m.y, m.yp, IDA_ONE_STEP);
      m.last_flag = flag;
      if (flag == IDA_ROOT_RETURN) {
        if (!handle_roots(t_ret)) return SimStatus::kIntegratorError;
      } else if (flag < 0) {
        if (!restarted && restart_consistently(m, t_ret)) {  // from the last step reached (see below)
          restarted = true;
          ++m.restarts;
          continue;
        }
        m.t = t_ret;
        m.update_state();
        return SimStatus::kIntegratorError;
      }
      if (IDAGetCurrentTime(m.ida, &t_ret) < 0) return SimStatus::kIntegratorError;
      m.t_reached = t_ret;
    }
    if (IDAGetDky(m.ida, t_stop_s, 0, m.y) < 0 || IDAGetDky(m.ida, t_stop_s, 1, m.yp) < 0) {
      return SimStatus::kIntegratorError;
    }
  }
  if (m.options.stop_at_samples && IDASetStopTime(m.ida, t_stop_s) < 0) return SimStatus::kIntegratorError;
  for (; m.options.stop_at_samples;) {
    sunrealtype t_ret = m.t;
    const int flag = IDASolve(m.ida, t_stop_s, &t_ret, m.y, m.yp, IDA_NORMAL);
    m.t = t_ret;
    m.last_flag = flag;
    if (flag == IDA_ROOT_RETURN) {
      if (!handle_roots(t_ret)) return SimStatus::kIntegratorError;
      if (t_ret < t_stop_s) continue;
      break;
    }
    if (flag < 0) {
      // A held input that jumps (a zero-order-hold command) is a discontinuity:
      // the BDF history no longer fits. Restart once from the state reached,
      // with consistent accelerations and multipliers for the new loads.
      if (!restarted && restart_consistently(m, t_ret) && IDASetStopTime(m.ida, t_stop_s) >= 0) {
        restarted = true;
        ++m.restarts;
        continue;
      }
      m.update_state();
      return SimStatus::kIntegratorError;
    }
    break;  // IDA_SUCCESS / IDA_TSTOP_RETURN
  }
  m.t = t_stop_s;
  if (m.options.stop_at_samples) m.t_reached = t_stop_s;
  m.update_state();
  const double* Y = N_VGetArrayPointer(m.y);
  for (int k = 0; k < 12; ++k) {
    if (!std::isfinite(Y[k])) return SimStatus::kNonFinite;
  }
  if (!std::isfinite(m.state.constraint_residual_m)) return SimStatus::kNonFinite;
  const prs3::Limits<double>& lim = m.model.parameters().limits;
  const bool beyond = (m.state.h_m.array() < lim.slider_min_m).any() || (m.state.h_m.array() > lim.slider_max_m).any();
  return event || beyond ? SimStatus::kSliderEndStop : SimStatus::kOk;
}

const MechanismState& IdaIntegrator::state() const { return impl_->state; }
std::array<SliderMotion, 3> IdaIntegrator::slider_motion() const {
  std::array<SliderMotion, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const int sign = impl_->modes.sign[i];
    out[i] = !impl_->modes.enabled ? SliderMotion::kSmoothLaw
             : sign == 0           ? SliderMotion::kStuck
             : sign > 0            ? SliderMotion::kSlidingUp
                                   : SliderMotion::kSlidingDown;
  }
  return out;
}
Vec3<double> IdaIntegrator::lambda() const {
  return Eigen::Map<const Vec3<double>>(N_VGetArrayPointer(impl_->y) + 12);
}
Vec3<double> IdaIntegrator::mu() const { return Eigen::Map<const Vec3<double>>(N_VGetArrayPointer(impl_->y) + 15); }
const IdaOptions& IdaIntegrator::options() const { return impl_->options; }
const char* IdaIntegrator::last_error_message() const { return impl_->last_error; }
double IdaIntegrator::last_event_time() const { return impl_->last_event_t; }
double IdaIntegrator::last_stick_slip_time() const { return impl_->last_stick_slip_t; }

IdaStats IdaIntegrator::stats() const {
  const Impl& m = *impl_;
  IdaStats s = m.ida_counters();
  const IdaStats& b = m.counters_before_reinit;
  s.steps += b.steps;
  s.residual_evaluations += b.residual_evaluations;
  s.jacobian_evaluations += b.jacobian_evaluations;
  s.nonlinear_iterations += b.nonlinear_iterations;
  s.error_test_failures += b.error_test_failures;
  s.convergence_failures += b.convergence_failures;
  s.root_events = m.root_events;
  s.restarts = m.restarts;
  s.jacobian_reassemblies = m.jacobian_reassemblies;
  s.stick_slip_events = m.stick_slip_events;
  s.last_flag = m.last_flag;
  return s;
}

}  // namespace pkm::sim
