// The shared GLSL model compiled for the CPU in float: the same arithmetic as the GPU.
#include "sky_core/lut.h"
#include "sky_core/model.h"

namespace sky::gpu {
using namespace glm;
#include "sky_model.glsl"
#include "tonemap.glsl"
#include "projection.glsl"

// The model's table hooks: the current thread's tables (sky_core/lut.h).
Real3 transmittanceTexelMix(int x0, int x1, int y, Real a) {
  const glm::vec3* row = detail::transmittanceRowOfCurrent(x0, x1, y);
  return row ? mix(row[x0], row[x1], a) : Real3(0);
}
Real3 viewTableTexel(int plane, int x, int y) { return detail::viewTexelOfCurrent(plane, x, y); }
Real3 multipleScatteringTexelMix(int plane, int x0, int x1, int y, Real a) {
  const glm::vec3* row = detail::multipleRowOfCurrent(plane, x0, x1, y);
  return row ? mix(row[x0], row[x1], a) : Real3(0);
}
Real3 multipleScatteringOrderTexel(int x, int y) { return detail::orderTexelOfCurrent(x, y); }
}  // namespace sky::gpu
