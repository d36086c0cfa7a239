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

}  // namespace sky
