// C++ entry point to the shared math (skylut_math.glsl), compiled twice: in
// skylut::shared_math::f64 with skylut_real = double (the reference integral) and in
// skylut::shared_math::f32 with skylut_real = float (what the OpenCL and GLSL code computes, so the
// CPU can reproduce and test the float32 paths bit for bit).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#define SKYLUT_R(x) skylut_real(x)
#define SKYLUT_PI skylut_real(std::numbers::pi)
#define SKYLUT_PRECISE
#define SKYLUT_FN inline
// Veltkamp splitter 2^(p/2) + 1 of the working precision: 2^12 + 1 for float, 2^27 + 1 for
// double (ray_sphere.glsl).
#define SKYLUT_SPLITTER \
  (sizeof(skylut_real) == 4 ? skylut_real(4097) : skylut_real(134217729))
// Distances to the ground from the compensated discriminant (ray_sphere.glsl): the CPU sampler
// computes as the GLSL runtime does with SKYLUT_COMPENSATED_GROUND defined.
#define SKYLUT_COMPENSATED_GROUND

namespace skylut::shared_math::f64 {
using skylut_real = double;
using std::acos;
using std::clamp;
using std::cos;
using std::exp;
using std::floor;
using std::log;
using std::max;
using std::min;
using std::pow;
using std::sqrt;
// GLSL's smoothstep (GLSL 4.60 section 8.3; OpenCL C has the same built-in).
inline skylut_real smoothstep(skylut_real e0, skylut_real e1, skylut_real x) {
  const skylut_real t = std::clamp((x - e0) / (e1 - e0), skylut_real(0), skylut_real(1));
  return t * t * (skylut_real(3) - skylut_real(2) * t);
}
#include "skylut_math.glsl"
// The zero threshold of decoded scattering as a C++ constant, for lut_formats to check its own
// against (lut_formats::kScatteringZero).
inline constexpr skylut_real kScatteringZero = SKYLUT_SCATTERING_ZERO;
}  // namespace skylut::shared_math::f64

#undef SKYLUT_MATH_GLSL

namespace skylut::shared_math::f32 {
using skylut_real = float;
using std::acos;
using std::clamp;
using std::cos;
using std::exp;
using std::floor;
using std::log;
using std::max;
using std::min;
using std::pow;
using std::sqrt;
// GLSL's smoothstep (GLSL 4.60 section 8.3; OpenCL C has the same built-in).
inline skylut_real smoothstep(skylut_real e0, skylut_real e1, skylut_real x) {
  const skylut_real t = std::clamp((x - e0) / (e1 - e0), skylut_real(0), skylut_real(1));
  return t * t * (skylut_real(3) - skylut_real(2) * t);
}
#include "skylut_math.glsl"
}  // namespace skylut::shared_math::f32

#undef SKYLUT_R
#undef SKYLUT_PI
#undef SKYLUT_PRECISE
#undef SKYLUT_FN
#undef SKYLUT_SCATTERING_ZERO
