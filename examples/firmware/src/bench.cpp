/// \file bench.cpp
/// Instruction counts per call of the controller's building blocks, in the
/// image's scalar (docs/firmware.md, "Code size, stack and instruction
/// counts"): inverse kinematics, warm-started forward kinematics, the
/// dynamics terms, the FL + ISMC update (sliding-mode outer law + feedback
/// linearising forces) and the whole controller step.
///
/// Method: CMSDK APB timer 0 (a 32-bit down-counter at the 25 MHz APB clock,
/// QEMU's virtual clock) read around N calls. Under QEMU `-icount shift=0`
/// every instruction advances virtual time by exactly 1 ns, so one timer tick
/// is 40 instructions and N calls resolve to 40/N instructions. These are
/// instruction counts, not cycles: QEMU models no pipeline, cache or wait
/// state. A calibration block of a known instruction count checks the
/// conversion on every run.
#include <cstdint>

#include "board.hpp"
#include "controller.hpp"
#include "controller_state.hpp"
#include "format.hpp"
#include "pkm/control/feedback_linearization.hpp"
#include "pkm/control/sliding_mode.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/forward_kinematics.hpp"
#include "pkm/prs3/inverse_kinematics.hpp"
#include "run_config.hpp"
#include "semihosting.hpp"

#ifndef PKM_FW_TARGET
#define PKM_FW_TARGET "unknown"
#endif

namespace {

using Scalar = fw::ControlScalar;
using pkm::Vec3;
namespace run = pkm_fw_run;

constexpr int kCalls = 200;
constexpr std::uint32_t kInstructionsPerTick = 1'000'000'000u / fw::kSystemClockHz;

/// Keeps the compiler from hoisting a call out of the loop or dropping it.
template <class T>
inline void keep(T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

/// Timer ticks of `n` runs of `f`, as instructions (valid under -icount shift=0).
template <class F>
std::uint64_t instructions(int n, F&& f) {
  const std::uint32_t t0 = fw::timer_now();
  for (int i = 0; i < n; ++i) f();
  const std::uint32_t t1 = fw::timer_now();
  return std::uint64_t{t0 - t1} * kInstructionsPerTick;
}

std::uint64_t g_loop_overhead = 0;  ///< an empty loop of kCalls, instructions

void report(const char* name, std::uint64_t total, const char* status, int iterations = -1) {
  const std::uint64_t net = total > g_loop_overhead ? total - g_loop_overhead : 0;
  fw::Line<256> l;
  l.text("PKM-FW bench").key("name").text(name).key("target").text(PKM_FW_TARGET);
  l.key("scalar").text(fw::controller_scalar_name()).key("calls").integer(kCalls);
  l.key("instructions_per_call").unsigned_integer((net + kCalls / 2) / kCalls).key("status").text(status);
  if (iterations >= 0) l.key("iterations").integer(iterations);
  fw::semihost_write0(l.text("\n").c_str());
}

const char* name_of(pkm::KinematicsStatus s) {
  return s == pkm::KinematicsStatus::kOk ? "ok" : "failed";
}

/// 4000 NOPs (`.rept`), a known instruction count for the calibration line.
__attribute__((noinline)) void nop_block() { asm volatile(".rept 4000\n nop\n .endr" ::: "memory"); }

}  // namespace

int main() {
  fw::start_free_running_timer();
  {
    // Calibration: 10 calls of nop_block = 40 000 NOPs + 10 × (call, return, loop).
    const std::uint64_t n = instructions(10, [] { nop_block(); });
    fw::Line<160> l;
    l.text("PKM-FW calibration").key("expected_instructions").integer(40000).key("measured_instructions");
    fw::semihost_write0(l.unsigned_integer(n).text("\n").c_str());
  }
  g_loop_overhead = instructions(kCalls, [] { asm volatile("" ::: "memory"); });

  fw::controller_setup();
  const fw::ControllerState& s = fw::controller_state();
  const pkm::prs3::Model<Scalar>& model = s.model;

  // A pose of the run's reference halfway through, and the one a period before
  // (the warm start of the estimator's FK).
  const double t_mid = 0.5 * run::kDurationS;
  const pkm::control::TrajectorySample ref_d = run::kTrajectory.sample(t_mid);
  const pkm::control::TrajectorySample prev_d = run::kTrajectory.sample(t_mid - 1.0 / run::kRateHz);
  pkm::control::TrajectorySampleTpl<Scalar> ref = ref_d.cast<Scalar>();
  ref.q += s.trajectory_offset;
  Vec3<Scalar> q_prev = (prev_d.q + run::kTrajectoryOffset).cast<Scalar>();
  Vec3<Scalar> q = ref.q, qd = ref.qd;
  keep(q);
  keep(qd);

  pkm::prs3::Configuration<Scalar> config;
  pkm::KinematicsStatus ik = pkm::KinematicsStatus::kOk;
  report("ik", instructions(kCalls, [&] {
           ik = pkm::prs3::compute_inverse_kinematics(model, q, config);
           keep(config);
         }),
         name_of(ik));

  // Heights of the pose from double IK on the same model (what the encoders would say).
  const pkm::prs3::Model<double> model_d(run::kControllerRobot);
  pkm::prs3::Configuration<double> config_d;
  (void)pkm::prs3::compute_inverse_kinematics(model_d, (ref_d.q + run::kTrajectoryOffset).eval(), config_d);
  Vec3<Scalar> h = config_d.h_m.cast<Scalar>();
  keep(h);
  pkm::Mat3<Scalar> J;
  auto fk = pkm::prs3::compute_forward_kinematics(model, h, q_prev, config, J);
  report("fk_warm", instructions(kCalls, [&] {
           fk = pkm::prs3::compute_forward_kinematics(model, h, q_prev, config, J);
           keep(config);
         }),
         name_of(fk.status), fk.iterations);

  pkm::prs3::DynamicsData<Scalar> data;
  pkm::KinematicsStatus dyn = pkm::KinematicsStatus::kOk;
  report("dynamics_terms", instructions(kCalls, [&] {
           dyn = pkm::prs3::compute_dynamics_terms(model, q, qd, data);
           keep(data);
         }),
         name_of(dyn));

  pkm::control::SlidingModeOuterLoopTpl<Scalar> smc(run::kController.sliding_mode.cast<Scalar>());
  const Scalar dt = s.period_s;
  Vec3<Scalar> q_meas = q + Vec3<Scalar>::Constant(Scalar(1e-4)), F;
  keep(q_meas);
  report("fl_ismc_update", instructions(kCalls, [&] {
           const Vec3<Scalar> v = smc.update(q_meas, qd, ref.q, ref.qd, ref.qdd, dt);
           F = pkm::control::feedback_linearizing_forces(data, v);
           keep(F);
         }),
         "ok");

  // The whole step on the encoder counts of the pose, from a start there.
  std::array<std::int32_t, 3> counts{};
  const pkm::ActuatorParameters<double>& a = run::kControllerRobot.actuator;
  for (int i = 0; i < 3; ++i) counts[i] = static_cast<std::int32_t>(pkm::encoder_counts_from_height(config_d.h_m[i], a));
  const std::uint16_t started = fw::controller_start(counts);
  const auto k0 = static_cast<std::uint32_t>(t_mid * run::kRateHz);
  std::uint32_t k = k0;
  fw::ControlOutput out{};
  report("controller_step", instructions(kCalls, [&] {
           out = fw::controller_step(counts, k++);
           keep(out);
         }),
         started == 0 && out.stop_reason == 0 ? "ok" : "stopped");
  return 0;
}
