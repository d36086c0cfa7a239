#include "sky_core/auto_tier.h"

#include <algorithm>
#include <cstdio>

#include "sky_core/accuracy.h"
#include "sky_core/evaluator.h"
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

Style resolveAutoStyle(const Style& style) {
  if (style.render.model != ModelTier::Auto) return style;
  const AutoChoice c = chooseAutoTier(style);
  Style s = style;
  s.render.model = c.tier;
  // Under auto the sample counts are auto's too.
  s.render.viewSamples.reset();
  s.render.lightSamples.reset();
  if (c.viewSamples > 0) s.render.viewSamples = c.viewSamples;
  return s;
}

}  // namespace sky
