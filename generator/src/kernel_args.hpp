// Host mirrors of the OpenCL kernel-argument structs of generator/kernels/bake.cl and the small
// helpers every launch uses. Private to the generator library.
#pragma once

#include <cstddef>
#include <vector>

#include <CL/opencl.hpp>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/texel_geometry.hpp"

namespace skylut::generator::detail {

// Device seconds of a finished command (the queue has profiling enabled).
inline double event_seconds(const cl::Event& e) {
  const auto start = e.getProfilingInfo<CL_PROFILING_COMMAND_START>();
  const auto end = e.getProfilingInfo<CL_PROFILING_COMMAND_END>();
  return static_cast<double>(end - start) * 1e-9;
}

inline cl_float4 float4(const atmosphere::Rgb& v) {
  return {{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]), 0.0f}};
}

// A scatterer's scattering coefficient at density 1 (1/m per channel), 0 for an omitted one.
inline atmosphere::Rgb scattering_or_zero(const atmosphere::ScatteringComponent& c) {
  return c.present ? c.scattering_per_m : atmosphere::Rgb{0, 0, 0};
}

// Work-groups of up to 64 items along the first dimension (measured on PoCL: 10 % faster than
// the runtime's choice for the scattering kernel, whose vectoriser then runs one view ray's
// shared nodes in lock-step): the largest power of two <= 64 that divides `count` and that the
// kernel allows on the device.
inline cl::NDRange local_range_1d(const cl::Kernel& k, const cl::Device& d, std::size_t count) {
  std::size_t local = 64;
  const std::size_t kernel_max = k.getWorkGroupInfo<CL_KERNEL_WORK_GROUP_SIZE>(d);
  while (local > 1 && (count % local != 0 || local > kernel_max)) local /= 2;
  return cl::NDRange(local);
}

// Mirrors of the kernel-argument structs of generator/kernels/bake.cl (OpenCL C layout: a
// float4 is 16-byte aligned, as cl_float4 is), checked member by member.
struct Shell {  // skylut_shell
  cl_float4 rayleigh_extinction_per_m;  // beta_e at density 1, per channel (.w = 0)
  cl_float4 mie_extinction_per_m;
  cl_float bottom_radius_m, thickness_m;
  cl_float rayleigh_inverse_scale_height_per_m, mie_inverse_scale_height_per_m;  // 0: constant
  cl_float4 absorption_extinction_per_m;  // the absorbing layer (ozone), .w = 0
  cl_float absorption_inverse_scale_height_per_m, absorption_tent_center_m,
      absorption_tent_inverse_half_width_per_m;  // skylut_profile_density's arguments
  cl_int has_absorption;
};
static_assert(sizeof(Shell) == 80 && alignof(Shell) == 16);
static_assert(offsetof(Shell, absorption_extinction_per_m) == 48 &&
              offsetof(Shell, absorption_inverse_scale_height_per_m) == 64 &&
              offsetof(Shell, absorption_tent_center_m) == 68 &&
              offsetof(Shell, absorption_tent_inverse_half_width_per_m) == 72 &&
              offsetof(Shell, has_absorption) == 76);
static_assert(offsetof(Shell, rayleigh_extinction_per_m) == 0 && offsetof(Shell, mie_extinction_per_m) == 16 &&
              offsetof(Shell, bottom_radius_m) == 32 && offsetof(Shell, thickness_m) == 36 &&
              offsetof(Shell, rayleigh_inverse_scale_height_per_m) == 40 &&
              offsetof(Shell, mie_inverse_scale_height_per_m) == 44);

struct ViewRay {  // skylut_view_ray: one texel's (or row's) ray, from the double geometry
  cl_float altitude_m, mu, length_m, unused;
};
static_assert(sizeof(ViewRay) == 16 && offsetof(ViewRay, altitude_m) == 0 && offsetof(ViewRay, mu) == 4 &&
              offsetof(ViewRay, length_m) == 8 && offsetof(ViewRay, unused) == 12);

struct ScatteringLaunch {  // skylut_scattering_launch
  cl_int size_mu, size_mu_s, size_nu, r_first;
  cl_int transmittance_size_mu, transmittance_size_r;
  cl_int segments, max_nodes, components;  // components: bit 0 Rayleigh, bit 1 Mie
};
static_assert(sizeof(ScatteringLaunch) == 36 && offsetof(ScatteringLaunch, size_mu) == 0 &&
              offsetof(ScatteringLaunch, size_mu_s) == 4 && offsetof(ScatteringLaunch, size_nu) == 8 &&
              offsetof(ScatteringLaunch, r_first) == 12 && offsetof(ScatteringLaunch, transmittance_size_mu) == 16 &&
              offsetof(ScatteringLaunch, transmittance_size_r) == 20 && offsetof(ScatteringLaunch, segments) == 24 &&
              offsetof(ScatteringLaunch, max_nodes) == 28 && offsetof(ScatteringLaunch, components) == 32);

struct RayNode {  // skylut_ray_node: written and read by the kernels only; sizes the buffer
  cl_float t_m, radius_m, altitude_m, weight_m;
  cl_float rayleigh_density, mie_density, rayleigh_column_m, mie_column_m, absorption_column_m;
};
static_assert(sizeof(RayNode) == 36 && offsetof(RayNode, weight_m) == 12 && offsetof(RayNode, mie_column_m) == 28 &&
              offsetof(RayNode, absorption_column_m) == 32);

inline std::vector<ViewRay> view_rays(const std::vector<lut_formats::ViewTexel>& texels) {
  std::vector<ViewRay> out;
  out.reserve(texels.size());
  for (const auto& t : texels)
    out.push_back({static_cast<cl_float>(t.altitude_m), static_cast<cl_float>(t.mu),
                   static_cast<cl_float>(t.length_m), 0.0f});
  return out;
}


}  // namespace skylut::generator::detail
