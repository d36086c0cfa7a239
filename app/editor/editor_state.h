// The editor's UI state: how the artist is looking at the sky and what the mouse does in the
// preview. None of it is part of the style (it is neither saved nor undone); the app owns one
// instance and hands it to the panels and the preview window (no function-local statics).
#pragma once

#include <optional>
#include <string>

#include "editor/picking.h"
#include "sky_core/camera.h"
#include "sky_core/style.h"

namespace sky::editor {

// What a left click or drag in the preview does (handles can always be dragged).
enum class PreviewTool { Look, PlaceSun, AddPoints };

struct ShapeSelection {
  int shape = -1;
  int point = -1;
};

struct ShapeDrawing {
  // With the AddPoints tool and no shape selected, the next click starts a shape of this kind.
  CloudShapeKind newShapeKind = CloudShapeKind::Points;
  // A new spline's first point, held until the second click creates the shape (a spline
  // needs two points to be a valid style).
  std::optional<SkyPoint> splineStart;
};

struct ViewState {
  PreviewView view = PreviewView::Camera;
  Camera camera{0.0, 15.0, 75.0};
};

struct EditingTools {
  PreviewTool tool = PreviewTool::Look;
  ShapeSelection selection;
  ShapeDrawing drawing;
};

}  // namespace sky::editor
