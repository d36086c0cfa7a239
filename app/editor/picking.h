// Screen <-> sky for the editor's previews, window-less and tested: where a click lands on
// the sky, where a control point or the sun sits on screen, and how the camera view turns.
// Each view uses the texel -> direction mapping the GPU draws it with (shaders/
// projection.glsl): the camera view is a sky::cameraBasis view (faceDirection), the dome view
// is domeDirection, the cube cross is the OpenGL target's six faces laid out as kCrossCells.
#pragma once

#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "sky_core/camera.h"
#include "sky_core/style.h"
#include "sky_export/targets.h"

namespace sky::editor {

// A rectangle on screen in ImGui pixels: origin at the top-left, y down.
struct ScreenRect {
  glm::dvec2 min{0.0, 0.0};
  glm::dvec2 size{0.0, 0.0};
  glm::dvec2 max() const { return min + size; }
  bool contains(const glm::dvec2& p) const;
};

enum class PreviewView { Camera, Dome, CubeCross };

// One preview's placement on screen and its mapping between screen points and directions
// (style frame, +Y up).
class ViewProjection {
 public:
  // The camera's image fills `area` (its aspect is the area's, rounded to whole pixels).
  static ViewProjection camera(const Camera& camera, const ScreenRect& area);
  // The dome fisheye in the largest square centred in `area`.
  static ViewProjection dome(const ScreenRect& area);
  // The horizontal cross (4 x 3 square cells) centred in `area`, faces as `target` writes them.
  static ViewProjection cubeCross(const ScreenRect& area, EngineTarget target = EngineTarget::OpenGL);

  PreviewView view() const { return view_; }
  const Camera& cameraSettings() const { return camera_; }
  // Where the image is drawn: the camera's area, the dome's square, the cross's 4 x 3 cells.
  const ScreenRect& imageRect() const { return image_; }
  double crossCellSize() const { return cell_; }
  // A face's cell of the cross (an empty rect if the face is not in the layout).
  ScreenRect crossCell(int face) const;
  // The basis a face of the cross is drawn with (style frame).
  ViewBasis crossFaceBasis(int face) const;

  // The direction seen at a screen point; none in the cross's empty cells or outside it.
  // Camera and dome points outside the image still map (a drag may leave the image).
  std::optional<glm::dvec3> directionAt(const glm::dvec2& screen) const;
  // Where a unit direction appears; none behind the camera.
  std::optional<glm::dvec2> screenPoint(const glm::dvec3& direction) const;

 private:
  ViewProjection() = default;
  PreviewView view_ = PreviewView::Camera;
  Camera camera_;
  ViewBasis cameraBasis_{};
  ScreenRect image_;
  double cell_ = 0.0;
  glm::dmat3 cubeToStyle_{1.0};  // the target's cube-lookup axes -> the style frame
};

// Azimuth/elevation (degrees, the style's convention) of a unit direction, and back.
SkyPoint skyPointFromDirection(const glm::dvec3& direction);
glm::dvec3 directionFromSkyPoint(const SkyPoint& point);

// Directions along the horizon (elevation 0), `samples` + 1 of them, the last equal to the first.
std::vector<glm::dvec3> horizonDirections(int samples);

// A path of directions as screen polylines: split where a point is not visible or where two
// neighbours land more than maxJumpPixels apart (the cross's face seams, a wrap around).
std::vector<std::vector<glm::dvec2>> projectPath(const ViewProjection& projection,
                                                 const std::vector<glm::dvec3>& directions, double maxJumpPixels);

// The on-screen handles: the sun and every control point of every cloud shape.
enum class HandleKind { Sun, ShapePoint };
struct HandleRef {
  HandleKind kind = HandleKind::Sun;
  int shape = -1;
  int point = -1;
  friend bool operator==(const HandleRef&, const HandleRef&) = default;
};
// The nearest handle within radiusPixels of `mouse`, if any.
std::optional<HandleRef> handleAt(const Style& style, const ViewProjection& projection, const glm::dvec2& mouse,
                                  double radiusPixels);

// Camera control: dragging grabs the sky (a drag to the right turns the view left), at the
// angular rate that keeps the sky under the cursor at the centre; the mouse wheel zooms.
inline constexpr double kMinFieldOfViewDeg = 10.0;
inline constexpr double kMaxFieldOfViewDeg = 150.0;
inline constexpr double kMaxCameraPitchDeg = 89.5;
Camera orbitCamera(const Camera& camera, const glm::dvec2& dragPixels, double viewHeightPixels);
Camera zoomCamera(const Camera& camera, double wheelSteps);

}  // namespace sky::editor
