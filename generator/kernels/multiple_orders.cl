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
// previous order's radiance. The sphere's directions are placed in the sun's frame, so the
// radiance arriving at a grid point (altitude, sun cosine) does not depend on the view: it is
// looked up once per point and direction (skylut_orders_incoming) and every view direction's J
// is a phase-weighted sum of it (skylut_orders_density): size_mu x size_nu (384) times fewer
// lookups than a set per cell. The bake sums J_k over k >= 2 (and the orders above the last as a
// geometric series: multiple_orders.cpp) and integrates the sum along every texel's ray into the
// multiple component (skylut_orders_ray_integral), like the approximation's source term.
// The grids: the radiance L_k, scaled by H / d as the table's texels are (d: the ray's length;
// skylut_orders_sky), on the scattering table's altitude and view axes (the horizon seam kept: L
// steps there) from altitude_min_m to the top, a sun axis over mu_s in
// [mu_s_lo, 1] in two uniform pieces (skylut_orders_sun_position; vertex-centred: a point whose
// sun is below its horizon still receives multiple scattering, so the axis goes below every
// horizon), and the table's nu axis; the
// density J_k per unit scattering coefficient (J / sigma_s, skylut_orders_density) on the same
// axes but a view axis uniform in mu over [-1, 1]: J is smooth across
// the horizon, and the table's ground half changes its directions with the altitude (near the
// ground every ground texel but the nadir is nearly horizontal), which interpolating J in
// altitude at a fixed view coordinate cannot follow.
// Layout: value[((i_r * size_mu + i_mu) * size_nu + i_nu) * size_mu_s + i_mu_s], the layout of
// skylut_single_scattering's output, which computes order 1 on the same rows.

typedef struct {
    __global const float4* value;  // .w = 0
    __global const float4* log_value;  // log(max(value, 1e-30)) (skylut_orders_log), for the sun axis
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
// la, lb: the values' logarithms (skylut_orders_log), stored beside the grids so that a lookup
// pays one exp per corner, not two logs and an exp.
float4 skylut_orders_sun_mix(float4 a, float4 b, float4 la, float4 lb, float f, bool shadow)
{
    if (!shadow) return mix(a, b, f);
    return select(mix(a, b, f), exp(mix(la, lb, f)), isgreater(a, (float4)(0.0f)) & isgreater(b, (float4)(0.0f)));
}

// The logarithm the grids store beside their values, floored for the values <= 0 that the
// geometric mix leaves to the linear one.
float4 skylut_orders_log(float4 v)
{
    return log(max(v, (float4)(1e-30f)));
}

// A grid's logarithms from its values (the grids the host writes: order 1 and the summed
// density). Work item: the cell.
__kernel void skylut_orders_logarithms(__global const float4* value, __global float4* log_out)
{
    int i = (int)get_global_id(0);
    log_out[i] = skylut_orders_log(value[i]);
}

// The grid's sun axis: the fractional cell index of mu_s (skylut_x_mu_s_orders; with size - 1 a
// multiple of 15 the knee is a grid node, so each piece interpolates between nodes of its own).
float skylut_orders_sun_position(float mu_s, float mu_s_lo, int size)
{
    return skylut_x_mu_s_orders(mu_s, mu_s_lo) * (float)(size - 1);
}

// The part of a grid lookup that depends on the point and the view zenith only: the altitude and
// view cells and the point's horizon (for the sun axis's mix), shared by every sun and view-sun
// angle at that point (skylut_orders_view_nodes).
typedef struct {
    int z0;            // altitude cell and fraction
    int y0;            // view cell and fraction
    float fz;
    float fy;
    float horizon_mu;  // the horizon's zenith cosine at the (clamped) altitude
} skylut_orders_point;

skylut_orders_point skylut_orders_point_at(skylut_shell s, int size_r, int size_mu, float altitude_min_m,
                                           int uniform_mu, float h, float mu)
{
    float R = s.bottom_radius_m, H = s.thickness_m;
    h = clamp(h, altitude_min_m, H);
    float n_mu = (float)size_mu, n_r = (float)size_r;
    skylut_orders_point p;
    if (uniform_mu) {
        float ys = clamp(0.5f * (mu + 1.0f), 0.0f, 1.0f) * (n_mu - 1.0f);
        p.y0 = min((int)ys, size_mu - 2);
        p.fy = ys - (float)p.y0;
    } else {
        bool ground = skylut_ray_hits_ground(R, h, mu);
        float x_mu = ground ? skylut_x_mu_ground(R, h, mu) : skylut_x_mu_sky(R, H, h, mu);
        float v = skylut_v_mu(x_mu, n_mu, ground);
        p.y0 = (int)skylut_texel_index(v, n_mu);
        p.fy = skylut_texel_fraction(v, n_mu);
    }
    float w = skylut_tc_from_unit(skylut_x_r_domain(R, h, altitude_min_m, H), n_r);
    p.z0 = (int)skylut_texel_index(w, n_r);
    p.fz = skylut_texel_fraction(w, n_r);
    p.horizon_mu = skylut_horizon_mu(R, h);
    return p;
}

// The rest of the lookup at point p, view zenith cosine mu there, sun mu_s and view-sun nu.
float4 skylut_orders_lookup_point(skylut_orders_grid g, skylut_orders_point p, float mu, float mu_s, float nu)
{
    float n_nu = (float)g.size_nu;
    float xs = skylut_orders_sun_position(mu_s, g.mu_s_lo, g.size_mu_s);
    int s0 = min((int)xs, g.size_mu_s - 2);
    float fs = xs - (float)s0;
    float x_nu = skylut_x_nu(mu, mu_s, nu);
    int k0 = (int)skylut_nu_slice(x_nu, n_nu);
    float fk = skylut_nu_fraction(x_nu, n_nu);
    bool shadow = mu_s < p.horizon_mu;
    float4 sum = (float4)(0.0f);
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dk = 0; dk < 2; ++dk) {
                float wt = (dz ? p.fz : 1.0f - p.fz) * (dy ? p.fy : 1.0f - p.fy) * (dk ? fk : 1.0f - fk);
                int base = (((p.z0 + dz) * g.size_mu + p.y0 + dy) * g.size_nu + k0 + dk) * g.size_mu_s + s0;
                sum += wt * (shadow ? skylut_orders_sun_mix(g.value[base], g.value[base + 1], g.log_value[base],
                                                            g.log_value[base + 1], fs, true)
                                    : mix(g.value[base], g.value[base + 1], fs));
            }
    return sum;
}

// Quadrilinear lookup on the grid at (h, mu, mu_s, nu), clamped to it (the sun axis:
// skylut_orders_sun_mix).
float4 skylut_orders_lookup(skylut_shell s, skylut_orders_grid g, float h, float mu, float mu_s, float nu)
{
    skylut_orders_point p = skylut_orders_point_at(s, g.size_r, g.size_mu, g.altitude_min_m, g.uniform_mu, h, mu);
    return skylut_orders_lookup_point(g, p, mu, mu_s, nu);
}

// A view ray's quadrature node with what the density's lookups there share: the weight times
// the transmittance from the camera, and the point on the density's grid.
typedef struct {
    float4 weight_transmit;  // node weight (m) x T(camera -> node) x sigma_s there (1/m), .w = 0
    skylut_orders_point p;   // on the density's grid (view axis uniform in mu)
    float t_m;               // distance from the camera
    float radius_m;          // from the planet's centre
    float mu_t;              // the view's zenith cosine at the node
} skylut_orders_node;

// Per view ray and node of skylut_view_ray_nodes (work item: node k, row y; rows' nodes beyond
// their count are left alone): the nodes of the density's integral along the ray, for the
// orders' radiance (the orders' rows) and the bake's multiple component (the table's rows).
__kernel void skylut_orders_view_nodes(__global const skylut_view_ray* rows, skylut_shell s, int size_r, int size_mu,
                                       float altitude_min_m, float4 rayleigh_scattering_per_m,
                                       float4 mie_scattering_per_m, __global const skylut_ray_node* nodes,
                                       __global const int* node_count, int max_nodes,
                                       __global skylut_orders_node* out)
{
    int k = (int)get_global_id(0), y = (int)get_global_id(1);
    if (k >= node_count[y]) return;
    skylut_ray_node node = nodes[y * max_nodes + k];
    float r = s.bottom_radius_m + rows[y].altitude_m, mu = rows[y].mu;
    skylut_orders_node o;
    o.mu_t = skylut_zenith_cosine_along_ray(r, mu, 1.0f, node.t_m, node.radius_m);
    float4 transmit = exp(-(s.rayleigh_extinction_per_m * node.rayleigh_column_m
                            + s.mie_extinction_per_m * node.mie_column_m
                            + s.absorption_extinction_per_m * node.absorption_column_m));
    o.weight_transmit = node.weight_m * transmit
                      * (rayleigh_scattering_per_m * node.rayleigh_density + mie_scattering_per_m * node.mie_density);
    o.weight_transmit.w = 0.0f;
    o.p = skylut_orders_point_at(s, size_r, size_mu, altitude_min_m, 1, node.altitude_m, o.mu_t);
    o.t_m = node.t_m;
    o.radius_m = node.radius_m;
    out[y * max_nodes + k] = o;
}

// The density J integrated along a view ray from (radius r, sun mu_s, view-sun nu) over its
// nodes: the sum of weight x T x sigma_s x (J / sigma_s) at each.
float4 skylut_orders_ray_integral(skylut_orders_grid j, __global const skylut_orders_node* nodes, int n, float r,
                                  float mu_s, float nu)
{
    float4 l = (float4)(0.0f);
    for (int k = 0; k < n; ++k) {
        skylut_orders_node o = nodes[k];
        float mu_s_t = skylut_zenith_cosine_along_ray(r, mu_s, nu, o.t_m, o.radius_m);
        l += o.weight_transmit * skylut_orders_lookup_point(j, o.p, o.mu_t, mu_s_t, nu);
    }
    return l;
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

// Sky radiance of the previous order arriving at altitude h from direction (mu, nu). The grids
// hold L H / d, as the table holds its texels (docs/lut_format.md "Why H / d"), and for the
// same reason: along the view axis, uniform in d, L saturates with d (optically thick near the
// horizon), and a linear mix of L reads order 2 at the zenith at noon 1.1 % low (blue), of
// L / d 0.2 % (docs/accuracy.md "Iterated orders"). d at the grid's clamped altitude.
float4 skylut_orders_sky(skylut_shell s, skylut_orders_source src, float h, float mu, float mu_s, float nu)
{
    float R = s.bottom_radius_m, H = s.thickness_m;
    float h_grid = clamp(h, src.radiance.altitude_min_m, H);
    float d_over_h = skylut_distance_to_end(R, H, h_grid, mu, skylut_ray_hits_ground(R, h_grid, mu)) / H;
    float4 l = skylut_orders_lookup(s, src.radiance, h, mu, mu_s, nu);
    if (src.mie.size_r == 0) return d_over_h * l;
    return d_over_h * (src.rayleigh_scattering_per_m * l * skylut_rayleigh_phase(nu)
                       + src.mie_scattering_per_m * skylut_orders_lookup(s, src.mie, h, mu, mu_s, nu)
                             * skylut_orders_mie_phase(src.mie_phase_type, src.mie_g, nu));
}

// Ground irradiance E at sun cosine mu_s on the grid's sun axis (skylut_orders_sun_mix).
float4 skylut_orders_ground_lookup(__global const float4* e, int size_mu_s, float mu_s_lo, float mu_s)
{
    float xs = skylut_orders_sun_position(mu_s, mu_s_lo, size_mu_s);
    int s0 = min((int)xs, size_mu_s - 2);
    return skylut_orders_sun_mix(e[s0], e[s0 + 1], skylut_orders_log(e[s0]), skylut_orders_log(e[s0 + 1]),
                                 xs - (float)s0, mu_s < 0.0f);
}

// A unit direction at zenith cosine mu and azimuth phi (z up).
float3 skylut_orders_direction(float mu, float phi)
{
    float sin_t = sqrt(max(0.0f, 1.0f - mu * mu));
    return (float3)(sin_t * cos(phi), sin_t * sin(phi), mu);
}

// The density's sphere quadrature at altitude h, in the frame where the sun has azimuth 0:
// `mu_segments` 8-node Gauss-Legendre segments of the zenith cosine on each of [-1, mu_horizon]
// and [mu_horizon, 1] (the ground's edge is a step of the incoming radiance) times `phi_count`
// azimuth midpoints over [0, 2 pi). Node d: .xyz its direction, .w its weight (sr).
float4 skylut_orders_sphere_node(float R, float h, __constant float* gl, int mu_segments, int phi_count, int d)
{
    int k = d % phi_count, m = (d / phi_count) % SKYLUT_GL_NODES;
    int sub = (d / (phi_count * SKYLUT_GL_NODES)) % mu_segments;
    int half_ = d / (phi_count * SKYLUT_GL_NODES * mu_segments);
    float mu_hz = skylut_horizon_mu(R, h);
    float lo = half_ == 0 ? -1.0f : mu_hz, hi = half_ == 0 ? mu_hz : 1.0f;
    float hw = 0.5f * (hi - lo) / (float)mu_segments;
    float c = lo + (2.0f * (float)sub + 1.0f) * hw;
    float mu_w = c + hw * gl[m];
    float3 w = skylut_orders_direction(mu_w, 2.0f * M_PI_F * ((float)k + 0.5f) / (float)phi_count);
    return (float4)(w, hw * gl[SKYLUT_GL_NODES + m] * (2.0f * M_PI_F / (float)phi_count));
}

// The sphere quadrature's nodes per grid altitude: nodes_out[i_r * count + d]
// (skylut_orders_sphere_node). Work item (d, i_r).
__kernel void skylut_orders_sphere_nodes(__global const skylut_view_ray* rows, int size_mu, skylut_shell s,
                                         __constant float* gl, int mu_segments, int phi_count,
                                         __global float4* nodes_out)
{
    int d = (int)get_global_id(0), i_r = (int)get_global_id(1), count = (int)get_global_size(0);
    nodes_out[i_r * count + d] =
        skylut_orders_sphere_node(s.bottom_radius_m, rows[i_r * size_mu].altitude_m, gl, mu_segments, phi_count, d);
}

// The radiance of the previous order arriving at each grid point (altitude, sun cosine) from
// each node of its sphere quadrature, sky plus ground: it does not depend on the view, so the
// density of every view direction at the point reuses it (skylut_orders_density).
// incoming_out[(i_r * size_mu_s + i_mu_s) * count + d]. Work item (d, i_r * size_mu_s + i_mu_s).
__kernel void skylut_orders_incoming(
    __global const skylut_view_ray* rows, __global const float* mu_s_values, skylut_shell s,
    __global const float4* optical_depth, int tau_size_mu, int tau_size_r,
    __global const float4* radiance, __global const float4* radiance_log, __global const float4* mie,
    __global const float4* mie_log, int single, __global const float4* ground_irradiance,
    int size_r, int size_mu, int size_mu_s, int size_nu, float mu_s_lo, float altitude_min_m,
    float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m, int mie_phase_type, float mie_g,
    float4 ground_albedo, __global const float4* sphere_nodes, __global float4* incoming_out)
{
    int d = (int)get_global_id(0), y = (int)get_global_id(1), count = (int)get_global_size(0);
    int i_r = y / size_mu_s, i_mu_s = y % size_mu_s;
    skylut_orders_grid prev = {radiance, radiance_log, size_r, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 0};
    skylut_orders_grid prev_mie = {mie, mie_log, single ? size_r : 0, size_mu, size_mu_s, size_nu, mu_s_lo,
                                   altitude_min_m, 0};
    skylut_orders_source src = {prev, prev_mie, ground_irradiance, rayleigh_scattering_per_m,
                                mie_scattering_per_m, mie_phase_type, mie_g};
    float R = s.bottom_radius_m;
    float h = rows[i_r * size_mu].altitude_m, mu_s = mu_s_values[i_mu_s];
    float4 node = sphere_nodes[i_r * count + d];
    float3 sun = (float3)(sqrt(max(0.0f, 1.0f - mu_s * mu_s)), 0.0f, mu_s);
    float mu_w = node.z, nu_w = clamp(dot(node.xyz, sun), -1.0f, 1.0f);
    float4 l_in = skylut_orders_sky(s, src, h, mu_w, mu_s, nu_w);
    if (skylut_ray_hits_ground(R, h, mu_w)) {  // Lambertian: radiance albedo / pi times the ground's irradiance
        skylut_tau_table tau = {optical_depth, tau_size_mu, tau_size_r};
        float t_g = skylut_distance_to_ground(R, h, mu_w);
        float mu_s_g = skylut_zenith_cosine_at_distance(R, h, mu_w, mu_s, nu_w, t_g);
        l_in += exp(-skylut_tau_lookup_half(s, tau, h, mu_w, true)) * ground_albedo * (1.0f / M_PI_F)
              * skylut_orders_ground_lookup(ground_irradiance, size_mu_s, mu_s_lo, mu_s_g);
    }
    l_in.w = 0.0f;
    incoming_out[y * count + d] = l_in;
}

// The Rayleigh phase is a quadratic in the cosine, 3 / (16 pi) (1 + (v.w)^2), so its weighted
// sum over the sphere's directions w is a quadratic form in the view v: 3 / (16 pi) (A + v^T B v)
// with A = sum wt L(w) and B = sum wt L(w) w w^T, the same for every view at a point. Per grid
// point (altitude, sun cosine) its 7 moments: A, B_xx, B_yy, B_zz, B_xy, B_xz, B_yz
// (moments_out[7 (i_r * size_mu_s + i_mu_s) + m]). Work item: the point.
__kernel void skylut_orders_rayleigh_moments(__global const float4* sphere_nodes, int count, int size_mu_s,
                                             __global const float4* incoming, __global float4* moments_out)
{
    int y = (int)get_global_id(0), i_r = y / size_mu_s;
    __global const float4* node = sphere_nodes + i_r * count;
    __global const float4* l_in = incoming + y * count;
    float4 m[7] = {(float4)(0.0f), (float4)(0.0f), (float4)(0.0f), (float4)(0.0f), (float4)(0.0f), (float4)(0.0f),
                   (float4)(0.0f)};
    for (int d = 0; d < count; ++d) {
        float4 n = node[d];
        float4 l = n.w * l_in[d];
        m[0] += l;
        m[1] += (n.x * n.x) * l;
        m[2] += (n.y * n.y) * l;
        m[3] += (n.z * n.z) * l;
        m[4] += (n.x * n.y) * l;
        m[5] += (n.x * n.z) * l;
        m[6] += (n.y * n.z) * l;
    }
    for (int k = 0; k < 7; ++k) moments_out[7 * y + k] = m[k];
}

// J_k per grid cell: the phase-weighted sum of the incoming radiance over the point's sphere
// quadrature (skylut_orders_incoming), the view placed in the sun's frame at the cell's nu; the
// Rayleigh part from the point's moments (skylut_orders_rayleigh_moments), the Mie part term by
// term. Work item (x, y): x = i_nu * size_mu_s + i_mu_s, y = i_r * size_mu + i_mu.
__kernel void skylut_orders_density(
    __global const skylut_view_ray* rows, __global const float* mu_s_values, skylut_shell s,
    int size_mu, int size_mu_s, int size_nu, float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m,
    int mie_phase_type, float mie_g, __global const float4* sphere_nodes, int count,
    __global const float4* incoming, __global const float4* rayleigh_moments, __global float4* density_out,
    __global float4* density_log_out)
{
    int x = (int)get_global_id(0), y = (int)get_global_id(1);
    int i_nu = x / size_mu_s, i_mu_s = x % size_mu_s, i_r = y / size_mu;
    float h = rows[y].altitude_m, mu = rows[y].mu;
    float mu_s = mu_s_values[i_mu_s];
    float nu = skylut_nu_from_x(mu, mu_s, (float)i_nu / (float)(size_nu - 1));
    // The view at azimuth phi_v from the sun's: nu = mu mu_s + sin_v sin_s cos(phi_v).
    float sin_v = sqrt(max(0.0f, 1.0f - mu * mu)), sin_s = sqrt(max(0.0f, 1.0f - mu_s * mu_s));
    float cos_phi = sin_v * sin_s > 1e-6f ? clamp((nu - mu * mu_s) / (sin_v * sin_s), -1.0f, 1.0f) : 1.0f;
    float3 v = (float3)(sin_v * cos_phi, sin_v * sqrt(max(0.0f, 1.0f - cos_phi * cos_phi)), mu);
    float rho_r = skylut_density(s.rayleigh_inverse_scale_height_per_m, h);
    float rho_m = skylut_density(s.mie_inverse_scale_height_per_m, h);
    __global const float4* node = sphere_nodes + i_r * count;
    __global const float4* l_in = incoming + (i_r * size_mu_s + i_mu_s) * count;
    __global const float4* m = rayleigh_moments + 7 * (i_r * size_mu_s + i_mu_s);
    float4 j_r = skylut_rayleigh_phase(0.0f)  // 3 / (16 pi)
               * (m[0] + (v.x * v.x) * m[1] + (v.y * v.y) * m[2] + (v.z * v.z) * m[3]
                  + 2.0f * ((v.x * v.y) * m[4] + (v.x * v.z) * m[5] + (v.y * v.z) * m[6]));
    // The Mie part divided by the rule's own integral of the phase (1 exactly): the forward peak
    // falls between the sphere's nodes, and the sum without it reads order 2 at the zenith at
    // noon 0.8 % low (red), with it 0.4 % low (twice the zenith nodes and twice the azimuths,
    // without it: 0.1 % high).
    float4 j_m = (float4)(0.0f);
    float phase_sum = 0.0f;
    for (int d = 0; d < count; ++d) {
        float4 n = node[d];
        float w = n.w * skylut_orders_mie_phase(mie_phase_type, mie_g, clamp(dot(v, n.xyz), -1.0f, 1.0f));
        phase_sum += w;
        j_m += w * l_in[d];
    }
    j_m /= phase_sum;
    // Stored per unit scattering coefficient: J / sigma_s changes slowly with the altitude, J with
    // the density's exponentials (the Mie scale height is 1.2 km, the grid's rows up to 2.4 km
    // apart at 5 km), which a linear mix overestimates: 32 rows instead of 16 moved the sky
    // irradiance at 5 km by up to 0.47 %, and by 0.09 % with J / sigma_s. The lookups multiply
    // sigma_s back at their own altitude (skylut_orders_view_nodes).
    float4 sigma_r = rayleigh_scattering_per_m * rho_r, sigma_m = mie_scattering_per_m * rho_m;
    float4 sigma_s = sigma_r + sigma_m;
    float4 j = select((float4)(0.0f), (sigma_r * j_r + sigma_m * j_m) / sigma_s, isgreater(sigma_s, (float4)(0.0f)));
    j.w = 0.0f;
    density_out[y * size_nu * size_mu_s + x] = j;
    density_log_out[y * size_nu * size_mu_s + x] = skylut_orders_log(j);
}

// L_k per grid cell: J_k integrated along the cell's view ray over the row's shared nodes
// (skylut_view_ray_nodes, with their lookups' shared part: skylut_orders_view_nodes). Work item
// as for skylut_orders_density.
__kernel void skylut_orders_radiance(
    __global const skylut_view_ray* rows, __global const float* mu_s_values, skylut_shell s,
    __global const float4* density, __global const float4* density_log, int size_r, int size_mu, int size_mu_s,
    int size_nu, float mu_s_lo, float altitude_min_m, float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m,
    __global const skylut_orders_node* nodes, __global const int* node_count, int max_nodes,
    __global float4* radiance_out, __global float4* radiance_log_out)
{
    int x = (int)get_global_id(0), y = (int)get_global_id(1);
    int i_nu = x / size_mu_s, i_mu_s = x % size_mu_s;
    skylut_orders_grid j = {density, density_log, size_r, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 1};
    float r = s.bottom_radius_m + rows[y].altitude_m, mu = rows[y].mu;
    float mu_s = mu_s_values[i_mu_s];
    float nu = skylut_nu_from_x(mu, mu_s, (float)i_nu / (float)(size_nu - 1));
    // Stored as L H / d (skylut_orders_sky); at d = 0 its limit, H sigma_s J at the point.
    float H = s.thickness_m, d = rows[y].length_m, h = rows[y].altitude_m;
    float4 l;
    if (d > 0.0f) {
        l = (H / d) * skylut_orders_ray_integral(j, nodes + y * max_nodes, node_count[y], r, mu_s, nu);
    } else {
        l = H * skylut_scattering_at(s, rayleigh_scattering_per_m, mie_scattering_per_m, h)
              * skylut_orders_lookup(s, j, h, mu, mu_s, nu);
    }
    l.w = 0.0f;
    radiance_out[y * size_nu * size_mu_s + x] = l;
    radiance_log_out[y * size_nu * size_mu_s + x] = skylut_orders_log(l);
}

// E_k at the ground per sun cosine of the grid's axis: the upper hemisphere (the ground's
// horizon is mu = 0) by `mu_segments` 8-node Gauss-Legendre segments in mu times `phi_count`
// azimuth midpoints, of the sky radiance of order k (skylut_orders_sky); with `direct`, E_0:
// the sun's own, T_sun mu_s (a point sun, as in the reference).
__kernel void skylut_orders_ground_irradiance(
    __global const float* mu_s_values, skylut_shell s, int direct,
    __global const float4* optical_depth, int tau_size_mu, int tau_size_r,
    __global const float4* radiance, __global const float4* radiance_log, __global const float4* mie,
    __global const float4* mie_log, int single, int size_r, int size_mu, int size_mu_s, int size_nu, float mu_s_lo,
    float altitude_min_m,
    float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m, int mie_phase_type, float mie_g,
    __constant float* gl, int mu_segments, int phi_count, __global float4* irradiance_out)
{
    int i_mu_s = (int)get_global_id(0);
    skylut_orders_grid prev = {radiance, radiance_log, size_r, size_mu, size_mu_s, size_nu, mu_s_lo, altitude_min_m, 0};
    skylut_orders_grid prev_mie = {mie, mie_log, single ? size_r : 0, size_mu, size_mu_s, size_nu, mu_s_lo,
                                   altitude_min_m, 0};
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
