// What an engine uploads to use the GLSL runtime (runtime_glsl/, docs/glsl_api.md): the
// textures in the layout the shaders sample and the values of the SkylutParams block. Built
// from a baked directory or from tables in memory; depends on OpenEXR only (no GPU code).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "skylut/atmosphere/atmosphere.hpp"
#include "skylut/lut_formats/lut_file.hpp"

namespace skylut::runtime_cpp {

// Mirror of `struct SkylutParams` in runtime_glsl/skylut_params.glsl, member for member. Every
// vec3 is followed by a float, so the C++ layout (plain floats, no padding) equals GLSL's
// std140 and std430 layouts: upload the bytes of this struct as the uniform block as they are.
struct SkylutParamsBlock {
  float solar_irradiance[3];            // E at the top of the atmosphere (radiance is E/sr)
  float bottom_radius_m;                // R, ground radius
  float rayleigh_scattering_per_m[3];   // beta_s at density 1 (ray-march only)
  float thickness_m;                    // H = top radius - R
  float rayleigh_extinction_per_m[3];   // beta_e at density 1 (ray-march only)
  float rayleigh_inverse_scale_height_per_m;  // 1/H_R, 0 for constant density; ray-march only
  float mie_scattering_per_m[3];        // ray-march only
  float mie_inverse_scale_height_per_m; // ray-march only
  float mie_extinction_per_m[3];        // ray-march only
  float mie_g;                          // asymmetry parameter of the Mie phase
  float mie_phase_model;                // 0 Cornette-Shanks, 1 Henyey-Greenstein
  float sun_angular_radius_rad;         // for skylut_sun_disc_radiance (engine's choice)
  float mu_s_min;                       // scattering table: cosine of the lowest sun it holds
  float transmittance_size_mu;          // transmittance texture width (texels, as float)
  float transmittance_size_r;           // transmittance texture height
  float scattering_size_r;              // scattering 3D texture depth
  float scattering_size_mu;             // scattering 3D texture height (even)
  float scattering_size_mu_s;           // texels per view-sun slice along the width
  float scattering_size_nu;             // slices along the width (width = size_nu * size_mu_s)
  float has_rayleigh;                   // 1 if the atmosphere has a Rayleigh component, else 0
  float has_mie;                        // 1 if the atmosphere has a Mie component, else 0
  float scattering_has_rayleigh;        // 1 if the scattering table holds Rayleigh, else 0
  // The scattering table's domain (docs/lut_format.md "Domain"): lookups are clamped to it.
  float scattering_altitude_min_m;
  float scattering_altitude_max_m;
  float scattering_x_mu_s_lo;           // the sun axis's crop of the full axis
  float scattering_x_mu_s_hi;           // (scattering_sun_axis_bounds; 0 and 1: full)
  float scattering_has_mie;             // 1 if the scattering table holds Mie, else 0
  float scattering_rho_min_m;           // skylut_rho(R, scattering_altitude_min_m)
  float scattering_rho_max_m;           // skylut_rho(R, scattering_altitude_max_m)
  // The absorbing layer (ozone), in shared_math's skylut_profile_density form; ray-march only.
  float absorption_inverse_scale_height_per_m;
  // The sun disc in double, rounded once (skylut_sun_disc_radiance_through never calls cos/sin).
  float sun_cos_angular_radius;         // cos(sun_angular_radius_rad)
  float sun_disc_inverse_solid_angle_per_sr;  // 1 / (2 pi (1 - cos a)), 1/sr
  float absorption_tent_center_m;       // 0 unless the layer is a tent
  float absorption_tent_inverse_half_width_per_m;  // 1/w, 0 unless the layer is a tent
  float absorption_extinction_per_m[3]; // at density 1, 1/m
  float has_absorption;                 // 1 if the atmosphere has an absorbing layer, else 0
  // 1 if the scattering table holds the multiple component, stacked after the Rayleigh texels in
  // the scattering_rayleigh texture's depth (EngineTexture), else 0.
  float scattering_has_multiple;
  // The multiple component's sun axis, uniform in mu_s over [lo, hi] (docs/lut_format.md
  // "Multiple scattering"; multiple_sun_axis_bounds).
  float multiple_mu_s_lo;
  float multiple_mu_s_hi;
  float reserved_0;  // 0: the block's size stays a multiple of 16 bytes
};
static_assert(sizeof(SkylutParamsBlock) == 208, "must match runtime_glsl/skylut_params.glsl");
static_assert(offsetof(SkylutParamsBlock, absorption_extinction_per_m) == 176,
              "a vec3 starts a 16-byte slot (std140)");

// The Sun's mean angular radius seen from the Earth, 0.2666 deg (959.6 arcsec).
inline constexpr double kSunAngularRadiusRad = 4.6524e-3;

// One texture: RGBA 32-bit float texels (VK_FORMAT_R32G32B32A32_SFLOAT / GL_RGBA32F), linear
// filtering, clamp to edge on every axis, no mipmaps. `rgba` holds width * height * depth * 4
// floats, x fastest, then y, then z; row y = 0 is texture coordinate v = 0.5 / height (upload
// in order, no flip). Alpha is unused (0). With the multiple component, scattering_rayleigh is
// 2 size_r deep: slices 0 .. size_r - 1 hold the Rayleigh texels, size_r .. 2 size_r - 1 the
// multiple scattering's (docs/glsl_api.md "What the engine uploads"), so the runtime samples
// both from one texture.
struct EngineTexture {
  std::string name;        // "transmittance", "scattering_rayleigh", "scattering_mie"
  int dimensions = 2;      // 2 (sampler2D) or 3 (sampler3D)
  int width = 0, height = 0, depth = 1;
  std::vector<float> rgba;
  std::size_t bytes() const { return rgba.size() * sizeof(float); }
};

struct EngineTables {
  SkylutParamsBlock params{};
  std::optional<EngineTexture> transmittance;        // sampler2D, .rgb optical depth
  std::optional<EngineTexture> scattering_rayleigh;  // sampler3D, .rgb ln(S H / d); absent
  std::optional<EngineTexture> scattering_mie;       // if the profile left the component out
  // The runtime's compile-time switches that the tables allow (docs/glsl_api.md "Scene-profile
  // switches"): SKYLUT_NO_MIE / SKYLUT_NO_RAYLEIGH / SKYLUT_NO_MULTIPLE_SCATTERING (component not
  // baked), SKYLUT_FIXED_ALTITUDE, SKYLUT_FIXED_SUN (one-texel axes), SKYLUT_CAMERA_INSIDE (the
  // profile's camera never leaves the atmosphere). Define each before including skylut.glsl.
  std::vector<std::string> glsl_defines;
  std::string glsl_define_lines() const;  // "#define NAME\n" for each
};

// The sun axis's crop [x_lo, x_hi] of the full axis (docs/lut_format.md "Domain"), computed
// in float from the float-rounded bounds as every sampler must: skylut_sun_axis_lo / _hi.
std::array<float, 2> scattering_sun_axis_bounds(const lut_formats::TableMetadata& scattering);
// The multiple component's sun axis, [mu_s lo, mu_s hi] (TableMetadata::multiple_mu_s_range)
// rounded to float, as every sampler takes it.
std::array<float, 2> multiple_sun_axis_bounds(const lut_formats::TableMetadata& scattering);
// The altitude axis's bounds as horizon distances, rho(h_min) and rho(h_max), m, in float from
// the float-rounded altitudes (skylut_x_r_from_rho_bounds takes them).
std::array<float, 2> scattering_altitude_axis_bounds(const lut_formats::TableMetadata& scattering);

// The sun disc of angular radius a in double: cos a and the inverse of its solid angle
// 2 pi (1 - cos a) = 4 pi sin^2(a / 2) (a spherical cap), 1/sr.
struct SunDisc {
  double cos_angular_radius = 1.0;
  double inverse_solid_angle_per_sr = 0.0;
};
SunDisc sun_disc(double angular_radius_rad);

// Values of the parameter block for an atmosphere and the table sizes (0 for absent tables).
SkylutParamsBlock make_params_block(const atmosphere::Atmosphere& atmosphere, const lut_formats::TableMetadata* transmittance,
                                    const lut_formats::TableMetadata* scattering,
                                    double sun_angular_radius_rad = kSunAngularRadiusRad);

// From tables in memory (e.g. a bake that was not written to disk).
EngineTables make_engine_tables(const atmosphere::Atmosphere& atmosphere, const std::optional<lut_formats::Table>& transmittance,
                                const std::optional<lut_formats::Table>& scattering,
                                double sun_angular_radius_rad = kSunAngularRadiusRad);

// From a baked directory: validated like `skylut check` (load_directory), then converted.
EngineTables load_engine_tables(const std::filesystem::path& dir,
                                double sun_angular_radius_rad = kSunAngularRadiusRad);

}  // namespace skylut::runtime_cpp
