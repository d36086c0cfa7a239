// render.model "auto": the cheapest tier predicted to keep a style's error under
// render.maxErrorPercent, chosen in a few milliseconds without running the reference.
//
// The rule (docs/model.md): the candidates, cheapest first, are oneil, lut at its default
// samples and lut at 30 samples, each with an error bound:
//   - oneil: its measured disagreement with the lut tier on 92 probe directions (32 over the
//     sky, 60 in the horizon band; the larger RMS of the two, relative), plus lut's own bound;
//   - lut: the bound the test suite and the bench hold it to at those samples (kLutBound*).
// The first whose bound is within the budget is chosen; with none, the last (the most exact).
#pragma once

#include <string>

#include "sky_core/style.h"

namespace sky {

// The lut tier's RMS error bound (percent, relative, sky and horizon band) at its default
// samples and at 30, for the sun from 90 down to -6 degrees (tests/test_lut.cpp checks it).
inline constexpr double kLutBoundPercent = 0.5;
inline constexpr int kLutPreciseSamples = 30;
inline constexpr double kLutPreciseBoundPercent = 0.25;

struct AutoChoice {
  ModelTier tier = ModelTier::Lut;
  int viewSamples = 0;               // 0: the tier's default
  double predictedErrorPercent = 0;  // the bound the choice was made on
  double oneilPredictedPercent = 0;  // oneil's predicted error (for the editor and the bench)
  std::string reason;                // one line, for the editor
};

// What "auto" picks for the style (whatever its render.model says).
AutoChoice chooseAutoTier(const Style& style);

// `style` itself unless its render.model is auto; then the style with the chosen tier and
// sample count written in (render.model and render.viewSamples).
Style resolveAutoStyle(const Style& style);

// `tier` unless it is Auto; Auto becomes the chosen tier for `style`.
ModelTier resolveTier(const Style& style, ModelTier tier);

}  // namespace sky
