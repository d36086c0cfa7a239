// Editing the cloud shapes of a style (points: blobs; splines: strokes, optionally closed and
// filled), keeping every step a style the loader accepts: a points shape has at least one
// point, an open spline two, a closed spline three, and no shape or point count exceeds the
// format's limits. Pure functions on a Style; StyleDocument wraps them as undoable edits.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "sky_core/style.h"

namespace sky::editor {

// The fewest points the style format accepts for this shape.
std::size_t minimumPoints(const CloudShape& shape);
std::size_t minimumPoints(CloudShapeKind kind, bool closed);

// Azimuth wrapped to (-180, 180], elevation clamped to [-90, 90].
SkyPoint normalisedSkyPoint(const SkyPoint& point);

// A new shape with its first points (at least minimumPoints(kind, false)); its index, or none
// when the style already has kMaxCloudShapes shapes or too few or too many points are given.
std::optional<int> addShape(Style& style, CloudShapeKind kind, const std::vector<SkyPoint>& points);
bool deleteShape(Style& style, int shape);

// Appends a control point; its index, or none for a bad shape or a full one.
std::optional<int> addPoint(Style& style, int shape, const SkyPoint& point);
bool movePoint(Style& style, int shape, int point, const SkyPoint& to);

// What removing a point did: a point at a shape's minimum takes the shape with it, except that
// a closed spline of three points opens (and stops filling) to keep its other two.
enum class PointRemoval { Rejected, PointRemoved, SplineOpened, ShapeRemoved };
PointRemoval deletePoint(Style& style, int shape, int point);

// Closing needs a spline of at least three points; opening also turns fill off.
bool setSplineClosed(Style& style, int shape, bool closed);
// Filling needs a closed spline.
bool setSplineFilled(Style& style, int shape, bool fill);

}  // namespace sky::editor
