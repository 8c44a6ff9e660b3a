// The sky-view texture (docs/glsl_api.md "Sky-view texture"): the sky of one camera altitude and
// one sun, built once per frame from the baked tables and then sampled once per pixel (the
// per-frame texture of Hillaire 2020, built here from the tables instead of a ray-march).
//
// Layout: a 2D RGBA32F (or RGBA16F) texture of B size_nu x size_mu texels, linear filtering,
// clamp to edge, in B = 2 blocks of size_nu columns (3 with the table's multiple component,
// skylut_skyview_blocks). The first holds Rayleigh, the second Mie single scattering per unit
// solar irradiance, without the phase function (applied per pixel, so the sun's neighbourhood,
// where the Mie phase peaks, keeps the full angular resolution), the third the multiple
// scattering (phases included), each encoded as the scattering table is: ln(max(S H / d, 1e-30)) with d the ray's length in the atmosphere (docs/lut_format.md
// "Decoding and radiance"). Rows: two halves of size_mu / 2, sky rays then ground rays, each on
// the scattering table's view axis at the camera's entry altitude (skylut_view_x: texels crowd
// at the horizon, and no filtering crosses it; the multiple block's rows on the multiple
// component's own view axis, skylut_view_x_multiple); columns: the table's view-sun axis x_nu in
// the camera's frame. With size_mu / 2 - 1 and size_nu - 1 multiples of the table's, the texture's
// nodes include the table's, and for a camera inside the atmosphere the bilinear lookup here
// reproduces the table's trilinear one (runtime_cpp's skyview_size picks such sizes from the
// table's metadata).
// Part of skylut.glsl: include that file, not this one.
#ifndef SKYLUT_SKYVIEW_GLSL
#define SKYLUT_SKYVIEW_GLSL

// The per-frame uniforms of the sky-view stages (16 bytes; std140 = std430 = scalar):
//     layout(std140, binding = N) uniform SkylutSkyViewBlock { SkylutSkyView skylut_skyview; };
struct SkylutSkyView {
    float size_nu;     // texel columns per block (the texture is skylut_skyview_blocks size_nu wide), >= 2
    float size_mu;     // texel rows (even, >= 4): size_mu / 2 sky rows, then as many ground rows
    float altitude_m;  // camera altitude above the ground this frame, m
    float mu_s;        // cosine of the sun zenith angle at the camera this frame
};

// Sky-view coordinates of a view ray from the frame's camera (mu: the view zenith cosine, nu:
// the view-sun cosine): the unit coordinates (x_nu, x_mu) of the ray's half, x_mu_multiple the
// view coordinate of the multiple block's rows, whether it hits the ground, and the length of
// the ray in the atmosphere after its entry (m). Returns false if the ray misses the atmosphere
// (radiance 0).
bool skylut_skyview_coordinates(SkylutParams p, SkylutSkyView v, float mu, float nu, out vec2 x,
                                out float x_mu_multiple, out bool hits_ground, out float length_m)
{
    x = vec2(skylut_x_nu(mu, v.mu_s, nu), 0.0);
    x_mu_multiple = 0.0;
    hits_ground = false;
    length_m = 0.0;
    float h = v.altitude_m;
    float m = mu;
    float ms = v.mu_s;
    float entry_m;
    if (!skylut_enter_atmosphere(p, h, m, ms, nu, entry_m)) return false;
    hits_ground = skylut_ray_hits_ground(p.bottom_radius_m, h, m);
    x.y = skylut_view_x(p, h, m, hits_ground);
    x_mu_multiple = skylut_view_x_multiple(p, h, m, hits_ground);
    length_m = skylut_ray_length_m(p, h, m, hits_ground);
    return true;
}

// Blocks of the texture's width: Rayleigh, Mie and, when the table holds it, multiple scattering.
float skylut_skyview_blocks(SkylutParams p)
{
    return skylut_has_multiple_scattering(p) ? 3.0 : 2.0;
}

// Texture coordinate of unit coordinates x in one component's block (0 Rayleigh, 1 Mie,
// 2 multiple) of `blocks`.
vec2 skylut_skyview_uv(SkylutSkyView v, vec2 x, float component, float blocks, bool hits_ground)
{
    return vec2(skylut_scattering_u(component, skylut_tc_from_unit(x.x, v.size_nu), blocks, v.size_nu),
                skylut_v_mu(x.y, v.size_mu, hits_ground));
}

// --- Build: one node per (column, row) of a half ---------------------------------------------

// The texels of node (column, row), column in [0, size_nu), row in [0, size_mu): the
// Rayleigh texel goes to (column, row), the Mie texel to (size_nu + column, row), the multiple
// texel to (2 size_nu + column, row) when the texture has that block. Evaluates the view ray of
// the node with the table lookups of skylut_view_ray_scattering and skylut_multiple_scattering
// (the sky's own path: camera entry from space, the planet's shadow), so the texture holds what
// skylut_sky_radiance would compute along that ray, before the single-scattering phases. The
// multiple texel is the ray of the same row on the multiple component's own view axis.
void skylut_skyview_node(SkylutParams p, SkylutSkyView v, sampler2D transmittance_texture,
                         sampler3D rayleigh_texture, sampler3D mie_texture, ivec2 node,
                         out vec4 rayleigh_texel, out vec4 mie_texel, out vec4 multiple_texel)
{
    float R = p.bottom_radius_m;
    float H = p.thickness_m;
    float n_half = 0.5 * v.size_mu;
    bool ground = float(node.y) >= n_half;
    float x_mu = skylut_node_unit(float(node.y) - (ground ? n_half : 0.0), n_half);
    float x_nu = skylut_node_unit(float(node.x), v.size_nu);
    // The node's ray at its entry point, then at the camera (the same inside the atmosphere).
    float h_e = skylut_entry_altitude(H, v.altitude_m);
    float mu_e = ground ? skylut_mu_ground_from_x(R, h_e, x_mu) : skylut_mu_sky_from_x(R, H, h_e, x_mu);
    float mu = skylut_camera_mu_from_entry_mu(R, H, v.altitude_m, mu_e);
    float nu = skylut_nu_from_x(mu, v.mu_s, x_nu);
    float h = v.altitude_m;
    float m = mu;
    float ms = v.mu_s;
    float entry_m;
    vec3 rayleigh = vec3(0.0);
    vec3 mie = vec3(0.0);
    vec3 multiple = vec3(0.0);
    float d = 0.0;
    float d_multiple = 0.0;
    if (skylut_enter_atmosphere(p, h, m, ms, nu, entry_m)) {
        // The half decides the ground flag (as the table's texel centres do), never the ray's
        // rounding at the horizon.
        skylut_view_ray_scattering(p, transmittance_texture, rayleigh_texture, mie_texture, h, m, ms, nu,
                                   ground, rayleigh, mie);
        d = skylut_ray_length_m(p, h, m, ground);
    }
    if (skylut_has_multiple_scattering(p)) {
        // The same row on the multiple component's view axis: its own ray.
        float mu_e_m = ground ? skylut_mu_ground_multiple_from_x(R, h_e, x_mu)
                              : skylut_mu_sky_multiple_from_x(R, H, h_e, x_mu);
        float mu_m = skylut_camera_mu_from_entry_mu(R, H, v.altitude_m, mu_e_m);
        float nu_m = skylut_nu_from_x(mu_m, v.mu_s, x_nu);
        float h_m = v.altitude_m;
        float ms_m = v.mu_s;
        if (skylut_enter_atmosphere(p, h_m, mu_m, ms_m, nu_m, entry_m)) {
            multiple = skylut_multiple_scattering(p, rayleigh_texture, h_m, mu_m, ms_m, nu_m, ground);
            d_multiple = skylut_ray_length_m(p, h_m, mu_m, ground);
        }
    }
    // The table's encoding (docs/lut_format.md): ln(max(S H / d, 1e-30)); a ray of no length
    // scatters nothing.
    float scale = d > 0.0 ? H / d : 0.0;
    float scale_multiple = d_multiple > 0.0 ? H / d_multiple : 0.0;
    rayleigh_texel = vec4(log(max(rayleigh * scale, vec3(1e-30))), 1.0);
    mie_texel = vec4(log(max(mie * scale, vec3(1e-30))), 1.0);
    multiple_texel = vec4(log(max(multiple * scale_multiple, vec3(1e-30))), 1.0);
}

// The texel at integer position `texel` of the skylut_skyview_blocks size_nu x size_mu texture
// (for a fragment shader that writes one texel: it evaluates the whole node, two or three times
// the work of skylut_skyview_node per texel).
vec4 skylut_skyview_texel(SkylutParams p, SkylutSkyView v, sampler2D transmittance_texture,
                          sampler3D rayleigh_texture, sampler3D mie_texture, ivec2 texel)
{
    int columns = int(v.size_nu);
    int block = texel.x / columns;
    vec4 rayleigh_texel;
    vec4 mie_texel;
    vec4 multiple_texel;
    skylut_skyview_node(p, v, transmittance_texture, rayleigh_texture, mie_texture,
                        ivec2(texel.x - block * columns, texel.y), rayleigh_texel, mie_texel, multiple_texel);
    return block == 0 ? rayleigh_texel : block == 1 ? mie_texel : multiple_texel;
}

// --- Per pixel -------------------------------------------------------------------------------

// Sky radiance along a view ray of the frame's camera (mu: view zenith cosine, nu: view-sun
// cosine) from the sky-view texture: two bilinear fetches (three with multiple scattering), the
// d / H factor and the phase functions of the exact nu. No sun disc
// (skylut_skyview_radiance_with_sun adds it).
vec3 skylut_skyview_radiance(SkylutParams p, SkylutSkyView v, sampler2D skyview_texture, float mu, float nu)
{
    vec2 x;
    float x_mu_multiple;
    bool ground;
    float length_m;
    if (!skylut_skyview_coordinates(p, v, mu, nu, x, x_mu_multiple, ground, length_m)) return vec3(0.0);
    float length_over_thickness = length_m / p.thickness_m;
    float blocks = skylut_skyview_blocks(p);
    vec3 rayleigh = length_over_thickness
                    * skylut_decode_scattering_rgb(texture(skyview_texture, skylut_skyview_uv(v, x, 0.0, blocks, ground)).rgb);
    vec3 mie = length_over_thickness
               * skylut_decode_scattering_rgb(texture(skyview_texture, skylut_skyview_uv(v, x, 1.0, blocks, ground)).rgb);
    vec3 radiance = skylut_apply_phase(p, rayleigh, mie, nu);
    if (blocks > 2.5)
        radiance += p.solar_irradiance * length_over_thickness
                    * skylut_decode_scattering_rgb(
                        texture(skyview_texture, skylut_skyview_uv(v, vec2(x.x, x_mu_multiple), 2.0, blocks, ground)).rgb);
    return radiance;
}

// The same plus the sun disc, added analytically: inside the disc only, the view ray's
// transmittance from the transmittance table (skylut_sun_disc_radiance).
vec3 skylut_skyview_radiance_with_sun(SkylutParams p, SkylutSkyView v, sampler2D skyview_texture,
                                      sampler2D transmittance_texture, float mu, float nu)
{
    vec3 radiance = skylut_skyview_radiance(p, v, skyview_texture, mu, nu);
    if (nu >= cos(p.sun_angular_radius_rad))
        radiance += skylut_sun_disc_radiance(p, transmittance_texture, v.altitude_m, mu, nu);
    return radiance;
}

// With direction vectors: up the unit local zenith at the camera, view_dir and sun_dir unit
// vectors in the same frame (sun_dir towards the sun; its zenith cosine is the frame's mu_s).
vec3 skylut_skyview_radiance(SkylutParams p, SkylutSkyView v, sampler2D skyview_texture, vec3 up,
                             vec3 view_dir, vec3 sun_dir)
{
    return skylut_skyview_radiance(p, v, skyview_texture, dot(view_dir, up),
                                   clamp(dot(view_dir, sun_dir), -1.0, 1.0));
}

vec3 skylut_skyview_radiance_with_sun(SkylutParams p, SkylutSkyView v, sampler2D skyview_texture,
                                      sampler2D transmittance_texture, vec3 up, vec3 view_dir, vec3 sun_dir)
{
    return skylut_skyview_radiance_with_sun(p, v, skyview_texture, transmittance_texture, dot(view_dir, up),
                                            clamp(dot(view_dir, sun_dir), -1.0, 1.0));
}

#endif  // SKYLUT_SKYVIEW_GLSL
