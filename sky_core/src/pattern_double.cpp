// The shared pattern layer compiled in double precision (host-side geometry such as the
// spline fill reference uses these functions; a double evaluator may too).
#include "sky_core/pattern.h"

namespace sky::dbl {
using namespace glm;
#include "pattern.glsl"

// The baked volume's texels (sky_core/pattern.h): the cache's volume for q.
Real cloudNoiseBilinear(IN(PatternParams) q, int sx, int sy, int x0, int x1, int y0, int y1, Real fx, Real fy) {
  return sky::detail::cloudNoiseBilinearOf(sky::cloudNoiseKey(q), sx, sy, x0, x1, y0, y1, fx, fy);
}
}  // namespace sky::dbl
