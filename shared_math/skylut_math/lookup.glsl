// Table lookups: the scalar arithmetic every sampler of the baked tables shares (the GLSL
// runtime, the C++ CPU sampler, the OpenCL generator's lookup of its own transmittance table):
// clamp-to-edge linear texel addressing, the cubic transmittance stencil and its weights, the
// view-sun slice pair, the log decode and the d / H factor of scattering texels
// (docs/lut_format.md, "A sampler, step by step"). Lengths in metres; n, m, size_* are axis
// sizes in texels and s, lo positions in texel space (texel i's centre at s = i), as skylut_real.
// Part of skylut_math.glsl: include that file, not this one.

// --- Clamp-to-edge linear filtering ---------------------------------------------------------
// GL_LINEAR with GL_CLAMP_TO_EDGE (OpenGL 4.6 core, section 8.14.2): texels
// i0 = floor(n u - 1/2) and i0 + 1, each clamped to [0, n - 1], weight of the second
// frac(n u - 1/2). Written as x = clamp(n u - 1/2, 0, n - 1), i0 = clamp(floor(x), 0, n - 2),
// f = x - i0: the same texels and weights inside, and where the spec's two indices clamp to one
// edge texel this form puts all the weight on that texel, so both give the same value. An axis
// of one texel (a scene profile's fixed altitude or sun) gives i0 = 0, f = 0.

// Texel-space position x = clamp(n u - 1/2, 0, n - 1) of texture coordinate u.
SKYLUT_FN skylut_real skylut_texel_position(skylut_real u, skylut_real n)
{
    return clamp(u * n - SKYLUT_R(0.5), SKYLUT_R(0.0), n - SKYLUT_R(1.0));
}

// First of the two texels filtered at u: i0 in [0, max(n - 2, 0)].
SKYLUT_FN skylut_real skylut_texel_index(skylut_real u, skylut_real n)
{
    return max(min(floor(skylut_texel_position(u, n)), n - SKYLUT_R(2.0)), SKYLUT_R(0.0));
}

// Weight of texel i0 + 1 at u, in [0, 1]; 0 on an axis of one texel.
SKYLUT_FN skylut_real skylut_texel_fraction(skylut_real u, skylut_real n)
{
    return n > SKYLUT_R(1.0) ? skylut_texel_position(u, n) - skylut_texel_index(u, n) : SKYLUT_R(0.0);
}

// --- Cubic transmittance filtering (docs/lut_format.md "Transmittance filtering") -----------

// Cubic Lagrange weight of stencil texel k (0 .. 3) at offset t in [0, 3] from the first: the
// basis polynomial prod_{j != k} (t - j) / (k - j). The four sum to 1, reproduce cubics exactly,
// and at t = 0, 1, 2, 3 one of them is exactly 1 and the others exactly 0.
SKYLUT_FN skylut_real skylut_cubic_weight(skylut_real t, int k)
{
    skylut_real a = t - SKYLUT_R(1.0);
    skylut_real b = t - SKYLUT_R(2.0);
    skylut_real c = t - SKYLUT_R(3.0);
    return k == 0   ? -(a * b * c) / SKYLUT_R(6.0)
           : k == 1 ? (t * b * c) / SKYLUT_R(2.0)
           : k == 2 ? -(t * a * c) / SKYLUT_R(2.0)
                    : (t * a * b) / SKYLUT_R(6.0);
}

// First texel of the 4-texel stencil around texel-space position s on texels lo .. lo + m - 1
// (m >= 4): centred (floor(s) - 1) inside, shifted inwards (one-sided) at either end, so the
// stencil never leaves [lo, lo + m - 1] (nor crosses the view axis's horizon seam).
SKYLUT_FN skylut_real skylut_stencil_start(skylut_real s, skylut_real lo, skylut_real m)
{
    return clamp(floor(s) - SKYLUT_R(1.0), lo, lo + m - SKYLUT_R(4.0));
}

// Texel-space position of unit coordinate x on the stencil's texels lo .. lo + m - 1: the
// texel centres span x in [0, 1] exactly (skylut_tc_from_unit), s = lo + clamp(x, 0, 1) (m - 1).
SKYLUT_FN skylut_real skylut_stencil_position(skylut_real x, skylut_real lo, skylut_real m)
{
    return lo + clamp(x, SKYLUT_R(0.0), SKYLUT_R(1.0)) * (m - SKYLUT_R(1.0));
}

// --- Scattering table --------------------------------------------------------------------

// View-sun slice pair (skylut_x_nu: slice k holds x_nu = k / (size_nu - 1) exactly, interpolated
// by hand): the lower slice k = floor(x_nu (size_nu - 1)) kept in [0, size_nu - 2], and the
// weight of slice k + 1, x_nu (size_nu - 1) - k in [0, 1].
SKYLUT_FN skylut_real skylut_nu_slice(skylut_real x_nu, skylut_real size_nu)
{
    return clamp(floor(x_nu * (size_nu - SKYLUT_R(1.0))), SKYLUT_R(0.0), size_nu - SKYLUT_R(2.0));
}

SKYLUT_FN skylut_real skylut_nu_fraction(skylut_real x_nu, skylut_real size_nu)
{
    return clamp(x_nu * (size_nu - SKYLUT_R(1.0)) - skylut_nu_slice(x_nu, size_nu),
                 SKYLUT_R(0.0), SKYLUT_R(1.0));
}

// Texture coordinate across the table's width (size_nu slices of size_mu_s texels side by
// side) of sun coordinate u_mu_s (skylut_tc_from_unit on the sun axis) in slice k:
// (k + u_mu_s) / size_nu, so filtering never mixes two slices. u_mu_s is kept inside the
// slice's first and last texel centres by 4 float ulps of the packed coordinate
// (4 · 2^-24 · size_nu of the slice, 9.5e-5 of a texel on a 400-texel-wide table): at an end
// of the sun axis the packed coordinate sits exactly on the slice's edge, and its last-bit
// rounding by a float sampler (lavapipe, the CPU sampler) mixed a share of the neighbouring
// slice's texel from the other end of the sun axis into it, whose logarithm can differ by up to
// 69 (measured: 1.7e-5 of a horizon-sun texel in a sun 0.09 deg from the zenith, 0.12 % of that
// slice's light).
// The same split serves any texture of `blocks` tables side by side along one axis of
// `block_size` texels each (the Rayleigh texture's depth, the sky-view texture's width).
SKYLUT_FN skylut_real skylut_scattering_u(skylut_real slice, skylut_real u_mu_s, skylut_real blocks,
                                          skylut_real block_size)
{
    skylut_real margin = SKYLUT_R(4.0) * blocks * SKYLUT_R(5.9604644775390625e-8);  // 4 blocks 2^-24
    skylut_real lo = SKYLUT_R(0.5) / block_size + margin;
    skylut_real u = block_size > SKYLUT_R(1.0) ? clamp(u_mu_s, lo, SKYLUT_R(1.0) - lo) : SKYLUT_R(0.5);
    return (slice + u) / blocks;
}

// Scattering texels hold ln(max(S H / d, 1e-30)) (docs/lut_format.md "Decoding and radiance");
// a decoded value below this is an exact zero (a fully shadowed ray). The C++ constant
// lut_formats::kScatteringZero (lut_formats/include/skylut/lut_formats/lut_file.hpp) is checked against it.
#define SKYLUT_SCATTERING_ZERO SKYLUT_R(1e-25)

// The value S H / d of a filtered (log-domain) texel value: exp, and 0 below the zero threshold.
SKYLUT_FN skylut_real skylut_decode_scattering(skylut_real log_value)
{
    skylut_real v = exp(log_value);
    return v < SKYLUT_SCATTERING_ZERO ? SKYLUT_R(0.0) : v;
}

// The factor d / H that turns a decoded texel (S H / d: scattering scaled to a ray as long as
// the atmosphere is thick) into this ray's S: its length d (to the ground or the top, by
// `hits_ground`) over the thickness H.
SKYLUT_FN skylut_real skylut_ray_length_over_thickness(skylut_real bottom_radius_m, skylut_real thickness_m,
                                                       skylut_real altitude_m, skylut_real mu, bool hits_ground)
{
    return skylut_distance_to_end(bottom_radius_m, thickness_m, altitude_m, mu, hits_ground) / thickness_m;
}
