// The shared GLSL model compiled in double precision: the reference's building blocks.
#include "sky_core/model.h"

namespace sky::dbl {
using namespace glm;
#include "sky_model.glsl"
#include "tonemap.glsl"
#include "projection.glsl"
}  // namespace sky::dbl
