#include "editor/panels.h"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "sky_core/hue.h"
#include "editor/shape_editing.h"
#include "editor/widgets.h"
#include "sky_core/style_fields.h"
#include "sky_core/style_json.h"

namespace sky::editor {
namespace {

using ui::Scale;

// A control for one field of the style: its label, its slider's span, format and scale from the
// field table (style_fields.h).
bool fieldControl(Style& style, const StyleField& field) {
  const FieldUi& u = field.ui;
  return std::visit(
      [&](auto accessor) -> bool {
        auto& member = accessor(style);
        using T = std::remove_reference_t<decltype(member)>;
        if constexpr (std::is_same_v<T, double>) {
          // An azimuth is edited as the same direction within the slider's turn.
          double shown = shownValue(u, member);
          const bool moved = ui::sliderDouble(u.label, shown, u.min, u.max, u.format,
                                              u.logarithmic ? Scale::Logarithmic : Scale::Linear);
          if (moved) member = shown;
          return moved;
        } else if constexpr (std::is_same_v<T, int>) {
          return ui::sliderInt(u.label, member, static_cast<int>(u.min), static_cast<int>(u.max));
        } else if constexpr (std::is_same_v<T, std::uint32_t>) {
          return ui::seedEdit(u.label, member);
        } else if constexpr (std::is_same_v<T, bool>) {
          return ImGui::Checkbox(u.label, &member);
        } else if constexpr (std::is_same_v<T, Rgb>) {
          return ui::colourEdit(u.label, member, field.range.hi > 1.0);  // a tint may exceed 1
        } else {
          throw std::logic_error(std::string("no single control for the style field ") + std::string(field.pointer));
        }
      },
      field.access);
}

// A coefficient as a colour and a strength (hue.h), with its physical value beneath.
bool colourStrengthControls(Style& style, const StyleField& field, const char* symbol) {
  Rgb& coefficientPerKm = field.in<Rgb>(style);
  const FieldUi& u = field.ui;
  ImGui::PushID(u.label);
  ImGui::TextUnformatted(u.label);
  ColourStrength cs = colourStrengthFromCoefficient(coefficientPerKm);
  bool changed = ui::colourEdit("colour", cs.colour);
  ui::helpMarker("The hue only: the colour is kept at full brightness, the strength sets how much.");
  changed |= ui::sliderDouble("strength /km", cs.strength, u.min, u.max, u.format, Scale::Logarithmic);
  if (changed) coefficientPerKm = coefficientFromColourStrength(cs.colour, cs.strength);
  ui::coefficientText(symbol, coefficientPerKm);
  ImGui::PopID();
  return changed;
}

// Sets an optional sample count: absent means the tier's default.
bool sampleCountControl(Style& style, const StyleField& field, int tierDefault) {
  std::optional<int>& count = field.in<std::optional<int>>(style);
  const char* label = field.ui.label;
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
  if (ImGui::SliderInt(label, &value, static_cast<int>(field.ui.min), static_cast<int>(field.ui.max), field.ui.format,
                       ImGuiSliderFlags_AlwaysClamp | (field.ui.logarithmic ? ImGuiSliderFlags_Logarithmic : 0)) &&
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
  const auto slider = [&](const ShapeField& f) {
    return ui::sliderDouble(f.ui.label, f.in<double>(shape()), f.ui.min, f.ui.max, f.ui.format,
                            f.ui.logarithmic ? Scale::Logarithmic : Scale::Linear);
  };
  if (shape().kind == CloudShapeKind::Points) {
    changed |= slider(shapeField("/radiusDeg"));
  } else {
    changed |= slider(shapeField("/widthDeg"));
    bool closed = shape().closed, fill = shape().fill;
    ImGui::BeginDisabled(shape().points.size() < minimumPoints(CloudShapeKind::Spline, true));
    if (ImGui::Checkbox(shapeField("/closed").ui.label, &closed)) changed |= setSplineClosed(style, index, closed);
    ImGui::EndDisabled();
    ImGui::SameLine();
    ImGui::BeginDisabled(!shape().closed);
    if (ImGui::Checkbox(shapeField("/fill").ui.label, &fill)) changed |= setSplineFilled(style, index, fill);
    ImGui::EndDisabled();
  }
  changed |= slider(shapeField("/strength"));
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
  bool changed = ImGui::InputText(styleField("/name").ui.label, &style.name);
  changed |= ImGui::InputTextMultiline(styleField("/description").ui.label, &style.description,
                                       ImVec2(0.0f, ImGui::GetTextLineHeight() * 3.5f));
  return changed;
}

bool atmosphereSection(Style& style) {
  bool changed = fieldControl(style, styleField("/atmosphere/planetRadiusKm"));
  changed |= fieldControl(style, styleField("/atmosphere/atmosphereHeightKm"));
  changed |= fieldControl(style, styleField("/atmosphere/rayleighScaleHeightKm"));
  changed |= fieldControl(style, styleField("/atmosphere/mieScaleHeightKm"));
  changed |= fieldControl(style, styleField("/viewer/altitudeKm"));
  ImGui::Separator();
  changed |= fieldControl(style, styleField("/atmosphere/ozone/enabled"));
  ImGui::BeginDisabled(!style.atmosphere.ozone.enabled);
  changed |= colourStrengthControls(style, styleField("/atmosphere/ozone/absorptionPerKm"), "k_O");
  changed |= fieldControl(style, styleField("/atmosphere/ozone/peakAltitudeKm"));
  changed |= fieldControl(style, styleField("/atmosphere/ozone/widthKm"));
  ImGui::EndDisabled();
  ImGui::Separator();
  changed |= fieldControl(style, styleField("/atmosphere/multipleScattering"));
  ui::helpMarker("Light scattered more than once: 0 single scattering, 1 physical (the blue hour, the bright "
                 "horizon, the Earth's shadow), above 1 an artistic boost.");
  return changed;
}

bool hueSection(Style& style) {
  bool changed = colourStrengthControls(style, styleField("/scattering/rayleighPerKm"), "beta_R");
  ImGui::Separator();
  changed |= colourStrengthControls(style, styleField("/scattering/miePerKm"), "beta_M");
  ImGui::Separator();
  changed |= colourStrengthControls(style, styleField("/scattering/mieAbsorptionPerKm"), "k_M");
  ImGui::Separator();
  changed |= fieldControl(style, styleField("/scattering/mieAnisotropy"));
  ui::helpMarker("Cornette-Shanks g: 0 scatters evenly, near 1 makes a tight glow around the sun.");
  return changed;
}

bool sunSection(Style& style, EditingTools& tools) {
  bool changed = fieldControl(style, styleField("/sun/azimuthDeg"));
  changed |= fieldControl(style, styleField("/sun/elevationDeg"));
  bool placing = tools.tool == PreviewTool::PlaceSun;
  if (ImGui::Checkbox("place by clicking on the sky", &placing))
    tools.tool = placing ? PreviewTool::PlaceSun : PreviewTool::Look;
  changed |= fieldControl(style, styleField("/sun/color"));
  changed |= fieldControl(style, styleField("/sun/intensity"));
  ImGui::Separator();
  changed |= fieldControl(style, styleField("/sun/disk/visible"));
  ImGui::BeginDisabled(!style.sun.disk.visible);
  changed |= fieldControl(style, styleField("/sun/disk/angularRadiusDeg"));
  changed |= fieldControl(style, styleField("/sun/disk/intensity"));
  changed |= fieldControl(style, styleField("/sun/disk/limbDarkening"));
  ImGui::EndDisabled();
  return changed;
}

bool ambiguitySection(Style& style) {
  bool changed = fieldControl(style, styleField("/ambiguity/radiusDeg"));
  ui::helpMarker("How far each direction is jittered (0 = off): the sky's painterly grain.");
  changed |= fieldControl(style, styleField("/ambiguity/grainDeg"));
  changed |= fieldControl(style, styleField("/ambiguity/seed"));
  return changed;
}

bool cloudsSection(Style& style) {
  Clouds& c = style.clouds;
  bool changed = ui::enumCombo(styleField("/clouds/projection").ui.label, c.projection,
                               {{CloudProjection::Layer, "layer (perspective, lit through the air)"},
                                {CloudProjection::Dome, "dome (painted on the sky, no perspective)"}});
  if (c.projection == CloudProjection::Layer) {
    changed |= ui::enumCombo(styleField("/clouds/type").ui.label, c.type,
                             {{CloudType::Cumulus, "cumulus (billows)"},
                              {CloudType::Cirrus, "cirrus (streaks along the wind)"},
                              {CloudType::Fbm, "fBm"}});
    changed |= ui::enumCombo(styleField("/clouds/noise").ui.label, c.noise,
                             {{CloudNoise::Baked, "baked (about half the cost, repeats every 16 clouds)"},
                              {CloudNoise::Procedural, "procedural (computed, never repeats)"}});
    ui::helpMarker("Where the clouds' bodies come from. Switching it draws other clouds from the same seed.");
    changed |= fieldControl(style, styleField("/clouds/layer/baseKm"));
    ui::helpMarker("The layer's base above the ground; a viewer above the layer sees it below the horizon.");
    changed |= fieldControl(style, styleField("/clouds/layer/thicknessKm"));
    if (c.type == CloudType::Cirrus) changed |= fieldControl(style, styleField("/clouds/windDeg"));
    changed |= fieldControl(style, styleField("/atmosphere/cloudShadows/enabled"));
    ui::helpMarker("The layer's shadow in the air: shafts of light around a low sun behind broken clouds, "
                   "the dim haze beneath a deck.");
    ImGui::BeginDisabled(!style.atmosphere.cloudShadows.enabled);
    changed |= fieldControl(style, styleField("/atmosphere/cloudShadows/strength"));
    ImGui::EndDisabled();
  }
  changed |= fieldControl(style, styleField("/clouds/coverage"));
  changed |= fieldControl(style, styleField("/clouds/density"));
  changed |= fieldControl(style, styleField("/clouds/complexity"));
  changed |= fieldControl(style, styleField("/clouds/scaleDeg"));
  changed |= fieldControl(style, styleField("/clouds/softness"));
  changed |= fieldControl(style, styleField("/clouds/seed"));
  changed |= fieldControl(style, styleField("/clouds/color"));
  return changed;
}

bool groundSection(Style& style) {
  Ground& g = style.ground;
  bool changed = ui::enumCombo(styleField("/ground/mode").ui.label, g.mode,
                               {{GroundMode::Lit, "lit (albedo under the sky)"},
                                {GroundMode::Horizon, "horizon (the sky's horizon colour)"},
                                {GroundMode::Color, "flat colour"}});
  const char* albedoLabel = styleField("/ground/albedo").ui.label;
  if (g.mode == GroundMode::Lit) {
    // The lit ground reflects its albedo; files from before ground.albedo use their colour.
    Rgb albedo = g.reflectance();
    if (ui::colourEdit(albedoLabel, albedo)) {
      g.albedo = albedo;
      g.color = albedo;
      changed = true;
    }
  } else {
    changed |= fieldControl(style, styleField("/ground/color"));
    Rgb albedo = g.reflectance();
    if (ui::colourEdit((std::string(albedoLabel) + " (bounce)").c_str(), albedo)) {
      g.albedo = albedo;
      changed = true;
    }
  }
  ui::helpMarker("albedo: the ground's reflectance, for the lit ground and the light it bounces back into the "
                 "sky (with multiple scattering on).");
  return changed;
}

bool tonemapSection(Style& style) {
  bool changed = fieldControl(style, styleField("/tonemap/exposure"));
  changed |= ui::enumCombo(styleField("/tonemap/operator").ui.label, style.tonemap.op,
                           {{ToneOperator::Exposure, "exposure"},
                            {ToneOperator::Reinhard, "Reinhard"},
                            {ToneOperator::Aces, "ACES"},
                            {ToneOperator::Linear, "linear (clipped)"}});
  ImGui::TextDisabled("For the preview and PNG exports; EXR/HDR hold linear radiance.");
  return changed;
}

bool renderSection(Style& style, const RenderReadout& readout) {
  RenderSettings& r = style.render;
  ModelTier tier = r.model == ModelTier::Reference ? ModelTier::Integrated : r.model;
  bool changed = ui::enumCombo(styleField("/render/model").ui.label, tier,
                               {{ModelTier::Auto, "auto (cheapest within the error budget)"},
                                {ModelTier::ONeil, "oneil (fast, wrong at low sun)"},
                                {ModelTier::Lut, "lut (table: fast and close)"},
                                {ModelTier::Integrated, "integrated (ray-marched)"}});
  if (changed) r.model = tier;
  // The tier whose pixels the preview shows: auto's choice, once measured.
  ModelTier shown = tier;
  if (tier == ModelTier::Auto) {
    changed |= fieldControl(style, styleField("/render/maxErrorPercent"));
    if (readout.accuracy) {
      shown = readout.accuracy->autoChoice.tier;
      ImGui::Text("auto chose %s", readout.accuracy->autoChoice.reason.c_str());
    } else {
      ImGui::TextDisabled("auto: choosing...");
    }
  } else {
    const TierDefaults defaults = tierDefaults(tier);
    changed |= sampleCountControl(style, styleField("/render/viewSamples"), defaults.viewSamples);
    if (tier == ModelTier::Integrated)
      changed |= sampleCountControl(style, styleField("/render/lightSamples"), defaults.lightSamples);
    if (tier == ModelTier::Lut) {
      changed |= fieldControl(style, styleField("/render/transmittanceWidth"));
      changed |= fieldControl(style, styleField("/render/transmittanceHeight"));
      ui::helpMarker("The sun's transmittance table the lut tier reads (texels along the view angle and the "
                     "altitude): larger is closer to the integrated sky at grazing suns, and slower to bake.");
    }
  }

  // The clouds' own dial (the layer's march; dome clouds ignore it).
  changed |= ui::enumCombo(styleField("/render/cloudTier").ui.label, r.cloudTier,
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
      changed |= fieldControl(style, styleField("/render/maxErrorPercent"));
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
  if (ImGui::CollapsingHeader("Sun", ImGuiTreeNodeFlags_DefaultOpen)) changed |= sunSection(style, tools);
  if (ImGui::CollapsingHeader("Hue (scattering)", ImGuiTreeNodeFlags_DefaultOpen))
    changed |= hueSection(style);
  if (ImGui::CollapsingHeader("Atmosphere (gradient)")) changed |= atmosphereSection(style);
  if (ImGui::CollapsingHeader("Ambiguity")) changed |= ambiguitySection(style);
  if (ImGui::CollapsingHeader("Clouds", ImGuiTreeNodeFlags_DefaultOpen)) {
    changed |= cloudsSection(style);
    ImGui::Separator();
    changed |= shapesList(style, tools);
  }
  if (ImGui::CollapsingHeader("Ground")) changed |= groundSection(style);
  if (ImGui::CollapsingHeader("Tone mapping")) changed |= tonemapSection(style);
  if (ImGui::CollapsingHeader("Render", ImGuiTreeNodeFlags_DefaultOpen))
    changed |= renderSection(style, readout);
  ImGui::PopItemWidth();
  return changed;
}

}  // namespace sky::editor
