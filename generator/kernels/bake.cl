// Table generator kernels (docs/lut_format.md). The host computes every texel's geometry
// (altitude, zenith cosines) in double from the shared mapping and passes it in, so kernels
// need no fp64 and sample exactly the texel centres; the shared math (ray-sphere distances,
// density, mapping, table lookups) is included from shared_math/ after the OpenCL prelude.
// Built as one program: runtime_glsl/flatten_glsl.py inlines the includes at build time.
//
// Quadrature along a ray: Gauss-Legendre, 8 nodes per segment, segments whose lengths grow
// geometrically away from the ray's densest point (its lowest altitude), so the first resolves the
// exponential density near the ground (a vertical Mie ray falls 80 e-folds over 100 km) while
// the whole ray costs `segments` x 8 density evaluations. Rays are first cut at their perigee
// and, for scattering, at the planet's shadow boundaries, where the integrand has a kink or a
// step that would otherwise drop Gauss-Legendre to first order.

#include "prelude.cl"
#include "skylut_math/skylut_math.glsl"

#define SKYLUT_GL_NODES 8

// gl: [0..7] Gauss-Legendre nodes on [-1, 1], [8..15] weights, [16..79] the integration matrix
// M[i][m] = integral from -1 to x_i of the m-th Lagrange basis polynomial (cumulative
// integrals at the nodes), all computed by the host in double.

// Kernel-argument structs, passed by value; each is mirrored by a C++ struct in
// generator/src/opencl_generator.cpp whose size and member offsets are checked there.

// The atmosphere as the kernels need it.
typedef struct {
    float4 rayleigh_extinction_per_m;           // beta_e at density 1, per channel (.w = 0)
    float4 mie_extinction_per_m;                // beta_e at density 1, per channel (.w = 0)
    float bottom_radius_m;                      // R
    float thickness_m;                          // H = top radius - R
    float rayleigh_inverse_scale_height_per_m;  // 1/H_R, 0 for constant density
    float mie_inverse_scale_height_per_m;       // 1/H_M, 0 for constant density
    float4 absorption_extinction_per_m;         // absorbing layer (ozone) at density 1 (.w = 0)
    float absorption_inverse_scale_height_per_m;  // the layer's profile, skylut_profile_density
    float absorption_tent_center_m;
    float absorption_tent_inverse_half_width_per_m;
    int has_absorption;                         // 0: no layer (its density is not evaluated)
} skylut_shell;

// One view ray of a table texel (a row of the scattering table): computed by the host in
// double (texel_geometry.cpp), since float cannot resolve where a grazing ray meets the ground.
typedef struct {
    float altitude_m;  // h of the ray's origin
    float mu;          // zenith cosine of the ray
    float length_m;    // to the top (sky half of the view axis) or the ground (ground half)
    float unused;      // 0 (pads to 16 bytes)
} skylut_view_ray;

// The sizes and counts of one launch of skylut_single_scattering.
typedef struct {
    int size_mu;                // scattering table axes, texels
    int size_mu_s;
    int size_nu;
    int r_first;                // first altitude slice of this launch
    int transmittance_size_mu;  // the optical-depth table the sun's transmittance is looked up in
    int transmittance_size_r;
    int segments;               // quadrature segments per view ray
    int max_nodes;              // the stride of a row's shared nodes (skylut_view_ray_nodes)
    int components;             // the components baked: bit 0 Rayleigh, bit 1 Mie
} skylut_scattering_launch;

// A quadrature node of a view ray: position, geometry, weight, densities, and the column
// densities from the camera to it (the node buffer of skylut_view_ray_nodes holds these).
typedef struct {
    float t_m;                // distance from the camera along the ray
    float radius_m;           // distance from the planet's centre
    float altitude_m;         // clamped into [0, H]
    float weight_m;           // Gauss-Legendre weight times the segment's half-length
    float rayleigh_density;   // relative density at the node, dimensionless
    float mie_density;
    float rayleigh_column_m;  // column density camera -> node, m (density-weighted length)
    float mie_column_m;
    float absorption_column_m;
} skylut_ray_node;

// The optical-depth (transmittance) table in device memory: size_mu x size_r texels, row-major.
typedef struct {
    __global const float4* optical_depth;
    int size_mu;
    int size_r;
} skylut_tau_table;

// Geometric segments: lengths grow by a ratio q away from the dense end, with q^segments = 64
// whatever the count (the longest segment is ~64x the shortest: q = 2 for 6 segments, 1.3 for
// 16), so more samples refine the whole ray instead of piling up at its dense end.
#define SKYLUT_SEGMENT_RANGE_LOG2 6.0f

// Length of the shortest segment of an interval of length `len`.
float skylut_segment_unit(float len, int segments)
{
    float q = exp2(SKYLUT_SEGMENT_RANGE_LOG2 / (float)segments);
    return len * (q - 1.0f) / (exp2(SKYLUT_SEGMENT_RANGE_LOG2) - 1.0f);
}

// Length of segment j (counted from the start of the interval).
float skylut_segment_length(float unit, int j, int segments, int dense_at_start)
{
    float k = (float)(dense_at_start ? j : segments - 1 - j);
    return unit * exp2(SKYLUT_SEGMENT_RANGE_LOG2 * k / (float)segments);
}

// Relative density of the absorbing layer at an altitude (0 without one).
float skylut_absorption_density(skylut_shell s, float altitude_m)
{
    if (!s.has_absorption) return 0.0f;
    return skylut_profile_density(s.absorption_inverse_scale_height_per_m, s.absorption_tent_center_m,
                                  s.absorption_tent_inverse_half_width_per_m, altitude_m);
}

// Whether the layer is a tent: its column is then integrated by skylut_tent_column, cut at
// its kinks, and the geometric segments (made for exponential air) leave it out.
int skylut_layer_is_tent(skylut_shell s)
{
    return s.has_absorption && s.absorption_tent_inverse_half_width_per_m > 0.0f;
}

// The smooth-profile part of the layer's density for the geometric segments: 0 for a tent.
float skylut_smooth_absorption_density(skylut_shell s, float altitude_m)
{
    return skylut_layer_is_tent(s) ? 0.0f : skylut_absorption_density(s, altitude_m);
}

// Where the ray (h, mu) crosses a tent layer's feet and peak (skylut_distance_to_altitude),
// and its perigee: at most 7 distances, sorted, into `cuts`; returns how many.
int skylut_tent_cuts(skylut_shell s, float h, float mu, float* cuts)
{
    float R = s.bottom_radius_m;
    int n = 0;
    cuts[n++] = skylut_perigee_distance(R + h, mu);
    float w = 1.0f / s.absorption_tent_inverse_half_width_per_m;
    for (int k = -1; k <= 1; ++k)
        for (int far = 0; far < 2; ++far) {
            float t = skylut_distance_to_altitude(R, h, mu, s.absorption_tent_center_m + (float)k * w, far != 0);
            if (t >= 0.0f) cuts[n++] = t;
        }
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && cuts[j - 1] > cuts[j]; --j) {
            float tmp = cuts[j]; cuts[j] = cuts[j - 1]; cuts[j - 1] = tmp;
        }
    return n;
}

// Column density (m) of a tent layer along the ray (h, mu) over [a, b], given its cuts
// (skylut_tent_cuts). A Gauss rule across a kink of the density falls to second order, so
// [a, b] is cut there; each piece is one 8-node Gauss-Legendre segment, exact to float32 (the
// density is linear in altitude between the kinks and the altitude smooth along the ray).
float skylut_tent_column_cut(skylut_shell s, float h, float mu, float a, float b, const float* cuts, int n_cuts,
                             __constant float* gl)
{
    float total = 0.0f;
    float lo = a;
    for (int k = 0; k <= n_cuts; ++k) {
        float hi = k < n_cuts ? min(cuts[k], b) : b;
        float c = 0.5f * (lo + hi), hw = 0.5f * (hi - lo);
        // Between two cuts the density is zero throughout or nowhere: test the middle once.
        if (hi > lo && skylut_absorption_density(s, skylut_altitude_along_ray(s.bottom_radius_m, h, mu, c)) > 0.0f) {
            for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
                float ht = skylut_altitude_along_ray(s.bottom_radius_m, h, mu, c + hw * gl[m]);
                total += hw * gl[SKYLUT_GL_NODES + m] * skylut_absorption_density(s, ht);
            }
        }
        lo = max(lo, hi);
        if (lo >= b) break;
    }
    return total;
}

// The same, computing the cuts; 0 without a tent layer.
float skylut_tent_column(skylut_shell s, float h, float mu, float a, float b, __constant float* gl)
{
    if (!skylut_layer_is_tent(s) || !(b > a)) return 0.0f;
    float cuts[7];
    int n = skylut_tent_cuts(s, h, mu, cuts);
    return skylut_tent_column_cut(s, h, mu, a, b, cuts, n, gl);
}

// Column densities (.x Rayleigh, .y Mie, .z the absorbing layer) in m along the ray (h, mu)
// over [a, b], `segments` geometric segments dense at `a` (dense_at_start) or at `b`.
float4 skylut_column_density(skylut_shell s, float h, float mu, float a, float b,
                             int dense_at_start, int segments, __constant float* gl)
{
    float4 total = (float4)(0.0f);
    float len = b - a;
    if (len <= 0.0f) return total;
    float unit = skylut_segment_unit(len, segments);
    float sa = a;
    for (int j = 0; j < segments; ++j) {
        float sb = j == segments - 1 ? b : sa + skylut_segment_length(unit, j, segments, dense_at_start);
        float c = 0.5f * (sa + sb), hw = 0.5f * (sb - sa);
        for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
            float t = c + hw * gl[m];
            float ht = skylut_altitude_along_ray(s.bottom_radius_m, h, mu, t);
            float w = hw * gl[SKYLUT_GL_NODES + m];
            total.x += w * skylut_density(s.rayleigh_inverse_scale_height_per_m, ht);
            total.y += w * skylut_density(s.mie_inverse_scale_height_per_m, ht);
            total.z += w * skylut_smooth_absorption_density(s, ht);
        }
        sa = sb;
    }
    return total;
}

// Column densities along the ray (h, mu) from the camera to t_end, cut at the perigee.
float4 skylut_column_density_ray(skylut_shell s, float h, float mu, float t_end, int segments,
                                 __constant float* gl)
{
    float4 tent = (float4)(0.0f, 0.0f, skylut_tent_column(s, h, mu, 0.0f, t_end, gl), 0.0f);
    float t_p = clamp(skylut_perigee_distance(s.bottom_radius_m + h, mu), 0.0f, t_end);
    if (t_p <= 0.0f) return skylut_column_density(s, h, mu, 0.0f, t_end, 1, segments, gl) + tent;
    if (t_p >= t_end) return skylut_column_density(s, h, mu, 0.0f, t_end, 0, segments, gl) + tent;
    int first = max(segments / 2, 1);
    return skylut_column_density(s, h, mu, 0.0f, t_p, 0, first, gl)
         + skylut_column_density(s, h, mu, t_p, t_end, 1, max(segments - first, 1), gl) + tent;
}

// Optical depth per texel of the transmittance table: to the top for the sky half, to the
// ground for the ground half (the texel's ray and its length from the host).
__kernel void skylut_optical_depth(__global const skylut_view_ray* rays, skylut_shell s,
                                   __constant float* gl, int segments, __global float4* tau_out)
{
    size_t i = get_global_id(0);
    skylut_view_ray ray = rays[i];
    float4 column_m = skylut_column_density_ray(s, ray.altitude_m, ray.mu, ray.length_m, segments, gl);
    float4 tau = s.rayleigh_extinction_per_m * column_m.x + s.mie_extinction_per_m * column_m.y
               + s.absorption_extinction_per_m * column_m.z;
    tau.w = 0.0f;
    tau_out[i] = tau;
}

// Bilinear lookup of the optical depth to the top (sky half of the transmittance table) or, with
// `hits_ground`, to the ground (ground half), with clamp-to-edge, at the texture coordinates the
// shared mapping gives (the GLSL runtime samples its transmittance texture the same way).
float4 skylut_tau_lookup_half(skylut_shell s, skylut_tau_table tau, float h, float mu, bool hits_ground)
{
    float x_mu = hits_ground ? skylut_x_mu_ground(s.bottom_radius_m, h, mu)
                             : skylut_x_mu_sky(s.bottom_radius_m, s.thickness_m, h, mu);
    float x_r = skylut_x_r(s.bottom_radius_m, s.thickness_m, h);
    float width = (float)tau.size_mu, height = (float)tau.size_r;  // both >= 2
    float u = skylut_v_mu(x_mu, width, hits_ground);
    float v = skylut_tc_from_unit(x_r, height);
    int x0 = (int)skylut_texel_index(u, width), y0 = (int)skylut_texel_index(v, height);
    int x1 = x0 + 1, y1 = y0 + 1;
    float ax = skylut_texel_fraction(u, width), ay = skylut_texel_fraction(v, height);
    __global const float4* t = tau.optical_depth;
    float4 a = mix(t[y0 * tau.size_mu + x0], t[y0 * tau.size_mu + x1], ax);
    float4 b = mix(t[y1 * tau.size_mu + x0], t[y1 * tau.size_mu + x1], ax);
    return mix(a, b, ay);
}

// The optical depth to the top (the sun's ray).
float4 skylut_tau_lookup(skylut_shell s, skylut_tau_table tau, float h, float mu)
{
    return skylut_tau_lookup_half(s, tau, h, mu, false);
}

// The 8 Gauss-Legendre nodes of segment [sa, sb] of the view ray (h, mu), with the column
// densities from the camera to each node (`column` holds camera -> sa: .x Rayleigh, .y Mie,
// .z the absorbing layer; the integration matrix gives the partial sums inside). Returns the
// column densities camera -> sb, m.
typedef struct {
    skylut_ray_node node[SKYLUT_GL_NODES];
} skylut_segment;

float4 skylut_segment_nodes(skylut_shell s, float h, float mu, float sa, float sb, float4 column,
                            __constant float* gl, skylut_segment* seg)
{
    float c = 0.5f * (sa + sb), hw = 0.5f * (sb - sa);
    float4 total = column;
    float absorption_density[SKYLUT_GL_NODES];
    for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
        skylut_ray_node* n = &seg->node[m];
        float t = c + hw * gl[m];
        n->t_m = t;
        n->radius_m = skylut_radius_along_ray(s.bottom_radius_m, h, mu, t);
        n->altitude_m = clamp(skylut_altitude_along_ray(s.bottom_radius_m, h, mu, t), 0.0f, s.thickness_m);
        n->weight_m = hw * gl[SKYLUT_GL_NODES + m];
        n->rayleigh_density = skylut_density(s.rayleigh_inverse_scale_height_per_m, n->altitude_m);
        n->mie_density = skylut_density(s.mie_inverse_scale_height_per_m, n->altitude_m);
        absorption_density[m] = skylut_smooth_absorption_density(s, n->altitude_m);
        total.x += n->weight_m * n->rayleigh_density;
        total.y += n->weight_m * n->mie_density;
        total.z += n->weight_m * absorption_density[m];
    }
    for (int i = 0; i < SKYLUT_GL_NODES; ++i) {
        float4 col = column;
        for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
            float wm = hw * gl[2 * SKYLUT_GL_NODES + i * SKYLUT_GL_NODES + m];
            col.x += wm * seg->node[m].rayleigh_density;
            col.y += wm * seg->node[m].mie_density;
            col.z += wm * absorption_density[m];
        }
        seg->node[i].rayleigh_column_m = col.x;
        seg->node[i].mie_column_m = col.y;
        seg->node[i].absorption_column_m = col.z;
    }
    // A tent layer's column camera -> each node, node to node (the nodes ascend in t), cut
    // at its kinks.
    if (skylut_layer_is_tent(s)) {
        float cuts[7];
        int n_cuts = skylut_tent_cuts(s, h, mu, cuts);
        float running = 0.0f, from = sa;
        for (int i = 0; i < SKYLUT_GL_NODES; ++i) {
            running += skylut_tent_column_cut(s, h, mu, from, seg->node[i].t_m, cuts, n_cuts, gl);
            from = seg->node[i].t_m;
            seg->node[i].absorption_column_m += running;
        }
        total.z += running + skylut_tent_column_cut(s, h, mu, from, sb, cuts, n_cuts, gl);
    }
    return total;  // camera -> sb
}

// Segments of sub-interval [a, b] of a view ray of length t_end cut at its perigee t_p:
// at least half the budget each, more for longer pieces.
int skylut_segments_for(int segments, float a, float b, float t_end)
{
    return max((segments + 1) / 2, (int)(segments * (b - a) / t_end + 0.5f));
}

// The scattering coefficient sigma_s (1/m per channel) at altitude h, from the coefficients at
// density 1 (beta_s, .w = 0).
float4 skylut_scattering_at(skylut_shell s, float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m, float h)
{
    return rayleigh_scattering_per_m * skylut_density(s.rayleigh_inverse_scale_height_per_m, h)
         + mie_scattering_per_m * skylut_density(s.mie_inverse_scale_height_per_m, h);
}

#include "multiple_orders.cl"

// Multiple scattering, the fast approximation of Hillaire 2020 (A Scalable and Production Ready
// Sky and Atmosphere Rendering Technique, section 5.5 and equations 5-10). Per unit solar
// irradiance, at a point of altitude h with the sun at zenith cosine mu_s:
//   G_2nd  = integral over the sphere of L'(x, w) / (4 pi) dw       (second order, isotropic)
//   f_ms   = integral over the sphere of L_f(x, w) / (4 pi) dw      (the transfer of one order)
//   Psi_ms = G_2nd / (1 - f_ms)                                      (the geometric series, eq. 9)
// with, along the ray from x in direction w ending at distance d (ground point g or the top),
//   L'  = int_0^d T(x, y) sigma_s(y) T_sun(y) / (4 pi) dt + T(x, g) T_sun(g) mu_s(g) albedo / pi,
//   L_f = int_0^d T(x, y) sigma_s(y) dt.
// A point y then scatters sigma_s(y) Psi_ms(h(y), mu_s(y)) E towards the camera (eq. 10): an
// isotropic source term that the scattering kernel adds to the single-scattering integral.
// The table: size_h x size_mu_s values at h = i / (size_h - 1) H, mu_s = -1 + 2 j / (size_mu_s - 1)
// (vertex-centred, bilinear between them), row-major over mu_s.

typedef struct {
    __global const float4* psi;  // Psi_ms, 1/sr (.w = 0); NULL-free: a one-texel placeholder when off
    int size_h;                  // 0: no multiple scattering
    int size_mu_s;
    float4 rayleigh_scattering_per_m;  // beta_s at density 1 (.w = 0)
    float4 mie_scattering_per_m;
    skylut_orders_grid orders;   // iterated orders: the sum of J_k, k >= 2 (orders.size_r = 0: none)
} skylut_ms_table;

// Whether this bake computes the multiple component (either method).
int skylut_has_ms(skylut_ms_table ms)
{
    return ms.size_h > 0 || ms.orders.size_r > 0;
}

// Bilinear lookup of Psi_ms at (h, mu_s), clamped to the table.
float4 skylut_ms_lookup(skylut_shell s, skylut_ms_table ms, float h, float mu_s)
{
    float x = clamp(h / s.thickness_m, 0.0f, 1.0f) * (float)(ms.size_h - 1);
    float y = clamp(0.5f * (mu_s + 1.0f), 0.0f, 1.0f) * (float)(ms.size_mu_s - 1);
    int x0 = min((int)x, ms.size_h - 2), y0 = min((int)y, ms.size_mu_s - 2);
    float ax = x - (float)x0, ay = y - (float)y0;
    __global const float4* p = ms.psi;
    float4 a = mix(p[x0 * ms.size_mu_s + y0], p[x0 * ms.size_mu_s + y0 + 1], ay);
    float4 b = mix(p[(x0 + 1) * ms.size_mu_s + y0], p[(x0 + 1) * ms.size_mu_s + y0 + 1], ay);
    return mix(a, b, ax);
}

// The scattering coefficient sigma_s (1/m, per channel) at a node.
float4 skylut_node_scattering(skylut_ms_table ms, skylut_ray_node node)
{
    return ms.rayleigh_scattering_per_m * node.rayleigh_density + ms.mie_scattering_per_m * node.mie_density;
}

// One texel (i_h, i_mu_s) of Psi_ms per work item. Directions: `mu_segments` 8-node
// Gauss-Legendre segments in the view zenith cosine on each of [-1, mu_horizon] and
// [mu_horizon, 1] (the ground's edge is a step of the integrand),
// `phi_count` midpoints in azimuth over [0, pi] (the integrand is symmetric about the sun's
// plane); along each direction the view-ray quadrature of the bake (cut at the perigee,
// `segments` geometric segments of 8 Gauss-Legendre nodes).
__kernel void skylut_multiple_scattering_approx(skylut_shell s, float4 rayleigh_scattering_per_m,
                                                float4 mie_scattering_per_m, float4 ground_albedo,
                                                __global const float4* optical_depth, int tau_size_mu,
                                                int tau_size_r, __constant float* gl, int size_h,
                                                int size_mu_s, int segments, int mu_segments, int phi_count,
                                                __global float4* psi_out)
{
    int i_h = (int)get_global_id(0), i_mu_s = (int)get_global_id(1);
    if (i_h >= size_h || i_mu_s >= size_mu_s) return;
    skylut_tau_table tau = {optical_depth, tau_size_mu, tau_size_r};
    skylut_ms_table ms = {optical_depth, 0, 0, rayleigh_scattering_per_m, mie_scattering_per_m, {0, 0, 0, 0, 0, 0.0f, 0.0f, 1}};
    float R = s.bottom_radius_m, H = s.thickness_m;
    // The top texel sits a metre below the top, where rays upwards still have a length.
    float h = min((float)i_h / (float)(size_h - 1) * H, H - 1.0f);
    float mu_s = -1.0f + 2.0f * (float)i_mu_s / (float)(size_mu_s - 1);
    float r = R + h;
    float sin_s = sqrt(max(0.0f, 1.0f - mu_s * mu_s));
    float mu_hz = skylut_horizon_mu(R, h);
    float4 g2 = (float4)(0.0f), f_ms = (float4)(0.0f);
    const float inv_4pi = 0.25f / M_PI_F;
    for (int half_ = 0; half_ < 2; ++half_) {
        float lo = half_ == 0 ? -1.0f : mu_hz, hi = half_ == 0 ? mu_hz : 1.0f;
        for (int sub = 0; sub < mu_segments; ++sub) {  // Gauss-Legendre segments per half
            float a = lo + (hi - lo) * (float)sub / (float)mu_segments, b = a + (hi - lo) / (float)mu_segments;
            float c = 0.5f * (a + b), hw = 0.5f * (b - a);
            for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
                float mu = c + hw * gl[m], w_mu = hw * gl[SKYLUT_GL_NODES + m];
                bool ground = half_ == 0;
                float t_end = skylut_distance_to_end(R, H, h, mu, ground);
                float t_p = clamp(skylut_perigee_distance(r, mu), 0.0f, t_end);
                float sin_v = sqrt(max(0.0f, 1.0f - mu * mu));
                for (int k_phi = 0; k_phi < phi_count; ++k_phi) {
                    float phi = M_PI_F * ((float)k_phi + 0.5f) / (float)phi_count;
                    float nu = clamp(mu * mu_s + sin_v * sin_s * cos(phi), -1.0f, 1.0f);
                    float w = w_mu * (2.0f * M_PI_F / (float)phi_count) * inv_4pi;  // d omega / (4 pi)
                    float cuts[3] = {0.0f, t_p, t_end};
                    float4 column = (float4)(0.0f);
                    float4 lp = (float4)(0.0f), lf = (float4)(0.0f);
                    skylut_segment seg;
                    for (int k = 0; k < 2; ++k) {
                        float sa = cuts[k], sb_end = cuts[k + 1];
                        if (sb_end <= sa) continue;
                        int segs = skylut_segments_for(segments, sa, sb_end, t_end);
                        float unit = skylut_segment_unit(sb_end - sa, segs);
                        for (int j = 0; j < segs; ++j) {
                            float sb = j == segs - 1 ? sb_end : sa + skylut_segment_length(unit, j, segs, cuts[k] >= t_p);
                            float4 next = skylut_segment_nodes(s, h, mu, sa, sb, column, gl, &seg);
                            for (int i = 0; i < SKYLUT_GL_NODES; ++i) {
                                skylut_ray_node node = seg.node[i];
                                float4 transmit = exp(-(s.rayleigh_extinction_per_m * node.rayleigh_column_m
                                                        + s.mie_extinction_per_m * node.mie_column_m
                                                        + s.absorption_extinction_per_m * node.absorption_column_m));
                                float4 sigma_s = skylut_node_scattering(ms, node);
                                lf += (node.weight_m * sigma_s) * transmit;
                                float mu_s_t = skylut_zenith_cosine_along_ray(1.0f, r * mu_s, nu, node.t_m, node.radius_m);
                                if (!skylut_ray_hits_ground(R, node.altitude_m, mu_s_t)) {
                                    float4 sun = exp(-skylut_tau_lookup(s, tau, node.altitude_m, mu_s_t));
                                    lp += (node.weight_m * inv_4pi) * sigma_s * transmit * sun;
                                }
                            }
                            column = next;
                            sa = sb;
                        }
                    }
                    if (ground) {  // Lambertian ground: radiance albedo / pi times its irradiance
                        float4 transmit = exp(-(s.rayleigh_extinction_per_m * column.x + s.mie_extinction_per_m * column.y
                                                + s.absorption_extinction_per_m * column.z));
                        float mu_s_g = skylut_zenith_cosine_along_ray(1.0f, r * mu_s, nu, t_end, R);
                        if (mu_s_g > 0.0f) {
                            float4 sun = exp(-skylut_tau_lookup(s, tau, 0.0f, mu_s_g));
                            lp += transmit * sun * (mu_s_g / M_PI_F) * ground_albedo;
                        }
                    }
                    g2 += w * lp;
                    f_ms += w * lf;
                }
            }
        }
    }
    float4 out = g2 / (1.0f - f_ms);
    out.w = 0.0f;
    psi_out[i_h * size_mu_s + i_mu_s] = out;
}

// Adds one node's in-scattering to the accumulators of the components baked
// (`components`: bit 0 Rayleigh, bit 1 Mie; a scene profile may leave one out; 0 in the
// launches of the multiple component alone, at its own sun axis). The
// transmittance is the whole atmosphere's either way. `lit`: the sun is above the node's
// horizon (single scattering); the approximation's multiple-scattering source lights every node,
// shadowed or not, and goes to `acc_ms` with its scattering coefficient already applied (the
// orders' source is integrated by skylut_orders_ray_integral instead).
// r_mu_s = r mu_s at the camera, m: the sun's zenith cosine at the node is (r mu_s + t nu) / r(t).
void skylut_add_node(skylut_shell s, skylut_tau_table tau, float r_mu_s, float nu,
                     skylut_ray_node node, int components, int lit, skylut_ms_table ms,
                     float4* acc_r, float4* acc_m, float4* acc_ms)
{
    float mu_s_t = skylut_zenith_cosine_along_ray(1.0f, r_mu_s, nu, node.t_m, node.radius_m);
    float3 tau_camera = s.rayleigh_extinction_per_m.xyz * node.rayleigh_column_m
                      + s.mie_extinction_per_m.xyz * node.mie_column_m
                      + s.absorption_extinction_per_m.xyz * node.absorption_column_m;
    if (lit && components) {
        float4 tau_sun = skylut_tau_lookup(s, tau, node.altitude_m, mu_s_t);
        float3 transmit = exp(-(tau_camera + tau_sun.xyz));  // 3 exp, not 4
        if (components & 1) (*acc_r).xyz += (node.weight_m * node.rayleigh_density) * transmit;
        if (components & 2) (*acc_m).xyz += (node.weight_m * node.mie_density) * transmit;
    }
    if (ms.size_h > 0) {
        float4 psi = skylut_ms_lookup(s, ms, node.altitude_m, mu_s_t);
        (*acc_ms).xyz += node.weight_m * skylut_node_scattering(ms, node).xyz * psi.xyz * exp(-tau_camera);
    }
}

// Per view-ray row of the scattering table (i_r, i_mu): the quadrature nodes of the whole ray
// cut at its perigee, shared by all size_mu_s x size_nu texels of the row whose ray the
// planet's shadow does not cross (most of them). Node k of row y is nodes[y * max_nodes + k].
__kernel void skylut_view_ray_nodes(__global const skylut_view_ray* rows, skylut_shell s,
                                    __constant float* gl, int segments, int max_nodes,
                                    __global skylut_ray_node* nodes, __global int* node_count)
{
    int y = (int)get_global_id(0);
    skylut_view_ray ray = rows[y];
    float h = ray.altitude_m, mu = ray.mu;
    float R = s.bottom_radius_m;
    float t_end = ray.length_m;
    float t_p = clamp(skylut_perigee_distance(R + h, mu), 0.0f, t_end);
    float cuts[3] = {0.0f, t_p, t_end};
    float4 column = (float4)(0.0f);
    int n = 0;
    skylut_segment seg;
    for (int k = 0; k < 2; ++k) {
        float a = cuts[k], b = cuts[k + 1];
        if (b <= a) continue;
        int segs = skylut_segments_for(segments, a, b, t_end);
        float unit = skylut_segment_unit(b - a, segs);
        float sa = a;
        // max_nodes holds every segment by construction (host); the bound only guards memory.
        for (int j = 0; j < segs && n + SKYLUT_GL_NODES <= max_nodes; ++j) {
            float sb = j == segs - 1 ? b : sa + skylut_segment_length(unit, j, segs, a >= t_p);
            column = skylut_segment_nodes(s, h, mu, sa, sb, column, gl, &seg);
            for (int i = 0; i < SKYLUT_GL_NODES; ++i, ++n) nodes[y * max_nodes + n] = seg.node[i];
            sa = sb;
        }
    }
    node_count[y] = n;
}

// Single scattering per texel of one or more altitude slices of the scattering table, without
// the scattering coefficient (the host multiplies by beta_s per channel).
// Work item (x, y): x = i_nu * size_mu_s + i_mu_s, y = (i_r - r_first) * size_mu + i_mu;
// outputs are indexed over the whole table.
__kernel void skylut_single_scattering(
    __global const skylut_view_ray* rows,  // per (i_r, i_mu)
    __global const float* mu_s_values,     // per (i_r, i_mu_s): the sun axis follows each altitude's horizon
    skylut_scattering_launch launch, skylut_shell s,
    __global const float4* optical_depth,  // the transmittance table, launch.transmittance_size_mu x _r
    __constant float* gl,
    __global const skylut_ray_node* nodes, __global const int* node_count,
    __global float4* rayleigh_out, __global float4* mie_out,
    // Multiple scattering (Hillaire 2020, skylut_multiple_scattering_approx): its table
    // (ms_size_h = 0: none), the scattering coefficients, and the output: the source term's
    // integral along the texel's ray, phases included (the multiple component,
    // docs/lut_format.md). Iterated orders (multiple_orders.cl) instead: the grid of the summed
    // source J (orders_size_r = 0: none) and its logarithm (skylut_orders_log), integrated the
    // same way.
    __global const float4* ms_psi, int ms_size_h, int ms_size_mu_s,
    float4 rayleigh_scattering_per_m, float4 mie_scattering_per_m, __global float4* ms_out,
    __global const float4* orders_density, __global const float4* orders_density_log, int orders_size_r,
    int orders_size_mu, int orders_size_mu_s, int orders_size_nu, float orders_mu_s_lo, float orders_altitude_min_m,
    __global const skylut_orders_node* orders_nodes)  // the rows' nodes on the density's grid (skylut_orders_view_nodes)
{
    int x = (int)get_global_id(0);
    int y = (int)get_global_id(1) + launch.r_first * launch.size_mu;
    int width = launch.size_nu * launch.size_mu_s;
    int i_nu = x / launch.size_mu_s, i_mu_s = x % launch.size_mu_s;
    skylut_tau_table tau = {optical_depth, launch.transmittance_size_mu, launch.transmittance_size_r};
    skylut_ms_table ms = {ms_psi, ms_size_h, ms_size_mu_s, rayleigh_scattering_per_m, mie_scattering_per_m,
                         {orders_density, orders_density_log, orders_size_r, orders_size_mu, orders_size_mu_s,
                          orders_size_nu, orders_mu_s_lo, orders_altitude_min_m, 1}};

    skylut_view_ray ray = rows[y];
    float h = ray.altitude_m, mu = ray.mu;
    float mu_s = mu_s_values[(y / launch.size_mu) * launch.size_mu_s + i_mu_s];
    float nu = skylut_nu_from_x(mu, mu_s, (float)i_nu / (float)(launch.size_nu - 1));
    float R = s.bottom_radius_m;
    float r = R + h;

    float t_end = ray.length_m;
    float t_p = clamp(skylut_perigee_distance(r, mu), 0.0f, t_end);

    // The planet's shadow on this ray (shared math), clipped to the ray.
    float r_mu_s = r * mu_s;
    float lo = max(skylut_shadow_bound(R, h, mu, mu_s, nu, false), 0.0f);
    float hi = min(skylut_shadow_bound(R, h, mu, mu_s, nu, true), t_end);

    float4 acc_r = (float4)(0.0f), acc_m = (float4)(0.0f), acc_ms = (float4)(0.0f);
    if (!(hi > lo) || launch.components == 0) {
        // No shadow on this ray, or only the multiple component, which is continuous across the
        // shadow's ends (its source lights every node): the row's shared nodes.
        int n = node_count[y];
        if (launch.components == 0 && ms.orders.size_r > 0)
            acc_ms = skylut_orders_ray_integral(ms.orders, orders_nodes + y * launch.max_nodes, n, r, mu_s, nu);
        else
            for (int k = 0; k < n; ++k)
                skylut_add_node(s, tau, r_mu_s, nu, nodes[y * launch.max_nodes + k], launch.components, 1, ms,
                                &acc_r, &acc_m, &acc_ms);
    } else {
        // The shadow cuts the ray: own nodes, with the shadow ends as extra cut points.
        float cuts[5];
        int n = 0;
        cuts[n++] = 0.0f;
        if (t_p > 0.0f && t_p < t_end) cuts[n++] = t_p;
        if (lo > 0.0f) cuts[n++] = lo;
        if (hi < t_end) cuts[n++] = hi;
        cuts[n++] = t_end;
        for (int i = 1; i < n; ++i)
            for (int j = i; j > 0 && cuts[j - 1] > cuts[j]; --j) {
                float tmp = cuts[j]; cuts[j] = cuts[j - 1]; cuts[j - 1] = tmp;
            }
        float4 column = (float4)(0.0f);  // camera -> current position, m
        skylut_segment seg;
        for (int k = 0; k + 1 < n; ++k) {
            float a = cuts[k], b = cuts[k + 1];
            if (b <= a) continue;
            float mid = 0.5f * (a + b);
            int lit = !(mid > lo && mid < hi);
            int segs = skylut_segments_for(launch.segments, a, b, t_end);
            float unit = skylut_segment_unit(b - a, segs);
            float sa = a;
            // Segments in increasing t: `column` must always hold camera -> segment start.
            for (int j = 0; j < segs; ++j) {
                float sb = j == segs - 1 ? b : sa + skylut_segment_length(unit, j, segs, a >= t_p);
                float4 next = skylut_segment_nodes(s, h, mu, sa, sb, column, gl, &seg);
                if (lit || skylut_has_ms(ms))
                    for (int i = 0; i < SKYLUT_GL_NODES; ++i)
                        skylut_add_node(s, tau, r_mu_s, nu, seg.node[i], launch.components, lit, ms,
                                        &acc_r, &acc_m, &acc_ms);
                column = next;
                sa = sb;
            }
        }
    }
    // Stored as S H / d (docs/lut_format.md): S / d stays finite and smooth where
    // the ray length d goes to 0 (ground rays from h -> 0, zenith rays at the top), which the
    // integral itself does not (it goes to 0 linearly in d, and linear in d is quadratic in
    // the altitude axis). At d = 0 the mean is the integrand at the camera.
    // Scaled to a ray as long as the atmosphere is thick (H / d): the same values in float,
    // and in the range of half floats for --half (per metre they would underflow).
    if (t_end > 0.0f) {
        acc_r *= s.thickness_m / t_end;
        acc_m *= s.thickness_m / t_end;
        acc_ms *= s.thickness_m / t_end;
    } else {
        int lit0 = !(hi > lo && lo <= 0.0f && hi > 0.0f);
        float4 transmit = lit0 ? exp(-skylut_tau_lookup(s, tau, h, mu_s))
                               : (float4)(0.0f);
        acc_r = (s.thickness_m * skylut_density(s.rayleigh_inverse_scale_height_per_m, h)) * transmit;
        acc_m = (s.thickness_m * skylut_density(s.mie_inverse_scale_height_per_m, h)) * transmit;
        // The multiple-scattering source at the camera: sigma_s Psi_ms, or sigma_s (J / sigma_s).
        float4 sigma_s = skylut_scattering_at(s, ms.rayleigh_scattering_per_m, ms.mie_scattering_per_m, h);
        if (ms.size_h > 0)
            acc_ms = s.thickness_m * sigma_s * skylut_ms_lookup(s, ms, h, mu_s);
        else if (ms.orders.size_r > 0)
            acc_ms = s.thickness_m * sigma_s * skylut_orders_lookup(s, ms.orders, h, mu, mu_s, nu);
    }
    int out = y * width + x;
    acc_r.w = 0.0f;
    acc_m.w = 0.0f;
    if (launch.components & 1) rayleigh_out[out] = acc_r;
    if (launch.components & 2) mie_out[out] = acc_m;
    if (skylut_has_ms(ms)) {
        acc_ms.w = 0.0f;
        ms_out[out] = acc_ms;
    }
}
