// `aoas bench --export`: wall time of whole exports (render + encode + write), GPU vs CPU
// backend, per tier, at the sizes engines use. Medians of repeated runs.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sky_core/style.h"

namespace sky {

struct ExportBenchRow {
  std::string what;        // "6x1024² cube, half EXR faces"
  std::string backend;     // "gpu" / "cpu"
  std::string tier;
  double seconds = 0.0;    // median
  int runs = 0;
};

struct ExportBenchOptions {
  bool quick = false;      // tiny sizes, one run (a smoke test)
  int repeats = 3;
};

std::vector<ExportBenchRow> runExportBench(const Style& style, const ExportBenchOptions& options,
                                           const std::function<void(const std::string&)>& log = {});
std::string formatExportBench(const std::vector<ExportBenchRow>& rows, const std::string& gpuDescription);

// The editor's preview refresh per tier: an edit (setStyle: the lut tier re-bakes its
// transmittance and preview-size view tables) and a 1280 x 720 frame, drawn and read back.
struct PreviewBenchRow {
  std::string what;
  std::string tier;
  double editMs = 0.0;   // median
  double frameMs = 0.0;  // median
};
std::vector<PreviewBenchRow> runPreviewBench(const Style& style, const ExportBenchOptions& options);
std::string formatPreviewBench(const std::vector<PreviewBenchRow>& rows);

// What each GPU compile-out saves: a 1024² face drawn with the feature compiled in (present at
// zero, or its test run) and compiled out.
struct GpuFeatureBenchRow {
  std::string what;
  std::string tier;
  double fullMs = 0.0;  // median
  double leanMs = 0.0;  // median
};
std::vector<GpuFeatureBenchRow> runGpuFeatureBench(const Style& style, const ExportBenchOptions& options);
std::string formatGpuFeatureBench(const std::vector<GpuFeatureBenchRow>& rows);

}  // namespace sky
