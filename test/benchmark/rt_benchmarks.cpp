// pkm::rt hot paths: the FL + sliding-mode cycle including FK from encoder
// counts, and a full lock-step cycle against the simulated plant.
#include <benchmark/benchmark.h>

#include "benchmark_support.hpp"
#include "loop_benchmark_support.hpp"


#include "pkm/control/model_observer.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/prs3/dynamics.hpp"
#include "pkm/prs3/holding_forces.hpp"
#include "pkm/rt/prs3_loop.hpp"
#if defined(PKM_BENCH_HAVE_SIM)
#include "pkm/runs/sim_plant_adapter.hpp"
#include "pkm/sim/plant.hpp"
#endif

namespace {

using namespace pkm;

prs3::Parameters<double> huang() { return io::load_robot(PKM_SOURCE_DIR "/config/robots/huang2025.yaml").prs3; }

rt::LoopConfig smc_config() {
  rt::LoopConfig c;
  c.controller = rt::ControllerKind::kSlidingMode;
  c.trajectory.kind = control::Huang2025SlidingMode{};
  return c;
}

/// Encoder counts of the pose q (what the loop reads).
rt::SensorFrame counts_at(const prs3::Model<double>& m, const Vec3<double>& q) {
  prs3::Configuration<double> cfg;
  bench::require_ok(prs3::compute_inverse_kinematics(m, q, cfg), "IK of a benchmark pose");
  return bench::encoder_frame(m.parameters().actuator, cfg.h_m);
}

// One Prs3ControlLoop::step with kSlidingMode: counts → h → warm FK → α–β →
// M, C q̇, G at the estimate and the reference → SMC → FL forces → limits.
void BM_FlIsmcUpdate(benchmark::State& state) {
  const prs3::Model<double> model(huang());
  rt::Prs3ControlLoop loop(model, smc_config());
  // Alternate between two nearby poses so the FK really iterates.
  const rt::SensorFrame a = counts_at(model, Vec3<double>(0.01, 0.05, 0.3));
  const rt::SensorFrame b = counts_at(model, Vec3<double>(0.0101, 0.0501, 0.3002));
  bench::step_alternating(state, loop, a, b);
}
BENCHMARK(BM_FlIsmcUpdate);

// The same cycle with the controller step in float (controller.scalar: float,
// the arithmetic of a single-precision MCU; the loop's record stays double).
void BM_FlIsmcUpdateFloat(benchmark::State& state) {
  const prs3::Model<double> model(huang());
  rt::Prs3ControlLoopTpl<float> loop(model, smc_config());
  const rt::SensorFrame a = counts_at(model, Vec3<double>(0.01, 0.05, 0.3));
  const rt::SensorFrame b = counts_at(model, Vec3<double>(0.0101, 0.0501, 0.3002));
  bench::step_alternating(state, loop, a, b);
}
BENCHMARK(BM_FlIsmcUpdateFloat);

// The same cycle with the model observer (estimator.type: model_observer): the
// estimate from the observer, and after the command the model's acceleration
// M⁻¹(Jᵀ F − C q̇ − G) handed to it for the next prediction.
void BM_FlIsmcUpdateModelObserver(benchmark::State& state) {
  const prs3::Model<double> model(huang());
  rt::LoopConfig c = smc_config();
  c.estimator.kind = control::EstimatorKind::kModelObserver;
  rt::Prs3ControlLoop loop(model, c);
  const rt::SensorFrame a = counts_at(model, Vec3<double>(0.01, 0.05, 0.3));
  const rt::SensorFrame b = counts_at(model, Vec3<double>(0.0101, 0.0501, 0.3002));
  bench::step_alternating(state, loop, a, b);
}
BENCHMARK(BM_FlIsmcUpdateModelObserver);

// One observer update alone (control/model_observer.hpp): correct with the
// measured heights, then the next period's model acceleration; the
// disturbance state and the latency variant on (the most work per call).
void BM_ModelObserverUpdate(benchmark::State& state) {
  control::ModelObserver<double> observer(control::ModelObserverConfig{300.0, true, 1});
  const Vec3<double> h0(0.2, 0.25, 0.3);
  observer.reset(h0);
  Vec3<double> h = h0;
  const Vec3<double> a(0.1, -0.05, 0.02);
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    h[0] = h0[0] + 0.05 * t * t;  // a moving measurement, so nothing folds away
    observer.correct(h, 1e-3);
    observer.set_applied_acceleration(a);
    benchmark::DoNotOptimize(observer.hd().data());
    if (t > 1.0) t = 0;
  }
}
BENCHMARK(BM_ModelObserverUpdate);

#if defined(PKM_BENCH_HAVE_SIM)
void lockstep_cycle(benchmark::State& state, sim::Method method) {
  const prs3::Parameters<double> p = huang();
  rt::Prs3ControlLoop loop(prs3::Model<double>(p), smc_config());
  sim::PlantOptions po;
  po.method = method;
  po.ida = sim::held_command_options();  // what `pkm run` uses for a zero-order-hold command
  po.encoder_noise = false;
  sim::Plant plant(p, po);
  prs3::DynamicsData<double> data;
  Vec3<double> F0;
  const Vec3<double> q0(0.001, 0, 0);
  if (prs3::compute_holding_forces_at_pose(plant.model(), q0, data, F0) != KinematicsStatus::kOk ||
      !sim::is_usable(plant.reset(q0, Vec3<double>::Zero(), F0))) {
    state.SkipWithError("plant cannot start at q0");
    return;
  }
  runs::SimPlantAdapter adapter(plant);
  adapter.prime();
  rt::SensorFrame s;
  adapter.read(s);
  loop.start(s, 0);
  rt::Nanoseconds t = 0;
  long k = 0;
  long failures = 0;
  for (auto _ : state) {
    // read → step → write → advance one period (what run_session does per cycle).
    adapter.read(s);
    adapter.write(loop.step(s, t));
    const auto advanced = adapter.advance(1e-3);
    benchmark::DoNotOptimize(advanced);
    if (advanced != rt::PlantStatus::kOk) ++failures;
    t += 1'000'000;
    if (++k == 2500) {  // stay inside the 3 s reachable span of the trajectory
      state.PauseTiming();
      if (!sim::is_usable(plant.reset(q0, Vec3<double>::Zero(), F0))) ++failures;
      adapter.prime();
      adapter.read(s);
      loop.start(s, 0);
      t = 0;
      k = 0;
      state.ResumeTiming();
    }
  }
  // A failed plant step returns at once: a benchmark that counted those would lie.
  state.counters["plant_failures"] = static_cast<double>(failures);
  if (method == sim::Method::kIda) {  // IDA's work per cycle (counters since construction, warm-up included)
    const sim::IdaStats st = plant.ida_stats();
    const double n = static_cast<double>(state.iterations());
    state.counters["steps_per_cycle"] = static_cast<double>(st.steps) / n;
    state.counters["residuals_per_cycle"] = static_cast<double>(st.residual_evaluations) / n;
    state.counters["jacobians_per_cycle"] = static_cast<double>(st.jacobian_evaluations) / n;
    state.counters["error_test_failures_per_cycle"] = static_cast<double>(st.error_test_failures) / n;
  }
  if (failures > 0) state.SkipWithError("the plant failed during the benchmark");
}
void BM_LockstepCycleIda(benchmark::State& state) { lockstep_cycle(state, sim::Method::kIda); }
void BM_LockstepCycleOde(benchmark::State& state) { lockstep_cycle(state, sim::Method::kOde); }
BENCHMARK(BM_LockstepCycleIda);
BENCHMARK(BM_LockstepCycleOde);
#endif

}  // namespace
