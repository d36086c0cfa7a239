// Prelude of every GPU build of the model: the GLSL side of sky_core/glsl_compat.h.
#define Real float
#define Real2 vec2
#define Real3 vec3
#define Real4 vec4
#define IN(T) in T
#define OUT(T) out T
#define INOUT(T) inout T
