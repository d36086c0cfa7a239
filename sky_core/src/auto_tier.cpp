#include "sky_core/auto_tier.h"

#include <algorithm>
#include <cstdio>

#include "sky_core/accuracy.h"
#include "sky_core/evaluator.h"

namespace sky {
namespace {

// A small table for the probe: oneil's error is several percent, so a proxy good to a few
// tenths of a percent is enough, and 64 x 16 bakes in about a millisecond.
constexpr int kProbeTableWidth = 64;
constexpr int kProbeTableHeight = 16;

double rmsPercent(const SkyEvaluator& a, const SkyEvaluator& b, const std::vector<glm::dvec3>& dirs) {
  std::vector<glm::dvec3> va, vb;
  for (const glm::dvec3& d : dirs) {
    va.push_back(a.radiance(d));
    vb.push_back(b.radiance(d));
  }
  return 100.0 * relativeErrors(va, vb, dirs, b.params().sunDirection, b.params().sunAngularRadius).rms;
}

}  // namespace

AutoChoice chooseAutoTier(const Style& style) {
  Style probe = style;
  probe.render.viewSamples.reset();
  probe.render.lightSamples.reset();
  probe.sun.disk.visible = false;
  Style oneilStyle = probe;
  oneilStyle.render.model = ModelTier::ONeil;
  Style lutStyle = probe;
  lutStyle.render.model = ModelTier::Lut;
  lutStyle.render.transmittanceWidth = kProbeTableWidth;
  lutStyle.render.transmittanceHeight = kProbeTableHeight;
  const SkyEvaluator oneil(oneilStyle, ModelTier::ONeil);
  const SkyEvaluator lut(lutStyle, ModelTier::Lut);
  static const std::vector<glm::dvec3> sky = skyDirections(32);
  static const std::vector<glm::dvec3> band = horizonBandDirections(12, 5);
  // Against the proxy, then widened by the proxy's own error: |o - r| / r <= e (1 + d) + d
  // for a proxy within d of the reference, with d = lut's RMS bound added and its p99 bound
  // (2 %) scaling the measured part.
  const double probed = std::max(rmsPercent(oneil, lut, sky), rmsPercent(oneil, lut, band));
  const double oneilError = probed * 1.02 + kLutBoundPercent;

  const double budget = style.render.maxErrorPercent;
  AutoChoice c;
  c.oneilPredictedPercent = oneilError;
  char line[160];
  if (oneilError <= budget) {
    c.tier = ModelTier::ONeil;
    c.predictedErrorPercent = oneilError;
    std::snprintf(line, sizeof line, "oneil: predicted %.2g%% <= %.3g%%", oneilError, budget);
  } else if (kLutBoundPercent <= budget) {
    c.tier = ModelTier::Lut;
    c.predictedErrorPercent = kLutBoundPercent;
    std::snprintf(line, sizeof line, "lut: oneil predicted %.2g%% > %.3g%%; lut <= %.2g%%", oneilError, budget,
                  kLutBoundPercent);
  } else {
    c.tier = ModelTier::Lut;
    c.viewSamples = kLutPreciseSamples;
    c.predictedErrorPercent = kLutPreciseBoundPercent;
    std::snprintf(line, sizeof line, "lut (%d samples): budget %.3g%% < %.2g%%; bound %.2g%%", kLutPreciseSamples,
                  budget, kLutBoundPercent, kLutPreciseBoundPercent);
  }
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

ModelTier resolveTier(const Style& style, ModelTier tier) {
  if (tier != ModelTier::Auto) return tier;
  Style s = style;
  s.render.model = ModelTier::Auto;
  return resolveAutoStyle(s).render.model;
}

}  // namespace sky
