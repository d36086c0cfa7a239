// render.model "auto": the cheapest tier predicted to keep a style's error under
// render.maxErrorPercent, chosen in a few milliseconds without running the reference.
//
// The rule (docs/model.md; the three.js runtime runs the same rule with these constants,
// runtime/three/src/auto.js): the candidates, cheapest first, are oneil, lut at 18 samples
// and lut at its default 30. Each is evaluated on 92 probe directions (32 over the sky, 60
// in the horizon band) with a small transmittance table and compared with a proxy, lut at 48
// samples on the same table: its predicted error is that disagreement (the larger RMS of sky
// and band, relative) x 1.02 plus the proxy's own bound. The first within the budget is
// chosen; with none, lut at 48 samples.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "sky_core/style.h"

namespace sky {

// The lut tier at its default samples is within 0.5 % RMS of the reference on the test
// skies (tests/test_lut.cpp); at kProxySamples within kProxyBoundPercent (the bench: 0.01-0.1 %
// RMS, the table's 0.2-0.6 % at grazing suns on top).
inline constexpr double kLutBoundPercent = 0.5;
inline constexpr int kLutFastSamples = 18;
inline constexpr int kLutPreciseSamples = 30;  // the lut tier's default (tierDefaults)
inline constexpr int kProxySamples = 48;
inline constexpr double kProxyBoundPercent = 0.2;
// The probe's table: 64 x 16 bakes in about a millisecond. Every candidate is compared with
// the same proxy (lut at kProxySamples on this table), so the table's own error cancels
// between the lut candidates; it is covered by kProxyBoundPercent.
inline constexpr int kProbeTableWidth = 64;
inline constexpr int kProbeTableHeight = 16;
// The probe directions: skyDirections(kProbeSkyDirections) and
// horizonBandDirections(kProbeBandAzimuths, kProbeBandElevations) (sky_core/accuracy.h).
inline constexpr int kProbeSkyDirections = 32;
inline constexpr int kProbeBandAzimuths = 12;
inline constexpr int kProbeBandElevations = 5;
// A candidate's predicted error: its disagreement with the proxy times this, plus the proxy's bound.
inline constexpr double kProxyErrorScale = 1.02;

struct AutoChoice {
  ModelTier tier = ModelTier::Lut;
  int viewSamples = 0;               // 0: the tier's default
  double predictedErrorPercent = 0;  // the bound the choice was made on
  double oneilPredictedPercent = 0;  // oneil's predicted error (for the editor and the bench)
  std::string reason;                // one line, for the editor
};

// What "auto" picks for the style (whatever its render.model says).
AutoChoice chooseAutoTier(const Style& style);

// render.cloudTier "auto": the cheapest cloud tier whose measured error against the top tier
// (full) stays within render.maxErrorPercent. The three tiers march the layer along
// kCloudProbeDirections probe directions that meet it (a Fibonacci lattice over the sphere,
// so a viewer above the layer is covered too), with the oneil atmosphere (the clouds' error
// barely depends on the air's tier, and its tables cost nothing); the error is the RMS over
// them of |Y - Y_full| / max(Y_full, 1e-3 mean Y_full) in luminance, the sun disk left out.
// Dome clouds and styles without clouds: full (the tiers differ only in the layer's march).
inline constexpr int kCloudProbeDirections = 96;
struct CloudAutoChoice {
  CloudTier tier = CloudTier::Full;
  double measuredErrorPercent = 0;  // the chosen tier's error on the probe directions
  double balancedPercent = 0;       // each cheaper tier's, for the editor and the bench
  double fastPercent = 0;
  int probeDirections = 0;          // how many the errors are over (0: no cloud layer, nothing measured)
  std::string reason;               // one line, for the editor
};
CloudAutoChoice chooseAutoCloudTier(const Style& style);
// `count` probe directions of a style: those of the lattice whose ray meets the layer (fewer
// only when the layer is out of sight).
std::vector<glm::dvec3> cloudProbeDirections(const Style& style, int count = kCloudProbeDirections);

// `style` itself unless its render.model or render.cloudTier is auto; then the style with
// the chosen tiers and sample count written in (render.model and render.viewSamples,
// render.cloudTier).
// An evaluator takes only a resolved style: this is where its callers make the choice.
Style resolveAutoStyle(const Style& style);
// The same for the style drawn at `tier` (absent: its own render.model, which may be auto).
Style resolveAutoStyle(const Style& style, std::optional<ModelTier> tier);

}  // namespace sky
