// The CPU backend: the core's evaluator on all cores, looking along the directions
// projection.glsl gives (compiled in float, as on the GPU).
#include <thread>

#include "sky_core/auto_tier.h"
#include "sky_core/evaluator.h"
#include "sky_core/model.h"
#include "sky_export/renderer.h"

namespace sky {
namespace {

class CpuSkyRenderer final : public SkyRenderer {
 public:
  CpuSkyRenderer(const Style& style, std::optional<ModelTier> tier, unsigned threads)
      : sky_(resolveAutoStyle(style, tier)), threads_(threads ? threads : std::max(1u, std::thread::hardware_concurrency())) {
    // lut reads its view table as the GPU renderer does: for a clear sky (a no-op for other tiers).
    if (!sky_.floatPattern()) sky_.enableViewTable();
  }

  Backend backend() const override { return Backend::Cpu; }
  std::string description() const override {
    return "CPU evaluator (" + std::string(toString(sky_.tier())) + "), " + std::to_string(threads_) + " threads";
  }
  int maxImageSize() const override { return 32768; }

  RgbImage renderView(const ViewBasis& b, int width, int height, const ProgressFn& progress) override {
    const glm::vec3 forward(b.forward), right(b.right), down(b.down);
    return render(width, height, progress, [&](float s, float t) { return gpu::faceDirection(forward, right, down, s, t); });
  }

  RgbImage renderEquirect(int width, int height, double yawRadians, const ProgressFn& progress) override {
    const float yaw = float(yawRadians);
    return render(width, height, progress, [&](float s, float t) { return gpu::equirectDirection(s, t, yaw); });
  }

 private:
  template <class DirectionFn>
  RgbImage render(int width, int height, const ProgressFn& progress, DirectionFn&& direction) {
    RgbImage image{width, height, std::vector<float>(size_t(width) * size_t(height) * 3)};
    parallelRows(height, threads_, [&](int y) {
      float* row = &image.pixels[size_t(y) * size_t(width) * 3];
      const float t = (float(y) + 0.5f) / float(height);
      for (int x = 0; x < width; ++x) {
        const float s = (float(x) + 0.5f) / float(width);
        const glm::vec3 L = sky_.radianceFloat(direction(s, t));
        row[3 * x + 0] = L.x;
        row[3 * x + 1] = L.y;
        row[3 * x + 2] = L.z;
      }
    }, progress);
    return image;
  }

  SkyEvaluator sky_;
  unsigned threads_;
};

}  // namespace

std::unique_ptr<SkyRenderer> makeCpuRenderer(const Style& style, std::optional<ModelTier> tier, unsigned threads) {
  return std::make_unique<CpuSkyRenderer>(style, tier, threads);
}

}  // namespace sky
