#include "sky_export/targets.h"

#include <cmath>

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dmat3 diagonal(double x, double y, double z) { return glm::dmat3(glm::dvec3(x, 0, 0), glm::dvec3(0, y, 0), glm::dvec3(0, 0, z)); }

const std::vector<CubeLayout> kAllLayouts = {CubeLayout::Faces, CubeLayout::Strip, CubeLayout::Cross, CubeLayout::Equirect};

std::vector<TargetConvention> makeConventions() {
  const std::array<std::string, 6> noSlots{};
  return {
      {EngineTarget::OpenGL, "OpenGL", CubeLayout::Faces, ImageFormat::Exr, kAllLayouts, diagonal(1, 1, 1), noSlots, 0.0,
       "+Z",
       "glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + i, ...) with the files _px _nx _py _ny _pz _nz in that order; "
       "panoramas follow OpenEXR's lat-long convention (centre column +Z)"},
      {EngineTarget::Unity, "Unity", CubeLayout::Equirect, ImageFormat::Exr, kAllLayouts, diagonal(1, 1, -1),
       {"left", "right", "up", "down", "front", "back"}, kPi / 2, "+X",
       "import the .exr, Texture Shape = Cube (Mapping: Auto detects the lat-long, 6x1 strip or cross), then a "
       "Skybox/Cubemap material; six faces go to Skybox/6 Sided (Front=+Z, Back=-Z, Left=+X, Right=-X, Up, Down)"},
      {EngineTarget::Unreal, "Unreal Engine", CubeLayout::Equirect, ImageFormat::Hdr, {CubeLayout::Equirect},
       diagonal(1, 1, -1), noSlots, kPi, "-Z (forward, Unreal +X)",
       "import the lat-long .hdr: it becomes a TextureCube; use it in a Sky Light (SLS Specified Cubemap) or on a "
       "sky sphere material"},
      {EngineTarget::Godot, "Godot 4", CubeLayout::Equirect, ImageFormat::Exr, kAllLayouts, diagonal(1, 1, 1), noSlots,
       kPi, "-Z (forward)",
       "WorldEnvironment > Environment > Sky > PanoramaSkyMaterial with the panorama; a 6x1 strip imports as "
       "Cubemap (slices 6x1, order X+ X- Y+ Y- Z+ Z-)"},
      {EngineTarget::ThreeJs, "three.js", CubeLayout::Faces, ImageFormat::Hdr, {CubeLayout::Faces, CubeLayout::Equirect},
       diagonal(-1, 1, 1), noSlots, kPi / 2, "+X",
       "new HDRLoader().load(...) per face into a CubeTexture (px, nx, py, ny, pz, nz), or the equirect with "
       "texture.mapping = THREE.EquirectangularReflectionMapping; scene.background = texture"},
      {EngineTarget::Babylon, "Babylon.js", CubeLayout::Faces, ImageFormat::Png,
       {CubeLayout::Faces, CubeLayout::Equirect}, diagonal(1, 1, -1), noSlots, kPi, "-Z (Babylon +Z)",
       "new BABYLON.CubeTexture(\"dir/name\", scene) finds name_px.png ... name_nz.png; an equirect .hdr goes to "
       "new BABYLON.HDRCubeTexture(url, scene, size)"},
      {EngineTarget::Blender, "Blender", CubeLayout::Equirect, ImageFormat::Exr, {CubeLayout::Equirect},
       diagonal(1, 1, 1), noSlots, kPi / 2, "+X",
       "World > Surface > Environment Texture (Equirectangular) with the .exr; Blender is Z-up: the style's +Y "
       "is Blender's +Z and the panorama's centre is Blender's +X"},
  };
}

}  // namespace

const char* toString(CubeLayout layout) {
  switch (layout) {
    case CubeLayout::Faces: return "faces";
    case CubeLayout::Strip: return "strip";
    case CubeLayout::Cross: return "cross";
    case CubeLayout::Equirect: return "equirect";
  }
  return "faces";
}

const char* toString(ImageFormat format) {
  switch (format) {
    case ImageFormat::Exr: return "exr";
    case ImageFormat::Hdr: return "hdr";
    case ImageFormat::Png: return "png";
  }
  return "exr";
}

const char* fileExtension(ImageFormat format) {
  switch (format) {
    case ImageFormat::Exr: return ".exr";
    case ImageFormat::Hdr: return ".hdr";
    case ImageFormat::Png: return ".png";
  }
  return ".exr";
}

const char* toString(EngineTarget target) {
  switch (target) {
    case EngineTarget::OpenGL: return "opengl";
    case EngineTarget::Unity: return "unity";
    case EngineTarget::Unreal: return "unreal";
    case EngineTarget::Godot: return "godot";
    case EngineTarget::ThreeJs: return "threejs";
    case EngineTarget::Babylon: return "babylon";
    case EngineTarget::Blender: return "blender";
  }
  return "opengl";
}

std::optional<CubeLayout> parseLayout(const std::string& s) {
  for (CubeLayout l : kAllLayouts)
    if (s == toString(l)) return l;
  return std::nullopt;
}

std::optional<ImageFormat> parseImageFormat(const std::string& s) {
  for (ImageFormat f : {ImageFormat::Exr, ImageFormat::Hdr, ImageFormat::Png})
    if (s == toString(f)) return f;
  return std::nullopt;
}

std::optional<EngineTarget> parseTarget(const std::string& s) {
  for (const TargetConvention& t : makeConventions())
    if (s == toString(t.target)) return t.target;
  return std::nullopt;
}

const TargetConvention& targetConvention(EngineTarget target) {
  static const std::vector<TargetConvention> conventions = makeConventions();
  for (const TargetConvention& t : conventions)
    if (t.target == target) return t;
  return conventions.front();
}

ViewBasis glFaceBasis(int face) {
  // forward = major axis; right = +sc; down = +tc (REFERENCE.md §10).
  switch (face) {
    case 0: return {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}};
    case 1: return {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}};
    case 2: return {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
    case 3: return {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}};
    case 4: return {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}};
    default: return {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}};
  }
}

ViewBasis targetFaceBasis(const TargetConvention& t, int face) {
  const ViewBasis gl = glFaceBasis(face);
  return {t.engineToStyle * gl.forward, t.engineToStyle * gl.right, t.engineToStyle * gl.down};
}

FaceCoordinate glCubeLookup(const glm::dvec3& d) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  int face;
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    ma = ax;
    face = d.x >= 0 ? 0 : 1;
    sc = d.x >= 0 ? -d.z : d.z;
    tc = -d.y;
  } else if (ay >= az) {
    ma = ay;
    face = d.y >= 0 ? 2 : 3;
    sc = d.x;
    tc = d.y >= 0 ? d.z : -d.z;
  } else {
    ma = az;
    face = d.z >= 0 ? 4 : 5;
    sc = d.z >= 0 ? d.x : -d.x;
    tc = -d.y;
  }
  return {face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)};
}

}  // namespace sky
