// The shared pattern layer compiled in double precision (host-side geometry such as the
// spline fill reference uses these functions; a double evaluator may too).
#include "sky_core/pattern.h"

namespace sky::dbl {
using namespace glm;
#include "pattern.glsl"
}  // namespace sky::dbl
