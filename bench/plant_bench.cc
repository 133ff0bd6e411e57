// Simulator throughput: plant samples (and RK4 steps) per second. Reported in BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include "anfis/plant/plant_parameters.h"
#include "anfis/plant/simulator.h"
#include "anfis/plant/three_tank_model.h"

namespace {

using anfis::plant::Levels;
using anfis::plant::PlantParameters;

// One evaluation of eq. (1): flows and level rates.
void BM_LevelRates(benchmark::State& state) {
  const PlantParameters p;
  anfis::plant::PlantInput in;
  in.cv1_flow_cm3_s = 59.3;
  in.cv2_flow_cm3_s = 13.6;
  Levels h{23.3, 21.9, 20.0};
  for (auto _ : state) {
    const Levels r = anfis::plant::LevelRates(p, h, in);
    benchmark::DoNotOptimize(r);
    h[0] += 1e-12;  // defeat hoisting
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LevelRates);

// One plant sample (1 s) with `substeps` RK4 steps, noisy sensors read once per sample, as the
// closed loop and the excitation generator use it.
void BM_SimulatorSample(benchmark::State& state) {
  const PlantParameters p;
  anfis::plant::SimulatorOptions options;
  options.substeps = static_cast<int>(state.range(0));
  for (auto& s : options.sensors) s.noise_std_cm = 0.05;
  anfis::plant::Simulator sim(p, options, {23.3, 21.9, 20.0}, 43.5, 10.0);
  double u1 = 43.5;
  for (auto _ : state) {
    const anfis::plant::Sample s = sim.Step(u1, 10.0);
    benchmark::DoNotOptimize(s);
    u1 = u1 > 60 ? 30 : u1 + 0.01;  // keep the plant moving and inside the tanks
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["rk4_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(options.substeps),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorSample)->Arg(1)->Arg(10)->Arg(100);

}  // namespace

BENCHMARK_MAIN();
