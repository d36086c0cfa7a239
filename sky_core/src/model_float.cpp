// The shared GLSL model compiled for the CPU in float: the same arithmetic as the GPU.
#include "sky_core/model.h"

namespace sky::gpu {
using namespace glm;
#include "sky_model.glsl"
#include "tonemap.glsl"
#include "projection.glsl"
}  // namespace sky::gpu
