// Table generator kernels (docs/lut_format.md). The host computes every texel's geometry
// (altitude, zenith cosines) in double from the shared mapping and passes it in, so kernels
// need no fp64 and sample exactly the texel centres; the shared math (ray-sphere distances,
// density, mapping) comes from shared_math/ through prelude.cl.
//
// Quadrature along a ray: Gauss-Legendre, 8 nodes per segment, segments whose lengths grow
// geometrically away from the ray's densest point (its lowest altitude), so the first resolves the
// exponential density near the ground (a vertical Mie ray falls 80 e-folds over 100 km) while
// the whole ray costs `segments` x 8 density evaluations. Rays are first cut at their perigee
// and, for scattering, at the planet's shadow boundaries, where the integrand has a kink or a
// step that would otherwise drop Gauss-Legendre to first order.

#define SKYLUT_GL_NODES 8

// gl: [0..7] Gauss-Legendre nodes on [-1, 1], [8..15] weights, [16..79] the integration matrix
// M[i][m] = integral from -1 to x_i of the m-th Lagrange basis polynomial (cumulative
// integrals at the nodes), all computed by the host in double.

typedef struct {
    float bottom_radius_m;
    float thickness_m;
    float inv_scale_height_rayleigh;  // 1/m, 0 for constant density
    float inv_scale_height_mie;       // 1/m
} skylut_shell;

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

// Column densities (Rayleigh, Mie) in m along the ray (h, mu) over [a, b], `segments`
// geometric segments dense at `a` (dense_at_start) or at `b`.
float2 skylut_column_density(skylut_shell s, float h, float mu, float a, float b,
                             int dense_at_start, int segments, __constant float* gl)
{
    float2 total = (float2)(0.0f, 0.0f);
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
            total.x += w * skylut_density(s.inv_scale_height_rayleigh, ht);
            total.y += w * skylut_density(s.inv_scale_height_mie, ht);
        }
        sa = sb;
    }
    return total;
}

// Column densities along the ray (h, mu) from the camera to t_end, cut at the perigee.
float2 skylut_column_density_ray(skylut_shell s, float h, float mu, float t_end, int segments,
                                 __constant float* gl)
{
    float t_p = clamp(-(s.bottom_radius_m + h) * mu, 0.0f, t_end);
    if (t_p <= 0.0f) return skylut_column_density(s, h, mu, 0.0f, t_end, 1, segments, gl);
    if (t_p >= t_end) return skylut_column_density(s, h, mu, 0.0f, t_end, 0, segments, gl);
    int first = max(segments / 2, 1);
    return skylut_column_density(s, h, mu, 0.0f, t_p, 0, first, gl)
         + skylut_column_density(s, h, mu, t_p, t_end, 1, max(segments - first, 1), gl);
}

// Optical depth per texel of the transmittance table: to the top for the sky half, to the
// ground for the ground half.
// geometry[i] = (h, mu, ray length, 0): the host computes the length (to the top or to the
// ground, by the texel's half) in double, since float cannot resolve where a grazing ray
// meets the ground.
__kernel void skylut_optical_depth(__global const float4* geometry,
                                   skylut_shell s, float4 extinction_rayleigh,
                                   float4 extinction_mie, __constant float* gl, int segments,
                                   __global float4* tau_out)
{
    size_t i = get_global_id(0);
    float4 g = geometry[i];
    float t_end = g.z;
    float2 d = skylut_column_density_ray(s, g.x, g.y, t_end, segments, gl);
    float4 tau = extinction_rayleigh * d.x + extinction_mie * d.y;
    tau.w = 0.0f;
    tau_out[i] = tau;
}

// Bilinear lookup of the optical depth to the top (sky half of the transmittance table) with
// clamp-to-edge, at the texture coordinates the shared mapping gives (the GLSL runtime samples
// its transmittance texture the same way).
float4 skylut_tau_lookup(skylut_shell s, __global const float4* tau, int width, int height,
                         float h, float mu)
{
    float x_mu = skylut_x_mu_sky(s.bottom_radius_m, s.thickness_m, h, mu);
    float x_r = skylut_x_r(s.bottom_radius_m, s.thickness_m, h);
    float fx = skylut_v_mu(x_mu, (float)width, false) * (float)width - 0.5f;  // sky half
    float fy = skylut_tc_from_unit(x_r, (float)height) * (float)height - 0.5f;
    fx = clamp(fx, 0.0f, (float)(width - 1));
    fy = clamp(fy, 0.0f, (float)(height - 1));
    int x0 = min((int)fx, width - 2), y0 = min((int)fy, height - 2);  // sizes >= 2
    int x1 = x0 + 1, y1 = y0 + 1;
    float ax = fx - (float)x0, ay = fy - (float)y0;
    float4 a = mix(tau[y0 * width + x0], tau[y0 * width + x1], ax);
    float4 b = mix(tau[y1 * width + x0], tau[y1 * width + x1], ax);
    return mix(a, b, ay);
}

// The 8 Gauss-Legendre nodes of segment [sa, sb] of the view ray (h, mu): position t, radius,
// altitude, weight, densities, and the column densities from the camera to each node
// (`column` holds camera -> sa; the integration matrix gives the partial sums inside).
typedef struct {
    float t[SKYLUT_GL_NODES], r[SKYLUT_GL_NODES], h[SKYLUT_GL_NODES], w[SKYLUT_GL_NODES];
    float rho_r[SKYLUT_GL_NODES], rho_m[SKYLUT_GL_NODES];
    float col_r[SKYLUT_GL_NODES], col_m[SKYLUT_GL_NODES];
} skylut_segment;

float2 skylut_segment_nodes(skylut_shell s, float h, float mu, float sa, float sb, float2 column,
                            __constant float* gl, skylut_segment* seg)
{
    float c = 0.5f * (sa + sb), hw = 0.5f * (sb - sa);
    float2 total = column;
    for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
        float t = c + hw * gl[m];
        seg->t[m] = t;
        seg->r[m] = skylut_radius_along_ray(s.bottom_radius_m, h, mu, t);
        seg->h[m] = clamp(skylut_altitude_along_ray(s.bottom_radius_m, h, mu, t), 0.0f, s.thickness_m);
        seg->w[m] = hw * gl[SKYLUT_GL_NODES + m];
        seg->rho_r[m] = skylut_density(s.inv_scale_height_rayleigh, seg->h[m]);
        seg->rho_m[m] = skylut_density(s.inv_scale_height_mie, seg->h[m]);
        total.x += seg->w[m] * seg->rho_r[m];
        total.y += seg->w[m] * seg->rho_m[m];
    }
    for (int i = 0; i < SKYLUT_GL_NODES; ++i) {
        float2 col = column;
        for (int m = 0; m < SKYLUT_GL_NODES; ++m) {
            float wm = hw * gl[2 * SKYLUT_GL_NODES + i * SKYLUT_GL_NODES + m];
            col.x += wm * seg->rho_r[m];
            col.y += wm * seg->rho_m[m];
        }
        seg->col_r[i] = col.x;
        seg->col_m[i] = col.y;
    }
    return total;  // camera -> sb
}

// Segments of sub-interval [a, b] of a view ray of length t_end cut at its perigee t_p:
// at least half the budget each, more for longer pieces.
int skylut_segments_for(int segments, float a, float b, float t_end)
{
    return max((segments + 1) / 2, (int)(segments * (b - a) / t_end + 0.5f));
}

// Adds one lit node's in-scattering to the accumulators of the components baked
// (`components`: bit 0 Rayleigh, bit 1 Mie; a scene profile may leave one out). The
// transmittance is the whole atmosphere's either way.
void skylut_add_node(skylut_shell s, float4 ext_r, float4 ext_m, __global const float4* tau,
                     int tau_width, int tau_height, float r_mu_s, float nu, float t, float r_t,
                     float h_t, float w, float rho_r, float rho_m, float col_r, float col_m,
                     int components, float4* acc_r, float4* acc_m)
{
    float mu_s_t = skylut_zenith_cosine_along_ray(1.0f, r_mu_s, nu, t, r_t);
    float4 tau_sun = skylut_tau_lookup(s, tau, tau_width, tau_height, h_t, mu_s_t);
    float3 transmit = exp(-(ext_r.xyz * col_r + ext_m.xyz * col_m + tau_sun.xyz));  // 3 exp, not 4
    if (components & 1) (*acc_r).xyz += (w * rho_r) * transmit;
    if (components & 2) (*acc_m).xyz += (w * rho_m) * transmit;
}

// Per view-ray row of the scattering table (i_r, i_mu): the quadrature nodes of the whole ray
// cut at its perigee, shared by all size_mu_s x size_nu texels of the row whose ray the
// planet's shadow does not cross (most of them). Node k of row y is nodes[y * max_nodes + k]:
// a = (t, r, h, w), b = (rho_r, rho_m, col_r, col_m).
__kernel void skylut_view_ray_nodes(__global const float4* rows, skylut_shell s,
                                    __constant float* gl, int segments, int max_nodes,
                                    __global float4* nodes_a, __global float4* nodes_b,
                                    __global int* node_count)
{
    int y = (int)get_global_id(0);
    float4 row = rows[y];
    float h = row.x, mu = row.y;
    float R = s.bottom_radius_m;
    float t_end = row.z;
    float t_p = clamp(-(R + h) * mu, 0.0f, t_end);
    float cuts[3] = {0.0f, t_p, t_end};
    float2 column = (float2)(0.0f, 0.0f);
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
            for (int i = 0; i < SKYLUT_GL_NODES; ++i, ++n) {
                nodes_a[y * max_nodes + n] = (float4)(seg.t[i], seg.r[i], seg.h[i], seg.w[i]);
                nodes_b[y * max_nodes + n] = (float4)(seg.rho_r[i], seg.rho_m[i], seg.col_r[i], seg.col_m[i]);
            }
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
    __global const float4* rows,      // per (i_r, i_mu): (h, mu, ray length, 0)
    __global const float* mu_s_values,  // per (i_r, i_mu_s): the sun axis follows each altitude's horizon
    int size_mu, int size_mu_s, int size_nu, int r_first,
    skylut_shell s, float4 extinction_rayleigh, float4 extinction_mie,
    __global const float4* tau, int tau_width, int tau_height,
    __constant float* gl, int segments,
    __global const float4* nodes_a, __global const float4* nodes_b,
    __global const int* node_count, int max_nodes,
    __global float4* rayleigh_out, __global float4* mie_out, int components)
{
    int x = (int)get_global_id(0);
    int y = (int)get_global_id(1) + r_first * size_mu;
    int width = size_nu * size_mu_s;
    int i_nu = x / size_mu_s, i_mu_s = x % size_mu_s;

    float4 row = rows[y];
    float h = row.x, mu = row.y;
    float mu_s = mu_s_values[(y / size_mu) * size_mu_s + i_mu_s];
    float nu = skylut_nu_from_x(mu, mu_s, (float)i_nu / (float)(size_nu - 1));
    float R = s.bottom_radius_m;
    float r = R + h;

    float t_end = row.z;
    float t_p = clamp(-r * mu, 0.0f, t_end);

    // The planet's shadow on this ray (shared math), clipped to the ray.
    float r_mu_s = r * mu_s;
    float lo = max(skylut_shadow_bound(R, h, mu, mu_s, nu, false), 0.0f);
    float hi = min(skylut_shadow_bound(R, h, mu, mu_s, nu, true), t_end);

    float4 acc_r = (float4)(0.0f), acc_m = (float4)(0.0f);
    if (!(hi > lo)) {
        // No shadow on this ray: the row's shared nodes.
        int n = node_count[y];
        for (int k = 0; k < n; ++k) {
            float4 a = nodes_a[y * max_nodes + k], b = nodes_b[y * max_nodes + k];
            skylut_add_node(s, extinction_rayleigh, extinction_mie, tau, tau_width, tau_height,
                            r_mu_s, nu, a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, components, &acc_r, &acc_m);
        }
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
        float2 column = (float2)(0.0f, 0.0f);  // camera -> current position, m
        skylut_segment seg;
        for (int k = 0; k + 1 < n; ++k) {
            float a = cuts[k], b = cuts[k + 1];
            if (b <= a) continue;
            float mid = 0.5f * (a + b);
            int lit = !(mid > lo && mid < hi);
            int segs = skylut_segments_for(segments, a, b, t_end);
            float unit = skylut_segment_unit(b - a, segs);
            float sa = a;
            // Segments in increasing t: `column` must always hold camera -> segment start.
            for (int j = 0; j < segs; ++j) {
                float sb = j == segs - 1 ? b : sa + skylut_segment_length(unit, j, segs, a >= t_p);
                float2 next = skylut_segment_nodes(s, h, mu, sa, sb, column, gl, &seg);
                if (lit)
                    for (int i = 0; i < SKYLUT_GL_NODES; ++i)
                        skylut_add_node(s, extinction_rayleigh, extinction_mie, tau, tau_width,
                                        tau_height, r_mu_s, nu, seg.t[i], seg.r[i], seg.h[i],
                                        seg.w[i], seg.rho_r[i], seg.rho_m[i], seg.col_r[i],
                                        seg.col_m[i], components, &acc_r, &acc_m);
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
    } else {
        int lit0 = !(hi > lo && lo <= 0.0f && hi > 0.0f);
        float4 transmit = lit0 ? exp(-skylut_tau_lookup(s, tau, tau_width, tau_height, h, mu_s))
                               : (float4)(0.0f);
        acc_r = (s.thickness_m * skylut_density(s.inv_scale_height_rayleigh, h)) * transmit;
        acc_m = (s.thickness_m * skylut_density(s.inv_scale_height_mie, h)) * transmit;
    }
    int out = y * width + x;
    acc_r.w = 0.0f;
    acc_m.w = 0.0f;
    if (components & 1) rayleigh_out[out] = acc_r;
    if (components & 2) mie_out[out] = acc_m;
}
