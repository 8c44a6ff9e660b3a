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

namespace skylut::shared_math::f64 {
using skylut_real = double;
using std::clamp;
using std::exp;
using std::floor;
using std::log;
using std::max;
using std::min;
using std::pow;
using std::sqrt;
#include "skylut_math.glsl"
// The zero threshold of decoded scattering as a C++ constant, for lut_formats to check its own
// against (lut_formats::kScatteringZero).
inline constexpr skylut_real kScatteringZero = SKYLUT_SCATTERING_ZERO;
}  // namespace skylut::shared_math::f64

#undef SKYLUT_MATH_GLSL

namespace skylut::shared_math::f32 {
using skylut_real = float;
using std::clamp;
using std::exp;
using std::floor;
using std::log;
using std::max;
using std::min;
using std::pow;
using std::sqrt;
#include "skylut_math.glsl"
}  // namespace skylut::shared_math::f32

#undef SKYLUT_R
#undef SKYLUT_PI
#undef SKYLUT_PRECISE
#undef SKYLUT_FN
#undef SKYLUT_SCATTERING_ZERO
