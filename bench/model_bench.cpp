// Per-direction cost of each model tier on one core, with Google Benchmark.
//   build/bench/aoas_microbench --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "sky_core/accuracy.h"
#include "sky_core/auto_tier.h"
#include "sky_core/evaluator.h"
#include "sky_core/lut.h"
#include "sky_core/sky_params.h"

namespace {

const std::vector<glm::dvec3>& directions() {
  static const std::vector<glm::dvec3> dirs = sky::skyDirections(1024);
  return dirs;
}

void runTier(benchmark::State& state, sky::ModelTier tier, double sunElevationDeg, bool viewTable = false,
             double multipleScattering = 0.0) {
  sky::Style style;
  style.sun.elevationDeg = sunElevationDeg;
  style.atmosphere.multipleScattering = multipleScattering;
  style.render.model = tier;
  if (state.range(0) > 0) style.render.viewSamples = int(state.range(0));
  if (state.range(1) > 0) style.render.lightSamples = int(state.range(1));
  sky::SkyEvaluator sky(sky::resolveAutoStyle(style));
  if (viewTable) sky.enableViewTable();
  const auto& dirs = directions();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sky.radiance(dirs[i]));
    i = (i + 1) % dirs.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Oneil(benchmark::State& state) { runTier(state, sky::ModelTier::ONeil, 30.0); }
void BM_Integrated(benchmark::State& state) { runTier(state, sky::ModelTier::Integrated, 30.0); }
void BM_OneilLowSun(benchmark::State& state) { runTier(state, sky::ModelTier::ONeil, 4.0); }
void BM_IntegratedLowSun(benchmark::State& state) { runTier(state, sky::ModelTier::Integrated, 4.0); }
void BM_Lut(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, 30.0); }
void BM_LutLowSun(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, 4.0); }
void BM_LutTwilight(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, -4.0); }
// The lut tier as renders and exports run it: from its view table (baked before timing).
void BM_LutTable(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, 30.0, true); }
void BM_LutTableLowSun(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, 4.0, true); }
void BM_LutTableTwilight(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, -4.0, true); }

// The same with multiple scattering on (a psi_ms read per view sample).
void BM_OneilMultiple(benchmark::State& state) { runTier(state, sky::ModelTier::ONeil, 30.0, false, 1.0); }
void BM_IntegratedMultiple(benchmark::State& state) { runTier(state, sky::ModelTier::Integrated, 30.0, false, 1.0); }
void BM_LutTableMultiple(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, 30.0, true, 1.0); }
void BM_OneilMultipleLowSun(benchmark::State& state) { runTier(state, sky::ModelTier::ONeil, 4.0, false, 1.0); }
void BM_LutTableMultipleLowSun(benchmark::State& state) { runTier(state, sky::ModelTier::Lut, 4.0, true, 1.0); }

// The psi_ms bake (every core; run under taskset -c 0 for one).
void BM_MultipleScatteringBake(benchmark::State& state) {
  sky::Style style;
  sky::gpu::SkyParams p = sky::toFloat(sky::makeSkyParams(style, sky::ModelTier::Lut));
  const sky::TransmittanceTable t = sky::bakeTransmittanceTable(p);
  for (auto _ : state) benchmark::DoNotOptimize(sky::bakeMultipleScatteringTable(p, t));
}

// The transmittance table's bake, and the view table's at a size (the preview's 64 x 128, the
// exports' 256 x 256) for the sun at 30 degrees; both on every core (taskset -c 0 for one).
void BM_TransmittanceBake(benchmark::State& state) {
  sky::Style style;
  const sky::gpu::SkyParams p = sky::toFloat(sky::makeSkyParams(style, sky::ModelTier::Lut));
  for (auto _ : state) benchmark::DoNotOptimize(sky::bakeTransmittanceTable(p));
}
void BM_ViewTableBake(benchmark::State& state) {
  sky::Style style;
  style.atmosphere.multipleScattering = double(state.range(2));
  sky::gpu::SkyParams p = sky::toFloat(sky::makeSkyParams(style, sky::ModelTier::Lut));
  const sky::TransmittanceTable t = sky::bakeTransmittanceTable(p);
  const sky::MultipleScatteringTable m = sky::bakeMultipleScatteringTable(p, t);
  const sky::MultipleScatteringTable* multiple = state.range(2) > 0 ? &m : nullptr;
  for (auto _ : state)
    benchmark::DoNotOptimize(sky::bakeViewTable(p, t, multiple, int(state.range(0)), int(state.range(1))));
}

// The cloud layer (coverage 0.5, 4 octaves) over the oneil sky, per direction on the upper
// hemisphere, against the clear sky (BM_Oneil).
void runCloudLayer(benchmark::State& state, sky::CloudType type) {
  sky::Style style;
  style.render.model = sky::ModelTier::ONeil;
  style.clouds.projection = sky::CloudProjection::Layer;
  style.clouds.type = type;
  style.clouds.coverage = 0.5;
  sky::SkyEvaluator sky(sky::resolveAutoStyle(style));
  std::vector<glm::dvec3> up;
  for (const glm::dvec3& d : directions())
    if (d.y > 0.0) up.push_back(d);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sky.radiance(up[i]));
    i = (i + 1) % up.size();
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_CloudLayerFbm(benchmark::State& state) { runCloudLayer(state, sky::CloudType::Fbm); }
void BM_CloudLayerCumulus(benchmark::State& state) { runCloudLayer(state, sky::CloudType::Cumulus); }
void BM_CloudLayerCirrus(benchmark::State& state) { runCloudLayer(state, sky::CloudType::Cirrus); }

}  // namespace

BENCHMARK(BM_CloudLayerFbm);
BENCHMARK(BM_CloudLayerCumulus);
BENCHMARK(BM_CloudLayerCirrus);
BENCHMARK(BM_OneilMultiple)->Args({0, 0});
BENCHMARK(BM_IntegratedMultiple)->Args({0, 0});
BENCHMARK(BM_LutTableMultiple)->Args({0, 0});
BENCHMARK(BM_OneilMultipleLowSun)->Args({0, 0});
BENCHMARK(BM_LutTableMultipleLowSun)->Args({0, 0});
BENCHMARK(BM_MultipleScatteringBake)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TransmittanceBake)->Unit(benchmark::kMillisecond);
// Args: the table's width and height, multiple scattering (0 or 1).
BENCHMARK(BM_ViewTableBake)->Args({64, 128, 0})->Args({256, 256, 0})->Args({64, 128, 1})->Unit(benchmark::kMillisecond);

// Args: view samples, light samples (0 = the tier's default).
BENCHMARK(BM_Oneil)->Args({0, 0})->Args({2, 0})->Args({10, 0})->Args({32, 0});
BENCHMARK(BM_OneilLowSun)->Args({0, 0});
BENCHMARK(BM_Integrated)->Args({0, 0})->Args({16, 8})->Args({64, 24});
BENCHMARK(BM_IntegratedLowSun)->Args({0, 0});
BENCHMARK(BM_Lut)->Args({0, 0});
BENCHMARK(BM_LutLowSun)->Args({0, 0});
BENCHMARK(BM_LutTwilight)->Args({0, 0});
BENCHMARK(BM_LutTable)->Args({0, 0});
BENCHMARK(BM_LutTableLowSun)->Args({0, 0});
BENCHMARK(BM_LutTableTwilight)->Args({0, 0});

BENCHMARK_MAIN();
