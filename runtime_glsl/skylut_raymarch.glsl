// Brute force: the ray-marched single-scattering integral (Nishita et al. 1993, the sum of
// Rayleigh and Mie in-scattering along the view ray, each sample lit through the optical depth
// to the sun), in float32, with the planet's shadow, for engines that want no tables or a
// ground truth to compare with. view_steps midpoint samples along the view ray; at each,
// light_steps midpoint samples along the ray to the sun; 16 x 8 is the usual cheap setting.
// Uses the atmosphere coefficients of SkylutParams, no textures. Error and cost against the
// tables: docs/benchmarks.md.
//
// Valid steps on Mesa's lavapipe/llvmpipe: view_steps x (light_steps + 2) + 1 <= 65535 (e.g.
// 512 x 125, 256 x 253). Those drivers give each invocation one loop counter of 65535 passes
// for all its loops (LP_MAX_TGSI_LOOP_ITERATIONS) and silently stop every loop once it is
// spent; these loops run at most that many passes (a loop of n iterations runs n + 1), and
// beyond it the far end of the view ray is lost: radiance wrong (mostly too low), transmittance
// too high.
// Other drivers have no such counter (a watchdog may still end a long dispatch).
// Part of skylut.glsl: include that file, not this one.
#ifndef SKYLUT_RAYMARCH_GLSL
#define SKYLUT_RAYMARCH_GLSL

// Extinction coefficient (1/m, per channel) at an altitude, and the two scatterers' densities;
// the absorbing layer (ozone) only attenuates.
vec3 skylut_extinction_per_m(SkylutParams p, float altitude_m, out float rayleigh_density,
                             out float mie_density)
{
    rayleigh_density = p.has_rayleigh * skylut_density(p.rayleigh_inverse_scale_height_per_m, altitude_m);
    mie_density = p.has_mie * skylut_density(p.mie_inverse_scale_height_per_m, altitude_m);
    float absorption_density = p.has_absorption
        * skylut_profile_density(p.absorption_inverse_scale_height_per_m, p.absorption_tent_center_m,
                                 p.absorption_tent_inverse_half_width_per_m, altitude_m);
    return rayleigh_density * p.rayleigh_extinction_per_m + mie_density * p.mie_extinction_per_m
           + absorption_density * p.absorption_extinction_per_m;
}

// Optical depth from altitude h towards zenith cosine mu to the top, light_steps midpoints;
// the caller has checked that the ray does not hit the ground.
vec3 skylut_raymarch_optical_depth(SkylutParams p, float altitude_m, float mu, int light_steps)
{
    float R = p.bottom_radius_m;
    float dt = skylut_distance_to_top(R, p.thickness_m, altitude_m, mu) / float(light_steps);
    vec3 tau = vec3(0.0);
    float rho_r;
    float rho_m;
    for (int j = 0; j < light_steps; ++j) {
        float h_j = skylut_altitude_along_ray(R, altitude_m, mu, (float(j) + 0.5) * dt);
        tau += skylut_extinction_per_m(p, h_j, rho_r, rho_m) * dt;
    }
    return tau;
}

// Radiance scattered into the view ray between the camera and distance_m along it (pass a
// huge distance, e.g. 1e30, for the whole sky ray), with the transmittance of that segment.
// Same conventions as skylut_radiance_to_point.
vec3 skylut_raymarch_radiance(SkylutParams p, float altitude_m, float mu, float mu_s, float nu,
                              float distance_m, int view_steps, int light_steps, out vec3 transmittance)
{
    transmittance = vec3(1.0);
    float entry_m;
    if (!skylut_enter_atmosphere(p, altitude_m, mu, mu_s, nu, entry_m)) return vec3(0.0);
    float R = p.bottom_radius_m;
    bool ground = skylut_ray_hits_ground(R, altitude_m, mu);
    float t_end = min(skylut_ray_length_m(p, altitude_m, mu, ground), distance_m - entry_m);
    if (t_end <= 0.0) return vec3(0.0);
    float dt = t_end / float(view_steps);
    float r = R + altitude_m;
    vec3 tau_view = vec3(0.0);  // camera to the start of the current step
    vec3 sum_rayleigh = vec3(0.0);
    vec3 sum_mie = vec3(0.0);
    for (int i = 0; i < view_steps; ++i) {
        float t = (float(i) + 0.5) * dt;
        float h_i = skylut_altitude_along_ray(R, altitude_m, mu, t);
        float rho_r;
        float rho_m;
        vec3 sigma = skylut_extinction_per_m(p, h_i, rho_r, rho_m);
        vec3 tau_mid = tau_view + 0.5 * dt * sigma;
        float mu_s_i = skylut_zenith_cosine_along_ray(r, mu_s, nu, t, skylut_radius_along_ray(R, altitude_m, mu, t));
        if (!skylut_ray_hits_ground(R, h_i, mu_s_i)) {  // else in the planet's shadow
            vec3 light = exp(-(tau_mid + skylut_raymarch_optical_depth(p, h_i, mu_s_i, light_steps)));
            sum_rayleigh += rho_r * light * dt;
            sum_mie += rho_m * light * dt;
        }
        tau_view += sigma * dt;
    }
    transmittance = exp(-tau_view);
    return skylut_apply_phase(p, p.rayleigh_scattering_per_m * sum_rayleigh,
                              p.mie_scattering_per_m * sum_mie, nu);
}

vec3 skylut_raymarch_radiance(SkylutParams p, float altitude_m, vec3 up, vec3 view_dir, vec3 sun_dir,
                              float distance_m, int view_steps, int light_steps, out vec3 transmittance)
{
    return skylut_raymarch_radiance(p, altitude_m, dot(view_dir, up), dot(sun_dir, up),
                                    clamp(dot(view_dir, sun_dir), -1.0, 1.0), distance_m,
                                    view_steps, light_steps, transmittance);
}

#endif  // SKYLUT_RAYMARCH_GLSL
