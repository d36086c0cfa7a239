// Engine conventions (REFERENCE.md §10): which layout and format each engine loads, how
// its cube faces are oriented and named, and how its panoramas are turned.
//
// A cube face is always described the OpenGL way in the *engine's* axes (major axis,
// sc, tc); engineToStyle maps those axes into the style frame (right-handed, +Y up,
// -Z forward). That one matrix captures each engine: three.js samples its cube with x
// negated, Unity and Babylon.js are left-handed (z negated), OpenGL and Godot match the
// style frame.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "sky_core/camera.h"

namespace sky {

enum class CubeLayout { Faces, Strip, Cross, Equirect };
enum class ImageFormat { Exr, Hdr, Png };
enum class EngineTarget { OpenGL, Unity, Unreal, Godot, ThreeJs, Babylon, Blender };

const char* toString(CubeLayout layout);
const char* toString(ImageFormat format);
const char* toString(EngineTarget target);
std::optional<CubeLayout> parseLayout(const std::string& s);
std::optional<ImageFormat> parseImageFormat(const std::string& s);
std::optional<EngineTarget> parseTarget(const std::string& s);
const char* fileExtension(ImageFormat format);

// Faces in OpenGL order: +X -X +Y -Y +Z -Z (engine axes).
inline constexpr std::array<const char*, 6> kFaceIds = {"px", "nx", "py", "ny", "pz", "nz"};
inline constexpr std::array<const char*, 6> kFaceAxes = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

struct TargetConvention {
  EngineTarget target;
  std::string displayName;
  CubeLayout defaultLayout;
  ImageFormat defaultFormat;
  std::vector<CubeLayout> layouts;    // what the engine can load
  glm::dmat3 engineToStyle;           // engine axes -> style frame (columns: images of X, Y, Z)
  std::array<std::string, 6> faceSlots;  // an extra name per face (Unity's skybox slots), or ""
  double equirectYawRadians;          // projection.glsl's yaw for this engine's panoramas
  std::string panoramaCentre;         // what the centre column looks at, in the style frame
  std::string howToLoad;              // one line for the README and the sidecar
};

const TargetConvention& targetConvention(EngineTarget target);

// The OpenGL face basis (REFERENCE.md §10) of face f in its own axes.
ViewBasis glFaceBasis(int face);
// The basis of the engine's face f in the style frame.
ViewBasis targetFaceBasis(const TargetConvention& t, int face);

// OpenGL's cube lookup: the face a direction selects and its (s, t) in [0, 1], t = 0 the top
// row. Written from the specification's major-axis table, independently of glFaceBasis.
struct FaceCoordinate {
  int face;
  double s;
  double t;
};
FaceCoordinate glCubeLookup(const glm::dvec3& direction);

// The horizontal cross: which face sits in each cell of the 4 x 3 grid (-1 = empty).
//        .  +Y   .   .
//       -X  +Z  +X  -Z
//        .  -Y   .   .
inline constexpr int kCrossCells[3][4] = {{-1, 2, -1, -1}, {1, 4, 0, 5}, {-1, 3, -1, -1}};

}  // namespace sky
