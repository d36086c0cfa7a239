#include "editor/widgets.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <random>

namespace sky::editor::ui {

bool sliderDouble(const char* label, double& value, double min, double max, const char* format, Scale scale) {
  ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
  if (scale == Scale::Logarithmic) flags |= ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_NoRoundToFormat;
  return ImGui::SliderScalar(label, ImGuiDataType_Double, &value, &min, &max, format, flags);
}

bool sliderInt(const char* label, int& value, int min, int max) {
  return ImGui::SliderInt(label, &value, min, max, "%d", ImGuiSliderFlags_AlwaysClamp);
}

bool colourEdit(const char* label, Rgb& colour, bool allowAboveOne) {
  std::array<float, 3> c{float(colour[0]), float(colour[1]), float(colour[2])};
  ImGuiColorEditFlags flags = ImGuiColorEditFlags_Float;
  if (allowAboveOne) flags |= ImGuiColorEditFlags_HDR;
  if (!ImGui::ColorEdit3(label, c.data(), flags)) return false;
  const double top = allowAboveOne ? 1e4 : 1.0;
  for (int i = 0; i < 3; ++i) colour[size_t(i)] = std::clamp(double(c[size_t(i)]), 0.0, top);
  return true;
}

bool seedEdit(const char* label, std::uint32_t& seed) {
  ImGui::PushID(label);
  bool changed = false;
  ImGui::SetNextItemWidth(ImGui::CalcItemWidth() - ImGui::CalcTextSize("New seed").x -
                          2.0f * ImGui::GetStyle().FramePadding.x - ImGui::GetStyle().ItemInnerSpacing.x);
  changed |= ImGui::InputScalar("##seed", ImGuiDataType_U32, &seed);
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  if (ImGui::Button("New seed")) {
    std::random_device entropy;
    seed = std::uint32_t(entropy());
    changed = true;
  }
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
  ImGui::TextUnformatted(label);
  ImGui::PopID();
  return changed;
}

void helpMarker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

void coefficientText(const char* label, const Rgb& perKm) {
  ImGui::TextDisabled("%s = (%.3f, %.3f, %.3f) x 1e-3 /km", label, perKm[0] * 1e3, perKm[1] * 1e3, perKm[2] * 1e3);
}

}  // namespace sky::editor::ui
