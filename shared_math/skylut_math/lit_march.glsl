// The twilight march: where the tables cannot resolve the planet's shadow, samplers integrate
// single scattering along the lit part of the view ray themselves, with the transmittance
// table for both the camera-side and the sun-side transmittance (docs/lut_format.md "A
// sampler, step by step", the twilight march). This file holds what every sampler shares: when
// to march, the lit intervals, and the quadrature's nodes and weights; the loop that looks up
// the transmittance table at each node is each sampler's own (it owns the texture).
// Lengths in metres, cosines dimensionless. Part of skylut_math.glsl: include that file.

// Sun cosine margin above the local horizon, dimensionless: within it (at the camera, or at the
// ray's lowest point) the scattering table's sun axis interpolates across the shadow edge.
// 0.1 (about 5.7 deg) measured on the earth tables (docs/accuracy.md "Twilight"): 0.05 leaves a
// twilight p99 of 0.84 % and a max of 1.9 %, 0.1 gives 0.39 % and 1.5 %.
#define SKYLUT_LIT_MARCH_BAND SKYLUT_R(0.1)
// Gauss-Legendre subintervals per lit interval, 8 nodes each: 2 (16 nodes) measured within 7 %
// of 4 subintervals' p99 (docs/accuracy.md "Twilight").
#define SKYLUT_LIT_MARCH_SUBINTERVALS 2
#define SKYLUT_LIT_MARCH_SUBINTERVALS_REAL SKYLUT_R(2.0)

// Width of the blend between the march and the tables, in the same sun-cosine margin: the
// weight falls from 1 at SKYLUT_LIT_MARCH_BAND - SKYLUT_LIT_MARCH_BLEND to 0 at the band's
// edge, so the sky stays continuous where the method changes.
#define SKYLUT_LIT_MARCH_BLEND SKYLUT_R(0.02)

// The march's weight for a view ray from inside the atmosphere (length d to the ground or the
// top), in [0, 1]; the tables' weight is 1 minus it. 1 where the ray crosses the planet's
// shadow; else decided by the sun's margin above the horizon (its cosine minus the horizon's)
// at the camera and at the ray's lowest point (its perigee, or the ground it hits), the smaller
// of the two: 1 below SKYLUT_LIT_MARCH_BAND - SKYLUT_LIT_MARCH_BLEND, 0 from the band on,
// smoothstep between.
// The lit parts of [0, length_m]: the ray minus the shadow interval [lo, hi]
// (skylut_shadow_bound's two ends, computed once per ray by the caller), at most two
// intervals, k = 0 before the shadow and k = 1 after it. Interval k is
// [skylut_lit_start(k), skylut_lit_end(k)], empty when end <= start.
SKYLUT_FN bool skylut_shadow_on_ray(skylut_real lo, skylut_real hi, skylut_real length_m)
{
    return hi > lo && hi > SKYLUT_R(0.0) && lo < length_m;
}

SKYLUT_FN skylut_real skylut_lit_start(skylut_real lo, skylut_real hi, skylut_real length_m, int k)
{
    if (k == 0) return SKYLUT_R(0.0);
    return skylut_shadow_on_ray(lo, hi, length_m) ? clamp(hi, SKYLUT_R(0.0), length_m) : length_m;
}

SKYLUT_FN skylut_real skylut_lit_end(skylut_real lo, skylut_real hi, skylut_real length_m, int k)
{
    if (k == 0) return skylut_shadow_on_ray(lo, hi, length_m) ? clamp(lo, SKYLUT_R(0.0), length_m) : length_m;
    return length_m;
}

// A sun high enough that no ray of the atmosphere needs the march: the sun's zenith angle at a
// point of the ray differs from the camera's by at most the central angle between them, at most
// 2 alpha with cos alpha = R / (R + H) (a ray grazing from the top back to the top), and a
// point's margin is at least its sun cosine (its horizon cosine is <= 0). So the march weight
// is 0 when cos(zenith + 2 alpha) >= band, i.e. mu_s >= cos(acos(band) - 2 alpha)
// = band cos(2 alpha) + sqrt(1 - band^2) sin(2 alpha). For the Earth (H = 100 km): sun zenith
// below 64 deg. A test per frame in effect (mu_s is the frame's), so daylight pays one branch.
SKYLUT_FN bool skylut_lit_march_needless(skylut_real bottom_radius_m, skylut_real thickness_m, skylut_real mu_s)
{
    skylut_real c = bottom_radius_m / (bottom_radius_m + thickness_m);      // cos alpha
    skylut_real s = sqrt(max(SKYLUT_R(1.0) - c * c, SKYLUT_R(0.0)));        // sin alpha
    skylut_real cos_2a = SKYLUT_R(2.0) * c * c - SKYLUT_R(1.0);
    skylut_real sin_2a = SKYLUT_R(2.0) * s * c;
    skylut_real b = SKYLUT_LIT_MARCH_BAND;
    return mu_s >= b * cos_2a + sqrt(SKYLUT_R(1.0) - b * b) * sin_2a;
}

SKYLUT_FN skylut_real skylut_lit_march_weight(skylut_real bottom_radius_m, skylut_real altitude_m, skylut_real mu,
                                             skylut_real mu_s, skylut_real nu, skylut_real length_m, bool hits_ground)
{
    skylut_real lo = skylut_shadow_bound(bottom_radius_m, altitude_m, mu, mu_s, nu, false);
    skylut_real hi = skylut_shadow_bound(bottom_radius_m, altitude_m, mu, mu_s, nu, true);
    if (skylut_shadow_on_ray(lo, hi, length_m)) return SKYLUT_R(1.0);
    skylut_real t_low = hits_ground ? length_m
                                    : clamp(skylut_perigee_distance(bottom_radius_m + altitude_m, mu),
                                            SKYLUT_R(0.0), length_m);
    skylut_real h_low = max(skylut_altitude_along_ray(bottom_radius_m, altitude_m, mu, t_low), SKYLUT_R(0.0));
    skylut_real mu_s_low = skylut_zenith_cosine_at_distance(bottom_radius_m, altitude_m, mu, mu_s, nu, t_low);
    skylut_real margin = min(mu_s - skylut_horizon_mu(bottom_radius_m, altitude_m),
                             mu_s_low - skylut_horizon_mu(bottom_radius_m, h_low));
    return SKYLUT_R(1.0) - smoothstep(SKYLUT_LIT_MARCH_BAND - SKYLUT_LIT_MARCH_BLEND, SKYLUT_LIT_MARCH_BAND, margin);
}

// The 8-point Gauss-Legendre rule on [-1, 1] (Abramowitz & Stegun 1964, table 25.4): node i
// (ascending) and its weight. Exact for polynomials of degree 15.
SKYLUT_FN skylut_real skylut_gl8_node(int i)
{
    skylut_real x = i == 0 || i == 7   ? SKYLUT_R(0.9602898564975363)
                    : i == 1 || i == 6 ? SKYLUT_R(0.7966664774136267)
                    : i == 2 || i == 5 ? SKYLUT_R(0.5255324099163290)
                                       : SKYLUT_R(0.1834346424956498);
    return i < 4 ? -x : x;
}

SKYLUT_FN skylut_real skylut_gl8_weight(int i)
{
    return i == 0 || i == 7   ? SKYLUT_R(0.1012285362903763)
           : i == 1 || i == 6 ? SKYLUT_R(0.2223810344533745)
           : i == 2 || i == 5 ? SKYLUT_R(0.3137066458778873)
                              : SKYLUT_R(0.3626837833783620);
}

// Node i (0 .. 7) of subinterval `sub` (0 .. SKYLUT_LIT_MARCH_SUBINTERVALS - 1, as a real) of the
// march over [a, b]: its distance along the ray, and its weight in metres (the subinterval's
// half length times the rule's weight).
SKYLUT_FN skylut_real skylut_lit_node_distance(skylut_real a_m, skylut_real b_m, skylut_real sub, int i)
{
    skylut_real width = (b_m - a_m) / SKYLUT_LIT_MARCH_SUBINTERVALS_REAL;
    return a_m + width * (sub + SKYLUT_R(0.5) * (SKYLUT_R(1.0) + skylut_gl8_node(i)));
}

SKYLUT_FN skylut_real skylut_lit_node_weight_m(skylut_real a_m, skylut_real b_m, int i)
{
    return SKYLUT_R(0.5) * (b_m - a_m) / SKYLUT_LIT_MARCH_SUBINTERVALS_REAL * skylut_gl8_weight(i);
}
