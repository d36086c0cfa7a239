#include "sky_core/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "sky_core/evaluator.h"

namespace sky {

std::vector<BenchSky> canonicalBenchSkies(const Style& base) {
  std::vector<BenchSky> skies;
  Style noon = base;
  noon.sun.elevationDeg = 60.0;
  skies.push_back({"noon (sun 60°)", noon});
  Style low = base;
  low.sun.elevationDeg = 4.0;
  skies.push_back({"low sun (4°)", low});
  Style below = base;
  below.sun.elevationDeg = -2.0;
  skies.push_back({"sun below horizon (-2°)", below});
  Style hue = base;
  hue.sun.elevationDeg = 30.0;
  hue.scattering.rayleighPerKm = {4.0e-3, 30.0e-3, 8.0e-3};  // a green sky
  hue.scattering.miePerKm = {8.0e-3, 6.0e-3, 2.0e-3};
  skies.push_back({"green hue (sun 30°)", hue});
  return skies;
}

std::vector<BenchConfig> benchConfigs(bool quick) {
  if (quick)
    return {{ModelTier::ONeil, 5, 1}, {ModelTier::Lut, 18, 1}, {ModelTier::Integrated, 32, 12}};
  return {{ModelTier::ONeil, 2, 1},      {ModelTier::ONeil, 3, 1},       {ModelTier::ONeil, 5, 1},
          {ModelTier::ONeil, 10, 1},     {ModelTier::ONeil, 32, 1},      {ModelTier::Integrated, 8, 4},
          {ModelTier::Lut, 9, 1},        {ModelTier::Lut, 12, 1},        {ModelTier::Lut, 18, 1},
          {ModelTier::Lut, 30, 1},       {ModelTier::Lut, 48, 1},
          {ModelTier::Integrated, 16, 8}, {ModelTier::Integrated, 32, 12}, {ModelTier::Integrated, 64, 24},
          {ModelTier::Integrated, 128, 48}};
}

namespace {

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Median wall time per direction of evaluating `dirs` on this thread.
double timePerDirection(const SkyEvaluator& sky, const std::vector<glm::dvec3>& dirs, int repeats) {
  std::vector<double> runs;
  volatile double sink = 0.0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    double acc = 0.0;
    for (const auto& d : dirs) acc += sky.radiance(d).y;
    const auto t1 = std::chrono::steady_clock::now();
    sink = sink + acc;
    runs.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / double(dirs.size()));
  }
  return medianOf(runs);
}

Style withConfig(const Style& s, const BenchConfig& c) {
  Style out = s;
  out.render.model = c.tier;
  out.render.viewSamples = c.viewSamples;
  out.render.lightSamples = c.lightSamples;
  return out;
}

}  // namespace

BenchReport runModelBench(const Style& base, const BenchOptions& optionsIn,
                          const std::function<void(const std::string&)>& log) {
  BenchOptions options = optionsIn;
  if (options.quick) {
    options.skyDirections = 128;
    options.bandAzimuths = 24;
    options.bandElevations = 5;
    options.timingDirections = 256;
    options.repeats = 3;
  }
  auto say = [&](const std::string& s) { if (log) log(s); };
  BenchReport report;
  const auto skyDirs = skyDirections(options.skyDirections);
  const auto bandDirs = horizonBandDirections(options.bandAzimuths, options.bandElevations);
  const auto timingDirs = skyDirections(options.timingDirections);

  // The reference: its cost, and how far it is from converged.
  {
    const Style s = canonicalBenchSkies(base)[1].style;
    SkyEvaluator ref(s, ModelTier::Reference);
    ReferenceOptions doubled;
    doubled.viewSegments *= 2;
    doubled.lightSegments *= 2;
    SkyEvaluator ref2(s, ModelTier::Reference, doubled);
    std::vector<glm::dvec3> probe = {{0, 1, 0}, {0.0, 0.02, -1.0}, {0.7, 0.1, -0.7}, {0.0, 0.3, 1.0}};
    std::vector<double> times;
    double change = 0.0;
    for (auto d : probe) {
      d = glm::normalize(d);
      const auto t0 = std::chrono::steady_clock::now();
      const glm::dvec3 a = ref.radiance(d);
      const auto t1 = std::chrono::steady_clock::now();
      times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      const glm::dvec3 b = ref2.radiance(d);
      for (int c = 0; c < 3; ++c) change = std::max(change, std::abs(a[c] - b[c]) / std::max(b[c], 1e-30));
    }
    report.referenceMsPerDirection = medianOf(times);
    report.referenceConvergence = change;
  }

  const auto configs = benchConfigs(options.quick);
  for (const BenchSky& bs : canonicalBenchSkies(base)) {
    say("reference: " + bs.name);
    SkyEvaluator ref(bs.style, ModelTier::Reference);
    const auto refSky = evaluateAll(ref, skyDirs);
    const auto refBand = evaluateAll(ref, bandDirs);
    for (const BenchConfig& c : configs) {
      SkyEvaluator sky(withConfig(bs.style, c));
      BenchRow row;
      row.sky = bs.name;
      row.config = c;
      const TierDefaults def = tierDefaults(c.tier);
      row.isDefault = c.viewSamples == def.viewSamples && (c.tier == ModelTier::ONeil || c.lightSamples == def.lightSamples);
      row.nsPerDirection = timePerDirection(sky, timingDirs, options.repeats);
      const double alpha = sky.params().sunAngularRadius;
      row.skyError = relativeErrors(evaluateAll(sky, skyDirs), refSky, skyDirs, sky.params().sunDirection, alpha);
      row.horizonError = relativeErrors(evaluateAll(sky, bandDirs), refBand, bandDirs, sky.params().sunDirection, alpha);
      report.rows.push_back(row);
    }
  }
  return report;
}

std::string formatBenchReport(const BenchReport& report) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line,
                "Reference (double, Gauss-Legendre): %.2f ms/direction (median, one thread); "
                "doubling its segments changes it by at most %.1e (relative).\n\n",
                report.referenceMsPerDirection, report.referenceConvergence);
  out << line;
  out << "| sky | tier | view×light samples | ns/direction | sky RMS | sky p99 | sky max | ±5° RMS | ±5° p99 | ±5° max |\n";
  out << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const BenchRow& r : report.rows) {
    char samples[64];
    if (r.config.tier != ModelTier::Integrated) std::snprintf(samples, sizeof samples, "%d", r.config.viewSamples);
    else std::snprintf(samples, sizeof samples, "%d×%d", r.config.viewSamples, r.config.lightSamples);
    std::snprintf(line, sizeof line, "| %s | %s%s | %s | %.0f | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.2f%% |\n",
                  r.sky.c_str(), toString(r.config.tier), r.isDefault ? " (default)" : "", samples, r.nsPerDirection,
                  100 * r.skyError.rms, 100 * r.skyError.p99, 100 * r.skyError.max, 100 * r.horizonError.rms,
                  100 * r.horizonError.p99, 100 * r.horizonError.max);
    out << line;
  }
  return out.str();
}

std::vector<PatternBenchRow> runPatternBench(const Style& base, const BenchOptions& optionsIn) {
  BenchOptions options = optionsIn;
  if (options.quick) {
    options.timingDirections = 256;
    options.repeats = 3;
  }
  const auto dirs = skyDirections(options.timingDirections);
  Style clear = base;
  clear.ambiguity.radiusDeg = 0.0;
  clear.clouds.coverage = 0.0;
  clear.clouds.shapes.clear();
  std::vector<std::pair<std::string, Style>> cases;
  cases.emplace_back("clear sky (pattern compiled out)", clear);
  Style ambiguity = clear;
  ambiguity.ambiguity.radiusDeg = 4.0;
  cases.emplace_back("ambiguity 4°", ambiguity);
  for (int octaves : {1, 2, 4, 8}) {
    Style clouds = clear;
    clouds.clouds.coverage = 0.5;
    clouds.clouds.complexity = octaves;
    cases.emplace_back("clouds, coverage 0.5, " + std::to_string(octaves) + " octave" + (octaves > 1 ? "s" : ""), clouds);
  }
  for (int points : {3, 16, 64, 256}) {
    Style shape = clear;
    CloudShape spline;
    spline.kind = points == 3 ? CloudShapeKind::Points : CloudShapeKind::Spline;
    spline.closed = spline.fill = points > 3;
    for (int i = 0; i < points; ++i)  // a ring of points 25° around the view axis
      spline.points.push_back({25.0 * std::cos(6.283185307179586 * i / points), 40.0 + 25.0 * std::sin(6.283185307179586 * i / points)});
    shape.clouds.shapes.push_back(spline);
    cases.emplace_back(points == 3 ? "3 cloud points (a smiley)" : "filled spline, " + std::to_string(points) + " points", shape);
  }
  std::vector<PatternBenchRow> rows;
  for (const auto& [name, style] : cases) {
    PatternBenchRow row{name, 0.0, 0.0};
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated}) {
      Style s = style;
      s.render.model = tier;
      const double ns = timePerDirection(SkyEvaluator(s), dirs, options.repeats);
      (tier == ModelTier::ONeil ? row.oneilNs : row.integratedNs) = ns;
    }
    rows.push_back(row);
  }
  return rows;
}

std::string formatPatternBench(const std::vector<PatternBenchRow>& rows) {
  std::ostringstream out;
  out << "| pattern feature | oneil ns/direction | integrated ns/direction |\n|---|---:|---:|\n";
  char line[256];
  for (const PatternBenchRow& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %.0f | %.0f |\n", r.feature.c_str(), r.oneilNs, r.integratedNs);
    out << line;
  }
  return out.str();
}

}  // namespace sky
