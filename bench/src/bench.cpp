#include "sky_bench/bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "sky_core/auto_tier.h"
#include "sky_core/evaluator.h"
#include "sky_core/path_tracer.h"
#include "sky_core/pattern.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"

#include <random>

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
    return {{ModelTier::ONeil, 5, 1},
            {ModelTier::Lut, 30, 1},
            {ModelTier::Lut, 30, 1, kViewTableWidth, kViewTableHeight},
            {ModelTier::Integrated, 32, 12}};
  return {{ModelTier::ONeil, 2, 1},      {ModelTier::ONeil, 3, 1},       {ModelTier::ONeil, 5, 1},
          {ModelTier::ONeil, 10, 1},     {ModelTier::ONeil, 32, 1},      {ModelTier::Integrated, 8, 4},
          {ModelTier::Lut, 9, 1},        {ModelTier::Lut, 12, 1},        {ModelTier::Lut, 18, 1},
          {ModelTier::Lut, 30, 1},       {ModelTier::Lut, 48, 1},
          // The table-size trade: the view table (what renders and exports read) ...
          {ModelTier::Lut, 30, 1, 64, 64}, {ModelTier::Lut, 30, 1, 128, 128},
          {ModelTier::Lut, 30, 1, kViewTableWidth, kViewTableHeight}, {ModelTier::Lut, 30, 1, 512, 512},
          // ... and the transmittance table, each direction integrated.
          {ModelTier::Lut, 30, 1, 0, 0, 64, 16}, {ModelTier::Lut, 30, 1, 0, 0, 128, 32},
          {ModelTier::Lut, 30, 1, 0, 0, 512, 128},
          {ModelTier::Integrated, 16, 8}, {ModelTier::Integrated, 32, 12}, {ModelTier::Integrated, 64, 24},
          {ModelTier::Integrated, 128, 48}};
}

namespace {

// An evaluator of the style at `tier` (absent: the style's own), its auto tiers chosen first.
SkyEvaluator evaluatorFor(const Style& style, std::optional<ModelTier> tier = std::nullopt,
                          ReferenceOptions reference = {}) {
  return SkyEvaluator(resolveAutoStyle(style, tier), EvaluatorOptions{.tier = std::nullopt, .reference = reference});
}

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
  if (c.transmittanceWidth > 0) {
    out.render.transmittanceWidth = c.transmittanceWidth;
    out.render.transmittanceHeight = c.transmittanceHeight;
  }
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
    SkyEvaluator ref = evaluatorFor(s, ModelTier::Reference);
    ReferenceOptions doubled;
    doubled.viewSegments *= 2;
    doubled.lightSegments *= 2;
    SkyEvaluator ref2 = evaluatorFor(s, ModelTier::Reference, doubled);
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
    SkyEvaluator ref = evaluatorFor(bs.style, ModelTier::Reference);
    const auto refSky = evaluateAll(ref, skyDirs);
    const auto refBand = evaluateAll(ref, bandDirs);
    for (const BenchConfig& c : configs) {
      const auto t0 = std::chrono::steady_clock::now();
      SkyEvaluator sky = evaluatorFor(withConfig(bs.style, c));
      if (c.viewTableWidth > 0) sky.enableViewTable(c.viewTableWidth, c.viewTableHeight);
      BenchRow row;
      row.sky = bs.name;
      row.config = c;
      if (c.tier == ModelTier::Lut)
        row.bakeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const TierDefaults def = tierDefaults(c.tier);
      const bool defaultTables = c.transmittanceWidth == 0 &&
                                 (c.tier != ModelTier::Lut || (c.viewTableWidth == kViewTableWidth && c.viewTableHeight == kViewTableHeight));
      row.isDefault = defaultTables && c.viewSamples == def.viewSamples &&
                      (c.tier == ModelTier::ONeil || c.lightSamples == def.lightSamples);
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
  out << "| sky | tier | view×light samples | tables | bake ms | ns/direction | sky RMS | sky p99 | sky max | ±5° RMS | ±5° p99 | ±5° max |\n";
  out << "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const BenchRow& r : report.rows) {
    char samples[64];
    if (r.config.tier != ModelTier::Integrated) std::snprintf(samples, sizeof samples, "%d", r.config.viewSamples);
    else std::snprintf(samples, sizeof samples, "%d×%d", r.config.viewSamples, r.config.lightSamples);
    std::string tables = "—", bake = "—";
    if (r.config.tier == ModelTier::Lut) {
      const int tw = r.config.transmittanceWidth > 0 ? r.config.transmittanceWidth : kDefaultTransmittanceWidth;
      const int th = r.config.transmittanceWidth > 0 ? r.config.transmittanceHeight : kDefaultTransmittanceHeight;
      tables = "T " + std::to_string(tw) + "×" + std::to_string(th) + ", view " +
               (r.config.viewTableWidth > 0
                    ? std::to_string(r.config.viewTableWidth) + "×" + std::to_string(r.config.viewTableHeight)
                    : std::string("per direction"));
      char b[32];
      std::snprintf(b, sizeof b, "%.0f", r.bakeMs);
      bake = b;
    }
    std::snprintf(line, sizeof line, "| %s | %s%s | %s | %s | %s | %.0f | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.2f%% | %.2f%% |\n",
                  r.sky.c_str(), toString(r.config.tier), r.isDefault ? " (default)" : "", samples, tables.c_str(),
                  bake.c_str(), r.nsPerDirection,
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
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
    Style layer = clear;
    layer.clouds.projection = CloudProjection::Layer;
    layer.clouds.type = type;
    layer.clouds.coverage = 0.5;
    std::string name = "cloud layer (perspective, light, haze), coverage 0.5, 4 octaves, ";
    name += type == CloudType::Fbm ? "fBm" : type == CloudType::Cumulus ? "cumulus" : "cirrus";
    cases.emplace_back(name, layer);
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
      const double ns = timePerDirection(evaluatorFor(s), dirs, options.repeats);
      (tier == ModelTier::ONeil ? row.oneilNs : row.integratedNs) = ns;
    }
    rows.push_back(row);
  }
  return rows;
}

namespace {
// A Markdown table of a label and whole nanoseconds per row, under `columns` (the first names
// the labels).
std::string nsTable(const std::vector<std::string>& columns,
                    const std::vector<std::pair<std::string, std::vector<double>>>& rows) {
  std::ostringstream out;
  for (const std::string& c : columns) out << "| " << c << " ";
  out << "|\n|---";
  for (size_t i = 1; i < columns.size(); ++i) out << "|---:";
  out << "|\n";
  char value[32];
  for (const auto& [label, values] : rows) {
    out << "| " << label << " ";
    for (double v : values) {
      std::snprintf(value, sizeof value, "| %.0f ", v);
      out << value;
    }
    out << "|\n";
  }
  return out.str();
}
}  // namespace

std::string formatPatternBench(const std::vector<PatternBenchRow>& rows) {
  std::vector<std::pair<std::string, std::vector<double>>> table;
  for (const PatternBenchRow& r : rows) table.push_back({r.feature, {r.oneilNs, r.integratedNs}});
  return nsTable({"pattern feature", "oneil ns/direction", "integrated ns/direction"}, table);
}

// ---------------------------------------------------------------------------------------------
// Features skipped.

std::vector<FeatureBenchRow> runFeatureBench(const Style& base, const BenchOptions& options) {
  const auto dirs = skyDirections(options.quick ? 256 : options.timingDirections);
  const int repeats = options.quick ? 3 : options.repeats;
  Style all = base;
  all.sun.elevationDeg = 30.0;
  all.sun.disk.visible = false;
  Style noOzone = all;
  noOzone.atmosphere.ozone.enabled = false;
  Style noMie = all;
  noMie.scattering.miePerKm = {0, 0, 0};
  noMie.scattering.mieAbsorptionPerKm = {0, 0, 0};
  Style neither = noMie;
  neither.atmosphere.ozone.enabled = false;
  Style low = all;
  low.sun.elevationDeg = 5.0;  // the planet's shadow can reach the atmosphere: lut tests for it
  Style multiple = all, multipleLow = low;  // multiple scattering costs a psi_ms read per view sample
  multiple.atmosphere.multipleScattering = multipleLow.atmosphere.multipleScattering = 1.0;
  const std::vector<std::pair<std::string, Style>> cases = {
      {"Earth, sun 30° (every feature)", all},
      {"ozone off", noOzone},
      {"no Mie", noMie},
      {"no Mie, no ozone", neither},
      {"sun 5° (lut: the shadow test runs)", low},
      {"multiple scattering on, sun 30°", multiple},
      {"multiple scattering on, sun 5°", multipleLow}};
  std::vector<FeatureBenchRow> rows;
  for (const auto& [name, style] : cases) {
    FeatureBenchRow r;
    r.feature = name;
    r.oneilNs = timePerDirection(evaluatorFor(style, ModelTier::ONeil), dirs, repeats);
    r.lutNs = timePerDirection(evaluatorFor(style, ModelTier::Lut), dirs, repeats);
    r.integratedNs = timePerDirection(evaluatorFor(style, ModelTier::Integrated), dirs, repeats);
    rows.push_back(r);
  }
  return rows;
}

std::string formatFeatureBench(const std::vector<FeatureBenchRow>& rows) {
  std::vector<std::pair<std::string, std::vector<double>>> table;
  for (const FeatureBenchRow& r : rows) table.push_back({r.feature, {r.oneilNs, r.lutNs, r.integratedNs}});
  return nsTable({"atmosphere", "oneil ns/direction", "lut ns/direction", "integrated ns/direction"}, table);
}

std::vector<MultipleScatteringBenchRow> runMultipleScatteringBench(const BenchOptions& options) {
  auto direction = [](double azimuthDeg, double elevationDeg) {
    return directionFromAzimuthElevation(azimuthDeg, elevationDeg);
  };
  // The zenith, a ring at 20 degrees, three at 5 and two at 2 (the first of which is the horizon
  // ratio's), around the sun (azimuth 0).
  const std::vector<glm::dvec3> dirs = {direction(0, 90),   direction(0, 20),  direction(90, 20), direction(180, 20),
                                        direction(270, 20), direction(30, 5),  direction(120, 5), direction(200, 5),
                                        direction(90, 2),   direction(330, 2)};
  const size_t kHorizon = 8;
  std::vector<std::pair<std::string, Style>> skies;
  for (double e : {60.0, 10.0, 2.0, -2.0, -6.0}) {
    Style s = defaultStyle();
    s.sun.elevationDeg = e;
    char name[64];
    std::snprintf(name, sizeof name, "Earth, sun %g°", e);
    skies.emplace_back(name, s);
  }
  Style mars = defaultStyle(), green = defaultStyle();
  mars.scattering.rayleighPerKm = {19.918e-3, 13.57e-3, 5.75e-3};  // Mars' dusty red-scattering sky
  mars.atmosphere.planetRadiusKm = 3390.0;
  mars.atmosphere.rayleighScaleHeightKm = 11.1;
  mars.sun.elevationDeg = 10.0;
  green.scattering.rayleighPerKm = {8e-3, 33e-3, 10e-3};
  green.sun.elevationDeg = 10.0;
  skies.emplace_back("Mars-like, sun 10°", mars);
  skies.emplace_back("green hue, sun 10°", green);
  std::vector<MultipleScatteringBenchRow> rows;
  for (auto& [name, style] : skies) {
    style.sun.disk.visible = false;
    Style single = style;
    style.atmosphere.multipleScattering = 1.0;
    SkyEvaluator lut = evaluatorFor(style, ModelTier::Lut), lutSingle = evaluatorFor(single, ModelTier::Lut),
                 integrated = evaluatorFor(style, ModelTier::Integrated);
    lut.enableViewTable();
    lutSingle.enableViewTable();
    const dbl::SkyParams p = evaluatorFor(style, ModelTier::Reference).params();
    const PathGuide guide = buildPathGuide(p);  // once for the sky's ten directions
    PathTracerOptions o;
    o.guide = &guide;
    o.paths = options.quick ? 256 : 16384;
    o.targetRelativeError = options.quick ? 0.0 : 0.005;
    o.maxPaths = options.quick ? 256 : 1 << 21;
    MultipleScatteringBenchRow r;
    r.sky = name;
    r.minPaths = std::numeric_limits<int>::max();
    std::vector<PathTracedRadiance> traced;
    glm::dvec3 mean(0.0);
    const auto start = std::chrono::steady_clock::now();
    for (const glm::dvec3& d : dirs) {
      traced.push_back(pathTraceRadiance(p, d, {0, 1, 0}, o));
      mean += traced.back().mean / double(dirs.size());
      r.minPaths = std::min(r.minPaths, traced.back().paths);
      r.maxPaths = std::max(r.maxPaths, traced.back().paths);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The relative difference as the model table forms it: |a - b| / max(b, 1e-3 x the mean).
    auto rmsOf = [&](const SkyEvaluator& ev, double* worst) {
      double sumSq = 0.0;
      int n = 0;
      for (size_t i = 0; i < dirs.size(); ++i) {
        const PathTracedRadiance& pt = traced[i];
        const glm::dvec3 L = ev.radiance(dirs[i]);
        for (int c = 0; c < 3; ++c) {
          const double floor = std::max(pt.mean[c], 1e-3 * mean[c]);
          if (!(floor > 0.0)) continue;
          const double e = (L[c] - pt.mean[c]) / floor;
          sumSq += e * e;
          ++n;
          if (worst) *worst = std::max(*worst, std::abs(e));
          r.worstSe = std::max(r.worstSe, pt.standardError[c] / floor);
        }
      }
      return n ? std::sqrt(sumSq / n) : 0.0;
    };
    r.rms = rmsOf(lut, &r.worst);
    r.rmsIntegrated = rmsOf(integrated, nullptr);
    const glm::dvec3 zt = lut.radiance(dirs[0]), zs = lutSingle.radiance(dirs[0]);
    const glm::dvec3 ht = lut.radiance(dirs[kHorizon]), hs = lutSingle.radiance(dirs[kHorizon]);
    for (int c = 0; c < 3; ++c) {
      r.zenithRatio[c] = zs[c] > 0.0 ? zt[c] / zs[c] : 0.0;
      r.horizonRatio[c] = hs[c] > 0.0 ? ht[c] / hs[c] : 0.0;
    }
    rows.push_back(r);
  }
  return rows;
}

std::string formatMultipleScatteringBench(const std::vector<MultipleScatteringBenchRow>& rows) {
  std::ostringstream out;
  out << "Multiple scattering (multipleScattering 1) against the path tracer: 10 directions per sky (zenith, "
         "20°, 5°, 2°), paths per direction until every channel's SE is 0.5 % or 2^21 paths\n\n"
         "| sky | paths per direction | path tracer's worst SE | lut RMS | lut worst | integrated RMS | "
         "total/single at the zenith (R/G/B) | at 2° | path tracer time |\n"
         "|---|---:|---:|---:|---:|---:|---|---|---:|\n";
  char line[320];
  for (const MultipleScatteringBenchRow& r : rows) {
    std::snprintf(line, sizeof line,
                  "| %s | %d–%d | %.2f %% | %.1f %% | %.1f %% | %.1f %% | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | "
                  "%.0f s |\n",
                  r.sky.c_str(), r.minPaths, r.maxPaths, 100 * r.worstSe, 100 * r.rms, 100 * r.worst,
                  100 * r.rmsIntegrated, r.zenithRatio.x, r.zenithRatio.y, r.zenithRatio.z, r.horizonRatio.x,
                  r.horizonRatio.y, r.horizonRatio.z, r.seconds);
    out << line;
  }
  return out.str();
}

// ---------------------------------------------------------------------------------------------
// Clouds against the path tracer.

namespace {

// n directions of a Fibonacci lattice over elevations [lo, hi] degrees, |elevation| >= 2 degrees.
std::vector<glm::dvec3> fibonacciBetween(int n, double loDeg, double hiDeg) {
  std::vector<glm::dvec3> out;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  const double y0 = std::sin(loDeg * 3.14159265358979323846 / 180.0), y1 = std::sin(hiDeg * 3.14159265358979323846 / 180.0);
  const double gap = std::sin(2.0 * 3.14159265358979323846 / 180.0);
  for (int i = 0; int(out.size()) < n && i < 16 * n; ++i) {
    const double y = y0 + (y1 - y0) * (i + 0.5) / n;
    if (std::abs(y) < gap || y > y1) continue;
    const double r = std::sqrt(std::max(0.0, 1.0 - y * y));
    out.push_back({std::cos(golden * i) * r, y, std::sin(golden * i) * r});
  }
  return out;
}

double medianNsPerDirection(const SkyEvaluator& ev, const std::vector<glm::dvec3>& dirs, int repeats) {
  std::vector<double> ns;
  volatile double sink = 0.0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const glm::dvec3& d : dirs) sink = sink + ev.radiance(d).x;
    ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / double(dirs.size()));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}

double luminanceOf(const glm::dvec3& c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; }

ErrorStats statsOf(std::vector<double> errors) {
  ErrorStats s;
  s.count = int(errors.size());
  if (errors.empty()) return s;
  double sumSq = 0.0;
  for (double e : errors) sumSq += e * e;
  std::sort(errors.begin(), errors.end());
  s.rms = std::sqrt(sumSq / double(errors.size()));
  s.p99 = errors[size_t(std::floor(0.99 * double(errors.size() - 1)))];
  s.max = errors.back();
  return s;
}

}  // namespace

std::vector<CloudBenchRow> runCloudBench(const std::vector<std::pair<std::string, Style>>& presets,
                                         const CloudBenchOptions& options,
                                         const std::function<void(const std::string&)>& log) {
  std::vector<CloudBenchRow> rows;
  for (const auto& [name, preset] : presets) {
    if (!cloudsEnabled(preset) || preset.clouds.projection != CloudProjection::Layer) continue;
    const double top = preset.clouds.layer.baseKm + preset.clouds.layer.thicknessKm;
    const std::vector<double> suns = options.quick ? std::vector<double>{45.0} : std::vector<double>{45.0, 6.0, 1.0};
    const std::vector<bool> views = options.quick ? std::vector<bool>{false} : std::vector<bool>{false, true};
    for (double sun : suns) {
      for (bool above : views) {
        Style style = preset;
        style.sun.elevationDeg = sun;
        style.sun.disk.visible = false;
        style.viewer.altitudeKm = above ? top + 2.0 : 0.0;
        style.render.cloudTier = CloudTier::Full;  // the top tier is what the reference measures
        Style clear = style;
        clear.clouds.coverage = 0.0;
        clear.clouds.shapes.clear();
        const SkyEvaluator march = evaluatorFor(style, ModelTier::Integrated), sky = evaluatorFor(clear, ModelTier::Integrated);
        const int n = options.quick ? 8 : options.directions;
        // Below the layer: the sky above the horizon; above it: the layer below, and the sky above.
        const std::vector<glm::dvec3> dirs = above ? fibonacciBetween(n, -90.0, 60.0) : fibonacciBetween(n, 0.0, 90.0);
        const dbl::SkyParams p = evaluatorFor(style, ModelTier::Reference).params();
        const dbl::PatternParams q = makePatternParams(style);
        const PathGuide guide = buildPathGuide(p);
        PathTracerOptions o;
        o.guide = &guide;
        o.clouds = &q;
        o.paths = options.quick ? 256 : 2048;
        o.targetRelativeError = options.quick ? 0.0 : options.targetRelativeError;
        o.maxPaths = options.quick ? 256 : options.maxPaths;
        CloudBenchRow r;
        char label[160];
        std::snprintf(label, sizeof label, "%s, sun %g°, %s", name.c_str(), sun, above ? "above" : "below");
        r.sky = label;
        if (log) log(r.sky);
        r.minPaths = std::numeric_limits<int>::max();
        std::vector<glm::dvec3> traced, marched, clearSky;
        std::vector<double> se;
        const auto start = std::chrono::steady_clock::now();
        for (const glm::dvec3& d : dirs) {
          const PathTracedRadiance pt = pathTraceRadiance(p, d, {0, 1, 0}, o);
          traced.push_back(pt.mean);
          se.push_back(luminanceOf(pt.standardError));
          r.minPaths = std::min(r.minPaths, pt.paths);
          r.maxPaths = std::max(r.maxPaths, pt.paths);
          marched.push_back(march.radiance(d));
          clearSky.push_back(sky.radiance(d));
        }
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        double meanY = 0.0;
        for (const glm::dvec3& t : traced) meanY += luminanceOf(t) / double(traced.size());
        const double floor = 1e-3 * meanY;
        std::vector<double> all, clouded, colour;
        double sumMarch = 0.0, sumTraced = 0.0;
        for (size_t i = 0; i < dirs.size(); ++i) {
          const double yt = luminanceOf(traced[i]), ym = luminanceOf(marched[i]), yc = luminanceOf(clearSky[i]);
          const double e = std::abs(ym - yt) / std::max(yt, floor);
          all.push_back(e);
          r.worstSe = std::max(r.worstSe, se[i] / std::max(yt, floor));
          if (std::abs(ym - yc) > 0.1 * std::max(yc, floor)) {
            clouded.push_back(e);
            sumMarch += ym;
            sumTraced += yt;
          }
          if (yt > floor && ym > floor) {
            double worst = 0.0;
            for (int c = 0; c < 3; ++c) {
              const double want = traced[i][c] / yt;
              if (want > 0.0) worst = std::max(worst, std::abs(marched[i][c] / ym - want) / want);
            }
            colour.push_back(worst);
          }
        }
        r.luminance = statsOf(all);
        r.cloudedLuminance = statsOf(clouded);
        r.colourRms = statsOf(colour).rms;
        r.meanRatio = sumTraced > 0.0 ? sumMarch / sumTraced : 0.0;
        r.marchNs = medianNsPerDirection(march, dirs, options.quick ? 3 : 15);
        rows.push_back(r);
      }
    }
  }
  return rows;
}

std::string formatCloudBench(const std::vector<CloudBenchRow>& rows, const CloudBenchOptions& options) {
  std::ostringstream out;
  out << "The cloud layer's march (integrated tier, full cloud tier) against the path-traced cloud reference: "
      << options.directions
      << " probe directions per sky, paths per direction until every channel's SE is "
      << 100.0 * options.targetRelativeError << " % or " << options.maxPaths
      << "; luminance error |Y - Y_pt| / Y_pt, over every direction and over those the clouds change by > 10 %; "
         "colour: the RMS of the largest channel's relative error of rgb / Y\n\n"
         "| sky | luminance RMS | p99 | through cloud: RMS | p99 | march / traced (mean Y, through cloud) | colour RMS | "
         "path tracer's worst SE | paths | march ns/direction | path tracer time |\n"
         "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[400];
  for (const CloudBenchRow& r : rows) {
    std::snprintf(line, sizeof line,
                  "| %s | %.1f %% | %.1f %% | %.1f %% (%d) | %.1f %% | %.2f | %.1f %% | %.1f %% | %d–%d | %.0f | %.0f s |\n",
                  r.sky.c_str(), 100 * r.luminance.rms, 100 * r.luminance.p99, 100 * r.cloudedLuminance.rms,
                  r.cloudedLuminance.count, 100 * r.cloudedLuminance.p99, r.meanRatio, 100 * r.colourRms,
                  100 * r.worstSe, r.minPaths, r.maxPaths, r.marchNs, r.seconds);
    out << line;
  }
  return out.str();
}


// ---------------------------------------------------------------------------------------------
// auto against the reference.

double AutoBenchReport::hitRate() const {
  if (rows.empty()) return 0.0;
  return double(std::count_if(rows.begin(), rows.end(), [](const AutoBenchRow& r) { return r.met; })) /
         double(rows.size());
}

double AutoBenchReport::costSaved() const {
  double chosen = 0, exact = 0;
  for (const AutoBenchRow& r : rows) {
    chosen += r.chosenNs;
    exact += r.exactNs;
  }
  return exact > 0 ? 1.0 - chosen / exact : 0.0;
}

Style randomBenchStyle(std::uint32_t seed) {
  std::mt19937 rng(seed);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto logUni = [&](double a, double b) { return std::exp(uni(std::log(a), std::log(b))); };
  Style s;
  s.name = "random " + std::to_string(seed);
  s.atmosphere.planetRadiusKm = logUni(500.0, 20000.0);
  s.atmosphere.atmosphereHeightKm = logUni(20.0, 200.0);
  s.atmosphere.rayleighScaleHeightKm = s.atmosphere.atmosphereHeightKm * uni(0.06, 0.2);
  s.atmosphere.mieScaleHeightKm = s.atmosphere.rayleighScaleHeightKm * uni(0.08, 0.4);
  s.atmosphere.ozone.enabled = uni(0, 1) < 0.5;
  s.atmosphere.ozone.peakAltitudeKm = s.atmosphere.atmosphereHeightKm * uni(0.2, 0.6);
  s.atmosphere.ozone.widthKm = s.atmosphere.atmosphereHeightKm * uni(0.1, 0.5);
  const double density = logUni(0.3, 3.0);
  for (int c = 0; c < 3; ++c) {
    s.scattering.rayleighPerKm[size_t(c)] = density * logUni(2e-3, 4e-2);
    s.scattering.miePerKm[size_t(c)] = logUni(5e-4, 2e-2);
    s.scattering.mieAbsorptionPerKm[size_t(c)] = s.scattering.miePerKm[size_t(c)] * uni(0.0, 0.2);
  }
  s.scattering.mieAnisotropy = uni(0.5, 0.95);
  s.sun.azimuthDeg = uni(-180, 180);
  s.sun.elevationDeg = uni(0, 1) < 0.4 ? uni(-6, 5) : uni(5, 90);
  const double budgets[] = {0.5, 1.0, 1.0, 2.0, 5.0, 20.0, 100.0};
  s.render.maxErrorPercent = budgets[std::uniform_int_distribution<int>(0, 6)(rng)];
  s.render.model = ModelTier::Auto;
  return s;
}

AutoBenchReport runAutoBench(const std::vector<std::pair<std::string, Style>>& presets, int randomStyles,
                             const std::function<void(const std::string&)>& log) {
  std::vector<std::pair<std::string, Style>> styles = presets;
  for (int i = 0; i < randomStyles; ++i) {
    Style s = randomBenchStyle(std::uint32_t(1000 + i));
    styles.emplace_back(s.name, s);
  }
  const auto skyDirs = skyDirections(48);
  const auto bandDirs = horizonBandDirections(24, 3);
  const auto timingDirs = skyDirections(256);
  AutoBenchReport report;
  int done = 0;
  for (auto& [name, style] : styles) {
    if (log && ++done % 25 == 0) log("auto: " + std::to_string(done) + " of " + std::to_string(styles.size()));
    style.render.model = ModelTier::Auto;
    style.sun.disk.visible = false;
    AutoBenchRow row;
    row.name = name;
    row.budgetPercent = style.render.maxErrorPercent;
    const auto t0 = std::chrono::steady_clock::now();
    const AutoChoice c = chooseAutoTier(style);
    row.chooseMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    row.chosen = c.tier;
    row.viewSamples = c.viewSamples;
    const SkyEvaluator chosen = evaluatorFor(style);
    const SkyEvaluator ref = evaluatorFor(style, ModelTier::Reference, ReferenceOptions{16, 6});
    const glm::dvec3 sun = ref.params().sunDirection;
    const double e = std::max(relativeErrors(evaluateAll(chosen, skyDirs), evaluateAll(ref, skyDirs), skyDirs, sun, 0.0).rms,
                              relativeErrors(evaluateAll(chosen, bandDirs), evaluateAll(ref, bandDirs), bandDirs, sun, 0.0).rms);
    row.errorPercent = 100.0 * e;
    row.met = row.errorPercent <= row.budgetPercent;
    Style exact = style;
    exact.render.model = ModelTier::Lut;
    exact.render.viewSamples = kLutPreciseSamples;
    const SkyEvaluator exactSky = evaluatorFor(exact);
    row.chosenNs = timePerDirection(chosen, timingDirs, 3);
    row.exactNs = timePerDirection(exactSky, timingDirs, 3);
    report.rows.push_back(row);
  }
  return report;
}

std::string formatAutoBench(const AutoBenchReport& report) {
  std::ostringstream out;
  char line[256];
  int oneil = 0, fast = 0, precise = 0, most = 0;
  double worstChooseMs = 0;
  for (const AutoBenchRow& r : report.rows) {
    if (r.chosen == ModelTier::ONeil) ++oneil;
    else if (r.viewSamples == kLutFastSamples) ++fast;
    else if (r.viewSamples == kLutPreciseSamples) ++precise;
    else ++most;
    worstChooseMs = std::max(worstChooseMs, r.chooseMs);
  }
  std::snprintf(line, sizeof line,
                "auto on %zu styles: budget met %.1f %% of the time; chose oneil %d, lut (%d samples) %d, lut (%d "
                "samples) %d, lut (%d samples) %d; CPU cost %.0f %% below always using lut at %d samples; choosing "
                "took at most %.1f ms.\n",
                report.rows.size(), 100.0 * report.hitRate(), oneil, kLutFastSamples, fast, kLutPreciseSamples, precise,
                kProxySamples, most, 100.0 * report.costSaved(), kLutPreciseSamples, worstChooseMs);
  out << line;
  if (report.hitRate() < 1.0) {
    out << "Misses (error / budget):";
    for (const AutoBenchRow& r : report.rows)
      if (!r.met) {
        std::snprintf(line, sizeof line, " %s %.2f%% of %.2g%% (%s);", r.name.c_str(), r.errorPercent, r.budgetPercent,
                      toString(r.chosen));
        out << line;
      }
    out << "\n";
  }
  return out.str();
}

// ---------------------------------------------------------------------------------------------
// The cloud tiers against the top tier.

std::vector<CloudTierBenchRow> runCloudTierBench(const std::vector<std::pair<std::string, Style>>& presets,
                                                 const CloudTierBenchOptions& options,
                                                 const std::function<void(const std::string&)>& log) {
  std::vector<CloudTierBenchRow> rows;
  struct Sky {
    double sunDeg;  // < -90: the preset's own
    bool above;
  };
  const std::vector<Sky> skies = options.quick ? std::vector<Sky>{{-100.0, false}}
                                               : std::vector<Sky>{{-100.0, false}, {6.0, false}, {1.0, false}, {-100.0, true}};
  for (const auto& [name, preset] : presets) {
    if (!cloudsEnabled(preset) || preset.clouds.projection != CloudProjection::Layer) continue;
    for (const Sky& k : skies)
      for (CloudNoise noise : {CloudNoise::Procedural, CloudNoise::Baked}) {
        Style style = preset;
        style.clouds.noise = noise;
        if (k.sunDeg > -90.0) style.sun.elevationDeg = k.sunDeg;
        style.sun.disk.visible = false;
        if (k.above) style.viewer.altitudeKm = style.clouds.layer.baseKm + style.clouds.layer.thicknessKm + 2.0;
        style.render.model = ModelTier::Lut;
        style.render.viewSamples.reset();
        char label[160];
        std::snprintf(label, sizeof label, "%s, sun %g°, %s%s", name.c_str(), style.sun.elevationDeg,
                      k.above ? "above" : "below", noise == CloudNoise::Baked ? ", baked noise" : "");
        if (log) log(label);
        const std::vector<glm::dvec3> dirs = cloudProbeDirections(style, options.quick ? 64 : options.directions);
        const std::vector<glm::dvec3> timed(dirs.begin(), dirs.begin() + std::min<std::ptrdiff_t>(dirs.size(), 256));
        Style autoStyle = style;
        autoStyle.render.cloudTier = CloudTier::Auto;
        const CloudTier picked = chooseAutoCloudTier(autoStyle).tier;
        std::vector<double> full;
        double floor = 0.0;
        for (CloudTier tier : {CloudTier::Full, CloudTier::Balanced, CloudTier::Fast}) {
          Style s = style;
          s.render.cloudTier = tier;
          const SkyEvaluator e = evaluatorFor(s, ModelTier::Lut);
          std::vector<double> y;
          for (const glm::dvec3& d : dirs) y.push_back(luminanceOf(e.radiance(d)));
          CloudTierBenchRow r;
          r.sky = label;
          r.noise = noise;
          r.tier = tier;
          r.autoChoice = tier == picked;
          if (tier == CloudTier::Full) {
            full = y;
            double mean = 0.0;
            for (double v : y) mean += v / double(std::max<std::size_t>(y.size(), 1));
            floor = std::max(1e-3 * mean, 1e-30);
          }
          std::vector<double> errors;
          for (std::size_t i = 0; i < y.size(); ++i) errors.push_back(std::abs(y[i] - full[i]) / std::max(full[i], floor));
          r.luminance = statsOf(errors);
          r.ns = medianNsPerDirection(e, timed, options.quick ? 3 : 7);
          rows.push_back(r);
        }
        // What the layer's shadow in the air costs, and how much of the picture it is: the full
        // tier without it, against the full tier with it.
        if (style.atmosphere.cloudShadows.enabled && style.atmosphere.cloudShadows.strength > 0.0) {
          Style s = style;
          s.render.cloudTier = CloudTier::Full;
          s.atmosphere.cloudShadows.enabled = false;
          const SkyEvaluator e = evaluatorFor(s, ModelTier::Lut);
          std::vector<double> errors;
          for (std::size_t i = 0; i < dirs.size(); ++i)
            errors.push_back(std::abs(luminanceOf(e.radiance(dirs[i])) - full[i]) / std::max(full[i], floor));
          CloudTierBenchRow r;
          r.sky = label;
          r.noise = noise;
          r.tier = CloudTier::Full;
          r.withoutShadows = true;
          r.luminance = statsOf(errors);
          r.ns = medianNsPerDirection(e, timed, options.quick ? 3 : 7);
          rows.push_back(r);
        }
      }
  }
  return rows;
}

std::string formatCloudTierBench(const std::vector<CloudTierBenchRow>& rows, const CloudTierBenchOptions& options) {
  std::ostringstream out;
  out << "The cloud tiers against the top tier (full), the lut atmosphere: " << (options.quick ? 64 : options.directions)
      << " directions through the layer per sky; luminance error |Y - Y_full| / Y_full; CPU ns per direction (median, "
         "one thread); × full: against the full tier of the computed noise (clouds.noise \"procedural\") on the same sky; "
         "errors: against the full tier of the same noise (the baked field is another sky); auto: the tier auto picks at "
         "the style's budget; \"full, no shadows\": the full tier with the layer's shadow in the air off, its error "
         "the shadow's share of the picture\n\n"
         "| sky | tier | ns/direction | × full | luminance RMS | p99 | auto |\n|---|---|---:|---:|---:|---:|---|\n";
  char line[300];
  double fullNs = 0.0;
  for (const CloudTierBenchRow& r : rows) {
    if (r.tier == CloudTier::Full && r.noise == CloudNoise::Procedural && !r.withoutShadows) fullNs = r.ns;
    std::snprintf(line, sizeof line, "| %s | %s%s | %.0f | %.2f | %.2f %% | %.2f %% | %s |\n", r.sky.c_str(),
                  toString(r.tier), r.withoutShadows ? ", no shadows" : "", r.ns, fullNs > 0.0 ? r.ns / fullNs : 0.0, 100 * r.luminance.rms,
                  100 * r.luminance.p99, r.autoChoice ? "chosen" : "");
    out << line;
  }
  return out.str();
}

}  // namespace sky
