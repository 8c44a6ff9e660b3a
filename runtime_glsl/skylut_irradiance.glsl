// Light on a surface: the sky's irradiance (the radiance arriving over the hemisphere around
// the normal, times the cosine to it) and direct sunlight, for lighting the ground and objects
// (docs/glsl_api.md "Sky irradiance"). Evaluate it once per frame or per probe, not per pixel:
// the default rule looks the sky up 512 times facing up (16 x 32 nodes), 1024 on a wall (two
// pieces: sky and ground), serially in skylut_sky_irradiance or one lookup per invocation with
// skylut_sky_irradiance_node. Vectors in any frame: up is the local zenith at the surface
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

// One surface's frame for the irradiance rule: the rows' azimuth origin x_axis is the normal's
// horizontal direction (the sun's for a normal along the zenith, else any).
struct SkylutIrradianceFrame {
    vec3 up;
    vec3 sun;
    vec3 x_axis;
    vec3 y_axis;
    vec3 ground_albedo;
    float altitude_m;  // clamped to the ground
    float mu_s;
    float mu_h;        // the camera's horizon cosine
    float n_z;         // the normal's zenith cosine
    float n_h;         // and its horizontal part
};

SkylutIrradianceFrame skylut_irradiance_frame(SkylutParams p, float altitude_m, vec3 up, vec3 sun, vec3 normal,
                                              vec3 ground_albedo)
{
    SkylutIrradianceFrame f;
    f.up = up;
    f.sun = sun;
    f.ground_albedo = ground_albedo;
    f.altitude_m = max(altitude_m, 0.0);
    f.mu_s = dot(up, sun);
    f.mu_h = skylut_horizon_mu(p.bottom_radius_m, f.altitude_m);
    f.n_z = clamp(dot(normal, up), -1.0, 1.0);
    f.n_h = sqrt(max(1.0 - f.n_z * f.n_z, 0.0));
    vec3 x_axis = normal - f.n_z * up;
    if (dot(x_axis, x_axis) < 1e-10) x_axis = sun - f.mu_s * up;
    if (dot(x_axis, x_axis) < 1e-10) x_axis = abs(up.x) < 0.9 ? vec3(1.0, 0.0, 0.0) - up.x * up
                                                             : vec3(0.0, 1.0, 0.0) - up.y * up;
    f.x_axis = normalize(x_axis);
    f.y_axis = cross(up, f.x_axis);
    return f;
}

// One node's term, weight times radiance: piece `piece` (0 .. 3) of the zenith angle, row
// node row_x in [0, 1] with rule weight row_w, azimuth node j with (for an arc) arc_x in
// [-1, 1] and rule weight arc_w. 0 for a node of an empty piece or row. Rays that hit the
// ground add its Lambertian reflection of direct sunlight (ground_albedo, the sun's
// transmittance at the point hit) times the view ray's transmittance.
vec3 skylut_irradiance_term(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                            sampler3D mie_texture, SkylutIrradianceFrame f, int piece, float row_x, float row_w,
                            int j, float arc_x, float arc_w)
{
    float a = acos(skylut_irradiance_cut(piece + 1, f.n_z, f.mu_h));
    float b = acos(skylut_irradiance_cut(piece, f.n_z, f.mu_h));
    if (!(b > a)) return vec3(0.0);
    float theta = a + (b - a) * row_x;
    float mu = cos(theta);
    float s = sin(theta);
    float half_width = skylut_irradiance_half_width(mu, f.n_z);
    if (!(half_width > 0.0)) return vec3(0.0);
    float azimuths = float(SKYLUT_IRRADIANCE_AZIMUTH_NODES);
    bool whole = half_width >= SKYLUT_PI;
    float phi = whole ? skylut_irradiance_azimuth(float(j), azimuths) : half_width * arc_x;
    float w_phi = whole ? 2.0 * SKYLUT_PI / azimuths : 2.0 * half_width * arc_w;
    float facing = max(s * f.n_h * cos(phi) + mu * f.n_z, 0.0);
    vec3 v = s * (cos(phi) * f.x_axis + sin(phi) * f.y_axis) + mu * f.up;
    float nu = clamp(dot(v, f.sun), -1.0, 1.0);
    vec3 transmittance;
    vec3 l = skylut_sky_radiance(p, transmittance_texture, rayleigh_texture, mie_texture, f.altitude_m, mu, f.mu_s,
                                 nu, transmittance);
    if (max(f.ground_albedo.r, max(f.ground_albedo.g, f.ground_albedo.b)) > 0.0
        && skylut_view_hits_ground(p, f.altitude_m, mu)) {
        // The point hit: distance d to the ground, the sun's zenith cosine there.
        float R = p.bottom_radius_m;
        float d = skylut_distance_to_ground(R, f.altitude_m, mu);
        float mu_s_ground = skylut_zenith_cosine_at_distance(R, f.altitude_m, mu, f.mu_s, nu, d);
        l += transmittance * f.ground_albedo / SKYLUT_PI
             * skylut_sun_irradiance(p, transmittance_texture, 0.0, mu_s_ground) * max(mu_s_ground, 0.0);
    }
    return (b - a) * row_w * s * w_phi * facing * l;
}

// The rule's node slots: 4 pieces x zenith nodes x azimuth nodes (most are empty: a surface
// facing up has one piece, a wall two).
#define SKYLUT_IRRADIANCE_SLOTS (4 * SKYLUT_IRRADIANCE_ZENITH_NODES * SKYLUT_IRRADIANCE_AZIMUTH_NODES)

// Node slot `slot` (0 .. SKYLUT_IRRADIANCE_SLOTS - 1) alone: for a compute pass with one
// invocation per slot and a sum over them (each invocation one sky lookup; the parallel form
// of skylut_sky_irradiance, and the one to use on lavapipe/llvmpipe, docs/glsl_api.md).
vec3 skylut_sky_irradiance_node(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                                sampler3D mie_texture, float altitude_m, vec3 up, vec3 sun, vec3 normal,
                                vec3 ground_albedo, int slot)
{
    int per_piece = SKYLUT_IRRADIANCE_ZENITH_NODES * SKYLUT_IRRADIANCE_AZIMUTH_NODES;
    int piece = slot / per_piece;
    int k = (slot - piece * per_piece) / SKYLUT_IRRADIANCE_AZIMUTH_NODES;
    int j = slot - piece * per_piece - k * SKYLUT_IRRADIANCE_AZIMUTH_NODES;
    if (slot < 0 || piece > 3) return vec3(0.0);
    float rows = float(SKYLUT_IRRADIANCE_ZENITH_NODES);
    float azimuths = float(SKYLUT_IRRADIANCE_AZIMUTH_NODES);
    SkylutIrradianceFrame f = skylut_irradiance_frame(p, altitude_m, up, sun, normal, ground_albedo);
    return skylut_irradiance_term(p, transmittance_texture, rayleigh_texture, mie_texture, f, piece,
                                  skylut_fejer_node(float(k), rows), skylut_fejer_weight(float(k), rows), j,
                                  2.0 * skylut_fejer_node(float(j), azimuths) - 1.0,
                                  skylut_fejer_weight(float(j), azimuths));
}

// The sky's irradiance on the surface, without the sun's disc: sky radiance over the normal's
// hemisphere (hemisphere_quadrature.glsl's rule: the camera's zenith angle in pieces cut at its
// horizon, each row of constant zenith angle a whole circle or its arc facing the normal), the
// sum of skylut_sky_irradiance_node over every slot in one invocation. The ground's own sky
// light is not reflected (a second bounce). What CpuSampler::sky_irradiance computes.
vec3 skylut_sky_irradiance(SkylutParams p, sampler2D transmittance_texture, sampler3D rayleigh_texture,
                           sampler3D mie_texture, float altitude_m, vec3 up, vec3 sun, vec3 normal,
                           vec3 ground_albedo)
{
    SkylutIrradianceFrame f = skylut_irradiance_frame(p, altitude_m, up, sun, normal, ground_albedo);
    float rows = float(SKYLUT_IRRADIANCE_ZENITH_NODES);
    float azimuths = float(SKYLUT_IRRADIANCE_AZIMUTH_NODES);
    // The rules' nodes and weights once (each Fejer weight is a loop of n/2 passes).
    float row_node[SKYLUT_IRRADIANCE_ZENITH_NODES];
    float row_rule[SKYLUT_IRRADIANCE_ZENITH_NODES];
    for (int k = 0; k < SKYLUT_IRRADIANCE_ZENITH_NODES; ++k) {
        row_node[k] = skylut_fejer_node(float(k), rows);
        row_rule[k] = skylut_fejer_weight(float(k), rows);
    }
    float arc_node[SKYLUT_IRRADIANCE_AZIMUTH_NODES];
    float arc_rule[SKYLUT_IRRADIANCE_AZIMUTH_NODES];
    for (int j = 0; j < SKYLUT_IRRADIANCE_AZIMUTH_NODES; ++j) {
        arc_node[j] = 2.0 * skylut_fejer_node(float(j), azimuths) - 1.0;
        arc_rule[j] = skylut_fejer_weight(float(j), azimuths);
    }
    vec3 e = vec3(0.0);
    for (int piece = 0; piece < 4; ++piece) {
        if (!(skylut_irradiance_cut(piece + 1, f.n_z, f.mu_h) > skylut_irradiance_cut(piece, f.n_z, f.mu_h)))
            continue;
        for (int k = 0; k < SKYLUT_IRRADIANCE_ZENITH_NODES; ++k)
            for (int j = 0; j < SKYLUT_IRRADIANCE_AZIMUTH_NODES; ++j)
                e += skylut_irradiance_term(p, transmittance_texture, rayleigh_texture, mie_texture, f, piece,
                                            row_node[k], row_rule[k], j, arc_node[j], arc_rule[j]);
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
