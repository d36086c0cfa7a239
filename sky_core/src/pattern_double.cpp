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

// The shadow map in scope (sky_core/pattern.h: the float texels of the same style and sun), or
// the texel computed in double where none is.
Real cloudShadowMapFetch(IN(SkyParams) p, IN(PatternParams) q, int ix, int iy) {
  if (const sky::CloudShadowMap* m = sky::detail::currentCloudShadowMap)
    return Real(m->texels[size_t(iy) * size_t(kCloudShadowMapWidth) + size_t(ix)]);
  return cloudShadowMapBakeTexel(p, q, ix, iy);
}
}  // namespace sky::dbl
