// Light on a surface: the sky's irradiance (the radiance arriving over the hemisphere around
// the normal, times the cosine to it) and direct sunlight, for lighting the ground and objects
// (docs/glsl_api.md "Sky irradiance"). Evaluate it once per frame or per probe, not per pixel:
// the default rule looks the sky up 512 times (16 x 32 nodes; 2-3 pieces per azimuth line on a
// surface that sees the horizon). Vectors in any frame: up is the local zenith at the surface
// (its position from the planet's centre, normalised), sun the unit direction to the sun,
// normal the surface's unit normal. Irradiance is in the unit of solar_irradiance (W/m^2
// with the presets); multiply by a luminous efficacy for illuminance.
// Part of skylut.glsl: include that file, not this one.
#ifndef SKYLUT_IRRADIANCE_GLSL
#define SKYLUT_IRRADIANCE_GLSL

// Direct sunlight on a surface with this normal: E T_sun max(normal . sun, 0), 0 in the
// planet's shadow (a point sun).
vec3 skylut_sun_irradiance_on(SkylutParams p, sampler2D transmittance_texture, float altitude_m, vec3 up,
                              vec3 sun, vec3 normal)
{
    return skylut_sun_irradiance(p, transmittance_texture, altitude_m, dot(up, sun)) * max(dot(normal, sun), 0.0);
}

// The sky's irradiance on the surface, without the sun's disc: sky radiance over the normal's
// hemisphere (hemisphere_quadrature.glsl's rule, each azimuth line cut where it crosses the
// camera's horizon); rays that hit the ground add its Lambertian reflection of direct sunlight
// (ground_albedo, the sun's transmittance at the point hit) times the view ray's transmittance.
// The ground's own sky light is not reflected (a second bounce). What
// CpuSampler::sky_irradiance computes.
vec3 skylut_sky_irradiance(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                           sampler3D mie_texture, float altitude_m, vec3 up, vec3 sun, vec3 normal,
                           vec3 ground_albedo)
{
    float R = p.bottom_radius_m;
    float h = max(altitude_m, 0.0);
    float mu_s = dot(up, sun);
    float mu_h = skylut_horizon_mu(R, h);
    // The frame: t1 the sun's direction in the surface's plane (else the zenith's, else any).
    vec3 t1 = sun - dot(sun, normal) * normal;
    if (dot(t1, t1) < 1e-8) t1 = up - dot(up, normal) * normal;
    if (dot(t1, t1) < 1e-8) t1 = abs(normal.x) < 0.9 ? vec3(1.0, 0.0, 0.0) - normal.x * normal
                                                     : vec3(0.0, 1.0, 0.0) - normal.y * normal;
    t1 = normalize(t1);
    vec3 t2 = cross(normal, t1);
    float a = dot(normal, up);
    float azimuths = float(SKYLUT_IRRADIANCE_AZIMUTH_NODES);
    float nodes = float(SKYLUT_IRRADIANCE_ZENITH_NODES);
    bool reflects = max(ground_albedo.r, max(ground_albedo.g, ground_albedo.b)) > 0.0;
    vec3 e = vec3(0.0);
    for (int j = 0; j < SKYLUT_IRRADIANCE_AZIMUTH_NODES; ++j) {
        float phi = skylut_irradiance_azimuth(float(j), azimuths);
        vec3 line = cos(phi) * t1 + sin(phi) * t2;
        float b = dot(line, up);
        float c_hi = skylut_horizon_crossing(a, b, mu_h, 0);
        float c_lo = skylut_horizon_crossing(a, b, mu_h, 1);
        float cut_1 = c_hi >= 0.0 ? acos(c_hi) : 1.5707963;
        float cut_2 = c_lo >= 0.0 && c_lo < c_hi ? acos(c_lo) : 1.5707963;
        for (int piece = 0; piece < 3; ++piece) {
            float lo = piece == 0 ? 0.0 : piece == 1 ? cut_1 : cut_2;
            float hi = piece == 0 ? cut_1 : piece == 1 ? cut_2 : 1.5707963;
            if (hi <= lo) continue;
            for (int k = 0; k < SKYLUT_IRRADIANCE_ZENITH_NODES; ++k) {
                float theta = lo + (hi - lo) * skylut_fejer_node(float(k), nodes);
                float c = cos(theta);
                float s = sin(theta);
                float w = (hi - lo) * skylut_fejer_weight(float(k), nodes) * c * s * 2.0 * SKYLUT_PI / azimuths;
                vec3 v = normalize(c * normal + s * line);
                float mu = dot(v, up);
                float nu = dot(v, sun);
                vec3 transmittance;
                vec3 l = skylut_sky_radiance(p, transmittance_texture, rayleigh_texture, mie_texture, h, mu, mu_s,
                                             nu, transmittance);
                if (reflects && skylut_view_hits_ground(p, h, mu)) {
                    // The point hit: its sun cosine (r mu_s + d nu) / R.
                    float d = skylut_distance_to_ground(R, h, mu);
                    float mu_s_ground = clamp(((R + h) * mu_s + d * nu) / R, -1.0, 1.0);
                    l += transmittance * ground_albedo / SKYLUT_PI
                         * skylut_sun_irradiance(p, transmittance_texture, 0.0, mu_s_ground) * max(mu_s_ground, 0.0);
                }
                e += w * l;
            }
        }
    }
    return e;
}

// Sun and sky together: the irradiance that lights a Lambertian surface of albedo A as
// A / pi * skylut_surface_irradiance (its radiance, before the view ray's transmittance and
// aerial perspective).
vec3 skylut_surface_irradiance(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                               sampler3D mie_texture, float altitude_m, vec3 up, vec3 sun, vec3 normal,
                               vec3 ground_albedo)
{
    return skylut_sun_irradiance_on(p, transmittance_texture, altitude_m, up, sun, normal)
           + skylut_sky_irradiance(p, transmittance_texture, rayleigh_texture, mie_texture, altitude_m, up, sun,
                                   normal, ground_albedo);
}

#endif  // SKYLUT_IRRADIANCE_GLSL
