// The sky-view texture's per-frame uniforms and size (runtime_glsl/skylut_skyview.glsl,
// docs/glsl_api.md "Sky-view texture"): what an engine fills each frame and allocates once.
#pragma once

#include "skylut/runtime_cpp/engine_tables.hpp"

namespace skylut::runtime_cpp {

// Mirror of `struct SkylutSkyView` in runtime_glsl/skylut_skyview.glsl (16 bytes; std140 =
// std430 = this struct): upload its bytes as the SkylutSkyViewBlock uniform block.
struct SkylutSkyViewBlock {
  float size_nu = 0;     // texel columns per block; the texture is SkyViewSize::blocks size_nu wide
  float size_mu = 0;     // texel rows (even): size_mu / 2 sky rows, then the ground rows
  float altitude_m = 0;  // camera altitude above the ground this frame, m
  float mu_s = 1;        // cosine of the sun zenith angle at the camera this frame
};
static_assert(sizeof(SkylutSkyViewBlock) == 16, "must match runtime_glsl/skylut_skyview.glsl");

// Texel counts of a sky-view texture (blocks size_nu x size_mu RGBA texels).
struct SkyViewSize {
  int size_nu = 0;
  int size_mu = 0;
  int blocks = 2;  // Rayleigh, Mie, and multiple scattering when the table holds it (3)
  int width() const { return blocks * size_nu; }
  int height() const { return size_mu; }
  long long texels() const { return static_cast<long long>(width()) * height(); }
};

// Largest refinement accepted (a 1024-texel view axis on the largest tables is far past the
// point where it stops paying: docs/benchmarks.md "Whole frames").
inline constexpr int kMaxSkyViewRefinement = 16;

// The sky-view size whose nodes include the scattering table's: each of the table's view-sun
// intervals (size_nu - 1) and view-axis intervals per half (size_mu / 2 - 1) cut into
// `refinement` (>= 1) equal parts: size_nu' = refinement (size_nu - 1) + 1, size_mu' =
// 2 (refinement (size_mu / 2 - 1) + 1); 3 blocks with the multiple component, else 2. Throws
// std::invalid_argument for a refinement outside [1, kMaxSkyViewRefinement] or a parameter
// block without a scattering table.
SkyViewSize skyview_size(const SkylutParamsBlock& params, int refinement);

// The block for a size, a camera altitude (m) and the sun's zenith cosine at the camera.
SkylutSkyViewBlock make_skyview_block(const SkyViewSize& size, double altitude_m, double mu_s);

}  // namespace skylut::runtime_cpp
