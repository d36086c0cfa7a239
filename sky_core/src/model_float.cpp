// The shared GLSL model compiled for the CPU in float: the same arithmetic as the GPU.
#include "sky_core/lut.h"
#include "sky_core/model.h"

namespace sky::gpu {
using namespace glm;
#include "sky_model.glsl"
#include "tonemap.glsl"
#include "projection.glsl"

// The model's table hooks: the current thread's tables (sky_core/lut.h).
Real3 transmittanceTexel(int x, int y) { return detail::transmittanceTexelOfCurrent(x, y); }
Real3 transmittanceTexelMix(int x0, int x1, int y, Real a) {
  const detail::TexelPair pair = detail::transmittanceTexelPairOfCurrent(x0, x1, y);
  return mix(pair.first, pair.second, a);
}
Real3 viewTableTexel(int plane, int x, int y) { return detail::viewTexelOfCurrent(plane, x, y); }
Real3 multipleScatteringTexel(int plane, int x, int y) { return detail::multipleTexelOfCurrent(plane, x, y); }
}  // namespace sky::gpu
