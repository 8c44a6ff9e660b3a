// Evaluates the GLSL runtime (skylut_glsl450.glsl, prepended at run time with #version 450 and
// the method's defines) for a list of view rays: the shader behind `skylut render` and the
// lavapipe validation. One invocation per query.
//   default                  the tables, hardware filtering
//   SKYLUT_MANUAL_FILTERING  the tables, texelFetch + mix
//   SKYLUT_QUERY_RAYMARCH    the ray-march, job.y view steps x job.z light steps
//   SKYLUT_QUERY_SKYVIEW     the sky-view texture (skyview_build.comp) of the queries' one camera
//                            altitude and sun; sky rays only
//   SKYLUT_QUERY_IRRADIANCE  skylut_sky_irradiance and skylut_sun_irradiance_on: a query is
//                            (altitude_m, normal . up, mu_s, normal . sun), (ground albedo, slot);
//                            results (sun irradiance, 0), (sky irradiance, 0), 0, 0; slot >= 0:
//                            skylut_sky_irradiance_node of that slot instead of the whole sum
//   SKYLUT_QUERY_AERIAL      the aerial-perspective volume (aerial_build.comp) of the queries' one
//                            camera altitude and sun; points at a distance only
layout(local_size_x = 64) in;

layout(std140, binding = 0) uniform SkylutBlock { SkylutParams skylut_params; };
layout(binding = 1) uniform sampler2D transmittance_texture;
layout(binding = 2) uniform sampler3D rayleigh_texture;
layout(binding = 3) uniform sampler3D mie_texture;
// x: query count; y, z: ray-march view and light steps; w: flags (1: add the sun disc,
// 2: write the radiance only).
layout(std140, binding = 4) uniform SkylutJob { ivec4 job; };
// Two vec4 per query: (altitude_m, mu, mu_s, nu), (distance_m, -, -, -); distance >= 1e29:
// the whole view ray (sky), else aerial perspective to that point.
layout(std430, binding = 5) readonly buffer SkylutQueries { vec4 queries[]; };
// Four vec4 per query: (transmittance, hits_ground), (radiance, 0), (rayleigh, 0), (mie, 0)
// with phase and irradiance applied (0 for the ray-march); one (radiance) with flag 2.
layout(std430, binding = 6) writeonly buffer SkylutResults { vec4 results[]; };
#ifdef SKYLUT_QUERY_SKYVIEW
layout(binding = 7) uniform sampler2D skyview_texture;
layout(std140, binding = 8) uniform SkylutSkyViewBlock { SkylutSkyView skylut_skyview; };
#endif
#ifdef SKYLUT_QUERY_AERIAL
layout(binding = 9) uniform sampler3D aerial_texture;
layout(std140, binding = 10) uniform SkylutAerialBlock { SkylutAerialVolume skylut_aerial; };
#endif

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= uint(job.x)) return;
    vec4 q = queries[2u * i];
    float h = q.x;
    float mu = q.y;
    float mu_s = q.z;
    float nu = q.w;
    float distance_m = queries[2u * i + 1u].x;
    vec3 transmittance;
    vec3 rayleigh = vec3(0.0);
    vec3 mie = vec3(0.0);
    vec3 radiance;
    bool ground = false;
#if defined(SKYLUT_QUERY_IRRADIANCE)
    // The local frame: up = z, the sun in the x-z plane, the normal from its two cosines (the
    // irradiance does not depend on the sign of its y).
    vec3 up = vec3(0.0, 0.0, 1.0);
    float sin_s = sqrt(max(1.0 - mu_s * mu_s, 0.0));
    vec3 sun = vec3(sin_s, 0.0, mu_s);
    float nx = sin_s > 1e-6 ? (nu - mu * mu_s) / sin_s : sqrt(max(1.0 - mu * mu, 0.0));
    vec3 normal = normalize(vec3(nx, sqrt(max(1.0 - nx * nx - mu * mu, 0.0)), mu));
    transmittance = skylut_sun_irradiance_on(skylut_params, transmittance_texture, h, up, sun, normal);
    int slot = int(queries[2u * i + 1u].w);
    radiance = slot >= 0 ? skylut_sky_irradiance_node(skylut_params, transmittance_texture, rayleigh_texture,
                                                      mie_texture, h, up, sun, normal, queries[2u * i + 1u].xyz, slot)
                         : skylut_sky_irradiance(skylut_params, transmittance_texture, rayleigh_texture, mie_texture, h,
                                                 up, sun, normal, queries[2u * i + 1u].xyz);
    distance_m = 0.0;  // no sun disc
#elif defined(SKYLUT_QUERY_RAYMARCH)
    radiance = skylut_raymarch_radiance(skylut_params, h, mu, mu_s, nu, distance_m, job.y, job.z, transmittance);
#elif defined(SKYLUT_QUERY_SKYVIEW)
    // The frame's camera altitude and sun are skylut_skyview's (the host checks that every query
    // has them); the sun disc is added analytically here, so the generic one below is skipped.
    transmittance = vec3(0.0);
    radiance = (job.w & 1) != 0
                   ? skylut_skyview_radiance_with_sun(skylut_params, skylut_skyview, skyview_texture,
                                                      transmittance_texture, mu, nu)
                   : skylut_skyview_radiance(skylut_params, skylut_skyview, skyview_texture, mu, nu);
#elif defined(SKYLUT_QUERY_AERIAL)
    // The frame's camera altitude and sun are skylut_aerial's (the host checks that every query
    // has them and a distance).
    radiance = skylut_aerial_radiance(skylut_params, skylut_aerial, aerial_texture, mu, nu, distance_m,
                                      transmittance);
#else
    if (distance_m < 1e29) {
        radiance = skylut_radiance_to_point(skylut_params, transmittance_texture, rayleigh_texture,
                                            mie_texture, h, mu, mu_s, nu, distance_m, transmittance);
    } else {
        radiance = skylut_sky_radiance(skylut_params, transmittance_texture, rayleigh_texture,
                                       mie_texture, h, mu, mu_s, nu, transmittance);
        // The two components, as skylut_sky_radiance computes them (for the validation).
        float hh = h;
        float m = mu;
        float ms = mu_s;
        float entry_m;
        if ((job.w & 2) == 0 && skylut_enter_atmosphere(skylut_params, hh, m, ms, nu, entry_m)) {
            ground = skylut_ray_hits_ground(skylut_params.bottom_radius_m, hh, m);
            skylut_view_ray_scattering(skylut_params, transmittance_texture, rayleigh_texture, mie_texture,
                                       hh, m, ms, nu, ground, rayleigh, mie);
            rayleigh *= skylut_params.solar_irradiance * skylut_rayleigh_phase(nu);
            mie *= skylut_params.solar_irradiance * skylut_mie_phase(skylut_params, nu);
        }
    }
#endif
#ifndef SKYLUT_QUERY_SKYVIEW
    if ((job.w & 1) != 0 && distance_m >= 1e29 && !skylut_view_hits_ground(skylut_params, h, mu))
        radiance += skylut_sun_disc_radiance_through(skylut_params, nu, transmittance);
#endif
    if ((job.w & 2) != 0) {
        results[i] = vec4(radiance, 1.0);
        return;
    }
    results[4u * i] = vec4(transmittance, ground ? 1.0 : 0.0);
    results[4u * i + 1u] = vec4(radiance, 0.0);
    results[4u * i + 2u] = vec4(rayleigh, 0.0);
    results[4u * i + 3u] = vec4(mie, 0.0);
}
