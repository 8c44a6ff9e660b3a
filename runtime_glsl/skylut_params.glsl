// The parameter block: everything the runtime needs to know about the atmosphere and the
// tables, filled by the engine from the baked files' metadata (lut_formats'
// SkylutParamsBlock is the same struct in C++: upload its 208 bytes as they are). No table
// size or atmosphere constant is written in shader text.
// Layout: each vec3 is followed by a float, so std140, std430 and scalar layouts coincide
// and equal the C++ struct. Declare it, for example, as
//     layout(std140, binding = 0) uniform SkylutBlock { SkylutParams skylut_params; };
// Part of skylut.glsl: include that file, not this one.
#ifndef SKYLUT_PARAMS_GLSL
#define SKYLUT_PARAMS_GLSL

struct SkylutParams {
    vec3  solar_irradiance;                     // E at the top of the atmosphere; radiance is E/sr
    float bottom_radius_m;                      // R, ground radius
    vec3  rayleigh_scattering_per_m;            // beta_s at density 1 (ray-march only)
    float thickness_m;                          // H = top radius - R
    vec3  rayleigh_extinction_per_m;            // beta_e at density 1 (ray-march only)
    float rayleigh_inverse_scale_height_per_m;  // 1/H_R; 0: constant density (ray-march only)
    vec3  mie_scattering_per_m;                 // (ray-march only)
    float mie_inverse_scale_height_per_m;       // (ray-march only)
    vec3  mie_extinction_per_m;                 // (ray-march only)
    float mie_g;                                // Mie asymmetry parameter
    float mie_phase_model;                      // 0 Cornette-Shanks, 1 Henyey-Greenstein
    float sun_angular_radius_rad;               // sun disc, for skylut_sun_disc_radiance
    float mu_s_min;                             // cosine of the lowest sun the table holds
    float transmittance_size_mu;                // transmittance texture width, texels
    float transmittance_size_r;                 // transmittance texture height
    float scattering_size_r;                    // scattering 3D texture depth
    float scattering_size_mu;                   // scattering 3D texture height (even)
    float scattering_size_mu_s;                 // texels per view-sun slice
    float scattering_size_nu;                   // view-sun slices; width = size_nu * size_mu_s
    float has_rayleigh;                         // 1 or 0: the atmosphere has the component
    float has_mie;                              // 1 or 0 (ray-march only)
    float scattering_has_rayleigh;              // 1 or 0: the scattering table holds it
    // The scattering table's domain (docs/lut_format.md "Domain"; a scene profile's ranges):
    // lookups outside it are clamped to it.
    float scattering_altitude_min_m;
    float scattering_altitude_max_m;
    float scattering_x_mu_s_lo;                 // the sun axis's crop of the full axis
    float scattering_x_mu_s_hi;                 // (skylut_sun_axis_lo / _hi; 0 and 1: full)
    float scattering_has_mie;                   // 1 or 0: the scattering table holds it
    float scattering_rho_min_m;                 // skylut_rho(R, scattering_altitude_min_m)
    float scattering_rho_max_m;                 // skylut_rho(R, scattering_altitude_max_m)
    float absorption_inverse_scale_height_per_m;  // the absorbing layer's profile (ozone), in
                                                // skylut_profile_density's form (ray-march only)
    // The sun disc, computed in double on the CPU so that the disc does not depend on the
    // GPU's cos/sin (GLSL ES 3.00 allows an absolute error of 2^-11 in cos, which is 45 times
    // 1 - cos(a) for the Sun seen from the Earth).
    float sun_cos_angular_radius;               // cos(sun_angular_radius_rad)
    float sun_disc_inverse_solid_angle_per_sr;  // 1 / (2 pi (1 - cos a)), 1/sr
    float absorption_tent_center_m;             // tent centre, m; 0 unless a tent (ray-march only)
    float absorption_tent_inverse_half_width_per_m;  // 1/w; 0 unless a tent (ray-march only)
    vec3  absorption_extinction_per_m;          // its extinction at density 1 (ray-march only)
    float has_absorption;                       // 1 or 0: the atmosphere has the layer
    float scattering_has_multiple;              // 1 or 0: the scattering table holds multiple
                                                // scattering, in the Rayleigh texture's depth
                                                // after its size_r Rayleigh slices
    float multiple_mu_s_lo;                     // the multiple component's sun axis: uniform
    float multiple_mu_s_hi;                     // in mu_s over [lo, hi]
    float reserved_0;                           // 0 (the block stays a multiple of 16 bytes;
                                                // 208 bytes)
};

#endif  // SKYLUT_PARAMS_GLSL
