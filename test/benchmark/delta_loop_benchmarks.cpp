// The linear delta's control cycle: counts → h → α–β → closed-form FK and the
// projected Model 1 at the measured state, IK and rates at the reference,
// computed torque (Minh 2020 eq. (24)) → limits.
#include <benchmark/benchmark.h>

#include "benchmark_support.hpp"
#include "loop_benchmark_support.hpp"

#include <cmath>

#include "pkm/delta/inverse_kinematics.hpp"
#include "pkm/io/robot_file.hpp"
#include "pkm/rt/delta_loop.hpp"

namespace {

using namespace pkm;

/// Encoder counts of the platform position p (what the loop reads).
rt::SensorFrame delta_counts_at(const delta::Model<double>& m, const Vec3<double>& p) {
  delta::Configuration<double> cfg;
  bench::require_ok(delta::compute_inverse_kinematics(m, p, cfg), "IK of a benchmark position");
  return bench::encoder_frame(m.parameters().actuator, cfg.h_m);
}

void BM_DeltaLoopComputedTorque(benchmark::State& state) {
  const delta::Model<double> model(io::load_robot(PKM_SOURCE_DIR "/config/robots/minh2020.yaml").delta);
  rt::LoopConfig c;
  c.controller = rt::ControllerKind::kComputedTorque;
  c.trajectory.kind = control::Minh2020Circle{0.05, 1.0, -0.2};
  rt::DeltaControlLoop loop(model, c);
  const rt::SensorFrame a = delta_counts_at(model, Vec3<double>(-0.05, 0.0, -0.2));
  const rt::SensorFrame b = delta_counts_at(model, Vec3<double>(-0.0499, 0.0003, -0.2001));
  bench::step_alternating(state, loop, a, b);
}
BENCHMARK(BM_DeltaLoopComputedTorque);

}  // namespace
