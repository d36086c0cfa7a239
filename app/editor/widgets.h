// Small Dear ImGui widgets over the style's types (double, Rgb, seeds, enums). Each returns
// true when the artist changed the value this frame, like ImGui's own widgets.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <utility>

#include <imgui.h>

#include "sky_core/style.h"

namespace sky::editor::ui {

enum class Scale { Linear, Logarithmic };

// A slider that clamps typed-in values (Ctrl+click) to [min, max] too.
bool sliderDouble(const char* label, double& value, double min, double max, const char* format = "%.3f",
                  Scale scale = Scale::Linear);
bool sliderInt(const char* label, int& value, int min, int max);

// A colour in [0, 1] per channel, or (allowAboveOne) a tint that may exceed 1.
bool colourEdit(const char* label, Rgb& colour, bool allowAboveOne = false);

// A seed as a number, with a "New seed" button that draws a random one.
bool seedEdit(const char* label, std::uint32_t& seed);

// A combo over an enum's values and names.
template <class Enum>
bool enumCombo(const char* label, Enum& value, std::initializer_list<std::pair<Enum, const char*>> choices) {
  const char* current = "?";
  for (const auto& [v, name] : choices)
    if (v == value) current = name;
  bool changed = false;
  if (ImGui::BeginCombo(label, current)) {
    for (const auto& [v, name] : choices) {
      if (ImGui::Selectable(name, v == value) && v != value) {
        value = v;
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

// A greyed "(?)" that shows `text` as a tooltip when hovered.
void helpMarker(const char* text);

// A coefficient per km as text, e.g. "(5.80, 13.56, 33.10) x 1e-3 /km".
void coefficientText(const char* label, const Rgb& perKm);

}  // namespace sky::editor::ui
