// Table lookups, exactly as docs/lut_format.md ("A sampler, step by step") and the C++ CPU
// sampler (lut_formats/src/cpu_sampler.cpp) compute them: the shared mapping, cubic filtering
// of the transmittance table ("Transmittance filtering"), trilinear filtering with clamp to
// edge of the scattering table, and the view-sun axis interpolated by hand.
// Transmittance: cubic from 4 x 4 texelFetch texels by default (weights computed here, exact
// on every GPU); define SKYLUT_BILINEAR_TRANSMITTANCE before including skylut.glsl for the
// bilinear lookup instead (one hardware fetch; ~100x the transmittance error near the horizon,
// docs/accuracy.md).
// Scattering (and bilinear transmittance) filtering: hardware by default. Real GPUs filter
// with 8-bit fractional weights (an error up to delta/512 between neighbouring texels; field
// notes section 4); define SKYLUT_MANUAL_FILTERING to interpolate with texelFetch + mix in
// float32 instead (exact weights on every GPU, 4x / 8x the fetches).
// Part of skylut.glsl: include that file, not this one.
#ifndef SKYLUT_TABLES_GLSL
#define SKYLUT_TABLES_GLSL

// GL_LINEAR + GL_CLAMP_TO_EDGE of a 2D texture of `size` texels at texture coordinate uv.
vec3 skylut_filter_2d(sampler2D tex, vec2 uv, vec2 size)
{
#ifdef SKYLUT_MANUAL_FILTERING
    ivec2 i = ivec2(int(skylut_texel_index(uv.x, size.x)), int(skylut_texel_index(uv.y, size.y)));
    vec2 f = vec2(skylut_texel_fraction(uv.x, size.x), skylut_texel_fraction(uv.y, size.y));
    vec3 a = mix(texelFetch(tex, i, 0).rgb, texelFetch(tex, i + ivec2(1, 0), 0).rgb, f.x);
    vec3 b = mix(texelFetch(tex, i + ivec2(0, 1), 0).rgb, texelFetch(tex, i + ivec2(1, 1), 0).rgb, f.x);
    return mix(a, b, f.y);
#else
    return texture(tex, uv).rgb;
#endif
}

// The same for a 3D texture (trilinear).
vec3 skylut_filter_3d(sampler3D tex, vec3 uvw, vec3 size)
{
#ifdef SKYLUT_MANUAL_FILTERING
    // An axis of one texel: i = 0, f = 0 (and no second slice along z).
    ivec3 i = ivec3(int(skylut_texel_index(uvw.x, size.x)), int(skylut_texel_index(uvw.y, size.y)),
                    int(skylut_texel_index(uvw.z, size.z)));
    vec3 f = vec3(skylut_texel_fraction(uvw.x, size.x), skylut_texel_fraction(uvw.y, size.y),
                  skylut_texel_fraction(uvw.z, size.z));
    ivec3 dz = ivec3(0, 0, size.z > 1.0 ? 1 : 0);
    vec3 c00 = mix(texelFetch(tex, i, 0).rgb, texelFetch(tex, i + ivec3(1, 0, 0), 0).rgb, f.x);
    vec3 c10 = mix(texelFetch(tex, i + ivec3(0, 1, 0), 0).rgb, texelFetch(tex, i + ivec3(1, 1, 0), 0).rgb, f.x);
    vec3 c01 = mix(texelFetch(tex, i + dz, 0).rgb, texelFetch(tex, i + dz + ivec3(1, 0, 0), 0).rgb, f.x);
    vec3 c11 = mix(texelFetch(tex, i + dz + ivec3(0, 1, 0), 0).rgb, texelFetch(tex, i + dz + ivec3(1, 1, 0), 0).rgb, f.x);
    return mix(mix(c00, c10, f.y), mix(c01, c11, f.y), f.z);
#else
    return texture(tex, uvw).rgb;
#endif
}

// View-axis coordinate x of either half (docs/lut_format.md "The view axis").
float skylut_view_x(SkylutParams p, float altitude_m, float mu, bool hits_ground)
{
    return hits_ground ? skylut_x_mu_ground(p.bottom_radius_m, altitude_m, mu)
                       : skylut_x_mu_sky(p.bottom_radius_m, p.thickness_m, altitude_m, mu);
}

// The four cubic Lagrange weights of a stencil at offset t in [0, 3] from its first texel
// (shared math: skylut_cubic_weight).
vec4 skylut_cubic_weights(float t)
{
    return vec4(skylut_cubic_weight(t, 0), skylut_cubic_weight(t, 1), skylut_cubic_weight(t, 2),
                skylut_cubic_weight(t, 3));
}

// One stencil row: the four texels from i along x, weighted.
vec3 skylut_cubic_row(sampler2D tex, ivec2 i, vec4 w)
{
    return w.x * texelFetch(tex, i, 0).rgb + w.y * texelFetch(tex, i + ivec2(1, 0), 0).rgb
           + w.z * texelFetch(tex, i + ivec2(2, 0), 0).rgb + w.w * texelFetch(tex, i + ivec2(3, 0), 0).rgb;
}

// Optical depth (per channel, dimensionless) from altitude h along mu to the end of the ray:
// the ground if `hits_ground` (decided once per ray by the caller), else the top. Cubic in
// 4 x 4 texels, the view stencil inside the ray's half (never across the horizon seam), or
// bilinear (SKYLUT_BILINEAR_TRANSMITTANCE, or halves / altitude axis under 4 texels).
vec3 skylut_optical_depth(SkylutParams p, sampler2D transmittance_texture, float altitude_m,
                          float mu, bool hits_ground)
{
    float x_r = skylut_x_r(p.bottom_radius_m, p.thickness_m, altitude_m);
    float x_mu = skylut_view_x(p, altitude_m, mu, hits_ground);
#ifndef SKYLUT_BILINEAR_TRANSMITTANCE
    float n = 0.5 * p.transmittance_size_mu;
    float m_r = p.transmittance_size_r;
    if (n >= 4.0 && m_r >= 4.0) {
        float lo = hits_ground ? n : 0.0;
        float s_mu = skylut_stencil_position(x_mu, lo, n);
        float s_r = skylut_stencil_position(x_r, 0.0, m_r);
        float i0 = skylut_stencil_start(s_mu, lo, n);
        float j0 = skylut_stencil_start(s_r, 0.0, m_r);
        vec4 wx = skylut_cubic_weights(s_mu - i0);
        vec4 wy = skylut_cubic_weights(s_r - j0);
        ivec2 i = ivec2(int(i0), int(j0));
        vec3 tau = wy.x * skylut_cubic_row(transmittance_texture, i, wx)
                   + wy.y * skylut_cubic_row(transmittance_texture, i + ivec2(0, 1), wx)
                   + wy.z * skylut_cubic_row(transmittance_texture, i + ivec2(0, 2), wx)
                   + wy.w * skylut_cubic_row(transmittance_texture, i + ivec2(0, 3), wx);
        return max(tau, vec3(0.0));
    }
#endif
    vec2 uv = vec2(skylut_v_mu(x_mu, p.transmittance_size_mu, hits_ground),
                   skylut_tc_from_unit(x_r, p.transmittance_size_r));
    return skylut_filter_2d(transmittance_texture, uv, vec2(p.transmittance_size_mu, p.transmittance_size_r));
}

// The same, bilinear always (one hardware fetch): the twilight march's lookups.
vec3 skylut_optical_depth_bilinear(SkylutParams p, sampler2D transmittance_texture, float altitude_m,
                                   float mu, bool hits_ground)
{
    float x_r = skylut_x_r(p.bottom_radius_m, p.thickness_m, altitude_m);
    float x_mu = skylut_view_x(p, altitude_m, mu, hits_ground);
    vec2 uv = vec2(skylut_v_mu(x_mu, p.transmittance_size_mu, hits_ground),
                   skylut_tc_from_unit(x_r, p.transmittance_size_r));
    return skylut_filter_2d(transmittance_texture, uv, vec2(p.transmittance_size_mu, p.transmittance_size_r));
}

// Length of the view ray inside the atmosphere (to the ground or the top), m.
float skylut_ray_length_m(SkylutParams p, float altitude_m, float mu, bool hits_ground)
{
    return skylut_distance_to_end(p.bottom_radius_m, p.thickness_m, altitude_m, mu, hits_ground);
}

// Decoded scattering per channel (shared math: skylut_decode_scattering).
vec3 skylut_decode_scattering_rgb(vec3 log_value)
{
    return vec3(skylut_decode_scattering(log_value.r), skylut_decode_scattering(log_value.g),
                skylut_decode_scattering(log_value.b));
}

// Single scattering per unit solar irradiance, without phase, from (h, mu) to the end of the
// ray, with the sun at mu_s and the view-sun cosine nu: S_rayleigh, S_mie per channel
// (docs/lut_format.md "Decoding and radiance", the d / H factor applied). The altitude and the
// sun are clamped to the table's domain ("Domain"; a scene profile's ranges). Compile-time
// switches (define before including skylut.glsl; EngineTables::glsl_defines lists the ones a
// baked directory allows): SKYLUT_FIXED_ALTITUDE and SKYLUT_FIXED_SUN skip the mapping of an
// axis of one texel; SKYLUT_NO_MIE / SKYLUT_NO_RAYLEIGH skip a component the table does not
// hold (its texture is then never read and may be any texture). Without them the same tables
// work, at the cost of the mapping and a uniform branch.
void skylut_scattering(SkylutParams p, sampler3D rayleigh_texture, sampler3D mie_texture,
                       float altitude_m, float mu, float mu_s, float nu, bool hits_ground,
                       out vec3 rayleigh, out vec3 mie)
{
    float R = p.bottom_radius_m;
    float H = p.thickness_m;
    float h = clamp(altitude_m, p.scattering_altitude_min_m, p.scattering_altitude_max_m);
    vec3 size = vec3(p.scattering_size_nu * p.scattering_size_mu_s, p.scattering_size_mu, p.scattering_size_r);
#ifdef SKYLUT_FIXED_ALTITUDE
    float w = 0.5;
#else
    float w = skylut_tc_from_unit(skylut_x_r_from_rho_bounds(R, h, p.scattering_rho_min_m, p.scattering_rho_max_m),
                                  p.scattering_size_r);
#endif
    float v = skylut_v_mu(skylut_view_x(p, h, mu, hits_ground), p.scattering_size_mu, hits_ground);
#ifdef SKYLUT_FIXED_SUN
    float u_s = 0.5;
#else
    float u_s = skylut_tc_from_unit(skylut_x_mu_s_domain(R, H, h, mu_s, p.scattering_x_mu_s_lo, p.scattering_x_mu_s_hi),
                                    p.scattering_size_mu_s);
#endif
    float x_nu = skylut_x_nu(mu, mu_s, nu);
    float k = skylut_nu_slice(x_nu, p.scattering_size_nu);
    float f = skylut_nu_fraction(x_nu, p.scattering_size_nu);
    vec3 uvw0 = vec3(skylut_scattering_u(k, u_s, p.scattering_size_nu), v, w);
    vec3 uvw1 = vec3(skylut_scattering_u(k + 1.0, u_s, p.scattering_size_nu), v, w);
    float length_over_thickness = skylut_ray_length_over_thickness(R, H, h, mu, hits_ground);
    rayleigh = vec3(0.0);
    mie = vec3(0.0);
#ifndef SKYLUT_NO_RAYLEIGH
    if (p.scattering_has_rayleigh > 0.5) {
        rayleigh = length_over_thickness
                   * skylut_decode_scattering_rgb(mix(skylut_filter_3d(rayleigh_texture, uvw0, size),
                                                      skylut_filter_3d(rayleigh_texture, uvw1, size), f));
    }
#endif
#ifndef SKYLUT_NO_MIE
    if (p.scattering_has_mie > 0.5) {
        mie = length_over_thickness
              * skylut_decode_scattering_rgb(mix(skylut_filter_3d(mie_texture, uvw0, size),
                                                 skylut_filter_3d(mie_texture, uvw1, size), f));
    }
#endif
}

#endif  // SKYLUT_TABLES_GLSL
