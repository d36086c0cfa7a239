#include "sky_export/targets.h"

#include <cmath>
#include <stdexcept>

namespace sky {
namespace {

constexpr double kPi = 3.14159265358979323846;

glm::dmat3 diagonal(double x, double y, double z) { return glm::dmat3(glm::dvec3(x, 0, 0), glm::dvec3(0, y, 0), glm::dvec3(0, 0, z)); }
// The engine's X, Y and Z axes as style-frame vectors (the matrix's columns).
glm::dmat3 axes(glm::dvec3 x, glm::dvec3 y, glm::dvec3 z) { return glm::dmat3(x, y, z); }

const std::vector<CubeLayout> kAllLayouts = {CubeLayout::Faces, CubeLayout::Strip, CubeLayout::Cross, CubeLayout::Equirect};

const glm::dvec3 kX(1, 0, 0), kY(0, 1, 0), kZ(0, 0, 1);

std::vector<TargetConvention> makeConventions() {
  const std::array<std::string, 6> noSlots{};
  const glm::dmat3 same(1.0);
  // Left-handed, +Y up, +Z forward (Unity, Babylon.js): the style's -Z forward is their +Z.
  const glm::dmat3 leftHandedYUp = diagonal(1, 1, -1);
  return {
      {EngineTarget::OpenGL, "OpenGL", CubeLayout::Faces, ImageFormat::Exr, kAllLayouts, "", same,
       "right-handed, +Y up, -Z forward (the style frame)", same,
       // OpenEXR's lat-long (ImfEnvmap.cpp LatLongMap): centre +Z, u = 0.25 +X.
       kZ, -kX, kY, noSlots,
       "glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + i, ...) with the files _px _nx _py _ny _pz _nz in that order; "
       "panoramas follow OpenEXR's lat-long convention (centre column +Z, envmap attribute latlong)"},
      {EngineTarget::Unity, "Unity", CubeLayout::Equirect, ImageFormat::Exr, kAllLayouts, "", leftHandedYUp,
       "left-handed, +Y up, +Z forward", same,
       // Skybox-Panoramic.shader ToRadialCoords: u = 0.5 - atan2(z, x) / 2pi.
       kX, -kZ, kY, {"left", "right", "up", "down", "front", "back"},
       "import the .exr, Texture Shape = Cube (Mapping: Auto detects the lat-long, 6x1 strip or cross), then a "
       "Skybox/Cubemap material; six faces go to Skybox/6 Sided (Front=+Z, Back=-Z, Left=+X, Right=-X, Up, Down)"},
      {EngineTarget::Unreal, "Unreal Engine", CubeLayout::Equirect, ImageFormat::Hdr, {CubeLayout::Equirect},
       "Unreal imports a cubemap from a lat-long panorama",
       // Unreal X (forward) = style -Z, Unreal Y (right) = style +X, Unreal Z (up) = style +Y.
       axes(-kZ, kX, kY), "left-handed, Z up, X forward, Y right", same,
       // TextureCompressorModule.cpp LookupLongLatDouble: u = 0.5 + atan2(X, -Y) / 2pi, v = acos(Z) / pi.
       -kY, kX, kZ, noSlots,
       "import the lat-long .hdr: it becomes a TextureCube; use it in a Sky Light (SLS Specified Cubemap) or on a "
       "sky sphere material; sun.directionEngine is in Unreal's axes (X forward, Y right, Z up): a Directional "
       "Light points along its negative"},
      {EngineTarget::Godot, "Godot 4", CubeLayout::Equirect, ImageFormat::Exr, {CubeLayout::Equirect, CubeLayout::Strip},
       "Godot imports a cubemap only from one image laid out 6x1, 1x6, 2x3 or 3x2: use --layout strip, or "
       "equirect for a PanoramaSkyMaterial",
       same, "right-handed, +Y up, -Z forward (the style frame)", same,
       // sky.glsl: panorama_coords = atan(d.x, -d.z) / 2pi (wrapped), acos(d.y) / pi.
       kZ, -kX, kY, noSlots,
       "WorldEnvironment > Environment > Sky > PanoramaSkyMaterial with the 2:1 panorama (it takes only a "
       "panorama); a --layout strip imports as Cubemap (Import As: Cubemap, Slices > Arrangement: 6x1, faces "
       "X+ X- Y+ Y- Z+ Z-) for a sky shader's samplerCube; Godot's Compatibility renderer before 4.6 swaps cube "
       "face pairs (godot PR #109299)"},
      {EngineTarget::ThreeJs, "three.js", CubeLayout::Faces, ImageFormat::Hdr, {CubeLayout::Faces, CubeLayout::Equirect},
       "three.js loads a CubeTexture from six images, or a panorama", same, "right-handed, +Y up, -Z forward (the style frame)",
       // WebGLBackground.js / envmap_physical_pars: a CubeTexture is sampled with x negated (flipEnvMap).
       diagonal(-1, 1, 1),
       // common.glsl.js equirectUv: u = atan(z, x) / 2pi + 0.5.
       kX, kZ, kY, noSlots,
       "new HDRLoader().load(...) per face into a CubeTexture (px, nx, py, ny, pz, nz), or the equirect with "
       "texture.mapping = THREE.EquirectangularReflectionMapping; scene.background = texture; a DirectionalLight "
       "at sun.directionEngine"},
      {EngineTarget::Babylon, "Babylon.js", CubeLayout::Faces, ImageFormat::Png,
       {CubeLayout::Faces, CubeLayout::Equirect},
       "Babylon.js loads a CubeTexture from six images, or a panorama through HDRCubeTexture", leftHandedYUp, "left-handed, +Y up, +Z forward", same,
       // panoramaToCubemap.ts: the panorama's centre column is +Z.
       kZ, kX, kY, noSlots,
       "new BABYLON.CubeTexture(\"dir/name\", scene, [\"_px.png\", \"_py.png\", \"_pz.png\", \"_nx.png\", "
       "\"_ny.png\", \"_nz.png\"]) (without the list it looks for .jpg faces); an equirect .hdr goes to "
       "new BABYLON.HDRCubeTexture(url, scene, size)"},
      {EngineTarget::Blender, "Blender", CubeLayout::Equirect, ImageFormat::Exr, {CubeLayout::Equirect},
       "Blender's Environment Texture takes an equirectangular panorama",
       // Blender X = style +X, Blender Y (the front view's forward) = style -Z, Blender Z (up) = style +Y.
       axes(kX, -kZ, kY), "right-handed, Z up, +Y forward", same,
       // Cycles direction_to_equirectangular: u = 0.5 - atan2(y, x) / 2pi, v = acos(z) / pi from the top.
       kX, -kY, kZ, noSlots,
       "World > Surface > Environment Texture (Equirectangular) with the .exr; Blender is Z-up: style (x, y, z) "
       "is Blender (x, -z, y), and sun.directionEngine is in Blender's axes (a Sun lamp points along its negative)"},
  };
}

// The yaw projection.glsl needs, checked against the row's other axes: a panorama that
// the yaw cannot express (mirrored, or tilted) is a mistake in the table.
double checkedPanoramaYaw(const TargetConvention& t) {
  const glm::dvec3 centre = t.worldToStyle * t.panoramaCentre;
  const double yaw = std::atan2(centre.x, centre.z);
  // equirectDirection(u, 0.5, yaw) = (sin lon, 0, cos lon), lon = pi (1 - 2u) + yaw.
  const double lon = -0.5 * kPi + yaw;
  const glm::dvec3 threeQuarters(std::sin(lon), 0.0, std::cos(lon));
  if (std::abs(centre.y) > 1e-12 || glm::length(t.worldToStyle * t.panoramaUp - kY) > 1e-12 ||
      glm::length(t.worldToStyle * t.panoramaThreeQuarters - threeQuarters) > 1e-12)
    throw std::logic_error(t.displayName + ": the panorama is not a yaw of projection.glsl's equirect");
  return yaw;
}

std::string axisName(const glm::dvec3& v) {
  static const char* names[3] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i)
    if (std::abs(std::abs(v[i]) - 1.0) < 1e-12) return std::string(v[i] > 0 ? "+" : "-") + names[i];
  return "?";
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
  static const std::vector<TargetConvention> conventions = [] {
    std::vector<TargetConvention> all = makeConventions();
    for (const TargetConvention& t : all) checkedPanoramaYaw(t);  // a broken row fails at first use
    return all;
  }();
  for (const TargetConvention& t : conventions)
    if (t.target == target) return t;
  return conventions.front();
}

ViewBasis glFaceBasis(int face) {
  // forward = major axis; right = +sc; down = +tc.
  switch (face) {
    case 0: return {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}};
    case 1: return {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}};
    case 2: return {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}};
    case 3: return {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}};
    case 4: return {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}};
    default: return {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}};
  }
}

glm::dmat3 cubeToStyle(const TargetConvention& t) { return t.worldToStyle * glm::inverse(t.cubeLookupFromWorld); }

glm::dmat3 styleToWorld(const TargetConvention& t) { return glm::inverse(t.worldToStyle); }

double panoramaYawRadians(const TargetConvention& t) { return checkedPanoramaYaw(t); }

std::string panoramaCentreInStyle(const TargetConvention& t) { return axisName(t.worldToStyle * t.panoramaCentre); }

ViewBasis targetFaceBasis(const TargetConvention& t, int face) {
  const ViewBasis gl = glFaceBasis(face);
  const glm::dmat3 m = cubeToStyle(t);
  return {m * gl.forward, m * gl.right, m * gl.down};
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
