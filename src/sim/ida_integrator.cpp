// SUNDIALS IDA integration of the 3-PRS GGL DAE (docs/forward-dynamics.md §3–§5).
#include "pkm/sim/ida_integrator.hpp"

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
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
using Jet = ceres::Jet<double, 18>;  // seeds: s (0–5), v (6–11), v̇ (12–17)

/// The GGL residual (docs/forward-dynamics.md eq. (F7)):
///   F_s = ṡ − v − Φ_sᵀ μ,  F_v = r(s, v, v̇) + Φ_sᵀ λ,  F_λ = Φ(s),  F_μ = Φ_s v.
template <class Scalar>
KinematicsStatus dae_residual(const prs3::Model<Scalar>& model, const Vec6<Scalar>& s, const Vec6<Scalar>& v,
                              const Vec6<double>& sd, const Vec6<Scalar>& vd, const Vec3<double>& lambda,
                              const Vec3<double>& mu, const AppliedLoads<Scalar>& loads, FrictionSwitch friction,
                              RedundantData<Scalar>& data, Eigen::Matrix<Scalar, kN, 1>& F) {
  KinematicsStatus st = compute_redundant_configuration(model, s, data);
  if (st != KinematicsStatus::kOk) return st;
  st = compute_redundant_velocity(model, v, data);
  if (st != KinematicsStatus::kOk) return st;
  const Vec6<Scalar> r = compute_force_balance(model, v, vd, loads, friction, data);
  const Vec3<Scalar> lam = lambda.template cast<Scalar>();
  const Vec3<Scalar> m = mu.template cast<Scalar>();
  F.template segment<6>(0) = sd.template cast<Scalar>() - v - data.Phi_s.transpose() * m;
  F.template segment<6>(6) = r + data.Phi_s.transpose() * lam;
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
  int roots_found[6]{};
  bool root_fired[6]{};  // disarmed after its crossing until initialize() (see ida_roots)
  double last_event_t{std::numeric_limits<double>::quiet_NaN()};
  char last_error[256]{};
  bool initialized{false};
  double t{0};
  AppliedLoads<double> held{};
  LoadFunction load_function{};
  RedundantData<double> data{};
  RedundantData<Jet> data_jet{};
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

  AppliedLoads<double> loads_at(double time) const {
    AppliedLoads<double> loads = held;
    if (load_function) load_function(time, loads);
    return loads;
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
  const KinematicsStatus st = dae_residual(impl.model, s, v, sd, vd, lambda, mu, impl.loads_at(t),
                                           impl.options.friction, impl.data, F);
  if (st != KinematicsStatus::kOk) return 1;  // recoverable: IDA retries with a smaller step
  Eigen::Map<Eigen::Matrix<double, kN, 1>>(N_VGetArrayPointer(rr)) = F;
  return F.allFinite() ? 0 : 1;
}

/// dF/dy + c_j dF/dẏ: the s, v and v̇ blocks by forward-mode Jets through the
/// residual (exact), the λ and μ columns (±Φ_sᵀ) from the Jet values.
int ida_jacobian(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector, SUNMatrix J,
                 void* user_data, N_Vector, N_Vector, N_Vector) {
  auto& impl = *static_cast<IdaIntegrator::Impl*>(user_data);
  const double* Y = N_VGetArrayPointer(yy);
  const double* YP = N_VGetArrayPointer(yp);
  Vec6<Jet> s, v, vd;
  for (int k = 0; k < 6; ++k) {
    s[k] = Jet(Y[k], k);
    v[k] = Jet(Y[6 + k], 6 + k);
    vd[k] = Jet(YP[6 + k], 12 + k);
  }
  const Vec3<double> lambda = Eigen::Map<const Vec3<double>>(Y + 12);
  const Vec3<double> mu = Eigen::Map<const Vec3<double>>(Y + 15);
  const Vec6<double> sd = Eigen::Map<const Vec6<double>>(YP);
  Eigen::Matrix<Jet, kN, 1> F;
  const KinematicsStatus st = dae_residual(impl.model_jet, s, v, sd, vd, lambda, mu,
                                           impl.loads_at(t).cast<Jet>(), impl.options.friction, impl.data_jet, F);
  if (st != KinematicsStatus::kOk) return 1;
  Eigen::Map<Eigen::Matrix<double, kN, kN>> Jm(SUNDenseMatrix_Data(J));  // column-major, lda = 18
  for (int row = 0; row < kN; ++row) {
    for (int k = 0; k < 6; ++k) {
      Jm(row, k) = F[row].v[k];
      Jm(row, 6 + k) = F[row].v[6 + k] + cj * F[row].v[12 + k];
    }
    for (int k = 12; k < kN; ++k) Jm(row, k) = 0.0;
  }
  for (int k = 0; k < 6; ++k) Jm(k, k) += cj;  // ∂F_s/∂ṡ = I
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double phi_s = impl.data_jet.Phi_s(i, j).a;
      Jm(6 + j, 12 + i) = phi_s;   // ∂F_v/∂λ = Φ_sᵀ
      Jm(j, 15 + i) = -phi_s;      // ∂F_s/∂μ = −Φ_sᵀ
    }
  }
  return Jm.allFinite() ? 0 : 1;
}

int ida_roots(sunrealtype, N_Vector yy, N_Vector, sunrealtype* gout, void* user_data) {
  const auto& impl = *static_cast<IdaIntegrator::Impl*>(user_data);
  const double* Y = N_VGetArrayPointer(yy);
  const prs3::Limits<double>& lim = impl.model.parameters().limits;
  // A stop that has fired is disarmed (constant −1): at the root the difference
  // h − limit is zero to the last bit, and IDA's restart check would otherwise
  // see "a root at and very near t" and stop. Whether a slider is beyond its
  // stop is checked after every period instead (advance()).
  for (int i = 0; i < 3; ++i) {
    gout[2 * i] = impl.root_fired[2 * i] ? -1.0 : Y[3 + i] - lim.slider_min_m;
    gout[2 * i + 1] = impl.root_fired[2 * i + 1] ? -1.0 : lim.slider_max_m - Y[3 + i];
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
  if (!(options.rtol > 0) || !(options.atol_position_m > 0) || !(options.atol_angle_rad > 0) ||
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
  m.LS = check_ptr(SUNLinSol_Dense(m.y, m.A, m.context), "SUNLinSol_Dense");
  check(IDASetLinearSolver(m.ida, m.LS, m.A), "IDASetLinearSolver");
  check(IDASetJacFn(m.ida, ida_jacobian), "IDASetJacFn");
  const prs3::Limits<double>& lim = model.parameters().limits;
  if (options.slider_end_stop_events && std::isfinite(lim.slider_min_m) && std::isfinite(lim.slider_max_m)) {
    m.root_count = 6;
    check(IDARootInit(m.ida, m.root_count, ida_roots), "IDARootInit");
    check(IDASetNoInactiveRootWarn(m.ida), "IDASetNoInactiveRootWarn");
  }
}

IdaIntegrator::~IdaIntegrator() = default;
IdaIntegrator::IdaIntegrator(IdaIntegrator&&) noexcept = default;
IdaIntegrator& IdaIntegrator::operator=(IdaIntegrator&&) noexcept = default;

SimStatus IdaIntegrator::initialize(double t0_s, const Vec3<double>& q0, const Vec3<double>& qd0,
                                    const AppliedLoads<double>& loads) {
  Impl& m = *impl_;
  m.initialized = false;
  if (!std::isfinite(t0_s) || !q0.allFinite() || !qd0.allFinite()) return SimStatus::kInvalidArgument;
  m.held = loads;
  ConsistentState cs;
  if (compute_consistent_state(m.model, q0, qd0, m.loads_at(t0_s), m.options.friction, m.data, cs) !=
      KinematicsStatus::kOk) {
    return SimStatus::kInconsistentStart;
  }
  double* Y = N_VGetArrayPointer(m.y);
  double* YP = N_VGetArrayPointer(m.yp);
  Eigen::Map<Vec6<double>>{Y} = cs.s;
  Eigen::Map<Vec6<double>>(Y + 6) = cs.v;
  Eigen::Map<Vec3<double>>(Y + 12) = cs.lambda;
  Eigen::Map<Vec3<double>>(Y + 15).setZero();  // μ₀ = 0
  Eigen::Map<Vec6<double>>{YP} = cs.v;         // ṡ₀ = v₀
  Eigen::Map<Vec6<double>>(YP + 6) = cs.vd;
  Eigen::Map<Vec6<double>>(YP + 12).setZero();
  if (IDAReInit(m.ida, t0_s, m.y, m.yp) < 0) return SimStatus::kIntegratorError;
  for (bool& f : m.root_fired) f = false;
  m.t = t0_s;
  m.initialized = true;
  m.update_state();
  return SimStatus::kOk;
}

void IdaIntegrator::set_load_function(LoadFunction function) { impl_->load_function = std::move(function); }

namespace {
/// IDAReInit at time t from the (s, v) in m.y: v̇, λ from the KKT system for the
/// loads at t, μ = 0 (the same construction as initialize()). Allocation-free.
bool restart_consistently(IdaIntegrator::Impl& m, double t) {
  const double* Y = N_VGetArrayPointer(m.y);
  const Vec3<double> q(Y[0], Y[1], Y[2]);
  const Vec3<double> qd(Y[6], Y[7], Y[8]);
  ConsistentState cs;
  if (compute_consistent_state(m.model, q, qd, m.loads_at(t), m.options.friction, m.data, cs) !=
      KinematicsStatus::kOk) {
    return false;
  }
  double* Yw = N_VGetArrayPointer(m.y);
  double* YP = N_VGetArrayPointer(m.yp);
  Eigen::Map<Vec6<double>>{Yw} = cs.s;
  Eigen::Map<Vec6<double>>(Yw + 6) = cs.v;
  Eigen::Map<Vec3<double>>(Yw + 12) = cs.lambda;
  Eigen::Map<Vec3<double>>(Yw + 15).setZero();
  Eigen::Map<Vec6<double>>{YP} = cs.v;
  Eigen::Map<Vec6<double>>(YP + 6) = cs.vd;
  Eigen::Map<Vec6<double>>(YP + 12).setZero();
  m.t = t;
  return IDAReInit(m.ida, t, m.y, m.yp) >= 0;
}
}  // namespace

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
  if (m.options.stop_at_samples && IDASetStopTime(m.ida, t_stop_s) < 0) return SimStatus::kIntegratorError;
  bool event = false;
  bool restarted = false;
  for (;;) {
    sunrealtype t_ret = m.t;
    const int flag = IDASolve(m.ida, t_stop_s, &t_ret, m.y, m.yp, IDA_NORMAL);
    m.t = t_ret;
    m.last_flag = flag;
    if (flag == IDA_ROOT_RETURN) {
      event = true;
      ++m.root_events;
      m.last_event_t = t_ret;
      if (IDAGetRootInfo(m.ida, m.roots_found) == IDA_SUCCESS) {
        for (int k = 0; k < m.root_count; ++k) {
          if (m.roots_found[k] != 0) m.root_fired[k] = true;
        }
      }
      if (t_ret < t_stop_s) continue;
      break;
    }
    if (flag < 0) {
      // A held input that jumps (a zero-order-hold command) is a discontinuity:
      // the BDF history no longer fits. Restart once from the state reached,
      // with consistent accelerations and multipliers for the new loads.
      if (!restarted && restart_consistently(m, t_ret)) {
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
Vec3<double> IdaIntegrator::lambda() const {
  return Eigen::Map<const Vec3<double>>(N_VGetArrayPointer(impl_->y) + 12);
}
Vec3<double> IdaIntegrator::mu() const { return Eigen::Map<const Vec3<double>>(N_VGetArrayPointer(impl_->y) + 15); }
const IdaOptions& IdaIntegrator::options() const { return impl_->options; }
const char* IdaIntegrator::last_error_message() const { return impl_->last_error; }
double IdaIntegrator::last_event_time() const { return impl_->last_event_t; }

IdaStats IdaIntegrator::stats() const {
  IdaStats s;
  void* ida = impl_->ida;
  IDAGetNumSteps(ida, &s.steps);
  IDAGetNumResEvals(ida, &s.residual_evaluations);
  IDAGetNumJacEvals(ida, &s.jacobian_evaluations);
  IDAGetNumNonlinSolvIters(ida, &s.nonlinear_iterations);
  IDAGetNumErrTestFails(ida, &s.error_test_failures);
  IDAGetNumNonlinSolvConvFails(ida, &s.convergence_failures);
  s.root_events = impl_->root_events;
  s.restarts = impl_->restarts;
  s.last_flag = impl_->last_flag;
  return s;
}

}  // namespace pkm::sim
