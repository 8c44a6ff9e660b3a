// Multiple scattering by iterated orders (Bruneton 2017, "Precomputed Atmospheric Scattering:
// a New Implementation": ComputeScatteringDensity, ComputeIndirectIrradiance and
// ComputeMultipleScattering, on a grid of our own). Per unit solar irradiance, order k >= 2:
//   J_k(x, v)  = sigma_s-weighted phase integral over the sphere of the radiance of order k - 1
//                arriving at x, sky plus ground:
//                J_k = int [sigma_R(h) P_R(v.w) + sigma_M(h) P_M(v.w)] L_in,k-1(x, w) dw,
//                L_in,k-1 = L_k-1(x, w) + T(x, g) albedo / pi E_k-2(g)   (w hitting the ground at g)
//   L_k(x, v)  = int_0^d T(x, y) J_k(y, v) dt                          (along the view ray)
//   E_k(x)     = int over the upper hemisphere of L_k(x, w) (w . z) dw   (E_0: the direct sun)
// Order 2 reads the single scattering with its phase functions applied at the exact angle
// (the grid holds the Rayleigh and Mie integrals without phase, smooth in nu), later orders the
// previous order's radiance. The bake sums J_k over k >= 2 and integrates the sum along every
// texel's ray into the multiple component, like the approximation's source term (skylut_add_node).
// The grids: the radiance L_k on the scattering table's altitude and view axes (the horizon
// seam kept: L steps there) from altitude_min_m to the top, a sun axis uniform in mu_s over
// [mu_s_lo, 1] (vertex-centred: a point whose sun is below its horizon still receives
// multiple scattering, so the axis goes below every horizon), and the table's nu axis; the
// density J_k on the same axes but a view axis uniform in mu over [-1, 1]: J is smooth across
// the horizon, and the table's ground half changes its directions with the altitude (near the
// ground every ground texel but the nadir is nearly horizontal), which interpolating J in
// altitude at a fixed view coordinate cannot follow.
// Layout: value[((i_r * size_mu + i_mu) * size_nu + i_nu) * size_mu_s + i_mu_s], the layout of
// skylut_single_scattering's output, which computes order 1 on the same rows.

typedef struct {
    __global const float4* value;  // .w = 0
    int size_r;                    // 0: no grid
    int size_mu;
    int size_mu_s;
    int size_nu;
    float mu_s_lo;                 // the sun axis's lowest cosine
    float altitude_min_m;          // the altitude axis's lowest row (rows from it to the top)
    int uniform_mu;                // view axis: 1 uniform in mu over [-1, 1] (the density, smooth
                                   // across the horizon), 0 the table's split at the horizon
} skylut_orders_grid;

// Interpolation along the sun axis: linear with the sun above the point's horizon (where the
// light grows about linearly with mu_s), geometric between positive values with the sun below it
// (`shadow`), exact for the exponential fall of the light in the planet's shadow, where the
// grid's values fall by orders of magnitude per cell and a linear mix overestimates them.
float4 skylut_orders_sun_mix(float4 a, float4 b, float f, bool shadow)
{
    if (!shadow) return mix(a, b, f);
    const float4 tiny = (float4)(1e-30f);
    float4 geometric = exp(mix(log(max(a, tiny)), log(max(b, tiny)), f));
    return select(mix(a, b, f), geometric, isgreater(a, (float4)(0.0f)) & isgreater(b, (float4)(0.0f)));
}

// Quadrilinear lookup on the grid at (h, mu, mu_s, nu), clamped to it (the sun axis:
// skylut_orders_sun_mix).
float4 skylut_orders_lookup(skylut_shell s, skylut_orders_grid g, float h, float mu, float mu_s, float nu)
{
    float R = s.bottom_radius_m, H = s.thickness_m;
    h = clamp(h, g.altitude_min_m, H);
    float n_mu = (float)g.size_mu, n_r = (float)g.size_r, n_nu = (float)g.size_nu;
    int y0;
    float fy;
    if (g.uniform_mu) {
        float ys = clamp(0.5f * (mu + 1.0f), 0.0f, 1.0f) * (n_mu - 1.0f);
        y0 = min((int)ys, g.size_mu - 2);
        fy = ys - (float)y0;
    } else {
        bool ground = skylut_ray_hits_ground(R, h, mu);
        float x_mu = ground ? skylut_x_mu_ground(R, h, mu) : skylut_x_mu_sky(R, H, h, mu);
        float v = skylut_v_mu(x_mu, n_mu, ground);
        y0 = (int)skylut_texel_index(v, n_mu);
        fy = skylut_texel_fraction(v, n_mu);
    }
    float w = skylut_tc_from_unit(skylut_x_r_domain(R, h, g.altitude_min_m, H), n_r);
    int z0 = (int)skylut_texel_index(w, n_r);
    float fz = skylut_texel_fraction(w, n_r);
    float xs = clamp((mu_s - g.mu_s_lo) / (1.0f - g.mu_s_lo), 0.0f, 1.0f) * (float)(g.size_mu_s - 1);
    int s0 = min((int)xs, g.size_mu_s - 2);
    float fs = xs - (float)s0;
    float x_nu = skylut_x_nu(mu, mu_s, nu);
    int k0 = (int)skylut_nu_slice(x_nu, n_nu);
    float fk = skylut_nu_fraction(x_nu, n_nu);
    bool shadow = mu_s < skylut_horizon_mu(R, h);
    float4 sum = (float4)(0.0f);
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dk = 0; dk < 2; ++dk) {
                float wt = (dz ? fz : 1.0f - fz) * (dy ? fy : 1.0f - fy) * (dk ? fk : 1.0f - fk);
                int base = (((z0 + dz) * g.size_mu + y0 + dy) * g.size_nu + k0 + dk) * g.size_mu_s + s0;
                sum += wt * skylut_orders_sun_mix(g.value[base], g.value[base + 1], fs, shadow);
            }
    return sum;
}

// The Mie phase function of the atmosphere: type 0 Cornette-Shanks, 1 Henyey-Greenstein.
float skylut_orders_mie_phase(int type, float g, float nu)
{
    return type == 1 ? skylut_henyey_greenstein_phase(g, nu) : skylut_cornette_shanks_phase(g, nu);
}

// What the previous order left: its sky radiance (or, for order 1, the single-scattering
// integrals without phase) and the ground irradiance one order before it.
typedef struct {
    skylut_orders_grid radiance;   // L_k-1 with phase; for order 1 the Rayleigh integral
    skylut_orders_grid mie;        // order 1 only: the Mie integral (size_r = 0 otherwise)
    __global const float4* ground_irradiance;  // E_k-2 at the ground over the grid's sun axis
    float4 rayleigh_scattering_per_m;          // beta_s at density 1 (.w = 0)
    float4 mie_scattering_per_m;
    int mie_phase_type;
    float mie_g;
} skylut_orders_source;

// Sky radiance of the previous order arriving at altitude h from direction (mu, nu).
float4 skylut_orders_sky(skylut_shell s, skylut_orders_source src, float h, float mu, float mu_s, float nu)
{
    float4 l = skylut_orders_lookup(s, src.radiance, h, mu, mu_s, nu);
    if (src.mie.size_r == 0) return l;
    return src.rayleigh_scattering_per_m * l * skylut_rayleigh_phase(nu)
         + src.mie_scattering_per_m * skylut_orders_lookup(s, src.mie, h, mu, mu_s, nu)
               * skylut_orders_mie_phase(src.mie_phase_type, src.mie_g, nu);
}

// Ground irradiance E at sun cosine mu_s on the grid's sun axis (skylut_orders_sun_mix).
float4 skylut_orders_ground_lookup(__global const float4* e, int size_mu_s, float mu_s_lo, float mu_s)
{
    float xs = clamp((mu_s - mu_s_lo) / (1.0f - mu_s_lo), 0.0f, 1.0f) * (float)(size_mu_s - 1);
    int s0 = min((int)xs, size_mu_s - 2);
    return skylut_orders_sun_mix(e[s0], e[s0 + 1], xs - (float)s0, mu_s < 0.0f);
}

// A unit direction at zenith cosine mu and azimuth phi (z up).
float3 skylut_orders_direction(float mu, float phi)
{
    float sin_t = sqrt(max(0.0f, 1.0f - mu * mu));
    return (float3)(sin_t * cos(phi), sin_t * sin(phi), mu);
}

// The sun's direction in the frame where the view (zenith cosine mu) lies in the x-z plane and
// the view-sun cosine is nu.
float3 skylut_orders_sun(float mu, float mu_s, float nu)
{
    float sin_v = sqrt(max(0.0f, 1.0f - mu * mu));
    float sx = sin_v > 1e-6f ? clamp((nu - mu * mu_s) / sin_v, -1.0f, 1.0f) : sqrt(max(0.0f, 1.0f - mu_s * mu_s));
    return (float3)(sx, sqrt(max(0.0f, 1.0f - sx * sx - mu_s * mu_s)), mu_s);
}

// J_k per grid cell. Directions: `mu_segments` 8-node Gauss-Legendre segments of the zenith
// cosine on each of [-1, mu_horizon] and [mu_horizon, 1] (the ground's edge is a step of the
// incoming radiance) times `phi_count` azimuth midpoints over [0, 2 pi).
// Work item (x, y): x = i_nu * size_mu_s + i_mu_s, y = i_r * size_mu + i_mu.
__kernel void skylut_orders_density(
    __global const skylut_view_ray* rows, __global const float* mu_s_values, skylut_shell s,
    __global const float4* optical_depth, int tau_size_mu, int tau_size_r,
    __global const float4* radiance, __global const float4* mie, int single,
    __global const float4* ground_irradiance,
    int size_r, int size_mu, int size_mu_s, int size_nu, float mu_s_lo, float altitude_min_m,
    float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m, int mie_phase_type, float mie_g,
    float4 ground_albedo, __constant float* gl, int mu_segments, int phi_count, __global float4* density_out)
{
    int x = (int)get_global_id(0), y = (int)get_global_id(1);
    int i_nu = x / size_mu_s, i_mu_s = x % size_mu_s;
    skylut_orders_grid prev = {radiance, size_r, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 0};
    skylut_orders_grid prev_mie = {mie, single ? size_r : 0, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 0};
    skylut_orders_source src = {prev, prev_mie, ground_irradiance, rayleigh_scattering_per_m,
                                mie_scattering_per_m, mie_phase_type, mie_g};
    skylut_tau_table tau = {optical_depth, tau_size_mu, tau_size_r};
    float R = s.bottom_radius_m;
    float h = rows[y].altitude_m, mu = rows[y].mu;
    float mu_s = mu_s_values[i_mu_s];
    float nu = skylut_nu_from_x(mu, mu_s, (float)i_nu / (float)(size_nu - 1));
    float3 v = (float3)(sqrt(max(0.0f, 1.0f - mu * mu)), 0.0f, mu);
    float3 sun = skylut_orders_sun(mu, mu_s, nu);
    float rho_r = skylut_density(s.rayleigh_inverse_scale_height_per_m, h);
    float rho_m = skylut_density(s.mie_inverse_scale_height_per_m, h);
    float mu_hz = skylut_horizon_mu(R, h);
    float4 j = (float4)(0.0f);
    for (int half_ = 0; half_ < 2; ++half_) {
        float lo = half_ == 0 ? -1.0f : mu_hz, hi = half_ == 0 ? mu_hz : 1.0f;
        for (int sub = 0; sub < mu_segments; ++sub) {
            float a = lo + (hi - lo) * (float)sub / (float)mu_segments;
            float c = a + 0.5f * (hi - lo) / (float)mu_segments, hw = 0.5f * (hi - lo) / (float)mu_segments;
            for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
                float mu_w = c + hw * gl[m];
                float w_mu = hw * gl[SKYLUT_GL_NODES + m] * (2.0f * M_PI_F / (float)phi_count);
                bool ground = half_ == 0 && skylut_ray_hits_ground(R, h, mu_w);
                float t_g = ground ? skylut_distance_to_ground(R, h, mu_w) : 0.0f;
                float4 t_ground = ground ? exp(-skylut_tau_lookup_half(s, tau, h, mu_w, true)) : (float4)(0.0f);
                for (int k = 0; k < phi_count; ++k) {
                    float3 w = skylut_orders_direction(mu_w, 2.0f * M_PI_F * ((float)k + 0.5f) / (float)phi_count);
                    float nu_w = clamp(dot(w, sun), -1.0f, 1.0f);
                    float4 l_in = skylut_orders_sky(s, src, h, mu_w, mu_s, nu_w);
                    if (ground) {  // Lambertian: radiance albedo / pi times the ground's irradiance
                        float mu_s_g = skylut_zenith_cosine_at_distance(R, h, mu_w, mu_s, nu_w, t_g);
                        l_in += t_ground * ground_albedo * (1.0f / M_PI_F)
                              * skylut_orders_ground_lookup(ground_irradiance, size_mu_s, mu_s_lo, mu_s_g);
                    }
                    float cos_vw = clamp(dot(v, w), -1.0f, 1.0f);
                    float4 sigma_phase = rayleigh_scattering_per_m * (rho_r * skylut_rayleigh_phase(cos_vw))
                                       + mie_scattering_per_m * (rho_m * skylut_orders_mie_phase(mie_phase_type, mie_g, cos_vw));
                    j += w_mu * sigma_phase * l_in;
                }
            }
        }
    }
    j.w = 0.0f;
    density_out[y * size_nu * size_mu_s + x] = j;
}

// L_k per grid cell: J_k integrated along the cell's view ray over the row's shared nodes
// (skylut_view_ray_nodes). Work item as for skylut_orders_density.
__kernel void skylut_orders_radiance(
    __global const skylut_view_ray* rows, __global const float* mu_s_values, skylut_shell s,
    __global const float4* density, int size_r, int size_mu, int size_mu_s, int size_nu, float mu_s_lo, float altitude_min_m,
    __global const skylut_ray_node* nodes, __global const int* node_count, int max_nodes,
    __global float4* radiance_out)
{
    int x = (int)get_global_id(0), y = (int)get_global_id(1);
    int i_nu = x / size_mu_s, i_mu_s = x % size_mu_s;
    skylut_orders_grid j = {density, size_r, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 1};
    float h = rows[y].altitude_m, mu = rows[y].mu;
    float r = s.bottom_radius_m + h;
    float mu_s = mu_s_values[i_mu_s];
    float nu = skylut_nu_from_x(mu, mu_s, (float)i_nu / (float)(size_nu - 1));
    float4 l = (float4)(0.0f);
    int n = node_count[y];
    for (int k = 0; k < n; ++k) {
        skylut_ray_node node = nodes[y * max_nodes + k];
        float mu_t = skylut_zenith_cosine_along_ray(r, mu, 1.0f, node.t_m, node.radius_m);
        float mu_s_t = skylut_zenith_cosine_along_ray(r, mu_s, nu, node.t_m, node.radius_m);
        float4 transmit = exp(-(s.rayleigh_extinction_per_m * node.rayleigh_column_m
                                + s.mie_extinction_per_m * node.mie_column_m
                                + s.absorption_extinction_per_m * node.absorption_column_m));
        l += node.weight_m * transmit * skylut_orders_lookup(s, j, node.altitude_m, mu_t, mu_s_t, nu);
    }
    l.w = 0.0f;
    radiance_out[y * size_nu * size_mu_s + x] = l;
}

// E_k at the ground per sun cosine of the grid's axis: the upper hemisphere (the ground's
// horizon is mu = 0) by `mu_segments` 8-node Gauss-Legendre segments in mu times `phi_count`
// azimuth midpoints, of the sky radiance of order k (skylut_orders_sky); with `direct`, E_0:
// the sun's own, T_sun mu_s (a point sun, as in the reference).
__kernel void skylut_orders_ground_irradiance(
    __global const float* mu_s_values, skylut_shell s, int direct,
    __global const float4* optical_depth, int tau_size_mu, int tau_size_r,
    __global const float4* radiance, __global const float4* mie, int single,
    int size_r, int size_mu, int size_mu_s, int size_nu, float mu_s_lo, float altitude_min_m,
    float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m, int mie_phase_type, float mie_g,
    __constant float* gl, int mu_segments, int phi_count, __global float4* irradiance_out)
{
    int i_mu_s = (int)get_global_id(0);
    skylut_orders_grid prev = {radiance, size_r, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 0};
    skylut_orders_grid prev_mie = {mie, single ? size_r : 0, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 0};
    skylut_orders_source src = {prev, prev_mie, 0, rayleigh_scattering_per_m, mie_scattering_per_m,
                                mie_phase_type, mie_g};
    float mu_s = mu_s_values[i_mu_s];
    if (direct) {
        skylut_tau_table tau = {optical_depth, tau_size_mu, tau_size_r};
        float4 e0 = mu_s > 0.0f ? mu_s * exp(-skylut_tau_lookup(s, tau, 0.0f, mu_s)) : (float4)(0.0f);
        e0.w = 0.0f;
        irradiance_out[i_mu_s] = e0;
        return;
    }
    float3 sun = (float3)(sqrt(max(0.0f, 1.0f - mu_s * mu_s)), 0.0f, mu_s);
    float4 e = (float4)(0.0f);
    for (int sub = 0; sub < mu_segments; ++sub) {
        float c = ((float)sub + 0.5f) / (float)mu_segments, hw = 0.5f / (float)mu_segments;
        for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
            float mu_w = c + hw * gl[m];
            float w_mu = hw * gl[SKYLUT_GL_NODES + m] * mu_w * (2.0f * M_PI_F / (float)phi_count);
            for (int k = 0; k < phi_count; ++k) {
                float3 w = skylut_orders_direction(mu_w, 2.0f * M_PI_F * ((float)k + 0.5f) / (float)phi_count);
                e += w_mu * skylut_orders_sky(s, src, 0.0f, mu_w, mu_s, clamp(dot(w, sun), -1.0f, 1.0f));
            }
        }
    }
    e.w = 0.0f;
    irradiance_out[i_mu_s] = e;
}
