#include "editor/picking.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sky_core/model.h"
#include "sky_core/sky_params.h"

namespace sky::editor {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegrees = 180.0 / kPi;

// The image's (s, t) in [0, 1] (t = 0 the top) of a screen point, and back.
glm::dvec2 imageCoordinates(const ScreenRect& rect, const glm::dvec2& screen) {
  return (screen - rect.min) / rect.size;
}
glm::dvec2 screenFromImage(const ScreenRect& rect, const glm::dvec2& st) { return rect.min + st * rect.size; }

// The largest square centred in `area`.
ScreenRect centredSquare(const ScreenRect& area) {
  const double side = std::min(area.size.x, area.size.y);
  return {area.min + 0.5 * (area.size - glm::dvec2(side)), glm::dvec2(side)};
}

// Inverse of faceDirection: the (s, t) at which a basis' view looks along d, none behind it.
std::optional<glm::dvec2> faceCoordinates(const ViewBasis& b, const glm::dvec3& d) {
  const double along = glm::dot(d, b.forward);
  if (!(along > 1e-9)) return std::nullopt;
  const double a = glm::dot(d, b.right) / (glm::dot(b.right, b.right) * along);
  const double c = glm::dot(d, b.down) / (glm::dot(b.down, b.down) * along);
  return glm::dvec2(0.5 * (a + 1.0), 0.5 * (c + 1.0));
}

// Inverse of domeDirection: zenith at the centre, the horizon on the inscribed circle.
glm::dvec2 domeCoordinates(const glm::dvec3& d) {
  const double elevation = std::asin(std::clamp(d.y, -1.0, 1.0));
  const double r = 1.0 - elevation / (0.5 * kPi);
  const double azimuth = std::atan2(d.x, -d.z);
  const double x = r * std::sin(azimuth), y = r * std::cos(azimuth);
  return {0.5 * (x + 1.0), 0.5 * (1.0 - y)};
}

std::optional<glm::ivec2> crossCellOfFace(int face) {
  for (int row = 0; row < 3; ++row)
    for (int column = 0; column < 4; ++column)
      if (kCrossCells[row][column] == face) return glm::ivec2(column, row);
  return std::nullopt;
}

}  // namespace

bool ScreenRect::contains(const glm::dvec2& p) const {
  return p.x >= min.x && p.y >= min.y && p.x < min.x + size.x && p.y < min.y + size.y;
}

ViewProjection ViewProjection::camera(const Camera& camera, const ScreenRect& area) {
  ViewProjection p;
  p.view_ = PreviewView::Camera;
  p.camera_ = camera;
  p.image_ = area;
  const int width = std::max(1, int(std::lround(area.size.x))), height = std::max(1, int(std::lround(area.size.y)));
  p.cameraBasis_ = cameraBasis(camera, width, height);
  return p;
}

ViewProjection ViewProjection::dome(const ScreenRect& area) {
  ViewProjection p;
  p.view_ = PreviewView::Dome;
  p.image_ = centredSquare(area);
  return p;
}

ViewProjection ViewProjection::cubeCross(const ScreenRect& area, EngineTarget target) {
  ViewProjection p;
  p.view_ = PreviewView::CubeCross;
  p.cell_ = std::floor(std::min(area.size.x / 4.0, area.size.y / 3.0));
  const glm::dvec2 size(4.0 * p.cell_, 3.0 * p.cell_);
  p.image_ = {glm::floor(area.min + 0.5 * (area.size - size)), size};
  p.cubeToStyle_ = cubeToStyle(targetConvention(target));
  return p;
}

ScreenRect ViewProjection::crossCell(int face) const {
  const auto cell = crossCellOfFace(face);
  if (!cell) return {};
  return {image_.min + glm::dvec2(*cell) * cell_, glm::dvec2(cell_)};
}

ViewBasis ViewProjection::crossFaceBasis(int face) const {
  const ViewBasis gl = glFaceBasis(face);
  return {cubeToStyle_ * gl.forward, cubeToStyle_ * gl.right, cubeToStyle_ * gl.down};
}

std::optional<glm::dvec3> ViewProjection::directionAt(const glm::dvec2& screen) const {
  switch (view_) {
    case PreviewView::Camera: {
      const glm::dvec2 st = imageCoordinates(image_, screen);
      return dbl::faceDirection(cameraBasis_.forward, cameraBasis_.right, cameraBasis_.down, st.x, st.y);
    }
    case PreviewView::Dome: {
      const glm::dvec2 st = imageCoordinates(image_, screen);
      return glm::normalize(dbl::domeDirection(st.x, st.y));
    }
    case PreviewView::CubeCross: {
      if (!(cell_ > 0.0) || !image_.contains(screen)) return std::nullopt;
      const glm::dvec2 local = (screen - image_.min) / cell_;
      const int column = std::min(3, int(local.x)), row = std::min(2, int(local.y));
      const int face = kCrossCells[row][column];
      if (face < 0) return std::nullopt;
      const ViewBasis b = crossFaceBasis(face);
      return dbl::faceDirection(b.forward, b.right, b.down, local.x - column, local.y - row);
    }
  }
  return std::nullopt;
}

std::optional<glm::dvec2> ViewProjection::screenPoint(const glm::dvec3& direction) const {
  switch (view_) {
    case PreviewView::Camera: {
      const auto st = faceCoordinates(cameraBasis_, direction);
      if (!st) return std::nullopt;
      return screenFromImage(image_, *st);
    }
    case PreviewView::Dome: return screenFromImage(image_, domeCoordinates(direction));
    case PreviewView::CubeCross: {
      // cubeToStyle is orthogonal (rotations and axis flips): its inverse is its transpose.
      const FaceCoordinate c = glCubeLookup(glm::transpose(cubeToStyle_) * direction);
      const ScreenRect cell = crossCell(c.face);
      if (!(cell.size.x > 0.0)) return std::nullopt;
      return cell.min + glm::dvec2(c.s, c.t) * cell_;
    }
  }
  return std::nullopt;
}

SkyPoint skyPointFromDirection(const glm::dvec3& direction) {
  const glm::dvec3 d = glm::normalize(direction);
  return {std::atan2(d.x, -d.z) * kDegrees, std::asin(std::clamp(d.y, -1.0, 1.0)) * kDegrees};
}

glm::dvec3 directionFromSkyPoint(const SkyPoint& point) {
  return directionFromAzimuthElevation(point.azimuthDeg, point.elevationDeg);
}

std::vector<glm::dvec3> horizonDirections(int samples) {
  std::vector<glm::dvec3> directions;
  samples = std::max(samples, 3);
  for (int i = 0; i <= samples; ++i) directions.push_back(directionFromAzimuthElevation(360.0 * i / samples, 0.0));
  return directions;
}

std::vector<std::vector<glm::dvec2>> projectPath(const ViewProjection& projection,
                                                 const std::vector<glm::dvec3>& directions, double maxJumpPixels) {
  std::vector<std::vector<glm::dvec2>> polylines(1);
  for (const glm::dvec3& d : directions) {
    const auto point = projection.screenPoint(d);
    std::vector<glm::dvec2>& current = polylines.back();
    const bool jump = point && !current.empty() && glm::length(*point - current.back()) > maxJumpPixels;
    if ((!point || jump) && !current.empty()) polylines.emplace_back();
    if (point) polylines.back().push_back(*point);
  }
  std::erase_if(polylines, [](const std::vector<glm::dvec2>& line) { return line.size() < 2; });
  return polylines;
}

std::optional<HandleRef> handleAt(const Style& style, const ViewProjection& projection, const glm::dvec2& mouse,
                                  double radiusPixels) {
  std::optional<HandleRef> best;
  double bestDistance = radiusPixels;
  const auto consider = [&](const glm::dvec3& direction, const HandleRef& handle) {
    const auto point = projection.screenPoint(direction);
    if (!point) return;
    const double distance = glm::length(*point - mouse);
    if (distance <= bestDistance) {
      bestDistance = distance;
      best = handle;
    }
  };
  consider(directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg), {HandleKind::Sun});
  // Shapes after the sun: on a tie, the control point wins (the sun has its own tool).
  for (int s = 0; s < int(style.clouds.shapes.size()); ++s) {
    const auto& points = style.clouds.shapes[size_t(s)].points;
    for (int i = 0; i < int(points.size()); ++i)
      consider(directionFromSkyPoint(points[size_t(i)]), {HandleKind::ShapePoint, s, i});
  }
  return best;
}

Camera orbitCamera(const Camera& camera, const glm::dvec2& dragPixels, double viewHeightPixels) {
  // At the centre of the view one pixel spans 2 tan(fov/2) / height radians.
  const double radiansPerPixel = 2.0 * std::tan(0.5 * camera.fovYDeg / kDegrees) / std::max(viewHeightPixels, 1.0);
  Camera next = camera;
  next.yawDeg = std::remainder(camera.yawDeg - dragPixels.x * radiansPerPixel * kDegrees, 360.0);
  next.pitchDeg =
      std::clamp(camera.pitchDeg + dragPixels.y * radiansPerPixel * kDegrees, -kMaxCameraPitchDeg, kMaxCameraPitchDeg);
  return next;
}

Camera zoomCamera(const Camera& camera, double wheelSteps) {
  Camera next = camera;
  next.fovYDeg = std::clamp(camera.fovYDeg * std::pow(0.9, wheelSteps), kMinFieldOfViewDeg, kMaxFieldOfViewDeg);
  return next;
}

}  // namespace sky::editor
