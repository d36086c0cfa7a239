// The style window: one section per part of the style, each a function of the part it edits
// that returns whether it changed it (the app turns changes into document updates; undo steps
// are made when the widget is released). The Render section also shows the preview's cost and
// each tier's error against the reference, side by side.
#pragma once

#include <optional>
#include <string>

#include "editor/accuracy_monitor.h"
#include "editor/editor_state.h"
#include "sky_core/style.h"

namespace sky::editor {

// What the Render section reports about the preview and the model's accuracy.
struct RenderReadout {
  double frameMs = 0.0;             // the whole editor frame, smoothed
  std::optional<double> skyPassMs;  // the last full-resolution sky pass
  std::string timingSource;         // how the sky pass is timed (gpu_timer.h)
  int previewWidth = 0, previewHeight = 0;
  double previewScale = 1.0;  // < 1 while a draft is shown
  std::optional<AccuracyReport> accuracy;
  bool accuracyCurrent = false;  // the report is for the style shown
};

bool identitySection(Style& style);
bool atmosphereSection(Atmosphere& atmosphere, Viewer& viewer);
bool hueSection(Scattering& scattering);
bool sunSection(Sun& sun, EditingTools& tools);
bool ambiguitySection(Ambiguity& ambiguity);
bool cloudsSection(Clouds& clouds);  // the shape list is drawn apart (it needs the tools)
bool groundSection(Ground& ground);
bool tonemapSection(Tonemap& tonemap);
bool renderSection(RenderSettings& render, const RenderReadout& readout);

// All sections, in the style file's order.
bool stylePanels(Style& style, EditingTools& tools, const RenderReadout& readout);

}  // namespace sky::editor
