// `aoas bench`: the speed/accuracy trade of each tier, measured in one run.
// For a few canonical skies, the CPU cost per direction (median of repeated runs on one
// thread) beside the error against the reference (accuracy.h).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sky_core/accuracy.h"
#include "sky_core/style.h"

namespace sky {

struct BenchSky {
  std::string name;
  Style style;
};

// Noon, low sun, sun just below the horizon, a non-photoreal hue: variations of `base`.
std::vector<BenchSky> canonicalBenchSkies(const Style& base);

struct BenchConfig {
  ModelTier tier;
  int viewSamples;
  int lightSamples;
  // lut only: its view table (0 x 0: every direction integrated) and transmittance table
  // (0 x 0: the style's) sizes.
  int viewTableWidth = 0, viewTableHeight = 0;
  int transmittanceWidth = 0, transmittanceHeight = 0;
};
// The tiers at their defaults and at a range of sample counts.
std::vector<BenchConfig> benchConfigs(bool quick);

struct BenchOptions {
  bool quick = false;          // fewer directions and repeats (CI smoke test)
  int skyDirections = 1024;
  int bandAzimuths = 72;
  int bandElevations = 21;
  int timingDirections = 2048;
  int repeats = 9;
};

struct BenchRow {
  std::string sky;
  BenchConfig config;
  bool isDefault = false;
  double nsPerDirection = 0.0;   // median over repeats, one thread
  double bakeMs = 0.0;           // lut: the tables' bake (transmittance on one core, view table on all)
  ErrorStats skyError;           // elevation > 5°, sun disk excluded
  ErrorStats horizonError;       // ±5° band
};

struct BenchReport {
  std::vector<BenchRow> rows;
  double referenceMsPerDirection = 0.0;    // median, one thread
  double referenceConvergence = 0.0;       // max relative change when segments double
};

BenchReport runModelBench(const Style& base, const BenchOptions& options,
                          const std::function<void(const std::string&)>& log = {});

// A Markdown table (docs/performance.md shows it as printed).
std::string formatBenchReport(const BenchReport& report);

// What the pattern layer costs: per-direction CPU time (median, one thread) of the oneil
// and integrated tiers with each feature off and on.
struct PatternBenchRow {
  std::string feature;        // "clear sky", "ambiguity 4°", "clouds, 4 octaves", "spline, 64 points"
  double oneilNs = 0.0;
  double integratedNs = 0.0;
};
std::vector<PatternBenchRow> runPatternBench(const Style& base, const BenchOptions& options);
std::string formatPatternBench(const std::vector<PatternBenchRow>& rows);

// What skipping an unused atmosphere feature saves: per-direction CPU time (median, one
// thread) of each tier with the feature on and off (the GPU compiles the same ones out).
struct FeatureBenchRow {
  std::string feature;
  double oneilNs = 0.0, lutNs = 0.0, integratedNs = 0.0;
};
std::vector<FeatureBenchRow> runFeatureBench(const Style& base, const BenchOptions& options);
std::string formatFeatureBench(const std::vector<FeatureBenchRow>& rows);

// Multiple scattering against the path tracer (the long runs kept out of the tests):
// lut with atmosphere.multipleScattering = 1 on 8 directions per sky, Earth from noon into
// twilight, Mars, a green hue; RMS of the relative difference, the path tracer's largest
// standard error, and total / single scattering at the zenith.
struct MultipleScatteringBenchRow {
  std::string sky;
  double rms = 0.0;            // lut vs path tracer over the directions and channels
  double worst = 0.0;          // the largest relative difference (lut)
  double rmsIntegrated = 0.0;  // the integrated tier, the same way
  double worstSe = 0.0;        // the path tracer's largest relative standard error
  glm::dvec3 zenithRatio{0};   // total / single scattering at the zenith (lut)
  glm::dvec3 horizonRatio{0};  // and 2 degrees above the horizon, 90 degrees from the sun
  int minPaths = 0, maxPaths = 0;  // per direction: until 0.5 % SE, or the cap
  double seconds = 0.0;        // the path tracer's time for the row
};
std::vector<MultipleScatteringBenchRow> runMultipleScatteringBench(const BenchOptions& options);
std::string formatMultipleScatteringBench(const std::vector<MultipleScatteringBenchRow>& rows);

// The cloud layer against the path-traced cloud reference (path_tracer.h, PathTracerOptions::
// clouds): for each preset with a cloud layer, the sun at 45, 6 and 1 degrees, the viewer on the
// ground below the layer and above it; probe directions (a Fibonacci set of the view's half of
// the sphere, the horizon +-2 degrees left out), the march of the integrated tier and the full
// cloud tier (the sky's multiple scattering on, the sun disk hidden) against the path tracer's
// mean. Luminance: the
// relative error per direction, |Y - Y_pt| / max(Y_pt, 1e-3 x the mean), its RMS and p99, and
// the same over the directions the cloud changes by more than 10 % (the march with and without
// it); colour: the RMS over directions of the largest channel's relative error of rgb / Y.
struct CloudBenchRow {
  std::string sky;                    // "cumulus-afternoon, sun 45°, below"
  ErrorStats luminance;               // every probe direction
  ErrorStats cloudedLuminance;        // where the clouds change the march by more than 10 %
  double colourRms = 0.0;
  double meanRatio = 0.0;             // mean march luminance / mean path-traced (through cloud)
  double worstSe = 0.0;               // the path tracer's largest relative SE of a luminance
  int minPaths = 0, maxPaths = 0;
  double marchNs = 0.0;               // the march's CPU cost per direction (median, one thread)
  double seconds = 0.0;               // the path tracer's time for the row
};
struct CloudBenchOptions {
  bool quick = false;       // 8 directions, 256 paths, one sun and viewer per preset (CI smoke test)
  int directions = 16;
  double targetRelativeError = 0.03;  // every channel's SE, relative
  int maxPaths = 1 << 15;
};
std::vector<CloudBenchRow> runCloudBench(const std::vector<std::pair<std::string, Style>>& presets,
                                         const CloudBenchOptions& options,
                                         const std::function<void(const std::string&)>& log = {});
std::string formatCloudBench(const std::vector<CloudBenchRow>& rows, const CloudBenchOptions& options);

// The cloud tiers against the top tier (full): for each preset with a cloud layer, its own sun
// and the sun at 6 and 1 degrees from the ground, and its own sun from 2 km above the layer;
// every tier's CPU cost per direction (median, one thread, the lut atmosphere) and its
// luminance error against full, |Y - Y_full| / max(Y_full, 1e-3 x the mean), RMS and p99 over
// `directions` directions that meet the layer (auto_tier.h's cloudProbeDirections); and what
// auto picks at the style's budget, with its error on these directions. Each sky is measured
// with the computed noise and with the baked one (clouds.noise), each against its own full tier.
struct CloudTierBenchRow {
  std::string sky;          // "cumulus-afternoon, sun 45°, below" (", baked noise": clouds.noise "baked")
  CloudNoise noise = CloudNoise::Procedural;  // each sky with the computed noise, then the baked
  CloudTier tier = CloudTier::Full;
  double ns = 0.0;          // CPU ns per direction
  ErrorStats luminance;     // against full (0 for full itself)
  bool autoChoice = false;  // auto picks this tier for the sky
  bool withoutShadows = false;  // the full tier with the layer's shadow in the air off (what the shadow costs)
};
struct CloudTierBenchOptions {
  bool quick = false;      // one sky per preset, 64 directions (CI smoke test)
  int directions = 1024;
};
std::vector<CloudTierBenchRow> runCloudTierBench(const std::vector<std::pair<std::string, Style>>& presets,
                                                 const CloudTierBenchOptions& options,
                                                 const std::function<void(const std::string&)>& log = {});
std::string formatCloudTierBench(const std::vector<CloudTierBenchRow>& rows, const CloudTierBenchOptions& options);
// Cost against error of the cloud tiers (one point per tier and sky, full at the error axis'
// floor), as an SVG.
std::string cloudTierPlotSvg(const std::vector<CloudTierBenchRow>& rows);

// The speed/accuracy chart of a model bench as an SVG: ns/direction (log) against the RMS
// error (log; the larger of the sky's and the horizon band's), one point per tier x samples x
// sky, and the Pareto front (no point both cheaper and more exact) drawn through them.
std::string benchPlotSvg(const BenchReport& report);

// "auto" checked against the reference: for each style (the presets, then seeded random valid
// styles with random budgets), the tier auto picks, its error against the reference (the
// larger RMS of sky and band, percent) and whether that met the budget; and the CPU cost of
// the choice against always using the most exact candidate (lut at 30 samples).
struct AutoBenchRow {
  std::string name;
  double budgetPercent = 0.0;
  ModelTier chosen = ModelTier::Lut;
  int viewSamples = 0;
  double errorPercent = 0.0;
  bool met = false;
  double chosenNs = 0.0;
  double exactNs = 0.0;
  double chooseMs = 0.0;
};
struct AutoBenchReport {
  std::vector<AutoBenchRow> rows;
  double hitRate() const;
  double costSaved() const;  // 1 - sum(chosen ns) / sum(exact ns)
};
// A valid style drawn from `seed`: planet, atmosphere, scattering colours, sun and budget.
Style randomBenchStyle(std::uint32_t seed);
AutoBenchReport runAutoBench(const std::vector<std::pair<std::string, Style>>& presets, int randomStyles,
                             const std::function<void(const std::string&)>& log = {});
std::string formatAutoBench(const AutoBenchReport& report);

}  // namespace sky
