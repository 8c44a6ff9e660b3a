// skylut shared math: the one source of the formulas used by the C++ reference and sampler,
// the OpenCL generator and the GLSL runtime. Written in the common subset of C++, OpenCL C and
// GLSL; a language prelude must be included first and define:
//   skylut_real        the scalar type (float in GLSL and OpenCL, float or double in C++)
//   SKYLUT_R(x)        a floating literal of that type (write SKYLUT_R(1.0), never 1.0)
//   SKYLUT_PI          pi as skylut_real
//   SKYLUT_PRECISE     `precise` where the language has it (GLSL 4.00+), else empty
//   SKYLUT_FN          function qualifier (`inline` in C++, empty elsewhere)
//   SKYLUT_SPLITTER    Veltkamp's splitter 2^(p/2) + 1 of skylut_real (ray_sphere.glsl)
// and make sqrt, exp, log, pow, floor, max, min, clamp, cos, acos callable on skylut_real with GLSL semantics.
// Adding a file here is the one edit it takes: the C++ prelude, the OpenCL program (flattened
// from generator/kernels/bake.cl) and the GLSL runtime all include this file.
// Rules for code in these files: scalar functions only (no structs, no out parameters, no
// vectors), no overloading, no recursion, literals through SKYLUT_R, every name prefixed.
#ifndef SKYLUT_MATH_GLSL
#define SKYLUT_MATH_GLSL

#include "ray_sphere.glsl"
#include "phase.glsl"
#include "density.glsl"
#include "mapping.glsl"
#include "camera_entry.glsl"
#include "skyview_mapping.glsl"
#include "aerial_mapping.glsl"
#include "lookup.glsl"
#include "lit_march.glsl"
#include "display.glsl"
#include "hemisphere_quadrature.glsl"

#endif  // SKYLUT_MATH_GLSL
