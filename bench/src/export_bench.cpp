#include "sky_bench/export_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include <epoxy/gl.h>

#include "sky_core/camera.h"
#include "sky_core/pattern.h"
#include "sky_export/exporter.h"
#include "sky_export/gpu_renderer.h"

namespace sky {
namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

std::vector<ExportBenchRow> runExportBench(const Style& style, const ExportBenchOptions& options,
                                           const std::function<void(const std::string&)>& log) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("aoas-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  struct Case {
    std::string what;
    int size;
    CubeLayout layout;
    ImageFormat format;
    bool exrFloat;
  };
  std::vector<Case> cases;
  if (options.quick) {
    cases = {{"6x64² cube, half EXR faces", 64, CubeLayout::Faces, ImageFormat::Exr, false},
             {"128x64 equirect, HDR", 64, CubeLayout::Equirect, ImageFormat::Hdr, false}};
  } else {
    cases = {{"6x512² cube, half EXR faces", 512, CubeLayout::Faces, ImageFormat::Exr, false},
             {"6x1024² cube, half EXR faces", 1024, CubeLayout::Faces, ImageFormat::Exr, false},
             {"6x2048² cube, half EXR faces", 2048, CubeLayout::Faces, ImageFormat::Exr, false},
             {"6x2048² cube, float EXR faces", 2048, CubeLayout::Faces, ImageFormat::Exr, true},
             {"4096x2048 equirect, HDR", 2048, CubeLayout::Equirect, ImageFormat::Hdr, false}};
  }
  std::vector<ExportBenchRow> rows;
  const int repeats = options.quick ? 1 : std::max(1, options.repeats);
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut, ModelTier::Integrated}) {
    for (Backend backend : {Backend::Gpu, Backend::Cpu}) {
      for (const Case& c : cases) {
        // The integrated tier on the CPU at 2048² takes minutes: measured once, at 1024² and below.
        if (!options.quick && tier == ModelTier::Integrated && backend == Backend::Cpu && c.size > 1024) continue;
        ExportOptions o;
        o.outputDir = dir.string();
        o.baseName = "bench";
        o.size = c.size;
        o.layout = c.layout;
        o.format = c.format;
        o.exrFloat = c.exrFloat;
        o.backend = backend;
        o.model = tier;
        o.force = true;
        std::vector<double> times;
        std::string backendName = backend == Backend::Gpu ? "gpu" : "cpu";
        for (int r = 0; r < repeats; ++r) {
          const auto t0 = std::chrono::steady_clock::now();
          const ExportResult result = exportSky(style, o);
          times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          if (!result.ok()) {
            if (log) log("export failed: " + describeExportError(*result.error, kCommandLineWords));
            break;
          }
          if (backend == Backend::Gpu && !result.warnings.empty()) backendName = "cpu (no GPU)";
        }
        rows.push_back({c.what, backendName, toString(tier), median(times), int(times.size())});
        if (log) {
          char line[160];
          std::snprintf(line, sizeof line, "%-32s %-4s %-10s %.3f s", c.what.c_str(), rows.back().backend.c_str(),
                        rows.back().tier.c_str(), rows.back().seconds);
          log(line);
        }
      }
    }
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return rows;
}

std::vector<PreviewBenchRow> runPreviewBench(const Style& style, const ExportBenchOptions& options) {
  std::vector<PreviewBenchRow> rows;
  const int w = 1280, h = 720;
  const int repeats = options.quick ? 2 : 7;
  // The edits an artist makes, by what they re-bake: none (the sun's azimuth: the view table is
  // relative to the sun), the view table (the sun's elevation), both tables (the atmosphere).
  struct Edit {
    const char* what;
    void (*apply)(Style&, int);
  };
  const Edit edits[] = {
      {"sun azimuth", [](Style& s, int k) { s.sun.azimuthDeg += 1.0 + k; }},
      {"sun elevation", [](Style& s, int k) { s.sun.elevationDeg += (k % 2 ? -0.5 : 0.5); }},
      {"Rayleigh scale height", [](Style& s, int k) { s.atmosphere.rayleighScaleHeightKm += (k % 2 ? -0.1 : 0.1); }},
  };
  // One row: the style at this tier, `edit` applied before each timed frame.
  const auto measure = [&](Style s, ModelTier tier, const Edit& edit, const std::string& what, const std::string& tierName) {
    std::string error;
    auto r = GpuSkyRenderer::createHeadless(s, tier, &error);
    if (!r) return;
    r->setViewTableSize(kPreviewViewTableWidth, kPreviewViewTableHeight, true);  // as the editor's preview
    if (!r->setStyle(s, tier, &error)) return;
    Camera camera;
    camera.pitchDeg = 10.0;
    const ViewBasis basis = cameraBasis(camera, w, h);
    // The editor's canvas: an RGBA8 texture the preview draws into and ImGui shows, no
    // readback (renderView's RGBA32F tiles read back to the CPU are the export's path).
    const Rgba8Canvas canvas(w, h);
    const auto frame = [&] {
      canvas.bind();
      r->draw(GpuProjection::View, basis, 0.0, 0, 0, w, h);
      glFinish();
    };
    frame();  // warm: shaders compiled and cached
    std::vector<double> editMs, frameMs;
    for (int k = 0; k < repeats; ++k) {
      edit.apply(s, k);
      const auto t0 = std::chrono::steady_clock::now();
      r->setStyle(s, tier, &error);
      glFinish();
      const auto t1 = std::chrono::steady_clock::now();
      frame();
      const auto t2 = std::chrono::steady_clock::now();
      editMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      frameMs.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    rows.push_back({what, tierName, median(editMs), median(frameMs)});
  };
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut}) {
    for (double elevation : {30.0, 4.0, -4.0}) {
      for (const Edit& edit : edits) {
        if (tier == ModelTier::ONeil && &edit != &edits[0]) continue;  // oneil has no tables: every edit alike
        Style s = style;
        s.sun.elevationDeg = elevation;
        char what[128];
        std::snprintf(what, sizeof what, "%dx%d camera view, sun %g°, edit: %s", w, h, elevation,
                      tier == ModelTier::ONeil ? "any" : edit.what);
        measure(s, tier, edit, what, toString(tier));
      }
    }
  }
  // A cloud layer: each cloud tier, in the same run (oneil, sun 30°: the march is the frame).
  if (cloudsEnabled(style) && style.clouds.projection == CloudProjection::Layer) {
    for (CloudTier cloudTier : {CloudTier::Full, CloudTier::Balanced, CloudTier::Fast}) {
      Style s = style;
      s.sun.elevationDeg = 30.0;
      s.render.cloudTier = cloudTier;
      char what[128];
      std::snprintf(what, sizeof what, "%dx%d camera view, sun 30°, edit: any", w, h);
      measure(s, ModelTier::ONeil, edits[0], what, std::string("oneil, clouds ") + toString(cloudTier));
    }
  }
  // The editor's camera turns over a cloud layer (the style's own tiers, as the editor draws
  // them): each frame marched, against each frame read from the cloud panorama, which an edit
  // empties and the editor then fills in the frames the view leaves free (here in one go).
  if (cloudsEnabled(style) && style.clouds.projection == CloudProjection::Layer) {
    std::string error;
    auto marched = GpuSkyRenderer::createHeadless(style, std::nullopt, &error);
    auto panorama = GpuSkyRenderer::createHeadless(style, std::nullopt, &error);
    if (marched && panorama) {
      const std::string tierName = toString(marched->evaluator().tier());
      const Rgba8Canvas canvas(w, h);
      for (GpuSkyRenderer* r : {marched.get(), panorama.get()}) {
        r->setViewTableSize(kPreviewViewTableWidth, kPreviewViewTableHeight, true);
        if (r == panorama.get()) r->setCloudPanoramaWidth(kEditorCloudPanoramaWidth);
        r->setStyle(style, std::nullopt, &error);
      }
      const auto turn = [&](GpuSkyRenderer& r, int k) {
        Camera camera;
        camera.pitchDeg = 10.0;
        camera.yawDeg = 17.0 * k;
        canvas.bind();
        const auto t0 = std::chrono::steady_clock::now();
        r.draw(GpuProjection::View, cameraBasis(camera, w, h), 0.0, 0, 0, w, h);
        glFinish();
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      };
      turn(*marched, 0);  // warm: shaders compiled
      std::vector<double> marchMs, lookupMs, fillMs;
      for (int k = 1; k <= std::max(2, repeats / 2); ++k) marchMs.push_back(turn(*marched, k));
      panorama->fillCloudPanorama(8);  // warm: the fill's shader compiled
      for (int k = 0; k < (options.quick ? 1 : 2); ++k) {
        Style edited = style;
        edited.sun.azimuthDeg += 1.0 + k;
        panorama->setStyle(edited, std::nullopt, &error);
        const auto t0 = std::chrono::steady_clock::now();
        panorama->fillCloudPanorama(panorama->cloudPanoramaHeight());
        glFinish();
        fillMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      turn(*panorama, 0);  // warm: the lookup's shader compiled
      for (int k = 1; k <= repeats; ++k) lookupMs.push_back(turn(*panorama, k));
      char what[160];
      std::snprintf(what, sizeof what, "%dx%d camera turn, clouds marched each frame", w, h);
      rows.push_back({what, tierName, 0.0, median(marchMs)});
      std::snprintf(what, sizeof what, "%dx%d camera turn, clouds from the %dx%d panorama (edit: its fill)", w, h,
                    panorama->cloudPanoramaWidthInUse(), panorama->cloudPanoramaHeight());
      rows.push_back({what, tierName, median(fillMs), median(lookupMs)});
    }
  }
  return rows;
}

std::string formatPreviewBench(const std::vector<PreviewBenchRow>& rows) {
  std::ostringstream out;
  out << "Preview refresh (headless GPU: an edit re-bakes the tables, then the frame is drawn into an RGBA8 canvas as the editor's preview is; "
         "median of runs)\n\n| view | tier | edit (bake) ms | frame ms | total ms |\n|---|---|---:|---:|---:|\n";
  char line[256];
  for (const PreviewBenchRow& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %s | %.1f | %.1f | %.1f |\n", r.what.c_str(), r.tier.c_str(), r.editMs,
                  r.frameMs, r.editMs + r.frameMs);
    out << line;
  }
  return out.str();
}

std::vector<GpuFeatureBenchRow> runGpuFeatureBench(const Style& style, const ExportBenchOptions& options) {
  std::vector<GpuFeatureBenchRow> rows;
  const int size = options.quick ? 128 : 1024, repeats = options.quick ? 1 : 5;
  struct Case {
    const char* what;
    Style style;
    int face;       // glFaceBasis
    unsigned keep;  // GpuSkyRenderer::KeepCompiledIn: what the "in" build keeps
  };
  Style high = style, lean = style;
  high.sun.elevationDeg = 30.0;
  lean.sun.elevationDeg = 30.0;
  lean.scattering.miePerKm = {0, 0, 0};
  lean.scattering.mieAbsorptionPerKm = {0, 0, 0};
  lean.atmosphere.ozone.enabled = false;
  // A face's median time over the runs, after one warm-up render.
  auto timeFace = [&](GpuSkyRenderer& r, int face, int edge = 0) {
    if (edge == 0) edge = size;
    r.renderView(glFaceBasis(face), edge, edge);
    std::vector<double> ms;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      r.renderView(glFaceBasis(face), edge, edge);
      ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return median(ms);
  };
  const Case cases[] = {{"Mie and ozone (a style with neither; side face)", lean, 0, GpuSkyRenderer::kKeepMieAndOzone},
                        {"the shadow tests (sun 30°; side face)", high, 0, GpuSkyRenderer::kKeepShadowTest},
                        {"the other ground modes (side face)", high, 0, GpuSkyRenderer::kKeepGroundModes},
                        {"the ground (+Y face: none in view)", high, 2, GpuSkyRenderer::kKeepGroundInView}};
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut, ModelTier::Integrated}) {
    for (const Case& c : cases) {
      if (tier == ModelTier::ONeil && c.keep == GpuSkyRenderer::kKeepShadowTest) continue;  // oneil has none
      std::string error;
      auto full = GpuSkyRenderer::createHeadless(c.style, tier, &error);
      auto out = GpuSkyRenderer::createHeadless(c.style, tier, &error);
      if (!full || !out) continue;
      full->setKeepCompiledIn(c.keep);
      full->setStyle(c.style, tier, &error);
      rows.push_back({c.what, toString(tier), timeFace(*full, c.face), timeFace(*out, c.face)});
    }
  }
  // The cloud layer's share of a face: the same style with it and without (the clear sky
  // compiles the pattern out), the +Y face (overhead clouds) and a side face (foreshortened).
  // On a 256² face: a share does not depend on the size, and a cloudy 1024² face takes a
  // minute on a software rasteriser.
  const int layerSize = options.quick ? 64 : 256;
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut}) {
    for (CloudType type : {CloudType::Fbm, CloudType::Cumulus, CloudType::Cirrus}) {
      for (int face : {2, 0}) {
        Style cloudy = high;
        cloudy.clouds.projection = CloudProjection::Layer;
        cloudy.clouds.type = type;
        cloudy.clouds.coverage = 0.5;
        Style clear = high;
        clear.clouds.coverage = 0.0;
        clear.clouds.shapes.clear();
        std::string error;
        auto with = GpuSkyRenderer::createHeadless(cloudy, tier, &error);
        auto without = GpuSkyRenderer::createHeadless(clear, tier, &error);
        if (!with || !without) continue;
        std::string what = "the cloud layer, ";
        what += type == CloudType::Fbm ? "fBm" : type == CloudType::Cumulus ? "cumulus" : "cirrus";
        what += face == 2 ? ", coverage 0.5 (+Y face" : ", coverage 0.5 (side face";
        what += ", " + std::to_string(layerSize) + "²)";
        rows.push_back({what, toString(tier), timeFace(*with, face, layerSize), timeFace(*without, face, layerSize)});
      }
    }
  }
  return rows;
}

std::string formatGpuFeatureBench(const std::vector<GpuFeatureBenchRow>& rows) {
  std::ostringstream out;
  out << "GPU compile-outs (a 1024² face unless stated, rendered and read back, the feature compiled in vs out; median of runs)\n\n"
         "| what is compiled out | tier | in ms | out ms | saved |\n|---|---|---:|---:|---:|\n";
  char line[256];
  for (const GpuFeatureBenchRow& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %s | %.1f | %.1f | %.0f %% |\n", r.what.c_str(), r.tier.c_str(), r.fullMs,
                  r.leanMs, 100.0 * (1.0 - r.leanMs / std::max(r.fullMs, 1e-9)));
    out << line;
  }
  return out.str();
}

std::string formatExportBench(const std::vector<ExportBenchRow>& rows, const std::string& gpuDescription) {
  std::ostringstream out;
  out << "Export (render + encode + write, in-process; median of runs). GPU: " << gpuDescription << "\n\n";
  out << "| export | tier | backend | seconds | runs |\n|---|---|---|---:|---:|\n";
  char line[256];
  for (const ExportBenchRow& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %s | %s | %.2f | %d |\n", r.what.c_str(), r.tier.c_str(),
                  r.backend.c_str(), r.seconds, r.runs);
    out << line;
  }
  return out.str();
}

}  // namespace sky
