// Orientation and layouts: each engine target's faces against the engine's cube lookup, the
// strip and the cross, the seams between faces and the panorama's wrap.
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

#include "sky_core/auto_tier.h"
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

}  // namespace

// ------------------------------------------------------------------------------------------
// Orientation.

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
// Seams.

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
