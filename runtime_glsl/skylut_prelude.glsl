// GLSL prelude for the shared math (shared_math/skylut_math/*.glsl): float32 with `highp`
// precision, `precise` where the dialect has it (GLSL 4.00+), so the factored ray-sphere
// formulas are not re-associated by the compiler.
#ifndef SKYLUT_PRELUDE_GLSL
#define SKYLUT_PRELUDE_GLSL

#ifdef GL_ES
// GLSL ES 3.00 (WebGL2): highp everywhere; ES has no default precision for sampler3D.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp sampler3D;
#endif

#define skylut_real float
#define SKYLUT_R(x) x
#define SKYLUT_PI 3.14159265358979
#define SKYLUT_FN
// Veltkamp splitter 2^12 + 1 for float32 (ray_sphere.glsl).
#define SKYLUT_SPLITTER 4097.0
// SKYLUT_COMPENSATED_GROUND (define it before including skylut.glsl): distances to the ground
// from the compensated discriminant, as the CPU sampler computes them (ray_sphere.glsl,
// docs/glsl_api.md).
#if defined(GL_ES) || __VERSION__ < 400
#define SKYLUT_PRECISE
#else
#define SKYLUT_PRECISE precise
#endif

#endif  // SKYLUT_PRELUDE_GLSL
