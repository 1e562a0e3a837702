// One 1 ms plant step (huang2025, constant held forces, no events) with IDA
// and with the RK4 ODE. Besides Google Benchmark's mean, each benchmark keeps
// its own per-step timing histogram and reports the median and p99 (ns) as
// counters, and the largest loop-closure residual seen (m).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "pkm/sim/plant.hpp"

namespace {

pkm::prs3::Parameters<double> huang2025() {
  pkm::prs3::Parameters<double> p;
  p.rotation_chart = pkm::RotationChart::kZyx;
  p.slider_branch = pkm::prs3::SliderBranch::kAbove;
  p.base_radius_m = 0.31;
  p.platform_radius_m = 0.15;
  p.rod_length_m = 0.30;
  p.platform.mass_kg = 4.15;
  p.platform.inertia_com_B = pkm::Vec3<double>(0.0324, 0.0324, 0.0645).asDiagonal();
  p.rod.mass_kg = 0.578;
  p.rod.com_from_slider_m = 0.15;
  p.rod.inertia_com_L = pkm::Vec3<double>(1e-6, 0.004295, 0.004295).asDiagonal();
  p.slider_mass_kg = 0.646;
  return p;  // unlimited sliders: no end-stop roots
}

void plant_step(benchmark::State& state, pkm::sim::Method method) {
  pkm::sim::PlantOptions o;
  o.method = method;
  pkm::sim::Plant plant(huang2025(), o);
  const double fs = 9.81 * (4.15 / 3 + 0.646 + 0.578);
  const pkm::Vec3<double> F(fs + 0.003, fs + 0.005, fs - 0.002);  // Huang 2025 eq. (32)
  if (!pkm::sim::is_usable(plant.reset(pkm::Vec3<double>::Zero(), pkm::Vec3<double>::Zero(), F))) {
    state.SkipWithError("plant cannot start at the home pose");
    return;
  }
  pkm::sim::SensorReadings r;
  for (int k = 0; k < 200; ++k) {  // warm-up: IDA reaches its order and step
    if (!pkm::sim::is_usable(plant.step(F, 1e-3, r))) {
      state.SkipWithError("plant step failed in the warm-up");
      return;
    }
  }
  std::vector<double> ns;
  ns.reserve(1 << 20);
  double residual = 0;
  int failures = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const pkm::sim::SimStatus st = plant.step(F, 1e-3, r);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(r);
    if (st != pkm::sim::SimStatus::kOk) ++failures;
    residual = std::max(residual, plant.state().constraint_residual_m);
    if (ns.size() < ns.capacity()) ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  std::sort(ns.begin(), ns.end());
  if (!ns.empty()) {
    state.counters["median_ns"] = ns[ns.size() / 2];
    state.counters["p99_ns"] = ns[std::min(ns.size() - 1, ns.size() * 99 / 100)];
  }
  state.counters["max_residual_m"] = residual;
  state.counters["failures"] = failures;
}

void BM_Prs3PlantStepIda1ms(benchmark::State& state) { plant_step(state, pkm::sim::Method::kIda); }
void BM_Prs3PlantStepOde1ms(benchmark::State& state) { plant_step(state, pkm::sim::Method::kOde); }

}  // namespace

BENCHMARK(BM_Prs3PlantStepIda1ms)->Iterations(20000);
BENCHMARK(BM_Prs3PlantStepOde1ms)->Iterations(20000);
