/// \file main.cpp
/// The closed loop on the target: a 1 kHz SysTick interrupt runs the
/// controller step on the encoder counts and writes the slider forces (the
/// three hooks a real machine replaces: read_encoders, write_drives and the
/// clock, README.md); thread mode plays the machine — the simulated plant of
/// plant.cpp advances one period with the forces written — and gathers the
/// tracking statistics (rt::TrackingSummary, the host run's). At the end a
/// semihosting line per topic, `PKM-FW <topic> key=value …`, and the exit
/// status: 0 when the run completed without a safe stop, a plant failure or
/// a missed tick.
#include <array>
#include <cstdint>

#include "board.hpp"
#include "controller.hpp"
#include "format.hpp"
#include "pkm/control/trajectory.hpp"
#include "pkm/rt/cycle_record.hpp"
#include "pkm/rt/tracking_summary.hpp"
#include "plant.hpp"
#include "run_config.hpp"
#include "semihosting.hpp"

#ifndef PKM_FW_TARGET
#define PKM_FW_TARGET "unknown"
#endif
#ifndef PKM_FW_BOARD
#define PKM_FW_BOARD "unknown"
#endif

namespace {

namespace run = pkm_fw_run;

/// The simulated run's length: the run file's, or PKM_FW_DURATION_S (a
/// shorter run when emulation is slow; compare the host over the same time).
#ifdef PKM_FW_DURATION_S
constexpr double kDurationS = PKM_FW_DURATION_S;
#else
constexpr double kDurationS = run::kDurationS;
#endif
constexpr double kPeriodS = 1.0 / run::kRateHz;
/// Cycles at t = 0, T, …, duration (rt::run_session's grid: floor(d / T) + 1).
const auto kCycles = static_cast<std::uint32_t>(kDurationS * run::kRateHz + 1e-9) + 1u;

// ---- the hardware seam: what a real machine replaces (README.md) ----------
// Encoder counts as the drives latch them, forces as the drives take them. Here
// thread mode's plant fills the one and reads the other.
volatile std::int32_t g_encoder[3];
volatile fw::ControlScalar g_drive_force_N[3];

std::array<std::int32_t, 3> read_encoders() { return {g_encoder[0], g_encoder[1], g_encoder[2]}; }
void write_drives(const std::array<fw::ControlScalar, 3>& force_N) {
  for (int i = 0; i < 3; ++i) g_drive_force_N[i] = force_N[i];
}

// ---- tick bookkeeping, shared by the interrupt and thread mode ------------
volatile std::uint32_t g_cycle = 0;        ///< steps run
volatile bool g_step_pending = false;      ///< a step's forces wait for the plant
volatile std::uint32_t g_missed_ticks = 0;  ///< ticks that found the plant behind
volatile std::uint16_t g_stop_reason = 0;
volatile std::uint32_t g_step_ticks_max = 0;
volatile std::uint64_t g_step_ticks_sum = 0;

}  // namespace

/// The 1 kHz control tick: encoders → controller step → drives.
extern "C" void SysTick_Handler() {
  if (g_cycle >= kCycles) return;
  if (g_step_pending) {  // the machine has not taken the previous forces yet
    g_missed_ticks = g_missed_ticks + 1;
    return;
  }
  const fw::ControlOutput out = fw::controller_step(read_encoders(), g_cycle);
  write_drives(out.force_N);
  g_stop_reason = out.stop_reason;
  // SysTick counts down from its reload since the tick: the step's duration
  // from the interrupt (entry included) in core clock ticks.
  const std::uint32_t ticks = fw::syst_rvr() - fw::syst_cvr();
  if (ticks > g_step_ticks_max) g_step_ticks_max = ticks;
  g_step_ticks_sum = g_step_ticks_sum + ticks;
  g_cycle = g_cycle + 1;
  g_step_pending = true;
}

int main() {
  fw::controller_setup();
  const fw::PlantSetup setup{&run::kPlantRobot,        run::kInitialPose,           run::kPlantSeed,
                             run::kEndStopsEnabled,    run::kEndStopStiffnessNPerM, run::kEndStopDampingSPerM};
  bool plant_ok = fw::plant_reset(setup);
  auto publish_encoders = [] {
    const std::array<std::int32_t, 3>& c = fw::plant_encoder_counts();
    for (int i = 0; i < 3; ++i) g_encoder[i] = c[i];
  };
  publish_encoders();
  g_stop_reason = fw::controller_start(read_encoders());

  pkm::rt::TrackingSummary summary;
  pkm::rt::CycleRecord record;
  std::uint32_t recorded = 0;
  if (plant_ok && g_stop_reason == 0) {
    fw::start_systick(static_cast<std::uint32_t>(run::kRateHz));
    while (recorded < kCycles) {
      fw::wait_for_interrupt();
      if (!g_step_pending) continue;
      // Cycle `recorded`: the truth at the instant the encoders were read, the
      // reference there (double, as the host's summary), the forces applied.
      const double t = static_cast<double>(recorded) * kPeriodS;
      pkm::control::TrajectorySample ref = run::kTrajectory.sample(t);
      record.q_ref = ref.q + run::kTrajectoryOffset;
      record.q_true = fw::plant_pose();
      record.t_s = t;
      pkm::Vec3<double> F;
      for (int i = 0; i < 3; ++i) F[i] = static_cast<double>(g_drive_force_N[i]);
      record.force_N = F;
      record.torque_Nm = F * (run::kControllerRobot.actuator.screw_lead_m /
                              (2 * 3.14159265358979323846 * run::kControllerRobot.actuator.efficiency));
      summary.add(record);
      ++recorded;
      if (g_stop_reason != 0) break;
      plant_ok = fw::plant_advance(F, kPeriodS);
      if (!plant_ok) break;
      fw::disable_interrupts();
      publish_encoders();
      g_step_pending = false;
      fw::enable_interrupts();
    }
    fw::stop_systick();
  }

  const pkm::Vec3<double> rms = summary.rms();
  const pkm::Vec3<double>& max = summary.max_abs();
  {
    fw::Line<256> l;
    l.text("PKM-FW run").key("name").text(run::kRunName).key("target").text(PKM_FW_TARGET);
    l.key("board").text(PKM_FW_BOARD).key("scalar").text(fw::controller_scalar_name());
    l.key("duration_s").real(kDurationS).key("rate_hz").real(run::kRateHz).key("cycles").unsigned_integer(recorded);
    fw::semihost_write0(l.text("\n").c_str());
  }
  {
    fw::Line<320> l;
    l.text("PKM-FW tracking").key("rms_z_m").real(rms[0]).key("rms_alpha_rad").real(rms[1]);
    l.key("rms_beta_rad").real(rms[2]).key("max_z_m").real(max[0]).key("max_alpha_rad").real(max[1]);
    l.key("max_beta_rad").real(max[2]).key("peak_force_N").real(summary.peak_force());
    fw::semihost_write0(l.text("\n").c_str());
  }
  {
    // Core clock ticks from the SysTick interrupt to the end of the step; under
    // QEMU `-icount shift=0` (1 instruction = 1 ns) a tick is 1e9 / f_clk
    // instructions.
    constexpr std::uint32_t kInstructionsPerTick = 1'000'000'000u / fw::kSystemClockHz;
    const std::uint64_t n = recorded > 0 ? recorded : 1;
    fw::Line<256> l;
    l.text("PKM-FW step").key("clock_hz").unsigned_integer(fw::kSystemClockHz);
    l.key("ticks_max").unsigned_integer(g_step_ticks_max).key("ticks_mean").unsigned_integer(g_step_ticks_sum / n);
    l.key("instructions_max_icount0").unsigned_integer(std::uint64_t{g_step_ticks_max} * kInstructionsPerTick);
    l.key("instructions_mean_icount0").unsigned_integer(g_step_ticks_sum / n * kInstructionsPerTick);
    l.key("budget_instructions_icount0").unsigned_integer(
        static_cast<std::uint64_t>(1e9 / run::kRateHz));
    fw::semihost_write0(l.text("\n").c_str());
  }
  const fw::StackUse stacks = fw::measure_stacks();
  {
    fw::Line<256> l;
    l.text("PKM-FW stack").key("msp_used_bytes").unsigned_integer(stacks.msp_used_bytes);
    l.key("msp_size_bytes").unsigned_integer(stacks.msp_size_bytes);
    l.key("psp_used_bytes").unsigned_integer(stacks.psp_used_bytes);
    l.key("psp_size_bytes").unsigned_integer(stacks.psp_size_bytes);
    fw::semihost_write0(l.text("\n").c_str());
  }
  const bool completed = recorded == kCycles;
  const int status = (completed && plant_ok && g_stop_reason == 0 && g_missed_ticks == 0) ? 0 : 1;
  {
    fw::Line<256> l;
    l.text("PKM-FW exit").key("status").integer(status).key("stop_reason").hex(g_stop_reason);
    l.key("plant_ok").integer(plant_ok ? 1 : 0).key("missed_ticks").unsigned_integer(g_missed_ticks);
    fw::semihost_write0(l.text("\n").c_str());
  }
  return status;
}
