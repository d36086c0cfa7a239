// The shared pattern layer compiled for the CPU in float: the same arithmetic as the GPU.
// Its calls into the model (skySample, composeRadiance, ...) resolve to model_float.cpp
// through the declarations in model.h.
#include "sky_core/pattern.h"

namespace sky::gpu {
using namespace glm;
#include "pattern.glsl"

// The baked volume's texels (sky_core/pattern.h): the cache's volume for q.
Real cloudNoiseBilinear(IN(PatternParams) q, int sx, int sy, int x0, int x1, int y0, int y1, Real fx, Real fy) {
  return sky::detail::cloudNoiseBilinearOf(sky::cloudNoiseKey(q), sx, sy, x0, x1, y0, y1, fx, fy);
}

// The shadow map in scope (sky_core/pattern.h), or the texel computed where none is.
Real cloudShadowMapFetch(IN(SkyParams) p, IN(PatternParams) q, int ix, int iy) {
  if (const sky::CloudShadowMap* m = sky::detail::currentCloudShadowMap)
    return m->texels[size_t(iy) * size_t(kCloudShadowMapWidth) + size_t(ix)];
  return cloudShadowMapBakeTexel(p, q, ix, iy);
}
}  // namespace sky::gpu
