// The aerial-perspective volume's per-frame uniforms and size (runtime_glsl/skylut_aerial.glsl,
// docs/glsl_api.md "Aerial-perspective volume"): what an engine fills each frame and allocates
// once.
#pragma once

namespace skylut::runtime_cpp {

// Mirror of `struct SkylutAerialVolume` in runtime_glsl/skylut_aerial.glsl (32 bytes; std140 =
// std430 = this struct): upload its bytes as the SkylutAerialBlock uniform block.
struct SkylutAerialBlock {
  float size_nu = 0;          // direction columns per block; the texture is aerial_blocks() size_nu wide
  float size_mu = 0;          // direction rows
  float slices = 0;           // depth slices
  float steps_per_slice = 0;  // trapezoid intervals between two slices in the build
  float near_m = 0;           // depth of the first slice, m
  float far_m = 0;            // depth of the last slice, m
  float altitude_m = 0;       // camera altitude above the ground this frame, m
  float mu_s = 1;             // cosine of the sun zenith angle at the camera this frame
};
static_assert(sizeof(SkylutAerialBlock) == 32, "must match runtime_glsl/skylut_aerial.glsl");

// The volume's shape: chart nodes, slices and the build's quadrature. The defaults are the
// measured choice of docs/glsl_api.md "Aerial-perspective volume" (p99 error and build cost
// against the other shapes measured there).
struct AerialVolumeShape {
  int size_nu = 16;           // view-sun nodes
  int size_mu = 64;           // view zenith nodes (32: p99 up to 1.14 % on 100 km segments)
  int slices = 32;            // depth slices
  int steps_per_slice = 4;    // trapezoid intervals per slice
  double near_m = 50.0;       // first slice's depth, m
  double far_m = 200000.0;    // last slice's depth, m
  // The texture's size for `blocks` column blocks (aerial_blocks).
  int width(int blocks = 3) const { return blocks * size_nu; }
  int height() const { return size_mu; }
  int depth() const { return slices; }
  long long texels(int blocks = 3) const { return static_cast<long long>(width(blocks)) * height() * depth(); }
};

// The volume's column blocks for tables: Rayleigh, Mie and optical depth, and with the multiple
// component a fourth, its in-scattering (skylut_aerial_blocks in GLSL).
inline int aerial_blocks(bool tables_have_multiple_scattering) { return tables_have_multiple_scattering ? 4 : 3; }

// Throws std::invalid_argument naming the field, its value and the allowed range (sizes >= 2,
// steps >= 1, 0 < near < far, at most 256 texels along an axis: GLSL ES 3.00's guaranteed 3D
// texture size, so size_nu <= 256 / blocks).
void validate(const AerialVolumeShape& shape, int blocks = 3);

// The block for a shape (validated for `blocks` column blocks), a camera altitude (m) and the
// sun's zenith cosine there.
SkylutAerialBlock make_aerial_block(const AerialVolumeShape& shape, double altitude_m, double mu_s, int blocks = 3);

}  // namespace skylut::runtime_cpp
