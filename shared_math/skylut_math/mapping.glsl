// Table mappings: texel coordinate <-> physical value for every axis of the transmittance and
// scattering tables (docs/lut_format.md, mapping "skylut-bruneton-split-horizon" version 1).
// Forward and inverse are written next to each other and tested in pairs
// (tests/test_mapping.cpp). Lengths in metres; n is an axis size in texels (as skylut_real).
// Part of skylut_math.glsl: include that file, not this one.

// Unit range [0, 1] -> texture coordinate of texel centres (Bruneton 2017): lookups at x = 0
// and x = 1 land on the first and last texel centres, so they never extrapolate.
SKYLUT_FN skylut_real skylut_tc_from_unit(skylut_real x, skylut_real n)
{
    return SKYLUT_R(0.5) / n + x * (SKYLUT_R(1.0) - SKYLUT_R(1.0) / n);
}

SKYLUT_FN skylut_real skylut_unit_from_tc(skylut_real u, skylut_real n)
{
    return (u - SKYLUT_R(0.5) / n) / (SKYLUT_R(1.0) - SKYLUT_R(1.0) / n);
}

// Distance to the horizon from altitude h: rho = sqrt(r^2 - R^2) = sqrt(h (2R + h)).
SKYLUT_FN skylut_real skylut_rho(skylut_real bottom_radius_m, skylut_real altitude_m)
{
    return sqrt(max(altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m), SKYLUT_R(0.0)));
}

// Inverse of skylut_rho: h = r - R = rho^2 / (r + R) with r = sqrt(R^2 + rho^2) (no
// subtraction of radii, so h keeps its relative precision near the ground).
SKYLUT_FN skylut_real skylut_altitude_from_rho(skylut_real bottom_radius_m, skylut_real rho_m)
{
    return rho_m * rho_m
           / (bottom_radius_m + sqrt(bottom_radius_m * bottom_radius_m + rho_m * rho_m));
}

// Altitude axis (both tables): x_r = rho(h) / rho(top).
SKYLUT_FN skylut_real skylut_x_r(skylut_real bottom_radius_m, skylut_real thickness_m,
                                 skylut_real altitude_m)
{
    return skylut_rho(bottom_radius_m, altitude_m) / skylut_rho(bottom_radius_m, thickness_m);
}

SKYLUT_FN skylut_real skylut_altitude_from_x_r(skylut_real bottom_radius_m,
                                               skylut_real thickness_m, skylut_real x_r)
{
    return skylut_altitude_from_rho(bottom_radius_m, x_r * skylut_rho(bottom_radius_m, thickness_m));
}

// Sky half of the view axis (both tables): x_lin = (d - d_min) / (d_max - d_min),
// d = distance to the top, d_min = H - h (zenith), d_max = rho(h) + rho(top) (horizon),
// warped as x = 1 - sqrt(1 - x_lin) so texels crowd at the horizon, where optical depth and
// scattering change fastest (measured: 3x lower p99 transmittance error than x_lin at 256x64).
SKYLUT_FN skylut_real skylut_x_mu_sky(skylut_real bottom_radius_m, skylut_real thickness_m,
                                      skylut_real altitude_m, skylut_real mu)
{
    skylut_real d = skylut_distance_to_top(bottom_radius_m, thickness_m, altitude_m, mu);
    skylut_real d_min = max(thickness_m - altitude_m, SKYLUT_R(0.0));
    skylut_real d_max = skylut_rho(bottom_radius_m, altitude_m)
                        + skylut_rho(bottom_radius_m, thickness_m);
    skylut_real x = clamp((d - d_min) / (d_max - d_min), SKYLUT_R(0.0), SKYLUT_R(1.0));
    return SKYLUT_R(1.0) - sqrt(SKYLUT_R(1.0) - x);
}

// Inverse: x_lin = 1 - (1 - x)^2, d = d_min + x_lin (d_max - d_min); from
// d^2 + 2 r mu d - (R_t^2 - r^2) = 0: mu = ((H - h)(2R + H + h) - d^2) / (2 r d), 1 when d = 0.
SKYLUT_FN skylut_real skylut_mu_sky_from_x(skylut_real bottom_radius_m, skylut_real thickness_m,
                                           skylut_real altitude_m, skylut_real x)
{
    skylut_real d_min = max(thickness_m - altitude_m, SKYLUT_R(0.0));
    skylut_real d_max = skylut_rho(bottom_radius_m, altitude_m)
                        + skylut_rho(bottom_radius_m, thickness_m);
    skylut_real xl = SKYLUT_R(1.0) - (SKYLUT_R(1.0) - x) * (SKYLUT_R(1.0) - x);
    skylut_real d = d_min + xl * (d_max - d_min);
    skylut_real c = d_min * (SKYLUT_R(2.0) * bottom_radius_m + thickness_m + altitude_m);
    skylut_real r = bottom_radius_m + altitude_m;
    return d <= SKYLUT_R(0.0) ? SKYLUT_R(1.0)
                              : clamp((c - d * d) / (SKYLUT_R(2.0) * r * d), SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// Ground half of the scattering table's view axis: x = (d_max - d) / (d_max - d_min),
// d = distance to the ground, d_min = h (nadir), d_max = rho(h) (horizon): x = 0 at the
// horizon, 1 at the nadir; 0 when d_max = d_min (h = 0).
SKYLUT_FN skylut_real skylut_x_mu_ground(skylut_real bottom_radius_m, skylut_real altitude_m,
                                         skylut_real mu)
{
    skylut_real d = skylut_distance_to_ground(bottom_radius_m, altitude_m, mu);
    skylut_real d_max = skylut_rho(bottom_radius_m, altitude_m);
    skylut_real span = d_max - altitude_m;
    return span <= SKYLUT_R(0.0) ? SKYLUT_R(0.0)
                                 : clamp((d_max - d) / span, SKYLUT_R(0.0), SKYLUT_R(1.0));
}

// Inverse: d = d_min + (1 - x)(d_max - d_min) (exact at the nadir, x = 1); from
// d^2 + 2 r mu d + h (2R + h) = 0, mu = -(h (2R + h) + d^2) / (2 r d), and mu = -1 when d = 0.
SKYLUT_FN skylut_real skylut_mu_ground_from_x(skylut_real bottom_radius_m, skylut_real altitude_m,
                                              skylut_real x)
{
    skylut_real d_max = skylut_rho(bottom_radius_m, altitude_m);
    skylut_real d = altitude_m + (SKYLUT_R(1.0) - x) * (d_max - altitude_m);
    skylut_real c = altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m);
    skylut_real r = bottom_radius_m + altitude_m;
    return d <= SKYLUT_R(0.0) ? SKYLUT_R(-1.0)
                              : clamp(-(c + d * d) / (SKYLUT_R(2.0) * r * d), SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// Texture coordinate of the scattering table's view axis (size_mu texels, two halves of
// size_mu / 2): sky rays in [0, 0.5), ground rays in (0.5, 1]; never across the seam.
SKYLUT_FN skylut_real skylut_v_mu(skylut_real x, skylut_real size_mu, bool hits_ground)
{
    skylut_real half_u = skylut_tc_from_unit(x, SKYLUT_R(0.5) * size_mu);
    return hits_ground ? SKYLUT_R(0.5) + SKYLUT_R(0.5) * half_u : SKYLUT_R(0.5) * half_u;
}

// Sun zenith axis (Bruneton 2017): a = (d - d_min) / (d_max - d_min) with d the distance to
// the top from the ground towards the sun, d_min = H, d_max = rho(top); A the same for
// mu_s_min; x = max(1 - a / A, 0) / (1 + a). Dense near the horizon, where the light changes
// fastest; suns below mu_s_min are clamped to it.
SKYLUT_FN skylut_real skylut_mu_s_a(skylut_real bottom_radius_m, skylut_real thickness_m,
                                    skylut_real mu_s)
{
    skylut_real d = skylut_distance_to_top(bottom_radius_m, thickness_m, SKYLUT_R(0.0), mu_s);
    skylut_real d_max = skylut_rho(bottom_radius_m, thickness_m);
    return (d - thickness_m) / (d_max - thickness_m);
}

// Warp of Bruneton's sun coordinate x_b towards the horizon (x_b of mu_s = 0 is
// x_h = (1 - 1/A) / 2): x = x_h + (1 - x_h) ((x_b - x_h) / (1 - x_h))^p above it and
// x = x_h - x_h ((x_h - x_b) / x_h)^p below, p = 0.8 < 1, so texels crowd where the planet's
// shadow sweeps over the sky. Measured (docs/accuracy.md): p99 of the sky with the sun up
// 1.22 % -> 1.07 % on the default table; p = 0.65 and 0.5 gain nothing more.
#define SKYLUT_MU_S_WARP SKYLUT_R(0.8)

SKYLUT_FN skylut_real skylut_mu_s_horizon_x(skylut_real big_a)
{
    return max(SKYLUT_R(1.0) - SKYLUT_R(1.0) / big_a, SKYLUT_R(0.0)) * SKYLUT_R(0.5);
}

SKYLUT_FN skylut_real skylut_mu_s_warp(skylut_real x, skylut_real x_h, skylut_real p)
{
    skylut_real t = x - x_h;
    return t >= SKYLUT_R(0.0) ? x_h + (SKYLUT_R(1.0) - x_h) * pow(t / (SKYLUT_R(1.0) - x_h), p)
                              : x_h - x_h * pow(-t / x_h, p);
}

SKYLUT_FN skylut_real skylut_x_mu_s(skylut_real bottom_radius_m, skylut_real thickness_m,
                                    skylut_real mu_s, skylut_real mu_s_min)
{
    skylut_real a = skylut_mu_s_a(bottom_radius_m, thickness_m, mu_s);
    skylut_real big_a = skylut_mu_s_a(bottom_radius_m, thickness_m, mu_s_min);
    skylut_real x_b = clamp(max(SKYLUT_R(1.0) - a / big_a, SKYLUT_R(0.0)) / (SKYLUT_R(1.0) + a),
                            SKYLUT_R(0.0), SKYLUT_R(1.0));
    return skylut_mu_s_warp(x_b, skylut_mu_s_horizon_x(big_a), SKYLUT_MU_S_WARP);
}

// Inverse: unwarp, then a = (A - x A) / (1 + x A), d = d_min + min(a, A)(d_max - d_min), and
// from d^2 + 2 R mu_s d - rho(top)^2 = 0: mu_s = (rho(top)^2 - d^2) / (2 R d), 1 when d = 0.
SKYLUT_FN skylut_real skylut_mu_s_from_x(skylut_real bottom_radius_m, skylut_real thickness_m,
                                         skylut_real x, skylut_real mu_s_min)
{
    skylut_real big_a = skylut_mu_s_a(bottom_radius_m, thickness_m, mu_s_min);
    skylut_real x_b = skylut_mu_s_warp(x, skylut_mu_s_horizon_x(big_a), SKYLUT_R(1.0) / SKYLUT_MU_S_WARP);
    skylut_real a = (big_a - x_b * big_a) / (SKYLUT_R(1.0) + x_b * big_a);
    skylut_real rho_top = skylut_rho(bottom_radius_m, thickness_m);
    skylut_real d = thickness_m + min(a, big_a) * (rho_top - thickness_m);
    return d <= SKYLUT_R(0.0)
               ? SKYLUT_R(1.0)
               : clamp((rho_top * rho_top - d * d) / (SKYLUT_R(2.0) * bottom_radius_m * d),
                       SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// View-sun axis: linear, texel k holds nu = -1 + 2 k / (size_nu - 1) exactly (not
// texel-centred: it is interpolated by hand between two slices).
SKYLUT_FN skylut_real skylut_nu_from_index(skylut_real k, skylut_real size_nu)
{
    return SKYLUT_R(-1.0) + SKYLUT_R(2.0) * k / (size_nu - SKYLUT_R(1.0));
}

// The range of nu that a view with zenith cosine mu and a sun with mu_s allow:
// mu mu_s -+ sqrt((1 - mu^2)(1 - mu_s^2)) (spherical law of cosines, azimuth 180 / 0 deg).
SKYLUT_FN skylut_real skylut_clamp_nu(skylut_real nu, skylut_real mu, skylut_real mu_s)
{
    skylut_real s = sqrt(max((SKYLUT_R(1.0) - mu * mu) * (SKYLUT_R(1.0) - mu_s * mu_s), SKYLUT_R(0.0)));
    return clamp(nu, mu * mu_s - s, mu * mu_s + s);
}
