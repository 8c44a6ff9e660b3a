// skylut GLSL runtime: physically based sky from baked tables (docs/glsl_api.md).
// One include for GLSL 330 core, GLSL ES 3.00 and Vulkan GLSL 450:
//   #extension GL_GOOGLE_include_directive : require   (450 via glslang; include dirs:
//   #include "skylut.glsl"                               runtime_glsl/ and shared_math/)
// or paste one of the flattened files generated at build time (share/skylut/glsl/
// skylut_glsl330.glsl, skylut_glsl300es.glsl, skylut_glsl450.glsl) after your #version line.
// Optional switch, defined before the include: SKYLUT_MANUAL_FILTERING (skylut_tables.glsl).
// Every public name starts with skylut_ / Skylut / SKYLUT_.
#ifndef SKYLUT_GLSL
#define SKYLUT_GLSL

#include "skylut_prelude.glsl"
#include "skylut_math/skylut_math.glsl"
#include "skylut_params.glsl"
#include "skylut_tables.glsl"
#include "skylut_sky.glsl"
#include "skylut_raymarch.glsl"
#include "skylut_skyview.glsl"
#include "skylut_aerial.glsl"
#include "skylut_irradiance.glsl"

#endif  // SKYLUT_GLSL
