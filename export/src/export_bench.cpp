#include "sky_export/export_bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include "sky_core/camera.h"
#include "sky_export/exporter.h"
#include "sky_export/gpu_renderer.h"

namespace sky {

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
            if (log) log("export failed: " + result.error);
            break;
          }
          if (backend == Backend::Gpu && !result.warnings.empty()) backendName = "cpu (no GPU)";
        }
        std::sort(times.begin(), times.end());
        rows.push_back({c.what, backendName, toString(tier), times[times.size() / 2], int(times.size())});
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
  for (ModelTier tier : {ModelTier::ONeil, ModelTier::Lut}) {
    for (double elevation : {30.0, 4.0, -4.0}) {
      Style s = style;
      s.sun.elevationDeg = elevation;
      std::string error;
      auto r = GpuSkyRenderer::createHeadless(s, tier, &error);
      if (!r) continue;
      r->setViewTableSize(kPreviewViewTableWidth, kPreviewViewTableHeight, true);  // as the editor's preview
      if (!r->setStyle(s, tier, &error)) continue;
      Camera camera;
      camera.pitchDeg = 10.0;
      const ViewBasis basis = cameraBasis(camera, w, h);
      r->renderView(basis, w, h);  // warm: shaders compiled and cached
      std::vector<double> edit, draw;
      for (int k = 0; k < repeats; ++k) {
        s.sun.azimuthDeg += 1.0;  // an edit: the tables re-bake
        const auto t0 = std::chrono::steady_clock::now();
        r->setStyle(s, tier, &error);
        const auto t1 = std::chrono::steady_clock::now();
        r->renderView(basis, w, h);
        const auto t2 = std::chrono::steady_clock::now();
        edit.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        draw.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
      }
      std::sort(edit.begin(), edit.end());
      std::sort(draw.begin(), draw.end());
      char what[96];
      std::snprintf(what, sizeof what, "%dx%d camera view, sun %g°", w, h, elevation);
      rows.push_back({what, toString(tier), edit[edit.size() / 2], draw[draw.size() / 2]});
    }
  }
  return rows;
}

std::string formatPreviewBench(const std::vector<PreviewBenchRow>& rows) {
  std::ostringstream out;
  out << "Preview refresh (headless GPU: an edit re-bakes the tables, then the frame is drawn and read back; "
         "median of runs)\n\n| view | tier | edit (bake) ms | frame ms | total ms |\n|---|---|---:|---:|---:|\n";
  char line[256];
  for (const PreviewBenchRow& r : rows) {
    std::snprintf(line, sizeof line, "| %s | %s | %.1f | %.1f | %.1f |\n", r.what.c_str(), r.tier.c_str(), r.editMs,
                  r.frameMs, r.editMs + r.frameMs);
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
