// The shared pattern layer compiled for the CPU in float: the same arithmetic as the GPU.
// Its calls into the model (skySample, composeRadiance, ...) resolve to model_float.cpp
// through the declarations in model.h.
#include "sky_core/pattern.h"

namespace sky::gpu {
using namespace glm;
#include "pattern.glsl"
}  // namespace sky::gpu
