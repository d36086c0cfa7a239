// The sanitized build's leak check, checked (tests/sanitizers/leak_probe_test.sh): this
// program makes a GPU renderer (an EGL context on Mesa's software driver, whose two small
// blocks lsan.supp suppresses) and draws with it; with "leak" it also leaks a block of its
// own, which LeakSanitizer must still report.
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "sky_core/style_json.h"
#include "sky_export/gpu_renderer.h"

namespace {

// Not inlined, so that the report names it.
[[gnu::noinline]] int* leakOnPurpose() {
  int* block = new int[7];
  std::memset(block, 1, 7 * sizeof(int));
  return block;
}

}  // namespace

int main(int argc, char** argv) {
  std::string error;
  std::unique_ptr<sky::SkyRenderer> gpu = sky::makeGpuRenderer(sky::defaultStyle(), sky::ModelTier::ONeil, &error);
  if (!gpu) {
    std::fprintf(stderr, "leak_probe: no GPU renderer: %s\n", error.c_str());
    return 3;
  }
  const sky::RgbImage image = gpu->renderEquirect(8, 4, 0.0);
  std::printf("leak_probe: drew %zu values\n", image.pixels.size());
  gpu.reset();
  // The returned pointer is dropped: a direct leak (the function is not inlined, so the
  // allocation cannot be elided).
  if (argc > 1 && std::strcmp(argv[1], "leak") == 0) (void)leakOnPurpose();
  return 0;
}
