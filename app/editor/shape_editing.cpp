#include "editor/shape_editing.h"

#include <algorithm>
#include <cmath>

#include "sky_core/style_json.h"

namespace sky::editor {
namespace {

CloudShape* shapeAt(Style& style, int shape) {
  if (shape < 0 || shape >= int(style.clouds.shapes.size())) return nullptr;
  return &style.clouds.shapes[size_t(shape)];
}

}  // namespace

std::size_t minimumPoints(CloudShapeKind kind, bool closed) {
  if (kind == CloudShapeKind::Points) return 1;
  return closed ? 3 : 2;
}

std::size_t minimumPoints(const CloudShape& shape) { return minimumPoints(shape.kind, shape.closed); }

SkyPoint normalisedSkyPoint(const SkyPoint& point) {
  double azimuth = std::remainder(point.azimuthDeg, 360.0);
  if (azimuth == -180.0) azimuth = 180.0;
  return {azimuth, std::clamp(point.elevationDeg, -90.0, 90.0)};
}

std::optional<int> addShape(Style& style, CloudShapeKind kind, const std::vector<SkyPoint>& points) {
  if (style.clouds.shapes.size() >= kMaxCloudShapes) return std::nullopt;
  if (points.size() < minimumPoints(kind, false) || points.size() > kMaxShapePoints) return std::nullopt;
  CloudShape shape;
  shape.kind = kind;
  for (const SkyPoint& p : points) shape.points.push_back(normalisedSkyPoint(p));
  style.clouds.shapes.push_back(std::move(shape));
  return int(style.clouds.shapes.size()) - 1;
}

bool deleteShape(Style& style, int shape) {
  if (!shapeAt(style, shape)) return false;
  style.clouds.shapes.erase(style.clouds.shapes.begin() + shape);
  return true;
}

std::optional<int> addPoint(Style& style, int shape, const SkyPoint& point) {
  CloudShape* s = shapeAt(style, shape);
  if (!s || s->points.size() >= kMaxShapePoints) return std::nullopt;
  s->points.push_back(normalisedSkyPoint(point));
  return int(s->points.size()) - 1;
}

bool movePoint(Style& style, int shape, int point, const SkyPoint& to) {
  CloudShape* s = shapeAt(style, shape);
  if (!s || point < 0 || point >= int(s->points.size())) return false;
  s->points[size_t(point)] = normalisedSkyPoint(to);
  return true;
}

PointRemoval deletePoint(Style& style, int shape, int point) {
  CloudShape* s = shapeAt(style, shape);
  if (!s || point < 0 || point >= int(s->points.size())) return PointRemoval::Rejected;
  if (s->points.size() > minimumPoints(*s)) {
    s->points.erase(s->points.begin() + point);
    return PointRemoval::PointRemoved;
  }
  if (s->kind == CloudShapeKind::Spline && s->closed) {
    s->points.erase(s->points.begin() + point);
    s->closed = false;
    s->fill = false;
    return PointRemoval::SplineOpened;
  }
  deleteShape(style, shape);
  return PointRemoval::ShapeRemoved;
}

bool setSplineClosed(Style& style, int shape, bool closed) {
  CloudShape* s = shapeAt(style, shape);
  if (!s || s->kind != CloudShapeKind::Spline) return false;
  if (closed && s->points.size() < minimumPoints(CloudShapeKind::Spline, true)) return false;
  s->closed = closed;
  if (!closed) s->fill = false;
  return true;
}

bool setSplineFilled(Style& style, int shape, bool fill) {
  CloudShape* s = shapeAt(style, shape);
  if (!s || s->kind != CloudShapeKind::Spline || (fill && !s->closed)) return false;
  s->fill = fill;
  return true;
}

}  // namespace sky::editor
