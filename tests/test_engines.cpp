// Every engine target through the engine's own lookup. For each engine this file
// states, from that engine's own source (named at each function), two things independently of
// export/src/targets.cpp:
//   - its world basis: how its axes sit in the style frame (right-handed, +Y up, -Z forward);
//   - its sampler: the file and texel it reads for a direction of its world, for each layout it
//     loads.
// The sun of an exported style must then be the brightest texel within one texel of where the
// engine reads in the sun's direction, and the sidecar's engine-axes sun, taken back through the
// world basis, must be the style's sun within 0.1 degrees.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "export_test_support.h"
#include "sky_core/sky_params.h"
#include "sky_export/exporter.h"
#include "sky_export/targets.h"

namespace {

using namespace sky;
using namespace sky::exporttest;

// ---- world bases: engine axes (x, y, z) -> the style frame -------------------------------

// OpenGL, Godot 4 (right-handed, +Y up, -Z forward: Node3D's forward is -Z, Vector3.FORWARD),
// three.js (right-handed, +Y up; Object3D.DEFAULT_UP (0, 1, 0), cameras look down -Z): the style
// frame itself.
// Unity, Babylon.js: left-handed, +Y up, +Z forward (Unity's Vector3.forward, Babylon's
// Vector3.Forward() for the default left-handed scene): the style's forward -Z is their +Z.
// Unreal: left-handed, Z up, X forward, Y right (FVector::ForwardVector = (1,0,0),
// RightVector = (0,1,0), UpVector = (0,0,1)): forward -> style -Z, right -> style +X, up -> +Y.
// Blender: right-handed, Z up, the front view looking along +Y: Blender (x, y, z) is style
// (x, z, -y), a rotation about X, not a mirror.
glm::dvec3 engineToStyle(EngineTarget t, const glm::dvec3& e) {
  switch (t) {
    case EngineTarget::OpenGL:
    case EngineTarget::Godot:
    case EngineTarget::ThreeJs: return e;
    case EngineTarget::Unity:
    case EngineTarget::Babylon: return {e.x, e.y, -e.z};
    case EngineTarget::Unreal: return {e.y, e.z, -e.x};
    case EngineTarget::Blender: return {e.x, e.z, -e.y};
  }
  return e;
}

glm::dvec3 styleToEngine(EngineTarget t, const glm::dvec3& s) {
  switch (t) {
    case EngineTarget::OpenGL:
    case EngineTarget::Godot:
    case EngineTarget::ThreeJs: return s;
    case EngineTarget::Unity:
    case EngineTarget::Babylon: return {s.x, s.y, -s.z};
    case EngineTarget::Unreal: return {-s.z, s.x, s.y};
    case EngineTarget::Blender: return {s.x, -s.z, s.y};
  }
  return s;
}

// ---- cube lookups ----------------------------------------------------------------------

// The GPU's cube lookup, OpenGL 4.6 core specification table 8.19 (Vulkan 1.3 §16.5.4 and D3D11
// §7.18.7 select faces with the same table): the major axis picks the face; s = (sc/|ma| + 1)/2,
// t = (tc/|ma| + 1)/2 with t = 0 the first row uploaded (each engine below uploads a face's top
// row first). Faces 0..5 = +X, -X, +Y, -Y, +Z, -Z.
struct CubeTexel {
  int face;
  double s, t;
};

CubeTexel gpuCubeLookup(const glm::dvec3& d) {
  const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
  int face;
  double sc, tc, ma;
  if (ax >= ay && ax >= az) {
    face = d.x > 0 ? 0 : 1;
    sc = d.x > 0 ? -d.z : d.z;
    tc = -d.y;
    ma = ax;
  } else if (ay >= az) {
    face = d.y > 0 ? 2 : 3;
    sc = d.x;
    tc = d.y > 0 ? d.z : -d.z;
    ma = ay;
  } else {
    face = d.z > 0 ? 4 : 5;
    sc = d.z > 0 ? d.x : -d.x;
    tc = -d.y;
    ma = az;
  }
  return {face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)};
}

// The direction an engine hands that lookup for a direction of its world, when it samples a cube
// it made from our faces (or strip, or cross).
//   OpenGL: the direction itself.
//   Unity: Skybox-Cubed.shader (Skybox/Cubemap) samples texCUBE(_Tex, v.vertex.xyz) with the
//     skybox's object space = its world; Unity's cubemap faces are D3D's.
//   Godot 4: a sky shader samples texture(samplerCube, EYEDIR), EYEDIR in world space
//     (servers/rendering/renderer_rd/shaders/environment/sky.glsl).
//   three.js: WebGLBackground.js sets flipEnvMap = -1 for a CubeTexture that is not a render
//     target, and backgroundCube.glsl.js samples textureCube(envMap, vec3(flipEnvMap *
//     vWorldDirection.x, vWorldDirection.yz)): x negated.
//   Babylon.js: SKYBOX_MODE samples textureCube(reflectionCubeSampler, vPositionUVW), the
//     skybox's position in its (left-handed) world (Shaders/ShadersInclude/reflectionFunction.fx).
glm::dvec3 cubeLookupDirection(EngineTarget t, const glm::dvec3& engineDir) {
  if (t == EngineTarget::ThreeJs) return {-engineDir.x, engineDir.y, engineDir.z};
  return engineDir;
}

// ---- panoramas: an engine world direction -> (u, v), u along the row, v from the top row -------

struct PanoramaCoord {
  double u, vTop;
  bool rounds = false;   // the engine takes the texel nearest u * width (Babylon), not floor
  bool centres = false;  // u = 0 and 1 are the first and last texel centres (OpenEXR)
};

constexpr double kTwoPi = 2.0 * kPi;

double wrap01(double u) { return u - std::floor(u); }

PanoramaCoord panoramaLookup(EngineTarget t, const glm::dvec3& d) {
  switch (t) {
    case EngineTarget::OpenGL:
      // OpenEXR's lat-long (IlmImf/ImfEnvmap.cpp, LatLongMap::latLong and pixelPosition):
      // latitude = asin(y), longitude = atan2(x, z); x = (longitude / -2pi + 0.5) (width - 1),
      // y = (latitude / -pi + 0.5) (height - 1) in pixel-centre units.
      return {0.5 - std::atan2(d.x, d.z) / kTwoPi, 0.5 - std::asin(d.y) / kPi, false, true};
    case EngineTarget::Unity:
      // Skybox-Panoramic.shader ToRadialCoords: (0.5, 1) - (atan2(z, x) / 2pi, acos(y) / pi), v
      // measured up from the bottom row (an imported texture's top row is at v = 1).
      return {0.5 - std::atan2(d.z, d.x) / kTwoPi, std::acos(d.y) / kPi};
    case EngineTarget::Unreal:
      // TextureCompressorModule.cpp LookupLongLatDouble after TransformSideToWorldSpace, in
      // Unreal's axes: u = 1/2 + atan2(X, -Y) / 2pi, v = acos(Z) / pi from the top.
      return {wrap01(0.5 + std::atan2(d.x, -d.y) / kTwoPi), std::acos(d.z) / kPi};
    case EngineTarget::Godot:
      // sky.glsl: panorama_coords = vec2(atan(d.x, -d.z), acos(d.y)) / vec2(2pi, pi), u wrapped
      // into [0, 1) (fract); SKY_COORDS, sampled by PanoramaSkyMaterial; row 0 on top.
      return {wrap01(std::atan2(d.x, -d.z) / kTwoPi), std::acos(d.y) / kPi};
    case EngineTarget::ThreeJs:
      // common.glsl.js equirectUv: u = atan(z, x) / 2pi + 0.5, v = asin(y) / pi + 0.5 with the
      // texture's flipY putting the file's top row at v = 1.
      return {std::atan2(d.z, d.x) / kTwoPi + 0.5, 0.5 - std::asin(d.y) / kPi};
    case EngineTarget::Babylon: {
      // HDRCubeTexture: HDRTools reads the RGBE rows top first; panoramaToCubemap.ts builds face
      // "front" from v with x = +1 and HDRCubeTexture._FacesMapping uploads it as +Z ("right"
      // as +X, "up" as +Y), so the cube direction c is (v.z, -v.y, v.x); CalcProjectionSpherical
      // takes theta = atan2(v.z, v.x), px = round((theta / pi * 0.5 + 0.5) width), py =
      // round(acos(v.y) / pi * height), and reads row height - py - 1. In c: u = 1/2 +
      // atan2(c.x, c.z) / 2pi, rounded; row from the top = acos(c.y) / pi.
      return {0.5 + std::atan2(d.x, d.z) / kTwoPi, std::acos(d.y) / kPi, true};
    }
    case EngineTarget::Blender:
      // Cycles, intern/cycles/kernel/camera/projection.h direction_to_equirectangular with the
      // range (-2pi, pi, -pi, pi) of direction_to_equirectangular: u = (atan2(y, x) - pi) / -2pi,
      // v = (acos(z) - pi) / -pi = 1 - acos(z) / pi up from the bottom row: acos(z) / pi from the top.
      return {0.5 - std::atan2(d.y, d.x) / kTwoPi, std::acos(d.z) / kPi};
  }
  return {0, 0};
}

// ---- what each engine loads -----------------------------------------------------------

// The layouts each engine can take our files in (from its importers; OpenGL's cube-map table):
//   OpenGL: six faces, or any layout the application cuts; Unity: Texture Shape Cube detects a
//   6x1 strip, a 4x3 cross or a lat-long, and Skybox/6 Sided takes six faces; Unreal: a lat-long
//   .hdr imports as a TextureCube; Godot: one image 6x1/1x6/2x3/3x2 as a Cubemap
//   (resource_importer_layered_texture.cpp), or a panorama for PanoramaSkyMaterial; three.js:
//   CubeTexture (six images) or an equirect; Babylon.js: CubeTexture (six images) or an
//   HDRCubeTexture panorama; Blender: an equirectangular Environment Texture.
const std::map<EngineTarget, std::vector<CubeLayout>> kLoads = {
    {EngineTarget::OpenGL, {CubeLayout::Faces, CubeLayout::Strip, CubeLayout::Cross, CubeLayout::Equirect}},
    {EngineTarget::Unity, {CubeLayout::Faces, CubeLayout::Strip, CubeLayout::Cross, CubeLayout::Equirect}},
    {EngineTarget::Unreal, {CubeLayout::Equirect}},
    {EngineTarget::Godot, {CubeLayout::Strip, CubeLayout::Equirect}},
    {EngineTarget::ThreeJs, {CubeLayout::Faces, CubeLayout::Equirect}},
    {EngineTarget::Babylon, {CubeLayout::Faces, CubeLayout::Equirect}},
    {EngineTarget::Blender, {CubeLayout::Equirect}},
};

// Unity's Skybox/6 Sided material slots (Skybox.shader: "Front [+Z]", "Back [-Z]", "Left [+X]",
// "Right [-X]", "Up [+Y]", "Down [-Y]"): the word its face file must carry, by GL face index.
const char* const kUnitySlots[6] = {"left", "right", "up", "down", "front", "back"};

// 6x1 strips (Unity's and Godot's importers, 6x1 arrangement): +X -X +Y -Y +Z -Z left to right.
// 4x3 horizontal cross (Unity's cube import): row 0 [. +Y . .], row 1 [-X +Z +X -Z], row 2 [. -Y . .].
glm::ivec2 crossCell(int face) {
  static const glm::ivec2 cells[6] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  return cells[face];
}

// Where the engine reads, for an engine-world direction: a file of the export (by its suffix
// before the extension) and a texel of it.
struct EngineRead {
  std::string file;  // "_px", ..., "_strip", "_cross", "_equirect"
  int x, y;
  int wrapWidth;  // > 0: x wraps around at this width (panoramas)
};

EngineRead engineRead(EngineTarget t, CubeLayout layout, const glm::dvec3& engineDir, int n) {
  if (layout == CubeLayout::Equirect) {
    const int w = 2 * n, h = n;
    const PanoramaCoord c = panoramaLookup(t, engineDir);
    int x, y;
    if (c.centres) {
      x = int(std::lround(c.u * (w - 1)));
      y = int(std::lround(c.vTop * (h - 1)));
    } else if (c.rounds) {
      x = std::min(w - 1, int(std::lround(c.u * w)));
      y = std::min(h - 1, int(std::lround(c.vTop * h)));
    } else {
      x = std::min(w - 1, int(std::floor(wrap01(c.u) * w)));
      y = std::min(h - 1, int(std::floor(c.vTop * h)));
    }
    return {"_equirect", x, y, w};
  }
  const CubeTexel c = gpuCubeLookup(cubeLookupDirection(t, engineDir));
  const int x = std::min(n - 1, int(c.s * n)), y = std::min(n - 1, int(c.t * n));
  static const char* ids[6] = {"_px", "_nx", "_py", "_ny", "_pz", "_nz"};
  switch (layout) {
    case CubeLayout::Faces: return {ids[c.face], x, y, 0};
    case CubeLayout::Strip: return {"_strip", c.face * n + x, y, 0};
    case CubeLayout::Cross: {
      const glm::ivec2 cell = crossCell(c.face);
      return {"_cross", cell.x * n + x, cell.y * n + y, 0};
    }
    case CubeLayout::Equirect: break;
  }
  return {"", 0, 0, 0};
}

// The export's image whose name carries the suffix (the stem, then "_px" and so on).
std::optional<size_t> fileWith(const ExportResult& r, const std::string& suffix) {
  for (size_t i = 0; i + 1 < r.files.size(); ++i) {
    const std::string name = fs::path(r.files[i]).stem().string();
    if (name.find(suffix) != std::string::npos) return i;
  }
  return std::nullopt;
}

double angleDeg(const glm::dvec3& a, const glm::dvec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / kPi;
}

glm::dvec3 vec3Of(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }

// One high sun, one near the horizon, one behind the viewer (and one behind on the other side).
struct TestSun {
  const char* name;
  double az, el;
};
constexpr TestSun kSuns[] = {{"high", 30, 60}, {"near the horizon", -60, 3}, {"behind", 160, 20}, {"behind left", -150, 25}};

}  // namespace

TEST_CASE("each target loads the layouts its engine imports, and refuses the rest with the reason") {
  for (EngineTarget target : kAllTargets) {
    const std::string name = toString(target);
    CAPTURE(name);
    std::vector<CubeLayout> got = targetConvention(target).layouts, want = kLoads.at(target);
    std::sort(got.begin(), got.end());
    std::sort(want.begin(), want.end());
    CHECK(got == want);
  }
  // Godot's refusal names what Godot can import and what to use instead.
  TempDir dir;
  for (CubeLayout layout : {CubeLayout::Faces, CubeLayout::Cross}) {
    ExportOptions o = cpuOptions(dir, EngineTarget::Godot, 8);
    o.layout = layout;
    const ExportResult r = exportSky(defaultStyle(), o);
    CHECK(cliError(r) == std::string("--layout ") + toString(layout) +
                         ": Godot 4 loads equirect, strip (Godot imports a cubemap only from one image laid out 6x1, "
                         "1x6, 2x3 or 3x2: use --layout strip, or equirect for a PanoramaSkyMaterial)");
    CHECK(filesIn(dir.path).empty());
  }
}

TEST_CASE("the sun is the brightest texel where each engine's own lookup reads the sun's direction") {
  for (EngineTarget target : kAllTargets) {
    for (CubeLayout layout : kLoads.at(target)) {
      const bool pano = layout == CubeLayout::Equirect;
      const int n = 32;  // a face texel ~2.8 degrees; a panorama texel 2.8 (64 x 32 at --size 32)
      for (const TestSun& sun : kSuns) {
        const std::string label = std::string(toString(target)) + " " + toString(layout) + ", sun " + sun.name;
        CAPTURE(label);
        const Style style = sunStyle(sun.az, sun.el, pano ? 4.0 : 2.5);
        TempDir dir;
        ExportOptions o = cpuOptions(dir, target, n);
        o.layout = layout;
        const ExportResult r = exportOk(style, o);
        const std::vector<RgbImage> images = readImages(r);
        REQUIRE(images.size() + 1 == r.files.size());

        // The sun's direction as the test computes it: style frame, then the engine's world.
        const glm::dvec3 sunStyleDir = glm::normalize(glm::dvec3(std::sin(sun.az * kPi / 180) * std::cos(sun.el * kPi / 180),
                                                                 std::sin(sun.el * kPi / 180),
                                                                 -std::cos(sun.az * kPi / 180) * std::cos(sun.el * kPi / 180)));
        const EngineRead want = engineRead(target, layout, styleToEngine(target, sunStyleDir), n);
        const std::optional<size_t> file = fileWith(r, want.file);
        REQUIRE_MESSAGE(file, "no file named *" << want.file << "*");
        const Brightest got = brightest(images);
        CHECK(size_t(got.file) == *file);
        int dx = std::abs(got.x - want.x);
        if (want.wrapWidth > 0) dx = std::min(dx, want.wrapWidth - dx);
        CHECK(dx <= 1);
        CHECK(std::abs(got.y - want.y) <= 1);
        if (target == EngineTarget::Unity && layout == CubeLayout::Faces) {
          const CubeTexel c = gpuCubeLookup(styleToEngine(target, sunStyleDir));
          CHECK(fs::path(r.files[*file]).filename().string().find(kUnitySlots[c.face]) != std::string::npos);
        }

        // The sidecar: the style's sun, and the sun in the engine's world.
        std::ifstream in(r.files.back());
        const nlohmann::json side = nlohmann::json::parse(in);
        const double inStyle = angleDeg(vec3Of(side.at("sun").at("direction")), sunStyleDir);
        const double inEngine = angleDeg(engineToStyle(target, vec3Of(side.at("sun").at("directionEngine"))), sunStyleDir);
        CAPTURE(inStyle);
        CAPTURE(inEngine);
        CHECK(inStyle < 0.1);
        CHECK(inEngine < 0.1);
        // Its engine axes are the engine's world basis.
        const auto& axesInStyle = side.at("engineWorld").at("engineAxesInStyle");
        const glm::dvec3 unit[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (int i = 0; i < 3; ++i)
          CHECK(glm::length(vec3Of(axesInStyle.at(std::string(1, char('X' + i)))) - engineToStyle(target, unit[i])) < 1e-12);
      }
    }
  }
}

TEST_CASE("the test's world bases are each engine's handedness: a rotation or a mirror as the engine is") {
  // A left-handed engine's basis maps to a mirror (determinant -1), a right-handed one to a rotation.
  const std::map<EngineTarget, double> det = {
      {EngineTarget::OpenGL, 1},  {EngineTarget::Godot, 1},   {EngineTarget::ThreeJs, 1}, {EngineTarget::Blender, 1},
      {EngineTarget::Unity, -1},  {EngineTarget::Babylon, -1}, {EngineTarget::Unreal, -1}};
  for (EngineTarget target : kAllTargets) {
    const glm::dmat3 m(engineToStyle(target, {1, 0, 0}), engineToStyle(target, {0, 1, 0}), engineToStyle(target, {0, 0, 1}));
    CHECK(glm::determinant(m) == doctest::Approx(det.at(target)));
    for (const glm::dvec3& v : {glm::dvec3(0.3, -0.5, 0.8), glm::dvec3(-1, 2, 3)})
      CHECK(glm::length(styleToEngine(target, engineToStyle(target, v)) - v) < 1e-15);
    // Every engine's up is the style's +Y.
    const glm::dvec3 up = target == EngineTarget::Unreal || target == EngineTarget::Blender ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    CHECK(glm::length(engineToStyle(target, up) - glm::dvec3(0, 1, 0)) < 1e-15);
  }
}

TEST_CASE("lat-long EXRs carry OpenEXR's envmap attribute, and cube layouts, which are not OpenEXR's cube, do not") {
  // OpenEXR's header attribute: name "envmap\0", type "envmap\0", size 1 (int32 LE), value
  // 0 = ENVMAP_LATLONG (ImfEnvmap.h). Read from the file's bytes, not through OpenImageIO.
  const std::string latlong("envmap\0envmap\0\x01\0\0\0\0", 18);
  auto header = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  TempDir dir;
  ExportOptions o = cpuOptions(dir, EngineTarget::OpenGL, 8);
  o.layout = CubeLayout::Equirect;
  ExportResult r = exportOk(defaultStyle(), o);
  CHECK(header(r.files[0]).find(latlong) != std::string::npos);
  for (CubeLayout layout : {CubeLayout::Faces, CubeLayout::Strip, CubeLayout::Cross}) {
    TempDir d;
    ExportOptions c = cpuOptions(d, EngineTarget::OpenGL, 8);
    c.layout = layout;
    r = exportOk(defaultStyle(), c);
    CHECK(header(r.files[0]).find("envmap") == std::string::npos);
  }
}

TEST_CASE("a missing output folder is made, as mkdir -p would, and one that cannot be made is refused and nothing is left") {
  TempDir dir;
  ExportOptions o = cpuOptions(dir, EngineTarget::OpenGL, 4);
  o.outputDir = (dir.path / "a" / "b" / "c").string();
  const ExportResult r = exportOk(defaultStyle(), o);
  CHECK(r.files.size() == 7);
  CHECK(fs::is_regular_file(r.files[0]));
  // Under a file: cannot be made.
  std::ofstream(dir.path / "plain").put('x');
  o.outputDir = (dir.path / "plain" / "sub").string();
  ExportResult bad = exportSky(defaultStyle(), o);
  CHECK(cliError(bad).rfind(o.outputDir + ": cannot create the output folder: ", 0) == 0);
  // Refused after the folder would be made (a layout the target does not load): no folder left.
  o.outputDir = (dir.path / "x" / "y").string();
  o.target = EngineTarget::Unreal;
  o.layout = CubeLayout::Faces;
  bad = exportSky(defaultStyle(), o);
  CHECK_FALSE(bad.ok());
  CHECK_FALSE(fs::exists(dir.path / "x"));
  // Cancelled mid-way: the folders it made go again.
  o.target = EngineTarget::OpenGL;
  std::atomic<bool> cancel{true};
  bad = exportSky(defaultStyle(), o, nullptr, &cancel);
  CHECK(cliError(bad) == "cancelled");
  CHECK_FALSE(fs::exists(dir.path / "x"));
}
