// The shared pattern layer compiled in double precision (host-side geometry such as the
// spline fill reference uses these functions; a double evaluator may too).
#include <cassert>

#include "sky_core/pattern.h"

namespace sky::dbl {
using namespace glm;
#include "pattern.glsl"

// The baked volume's texels (sky_core/pattern.h): the cache's volume for q.
Real cloudNoiseBilinear(IN(PatternParams) q, int sx, int sy, int x0, int x1, int y0, int y1, Real fx, Real fy) {
  const float* t = sky::detail::cloudNoiseTexelsOf(sky::cloudNoiseKey(q));
  const size_t w = size_t(kCloudNoiseAtlasWidth);
  const float* row0 = t + size_t(sy + y0) * w + size_t(sx);
  const float* row1 = t + size_t(sy + y1) * w + size_t(sx);
  assert(sx + x0 >= 0 && sx + x1 < kCloudNoiseAtlasWidth && sy + y0 >= 0 && sy + y1 < kCloudNoiseAtlasHeight);
  return mix(mix(Real(row0[x0]), Real(row0[x1]), fx), mix(Real(row1[x0]), Real(row1[x1]), fx), fy);
}
}  // namespace sky::dbl
