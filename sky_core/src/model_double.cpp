// The shared GLSL model compiled in double precision: the reference's building blocks.
#include "sky_core/lut.h"
#include "sky_core/model.h"

namespace sky::dbl {
using namespace glm;
#include "sky_model.glsl"
#include "tonemap.glsl"
#include "projection.glsl"

// The model's table hooks: the current thread's tables (sky_core/lut.h), widened.
Real3 transmittanceTexelMix(int x0, int x1, int y, Real a) {
  const glm::vec3* row = detail::transmittanceRowOfCurrent(x0, x1, y);
  return row ? mix(Real3(row[x0]), Real3(row[x1]), a) : Real3(0);
}
Real3 viewTableTexel(int plane, int x, int y) { return Real3(detail::viewTexelOfCurrent(plane, x, y)); }
Real3 multipleScatteringTexelMix(int plane, int x0, int x1, int y, Real a) {
  const glm::vec3* row = detail::multipleRowOfCurrent(plane, x0, x1, y);
  return row ? mix(Real3(row[x0]), Real3(row[x1]), a) : Real3(0);
}
Real3 multipleScatteringOrderTexel(int x, int y) { return Real3(detail::orderTexelOfCurrent(x, y)); }
}  // namespace sky::dbl
