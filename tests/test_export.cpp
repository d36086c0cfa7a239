// The GPU renderer and the export: the GPU (headless EGL; llvmpipe here) against
// the CPU evaluator on every preset, each engine target's orientation, seams, every file
// format read back through OpenImageIO, the sidecar, half-float overflow and the face layouts.
#include <doctest/doctest.h>

#include <OpenImageIO/imageio.h>
#include <epoxy/gl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <thread>
#include <chrono>
#include <optional>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "sky_core/camera.h"
#include "sky_core/evaluator.h"
#include "sky_core/model.h"
#include "sky_core/sky_params.h"
#include "sky_core/style_json.h"
#include "sky_export/exporter.h"
#include "sky_export/gpu_renderer.h"
#include "sky_export/image_io.h"
#include "sky_export/irradiance_sh.h"
#include "sky_export/renderer.h"
#include "sky_export/shader_assembly.h"
#include "sky_export/targets.h"
#include "export_test_support.h"
#include "random_style.h"

namespace {

namespace fs = std::filesystem;
using namespace sky;

using namespace sky::exporttest;

std::vector<fs::path> presetFiles() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(AOAS_SOURCE_DIR) / "styles")) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".json" && name.find(".schema.") == std::string::npos) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

Style loadPreset(const fs::path& path) {
  StyleLoadResult r = loadStyleFile(path.string());
  std::string errors;
  for (const auto& e : r.errors) errors += e + "\n";
  REQUIRE_MESSAGE(r.ok(), errors);
  return *r.style;
}

// Directions all over the sphere (a Fibonacci lattice) plus the axes, the 12 edge midpoints
// and the 8 corners of the cube, where the face choice is a tie.
std::vector<glm::dvec3> sphereDirections(int n) {
  std::vector<glm::dvec3> dirs;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - y * y);
    dirs.push_back({r * std::cos(golden * i), y, r * std::sin(golden * i)});
  }
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) dirs.push_back(glm::normalize(glm::dvec3(x, y, z)));
  return dirs;
}

}  // namespace

// ------------------------------------------------------------------------------------------
// 1. GPU against CPU.

// Both backends run the same float code (shaders/*.glsl; the CPU compiled with
// -ffp-contract=off) along the same texel directions (projection.glsl), but the GPU may fuse
// multiply-adds and has its own exp/pow/sqrt, so they differ by float rounding, ~1e-7..1e-6
// relative, amplified where the model subtracts or exponentiates. A texel whose direction
// straddles a discontinuity (the ground boundary, the planet's shadow edge, the sun disk's
// edge) may flip sides and differ entirely, so the criterion is robust: at least 99.5% of the
// values within 1e-4 relative (with an absolute floor of 1e-4 of the view's median value, for
// near-black texels such as a night ground), and the median within 1e-5.
// Measured here (Mesa 22.3.6 llvmpipe, LLVM 15), the 7 presets without the pattern layer x 2
// tiers: median relative difference <= 1.5e-7, 99.5th percentile <= 1.8e-6, every value
// within 1e-4 (the largest 5.4e-6); the 3 with ambiguity or clouds x 2 tiers: median <= 1.4e-7,
// 99.5th percentile <= 2.0e-5, the largest 3.8e-4 (the noise fields amplify rounding).
static void compareBackendsOnPresets(bool patterned) {
  int compared = 0;
  double worstMedian = 0, worstP995 = 0, worstMax = 0;
  for (const fs::path& file : presetFiles()) {
    const Style style = loadPreset(file);
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
      const ShaderFeatures features = shaderFeaturesFor(style, tier);
      if ((features.ambiguity || features.clouds) != patterned) continue;
      ++compared;
      const std::string presetName = file.filename().string();
      CAPTURE(presetName);
      const std::string tierName = toString(tier);
      CAPTURE(tierName);
      std::string error;
      std::unique_ptr<SkyRenderer> gpu = makeGpuRenderer(style, tier, &error);
      // No skip: this machine (and CI) has headless EGL; without it the GPU path is untested.
      REQUIRE_MESSAGE(gpu != nullptr, "cannot create the GPU renderer: " << error
                                          << " (needs EGL with EGL_MESA_platform_surfaceless or "
                                             "EGL_EXT_platform_device: Debian libegl1 + libgl1-mesa-dri)");
      REQUIRE(gpu->backend() == Backend::Gpu);
      std::unique_ptr<SkyRenderer> cpu = makeCpuRenderer(style, tier, 0);

      // The face holding the sun, the face looking away from it, and a turned panorama.
      const glm::dvec3 sun = directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg);
      const int sunFace = glCubeLookup(sun).face;
      const int awayFace = glCubeLookup(glm::dvec3(-sun.x, 1e-3, -sun.z)).face;
      std::vector<std::pair<RgbImage, RgbImage>> views;
      for (int face : {sunFace, awayFace})
        views.emplace_back(gpu->renderView(glFaceBasis(face), 24, 24), cpu->renderView(glFaceBasis(face), 24, 24));
      views.emplace_back(gpu->renderEquirect(48, 24, 0.3), cpu->renderEquirect(48, 24, 0.3));

      std::vector<double> rel;
      for (const auto& [g, c] : views) {
        REQUIRE(g.width == c.width);
        REQUIRE(g.height == c.height);
        REQUIRE(g.pixels.size() == c.pixels.size());
        // The absolute floor: 1e-4 of the view's median value.
        std::vector<float> sorted = c.pixels;
        std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
        const double floor = std::max(1e-4 * double(std::abs(sorted[sorted.size() / 2])), 1e-30);
        for (size_t i = 0; i < c.pixels.size(); ++i) {
          REQUIRE(std::isfinite(g.pixels[i]));
          rel.push_back(std::abs(double(g.pixels[i]) - c.pixels[i]) / std::max(std::abs(double(c.pixels[i])), floor));
        }
      }
      std::sort(rel.begin(), rel.end());
      const double median = rel[rel.size() / 2], p995 = rel[size_t(double(rel.size() - 1) * 0.995)];
      // lut reads a clear sky from its view table, through a log and an exp per plane: the GPU's
      // (llvmpipe's) are not libm's, which moves a pixel by up to 6e-4 (measured).
      const bool viewTable = tier == ModelTier::Lut && !patterned;
      const double bound = viewTable ? 1e-3 : 1e-4;
      const double within = double(std::count_if(rel.begin(), rel.end(), [&](double e) { return e <= bound; })) /
                            double(rel.size());
      CAPTURE(median);
      CAPTURE(p995);
      CAPTURE(rel.back());
      CHECK(within >= 0.995);
      CHECK(median <= 1e-5);
      worstMedian = std::max(worstMedian, median);
      worstP995 = std::max(worstP995, p995);
      worstMax = std::max(worstMax, rel.back());
    }
  }
  CHECK(compared >= 2);
  MESSAGE("GPU vs CPU, " << compared << " preset x tier pairs: worst median " << worstMedian
                         << ", worst 99.5th percentile " << worstP995 << ", worst value " << worstMax);
}

TEST_CASE("GPU (headless EGL) and CPU backends agree on every preset without ambiguity or clouds, every tier") {
  compareBackendsOnPresets(false);
}

// The pattern layer (ambiguity, clouds): the CPU evaluator applies it, so the GPU must too.
TEST_CASE("GPU (headless EGL) and CPU backends agree on the presets with ambiguity or clouds, every tier") {
  compareBackendsOnPresets(true);
}

// Two GPU renderers alive at once each keep their own context (and destroying one does not
// end the other's: EGL gives both the same display).
// No NaN on the GPU either: any style the loader accepts stays finite on the GPU too (its float arithmetic
// flushes denormals and fuses operations differently from the CPU's), before the image
// writer's guard: seeded random styles from the schema's whole range (tests/random_style.h),
// every fast tier (AOAS_PROPERTY_GPU_STYLES=N runs N), a 16 x 8 panorama (zenith, nadir and the horizon rows included) and the
// face towards the sun.
TEST_CASE("property: every style the loader accepts is finite and non-negative on the GPU, every tier") {
  const nlohmann::json schema = test::readStyleSchema();
  const std::uint64_t seed = test::envNumber("AOAS_PROPERTY_SEED", 20261217);
  const int count = int(test::envNumber("AOAS_PROPERTY_GPU_STYLES", 8));
  test::Random random(seed + 1);
  test::StyleGenerator generate(schema, random);
  int pixels = 0;
  int failures = 0;
  for (int n = 0; n < count; ++n) {
    nlohmann::json raw = generate.style();
    // llvmpipe takes 5-15 s to compile a program with the pattern layer (the CPU property test
    // runs the same code on every style): one style in eight keeps its pattern.
    if (n % 8 != 0) {
      raw["ambiguity"]["radiusDeg"] = 0;
      raw["clouds"]["density"] = 0;
    }
    const std::string source = "random style " + std::to_string(n) + " (seed " + std::to_string(seed + 1) + ")";
    const StyleLoadResult loaded = parseStyle(raw.dump(), source);
    REQUIRE_MESSAGE(loaded.ok(), source << " was refused: " << (loaded.errors.empty() ? "" : loaded.errors[0]));
    const Style& style = *loaded.style;
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
      if (std::getenv("AOAS_PROPERTY_VERBOSE")) std::cerr << source << ", " << toString(tier) << ": " << raw.dump() << std::endl;
      std::string error;
      const std::unique_ptr<SkyRenderer> gpu = makeGpuRenderer(style, tier, &error);
      REQUIRE_MESSAGE(gpu != nullptr, "cannot create the GPU renderer: " << error);
      const glm::dvec3 sun = directionFromAzimuthElevation(style.sun.azimuthDeg, style.sun.elevationDeg);
      for (const RgbImage& image : {gpu->renderEquirect(16, 9, 0.0), gpu->renderView(glFaceBasis(glCubeLookup(sun).face), 8, 8)}) {
        for (std::size_t i = 0; i < image.pixels.size(); ++i) {
          ++pixels;
          const float v = image.pixels[i];
          if (!(std::isfinite(v) && v >= 0.0f) && ++failures <= 8)
            FAIL_CHECK(source << ", " << std::string(toString(tier)) << ": value " << v << " at " << i << "\n  style: " << raw.dump());
        }
      }
    }
  }
  MESSAGE(count << " random styles on the GPU, " << pixels << " values, " << failures << " not finite or negative");
  CHECK(failures == 0);
}

TEST_CASE("an image holding a NaN or an Inf is refused, not written as black") {
  TempDir dir;
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    for (const char* ext : {".png", ".exr", ".hdr"}) {
      RgbImage image;
      image.width = 4;
      image.height = 3;
      image.pixels.assign(4 * 3 * 3, 0.5f);
      image.pixels[(2 * 4 + 1) * 3 + 2] = bad;  // pixel (1, 2), blue
      const std::string path = (dir.path / (std::string("bad") + ext)).string();
      const std::string error = writeImage(path, image, ImageWriteOptions{});
      CHECK(error == path + ": internal error: 1 values are not finite (the first at pixel 1, 2); nothing written "
                            "(a bug: please report it with the style)");
      CHECK_FALSE(fs::exists(path));
      CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 0);
    }
  }
}

TEST_CASE("GPU renderers are independent while several are alive") {
  Style a = defaultStyle(), b = defaultStyle();
  b.sun.intensity = 2.0 * a.sun.intensity;  // the sky is linear in it: b renders exactly twice as bright
  std::string error;
  auto ga = makeGpuRenderer(a, ModelTier::ONeil, &error);
  REQUIRE_MESSAGE(ga != nullptr, error);
  const ViewBasis view = glFaceBasis(4);
  const RgbImage before = ga->renderView(view, 8, 8);
  auto gb = makeGpuRenderer(b, ModelTier::Integrated, &error);
  REQUIRE_MESSAGE(gb != nullptr, error);
  const RgbImage bImage = gb->renderView(view, 8, 8);
  const RgbImage whileB = ga->renderView(view, 8, 8);
  gb.reset();
  const RgbImage afterB = ga->renderView(view, 8, 8);
  CHECK(whileB.pixels == before.pixels);
  CHECK(afterB.pixels == before.pixels);
  CHECK(bImage.pixels != before.pixels);
  CHECK(before.pixels[0] > 0.0f);
}

// The exporter really uses the GPU here (no silent fallback) and its files match a CPU export.
TEST_CASE("a GPU export matches a CPU export of the same style") {
  const Style style = sunStyle(60, 20);
  TempDir gpuDir, cpuDir;
  ExportOptions o = cpuOptions(gpuDir, EngineTarget::ThreeJs, 16);
  o.backend = Backend::Gpu;
  const ExportResult g = exportOk(style, o);
  std::string warnings;
  for (const std::string& w : g.warnings) warnings += w + "\n";
  CHECK_MESSAGE(g.warnings.empty(), warnings);
  CHECK(g.backendDescription.find("GPU") == 0);
  o.outputDir = cpuDir.str();
  o.backend = Backend::Cpu;
  const ExportResult c = exportOk(style, o);
  CHECK(c.backendDescription.find("CPU") == 0);
  const std::vector<RgbImage> gi = readImages(g), ci = readImages(c);
  REQUIRE(gi.size() == 6);
  REQUIRE(ci.size() == 6);
  // The criterion of the test above (auto picks lut here: read from its view table).
  const double bound = SkyEvaluator(style).tier() == ModelTier::Lut ? 1e-3 : 1e-4;
  size_t close = 0, total = 0;
  for (size_t f = 0; f < 6; ++f)
    for (size_t i = 0; i < gi[f].pixels.size(); ++i, ++total)
      close += std::abs(gi[f].pixels[i] - ci[f].pixels[i]) <= bound * std::abs(ci[f].pixels[i]) + 1e-9;
  CHECK(double(close) / double(total) >= 0.995);
}

// ------------------------------------------------------------------------------------------
// 2. Orientation.

// direction -> (face, texel) through the OpenGL lookup in the engine's axes -> direction
// through the target's face basis: the face bases and the engine's lookup describe the same cube.
TEST_CASE("every target's faces round-trip directions through the engine's cube lookup") {
  const std::vector<glm::dvec3> dirs = sphereDirections(4000);
  for (EngineTarget target : kAllTargets) {
    const TargetConvention& t = targetConvention(target);
    const std::string targetName = toString(target);
    CAPTURE(targetName);
    const glm::dmat3 styleToEngine = glm::transpose(cubeToStyle(t));  // orthogonal: its inverse
    double worst = 0;
    for (const glm::dvec3& d : dirs) {
      const FaceCoordinate fc = glCubeLookup(styleToEngine * d);
      REQUIRE(fc.face >= 0);
      REQUIRE(fc.face < 6);
      REQUIRE(fc.s >= 0.0);
      REQUIRE(fc.s <= 1.0);
      REQUIRE(fc.t >= 0.0);
      REQUIRE(fc.t <= 1.0);
      worst = std::max(worst, glm::length(faceDir(targetFaceBasis(t, fc.face), fc.s, fc.t) - d));
    }
    CHECK(worst < 1e-12);
  }
}

// texel centre -> direction as the renderers compute it (projection.glsl in float) -> the
// engine's lookup finds the same face and texel, for every texel of every face.
TEST_CASE("every texel the renderers draw is the texel the engine samples for its direction") {
  const int n = 16;
  for (EngineTarget target : kAllTargets) {
    const TargetConvention& t = targetConvention(target);
    const std::string targetName = toString(target);
    CAPTURE(targetName);
    const glm::dmat3 styleToEngine = glm::transpose(cubeToStyle(t));  // orthogonal: its inverse
    int mismatches = 0;
    for (int face = 0; face < 6; ++face) {
      const ViewBasis b = targetFaceBasis(t, face);
      const glm::vec3 f(b.forward), r(b.right), dn(b.down);
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const glm::vec3 d = gpu::faceDirection(f, r, dn, (x + 0.5f) / n, (y + 0.5f) / n);
          const FaceCoordinate fc = glCubeLookup(styleToEngine * glm::dvec3(d));
          mismatches += fc.face != face || int(fc.s * n) != x || int(fc.t * n) != y;
        }
    }
    CHECK(mismatches == 0);
  }
}

// Where each engine shows the sun, through the engine's own lookup: tests/test_engines.cpp.

// three.js's face set against the OpenGL one: GL faces appear mirrored in
// three; swapping px <-> nx and flipping every face horizontally makes them exact. Both sets
// come from the same CPU evaluator and, at a power-of-two size, s and 1 - s are exact in
// float, so the mirrored texels look along bit-identical directions.
TEST_CASE("three.js faces are the OpenGL faces with px and nx swapped and every face mirrored") {
  const Style style = sunStyle(60, 20);
  const int n = 16;
  TempDir glDir, threeDir;
  const ExportResult gl = exportOk(style, cpuOptions(glDir, EngineTarget::OpenGL, n));
  const ExportResult three = exportOk(style, cpuOptions(threeDir, EngineTarget::ThreeJs, n));
  const std::vector<RgbImage> g = readImages(gl), t = readImages(three);
  REQUIRE(g.size() == 6);
  REQUIRE(t.size() == 6);
  const int glFaceFor[6] = {1, 0, 2, 3, 4, 5};
  double worst = 0;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::dvec3 a = texel(t[size_t(f)], x, y), b = texel(g[size_t(glFaceFor[f])], n - 1 - x, y);
        worst = std::max(worst, maxAbs(a - b) / std::max(maxAbs(b), 1e-30));
      }
  CHECK(worst <= 1e-6);
  MESSAGE("three.js faces vs mirrored OpenGL faces: largest relative difference " << worst);
}

// The strip and the cross are the six faces pasted where their layouts say.
TEST_CASE("strip and cross layouts hold the faces in their documented cells") {
  const Style style = sunStyle(60, 20);
  const int n = 8;
  TempDir fDir, sDir, cDir;
  const std::vector<RgbImage> faces = readImages(exportOk(style, cpuOptions(fDir, EngineTarget::OpenGL, n)));
  ExportOptions o = cpuOptions(sDir, EngineTarget::OpenGL, n);
  o.layout = CubeLayout::Strip;
  const std::vector<RgbImage> strip = readImages(exportOk(style, o));
  o.outputDir = cDir.str();
  o.layout = CubeLayout::Cross;
  const std::vector<RgbImage> cross = readImages(exportOk(style, o));
  REQUIRE(faces.size() == 6);
  REQUIRE(strip.size() == 1);
  REQUIRE(cross.size() == 1);
  REQUIRE(strip[0].width == 6 * n);
  REQUIRE(strip[0].height == n);
  REQUIRE(cross[0].width == 4 * n);
  REQUIRE(cross[0].height == 3 * n);
  int bad = 0;
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) bad += texel(strip[0], f * n + x, y) != texel(faces[size_t(f)], x, y);
  for (int cy = 0; cy < 3; ++cy)
    for (int cx = 0; cx < 4; ++cx)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const int f = kCrossCells[cy][cx];
          const glm::dvec3 v = texel(cross[0], cx * n + x, cy * n + y);
          bad += f < 0 ? v != glm::dvec3(0.0) : v != texel(faces[size_t(f)], x, y);
        }
  CHECK(bad == 0);
}

// ------------------------------------------------------------------------------------------
// 3. Seams.

// A smooth sky (no disk; ground mode "horizon" continues the sky below the horizon) with a
// low sun, so that it varies in azimuth as well as elevation and a misplaced face shows.
Style smoothStyle() {
  Style s = sunStyle(60, 15);
  s.sun.disk.visible = false;
  s.ground.mode = GroundMode::Horizon;
  return s;
}

// For every border texel of every face, the texel just across the edge (found through the
// engine's own cube lookup, in its axes) must be a border texel of the neighbouring face, and
// the two values must agree to within the sky's own variation over a texel: at most twice the
// largest difference between either texel and its neighbours inside its face, plus 1e-6
// relative. A face flipped or rotated wrongly fails this at most of its border.
TEST_CASE("texels on either side of every cube edge agree, for every target") {
  const int n = 32;
  const Style style = smoothStyle();
  std::unique_ptr<SkyRenderer> cpu = makeCpuRenderer(style, std::nullopt, 0);
  for (EngineTarget target : kAllTargets) {
    if (!supports(target, CubeLayout::Faces)) continue;
    const std::string targetName = toString(target);
    CAPTURE(targetName);
    const TargetConvention& t = targetConvention(target);
    const glm::dmat3 styleToEngine = glm::transpose(cubeToStyle(t));  // orthogonal: its inverse
    std::vector<RgbImage> faces;
    for (int f = 0; f < 6; ++f) faces.push_back(cpu->renderView(targetFaceBasis(t, f), n, n));
    auto localVariation = [&](int f, int x, int y) {
      double g = 0;
      const glm::dvec3 v = texel(faces[size_t(f)], x, y);
      for (auto [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const int xx = x + dx, yy = y + dy;
        if (xx >= 0 && xx < n && yy >= 0 && yy < n) g = std::max(g, maxAbs(texel(faces[size_t(f)], xx, yy) - v));
      }
      return g;
    };
    std::set<std::pair<int, int>> edges;
    int notAdjacent = 0, disagree = 0, compared = 0;
    double worstRatio = 0;
    for (int f = 0; f < 6; ++f) {
      const ViewBasis b = targetFaceBasis(t, f);
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          std::vector<std::pair<double, double>> outside;  // (s, t) of the virtual texel across an edge
          if (x == 0) outside.push_back({-0.5 / n, (y + 0.5) / n});
          if (x == n - 1) outside.push_back({1 + 0.5 / n, (y + 0.5) / n});
          if (y == 0) outside.push_back({(x + 0.5) / n, -0.5 / n});
          if (y == n - 1) outside.push_back({(x + 0.5) / n, 1 + 0.5 / n});
          for (auto [s, tt] : outside) {
            const FaceCoordinate fc = glCubeLookup(styleToEngine * faceDir(b, s, tt));
            const int bx = std::min(n - 1, int(fc.s * n)), by = std::min(n - 1, int(fc.t * n));
            const bool border = bx == 0 || bx == n - 1 || by == 0 || by == n - 1;
            if (fc.face == f || fc.face == (f ^ 1) || !border) {
              ++notAdjacent;
              continue;
            }
            edges.insert({std::min(f, fc.face), std::max(f, fc.face)});
            const glm::dvec3 va = texel(faces[size_t(f)], x, y), vb = texel(faces[size_t(fc.face)], bx, by);
            const double allowed =
                2.0 * std::max(localVariation(f, x, y), localVariation(fc.face, bx, by)) + 1e-6 * maxAbs(va);
            ++compared;
            disagree += maxAbs(va - vb) > allowed;
            worstRatio = std::max(worstRatio, maxAbs(va - vb) / std::max(allowed, 1e-30));
          }
        }
    }
    CHECK(notAdjacent == 0);
    CHECK(edges.size() == 12);
    CHECK(compared == 6 * 4 * n);
    CHECK(disagree == 0);
    CAPTURE(worstRatio);
  }
}

// The panorama wraps at +-180 degrees: its first and last columns are neighbours.
TEST_CASE("every target's panorama wraps: first and last columns agree") {
  const int h = 32, w = 2 * h;
  const Style style = smoothStyle();
  std::unique_ptr<SkyRenderer> cpu = makeCpuRenderer(style, std::nullopt, 0);
  for (EngineTarget target : kAllTargets) {
    const std::string targetName = toString(target);
    CAPTURE(targetName);
    const RgbImage pano = cpu->renderEquirect(w, h, panoramaYawRadians(targetConvention(target)));
    int disagree = 0;
    for (int y = 0; y < h; ++y) {
      const glm::dvec3 first = texel(pano, 0, y), last = texel(pano, w - 1, y);
      const double variation = std::max(maxAbs(first - texel(pano, 1, y)), maxAbs(last - texel(pano, w - 2, y)));
      disagree += maxAbs(first - last) > 2.0 * variation + 1e-6 * maxAbs(first);
    }
    CHECK(disagree == 0);
  }
}

// ------------------------------------------------------------------------------------------
// 4. Formats, metadata and the sidecar.

namespace {

// A face with the sun disk in it and sky values from ~0.05 to the disk's ~2e4.
RgbImage formatTestImage(const Style& style) {
  std::unique_ptr<SkyRenderer> cpu = makeCpuRenderer(style, std::nullopt, 0);
  return cpu->renderView(glFaceBasis(glCubeLookup(directionFromAzimuthElevation(60, 20)).face), 32, 32);
}

}  // namespace

namespace {
// Every file of a directory, by name, as bytes.
std::map<std::string, std::string> bytesOfFiles(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const std::string& name : filesIn(dir)) {
    std::ifstream in(dir / name, std::ios::binary);
    files[name] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

// Sets an environment variable for a scope, and puts back what was there.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* was = std::getenv(name)) previous_ = was;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~ScopedEnv() {
    if (previous_) setenv(name_.c_str(), previous_->c_str(), 1);
    else unsetenv(name_.c_str());
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  std::string name_;
  std::optional<std::string> previous_;
};
}  // namespace

// The same style and options give the same bytes, every format: no header carries the time of
// the export unless SOURCE_DATE_EPOCH names one (then every image carries that time, the same in
// every run); a malformed one refuses the export, naming the variable, before anything is written.
TEST_CASE("exports are the same bytes every time, and carry SOURCE_DATE_EPOCH's date when it is set") {
  const Style style = sunStyle(60, 20);
  for (const auto& formatAndLayout : {std::pair{ImageFormat::Exr, CubeLayout::Faces}, std::pair{ImageFormat::Png, CubeLayout::Faces},
                                      std::pair{ImageFormat::Hdr, CubeLayout::Equirect}}) {
    const ImageFormat format = formatAndLayout.first;
    const CubeLayout layout = formatAndLayout.second;
    CAPTURE(int(format));
    const auto exportTo = [&](const TempDir& dir) {
      ExportOptions o = cpuOptions(dir, EngineTarget::OpenGL, 8);
      o.format = format;
      o.layout = layout;
      o.exrFloat = false;
      exportOk(style, o);
      return bytesOfFiles(dir.path);
    };
    std::map<std::string, std::string> first, again;
    {
      const ScopedEnv unset("SOURCE_DATE_EPOCH", nullptr);
      TempDir a, b;
      first = exportTo(a);
      std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a clock in the header would move
      again = exportTo(b);
    }
    REQUIRE(first.size() >= 2);
    CHECK(first == again);
    const ScopedEnv epoch("SOURCE_DATE_EPOCH", "1700000000");  // 2023-11-14 22:13:20 UTC
    TempDir c;
    const auto dated = exportTo(c);
    CHECK(dated.size() == first.size());
    if (format == ImageFormat::Exr) {
      CHECK(imageDateTime() == "2023:11:14 22:13:20");
      for (const auto& [name, bytes] : dated)
        if (name.size() > 4 && name.substr(name.size() - 4) == ".exr") {
          auto in = OIIO::ImageInput::open((c.path / name).string());
          REQUIRE(in);
          CHECK(in->spec().get_string_attribute("DateTime") == "2023:11:14 22:13:20");
        }
    }
  }
  for (const char* bad : {"yesterday", "-5", "17e8", "12 "}) {
    CAPTURE(std::string(bad));
    const ScopedEnv epoch("SOURCE_DATE_EPOCH", bad);
    std::string error;
    CHECK(imageDateTime(&error).empty());
    CHECK(error == std::string("SOURCE_DATE_EPOCH: expected a whole number of seconds since 1970-01-01 00:00 UTC, got \"") +
                       bad + "\"");
    TempDir d;
    ExportOptions o = cpuOptions(d, EngineTarget::OpenGL, 8);
    const ExportResult r = exportSky(style, o);
    CHECK_FALSE(r.ok());
    CHECK(r.error.find("SOURCE_DATE_EPOCH: expected a whole number") != std::string::npos);
    CHECK(filesIn(d.path).empty());
  }
}

TEST_CASE("each format reads back through OpenImageIO within its precision, with the style in its metadata") {
  const Style style = sunStyle(60, 20);
  const std::string styleJson = serializeStyle(style);
  const RgbImage linear = formatTestImage(style);
  TempDir dir;
  auto write = [&](const std::string& name, bool exrHalf, bool png16) {
    RgbImage copy = linear;  // writeImage sanitises in place
    ImageWriteOptions o;
    o.tonemap = style.tonemap;
    o.exrHalf = exrHalf;
    o.png16 = png16;
    o.styleJson = styleJson;
    const std::string path = (dir.path / name).string();
    const std::string error = writeImage(path, copy, o);
    REQUIRE_MESSAGE(error.empty(), error);
    return path;
  };
  std::map<std::string, bool> metadata;
  auto readChecked = [&](const std::string& path) {
    std::string json;
    RgbImage img = readBack(path, &json);
    REQUIRE(img.width == linear.width);
    REQUIRE(img.height == linear.height);
    metadata[fs::path(path).extension().string() + (fs::path(path).filename().string().find("16") != std::string::npos ? "16" : "")] =
        json == styleJson;
    return img;
  };

  SUBCASE("EXR float is exact") {
    const RgbImage back = readChecked(write("float.exr", false, false));
    CHECK(back.pixels == linear.pixels);
    CHECK(metadata[".exr"]);
  }
  SUBCASE("EXR half is within half's rounding (2^-11 relative; 1e-3 asserted)") {
    const RgbImage back = readChecked(write("half.exr", true, false));
    double worst = 0;
    for (size_t i = 0; i < linear.pixels.size(); ++i) {
      const double v = linear.pixels[i], e = std::abs(back.pixels[i] - v);
      CHECK(e <= 1e-3 * v + 6e-8);  // 6e-8: the spacing of half's subnormals
      worst = std::max(worst, e / std::max(v, 1e-30));
    }
    CHECK(metadata[".exr"]);
    MESSAGE("half EXR: largest relative error " << worst);
  }
  SUBCASE("HDR (RGBE) is within 1% of each texel's largest channel") {
    const RgbImage back = readChecked(write("rgbe.hdr", true, false));
    double worst = 0;
    for (int y = 0; y < linear.height; ++y)
      for (int x = 0; x < linear.width; ++x) {
        const glm::dvec3 v = texel(linear, x, y), b = texel(back, x, y);
        const double e = maxAbs(b - v) / maxAbs(v);  // the shared exponent: error relative to the largest
        CHECK(e <= 0.01);
        worst = std::max(worst, e);
      }
    // OpenImageIO's .hdr writer keeps no text metadata: the sidecar is the only carrier there.
    MESSAGE("RGBE: largest error relative to the texel's largest channel " << worst
                                                                              << "; style in metadata: " << metadata[".hdr"]);
  }
  for (bool png16 : {false, true}) {
    SUBCASE(png16 ? "PNG 16-bit is the tone-mapped sRGB value within 1 LSB + dither"
                  : "PNG 8-bit is the tone-mapped sRGB value within 1 LSB + dither") {
      const RgbImage back = readChecked(write(png16 ? "ldr16.png" : "ldr8.png", true, png16));
      // The writer rounds value * scale + a triangular dither in (-1, 1) LSB: at most 1.5 LSB
      // off, unbiased, and more than half an LSB off somewhere (the dither is there).
      const double scale = png16 ? 65535.0 : 255.0;
      double worst = 0, sum = 0;
      size_t beyondHalf = 0;
      for (int y = 0; y < linear.height; ++y)
        for (int x = 0; x < linear.width; ++x) {
          const glm::vec3 want = gpu::tonemapToSrgb(glm::vec3(texel(linear, x, y)), float(style.tonemap.exposure),
                                                    toneOperatorId(style.tonemap.op));
          for (int c = 0; c < 3; ++c) {
            const double e = (double(texel(back, x, y)[c]) - double(want[c])) * scale;
            worst = std::max(worst, std::abs(e));
            sum += e;
            beyondHalf += std::abs(e) > 0.5;
          }
        }
      CHECK(worst <= 1.5 + 1e-3);
      CHECK(std::abs(sum / double(linear.pixels.size())) < 0.1);
      CHECK(beyondHalf > 0);
      CHECK(metadata[png16 ? ".png16" : ".png"]);
      MESSAGE(std::string(png16 ? "PNG16" : "PNG8") << ": largest error " << worst << " LSB, mean " << sum / double(linear.pixels.size()));
    }
  }
}

// The sidecar is built from what an export planned and measured, without a renderer: the files
// in the order given, each face's basis, the sun as the ground sees it in the engine's axes, the
// SH as accumulated, and the style itself.
TEST_CASE("the sidecar is built without rendering: the files, the faces, the sun and the SH as given") {
  const Style style = sunStyle(60, 20);
  ExportOptions o;
  o.target = EngineTarget::Unreal;
  o.size = 32;
  ShAccumulator sh;
  for (int i = 0; i < 9; ++i) sh.coefficients[size_t(i)] = glm::dvec3(0.1 * i, 0.2 * i, -0.05 * i);
  sh.solidAngle = 4.0 * kPi;
  const std::vector<std::string> images = {"out/x_equirect.hdr"};
  const nlohmann::ordered_json side = buildSidecar(style, o, CubeLayout::Equirect, ImageFormat::Hdr, images, sh);
  CHECK(side.at("format") == "aoas-export");
  CHECK(side.at("target") == "unreal");
  CHECK(side.at("layout") == "equirect");
  CHECK(side.at("faceSize") == 32);
  CHECK(side.at("files").size() == 1);
  CHECK(side.at("files")[0].at("file") == "x_equirect.hdr");
  CHECK_FALSE(side.contains("cubeLookup"));
  CHECK(side.contains("equirect"));
  const GroundSun sun = groundSun(style);
  const TargetConvention& t = targetConvention(EngineTarget::Unreal);
  const glm::dvec3 engine = styleToWorld(t) * sun.direction;
  for (int c = 0; c < 3; ++c) {
    CHECK(side.at("sun").at("direction")[size_t(c)].get<double>() == doctest::Approx(sun.direction[c]));
    CHECK(side.at("sun").at("directionEngine")[size_t(c)].get<double>() == doctest::Approx(engine[c]));
  }
  CHECK(side.at("sun").at("intensity").get<double>() == doctest::Approx(sun.intensity));
  for (int i = 0; i < 9; ++i)
    for (int c = 0; c < 3; ++c)
      CHECK(side.at("irradianceSH").at("coefficients")[size_t(i)][size_t(c)].get<double>() ==
            doctest::Approx(sh.coefficients[size_t(i)][c]));
  CHECK(side.at("irradianceSH").at("solidAngle").get<double>() == doctest::Approx(4.0 * kPi));
  CHECK(side.at("style") == styleToJson(style));
  // Faces: one entry per face, in the order given, each with its face and basis.
  std::vector<std::string> faces;
  for (int f = 0; f < 6; ++f) faces.push_back("out/x_" + std::string(kFaceIds[size_t(f)]) + ".exr");
  o.target = EngineTarget::OpenGL;
  const nlohmann::ordered_json cube = buildSidecar(style, o, CubeLayout::Faces, ImageFormat::Exr, faces, sh);
  REQUIRE(cube.at("files").size() == 6);
  CHECK(cube.contains("cubeLookup"));
  for (int f = 0; f < 6; ++f) {
    CHECK(cube.at("files")[size_t(f)].at("face") == kFaceAxes[size_t(f)]);
    const ViewBasis b = targetFaceBasis(targetConvention(EngineTarget::OpenGL), f);
    for (int c = 0; c < 3; ++c) CHECK(cube.at("files")[size_t(f)].at("forward")[size_t(c)].get<double>() == doctest::Approx(b.forward[c]));
  }
}

TEST_CASE("an export's images carry the style, and its sidecar describes exactly what was written") {
  const Style style = sunStyle(60, 20);
  for (ImageFormat format : {ImageFormat::Exr, ImageFormat::Hdr, ImageFormat::Png}) {
    for (CubeLayout layout : {CubeLayout::Faces, CubeLayout::Equirect}) {
      const std::string formatName = toString(format);
      CAPTURE(formatName);
      const std::string layoutName = toString(layout);
      CAPTURE(layoutName);
      TempDir dir;
      ExportOptions o = cpuOptions(dir, EngineTarget::Unity, 8);
      o.format = format;
      o.layout = layout;
      o.exrFloat = false;
      const ExportResult r = exportOk(style, o);
      const size_t images = layout == CubeLayout::Faces ? 6 : 1;
      REQUIRE(r.files.size() == images + 1);
      // Exactly these files are in the folder: nothing staged or temporary is left.
      std::vector<std::string> written;
      for (const std::string& f : r.files) written.push_back(fs::path(f).filename().string());
      std::vector<std::string> sorted = written;
      std::sort(sorted.begin(), sorted.end());
      CHECK(filesIn(dir.path) == sorted);
      const std::string sidecarPath = r.files.back();
      REQUIRE(fs::path(sidecarPath).filename().string() == safeFileStem(style.name) + ".aoas.json");
      for (size_t i = 0; i < images; ++i) {
        CHECK(fs::path(r.files[i]).extension().string() == fileExtension(format));
        if (layout == CubeLayout::Faces) CHECK(written[i].find(std::string("_") + kFaceIds[i]) != std::string::npos);
        std::string json;
        const RgbImage img = readBack(r.files[i], &json);
        CHECK(img.width == (layout == CubeLayout::Faces ? 8 : 16));
        CHECK(img.height == 8);
        // .hdr cannot keep it (OpenImageIO writes no text into RGBE headers): the sidecar has it.
        if (format != ImageFormat::Hdr) CHECK(json == serializeStyle(style));
      }

      std::ifstream in(sidecarPath);
      const nlohmann::json side = nlohmann::json::parse(in);
      CHECK(side.at("format") == "aoas-export");
      CHECK(side.at("version") == 2);  // 2: engineWorld and cubeLookup replaced frame.engineToStyle
      CHECK(side.at("engineWorld").at("axes") == "left-handed, +Y up, +Z forward");
      CHECK(side.contains("cubeLookup") == (layout != CubeLayout::Equirect));
      CHECK(side.contains("equirect") == (layout == CubeLayout::Equirect));
      CHECK(side.at("target") == "unity");
      CHECK(side.at("layout") == toString(layout));
      CHECK(side.at("imageFormat") == toString(format));
      CHECK(side.at("faceSize") == 8);
      REQUIRE(side.at("files").size() == images);
      for (size_t i = 0; i < images; ++i) {
        CHECK(side["files"][i].at("file") == written[i]);
        if (layout == CubeLayout::Faces) CHECK(side["files"][i].at("face") == kFaceAxes[i]);
      }
      const auto& sun = side.at("sun");
      glm::dvec3 direction, colour;
      for (int c = 0; c < 3; ++c) {
        direction[c] = sun.at("direction").at(c).get<double>();
        colour[c] = sun.at("color").at(c).get<double>();
        CHECK(std::isfinite(sun.at("directionEngine").at(c).get<double>()));
      }
      const double intensity = sun.at("intensity").get<double>();
      CHECK(std::isfinite(intensity));
      CHECK(intensity > 0);
      CHECK(glm::length(direction - directionFromAzimuthElevation(60, 20)) < 1e-9);
      CHECK(std::isfinite(colour.x + colour.y + colour.z));
      CHECK(maxAbs(colour) == doctest::Approx(1.0));
      CHECK(std::min({colour.x, colour.y, colour.z}) > 0);
      // The style in the sidecar loads back to the same style.
      const StyleLoadResult back = parseStyle(side.at("style").dump(), "sidecar");
      REQUIRE(back.ok());
      CHECK(serializeStyle(*back.style) == serializeStyle(style));
    }
  }
}

// ------------------------------------------------------------------------------------------
// 5. Half overflow.

TEST_CASE("a sun disk brighter than half float's 65504 is clamped with a warning, and --exr-float keeps it") {
  Style style = sunStyle(0, 30, 6.0);  // covers texel centres of a 16-texel face
  style.sun.intensity = 20;
  style.sun.disk.intensity = 1e4;  // disk radiance ~20 * 1e4 * transmittance ~ 1.6e5
  const int n = 16;
  const int sunFace = glCubeLookup(directionFromAzimuthElevation(0, 30)).face;
  const RgbImage truth = makeCpuRenderer(style, std::nullopt, 0)->renderView(glFaceBasis(sunFace), n, n);
  const float peak = *std::max_element(truth.pixels.begin(), truth.pixels.end());
  REQUIRE(peak > 65504.0f);

  TempDir halfDir, floatDir;
  ExportOptions o = cpuOptions(halfDir, EngineTarget::OpenGL, n);
  o.exrFloat = false;
  const ExportResult half = exportOk(style, o);
  REQUIRE(half.warnings.size() == 1);
  CHECK(half.warnings[0].find("above 65504 were clamped") != std::string::npos);
  CHECK(half.warnings[0].find("--exr-float") != std::string::npos);
  const RgbImage halfFace = readBack(half.files[size_t(sunFace)]);
  CHECK(*std::max_element(halfFace.pixels.begin(), halfFace.pixels.end()) == 65504.0f);

  o.outputDir = floatDir.str();
  o.exrFloat = true;
  const ExportResult full = exportOk(style, o);
  CHECK(full.warnings.empty());
  const RgbImage floatFace = readBack(full.files[size_t(sunFace)]);
  CHECK(floatFace.pixels == truth.pixels);
}

// ------------------------------------------------------------------------------------------
// Failures leave nothing behind.

TEST_CASE("a cancelled or refused export writes nothing") {
  const Style style = defaultStyle();
  TempDir dir;
  SUBCASE("cancelled") {
    std::atomic<bool> cancel{true};
    const ExportResult r = exportSky(style, cpuOptions(dir, EngineTarget::OpenGL, 8), {}, &cancel);
    CHECK(r.error == "cancelled");
    CHECK(r.files.empty());
  }
  SUBCASE("an existing file without force is untouched") {
    const ExportOptions o = cpuOptions(dir, EngineTarget::OpenGL, 8);
    const std::string existing = plannedImageFiles(o, safeFileStem(style.name), CubeLayout::Faces, ImageFormat::Exr)[3];
    std::ofstream(existing) << "precious";
    const ExportResult r = exportSky(style, o);
    CHECK(r.error.find("exists (use --force to overwrite)") != std::string::npos);
    std::ifstream in(existing);
    std::string content;
    in >> content;
    CHECK(content == "precious");
    CHECK(filesIn(dir.path) == std::vector<std::string>{fs::path(existing).filename().string()});
    return;
  }
  SUBCASE("a layout the target does not load") {
    ExportOptions o = cpuOptions(dir, EngineTarget::Unreal, 8);
    o.layout = CubeLayout::Faces;
    CHECK(exportSky(style, o).error == "--layout faces: Unreal Engine loads equirect");
  }
  CHECK(filesIn(dir.path).empty());
}

// ------------------------------------------------------------------------------------------
// The lut tier's transmittance table: the GPU bakes it in its own pass from the same model code.

TEST_CASE("the GPU's transmittance bake agrees with the CPU's within 1e-3 relative, every texel") {
  for (const std::string preset : {"default.json", "mars-sunset.json"}) {
    CAPTURE(preset);
    const fs::path file = fs::path(AOAS_SOURCE_DIR) / "styles" / preset;
    Style style = loadPreset(file);
    style.render.transmittanceWidth = 128;  // not the default: the size reaches the GPU too
    style.render.transmittanceHeight = 40;
    std::string error;
    auto gpu = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(gpu != nullptr, error);
    // The GPU's own pass, even where a software rasteriser would upload the CPU's table.
    gpu->setTableSource(GpuSkyRenderer::TableSource::Gpu);
    REQUIRE_MESSAGE(gpu->setStyle(style, ModelTier::Lut, &error), error);
    REQUIRE_FALSE(gpu->tablesFromCpu());
    const TransmittanceTable g = gpu->readTransmittanceTable();
    const SkyEvaluator cpu(style, ModelTier::Lut);
    const TransmittanceTable* c = cpu.transmittanceTable();
    REQUIRE(c != nullptr);
    REQUIRE(g.width == 128);
    REQUIRE(g.height == 40);
    REQUIRE(g.texels.size() == c->texels.size());
    double worst = 0;
    for (size_t i = 0; i < g.texels.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        REQUIRE(std::isfinite(g.texels[i][k]));
        worst = std::max(worst, std::abs(double(g.texels[i][k]) - c->texels[i][k]) / std::max(double(c->texels[i][k]), 1e-6));
      }
    CHECK(worst <= 1e-3);
    MESSAGE(preset << ": GPU vs CPU transmittance bake, largest relative difference " << worst);
  }
}

// The view table too: the GPU bakes it in one pass (three outputs) from the same model code;
// its planes (logarithms of the sums) agree with the CPU's within 1e-3, i.e. 1e-3 relative.
TEST_CASE("the GPU's view-table bake agrees with the CPU's within 1e-3 relative, every texel") {
  // (Not a structured binding: clang 14 cannot capture one in CAPTURE's lambda.)
  for (const auto& example : {std::pair<std::string, double>{"default.json", 20.0}, {"mars-sunset.json", 2.0},
                              {"default.json", -5.0}}) {
    const std::string& preset = example.first;
    const double elevation = example.second;
    CAPTURE(preset);
    CAPTURE(elevation);
    Style style = loadPreset(fs::path(AOAS_SOURCE_DIR) / "styles" / preset);
    style.sun.elevationDeg = elevation;
    std::string error;
    auto gpu = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(gpu != nullptr, error);
    gpu->setViewTableSize(96, 64);  // not the default: the size reaches the GPU too
    REQUIRE_MESSAGE(gpu->setStyle(style, ModelTier::Lut, &error), error);
    const ViewTable g = gpu->readViewTable();
    const SkyEvaluator cpu(style, ModelTier::Lut);
    gpu::SkyParams p = cpu.floatParams();
    const ViewTable c = bakeViewTable(p, *cpu.transmittanceTable(), 96, 64);
    REQUIRE(g.width == 96);
    REQUIRE(g.height == 64);
    double worst = 0;
    for (int plane = 0; plane < 3; ++plane) {
      REQUIRE(g.planes[plane].size() == c.planes[plane].size());
      for (size_t i = 0; i < g.planes[plane].size(); ++i)
        for (int k = 0; k < 3; ++k) {
          REQUIRE(std::isfinite(g.planes[plane][i][k]));
          worst = std::max(worst, std::abs(double(g.planes[plane][i][k]) - c.planes[plane][i][k]));
        }
    }
    CHECK(worst <= 1e-3);
    MESSAGE(preset << ", sun " << elevation << ": GPU vs CPU view-table bake, largest difference in the log " << worst);
  }
}

// A scene pays only for the features it uses: a style without Mie scattering and without ozone
// gets a shader with both compiled out, whose pixels equal the full shader's.
TEST_CASE("Mie, ozone, the shadow test and an unseen ground compiled out of the GPU shader: pixels equal to them present, to float rounding") {
  Style style = defaultStyle();
  style.scattering.miePerKm = {0, 0, 0};
  style.scattering.mieAbsorptionPerKm = {0, 0, 0};
  style.atmosphere.ozone.enabled = false;
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut, ModelTier::Integrated}) {
    const std::string tierName = toString(tier);
    CAPTURE(tierName);
    const ShaderFeatures f = shaderFeaturesFor(style, tier);
    CHECK_FALSE(f.mie);
    CHECK_FALSE(f.ozone);
    CHECK(assembleSkyFragmentShader(f).find("#define AOAS_ENABLE_MIE 0") != std::string::npos);
    // The sun 30 degrees high: the planet's shadow cannot reach the view (its tests compiled out;
    // oneil has none); and the +Y face below shows no ground (compiled out there).
    CHECK_FALSE(f.planetShadow);
    std::string error;
    auto lean = GpuSkyRenderer::createHeadless(style, tier, &error);
    REQUIRE_MESSAGE(lean != nullptr, error);
    auto full = GpuSkyRenderer::createHeadless(style, tier, &error);
    REQUIRE_MESSAGE(full != nullptr, error);
    full->setCompileAllFeatures(true);
    REQUIRE_MESSAGE(full->setStyle(style, tier, &error), error);
    size_t differing = 0, compared = 0;
    double worst = 0;
    for (int face = 0; face < 6; ++face) {
      const RgbImage a = lean->renderView(glFaceBasis(face), 16, 16), b = full->renderView(glFaceBasis(face), 16, 16);
      REQUIRE(a.pixels.size() == b.pixels.size());
      for (size_t i = 0; i < a.pixels.size(); ++i, ++compared) {
        differing += std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(float)) != 0;
        worst = std::max(worst, std::abs(double(a.pixels[i]) - b.pixels[i]) / std::max(std::abs(double(b.pixels[i])), 1e-30));
      }
    }
    CHECK(compared == 6 * 16 * 16 * 3);
    // Every removed term is multiplied by a zero coefficient, so the two builds compute the same
    // values; but the shader compiler schedules (and fuses) the remaining arithmetic of two
    // different programs differently, so on the GPU they agree to float rounding, not to the
    // bit (measured here: see the MESSAGE). The CPU build is compiled once, with
    // -ffp-contract=off, and its run-time skip is exact.
    CHECK(worst <= 1e-6);
    MESSAGE(tierName << ": Mie, ozone, the shadow test and (+Y face) the ground compiled out vs present: " << differing << " of " << compared
                     << " values differ, the largest by " << worst << " relative");
  }
}

// The lut tier draws a clear sky from its per-style view table (one filtered read per pixel)
// instead of integrating every pixel; it must look the same, at the export size and the smaller
// preview size. Measured: see the MESSAGE. A sky with clouds integrates every pixel.
TEST_CASE("lut drawn from its view table matches the per-pixel lut sky (export and preview sizes)") {
  struct Case {
    double elevation;
    bool clouds;
    int w, h;
    double medianBound, p95Bound;
    bool previewOnly = false;  // the editor's read: the texture unit filters, nothing integrated
  };
  for (const Case& c : {Case{30.0, false, kViewTableWidth, kViewTableHeight, 0.002, 0.01},
                        Case{4.0, false, kViewTableWidth, kViewTableHeight, 0.002, 0.01},
                        Case{-2.0, false, kViewTableWidth, kViewTableHeight, 0.002, 0.01},
                        Case{4.0, false, kPreviewViewTableWidth, kPreviewViewTableHeight, 0.005, 0.03},
                        Case{4.0, false, kPreviewViewTableWidth, kPreviewViewTableHeight, 0.005, 0.03, true},
                        Case{-4.0, false, kPreviewViewTableWidth, kPreviewViewTableHeight, 0.005, 0.05, true},
                        Case{10.0, true, kViewTableWidth, kViewTableHeight, 0.0, 0.0}}) {
    CAPTURE(c.elevation);
    CAPTURE(c.clouds);
    CAPTURE(c.w);
    CAPTURE(c.previewOnly);
    Style style = defaultStyle();
    style.render.model = ModelTier::Lut;
    style.sun.elevationDeg = c.elevation;
    if (c.clouds) style.clouds.coverage = 0.5;
    std::string error;
    auto exact = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(exact != nullptr, error);
    exact->setViewTableSize(0, 0);
    REQUIRE_MESSAGE(exact->setStyle(style, ModelTier::Lut, &error), error);
    auto table = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(table != nullptr, error);
    table->setViewTableSize(c.w, c.h, c.previewOnly);
    REQUIRE_MESSAGE(table->setStyle(style, ModelTier::Lut, &error), error);
    CHECK(table->drawsFromViewTable() == !c.clouds);
    CHECK_FALSE(exact->drawsFromViewTable());
    std::vector<double> rel;
    for (double yaw : {0.0, 90.0, 180.0}) {
      Camera camera;
      camera.yawDeg = yaw;
      camera.pitchDeg = 10.0;
      const ViewBasis b = cameraBasis(camera, 96, 54);
      const RgbImage a = exact->renderView(b, 96, 54), p = table->renderView(b, 96, 54);
      REQUIRE(a.pixels.size() == p.pixels.size());
      for (size_t i = 0; i < a.pixels.size(); ++i) {
        REQUIRE(std::isfinite(p.pixels[i]));
        rel.push_back(std::abs(double(p.pixels[i]) - a.pixels[i]) / std::max(double(a.pixels[i]), 1e-4));
      }
    }
    std::sort(rel.begin(), rel.end());
    const double median = rel[rel.size() / 2], p95 = rel[size_t(0.95 * double(rel.size() - 1))];
    MESSAGE("sun " << c.elevation << std::string(c.clouds ? ", clouds" : "") << ", table " << c.w << "x" << c.h
                   << std::string(c.previewOnly ? " (preview: filtered by the texture unit)" : "")
                   << ": view table vs per-pixel lut, median " << median << ", p95 " << p95);
    CHECK(median <= c.medianBound);
    CHECK(p95 <= c.p95Bound);
  }
}

// The editor's preview (one filtered read of the preview table per pixel, the sun disk through
// the host's transmittance) against the per-pixel lut sky, where the preview table does the most:
// the sun's disk and its aerosol glow (the table carrying the Mie phase, g = 0.8, and not, g = 0.95)
// and the ground in each mode. Measured: see the MESSAGE.
TEST_CASE("the preview draws the sun, its glow and the ground as the per-pixel lut sky") {
  CHECK(previewTableCarriesMiePhase(0.8, kPreviewViewTableWidth, kPreviewViewTableHeight));
  CHECK_FALSE(previewTableCarriesMiePhase(0.9, kPreviewViewTableWidth, kPreviewViewTableHeight));
  CHECK(previewTableCarriesMiePhase(0.0, kPreviewViewTableWidth, kPreviewViewTableHeight));
  struct View {
    const char* what;
    double yawFromSun, pitchFromSun, fov;  // pitch relative to the sun's elevation, or absolute below
    bool absolutePitch;
  };
  const View views[] = {{"the disk", 0.0, 0.0, 3.0, false},
                        {"the glow", 0.0, 0.0, 40.0, false},
                        {"the ground", 40.0, -25.0, 60.0, true}};
  for (double elevation : {30.0, 4.0}) {
    for (double g : {0.8, 0.95}) {
      for (GroundMode ground : {GroundMode::Lit, GroundMode::Horizon, GroundMode::Color}) {
        Style style = defaultStyle();
        style.render.model = ModelTier::Lut;
        style.sun.elevationDeg = elevation;
        style.scattering.mieAnisotropy = g;
        style.ground.mode = ground;
        std::string error;
        auto exact = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
        REQUIRE_MESSAGE(exact != nullptr, error);
        exact->setViewTableSize(0, 0);
        REQUIRE_MESSAGE(exact->setStyle(style, ModelTier::Lut, &error), error);
        auto preview = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
        REQUIRE_MESSAGE(preview != nullptr, error);
        preview->setViewTableSize(kPreviewViewTableWidth, kPreviewViewTableHeight, true);
        REQUIRE_MESSAGE(preview->setStyle(style, ModelTier::Lut, &error), error);
        for (const View& v : views) {
          if (ground != GroundMode::Lit && std::string(v.what) != "the ground") continue;
          Camera camera;
          camera.yawDeg = style.sun.azimuthDeg + v.yawFromSun;
          camera.pitchDeg = v.absolutePitch ? v.pitchFromSun : elevation + v.pitchFromSun;
          camera.fovYDeg = v.fov;
          const ViewBasis b = cameraBasis(camera, 96, 54);
          const RgbImage a = exact->renderView(b, 96, 54), p = preview->renderView(b, 96, 54);
          REQUIRE(a.pixels.size() == p.pixels.size());
          std::vector<double> rel;
          for (size_t i = 0; i < a.pixels.size(); ++i) {
            REQUIRE(std::isfinite(p.pixels[i]));
            rel.push_back(std::abs(double(p.pixels[i]) - a.pixels[i]) / std::max(double(a.pixels[i]), 1e-4));
          }
          std::sort(rel.begin(), rel.end());
          const double median = rel[rel.size() / 2], p95 = rel[size_t(0.95 * double(rel.size() - 1))];
          MESSAGE("preview vs per-pixel lut, sun " << elevation << ", g " << g << ", ground " << int(ground) << ", "
                                                   << std::string(v.what) << ": median " << median << ", p95 " << p95
                                                   << ", max " << rel.back());
          CAPTURE(elevation);
          CAPTURE(g);
          const std::string what = v.what;
          CAPTURE(what);
          // The table's texels are 2.9 degrees apart: where it carries the Mie phase (g 0.8) the
          // log of the peak is filtered to within previewTableCarriesMiePhase's 2 %.
          CHECK(median <= 0.01);
          CHECK(p95 <= 0.02);
          CHECK(rel.back() <= 0.05);
        }
      }
    }
  }
}

// The editor leaves a timed pass untimed when it drew a sky pass for the first time (llvmpipe
// compiles the program's code then: on a cold shader cache the first pass measured 312 ms where
// the sky takes 12): the renderer counts those first draws, once per pass it builds.
TEST_CASE("the renderer counts each sky pass's first draw, and only that") {
  Style style = defaultStyle();
  style.render.model = ModelTier::Lut;
  std::string error;
  auto r = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
  REQUIRE_MESSAGE(r != nullptr, error);
  const int w = 32, h = 18;
  const Rgba8Canvas canvas(w, h);
  Camera camera;
  camera.pitchDeg = 60.0;  // no ground in view
  camera.yawDeg = 90.0;    // the sun out of view: one pass a draw
  const auto draw = [&] {
    r->draw(GpuProjection::View, cameraBasis(camera, w, h), 0.0, 0, 0, w, h);
    glFinish();
    return r->firstDraws();
  };
  const int before = r->firstDraws();
  const int first = draw();
  CHECK(first == before + 1);
  CHECK(draw() == first);  // the same pass again
  style.sun.azimuthDeg += 10.0;  // a uniform: the passes stay
  REQUIRE_MESSAGE(r->setStyle(style, ModelTier::Lut, &error), error);
  CHECK(draw() == first);
  style.atmosphere.ozone.enabled = !style.atmosphere.ozone.enabled;  // compiled out or in: new passes
  REQUIRE_MESSAGE(r->setStyle(style, ModelTier::Lut, &error), error);
  const int rebuilt = draw();
  CHECK(rebuilt == first + 1);
  CHECK(draw() == rebuilt);
  camera.pitchDeg = -30.0;  // the ground in view: another variant of the pass
  CHECK(draw() == rebuilt + 1);
}

// The preview draws the sun disk in a second pass over the disk's pixels only: the frame is the
// one a single pass draws, byte for byte, whether the sun is in the middle, at an edge or out of
// view, small or large.
TEST_CASE("the preview's sun-disk pass draws what one pass draws") {
  Style style = defaultStyle();
  style.render.model = ModelTier::Lut;
  style.sun.elevationDeg = 12.0;
  std::string error;
  auto r = GpuSkyRenderer::createHeadless(style, ModelTier::Lut, &error);
  REQUIRE_MESSAGE(r != nullptr, error);
  r->setViewTableSize(kPreviewViewTableWidth, kPreviewViewTableHeight, true);
  const int w = 160, h = 90;
  const Rgba8Canvas canvas(w, h);
  const auto frame = [&](const Camera& camera, bool split) {
    r->setSunDiskPass(split);
    std::vector<unsigned char> pixels(size_t(w) * h * 4, 0);
    canvas.bind();
    glClearColor(0, 0, 0, 0);
    glClear(GL_COLOR_BUFFER_BIT);
    r->draw(GpuProjection::View, cameraBasis(camera, w, h), 0.0, 0, 0, w, h);
    glFinish();
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
    return pixels;
  };
  int differing = 0;
  for (double radius : {0.265, 6.0}) {
    style.sun.disk.angularRadiusDeg = radius;
    REQUIRE_MESSAGE(r->setStyle(style, ModelTier::Lut, &error), error);
    for (double yawFromSun : {0.0, 24.0, 90.0}) {
      Camera camera;
      camera.fovYDeg = 30.0;
      camera.yawDeg = style.sun.azimuthDeg + yawFromSun;
      camera.pitchDeg = style.sun.elevationDeg;
      const auto one = frame(camera, false), two = frame(camera, true);
      size_t lit = 0;  // pixels the disk brightens to white: the disk is in this view
      for (size_t i = 0; i < one.size(); i += 4) lit += one[i] == 255 && one[i + 1] == 255 && one[i + 2] == 255;
      CAPTURE(radius);
      CAPTURE(yawFromSun);
      CAPTURE(lit);
      for (size_t i = 0; i < one.size(); ++i) differing += one[i] != two[i];
      CHECK(differing == 0);
      if (yawFromSun == 0.0) CHECK(lit > 0);
    }
  }
}

// A 20 x 20 cube face drawn on the GPU is what the CPU draws, 99.5 % of its values within the
// tier's bound. lut: its view table's log/exp differ between llvmpipe and libm (<= 6e-4, see
// above); in twilight the sky near the planet's shadow falls by decades per degree, so the float
// rounding of a direction moves a pixel ~1000x more (measured: up to 4e-3).
// The default style with a cumulus layer of this coverage and density.
static Style cumulusLayerStyle(double coverage, double density) {
  Style style = defaultStyle();
  style.clouds.projection = CloudProjection::Layer;
  style.clouds.type = CloudType::Cumulus;
  style.clouds.coverage = coverage;
  style.clouds.density = density;
  return style;
}

static void checkFaceMatchesCpu(GpuSkyRenderer& gpu, SkyRenderer& cpu, int face, ModelTier tier, double sunElevation) {
  CAPTURE(face);
  const RgbImage a = gpu.renderView(glFaceBasis(face), 20, 20), b = cpu.renderView(glFaceBasis(face), 20, 20);
  REQUIRE(a.pixels.size() == b.pixels.size());
  const double bound = tier != ModelTier::Lut ? 1e-4 : sunElevation < 0.0 ? 5e-3 : 1e-3;
  size_t within = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i) {
    REQUIRE(std::isfinite(a.pixels[i]));
    within += std::abs(double(a.pixels[i]) - b.pixels[i]) / std::max(std::abs(double(b.pixels[i])), 1e-6) <= bound;
  }
  CHECK(double(within) >= 0.995 * double(a.pixels.size()));
}

// The cloud layer with perspective (AOAS_CLOUD_LAYER) draws on the GPU what the CPU draws: each
// cloud type, every tier, by day and at golden hour; the top face (overhead clouds) and a side
// face (the layer foreshortened into the horizon, with its haze); from the baked noise (the
// default's: the GPU reads the CPU's texels through its own filter) and from the computed one.
TEST_CASE("the cloud layer draws on the GPU what the CPU draws, every type and tier") {
  int compared = 0;
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
    for (double elevation : {30.0, 3.0}) {
      for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
        Style style = defaultStyle();
        style.clouds.projection = CloudProjection::Layer;
        style.clouds.type = type;
        style.clouds.coverage = 0.5;
        style.clouds.density = 2.0;
        style.sun.elevationDeg = elevation;
        const std::string tierName = toString(tier);
        CAPTURE(tierName);
        CAPTURE(int(type));
        CAPTURE(elevation);
        CHECK(shaderFeaturesFor(style, tier).cloudLayer);
        CHECK(shaderFeaturesFor(style, tier).cloudNoise);
        std::string error;
        auto g = GpuSkyRenderer::createHeadless(style, tier, &error);
        REQUIRE_MESSAGE(g != nullptr, error);
        auto c = makeCpuRenderer(style, tier, 0);
        for (int face : {2, 4}) {
          checkFaceMatchesCpu(*g, *c, face, tier, elevation);
          ++compared;
        }
      }
    }
  }
  CHECK(compared == 36);
  // The default style's noise is baked: the computed noise too, each type, on one tier.
  for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
    Style style = defaultStyle();
    style.clouds.projection = CloudProjection::Layer;
    style.clouds.noise = CloudNoise::Procedural;
    style.clouds.type = type;
    style.clouds.coverage = 0.5;
    style.clouds.density = 2.0;
    CAPTURE(int(type));
    CHECK_FALSE(shaderFeaturesFor(style, ModelTier::ONeil).cloudNoise);
    std::string error;
    auto g = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
    REQUIRE_MESSAGE(g != nullptr, error);
    auto c = makeCpuRenderer(style, ModelTier::ONeil, 0);
    checkFaceMatchesCpu(*g, *c, 2, ModelTier::ONeil, style.sun.elevationDeg);
  }
}

TEST_CASE("every cloud tier draws on the GPU what the CPU draws") {
  int compared = 0;
  for (CloudTier cloudTier : {CloudTier::Full, CloudTier::Fast}) {
    Style style = cumulusLayerStyle(0.5, 2.0);
    style.sun.elevationDeg = 30.0;
    style.render.cloudTier = cloudTier;
    const std::string tierName = toString(cloudTier);
    CAPTURE(tierName);
    std::string error;
    auto g = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
    REQUIRE_MESSAGE(g != nullptr, error);
    auto c = makeCpuRenderer(style, ModelTier::ONeil, 0);
    checkFaceMatchesCpu(*g, *c, 2, ModelTier::ONeil, 30.0);
    ++compared;
  }
  CHECK(compared == 2);
}

TEST_CASE("the GPU renderer's cloud tier override draws what a style of that tier draws, and says when it is cheaper") {
  Style style = cumulusLayerStyle(0.5, 2.0);
  style.render.cloudTier = CloudTier::Balanced;
  Style fast = style;
  fast.render.cloudTier = CloudTier::Fast;
  std::string error;
  auto g = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
  REQUIRE_MESSAGE(g != nullptr, error);
  auto f = GpuSkyRenderer::createHeadless(fast, ModelTier::ONeil, &error);
  REQUIRE_MESSAGE(f != nullptr, error);
  Camera camera;
  camera.pitchDeg = 40.0;
  const ViewBasis basis = cameraBasis(camera, 64, 40);
  const RgbImage balancedImage = g->renderView(basis, 64, 40);
  CHECK(g->setCloudTierOverride(CloudTier::Fast));
  const RgbImage overridden = g->renderView(basis, 64, 40);
  CHECK(overridden.pixels == f->renderView(basis, 64, 40).pixels);
  CHECK_FALSE(overridden.pixels == balancedImage.pixels);
  // Kept across an edit, and undone by nullopt.
  style.sun.azimuthDeg += 1.0;
  fast.sun.azimuthDeg += 1.0;
  REQUIRE(g->setStyle(style, ModelTier::ONeil, &error));
  REQUIRE(f->setStyle(fast, ModelTier::ONeil, &error));
  CHECK(g->renderView(basis, 64, 40).pixels == f->renderView(basis, 64, 40).pixels);
  CHECK_FALSE(g->setCloudTierOverride(std::nullopt));
  CHECK_FALSE(g->renderView(basis, 64, 40).pixels == f->renderView(basis, 64, 40).pixels);
  // Nothing to make cheaper: the style's own tier, or no cloud layer.
  CHECK_FALSE(f->setCloudTierOverride(CloudTier::Fast));
  auto clear = GpuSkyRenderer::createHeadless(defaultStyle(), ModelTier::ONeil, &error);
  REQUIRE(clear != nullptr);
  CHECK_FALSE(clear->setCloudTierOverride(CloudTier::Fast));
}

// Each ground mode is compiled into the GPU shader on its own (AOAS_GROUND_MODE); each must
// draw what the CPU draws, for every tier, from noon into twilight (where the lut tier's export
// draws the planet's shadow edge in its second, integrating pass).
TEST_CASE("every ground mode, compiled in, draws on the GPU what the CPU draws, every tier") {
  int compared = 0;
  for (GroundMode mode : {GroundMode::Lit, GroundMode::Horizon, GroundMode::Color}) {
    for (double elevation : {30.0, -4.0}) {
      for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
        Style style = defaultStyle();
        style.ground.mode = mode;
        style.sun.elevationDeg = elevation;
        const std::string tierName = toString(tier);
        CAPTURE(tierName);
        CAPTURE(int(mode));
        CAPTURE(elevation);
        CHECK(shaderFeaturesFor(style, tier).groundMode ==
              (mode == GroundMode::Lit ? gpu::kGroundLit : mode == GroundMode::Horizon ? gpu::kGroundHorizon : gpu::kGroundColor));
        std::string error;
        auto g = GpuSkyRenderer::createHeadless(style, tier, &error);
        REQUIRE_MESSAGE(g != nullptr, error);
        auto c = makeCpuRenderer(style, tier, 0);
        // A side face (sky, horizon and ground) away from the sun, and the nadir face.
        for (int face : {1, 3}) {
          checkFaceMatchesCpu(*g, *c, face, tier, elevation);
          ++compared;
        }
      }
    }
  }
  CHECK(compared == 3 * 2 * 3 * 2);
}

// An edit re-bakes only the tables whose inputs it changes (the sun's azimuth none: the view
// table is relative to the sun); whatever it keeps, the renderer edited in place must draw
// exactly what a fresh renderer of the edited style draws.
TEST_CASE("a lut renderer edited in place draws what a fresh one draws, keeping only the tables it may") {
  struct Edit {
    const char* what;
    void (*apply)(Style&);
    bool keepsTransmittance, keepsView;
  };
  const Edit edits[] = {
      {"sun azimuth", [](Style& s) { s.sun.azimuthDeg += 40.0; }, true, true},
      {"ground colour", [](Style& s) { s.ground.color = {0.5, 0.2, 0.1}; }, true, true},
      {"sun elevation", [](Style& s) { s.sun.elevationDeg -= 6.0; }, true, false},
      {"sun intensity", [](Style& s) { s.sun.intensity *= 1.5; }, true, false},
      {"Rayleigh scale height", [](Style& s) { s.atmosphere.rayleighScaleHeightKm += 0.5; }, false, false},
  };
  Style base = defaultStyle();
  base.render.model = ModelTier::Lut;
  base.sun.elevationDeg = 4.0;
  for (const Edit& edit : edits) {
    const std::string what = edit.what;
    CAPTURE(what);
    Style edited = base;
    edit.apply(edited);
    const gpu::SkyParams a = toFloat(makeSkyParams(base, ModelTier::Lut)), b = toFloat(makeSkyParams(edited, ModelTier::Lut));
    CHECK(sameTransmittanceInputs(a, b) == edit.keepsTransmittance);
    CHECK(sameViewTableInputs(a, b) == edit.keepsView);
    std::string error;
    auto inPlace = GpuSkyRenderer::createHeadless(base, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(inPlace != nullptr, error);
    const ViewTable before = inPlace->readViewTable();
    REQUIRE_MESSAGE(inPlace->setStyle(edited, ModelTier::Lut, &error), error);
    auto fresh = GpuSkyRenderer::createHeadless(edited, ModelTier::Lut, &error);
    REQUIRE_MESSAGE(fresh != nullptr, error);
    const ViewTable after = inPlace->readViewTable(), wanted = fresh->readViewTable();
    REQUIRE(after.planes[0].size() == wanted.planes[0].size());
    CHECK(std::memcmp(after.planes[0].data(), wanted.planes[0].data(), after.planes[0].size() * sizeof(glm::vec3)) == 0);
    CHECK((std::memcmp(before.planes[0].data(), after.planes[0].data(), after.planes[0].size() * sizeof(glm::vec3)) == 0) ==
          edit.keepsView);
    for (int face : {0, 1, 4}) {
      const RgbImage x = inPlace->renderView(glFaceBasis(face), 16, 16), y = fresh->renderView(glFaceBasis(face), 16, 16);
      REQUIRE(x.pixels.size() == y.pixels.size());
      CHECK(std::memcmp(x.pixels.data(), y.pixels.data(), x.pixels.size() * sizeof(float)) == 0);
    }
    // The CPU evaluator borrows its predecessor's transmittance table the same way.
    const SkyEvaluator first(base, ModelTier::Lut), second(edited, ModelTier::Lut, {}, &first);
    CHECK((second.transmittanceTable() == first.transmittanceTable()) == edit.keepsTransmittance);
    const SkyEvaluator alone(edited, ModelTier::Lut);
    for (const glm::dvec3& d : {glm::dvec3(0, 1, 0), glm::dvec3(0.6, 0.05, -0.8), glm::dvec3(0, -0.3, 1)})
      CHECK(second.radiance(d) == alone.radiance(d));
  }
}

// The host's proofs behind two compile-outs. planetShadowPossible: when it says no, every view
// ray of the style keeps r mu_s >= its far end (the CPU's per-ray skip), so no point is shadowed;
// and it says no from about 8 degrees for Earth (the longest ray, 876 km, over r = 6360 km).
// groundPossibleInView: the +Y cube face cannot see the ground, the side faces can.
TEST_CASE("the shadow test and the ground are compiled out only where no view ray needs them") {
  struct Planet {
    double radius, top, viewer;
  };
  for (const Planet& planet : {Planet{6360, 60, 0}, Planet{6360, 60, 30}, Planet{1000, 150, 5}, Planet{3390, 40, 120}}) {
    CAPTURE(planet.radius);
    CAPTURE(planet.viewer);
    double firstWithout = 100;
    for (double elevation = 90; elevation >= -10; elevation -= 0.25) {
      Style style = defaultStyle();
      style.atmosphere.planetRadiusKm = planet.radius;
      style.atmosphere.atmosphereHeightKm = planet.top;
      style.viewer.altitudeKm = planet.viewer;
      style.sun.elevationDeg = elevation;
      if (planetShadowPossible(style)) continue;
      firstWithout = elevation;
      const gpu::SkyParams p = toFloat(makeSkyParams(style, ModelTier::Lut));
      const float h = p.viewerAltitude, R = p.planetRadius;
      for (int i = 0; i <= 4000; ++i) {
        const float mu = -1.0f + 2.0f * float(i) / 4000.0f;
        const gpu::RaySegment seg = gpu::atmosphereSegment(R, p.atmosphereHeight, h, mu);
        if (seg.valid) REQUIRE((R + h) * p.sunDirection.y >= seg.tEnd);
      }
    }
    if (planet.radius == 6360 && planet.viewer == 0) CHECK(firstWithout == doctest::Approx(8.0).epsilon(0.05));
  }
  CHECK_FALSE(groundPossibleInView(glFaceBasis(2).forward, glFaceBasis(2).right, glFaceBasis(2).down));
  for (int face : {0, 1, 3, 4, 5})
    CHECK(groundPossibleInView(glFaceBasis(face).forward, glFaceBasis(face).right, glFaceBasis(face).down));
  Camera up;
  up.pitchDeg = 60.0;
  up.fovYDeg = 60.0;
  const ViewBasis b = cameraBasis(up, 160, 90);
  CHECK_FALSE(groundPossibleInView(b.forward, b.right, b.down));
}

// Multiple scattering on the GPU: psi_ms baked in its own pass from the same model code agrees
// with the CPU's bake, and every tier draws what the CPU draws with it on.
TEST_CASE("multiple scattering: the GPU's psi_ms bake agrees with the CPU's, and GPU and CPU draw the same sky with it") {
  for (double elevation : {30.0, -4.0}) {
    CAPTURE(elevation);
    Style style = defaultStyle();
    style.sun.elevationDeg = elevation;
    style.atmosphere.multipleScattering = 1.0;
    style.ground.albedo = Rgb{0.3, 0.3, 0.3};
    for (ModelTier tier : {ModelTier::ONeil, ModelTier::Integrated, ModelTier::Lut}) {
      const std::string tierName = toString(tier);
      CAPTURE(tierName);
      CHECK(shaderFeaturesFor(style, tier).multipleScattering);
      std::string error;
      auto g = GpuSkyRenderer::createHeadless(style, tier, &error);
      REQUIRE_MESSAGE(g != nullptr, error);
      // By default a software rasteriser uploads the CPU's tables and a GPU bakes its own.
      CHECK(g->tablesFromCpu() == g->softwareRasteriser());
      auto c = makeCpuRenderer(style, tier, 0);
      if (tier == ModelTier::Lut) {
        const SkyEvaluator cpu(style, tier);
        REQUIRE(cpu.multipleScatteringTable() != nullptr);
        const MultipleScatteringTable& m = *cpu.multipleScatteringTable();
        // Uploaded: the CPU's table exactly, and the same draws as the GPU's own bake (below).
        g->setTableSource(GpuSkyRenderer::TableSource::Cpu);
        REQUIRE_MESSAGE(g->setStyle(style, tier, &error), error);
        REQUIRE(g->tablesFromCpu());
        const MultipleScatteringTable up = g->readMultipleScatteringTable();
        REQUIRE(up.texels.size() == m.texels.size());
        CHECK(std::memcmp(up.texels.data(), m.texels.data(), m.texels.size() * sizeof(glm::vec3)) == 0);
        const TransmittanceTable upT = g->readTransmittanceTable();
        REQUIRE(upT.texels.size() == cpu.transmittanceTable()->texels.size());
        CHECK(std::memcmp(upT.texels.data(), cpu.transmittanceTable()->texels.data(), upT.texels.size() * sizeof(glm::vec3)) == 0);
        for (int face : {1, 2, 3}) checkFaceMatchesCpu(*g, *c, face, tier, elevation);
        // The GPU's own pass.
        g->setTableSource(GpuSkyRenderer::TableSource::Gpu);
        REQUIRE_MESSAGE(g->setStyle(style, tier, &error), error);
        REQUIRE_FALSE(g->tablesFromCpu());
        const MultipleScatteringTable gm = g->readMultipleScatteringTable();
        REQUIRE(gm.texels.size() == m.texels.size());
        REQUIRE(m.width % gpu::kMsPlanes == 0);
        const size_t w = size_t(m.width / gpu::kMsPlanes);  // each row: psi_ms, then the moments over L2
        double worst = 0, worstMoment = 0;
        for (size_t i = 0; i < m.texels.size(); ++i) {
          // psi_ms relative to itself; the moments (ratios in [-1, 1]) as they are.
          const bool psi = i % size_t(m.width) < w;
          for (int k = 0; k < 3; ++k) {
            REQUIRE(std::isfinite(gm.texels[i][k]));
            const double d = std::abs(double(gm.texels[i][k]) - m.texels[i][k]);
            if (psi) worst = std::max(worst, d / std::max(double(m.texels[i][k]), 1e-6));
            else worstMoment = std::max(worstMoment, d);
          }
        }
        CHECK(worst <= 1e-3);
        CHECK(worstMoment <= 1e-3);
        MESSAGE("moments over the second order: GPU vs CPU bake, largest difference " << worstMoment);
        MESSAGE("psi_ms: GPU vs CPU bake, largest difference relative to psi_ms " << worst);
      } else {
        for (int face : {1, 2, 3}) checkFaceMatchesCpu(*g, *c, face, tier, elevation);  // as created
        g->setTableSource(g->tablesFromCpu() ? GpuSkyRenderer::TableSource::Gpu : GpuSkyRenderer::TableSource::Cpu);
        REQUIRE_MESSAGE(g->setStyle(style, tier, &error), error);
      }
      for (int face : {1, 2, 3}) checkFaceMatchesCpu(*g, *c, face, tier, elevation);
    }
  }
}

// The sidecar's irradiance SH: the exported radiance projected onto three.js's SH
// basis with exact texel solid angles, against a brute-force projection of the CPU evaluator's
// radiance over 20000 Fibonacci directions; for a cube and a panorama export.
TEST_CASE("the sidecar's irradiance SH matches a brute-force projection of the sky") {
  Style style = loadStyleFile(std::string(AOAS_SOURCE_DIR) + "/styles/earth-sunset.json").style.value();
  style.sun.disk.visible = false;  // a disk is a few texels: no quadrature of directions resolves it
  style.render.model = ModelTier::ONeil;
  const SkyEvaluator sky(style);
  std::array<glm::dvec3, 9> want{};
  const int n = 20000;
  const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < n; ++k) {
    const double y = 1.0 - 2.0 * (k + 0.5) / n, r = std::sqrt(1.0 - y * y);
    const glm::dvec3 d(std::cos(golden * k) * r, y, std::sin(golden * k) * r);
    const std::array<double, 9> basis = shBasis(d);
    const glm::dvec3 L = sky.radiance(d);
    for (int i = 0; i < 9; ++i) want[size_t(i)] += L * (basis[size_t(i)] * 4.0 * 3.14159265358979323846 / n);
  }
  for (CubeLayout layout : {CubeLayout::Faces, CubeLayout::Equirect}) {
    CAPTURE(int(layout));
    TempDir dir;
    ExportOptions o = cpuOptions(dir, EngineTarget::ThreeJs, 64);
    o.layout = layout;
    const ExportResult r = exportOk(style, o);
    std::ifstream in(r.files.back());
    const nlohmann::json side = nlohmann::json::parse(in);
    const nlohmann::json& sh = side.at("irradianceSH");
    CHECK(sh.at("solidAngle").get<double>() == doctest::Approx(4.0 * 3.14159265358979323846).epsilon(1e-9));
    CHECK(sh.at("includesSunDisk").get<bool>() == false);
    const double scale = glm::length(want[0]);
    for (int i = 0; i < 9; ++i)
      for (int c = 0; c < 3; ++c) {
        CAPTURE(i);
        CAPTURE(c);
        const double got = sh.at("coefficients").at(size_t(i)).at(size_t(c)).get<double>();
        CHECK(std::abs(got - want[size_t(i)][c]) <= 0.005 * scale);
      }
  }
}

namespace {
// The luminance error of `b` against `a` pixel by pixel, relative (floored at 1e-3 of a's mean),
// as the cloud tiers are measured: {RMS, p99}.
std::pair<double, double> luminanceErrorOf(const RgbImage& b, const RgbImage& a) {
  REQUIRE(a.pixels.size() == b.pixels.size());
  const auto y = [](const std::vector<float>& p, size_t i) {
    return 0.2126 * double(p[i]) + 0.7152 * double(p[i + 1]) + 0.0722 * double(p[i + 2]);
  };
  double mean = 0.0;
  for (size_t i = 0; i < a.pixels.size(); i += 3) mean += y(a.pixels, i) / double(a.pixels.size() / 3);
  std::vector<double> e;
  double sum = 0.0;
  for (size_t i = 0; i < a.pixels.size(); i += 3) {
    REQUIRE(std::isfinite(b.pixels[i]));
    e.push_back(std::abs(y(b.pixels, i) - y(a.pixels, i)) / std::max(y(a.pixels, i), 1e-3 * mean));
    sum += e.back() * e.back();
  }
  std::sort(e.begin(), e.end());
  return {std::sqrt(sum / double(e.size())), e[size_t(0.99 * double(e.size() - 1))]};
}
}  // namespace

// The cloud panorama: views read from it draw what the march draws, within the balanced tier's
// own bound against the full tier (6 % RMS, 25 % p99 below the layer; test_cloud_tiers.cpp);
// until it is complete, and after any edit of the sky, the layer is marched, to the bit; an edit
// that changes neither the sky nor the layer (the exposure) keeps it. Measured: see the MESSAGE.
TEST_CASE("the cloud panorama: a camera turn draws the march's pixels within the tier's bound, and no edit leaves it stale") {
  Style style = cumulusLayerStyle(0.45, 2.5);
  for (double elevation : {45.0, 6.0}) {
    CAPTURE(elevation);
    style.sun.elevationDeg = elevation;
    std::string error;
    auto marched = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
    REQUIRE_MESSAGE(marched != nullptr, error);
    auto panorama = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
    REQUIRE_MESSAGE(panorama != nullptr, error);
    panorama->setCloudPanoramaWidth(1024);
    REQUIRE(panorama->setStyle(style, ModelTier::ONeil, &error));
    CHECK(panorama->cloudPanoramaWidthInUse() == 1024);
    CHECK(panorama->cloudPanoramaHeight() == 512);
    CHECK(marched->cloudPanoramaWidthInUse() == 0);  // none unless asked for: exports march
    const int w = 96, h = 54;
    Camera camera;
    camera.fovYDeg = 40.0;
    camera.pitchDeg = 12.0;
    camera.yawDeg = style.sun.azimuthDeg + 150.0;
    const ViewBasis basis = cameraBasis(camera, w, h);
    const RgbImage truth = marched->renderView(basis, w, h);
    // Filling: still the march, to the bit.
    CHECK(panorama->fillCloudPanorama(300) == 300);
    CHECK_FALSE(panorama->cloudPanoramaComplete());
    CHECK(panorama->renderView(basis, w, h).pixels == truth.pixels);
    CHECK(panorama->fillCloudPanorama(1000) == 512);
    REQUIRE(panorama->cloudPanoramaComplete());
    double worstRms = 0.0;
    for (double yaw : {0.0, 150.0, 275.0}) {
      Camera turned = camera;
      turned.yawDeg = style.sun.azimuthDeg + yaw;
      for (double pitch : {4.0, 30.0, 70.0}) {
        turned.pitchDeg = pitch;
        const ViewBasis b = cameraBasis(turned, w, h);
        const std::pair<double, double> measured = luminanceErrorOf(panorama->renderView(b, w, h), marched->renderView(b, w, h));
        const double rms = measured.first, p99 = measured.second;  // (not a structured binding: CAPTURE's lambda reads them)
        CAPTURE(yaw);
        CAPTURE(pitch);
        CAPTURE(rms);
        CAPTURE(p99);
        CHECK(rms <= 0.06);
        CHECK(p99 <= 0.25);
        worstRms = std::max(worstRms, rms);
      }
    }
    MESSAGE("sun " << elevation << ": a view from the 1024 x 512 cloud panorama against the march, worst RMS "
                   << worstRms);
    // The exposure changes no radiance: the panorama is kept.
    style.tonemap.exposure *= 2.0;
    REQUIRE(panorama->setStyle(style, ModelTier::ONeil, &error));
    CHECK(panorama->cloudPanoramaComplete());
    // The sun moves: emptied, and the next view is the new style's march, to the bit.
    style.sun.azimuthDeg += 20.0;
    REQUIRE(panorama->setStyle(style, ModelTier::ONeil, &error));
    REQUIRE(marched->setStyle(style, ModelTier::ONeil, &error));
    CHECK(panorama->cloudPanoramaRows() == 0);
    CHECK(panorama->renderView(basis, w, h).pixels == marched->renderView(basis, w, h).pixels);
    // Reading while it fills (readWhileFilling): the filled rows from the table, the rest marched;
    // half filled (the nadir up to the horizon and past it), a view up and one across the horizon.
    auto partial = GpuSkyRenderer::createHeadless(style, ModelTier::ONeil, &error);
    REQUIRE_MESSAGE(partial != nullptr, error);
    partial->setCloudPanoramaWidth(1024, true);
    REQUIRE(partial->setStyle(style, ModelTier::ONeil, &error));
    CHECK(partial->renderView(basis, w, h).pixels == marched->renderView(basis, w, h).pixels);  // nothing filled
    CHECK(partial->fillCloudPanorama(300) == 300);
    CHECK_FALSE(partial->cloudPanoramaComplete());
    for (double pitch : {6.0, 50.0}) {
      Camera view = camera;
      view.pitchDeg = pitch;
      const ViewBasis b = cameraBasis(view, w, h);
      const std::pair<double, double> measured = luminanceErrorOf(partial->renderView(b, w, h), marched->renderView(b, w, h));
      const double rms = measured.first, p99 = measured.second;
      CAPTURE(pitch);
      CAPTURE(rms);
      CAPTURE(p99);
      CHECK(rms <= 0.06);
      CHECK(p99 <= 0.25);
    }
    // A clear sky has no panorama to fill.
    Style clear = style;
    clear.clouds.coverage = 0.0;
    REQUIRE(panorama->setStyle(clear, ModelTier::ONeil, &error));
    CHECK(panorama->cloudPanoramaWidthInUse() == 0);
    CHECK(panorama->fillCloudPanorama(10) == 0);
  }
}
