#include "sky_core/auto_tier.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "sky_core/accuracy.h"
#include "sky_core/evaluator.h"
#include "sky_core/pattern.h"
#include "sky_core/sky_params.h"

namespace sky {
namespace {

double rmsPercent(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b, const std::vector<glm::dvec3>& dirs,
                  const dbl::SkyParams& p) {
  return 100.0 * relativeErrors(a, b, dirs, p.sunDirection, p.sunAngularRadius).rms;
}

}  // namespace

AutoChoice chooseAutoTier(const Style& style) {
  Style probe = style;
  // The probes see the clouds at the cloud tier the style will draw them at.
  if (probe.render.cloudTier == CloudTier::Auto) probe.render.cloudTier = chooseAutoCloudTier(style).tier;
  probe.render.viewSamples.reset();
  probe.render.lightSamples.reset();
  probe.sun.disk.visible = false;
  probe.render.transmittanceWidth = kProbeTableWidth;
  probe.render.transmittanceHeight = kProbeTableHeight;
  static const std::vector<glm::dvec3> sky = skyDirections(kProbeSkyDirections);
  static const std::vector<glm::dvec3> band = horizonBandDirections(kProbeBandAzimuths, kProbeBandElevations);
  auto evaluate = [&](ModelTier tier, int samples) {
    Style s = probe;
    s.render.model = tier;
    if (samples > 0) s.render.viewSamples = samples;
    const SkyEvaluator e(s, tier);
    std::pair<std::vector<glm::dvec3>, std::vector<glm::dvec3>> v;
    for (const glm::dvec3& d : sky) v.first.push_back(e.radiance(d));
    for (const glm::dvec3& d : band) v.second.push_back(e.radiance(d));
    return v;
  };
  const dbl::SkyParams sunOf = makeSkyParams(probe, ModelTier::Lut);  // the sun the errors skip around
  const auto proxy = evaluate(ModelTier::Lut, kProxySamples);
  // A candidate's predicted error: its disagreement with the proxy, widened by the proxy's
  // own error (|c - r| / r <= e (1 + d) + d for a proxy within d of the reference; d's p99 of
  // 2 % scales the measured part).
  auto predicted = [&](ModelTier tier, int samples) {
    const auto v = evaluate(tier, samples);
    const double e = std::max(rmsPercent(v.first, proxy.first, sky, sunOf), rmsPercent(v.second, proxy.second, band, sunOf));
    return e * kProxyErrorScale + kProxyBoundPercent;
  };

  const double budget = style.render.maxErrorPercent;
  AutoChoice c;
  c.oneilPredictedPercent = predicted(ModelTier::ONeil, 0);
  char line[200];
  struct Candidate {
    ModelTier tier;
    int samples;  // 0: the tier's default
  };
  const Candidate candidates[] = {{ModelTier::ONeil, 0}, {ModelTier::Lut, kLutFastSamples}, {ModelTier::Lut, kLutPreciseSamples}};
  for (const Candidate& k : candidates) {
    const double e = k.tier == ModelTier::ONeil ? c.oneilPredictedPercent : predicted(k.tier, k.samples);
    if (e <= budget) {
      c.tier = k.tier;
      c.viewSamples = k.samples;
      c.predictedErrorPercent = e;
      if (k.tier == ModelTier::ONeil)
        std::snprintf(line, sizeof line, "oneil: predicted %.2g%% <= %.3g%%", e, budget);
      else
        std::snprintf(line, sizeof line, "lut (%d samples): predicted %.2g%% <= %.3g%% (oneil %.2g%%)",
                      k.samples > 0 ? k.samples : tierDefaults(ModelTier::Lut).viewSamples, e, budget,
                      c.oneilPredictedPercent);
      c.reason = line;
      return c;
    }
  }
  // None is predicted to meet the budget: the most exact candidate.
  c.tier = ModelTier::Lut;
  c.viewSamples = kProxySamples;
  c.predictedErrorPercent = kProxyBoundPercent;
  std::snprintf(line, sizeof line, "lut (%d samples): the most exact; budget %.3g%% below every prediction",
                kProxySamples, budget);
  c.reason = line;
  return c;
}

std::vector<glm::dvec3> cloudProbeDirections(const Style& style, int count) {
  const dbl::SkyParams p = makeSkyParams(style, ModelTier::ONeil);
  const dbl::PatternParams q = makePatternParams(style);
  const double h = std::max(p.viewerAltitude, 0.0);
  const double top = q.cloudBaseKm + std::max(q.cloudThicknessKm, 1e-3);
  // A Fibonacci lattice over the sphere, dense enough that `count` of it meet the layer
  // whether the viewer is below it (the upper hemisphere), inside or above it.
  std::vector<glm::dvec3> out;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int n = count; int(out.size()) < count && n <= 16 * count; n *= 2) {
    out.clear();
    for (int i = 0; i < n && int(out.size()) < count; ++i) {
      const double y = 1.0 - (double(i) + 0.5) * 2.0 / double(n);
      const double r = std::sqrt(std::max(1.0 - y * y, 0.0));
      const glm::dvec3 d(r * std::cos(golden * i), y, r * std::sin(golden * i));
      const glm::dvec2 seg = dbl::cloudShellSegment(p.planetRadius, h, y, q.cloudBaseKm, top);
      if (seg.y > seg.x) out.push_back(d);
    }
  }
  return out;
}

CloudAutoChoice chooseAutoCloudTier(const Style& style) {
  CloudAutoChoice c;
  if (!cloudsEnabled(style) || style.clouds.projection != CloudProjection::Layer) {
    c.reason = "full: the style has no cloud layer";
    return c;
  }
  Style probe = style;
  probe.render.model = ModelTier::ONeil;
  probe.render.viewSamples.reset();
  probe.render.lightSamples.reset();
  probe.sun.disk.visible = false;
  const std::vector<glm::dvec3> dirs = cloudProbeDirections(probe);
  c.probeDirections = int(dirs.size());
  auto luminance = [](const glm::dvec3& v) { return 0.2126 * v.x + 0.7152 * v.y + 0.0722 * v.z; };
  auto march = [&](CloudTier tier, const SkyEvaluator* previous) {
    Style s = probe;
    s.render.cloudTier = tier;
    auto e = std::make_unique<SkyEvaluator>(s, EvaluatorOptions{.tier = ModelTier::ONeil, .previous = previous});
    std::vector<double> y;
    for (const glm::dvec3& d : dirs) y.push_back(luminance(e->radiance(d)));
    return std::pair(std::move(e), std::move(y));
  };
  const auto full = march(CloudTier::Full, nullptr);
  double mean = 0.0;
  for (double y : full.second) mean += y / double(std::max<std::size_t>(dirs.size(), 1));
  const double floor = std::max(1e-3 * mean, 1e-30);
  auto errorOf = [&](CloudTier tier) {
    const auto v = march(tier, full.first.get());
    double sum = 0.0;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const double e = (v.second[i] - full.second[i]) / std::max(full.second[i], floor);
      sum += e * e;
    }
    return 100.0 * std::sqrt(sum / double(std::max<std::size_t>(dirs.size(), 1)));
  };
  c.fastPercent = errorOf(CloudTier::Fast);
  c.balancedPercent = errorOf(CloudTier::Balanced);
  const double budget = style.render.maxErrorPercent;
  char line[200];
  if (c.fastPercent <= budget) {
    c.tier = CloudTier::Fast;
    c.measuredErrorPercent = c.fastPercent;
  } else if (c.balancedPercent <= budget) {
    c.tier = CloudTier::Balanced;
    c.measuredErrorPercent = c.balancedPercent;
  }
  if (c.tier == CloudTier::Full)
    std::snprintf(line, sizeof line, "full: balanced %.2g%%, fast %.2g%% over the %.3g%% budget", c.balancedPercent,
                  c.fastPercent, budget);
  else
    std::snprintf(line, sizeof line, "%s: %.2g%% <= %.3g%% against full (balanced %.2g%%, fast %.2g%%)",
                  toString(c.tier), c.measuredErrorPercent, budget, c.balancedPercent, c.fastPercent);
  c.reason = line;
  return c;
}

Style resolveAutoStyle(const Style& style) {
  Style s = style;
  // The cloud tier first: the sky's probes then see the clouds as they will be drawn.
  if (style.render.cloudTier == CloudTier::Auto) s.render.cloudTier = chooseAutoCloudTier(style).tier;
  if (style.render.model == ModelTier::Auto) {
    const AutoChoice c = chooseAutoTier(s);
    s.render.model = c.tier;
    // Under auto the sample counts are auto's too.
    s.render.viewSamples.reset();
    s.render.lightSamples.reset();
    if (c.viewSamples > 0) s.render.viewSamples = c.viewSamples;
  }
  return s;
}

}  // namespace sky

namespace sky {

Style resolveAutoStyle(const Style& style, std::optional<ModelTier> tier) {
  if (!tier) return resolveAutoStyle(style);
  Style s = style;
  s.render.model = *tier;
  return resolveAutoStyle(s);
}

}  // namespace sky
