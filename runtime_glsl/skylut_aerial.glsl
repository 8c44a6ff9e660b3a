// The aerial-perspective volume (docs/glsl_api.md "Aerial-perspective volume"): the light
// scattered into, and the transmittance along, every segment from the camera to a surface
// point, for one camera altitude and one sun, built once per frame and then sampled once per
// shaded point (the froxel volume of Hillaire 2020, on a direction chart instead of the
// screen, so it serves every view direction and needs no reprojection).
//
// Why not the tables: skylut_radiance_to_point subtracts two whole-ray lookups, S(camera ->
// end) - T S(point -> end), and on a short segment both are large next to their difference.
// The volume integrates the segment itself: along each chart direction, single scattering
// (Nishita et al. 1993) with the camera-to-point transmittance integrated on the same nodes and
// the sunlight at each node from the transmittance table (which is accurate to 1e-5), so its
// error is the quadrature's and the volume's interpolation, both measured.
//
// Layout: a 3D RGBA32F texture of B size_nu x size_mu x slices texels, linear filtering, clamp
// to edge. Columns: B = 3 blocks of size_nu (4 with the tables' multiple component,
// skylut_aerial_blocks), Rayleigh in-scattering, Mie in-scattering (each per unit solar
// irradiance, scattering coefficient applied, phase not applied: it is applied per point with
// the exact view-sun cosine), optical depth, and the multiple component's in-scattering (phases
// included, skylut_aerial_multiple_texel), each divided by the slice's depth (a mean per metre:
// the limit the point takes below the nearest slice) and stored as its natural log,
// ln(max(q / t, 1e-30)). Filtering the log is linear interpolation of ln q in
// ln t between slices, exact for any power law q ~ t^a: q ~ t on short segments, q ~ const
// once the segment leaves the dense air; filtering q / t itself measured p99 1.32-1.52 %
// instead of 0.71-1.14 % (32 rows, tests/test_aerial_vulkan.cpp). Within a block: the view-sun axis x_nu of
// the tables (skylut_x_nu) at nodes i / (size_nu - 1). Rows: skylut_aerial_x_mu at nodes
// j / (size_mu - 1). Slices: depth t_k = near (far / near)^(k / (slices - 1)).
// A camera above the top of the atmosphere is outside this chart: use skylut_radiance_to_point.
// Part of skylut.glsl: include that file, not this one.
#ifndef SKYLUT_AERIAL_GLSL
#define SKYLUT_AERIAL_GLSL

// The per-frame uniforms of the volume (32 bytes; std140 = std430 = scalar):
//     layout(std140, binding = N) uniform SkylutAerialBlock { SkylutAerialVolume skylut_aerial; };
struct SkylutAerialVolume {
    float size_nu;          // direction columns per block (the texture is 3 size_nu wide), >= 2
    float size_mu;          // direction rows, >= 2
    float slices;           // depth slices, >= 2
    float steps_per_slice;  // trapezoid intervals between two slices in the build, >= 1
    float near_m;           // depth of the first slice, m (> 0)
    float far_m;            // depth of the last slice, m (> near_m)
    float altitude_m;       // camera altitude above the ground this frame, m (inside the atmosphere)
    float mu_s;             // cosine of the sun zenith angle at the camera this frame
};

// Column blocks of the volume: Rayleigh, Mie and optical depth, and with the tables' multiple
// component (skylut_has_multiple_scattering) a fourth, its in-scattering.
float skylut_aerial_blocks(SkylutParams p)
{
    return skylut_has_multiple_scattering(p) ? 4.0 : 3.0;
}

// --- Build: one march per direction, slice after slice --------------------------------------

// The running integrals of one direction's march: at depth t_m, the optical depth from the
// camera and the unphased in-scattering (per unit solar irradiance, scattering coefficient not
// yet applied), with the integrand at t_m kept for the next trapezoid interval.
struct SkylutAerialMarch {
    float mu;                // the direction's view zenith cosine at the camera
    float nu;                // its view-sun cosine
    float t_m;               // depth reached, m
    vec3 optical_depth;      // camera to t_m, dimensionless
    vec3 rayleigh;           // integral of rho_R T(camera, x) T_sun(x) dx over [0, t_m], m
    vec3 mie;                // the same for rho_M, m
    vec3 extinction_per_m;   // extinction coefficient at t_m
    vec3 rayleigh_integrand; // rho_R T(camera, x) T_sun(x) at t_m
    vec3 mie_integrand;
};

// Extinction and the two unphased in-scattering integrands at depth t_m along the march's
// direction, for a transmittance from the camera of exp(-optical_depth). Below the ground the
// ray is continued at the ground's density and sunlight (no surface point lies there; the
// continuation only keeps the directions' values smooth for the chart's interpolation).
void skylut_aerial_integrand(SkylutParams p, SkylutAerialVolume v, sampler2D transmittance_texture,
                             float mu, float nu, float t_m, vec3 optical_depth, out vec3 extinction_per_m,
                             out vec3 rayleigh_integrand, out vec3 mie_integrand)
{
    float R = p.bottom_radius_m;
    float h = clamp(skylut_altitude_along_ray(R, v.altitude_m, mu, t_m), 0.0, p.thickness_m);
    float mu_s = skylut_zenith_cosine_at_distance(R, v.altitude_m, mu, v.mu_s, nu, t_m);
    float rho_r;
    float rho_m;
    extinction_per_m = skylut_extinction_per_m(p, h, rho_r, rho_m);
    // Sunlight through the transmittance table; 0 in the planet's shadow (a point sun, as the
    // tables and the reference assume).
    vec3 light = exp(-optical_depth) * skylut_sun_transmittance(p, transmittance_texture, h, mu_s);
    rayleigh_integrand = rho_r * light;
    mie_integrand = rho_m * light;
}

// The march of chart node (column, row) at the camera: depth 0, nothing integrated yet.
SkylutAerialMarch skylut_aerial_march_start(SkylutParams p, SkylutAerialVolume v, sampler2D transmittance_texture,
                                            ivec2 node)
{
    SkylutAerialMarch m;
    m.mu = skylut_aerial_mu_from_x(skylut_node_unit(float(node.y), v.size_mu));
    m.nu = skylut_nu_from_x(m.mu, v.mu_s, skylut_node_unit(float(node.x), v.size_nu));
    m.t_m = 0.0;
    m.optical_depth = vec3(0.0);
    m.rayleigh = vec3(0.0);
    m.mie = vec3(0.0);
    skylut_aerial_integrand(p, v, transmittance_texture, m.mu, m.nu, 0.0, vec3(0.0), m.extinction_per_m,
                            m.rayleigh_integrand, m.mie_integrand);
    return m;
}

// Advances the march to slice k's depth with steps_per_slice trapezoid intervals (the first
// slice from the camera, each later one from the slice before it).
void skylut_aerial_march_to_slice(SkylutParams p, SkylutAerialVolume v, sampler2D transmittance_texture,
                                  int slice, inout SkylutAerialMarch m)
{
    float t_end = skylut_aerial_depth_from_unit(skylut_node_unit(float(slice), v.slices), v.near_m, v.far_m);
    int steps = max(int(v.steps_per_slice), 1);
    float t_start = m.t_m;
    float dt = (t_end - t_start) / float(steps);
    for (int j = 1; j <= steps; ++j) {
        float t = j == steps ? t_end : t_start + float(j) * dt;
        // The optical depth to t first (trapezoid on the extinction, with the value at t taken
        // at the running depth's altitude), then the in-scattering with it.
        float R = p.bottom_radius_m;
        float h = clamp(skylut_altitude_along_ray(R, v.altitude_m, m.mu, t), 0.0, p.thickness_m);
        float rho_r;
        float rho_m;
        vec3 extinction = skylut_extinction_per_m(p, h, rho_r, rho_m);
        vec3 optical_depth = m.optical_depth + 0.5 * dt * (m.extinction_per_m + extinction);
        vec3 rayleigh_integrand;
        vec3 mie_integrand;
        skylut_aerial_integrand(p, v, transmittance_texture, m.mu, m.nu, t, optical_depth, extinction,
                                rayleigh_integrand, mie_integrand);
        m.rayleigh += 0.5 * dt * (m.rayleigh_integrand + rayleigh_integrand);
        m.mie += 0.5 * dt * (m.mie_integrand + mie_integrand);
        m.optical_depth = optical_depth;
        m.extinction_per_m = extinction;
        m.rayleigh_integrand = rayleigh_integrand;
        m.mie_integrand = mie_integrand;
    }
    m.t_m = t_end;
}

// The three texels of the march at its slice: Rayleigh at (column, row, slice), Mie at
// (size_nu + column, row, slice), optical depth at (2 size_nu + column, row, slice).
void skylut_aerial_texels(SkylutParams p, SkylutAerialMarch m, out vec4 rayleigh_texel, out vec4 mie_texel,
                          out vec4 optical_depth_texel)
{
    float inverse_depth = 1.0 / m.t_m;
    // The log of the means per metre (layout above); 1e-30 keeps a segment in the planet's
    // shadow finite (exp gives 0 back to float precision).
    rayleigh_texel = vec4(log(max(p.rayleigh_scattering_per_m * m.rayleigh * inverse_depth, vec3(1e-30))), 1.0);
    mie_texel = vec4(log(max(p.mie_scattering_per_m * m.mie * inverse_depth, vec3(1e-30))), 1.0);
    optical_depth_texel = vec4(log(max(m.optical_depth * inverse_depth, vec3(1e-30))), 1.0);
}

// The multiple component of the march's whole ray at the camera, M(camera) per unit solar
// irradiance (skylut_multiple_scattering): once per direction, for each slice's texel.
vec3 skylut_aerial_multiple_at_camera(SkylutParams p, SkylutAerialVolume v, sampler3D rayleigh_texture,
                                      SkylutAerialMarch m)
{
    bool ground = skylut_ray_hits_ground(p.bottom_radius_m, v.altitude_m, m.mu);
    return skylut_multiple_scattering(p, rayleigh_texture, v.altitude_m, m.mu, v.mu_s, m.nu, ground);
}

// The fourth block's texel (skylut_aerial_blocks = 4) at the march's slice: the multiple
// component scattered into the segment from the camera, M(camera) - T M(point) per unit solar
// irradiance with T the march's transmittance (additive along the ray like single scattering,
// as in skylut_radiance_to_point; the point clamped to the ray's end, where M is 0). Its mean
// per metre, as a log like the other texels. multiple_camera: skylut_aerial_multiple_at_camera.
vec4 skylut_aerial_multiple_texel(SkylutParams p, SkylutAerialVolume v, sampler3D rayleigh_texture,
                                  SkylutAerialMarch m, vec3 multiple_camera)
{
    bool ground;
    float t = skylut_clamp_to_ray(p, v.altitude_m, m.mu, m.t_m, ground);
    float h_t;
    float mu_t;
    float mu_s_t;
    skylut_point_on_ray(p, v.altitude_m, m.mu, v.mu_s, m.nu, t, h_t, mu_t, mu_s_t);
    vec3 segment = multiple_camera
                 - exp(-m.optical_depth) * skylut_multiple_scattering(p, rayleigh_texture, h_t, mu_t, mu_s_t, m.nu, ground);
    return vec4(log(max(max(segment, vec3(0.0)) / m.t_m, vec3(1e-30))), 1.0);
}

// --- Per shaded point ------------------------------------------------------------------------

// Radiance scattered into the view ray between the frame's camera and the point at distance_m
// along it (mu: the view zenith cosine, nu: the view-sun cosine), and the transmittance between
// them: three trilinear fetches (four with the multiple component) and the phase functions of
// the exact nu. Below the first slice's depth the point takes that slice's means per metre;
// beyond the last, the last's.
vec3 skylut_aerial_radiance(SkylutParams p, SkylutAerialVolume v, sampler3D aerial_texture, float mu, float nu,
                            float distance_m, out vec3 transmittance)
{
    float t = max(distance_m, 0.0);
    float blocks = skylut_aerial_blocks(p);
    vec3 size = vec3(blocks * v.size_nu, v.size_mu, v.slices);
    float u = skylut_tc_from_unit(skylut_x_nu(mu, v.mu_s, nu), v.size_nu);
    float y = skylut_tc_from_unit(skylut_aerial_x_mu(mu), v.size_mu);
    float z = skylut_tc_from_unit(skylut_aerial_depth_unit(t, v.near_m, v.far_m), v.slices);
    vec3 rayleigh = t * exp(skylut_filter_3d(aerial_texture, vec3(u / blocks, y, z), size));
    vec3 mie = t * exp(skylut_filter_3d(aerial_texture, vec3((1.0 + u) / blocks, y, z), size));
    transmittance = exp(-t * exp(skylut_filter_3d(aerial_texture, vec3((2.0 + u) / blocks, y, z), size)));
    vec3 radiance = skylut_apply_phase(p, rayleigh, mie, nu);
    if (blocks > 3.5)
        radiance += p.solar_irradiance * t * exp(skylut_filter_3d(aerial_texture, vec3((3.0 + u) / blocks, y, z), size));
    return radiance;
}

// With direction vectors: up the unit local zenith at the camera, view_dir and sun_dir unit
// vectors in the same frame (sun_dir towards the sun; its zenith cosine is the frame's mu_s).
vec3 skylut_aerial_radiance(SkylutParams p, SkylutAerialVolume v, sampler3D aerial_texture, vec3 up,
                            vec3 view_dir, vec3 sun_dir, float distance_m, out vec3 transmittance)
{
    return skylut_aerial_radiance(p, v, aerial_texture, dot(view_dir, up), clamp(dot(view_dir, sun_dir), -1.0, 1.0),
                                  distance_m, transmittance);
}

#endif  // SKYLUT_AERIAL_GLSL
