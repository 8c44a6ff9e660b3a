// The public sky functions (docs/glsl_api.md): sky radiance, aerial perspective,
// transmittance, sunlight and the sun disc, for a camera anywhere (ground, air, space).
// Inputs are the camera altitude above the ground (carried separately from the planet
// radius: a float radius of 6.4e6 m resolves altitude to ~0.5 m only) and the
// cosines of the view and sun directions with the local zenith and with each other; the
// overloads taking vectors compute those cosines from unit vectors.
// Radiance is per steradian in the unit of the solar irradiance E (SkylutParams).
// Part of skylut.glsl: include that file, not this one.
#ifndef SKYLUT_SKY_GLSL
#define SKYLUT_SKY_GLSL

// Mie phase of the atmosphere (Cornette-Shanks or Henyey-Greenstein, as baked).
float skylut_mie_phase(SkylutParams p, float nu)
{
    return p.mie_phase_model > 0.5 ? skylut_henyey_greenstein_phase(p.mie_g, nu)
                                   : skylut_cornette_shanks_phase(p.mie_g, nu);
}

// A view ray in the table's domain (docs/lut_format.md "Cameras outside the table's
// domain"): a camera below the ground is put on it; one above the top is moved along its
// ray to the top sphere, `entry_m` being the distance moved. Returns false if the ray
// misses the atmosphere (it then sees nothing: radiance 0, transmittance 1).
bool skylut_enter_atmosphere(SkylutParams p, inout float altitude_m, inout float mu,
                             inout float mu_s, float nu, out float entry_m)
{
    entry_m = 0.0;
#ifdef SKYLUT_CAMERA_INSIDE
    // The scene profile's camera never leaves the atmosphere: no view-from-space path.
    altitude_m = skylut_entry_altitude(p.thickness_m, altitude_m);
    return true;
#else
    altitude_m = max(altitude_m, 0.0);
    if (altitude_m <= p.thickness_m) return true;
    float R = p.bottom_radius_m;
    float H = p.thickness_m;
    float t_in = skylut_entry_distance(R, H, altitude_m, mu);
    if (t_in < 0.0) return false;
    mu_s = skylut_entry_mu_s(R, altitude_m, mu, mu_s, nu, t_in);
    mu = skylut_entry_mu(R, altitude_m, mu, t_in);
    altitude_m = skylut_entry_altitude(H, altitude_m);
    entry_m = t_in;
    return true;
#endif
}

// Radiance of phase-weighted scattering (S_rayleigh, S_mie from skylut_scattering).
vec3 skylut_apply_phase(SkylutParams p, vec3 rayleigh, vec3 mie, float nu)
{
    return p.solar_irradiance * (skylut_rayleigh_phase(nu) * rayleigh + skylut_mie_phase(p, nu) * mie);
}

// The point at distance t_m along the view ray from a camera inside the atmosphere: its
// altitude, the ray's zenith cosine there and the sun's (Bruneton 2017, eqs. for r_d, mu_d).
void skylut_point_on_ray(SkylutParams p, float altitude_m, float mu, float mu_s, float nu, float t_m,
                         out float point_altitude_m, out float point_mu, out float point_mu_s)
{
    float R = p.bottom_radius_m;
    float r = R + altitude_m;
    float r_t = skylut_radius_along_ray(R, altitude_m, mu, t_m);
    point_altitude_m = skylut_altitude_along_ray(R, altitude_m, mu, t_m);
    point_mu = skylut_zenith_cosine_along_ray(r, mu, 1.0, t_m, r_t);
    point_mu_s = skylut_zenith_cosine_along_ray(r, mu_s, nu, t_m, r_t);
}

// Distance from a camera inside the atmosphere to the point distance_m along its ray,
// clamped to the ray's end (the ground or the top); the ray's ground flag, decided here once.
float skylut_clamp_to_ray(SkylutParams p, float altitude_m, float mu, float distance_m, out bool hits_ground)
{
    hits_ground = skylut_ray_hits_ground(p.bottom_radius_m, altitude_m, mu);
    return min(distance_m, skylut_ray_length_m(p, altitude_m, mu, hits_ground));
}

// Transmittance between the camera and a point on its view ray: exp(-(tau(camera) -
// tau(point))) with both optical depths looked up in the half of the camera's ray
// (docs/lut_format.md).
vec3 skylut_segment_transmittance(SkylutParams p, sampler2D transmittance_texture, float altitude_m,
                                  float mu, float point_altitude_m, float point_mu, bool hits_ground)
{
    vec3 tau = skylut_optical_depth(p, transmittance_texture, altitude_m, mu, hits_ground)
               - skylut_optical_depth(p, transmittance_texture, point_altitude_m, point_mu, hits_ground);
    return exp(-max(tau, vec3(0.0)));
}

// The twilight march (docs/lut_format.md "A sampler, step by step"): single scattering (no
// phase) integrated over the lit part of the view ray of length d, 16 Gauss-Legendre nodes per
// lit interval (skylut_math/lit_march.glsl), both transmittances from the transmittance table,
// for the components the scattering table holds: where the tables cannot resolve the planet's
// shadow (skylut_lit_march_weight > 0). S = integral of beta_s rho(h_t) T(camera, t) T_sun(t) dt
// (Nishita et al. 1993). `parts`: how many of the ray's two lit intervals (before and after
// the shadow) to march, 2 for all, 0 for none (a zero-trip loop, skylut_view_ray_scattering).
void skylut_lit_march_parts(SkylutParams p, sampler2D transmittance_texture, float altitude_m, float mu,
                            float mu_s, float nu, float length_m, bool hits_ground, int parts,
                            out vec3 rayleigh, out vec3 mie)
{
    float R = p.bottom_radius_m;
    float with_rayleigh = p.has_rayleigh * p.scattering_has_rayleigh;
    float with_mie = p.has_mie * p.scattering_has_mie;
    vec3 sum_r = vec3(0.0);
    vec3 sum_m = vec3(0.0);
    // Zero trips for parts == 0, one otherwise: the setup too is skipped where nothing marches.
    for (int run = 0; run < min(parts, 1); ++run) {
        // Bilinear lookups (one fetch each): the march's 64 lookups stay cheap, and its
        // transmittances cancel the same filter's error between the camera and each node.
        vec3 tau_camera = skylut_optical_depth_bilinear(p, transmittance_texture, altitude_m, mu, hits_ground);
        float lo = skylut_shadow_bound(R, altitude_m, mu, mu_s, nu, false);
        float hi = skylut_shadow_bound(R, altitude_m, mu, mu_s, nu, true);
        for (int k = 0; k < parts; ++k) {
            float a = skylut_lit_start(lo, hi, length_m, k);
            float b = skylut_lit_end(lo, hi, length_m, k);
            if (!(b > a)) continue;
            for (int sub = 0; sub < SKYLUT_LIT_MARCH_SUBINTERVALS; ++sub) {
                for (int i = 0; i < 8; ++i) {
                    float t = skylut_lit_node_distance(a, b, float(sub), i);
                    float w = skylut_lit_node_weight_m(a, b, i);
                    float h_t;
                    float mu_t;
                    float mu_s_t;
                    skylut_point_on_ray(p, altitude_m, mu, mu_s, nu, t, h_t, mu_t, mu_s_t);
                    h_t = clamp(h_t, 0.0, p.thickness_m);
                    if (skylut_ray_hits_ground(R, h_t, mu_s_t)) continue;  // a node on the shadow's edge
                    vec3 tau_t = skylut_optical_depth_bilinear(p, transmittance_texture, h_t, mu_t, hits_ground);
                    vec3 tau_sun = skylut_optical_depth_bilinear(p, transmittance_texture, h_t, mu_s_t, false);
                    vec3 light = w * exp(-max(tau_camera - tau_t, vec3(0.0)) - tau_sun);
                    sum_r += with_rayleigh * skylut_density(p.rayleigh_inverse_scale_height_per_m, h_t) * light;
                    sum_m += with_mie * skylut_density(p.mie_inverse_scale_height_per_m, h_t) * light;
                }
            }
        }
    }
    rayleigh = p.rayleigh_scattering_per_m * sum_r;
    mie = p.mie_scattering_per_m * sum_m;
}

// The twilight march over the whole lit part of the ray (both intervals).
void skylut_lit_march_scattering(SkylutParams p, sampler2D transmittance_texture, float altitude_m, float mu,
                                 float mu_s, float nu, float length_m, bool hits_ground,
                                 out vec3 rayleigh, out vec3 mie)
{
    skylut_lit_march_parts(p, transmittance_texture, altitude_m, mu, mu_s, nu, length_m, hits_ground, 2, rayleigh, mie);
}

// Single scattering along the whole view ray from the tables alone (no phase):
// the table at the camera, or, for a camera in the planet's shadow, at the shadow's exit x
// times the transmittance to x: S(camera -> end) = T(camera, x) S(x -> end), since nothing
// before x is lit (skylut_scattering_start; docs/lut_format.md "A sampler, step by step").
void skylut_table_view_ray_scattering(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                                sampler3D mie_texture, float altitude_m, float mu, float mu_s, float nu,
                                bool hits_ground, out vec3 rayleigh, out vec3 mie)
{
    float R = p.bottom_radius_m;
    float d = skylut_ray_length_m(p, altitude_m, mu, hits_ground);
    float t0 = skylut_scattering_start(R, altitude_m, mu, mu_s, nu, d);
    if (!(t0 > 0.0)) {
        skylut_scattering(p, rayleigh_texture, mie_texture, altitude_m, mu, mu_s, nu, hits_ground, rayleigh, mie);
        return;
    }
    rayleigh = vec3(0.0);
    mie = vec3(0.0);
    if (t0 >= d) return;  // the whole ray is in the shadow
    float h_x;
    float mu_x;
    float mu_s_x;
    skylut_point_on_ray(p, altitude_m, mu, mu_s, nu, t0, h_x, mu_x, mu_s_x);
    h_x = clamp(h_x, 0.0, p.thickness_m);
    skylut_scattering(p, rayleigh_texture, mie_texture, h_x, mu_x, mu_s_x, nu, hits_ground, rayleigh, mie);
    vec3 t = skylut_segment_transmittance(p, transmittance_texture, altitude_m, mu, h_x, mu_x, hits_ground);
    rayleigh *= t;
    mie *= t;
}

// Single scattering along the whole view ray from a camera inside the atmosphere (no phase):
// the tables (skylut_table_view_ray_scattering) or, where they cannot resolve the planet's
// shadow, the twilight march, blended at the band's edge (skylut_lit_march_weight; docs/
// lut_format.md "A sampler, step by step"). SKYLUT_NO_TWILIGHT_MARCH compiles the march out.
void skylut_view_ray_scattering(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                                sampler3D mie_texture, float altitude_m, float mu, float mu_s, float nu,
                                bool hits_ground, out vec3 rayleigh, out vec3 mie)
{
#ifndef SKYLUT_NO_TWILIGHT_MARCH
    float d = skylut_ray_length_m(p, altitude_m, mu, hits_ground);
    float w = skylut_lit_march_needless(p.bottom_radius_m, p.thickness_m, mu_s)
                  ? 0.0
                  : skylut_lit_march_weight(p.bottom_radius_m, altitude_m, mu, mu_s, nu, d, hits_ground);
    // The march's loop runs zero times where it is not needed (w == 0), rather than sitting in a
    // branch: a SIMD rasteriser (llvmpipe, SwiftShader) runs both sides of a divergent branch
    // under a mask, but leaves a loop as soon as no lane is in it.
    vec3 march_rayleigh;
    vec3 march_mie;
    skylut_lit_march_parts(p, transmittance_texture, altitude_m, mu, mu_s, nu, d, hits_ground, w > 0.0 ? 2 : 0,
                           march_rayleigh, march_mie);
    if (w >= 1.0) {
        rayleigh = march_rayleigh;
        mie = march_mie;
        return;
    }
    skylut_table_view_ray_scattering(p, transmittance_texture, rayleigh_texture, mie_texture, altitude_m, mu, mu_s,
                                     nu, hits_ground, rayleigh, mie);
    rayleigh = mix(rayleigh, march_rayleigh, w);
    mie = mix(mie, march_mie, w);
    return;
#endif
    skylut_table_view_ray_scattering(p, transmittance_texture, rayleigh_texture, mie_texture, altitude_m, mu, mu_s,
                                     nu, hits_ground, rayleigh, mie);
}

// Transmittance from the camera to the end of its view ray (the ground or space).
vec3 skylut_transmittance(SkylutParams p, sampler2D transmittance_texture, float altitude_m, float mu)
{
    float mu_s = 0.0;
    float entry_m;
    if (!skylut_enter_atmosphere(p, altitude_m, mu, mu_s, 0.0, entry_m)) return vec3(1.0);
    bool ground = skylut_ray_hits_ground(p.bottom_radius_m, altitude_m, mu);
    return exp(-skylut_optical_depth(p, transmittance_texture, altitude_m, mu, ground));
}

// Transmittance from the camera to the point at distance_m along its view ray (a point
// beyond the end of the ray is taken at the end).
vec3 skylut_transmittance_to_point(SkylutParams p, sampler2D transmittance_texture,
                                   float altitude_m, float mu, float distance_m)
{
    float mu_s = 0.0;
    float entry_m;
    if (!skylut_enter_atmosphere(p, altitude_m, mu, mu_s, 0.0, entry_m) || distance_m <= entry_m)
        return vec3(1.0);
    bool ground;
    float t = skylut_clamp_to_ray(p, altitude_m, mu, distance_m - entry_m, ground);
    float h_t;
    float mu_t;
    float mu_s_t;
    skylut_point_on_ray(p, altitude_m, mu, mu_s, 0.0, t, h_t, mu_t, mu_s_t);
    return skylut_segment_transmittance(p, transmittance_texture, altitude_m, mu, h_t, mu_t, ground);
}

// Transmittance of sunlight reaching a point at altitude_m with the sun at zenith cosine
// mu_s: 0 in the planet's shadow (the sun ray hits the ground; a point sun).
vec3 skylut_sun_transmittance(SkylutParams p, sampler2D transmittance_texture, float altitude_m, float mu_s)
{
    float nu = 1.0;
    float mu = mu_s;
    float entry_m;
    if (!skylut_enter_atmosphere(p, altitude_m, mu, mu_s, nu, entry_m)) return vec3(1.0);
    if (skylut_ray_hits_ground(p.bottom_radius_m, altitude_m, mu)) return vec3(0.0);
    return exp(-skylut_optical_depth(p, transmittance_texture, altitude_m, mu, false));
}

// Direct sunlight on a surface facing the sun at that point: E * transmittance (irradiance,
// unit of E). Multiply by max(dot(normal, sun), 0) for a surface.
vec3 skylut_sun_irradiance(SkylutParams p, sampler2D transmittance_texture, float altitude_m, float mu_s)
{
    return p.solar_irradiance * skylut_sun_transmittance(p, transmittance_texture, altitude_m, mu_s);
}

// Radiance of the sun disc along a view ray that does not hit the ground and has the given
// transmittance: E / solid angle * transmittance inside the disc of angular radius
// sun_angular_radius_rad, else 0; solid angle 2 pi (1 - cos a) (uniform disc, no limb
// darkening). cos a and 1 / solid angle come from the block, computed in double on the CPU:
// a float cos within GLSL's allowed 2^-11 would widen the Sun's disc several times.
// For the ray-march, which has no transmittance table.
vec3 skylut_sun_disc_radiance_through(SkylutParams p, float nu, vec3 view_transmittance)
{
    if (nu < p.sun_cos_angular_radius) return vec3(0.0);
    return p.solar_irradiance * p.sun_disc_inverse_solid_angle_per_sr * view_transmittance;
}

// Whether the view ray from a camera anywhere (below the ground: on it) hits the ground.
bool skylut_view_hits_ground(SkylutParams p, float altitude_m, float mu)
{
    float mu_s = 0.0;
    float entry_m;
    return skylut_enter_atmosphere(p, altitude_m, mu, mu_s, 0.0, entry_m)
           && skylut_ray_hits_ground(p.bottom_radius_m, altitude_m, mu);
}

// Radiance of the sun disc seen along the view ray: 0 outside the disc or if the ray hits
// the ground, else the disc's radiance times the view ray's transmittance.
vec3 skylut_sun_disc_radiance(SkylutParams p, sampler2D transmittance_texture, float altitude_m,
                              float mu, float nu)
{
    if (skylut_view_hits_ground(p, altitude_m, mu)) return vec3(0.0);
    return skylut_sun_disc_radiance_through(p, nu, skylut_transmittance(p, transmittance_texture, altitude_m, mu));
}

// Sky radiance along the view ray, from the camera to the ground or to space, with the
// transmittance of the same ray (docs/lut_format.md "A sampler, step by step").
vec3 skylut_sky_radiance(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                         sampler3D mie_texture, float altitude_m, float mu, float mu_s, float nu,
                         out vec3 transmittance)
{
    transmittance = vec3(1.0);
    float entry_m;
    if (!skylut_enter_atmosphere(p, altitude_m, mu, mu_s, nu, entry_m)) return vec3(0.0);
    bool ground = skylut_ray_hits_ground(p.bottom_radius_m, altitude_m, mu);
    transmittance = exp(-skylut_optical_depth(p, transmittance_texture, altitude_m, mu, ground));
    vec3 rayleigh;
    vec3 mie;
    skylut_view_ray_scattering(p, transmittance_texture, rayleigh_texture, mie_texture, altitude_m, mu,
                               mu_s, nu, ground, rayleigh, mie);
    return skylut_apply_phase(p, rayleigh, mie, nu)
           + p.solar_irradiance * skylut_multiple_scattering(p, rayleigh_texture, altitude_m, mu, mu_s, nu, ground);
}

// Aerial perspective: radiance scattered into the view ray between the camera and the point
// at distance_m along it, and the transmittance between them. Single scattering is additive
// along a ray: S(camera -> end) = S(camera -> point) + T(camera, point) S(point -> end), both
// looked up in the half of the camera's ray (Bruneton 2017, GetSkyRadianceToPoint).
vec3 skylut_radiance_to_point(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                              sampler3D mie_texture, float altitude_m, float mu, float mu_s, float nu,
                              float distance_m, out vec3 transmittance)
{
    transmittance = vec3(1.0);
    float entry_m;
    if (!skylut_enter_atmosphere(p, altitude_m, mu, mu_s, nu, entry_m) || distance_m <= entry_m)
        return vec3(0.0);
    bool ground;
    float t = skylut_clamp_to_ray(p, altitude_m, mu, distance_m - entry_m, ground);
    float h_t;
    float mu_t;
    float mu_s_t;
    skylut_point_on_ray(p, altitude_m, mu, mu_s, nu, t, h_t, mu_t, mu_s_t);
    transmittance = skylut_segment_transmittance(p, transmittance_texture, altitude_m, mu, h_t, mu_t, ground);
    vec3 rayleigh;
    vec3 mie;
    vec3 rayleigh_t;
    vec3 mie_t;
    skylut_view_ray_scattering(p, transmittance_texture, rayleigh_texture, mie_texture, altitude_m, mu,
                               mu_s, nu, ground, rayleigh, mie);
    skylut_view_ray_scattering(p, transmittance_texture, rayleigh_texture, mie_texture, h_t, mu_t,
                               mu_s_t, nu, ground, rayleigh_t, mie_t);
    // Multiple scattering is additive along the ray the same way.
    vec3 multiple = skylut_multiple_scattering(p, rayleigh_texture, altitude_m, mu, mu_s, nu, ground)
                    - transmittance * skylut_multiple_scattering(p, rayleigh_texture, h_t, mu_t, mu_s_t, nu, ground);
    return skylut_apply_phase(p, max(rayleigh - transmittance * rayleigh_t, vec3(0.0)),
                              max(mie - transmittance * mie_t, vec3(0.0)), nu)
           + p.solar_irradiance * max(multiple, vec3(0.0));
}

// --- the same with direction vectors ------------------------------------------------------
// up: unit local zenith at the camera (normalize(camera - planet centre)); view_dir, sun_dir:
// unit vectors in the same frame (sun_dir points towards the sun).

vec3 skylut_sky_radiance(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                         sampler3D mie_texture, float altitude_m, vec3 up, vec3 view_dir,
                         vec3 sun_dir, out vec3 transmittance)
{
    return skylut_sky_radiance(p, transmittance_texture, rayleigh_texture, mie_texture, altitude_m,
                               dot(view_dir, up), dot(sun_dir, up),
                               clamp(dot(view_dir, sun_dir), -1.0, 1.0), transmittance);
}

vec3 skylut_radiance_to_point(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                              sampler3D mie_texture, float altitude_m, vec3 up, vec3 view_dir,
                              vec3 sun_dir, float distance_m, out vec3 transmittance)
{
    return skylut_radiance_to_point(p, transmittance_texture, rayleigh_texture, mie_texture, altitude_m,
                                    dot(view_dir, up), dot(sun_dir, up),
                                    clamp(dot(view_dir, sun_dir), -1.0, 1.0), distance_m, transmittance);
}

vec3 skylut_sun_disc_radiance(SkylutParams p, sampler2D transmittance_texture, float altitude_m,
                              vec3 up, vec3 view_dir, vec3 sun_dir)
{
    return skylut_sun_disc_radiance(p, transmittance_texture, altitude_m, dot(view_dir, up),
                                    clamp(dot(view_dir, sun_dir), -1.0, 1.0));
}

#endif  // SKYLUT_SKY_GLSL
