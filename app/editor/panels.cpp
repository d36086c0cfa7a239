#include "editor/panels.h"

#include <cstdio>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "sky_core/hue.h"
#include "editor/shape_editing.h"
#include "editor/widgets.h"
#include "sky_core/style_json.h"

namespace sky::editor {
namespace {

using ui::Scale;

// A coefficient as a colour and a strength (hue.h), with its physical value beneath.
bool colourStrengthControls(const char* label, const char* symbol, Rgb& coefficientPerKm) {
  ImGui::PushID(label);
  ImGui::TextUnformatted(label);
  ColourStrength cs = colourStrengthFromCoefficient(coefficientPerKm);
  bool changed = ui::colourEdit("colour", cs.colour);
  ui::helpMarker("The hue only: the colour is kept at full brightness, the strength sets how much.");
  changed |= ui::sliderDouble("strength /km", cs.strength, 1e-6, 10.0, "%.5f", Scale::Logarithmic);
  if (changed) coefficientPerKm = coefficientFromColourStrength(cs.colour, cs.strength);
  ui::coefficientText(symbol, coefficientPerKm);
  ImGui::PopID();
  return changed;
}

// Sets an optional sample count: absent means the tier's default.
bool sampleCountControl(const char* label, std::optional<int>& count, int tierDefault) {
  ImGui::PushID(label);
  bool useDefault = !count.has_value();
  char checkboxLabel[64];
  std::snprintf(checkboxLabel, sizeof checkboxLabel, "default (%d)", tierDefault);
  bool changed = false;
  if (ImGui::Checkbox(checkboxLabel, &useDefault)) {
    count = useDefault ? std::nullopt : std::optional<int>(tierDefault);
    changed = true;
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(useDefault);
  int value = count.value_or(tierDefault);
  ImGui::SetNextItemWidth(-ImGui::CalcTextSize(label).x - ImGui::GetStyle().ItemInnerSpacing.x);
  if (ImGui::SliderInt(label, &value, kMinSamples, kMaxSamples, "%d",
                       ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_Logarithmic) &&
      !useDefault) {
    count = value;
    changed = true;
  }
  ImGui::EndDisabled();
  ImGui::PopID();
  return changed;
}

std::string shapeLabel(const CloudShape& shape, int index) {
  char text[96];
  if (shape.kind == CloudShapeKind::Points)
    std::snprintf(text, sizeof text, "%d. points: %zu blob%s", index + 1, shape.points.size(),
                  shape.points.size() == 1 ? "" : "s");
  else
    std::snprintf(text, sizeof text, "%d. spline: %zu points%s%s", index + 1, shape.points.size(),
                  shape.closed ? ", closed" : "", shape.fill ? ", filled" : "");
  return text;
}

void startNewShape(EditingTools& tools, CloudShapeKind kind) {
  tools.tool = PreviewTool::AddPoints;
  tools.selection = {};
  tools.drawing.newShapeKind = kind;
  tools.drawing.splineStart.reset();
}

// The selected shape's own settings and actions.
bool selectedShapeControls(Style& style, EditingTools& tools) {
  const int index = tools.selection.shape;
  const auto shape = [&]() -> CloudShape& { return style.clouds.shapes[size_t(index)]; };
  bool changed = false;
  ImGui::PushID(index);
  if (shape().kind == CloudShapeKind::Points) {
    changed |= ui::sliderDouble("blob radius", shape().radiusDeg, 0.1, 90.0, "%.2f deg", Scale::Logarithmic);
  } else {
    changed |= ui::sliderDouble("stroke width", shape().widthDeg, 0.1, 90.0, "%.2f deg", Scale::Logarithmic);
    bool closed = shape().closed, fill = shape().fill;
    ImGui::BeginDisabled(shape().points.size() < minimumPoints(CloudShapeKind::Spline, true));
    if (ImGui::Checkbox("closed", &closed)) changed |= setSplineClosed(style, index, closed);
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!shape().closed);
    if (ImGui::Checkbox("filled", &fill)) changed |= setSplineFilled(style, index, fill);
    ImGui::EndDisabled();
  }
  changed |= ui::sliderDouble("strength", shape().strength, 0.0, 10.0, "%.2f");
  if (ImGui::Button("Add points to it")) tools.tool = PreviewTool::AddPoints;
  ImGui::SameLine();
  const bool pointSelected = tools.selection.point >= 0 && tools.selection.point < int(shape().points.size());
  ImGui::BeginDisabled(!pointSelected);
  const bool deletePointClicked = ImGui::Button("Delete point");
  ImGui::EndDisabled();
  ImGui::SameLine();
  const bool deleteShapeClicked = ImGui::Button("Delete shape");
  ImGui::PopID();
  if (deletePointClicked) {
    const PointRemoval removal = deletePoint(style, index, tools.selection.point);
    changed |= removal != PointRemoval::Rejected;
    tools.selection = removal == PointRemoval::ShapeRemoved ? ShapeSelection{} : ShapeSelection{index, -1};
  } else if (deleteShapeClicked) {
    changed |= deleteShape(style, index);
    tools.selection = {};
  }
  return changed;
}

const char* toolHint(const EditingTools& tools) {
  switch (tools.tool) {
    case PreviewTool::Look:
      return "Drag the sky to look around; drag a handle to move it; right-click a handle to delete it.";
    case PreviewTool::PlaceSun: return "Click or drag on the sky to put the sun there.";
    case PreviewTool::AddPoints:
      if (tools.selection.shape >= 0) return "Click on the sky to add points to the selected shape.";
      return tools.drawing.newShapeKind == CloudShapeKind::Spline
                 ? "Click twice on the sky to start a spline, then keep clicking to extend it."
                 : "Click on the sky to start a points shape.";
  }
  return "";
}

}  // namespace

bool identitySection(Style& style) {
  bool changed = ImGui::InputText("name", &style.name);
  changed |=
      ImGui::InputTextMultiline("description", &style.description, ImVec2(0.0f, ImGui::GetTextLineHeight() * 3.5f));
  return changed;
}

bool atmosphereSection(Atmosphere& a, Viewer& viewer) {
  bool changed = ui::sliderDouble("planet radius", a.planetRadiusKm, 1.0, 1e6, "%.0f km", Scale::Logarithmic);
  changed |= ui::sliderDouble("atmosphere height", a.atmosphereHeightKm, 0.1, 1e5, "%.1f km", Scale::Logarithmic);
  changed |=
      ui::sliderDouble("Rayleigh scale height", a.rayleighScaleHeightKm, 0.01, 1e4, "%.2f km", Scale::Logarithmic);
  changed |= ui::sliderDouble("Mie scale height", a.mieScaleHeightKm, 0.01, 1e4, "%.2f km", Scale::Logarithmic);
  changed |= ui::sliderDouble("viewer altitude", viewer.altitudeKm, 0.0, 1e5, "%.2f km", Scale::Logarithmic);
  ImGui::Separator();
  changed |= ImGui::Checkbox("ozone layer", &a.ozone.enabled);
  ImGui::BeginDisabled(!a.ozone.enabled);
  changed |= colourStrengthControls("ozone absorption", "k_O", a.ozone.absorptionPerKm);
  changed |= ui::sliderDouble("ozone peak altitude", a.ozone.peakAltitudeKm, 0.0, 1e3, "%.1f km", Scale::Logarithmic);
  changed |= ui::sliderDouble("ozone layer width", a.ozone.widthKm, 0.1, 1e3, "%.1f km", Scale::Logarithmic);
  ImGui::EndDisabled();
  ImGui::Separator();
  changed |= ui::sliderDouble("multiple scattering", a.multipleScattering, 0.0, 2.0, "%.2f");
  ui::helpMarker("Light scattered more than once: 0 single scattering, 1 physical (the blue hour, the bright "
                 "horizon, the Earth's shadow), above 1 an artistic boost.");
  return changed;
}

bool hueSection(Scattering& s) {
  bool changed = colourStrengthControls("Rayleigh scattering", "beta_R", s.rayleighPerKm);
  ImGui::Separator();
  changed |= colourStrengthControls("Mie scattering", "beta_M", s.miePerKm);
  ImGui::Separator();
  changed |= colourStrengthControls("Mie absorption", "k_M", s.mieAbsorptionPerKm);
  ImGui::Separator();
  changed |= ui::sliderDouble("Mie anisotropy g", s.mieAnisotropy, -1.0, 1.0, "%.3f");
  ui::helpMarker("Cornette-Shanks g: 0 scatters evenly, near 1 makes a tight glow around the sun.");
  return changed;
}

bool sunSection(Sun& sun, EditingTools& tools) {
  bool changed = ui::sliderDouble("azimuth", sun.azimuthDeg, -180.0, 180.0, "%.1f deg");
  changed |= ui::sliderDouble("elevation", sun.elevationDeg, -90.0, 90.0, "%.2f deg");
  bool placing = tools.tool == PreviewTool::PlaceSun;
  if (ImGui::Checkbox("place by clicking on the sky", &placing))
    tools.tool = placing ? PreviewTool::PlaceSun : PreviewTool::Look;
  changed |= ui::colourEdit("colour", sun.color, true);
  changed |= ui::sliderDouble("intensity", sun.intensity, 0.0, 1e6, "%.2f", Scale::Logarithmic);
  ImGui::Separator();
  changed |= ImGui::Checkbox("disk visible", &sun.disk.visible);
  ImGui::BeginDisabled(!sun.disk.visible);
  changed |= ui::sliderDouble("disk radius", sun.disk.angularRadiusDeg, 0.0, 45.0, "%.3f deg", Scale::Logarithmic);
  changed |= ui::sliderDouble("disk intensity", sun.disk.intensity, 0.0, 1e6, "%.1f", Scale::Logarithmic);
  changed |= ui::sliderDouble("limb darkening", sun.disk.limbDarkening, 0.0, 1.0, "%.2f");
  ImGui::EndDisabled();
  return changed;
}

bool ambiguitySection(Ambiguity& a) {
  bool changed = ui::sliderDouble("radius", a.radiusDeg, 0.0, 90.0, "%.2f deg");
  ui::helpMarker("How far each direction is jittered (0 = off): the sky's painterly grain.");
  changed |= ui::sliderDouble("grain", a.grainDeg, 0.01, 90.0, "%.2f deg", Scale::Logarithmic);
  changed |= ui::seedEdit("seed", a.seed);
  return changed;
}

bool cloudsSection(Clouds& c) {
  bool changed = ui::enumCombo("projection", c.projection,
                               {{CloudProjection::Layer, "layer (perspective, lit through the air)"},
                                {CloudProjection::Dome, "dome (painted on the sky, no perspective)"}});
  if (c.projection == CloudProjection::Layer) {
    changed |= ui::enumCombo("type", c.type,
                             {{CloudType::Cumulus, "cumulus (billows)"},
                              {CloudType::Cirrus, "cirrus (streaks along the wind)"},
                              {CloudType::Fbm, "fBm"}});
    changed |= ui::enumCombo("noise", c.noise,
                             {{CloudNoise::Baked, "baked (about half the cost, repeats every 16 clouds)"},
                              {CloudNoise::Procedural, "procedural (computed, never repeats)"}});
    ui::helpMarker("Where the clouds' bodies come from. Switching it draws other clouds from the same seed.");
    changed |= ui::sliderDouble("base", c.layer.baseKm, 0.0, 20.0, "%.2f km");
    ui::helpMarker("The layer's base above the ground; a viewer above the layer sees it below the horizon.");
    changed |= ui::sliderDouble("thickness", c.layer.thicknessKm, 0.01, 20.0, "%.2f km", Scale::Logarithmic);
    if (c.type == CloudType::Cirrus) changed |= ui::sliderDouble("wind", c.windDeg, -180.0, 180.0, "%.0f deg");
  }
  changed |= ui::sliderDouble("coverage", c.coverage, 0.0, 1.0, "%.2f");
  changed |= ui::sliderDouble("density", c.density, 0.0, 100.0, "%.2f", Scale::Logarithmic);
  changed |= ui::sliderInt("complexity", c.complexity, 1, 8);
  changed |= ui::sliderDouble("scale", c.scaleDeg, 0.1, 180.0, "%.1f deg", Scale::Logarithmic);
  changed |= ui::sliderDouble("softness", c.softness, 0.0, 1.0, "%.2f");
  changed |= ui::seedEdit("seed", c.seed);
  changed |= ui::colourEdit("colour", c.color);
  return changed;
}

bool groundSection(Ground& g) {
  bool changed = ui::enumCombo("mode", g.mode,
                               {{GroundMode::Lit, "lit (albedo under the sky)"},
                                {GroundMode::Horizon, "horizon (the sky's horizon colour)"},
                                {GroundMode::Color, "flat colour"}});
  if (g.mode == GroundMode::Lit) {
    // The lit ground reflects its albedo; files from before ground.albedo use their colour.
    Rgb albedo = g.reflectance();
    if (ui::colourEdit("albedo", albedo)) {
      g.albedo = albedo;
      g.color = albedo;
      changed = true;
    }
  } else {
    changed |= ui::colourEdit("colour", g.color);
    Rgb albedo = g.reflectance();
    if (ui::colourEdit("albedo (bounce)", albedo)) {
      g.albedo = albedo;
      changed = true;
    }
  }
  ui::helpMarker("albedo: the ground's reflectance, for the lit ground and the light it bounces back into the "
                 "sky (with multiple scattering on).");
  return changed;
}

bool tonemapSection(Tonemap& t) {
  bool changed = ui::sliderDouble("exposure", t.exposure, 0.0, 1e3, "%.3f", Scale::Logarithmic);
  changed |= ui::enumCombo("operator", t.op,
                           {{ToneOperator::Exposure, "exposure"},
                            {ToneOperator::Reinhard, "Reinhard"},
                            {ToneOperator::Aces, "ACES"},
                            {ToneOperator::Linear, "linear (clipped)"}});
  ImGui::TextDisabled("For the preview and PNG exports; EXR/HDR hold linear radiance.");
  return changed;
}

bool renderSection(RenderSettings& r, const RenderReadout& readout) {
  ModelTier tier = r.model == ModelTier::Reference ? ModelTier::Integrated : r.model;
  bool changed = ui::enumCombo("model tier", tier,
                               {{ModelTier::Auto, "auto (cheapest within the error budget)"},
                                {ModelTier::ONeil, "oneil (fast, wrong at low sun)"},
                                {ModelTier::Lut, "lut (table: fast and close)"},
                                {ModelTier::Integrated, "integrated (ray-marched)"}});
  if (changed) r.model = tier;
  // The tier whose pixels the preview shows: auto's choice, once measured.
  ModelTier shown = tier;
  if (tier == ModelTier::Auto) {
    changed |= ui::sliderDouble("error budget", r.maxErrorPercent, 0.01, 100.0, "%.2f %%", Scale::Logarithmic);
    if (readout.accuracy) {
      shown = readout.accuracy->autoChoice.tier;
      ImGui::Text("auto chose %s", readout.accuracy->autoChoice.reason.c_str());
    } else {
      ImGui::TextDisabled("auto: choosing...");
    }
  } else {
    const TierDefaults defaults = tierDefaults(tier);
    changed |= sampleCountControl("view samples", r.viewSamples, defaults.viewSamples);
    if (tier == ModelTier::Integrated) changed |= sampleCountControl("light samples", r.lightSamples, defaults.lightSamples);
  }

  // The clouds' own dial (the layer's march; dome clouds ignore it).
  changed |= ui::enumCombo("cloud tier", r.cloudTier,
                           {{CloudTier::Auto, "auto (cheapest within the error budget)"},
                            {CloudTier::Full, "full (twice the steps: no grain)"},
                            {CloudTier::Balanced, "balanced"},
                            {CloudTier::Fast, "fast (half the steps: grainy)"}});
  if (readout.accuracy && readout.accuracy->cloudAutoChoice.probeDirections > 0) {
    const CloudAutoChoice& c = readout.accuracy->cloudAutoChoice;
    ImGui::TextDisabled("clouds against full: balanced %.2g %%, fast %.2g %% (%d directions)", c.balancedPercent,
                        c.fastPercent, c.probeDirections);
  }
  if (r.cloudTier == CloudTier::Auto) {
    if (tier != ModelTier::Auto)
      changed |= ui::sliderDouble("error budget", r.maxErrorPercent, 0.01, 100.0, "%.2f %%", Scale::Logarithmic);
    if (readout.accuracy)
      ImGui::Text("clouds: auto chose %s", readout.accuracy->cloudAutoChoice.reason.c_str());
    else
      ImGui::TextDisabled("clouds: auto choosing...");
  }

  ImGui::Separator();
  if (readout.skyPassMs)
    ImGui::Text("Sky pass %.1f ms at %d x %d (%s)", *readout.skyPassMs, readout.previewWidth, readout.previewHeight,
                readout.timingSource.c_str());
  else
    ImGui::TextDisabled("Sky pass: measuring...");
  ImGui::Text("Frame %.1f ms%s", readout.frameMs, readout.previewScale < 1.0 ? "  (draft preview while dragging)" : "");

  if (!readout.accuracy) {
    ImGui::TextDisabled("Error against the reference: measuring...");
    return changed;
  }
  const AccuracyReport& report = *readout.accuracy;
  ImGui::Text("Error against the reference, %d sky directions%s", report.directions,
              readout.accuracyCurrent ? "" : " (updating...)");
  if (ImGui::BeginTable("accuracy", 4, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg)) {
    ImGui::TableSetupColumn("tier");
    ImGui::TableSetupColumn("CPU us/dir");
    ImGui::TableSetupColumn("RMS");
    ImGui::TableSetupColumn("max");
    ImGui::TableHeadersRow();
    for (const TierAccuracy& t : report.tiers) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::Text("%s%s", toString(t.tier), t.tier == shown ? " (shown)" : "");
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", t.cpuMicrosecondsPerDirection);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f%%", 100.0 * t.error.rms);
      ImGui::TableNextColumn();
      ImGui::Text("%.2f%%", 100.0 * t.error.max);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("reference: %.2f ms per direction", report.referenceMillisecondsPerDirection);
  return changed;
}

namespace {

bool shapesList(Style& style, EditingTools& tools) {
  bool changed = false;
  ImGui::BeginDisabled(style.clouds.shapes.size() >= kMaxCloudShapes);
  if (ImGui::Button("New points shape")) startNewShape(tools, CloudShapeKind::Points);
  ImGui::SameLine();
  if (ImGui::Button("New spline")) startNewShape(tools, CloudShapeKind::Spline);
  ImGui::EndDisabled();
  if (tools.selection.shape >= int(style.clouds.shapes.size())) tools.selection = {};
  for (int i = 0; i < int(style.clouds.shapes.size()); ++i) {
    ImGui::PushID(i);
    if (ImGui::Selectable(shapeLabel(style.clouds.shapes[size_t(i)], i).c_str(), tools.selection.shape == i))
      tools.selection = tools.selection.shape == i ? ShapeSelection{} : ShapeSelection{i, -1};
    ImGui::PopID();
  }
  if (style.clouds.shapes.empty()) ImGui::TextDisabled("No shapes yet.");
  if (tools.selection.shape >= 0) changed |= selectedShapeControls(style, tools);
  ImGui::PushTextWrapPos(0.0f);
  ImGui::TextDisabled("%s", toolHint(tools));
  ImGui::PopTextWrapPos();
  return changed;
}

}  // namespace

bool stylePanels(Style& style, EditingTools& tools, const RenderReadout& readout) {
  bool changed = false;
  ImGui::PushItemWidth(-ImGui::GetFontSize() * 9.0f);
  if (ImGui::CollapsingHeader("Style", ImGuiTreeNodeFlags_DefaultOpen)) changed |= identitySection(style);
  if (ImGui::CollapsingHeader("Sun", ImGuiTreeNodeFlags_DefaultOpen)) changed |= sunSection(style.sun, tools);
  if (ImGui::CollapsingHeader("Hue (scattering)", ImGuiTreeNodeFlags_DefaultOpen))
    changed |= hueSection(style.scattering);
  if (ImGui::CollapsingHeader("Atmosphere (gradient)")) changed |= atmosphereSection(style.atmosphere, style.viewer);
  if (ImGui::CollapsingHeader("Ambiguity")) changed |= ambiguitySection(style.ambiguity);
  if (ImGui::CollapsingHeader("Clouds", ImGuiTreeNodeFlags_DefaultOpen)) {
    changed |= cloudsSection(style.clouds);
    ImGui::Separator();
    changed |= shapesList(style, tools);
  }
  if (ImGui::CollapsingHeader("Ground")) changed |= groundSection(style.ground);
  if (ImGui::CollapsingHeader("Tone mapping")) changed |= tonemapSection(style.tonemap);
  if (ImGui::CollapsingHeader("Render", ImGuiTreeNodeFlags_DefaultOpen))
    changed |= renderSection(style.render, readout);
  ImGui::PopItemWidth();
  return changed;
}

}  // namespace sky::editor
