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
// Each section's controls take their labels, spans and formats from the style's field table
// (sky_core/style_fields.h).
bool atmosphereSection(Style& style);  // with the viewer's altitude
bool hueSection(Style& style);
bool sunSection(Style& style, EditingTools& tools);
bool ambiguitySection(Style& style);
bool cloudsSection(Style& style);  // the shape list is drawn apart (it needs the tools)
bool groundSection(Style& style);
bool tonemapSection(Style& style);
bool renderSection(Style& style, const RenderReadout& readout);

// All sections, in the style file's order.
bool stylePanels(Style& style, EditingTools& tools, const RenderReadout& readout);

}  // namespace sky::editor
