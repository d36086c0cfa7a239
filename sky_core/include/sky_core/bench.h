// `aoas bench`: the speed/accuracy trade of each tier, measured in one run.
// For a few canonical skies, the CPU cost per direction (median of repeated runs on one
// thread) beside the error against the reference (accuracy.h).
#pragma once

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

// A Markdown table (the README shows it as printed).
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

}  // namespace sky
