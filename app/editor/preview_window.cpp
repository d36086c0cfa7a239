#include "editor/preview_window.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "editor/shape_editing.h"
#include "sky_core/pattern.h"
#include "sky_core/sky_params.h"

namespace sky::editor {
namespace {

constexpr double kHandleRadius = 8.0;         // pixels: how near a click must be to grab a handle
constexpr double kCameraSettleSeconds = 0.3;  // a wheel zoom counts as interaction this long

const ImU32 kHorizonColour = IM_COL32(255, 255, 255, 110);
const ImU32 kCompassColour = IM_COL32(255, 255, 255, 170);
const ImU32 kSunColour = IM_COL32(255, 214, 64, 255);
const ImU32 kShapeColour = IM_COL32(120, 220, 255, 230);
const ImU32 kSelectedColour = IM_COL32(255, 150, 40, 255);
const ImU32 kShadowColour = IM_COL32(0, 0, 0, 140);

ImVec2 toImVec(const glm::dvec2& p) { return ImVec2(float(p.x), float(p.y)); }
glm::dvec2 toVec(const ImVec2& p) { return {p.x, p.y}; }

// A spline as the pattern layer draws it: the same centripetal Catmull-Rom tessellation.
std::vector<glm::dvec3> splineCurve(const CloudShape& shape) {
  std::vector<glm::dvec3> controls;
  controls.reserve(shape.points.size());
  for (const SkyPoint& p : shape.points) controls.push_back(directionFromSkyPoint(p));
  return tessellateCloudSpline(controls, shape.closed, kSplineSegmentsPerSpan);
}

void drawPolylines(ImDrawList* drawList, const std::vector<std::vector<glm::dvec2>>& lines, ImU32 colour,
                   float thickness) {
  for (const auto& line : lines) {
    std::vector<ImVec2> points;
    points.reserve(line.size());
    for (const glm::dvec2& p : line) points.push_back(toImVec(p));
    drawList->AddPolyline(points.data(), int(points.size()), colour, ImDrawFlags_None, thickness);
  }
}

void drawLabel(ImDrawList* drawList, const glm::dvec2& at, ImU32 colour, const char* text) {
  const ImVec2 p = toImVec(at);
  drawList->AddText(ImVec2(p.x + 1.0f, p.y + 1.0f), kShadowColour, text);
  drawList->AddText(p, colour, text);
}

double maxJumpFor(const ViewProjection& projection) {
  if (projection.view() == PreviewView::CubeCross) return 0.5 * projection.crossCellSize();
  return 0.3 * std::max(projection.imageRect().size.x, projection.imageRect().size.y);
}

}  // namespace

bool PreviewWindow::interacting(const StyleDocument& document, double now) const {
  return document.editOpen() || dragged_.has_value() || lookingAround_ || now - lastCameraMove_ < kCameraSettleSeconds;
}

void PreviewWindow::drawViewTabs(ViewState& view) {
  // A view chosen elsewhere (a script, the menu) is forced once; afterwards the tabs lead.
  const bool forced = tabShown_ != view.view;
  if (!ImGui::BeginTabBar("views")) return;
  const std::pair<PreviewView, const char*> tabs[] = {
      {PreviewView::Camera, "Camera"}, {PreviewView::Dome, "Dome"}, {PreviewView::CubeCross, "Cube cross (export)"}};
  for (const auto& [tab, name] : tabs) {
    const ImGuiTabItemFlags flags = (forced && view.view == tab) ? ImGuiTabItemFlags_SetSelected : 0;
    if (ImGui::BeginTabItem(name, nullptr, flags)) {
      if (!forced) view.view = tab;
      ImGui::EndTabItem();
    }
  }
  ImGui::EndTabBar();
  tabShown_ = view.view;
}

void PreviewWindow::drawToolBar(ViewState& view, EditingTools& tools) {
  int tool = int(tools.tool);
  ImGui::RadioButton("Look", &tool, int(PreviewTool::Look));
  ImGui::SameLine();
  ImGui::RadioButton("Place sun", &tool, int(PreviewTool::PlaceSun));
  ImGui::SameLine();
  ImGui::RadioButton("Add points", &tool, int(PreviewTool::AddPoints));
  if (PreviewTool(tool) != tools.tool) {
    tools.tool = PreviewTool(tool);
    tools.drawing.splineStart.reset();
  }
  if (view.view == PreviewView::Camera) {
    ImGui::SameLine();
    ImGui::TextDisabled("|  yaw %.1f  pitch %.1f  fov %.0f", view.camera.yawDeg, view.camera.pitchDeg,
                        view.camera.fovYDeg);
    ImGui::SameLine();
    if (ImGui::SmallButton("Reset view")) view.camera = ViewState{}.camera;
  }
}

void PreviewWindow::addPointAt(const SkyPoint& point, StyleDocument& document, EditingTools& tools) {
  ShapeSelection& selection = tools.selection;
  if (selection.shape >= 0 && selection.shape < int(document.style().clouds.shapes.size())) {
    if (const auto added = document.addPoint(selection.shape, point)) selection.point = *added;
    return;
  }
  if (tools.drawing.newShapeKind == CloudShapeKind::Spline && !tools.drawing.splineStart) {
    tools.drawing.splineStart = point;
    return;
  }
  std::vector<SkyPoint> points{point};
  if (tools.drawing.newShapeKind == CloudShapeKind::Spline) points.insert(points.begin(), *tools.drawing.splineStart);
  tools.drawing.splineStart.reset();
  if (const auto shape = document.addShape(tools.drawing.newShapeKind, points))
    selection = {*shape, int(points.size()) - 1};
}

void PreviewWindow::deleteHandle(const HandleRef& handle, StyleDocument& document, EditingTools& tools) {
  if (handle.kind != HandleKind::ShapePoint) return;
  const PointRemoval removal = document.deletePoint(handle.shape, handle.point);
  if (removal == PointRemoval::ShapeRemoved)
    tools.selection = {};
  else if (removal != PointRemoval::Rejected)
    tools.selection = {handle.shape, -1};
}

void PreviewWindow::handleMouse(const SkyItemState& item, const ViewProjection& projection, StyleDocument& document,
                                ViewState& view, EditingTools& tools, double now) {
  const ImGuiIO& io = ImGui::GetIO();
  const glm::dvec2 mouse = toVec(io.MousePos);
  const auto direction = projection.directionAt(mouse);
  const bool pressed = item.activated && ImGui::IsMouseClicked(ImGuiMouseButton_Left);

  if (pressed) {
    const auto handle = handleAt(document.style(), projection, mouse, kHandleRadius);
    if (tools.tool == PreviewTool::PlaceSun) {
      dragged_ = HandleRef{HandleKind::Sun};
    } else if (handle) {
      dragged_ = handle;
      if (handle->kind == HandleKind::ShapePoint) tools.selection = {handle->shape, handle->point};
    } else if (tools.tool == PreviewTool::AddPoints) {
      if (direction) addPointAt(skyPointFromDirection(*direction), document, tools);
    } else {
      lookingAround_ = projection.view() == PreviewView::Camera;
    }
  }

  if (item.active && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    if (dragged_ && direction) {
      const SkyPoint at = skyPointFromDirection(*direction);
      if (dragged_->kind == HandleKind::Sun) {
        Style next = document.style();
        next.sun.azimuthDeg = at.azimuthDeg;
        next.sun.elevationDeg = at.elevationDeg;
        document.update(next);
      } else {
        document.movePoint(dragged_->shape, dragged_->point, at);
      }
    } else if (lookingAround_ && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
      view.camera = orbitCamera(view.camera, toVec(io.MouseDelta), projection.imageRect().size.y);
      lastCameraMove_ = now;
    }
  } else {
    dragged_.reset();
    lookingAround_ = false;
  }

  if (item.hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right))
    if (const auto handle = handleAt(document.style(), projection, mouse, kHandleRadius))
      deleteHandle(*handle, document, tools);

  if (item.hovered && io.MouseWheel != 0.0f && projection.view() == PreviewView::Camera) {
    view.camera = zoomCamera(view.camera, io.MouseWheel);
    lastCameraMove_ = now;
  }

  if (item.hovered && direction) {
    const SkyPoint at = skyPointFromDirection(*direction);
    ImGui::BeginTooltip();
    ImGui::Text("azimuth %.1f, elevation %.1f", at.azimuthDeg, at.elevationDeg);
    ImGui::EndTooltip();
  }
}

void PreviewWindow::handleKeys(StyleDocument& document, EditingTools& tools) {
  if (!ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows) || ImGui::GetIO().WantTextInput) return;
  const ShapeSelection s = tools.selection;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete)) && s.shape >= 0 && s.point >= 0)
    deleteHandle({HandleKind::ShapePoint, s.shape, s.point}, document, tools);
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
    tools.drawing.splineStart.reset();
    tools.tool = PreviewTool::Look;
  }
}

void PreviewWindow::collectTimings(SkyPreview& preview) {
  while (const auto pass = preview.pollTiming()) schedule_.measured(pass->milliseconds, pass->pixels, pass->cost);
  stats_.timingSource = preview.timingSource();
}

void PreviewWindow::refreshImage(const ViewProjection& projection, const StyleDocument& document, const ViewState& view,
                                 SkyPreview& preview, double now) {
  if (rendererRevision_ != document.revision()) {
    std::string error;
    styleError_ = preview.setStyle(document.style(), &error) ? "" : error;
    rendererRevision_ = document.revision();
  }
  const float framebufferScale = ImGui::GetIO().DisplayFramebufferScale.x;
  const ScreenRect& image = projection.imageRect();
  const PreviewKey key{document.revision(), view.view, view.camera, int(std::lround(image.size.x * framebufferScale)),
                       int(std::lround(image.size.y * framebufferScale))};
  const bool moving = interacting(document, now);
  schedule_.setFromPanorama(preview.panoramaComplete());
  const PreviewWork work = styleError_.empty() ? schedule_.work(key, moving) : PreviewWork{};
  if (work.renderScale) {
    preview.renderNow(projection, framebufferScale, *work.renderScale, work.draft);
    schedule_.rendered(key, *work.renderScale);
    if (preview.lastRenderUntimed()) schedule_.unmeasured();
    refining_.reset();
  }
  if (work.refine) {
    if (!preview.refining() || !refining_ || !(*refining_ == key)) {
      preview.startRefinement(projection, framebufferScale);
      refining_ = key;
    }
    if (preview.refineRows(schedule_.refinementRows(key))) {
      schedule_.refined(key);
      refining_.reset();
    }
  }
  // The frames the view leaves free fill the cloud panorama, so that the next view of this
  // style reads the layer instead of marching it.
  bool filling = false;
  if (!work.renderScale && !work.refine && !moving && styleError_.empty() && preview.panoramaPending()) {
    const int rows = preview.fillPanorama(schedule_.panoramaRows(preview.panoramaWidth()));
    schedule_.panoramaFilled(rows);
    filling = rows > 0;
  }
  stats_.shownScale = schedule_.shownScale();
  stats_.fullPassMs = schedule_.estimatedFullMs(key);
  stats_.fullSize = {key.width, key.height};
  stats_.panoramaRows = preview.panoramaRowsFilled();
  stats_.panoramaHeight = preview.panoramaHeight();
  settled_ = !work.renderScale && !work.refine && !moving && !filling;
}

void PreviewWindow::drawOverlay(ImDrawList* drawList, const ViewProjection& projection, const Style& style,
                                const EditingTools& tools, const std::optional<HandleRef>& hovered) const {
  const double jump = maxJumpFor(projection);
  drawPolylines(drawList, projectPath(projection, horizonDirections(240), jump), kHorizonColour, 1.5f);
  for (int azimuth = 0; azimuth < 360; azimuth += projection.view() == PreviewView::Camera ? 30 : 90) {
    const glm::dvec3 d = directionFromAzimuthElevation(azimuth, projection.view() == PreviewView::Dome ? 4.0 : 0.0);
    const auto p = projection.screenPoint(d);
    if (!p || !projection.imageRect().contains(*p)) continue;
    char text[16];
    std::snprintf(text, sizeof text, "%d", azimuth);
    drawList->AddLine(toImVec(*p - glm::dvec2(0, 4)), toImVec(*p + glm::dvec2(0, 4)), kCompassColour, 1.5f);
    drawLabel(drawList, *p + glm::dvec2(3, 2), kCompassColour, text);
  }

  for (int s = 0; s < int(style.clouds.shapes.size()); ++s) {
    const CloudShape& shape = style.clouds.shapes[size_t(s)];
    const bool selected = tools.selection.shape == s;
    const ImU32 colour = selected ? kSelectedColour : kShapeColour;
    if (shape.kind == CloudShapeKind::Spline)
      drawPolylines(drawList, projectPath(projection, splineCurve(shape), jump), colour, selected ? 2.0f : 1.2f);
    for (int i = 0; i < int(shape.points.size()); ++i) {
      const SkyPoint& point = shape.points[size_t(i)];
      const auto p = projection.screenPoint(directionFromSkyPoint(point));
      if (!p) continue;
      const bool hot = hovered == HandleRef{HandleKind::ShapePoint, s, i};
      const float radius = hot ? 7.0f : 5.0f;
      if (shape.kind == CloudShapeKind::Points) {
        // The blob's own radius, measured on screen towards the zenith.
        const double towards = point.elevationDeg + shape.radiusDeg <= 90.0 ? shape.radiusDeg : -shape.radiusDeg;
        if (const auto rim =
                projection.screenPoint(directionFromSkyPoint({point.azimuthDeg, point.elevationDeg + towards})))
          drawList->AddCircle(toImVec(*p), float(glm::length(*rim - *p)), (colour & 0x00FFFFFF) | 0x70000000, 32, 1.0f);
      }
      const bool pointSelected = selected && tools.selection.point == i;
      drawList->AddCircleFilled(toImVec(*p), radius + 1.5f, kShadowColour);
      if (pointSelected)
        drawList->AddCircleFilled(toImVec(*p), radius, colour);
      else
        drawList->AddCircle(toImVec(*p), radius, colour, 16, 2.0f);
    }
  }
  if (tools.drawing.splineStart)
    if (const auto p = projection.screenPoint(directionFromSkyPoint(*tools.drawing.splineStart))) {
      const ImVec2 c = toImVec(*p);
      drawList->AddQuad({c.x, c.y - 7}, {c.x + 7, c.y}, {c.x, c.y + 7}, {c.x - 7, c.y}, kSelectedColour, 2.0f);
    }

  if (const auto sun =
          projection.screenPoint(directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg))) {
    const bool hot = hovered == HandleRef{HandleKind::Sun};
    const ImVec2 c = toImVec(*sun);
    const float r = hot ? 12.0f : 10.0f;
    drawList->AddCircle(c, r + 1.0f, kShadowColour, 24, 3.0f);
    drawList->AddCircle(c, r, kSunColour, 24, 2.0f);
    for (const ImVec2 d : {ImVec2(1, 0), ImVec2(-1, 0), ImVec2(0, 1), ImVec2(0, -1)})
      drawList->AddLine(ImVec2(c.x + d.x * (r + 3), c.y + d.y * (r + 3)),
                        ImVec2(c.x + d.x * (r + 8), c.y + d.y * (r + 8)), kSunColour, 2.0f);
  }
}

void PreviewWindow::drawStatusLine() const {
  if (stats_.fullPassMs)
    ImGui::Text("Sky pass %.1f ms at %d x %d (%s)%s", *stats_.fullPassMs, stats_.fullSize.x, stats_.fullSize.y,
                stats_.timingSource.c_str(), stats_.shownScale < 1.0 ? "  -  draft, refining" : "");
  if (stats_.panoramaHeight > 0) {
    ImGui::SameLine();
    if (stats_.panoramaRows >= stats_.panoramaHeight)
      ImGui::TextDisabled("  clouds from the panorama");
    else
      ImGui::TextDisabled("  cloud panorama %d%%", int(100.0 * stats_.panoramaRows / stats_.panoramaHeight));
  }
  else
    ImGui::TextDisabled("Sky pass: measuring...");
  ImGui::SameLine();
  ImGui::TextDisabled("  |  frame %.1f ms", 1000.0f / std::max(ImGui::GetIO().Framerate, 1e-3f));
}

void PreviewWindow::draw(StyleDocument& document, ViewState& view, EditingTools& tools, SkyPreview* preview,
                         const std::string& rendererError, double now) {
  if (!ImGui::Begin("Preview")) {
    ImGui::End();
    settled_ = true;
    return;
  }
  drawViewTabs(view);
  drawToolBar(view, tools);
  handleKeys(document, tools);

  const float statusHeight = ImGui::GetFrameHeightWithSpacing();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImVec2 available = ImGui::GetContentRegionAvail();
  available.y -= statusHeight;
  const ScreenRect area{glm::floor(toVec(origin)),
                        glm::max(glm::floor(glm::dvec2(available.x, available.y)), glm::dvec2(16.0))};
  ImGui::InvisibleButton("##sky", toImVec(area.size),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const SkyItemState item{ImGui::IsItemHovered(), ImGui::IsItemActivated(), ImGui::IsItemActive()};

  const ViewProjection projection = view.view == PreviewView::Camera ? ViewProjection::camera(view.camera, area)
                                    : view.view == PreviewView::Dome ? ViewProjection::dome(area)
                                                                     : ViewProjection::cubeCross(area);
  handleMouse(item, projection, document, view, tools, now);
  // The camera may have moved: lay the view out again for the image and its overlay.
  const ViewProjection shown =
      view.view == PreviewView::Camera ? ViewProjection::camera(view.camera, area) : projection;

  ImDrawList* drawList = ImGui::GetWindowDrawList();
  drawList->PushClipRect(toImVec(area.min), toImVec(area.max()), true);
  drawList->AddRectFilled(toImVec(area.min), toImVec(area.max()), IM_COL32(12, 12, 16, 255));
  if (preview) {
    collectTimings(*preview);
    refreshImage(shown, document, view, *preview, now);
    const ImTextureID texture = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(preview->texture()));
    drawList->AddImage(texture, toImVec(shown.imageRect().min), toImVec(shown.imageRect().max()),
                       toImVec(preview->uvTopLeft()), toImVec(preview->uvBottomRight()));
  } else {
    settled_ = true;
  }
  const std::optional<HandleRef> hovered =
      item.hovered ? handleAt(document.style(), shown, toVec(ImGui::GetIO().MousePos), kHandleRadius) : std::nullopt;
  if (hovered) ImGui::SetMouseCursor(ImGuiMouseCursor_Hand);
  drawOverlay(drawList, shown, document.style(), tools, hovered);
  const std::string& error = !rendererError.empty() ? rendererError : styleError_;
  if (!error.empty()) {
    drawList->AddRectFilled(toImVec(area.min), toImVec(area.min + glm::dvec2(area.size.x, 60.0)),
                            IM_COL32(90, 0, 0, 220));
    drawList->AddText(nullptr, 0.0f, toImVec(area.min + glm::dvec2(8.0)), IM_COL32(255, 255, 255, 255), error.c_str(),
                      nullptr, float(area.size.x) - 16.0f);
  }
  drawList->PopClipRect();
  drawStatusLine();
  ImGui::End();
}

}  // namespace sky::editor
