// Engine conventions: which layout and format each engine loads, how
// its cube faces are oriented and named, and how its panoramas are turned.
//
// A cube face is always described the OpenGL way (major axis, sc, tc) in the axes the
// engine's cube lookup receives; cubeToStyle() maps those into the style frame.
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

// One row per engine. Three separate facts, each from the engine's own code (OpenGL's cube-map table;
// tests/test_engines.cpp re-derives each from the engine's formula, not from this table):
//   1. its world: how its axes sit in the style frame (right-handed, +Y up, -Z forward);
//   2. its cube sampling: the direction it hands the GPU's cube lookup for a world direction
//      (the world direction itself, except three.js, which samples a CubeTexture with x negated);
//   3. its panorama: which of its world axes the centre column (u = 0.5) and the column at
//      u = 0.75 look along, and which is up.
// Everything else (face bases, the panorama's yaw, the sidecar's engine-axes sun) is derived.
struct TargetConvention {
  EngineTarget target;
  std::string displayName;
  CubeLayout defaultLayout;
  ImageFormat defaultFormat;
  std::vector<CubeLayout> layouts;       // what the engine can load
  std::string layoutsWhy;                // why not the others, for the refusal ("" when it loads all)
  glm::dmat3 worldToStyle;               // engine world axes -> style frame (columns: its X, Y, Z)
  std::string worldAxes;                 // the same in words ("left-handed, Z up, X forward")
  glm::dmat3 cubeLookupFromWorld;        // engine world direction -> the direction its cube lookup gets
  glm::dvec3 panoramaCentre;             // engine world axis at u = 0.5 (on the horizon)
  glm::dvec3 panoramaThreeQuarters;      // engine world axis at u = 0.75
  glm::dvec3 panoramaUp;                 // engine world axis at the top row
  std::array<std::string, 6> faceSlots;  // an extra name per face (Unity's skybox slots), or ""
  std::string howToLoad;                 // one line for the README and the sidecar
};

const TargetConvention& targetConvention(EngineTarget target);

// The OpenGL face basis of face f in its own axes.
ViewBasis glFaceBasis(int face);
// The basis of the engine's face f in the style frame.
ViewBasis targetFaceBasis(const TargetConvention& t, int face);
// The engine's cube-lookup axes -> the style frame (worldToStyle after undoing the lookup's flip).
glm::dmat3 cubeToStyle(const TargetConvention& t);
// The style frame -> the engine's world axes (for the sidecar's sun and lights).
glm::dmat3 styleToWorld(const TargetConvention& t);
// projection.glsl's yaw that puts the engine's panorama centre where the engine samples it.
double panoramaYawRadians(const TargetConvention& t);
// The panorama centre column's direction in the style frame, in words ("+X", "-Z", ...).
std::string panoramaCentreInStyle(const TargetConvention& t);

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
