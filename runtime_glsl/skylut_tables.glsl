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

// The same on the multiple component's view axis (its own halves, "Multiple scattering").
float skylut_view_x_multiple(SkylutParams p, float altitude_m, float mu, bool hits_ground)
{
    return hits_ground ? skylut_x_mu_ground_multiple(p.bottom_radius_m, altitude_m, mu)
                       : skylut_x_mu_sky_multiple(p.bottom_radius_m, p.thickness_m, altitude_m, mu);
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

// Where a lookup of the scattering table reads (docs/lut_format.md "A sampler, step by step"):
// the lower view-sun slice k and the weight f of slice k + 1, the sun coordinate u_s in a slice,
// the view and altitude coordinates v, w (w along one table's altitude axis), and the factor
// d / H of the decode.
struct SkylutScatteringLookup {
    float k;
    float f;
    float u_s;
    float v;
    float w;
    float length_over_thickness;
};

// The altitude and the sun are clamped to the table's domain ("Domain"; a scene profile's
// ranges). SKYLUT_FIXED_ALTITUDE and SKYLUT_FIXED_SUN skip the mapping of an axis of one texel.
// `multiple`: the multiple component's view and sun axes (its view axis dense near the zenith
// and the nadir, its sun axis uniform in mu_s, "Multiple scattering").
SkylutScatteringLookup skylut_scattering_lookup(SkylutParams p, float altitude_m, float mu, float mu_s, float nu,
                                                bool hits_ground, bool multiple)
{
    float R = p.bottom_radius_m;
    float H = p.thickness_m;
    float h = clamp(altitude_m, p.scattering_altitude_min_m, p.scattering_altitude_max_m);
    SkylutScatteringLookup l;
#ifdef SKYLUT_FIXED_ALTITUDE
    l.w = 0.5;
#else
    l.w = skylut_tc_from_unit(skylut_x_r_from_rho_bounds(R, h, p.scattering_rho_min_m, p.scattering_rho_max_m),
                              p.scattering_size_r);
#endif
    float x_mu = multiple ? skylut_view_x_multiple(p, h, mu, hits_ground) : skylut_view_x(p, h, mu, hits_ground);
    l.v = skylut_v_mu(x_mu, p.scattering_size_mu, hits_ground);
#ifdef SKYLUT_FIXED_SUN
    l.u_s = 0.5;
#else
    float x_s = multiple ? skylut_x_mu_s_multiple(mu_s, p.multiple_mu_s_lo, p.multiple_mu_s_hi)
                         : skylut_x_mu_s_domain(R, H, h, mu_s, p.scattering_x_mu_s_lo, p.scattering_x_mu_s_hi);
    l.u_s = skylut_tc_from_unit(x_s, p.scattering_size_mu_s);
#endif
    float x_nu = skylut_x_nu(mu, mu_s, nu);
    l.k = skylut_nu_slice(x_nu, p.scattering_size_nu);
    l.f = skylut_nu_fraction(x_nu, p.scattering_size_nu);
    l.length_over_thickness = skylut_ray_length_over_thickness(R, H, h, mu, hits_ground);
    return l;
}

// Component `block` of a texture that stacks `blocks` tables along its depth (the Rayleigh
// texture holds the multiple scattering after its size_r slices): the lookup's two slices
// filtered, mixed and decoded, times d / H. w moves to (block + w) / blocks, the same split as
// the view-sun slices' (skylut_scattering_u): w stays between the texel centres of one table,
// so filtering never mixes two blocks.
vec3 skylut_scattering_component(SkylutParams p, sampler3D tex, SkylutScatteringLookup l, float block, float blocks)
{
    vec3 size = vec3(p.scattering_size_nu * p.scattering_size_mu_s, p.scattering_size_mu, p.scattering_size_r * blocks);
    float w = skylut_scattering_u(block, l.w, blocks, p.scattering_size_r);
    vec3 uvw0 = vec3(skylut_scattering_u(l.k, l.u_s, p.scattering_size_nu, p.scattering_size_mu_s), l.v, w);
    vec3 uvw1 = vec3(skylut_scattering_u(l.k + 1.0, l.u_s, p.scattering_size_nu, p.scattering_size_mu_s), l.v, w);
    return l.length_over_thickness
           * skylut_decode_scattering_rgb(mix(skylut_filter_3d(tex, uvw0, size), skylut_filter_3d(tex, uvw1, size), l.f));
}

// Whether the tables hold the multiple component (SKYLUT_NO_MULTIPLE_SCATTERING: never).
bool skylut_has_multiple_scattering(SkylutParams p)
{
#ifdef SKYLUT_NO_MULTIPLE_SCATTERING
    return false;
#else
    return p.scattering_has_multiple > 0.5;
#endif
}

// Blocks along the Rayleigh texture's depth: 2 with the multiple component, else 1.
float skylut_rayleigh_texture_blocks(SkylutParams p)
{
    return skylut_has_multiple_scattering(p) ? 2.0 : 1.0;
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
    SkylutScatteringLookup l = skylut_scattering_lookup(p, altitude_m, mu, mu_s, nu, hits_ground, false);
    rayleigh = vec3(0.0);
    mie = vec3(0.0);
#ifndef SKYLUT_NO_RAYLEIGH
    if (p.scattering_has_rayleigh > 0.5)
        rayleigh = skylut_scattering_component(p, rayleigh_texture, l, 0.0, skylut_rayleigh_texture_blocks(p));
#endif
#ifndef SKYLUT_NO_MIE
    if (p.scattering_has_mie > 0.5) mie = skylut_scattering_component(p, mie_texture, l, 0.0, 1.0);
#endif
}

// Multiple scattering (orders >= 2, phases included) per unit solar irradiance, 1/sr, from
// (h, mu) to the end of the ray (docs/lut_format.md "Multiple scattering"): the multiple
// component, stacked in the Rayleigh texture; 0 without it. Its source lights the planet's
// shadow too, so a camera in the shadow looks it up where it is (no shadow-exit step).
// SKYLUT_NO_MULTIPLE_SCATTERING (tables without the component) compiles it out.
vec3 skylut_multiple_scattering(SkylutParams p, sampler3D rayleigh_texture, float altitude_m, float mu, float mu_s,
                                float nu, bool hits_ground)
{
    if (!skylut_has_multiple_scattering(p)) return vec3(0.0);
    SkylutScatteringLookup l = skylut_scattering_lookup(p, altitude_m, mu, mu_s, nu, hits_ground, true);
    return skylut_scattering_component(p, rayleigh_texture, l, 1.0, 2.0);
}

#endif  // SKYLUT_TABLES_GLSL
