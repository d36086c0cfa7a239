// The editor's preview on the GPU: lut drawn from its view table, the preview table, the sun
// disk's pass, the first-draw count, and the cloud panorama against the march.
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
