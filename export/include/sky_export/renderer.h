// Rendering a style into images: square views (cube faces, cameras) by their basis, and
// 2:1 equirect panoramas, each rendered directly (never resampled from a cube). Two
// backends run the same model and the same texel -> direction mapping
// (shaders/projection.glsl): the GPU through headless EGL, and the CPU evaluator on all
// cores.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "sky_core/camera.h"
#include "sky_core/style.h"

namespace sky {

using ProgressFn = std::function<void(double fractionDone)>;

enum class Backend { Gpu, Cpu };

class SkyRenderer {
 public:
  virtual ~SkyRenderer() = default;
  virtual Backend backend() const = 0;
  virtual std::string description() const = 0;
  // Largest width or height this backend renders (GPU: the GL texture limit).
  virtual int maxImageSize() const = 0;
  // Why the last render came back empty (a GPU shader that did not build).
  virtual std::string lastError() const { return {}; }
  // The view through `basis` at width x height (the first row is the top); its pixels are
  // empty when it could not be rendered (see lastError()).
  virtual RgbImage renderView(const ViewBasis& basis, int width, int height, const ProgressFn& progress = {}) = 0;
  // A width x height latitude-longitude panorama turned by yawRadians (projection.glsl).
  virtual RgbImage renderEquirect(int width, int height, double yawRadians, const ProgressFn& progress = {}) = 0;
};

std::unique_ptr<SkyRenderer> makeCpuRenderer(const Style& style, std::optional<ModelTier> tier = std::nullopt,
                                             unsigned threads = 0);

// nullptr with *error set when no GL context can be made or the shader does not build.
std::unique_ptr<SkyRenderer> makeGpuRenderer(const Style& style, std::optional<ModelTier> tier, std::string* error);

}  // namespace sky
