// Lets the GLSL model files (shaders/*.glsl) compile as C++ with GLM, in the manner of
// Bruneton's precomputed_atmospheric_scattering: the including namespace chooses the
// precision by defining Real / Real2 / Real3 before including a model file.
#pragma once

#include <glm/glm.hpp>

#ifndef IN
#define IN(T) const T&
#endif
#ifndef OUT
#define OUT(T) T&
#endif
#ifndef INOUT
#define INOUT(T) T&
#endif
