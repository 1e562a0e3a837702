#pragma once
// The control-loop benchmarks' cycle: one step per iteration on the 1 kHz grid.
#include <benchmark/benchmark.h>

#include "pkm/core/actuator.hpp"
#include "pkm/rt/control_loop.hpp"

namespace pkm::bench {

/// The sensor frame of ideal encoders at slider heights h.
inline rt::SensorFrame encoder_frame(const ActuatorParameters<double>& actuator, const Vec3<double>& h_m) {
  rt::SensorFrame s;
  for (int i = 0; i < 3; ++i) s.encoder_counts[i] = encoder_counts_from_height(h_m[i], actuator);
  return s;
}

/// Steps `loop` at 1 kHz on sensor frames alternating between `a` and `b`
/// (two nearby poses, so the estimator's forward kinematics really iterates).
inline void step_alternating(benchmark::State& state, rt::ControlLoop& loop, const rt::SensorFrame& a,
                             const rt::SensorFrame& b) {
  loop.start(a, 0);
  rt::Nanoseconds t = 0;
  bool flip = false;
  for (auto _ : state) {
    t += 1'000'000;
    flip = !flip;
    benchmark::DoNotOptimize(loop.step(flip ? b : a, t));
  }
}

}  // namespace pkm::bench
