// Table mappings: texel coordinate <-> physical value for every axis of the transmittance and
// scattering tables (docs/lut_format.md, mapping "skylut-bruneton-split-horizon" version 4).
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
// d = distance to the top, d_min = H - h (zenith), d_max = rho(h) + rho(top) (horizon).
SKYLUT_FN skylut_real skylut_sky_x_lin(skylut_real bottom_radius_m, skylut_real thickness_m,
                                       skylut_real altitude_m, skylut_real mu)
{
    skylut_real d = skylut_distance_to_top(bottom_radius_m, thickness_m, altitude_m, mu);
    skylut_real d_min = max(thickness_m - altitude_m, SKYLUT_R(0.0));
    skylut_real d_max = skylut_rho(bottom_radius_m, altitude_m)
                        + skylut_rho(bottom_radius_m, thickness_m);
    return clamp((d - d_min) / (d_max - d_min), SKYLUT_R(0.0), SKYLUT_R(1.0));
}

// Inverse: d = d_min + x_lin (d_max - d_min); from d^2 + 2 r mu d - (R_t^2 - r^2) = 0:
// mu = ((H - h)(2R + H + h) - d^2) / (2 r d), 1 when d = 0.
SKYLUT_FN skylut_real skylut_mu_sky_from_x_lin(skylut_real bottom_radius_m, skylut_real thickness_m,
                                               skylut_real altitude_m, skylut_real x_lin)
{
    skylut_real d_min = max(thickness_m - altitude_m, SKYLUT_R(0.0));
    skylut_real d_max = skylut_rho(bottom_radius_m, altitude_m)
                        + skylut_rho(bottom_radius_m, thickness_m);
    skylut_real d = d_min + x_lin * (d_max - d_min);
    skylut_real c = d_min * (SKYLUT_R(2.0) * bottom_radius_m + thickness_m + altitude_m);
    skylut_real r = bottom_radius_m + altitude_m;
    return d <= SKYLUT_R(0.0) ? SKYLUT_R(1.0)
                              : clamp((c - d * d) / (SKYLUT_R(2.0) * r * d), SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// The single-scattering and transmittance tables' sky half: x = 1 - sqrt(1 - x_lin), so texels
// crowd at the horizon, where optical depth and scattering change fastest (measured: 3x lower
// p99 transmittance error than x_lin at 256x64).
SKYLUT_FN skylut_real skylut_x_mu_sky(skylut_real bottom_radius_m, skylut_real thickness_m,
                                      skylut_real altitude_m, skylut_real mu)
{
    return SKYLUT_R(1.0) - sqrt(SKYLUT_R(1.0) - skylut_sky_x_lin(bottom_radius_m, thickness_m, altitude_m, mu));
}

// Inverse: x_lin = 1 - (1 - x)^2.
SKYLUT_FN skylut_real skylut_mu_sky_from_x(skylut_real bottom_radius_m, skylut_real thickness_m,
                                           skylut_real altitude_m, skylut_real x)
{
    return skylut_mu_sky_from_x_lin(bottom_radius_m, thickness_m, altitude_m,
                                    SKYLUT_R(1.0) - (SKYLUT_R(1.0) - x) * (SKYLUT_R(1.0) - x));
}

// The multiple component's sky half (mapping version 4, docs/lut_format.md "Multiple
// scattering"): x = 1 - sqrt(1 - sqrt(x_lin)). Near the zenith x_lin grows as the square of the
// zenith angle, so x is uniform in the angle there, while the horizon keeps the crowding of the
// axis above (1 - sqrt(x_lin) ~ (1 - x_lin) / 2). The multiple scattering changes slowly over
// the whole sky, and the axis above left the first texel spanning zenith angles 0-49.5 deg on
// the ground (40 sky texels), which the upward irradiance weights most (measured on the default earth tables:
// docs/accuracy.md "Iterated orders").
SKYLUT_FN skylut_real skylut_x_mu_sky_multiple(skylut_real bottom_radius_m, skylut_real thickness_m,
                                               skylut_real altitude_m, skylut_real mu)
{
    return SKYLUT_R(1.0)
           - sqrt(SKYLUT_R(1.0) - sqrt(skylut_sky_x_lin(bottom_radius_m, thickness_m, altitude_m, mu)));
}

// Inverse: x_lin = (1 - (1 - x)^2)^2.
SKYLUT_FN skylut_real skylut_mu_sky_multiple_from_x(skylut_real bottom_radius_m, skylut_real thickness_m,
                                                    skylut_real altitude_m, skylut_real x)
{
    skylut_real s = SKYLUT_R(1.0) - (SKYLUT_R(1.0) - x) * (SKYLUT_R(1.0) - x);
    return skylut_mu_sky_from_x_lin(bottom_radius_m, thickness_m, altitude_m, s * s);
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
// d^2 + 2 r mu d + h (2R + h) = 0, mu = -(h (2R + h) + d^2) / (2 r d). On the ground itself
// (d = 0 for every x) the limit of the ray as h -> 0: the nadir at x = 1, else horizontal, since
// d = (1 - x) rho + x h with rho = sqrt(2 R h) gives mu ~ -(1 + (1 - x)^2) / (1 - x) sqrt(h / 2R)
// -> 0; -1e-9 keeps the ray just below the horizon, meeting the ground at distance 0. (A texel
// there holds the integrand at the camera: the same in every direction for single scattering,
// not for the iterated orders' multiple component, whose phase functions are applied.)
SKYLUT_FN skylut_real skylut_mu_ground_from_x(skylut_real bottom_radius_m, skylut_real altitude_m,
                                              skylut_real x)
{
    skylut_real d_max = skylut_rho(bottom_radius_m, altitude_m);
    skylut_real d = altitude_m + (SKYLUT_R(1.0) - x) * (d_max - altitude_m);
    skylut_real c = altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m);
    skylut_real r = bottom_radius_m + altitude_m;
    if (d <= SKYLUT_R(0.0)) return x >= SKYLUT_R(1.0) ? SKYLUT_R(-1.0) : SKYLUT_R(-1e-9);
    return clamp(-(c + d * d) / (SKYLUT_R(2.0) * r * d), SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// The multiple component's ground half (mapping version 4): y = 1 - sqrt(1 - x) with x the
// ground half above. Near the nadir 1 - x grows as the square of the angle from the nadir, so y
// is uniform in that angle there; x alone gave the last texel every view from the nadir to
// 68 deg away from it at 3 km (views 30 deg below the horizontal read their multiple scattering
// 9 % low). At the horizon y ~ x / 2.
SKYLUT_FN skylut_real skylut_x_mu_ground_multiple(skylut_real bottom_radius_m, skylut_real altitude_m,
                                                  skylut_real mu)
{
    return SKYLUT_R(1.0) - sqrt(SKYLUT_R(1.0) - skylut_x_mu_ground(bottom_radius_m, altitude_m, mu));
}

// Inverse: x = 1 - (1 - y)^2, then skylut_mu_ground_from_x (its limit directions at h = 0 too).
SKYLUT_FN skylut_real skylut_mu_ground_multiple_from_x(skylut_real bottom_radius_m, skylut_real altitude_m,
                                                       skylut_real y)
{
    return skylut_mu_ground_from_x(bottom_radius_m, altitude_m,
                                   SKYLUT_R(1.0) - (SKYLUT_R(1.0) - y) * (SKYLUT_R(1.0) - y));
}

// Texture coordinate of the scattering table's view axis (size_mu texels, two halves of
// size_mu / 2): sky rays in [0, 0.5), ground rays in (0.5, 1]; never across the seam.
SKYLUT_FN skylut_real skylut_v_mu(skylut_real x, skylut_real size_mu, bool hits_ground)
{
    skylut_real half_u = skylut_tc_from_unit(x, SKYLUT_R(0.5) * size_mu);
    return hits_ground ? SKYLUT_R(0.5) + SKYLUT_R(0.5) * half_u : SKYLUT_R(0.5) * half_u;
}

// Sun zenith axis (mapping version 2), per altitude and relative to the local horizon:
// x = 0 is the sun on the geometric horizon of the texel's (or the query's) altitude h,
// mu_h = skylut_horizon_mu(h), and x = 1 the sun at the zenith. The sun cosine is first
// rescaled to the ground's horizon, m = (mu_s - mu_h) / (1 - mu_h) in [0, 1], then mapped as
// Bruneton's sun axis from the ground: d = d_top(0, m), d_min = H, d_max = rho(top),
// x_lin = (d - d_min) / (d_max - d_min), x = (1 - x_lin)^q, q < 1 crowding texels towards
// the horizon (q = 0.6: measured all-suns p99 2.04 % / 2.00 % / 2.31 % for q = 0.5 / 0.6 /
// 0.9 on 32 x 80 x 43 x 12, docs/accuracy.md). (The distance from h itself would not do: at h = H every sun above the
// horizontal has d = 0.) A point whose sun is below its horizon is in the planet's shadow and
// samplers never look it up (docs/lut_format.md, the shadow-exit step: the exit point has its
// sun exactly on its horizon, x = 0, in every altitude slice); such suns clamp to x = 0.
// Trilinear filtering uses one x for both altitude slices, as the view axis does.
#define SKYLUT_MU_S_EXPONENT SKYLUT_R(0.6)

SKYLUT_FN skylut_real skylut_x_mu_s(skylut_real bottom_radius_m, skylut_real thickness_m,
                                    skylut_real altitude_m, skylut_real mu_s)
{
    skylut_real mu_h = skylut_horizon_mu(bottom_radius_m, altitude_m);
    skylut_real m = clamp((mu_s - mu_h) / (SKYLUT_R(1.0) - mu_h), SKYLUT_R(0.0), SKYLUT_R(1.0));
    skylut_real d = skylut_distance_to_top(bottom_radius_m, thickness_m, SKYLUT_R(0.0), m);
    skylut_real d_max = skylut_rho(bottom_radius_m, thickness_m);
    skylut_real x_lin = clamp((d - thickness_m) / (d_max - thickness_m), SKYLUT_R(0.0), SKYLUT_R(1.0));
    return pow(SKYLUT_R(1.0) - x_lin, SKYLUT_MU_S_EXPONENT);
}

// Inverse: x_lin = 1 - x^(1/q), d = d_min + x_lin (d_max - d_min), from
// d^2 + 2 R m d - rho(top)^2 = 0: m = (rho(top)^2 - d^2) / (2 R d), then
// mu_s = mu_h + m (1 - mu_h).
SKYLUT_FN skylut_real skylut_mu_s_from_x(skylut_real bottom_radius_m, skylut_real thickness_m,
                                         skylut_real altitude_m, skylut_real x)
{
    skylut_real rho_top = skylut_rho(bottom_radius_m, thickness_m);
    skylut_real x_lin = SKYLUT_R(1.0) - pow(clamp(x, SKYLUT_R(0.0), SKYLUT_R(1.0)),
                                            SKYLUT_R(1.0) / SKYLUT_MU_S_EXPONENT);
    skylut_real d = thickness_m + x_lin * (rho_top - thickness_m);
    skylut_real m = clamp((rho_top - d) * (rho_top + d) / (SKYLUT_R(2.0) * bottom_radius_m * d),
                          SKYLUT_R(0.0), SKYLUT_R(1.0));
    skylut_real mu_h = skylut_horizon_mu(bottom_radius_m, altitude_m);
    return clamp(mu_h + m * (SKYLUT_R(1.0) - mu_h), SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// The lowest sun the table holds at any altitude: the horizon of the top,
// -rho(top) / (R + H) (the `skylut:mu_s_min` attribute; cos 100.09 deg on earth). A camera
// whose sun is below it is in the planet's shadow from every altitude.
SKYLUT_FN skylut_real skylut_mu_s_min(skylut_real bottom_radius_m, skylut_real thickness_m)
{
    return skylut_horizon_mu(bottom_radius_m, thickness_m);
}

// View-sun axis (mapping version 2): nu rescaled to the range that the view and sun zenith
// cosines allow, nu = mu mu_s + s c with s = sqrt((1 - mu^2)(1 - mu_s^2)) and c the cosine of
// the sun's azimuth relative to the view (spherical law of cosines): x = (1 + c) / 2, so x = 0
// is the sun opposite the view in azimuth and x = 1 on the view's side, and every slice holds
// a geometry that exists (linear in nu over [-1, 1], slices outside the range were clamped
// duplicates). Where s = 0 (view or sun at the zenith or nadir) nu does not depend on the
// azimuth: x = 1. Not texel-centred: slice k holds x = k / (size_nu - 1) exactly
// (interpolated by hand between two slices). Measured (docs/accuracy.md): all-suns p99
// 3.3 % -> 2.5 % on 32 x 80 x 64 x 8; linear in the azimuth angle instead was worse (3.8 %).
SKYLUT_FN skylut_real skylut_x_nu(skylut_real mu, skylut_real mu_s, skylut_real nu)
{
    skylut_real s = sqrt(max((SKYLUT_R(1.0) - mu * mu) * (SKYLUT_R(1.0) - mu_s * mu_s), SKYLUT_R(0.0)));
    skylut_real c = s > SKYLUT_R(0.0) ? clamp((nu - mu * mu_s) / s, SKYLUT_R(-1.0), SKYLUT_R(1.0))
                                      : SKYLUT_R(1.0);
    return SKYLUT_R(0.5) * (SKYLUT_R(1.0) + c);
}

// Inverse: nu = mu mu_s + s (2 x - 1), clamped to [-1, 1].
SKYLUT_FN skylut_real skylut_nu_from_x(skylut_real mu, skylut_real mu_s, skylut_real x)
{
    skylut_real s = sqrt(max((SKYLUT_R(1.0) - mu * mu) * (SKYLUT_R(1.0) - mu_s * mu_s), SKYLUT_R(0.0)));
    return clamp(mu * mu_s + s * (SKYLUT_R(2.0) * x - SKYLUT_R(1.0)), SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// The range of nu that a view with zenith cosine mu and a sun with mu_s allow:
// mu mu_s -+ sqrt((1 - mu^2)(1 - mu_s^2)) (spherical law of cosines, azimuth 180 / 0 deg).
SKYLUT_FN skylut_real skylut_clamp_nu(skylut_real nu, skylut_real mu, skylut_real mu_s)
{
    skylut_real s = sqrt(max((SKYLUT_R(1.0) - mu * mu) * (SKYLUT_R(1.0) - mu_s * mu_s), SKYLUT_R(0.0)));
    return clamp(nu, mu * mu_s - s, mu * mu_s + s);
}

// --- Scene-profile domains of the scattering table (mapping version 3) ----------------------
// A profile (docs/profiles.md) bakes the scattering table over a sub-range of the altitude and
// sun axes. Each axis is the full axis above restricted to the domain and rescaled to [0, 1],
// so the full domain (altitudes [0, H], sun cosines [-1, 1]) gives exactly the full axes. An
// axis whose domain is one value has one texel (size 1: x is 0, the lookup is that slice).

// Altitude axis over [h_min, h_max]: x = (rho(h) - rho_min) / (rho_max - rho_min) with
// rho_min = rho(h_min), rho_max = rho(h_max): per-table constants, so a sampler computes them
// once (the GLSL parameter block carries them) and a lookup takes one square root.
SKYLUT_FN skylut_real skylut_x_r_from_rho_bounds(skylut_real bottom_radius_m, skylut_real altitude_m,
                                                 skylut_real rho_min_m, skylut_real rho_max_m)
{
    skylut_real span = rho_max_m - rho_min_m;
    return span > SKYLUT_R(0.0)
               ? clamp((skylut_rho(bottom_radius_m, altitude_m) - rho_min_m) / span, SKYLUT_R(0.0), SKYLUT_R(1.0))
               : SKYLUT_R(0.0);
}

// The same from the altitude bounds themselves.
SKYLUT_FN skylut_real skylut_x_r_domain(skylut_real bottom_radius_m, skylut_real altitude_m,
                                        skylut_real altitude_min_m, skylut_real altitude_max_m)
{
    return skylut_x_r_from_rho_bounds(bottom_radius_m, altitude_m, skylut_rho(bottom_radius_m, altitude_min_m),
                                      skylut_rho(bottom_radius_m, altitude_max_m));
}

// Inverse: rho = rho(h_min) + x (rho(h_max) - rho(h_min)), h = skylut_altitude_from_rho(rho).
SKYLUT_FN skylut_real skylut_altitude_from_x_r_domain(skylut_real bottom_radius_m, skylut_real x,
                                                      skylut_real altitude_min_m, skylut_real altitude_max_m)
{
    skylut_real rho_min = skylut_rho(bottom_radius_m, altitude_min_m);
    skylut_real rho_max = skylut_rho(bottom_radius_m, altitude_max_m);
    return x <= SKYLUT_R(0.0) ? altitude_min_m
         : x >= SKYLUT_R(1.0) ? altitude_max_m
                              : skylut_altitude_from_rho(bottom_radius_m, rho_min + x * (rho_max - rho_min));
}

// Sun axis over sun cosines [mu_s_lo, mu_s_hi]: a crop [x_lo, x_hi] of the full sun axis,
// the same for every altitude slice, so each slice keeps the full axis's meaning (its sun
// relative to its own horizon) and trilinear filtering across slices stays as consistent as
// in the full table. x_full(h, mu_s) grows with h for a fixed mu_s (the horizon drops), so the
// crop holding every sun of the domain at every altitude of it is
// x_lo = x_full(h_min, mu_s_lo), x_hi = x_full(h_max, mu_s_hi) (skylut_sun_axis_lo / _hi).
// The full domain gives x_lo = 0, x_hi = 1 exactly: the full axis. A fixed sun has one texel
// on the axis (its coordinate is then irrelevant; the generator bakes the fixed sun itself).
SKYLUT_FN skylut_real skylut_sun_axis_lo(skylut_real bottom_radius_m, skylut_real thickness_m,
                                         skylut_real altitude_min_m, skylut_real mu_s_lo)
{
    return skylut_x_mu_s(bottom_radius_m, thickness_m, altitude_min_m, mu_s_lo);
}

SKYLUT_FN skylut_real skylut_sun_axis_hi(skylut_real bottom_radius_m, skylut_real thickness_m,
                                         skylut_real altitude_max_m, skylut_real mu_s_hi)
{
    return skylut_x_mu_s(bottom_radius_m, thickness_m, altitude_max_m, mu_s_hi);
}

// x = (x_full(h, mu_s) - x_lo) / (x_hi - x_lo), clamped to [0, 1].
SKYLUT_FN skylut_real skylut_x_mu_s_domain(skylut_real bottom_radius_m, skylut_real thickness_m,
                                           skylut_real altitude_m, skylut_real mu_s,
                                           skylut_real x_lo, skylut_real x_hi)
{
    skylut_real x = skylut_x_mu_s(bottom_radius_m, thickness_m, altitude_m, mu_s);
    if (x_lo <= SKYLUT_R(0.0) && x_hi >= SKYLUT_R(1.0)) return x;
    return x_hi > x_lo ? clamp((x - x_lo) / (x_hi - x_lo), SKYLUT_R(0.0), SKYLUT_R(1.0)) : SKYLUT_R(0.0);
}

// The multiple component's sun axis (docs/lut_format.md "Multiple scattering"): uniform in the
// sun's zenith cosine over [mu_lo, mu_hi], the same at every altitude, so that it reaches below
// each altitude's horizon, where a camera in the planet's shadow still receives multiple
// scattering (the single-scattering axis above starts at the horizon). mu_lo = mu_hi (a fixed
// sun): x = 0, the axis's one texel.
SKYLUT_FN skylut_real skylut_x_mu_s_multiple(skylut_real mu_s, skylut_real mu_lo, skylut_real mu_hi)
{
    return mu_hi > mu_lo ? clamp((mu_s - mu_lo) / (mu_hi - mu_lo), SKYLUT_R(0.0), SKYLUT_R(1.0)) : SKYLUT_R(0.0);
}

// Inverse: mu_s = mu_lo + x (mu_hi - mu_lo).
SKYLUT_FN skylut_real skylut_mu_s_multiple_from_x(skylut_real x, skylut_real mu_lo, skylut_real mu_hi)
{
    return mu_lo + x * (mu_hi - mu_lo);
}

// --- The orders' grid's sun axis (generator/kernels/multiple_orders.cl) ---------------------
// x in [0, 1] over mu_s in [mu_lo, 1], two uniform pieces that meet at x = 8/15, mu_s = the knee:
// 16 of the grid's 30 cells from mu_lo to the knee, where the light changes fastest (the sun near
// and below the horizon: a twilight field that a uniform axis of 24 cells blurred, 4.7 % against
// 1.3 % on the zenith 2 deg after sunset), 14 above it (8 left the sky irradiance with the sun
// 15 deg up 0.74 % low in blue, 14 0.53 %). Clamped to the axis.
SKYLUT_FN skylut_real skylut_orders_sun_knee()
{
    return SKYLUT_R(0.2);
}

// The share of the axis below the knee (16 / 30).
SKYLUT_FN skylut_real skylut_orders_sun_knee_x()
{
    return SKYLUT_R(8.0) / SKYLUT_R(15.0);
}

SKYLUT_FN skylut_real skylut_x_mu_s_orders(skylut_real mu_s, skylut_real mu_lo)
{
    skylut_real knee = skylut_orders_sun_knee(), k = skylut_orders_sun_knee_x();
    skylut_real x = mu_s < knee ? k * (mu_s - mu_lo) / (knee - mu_lo)
                                : k + (SKYLUT_R(1.0) - k) * (mu_s - knee) / (SKYLUT_R(1.0) - knee);
    return clamp(x, SKYLUT_R(0.0), SKYLUT_R(1.0));
}

// Inverse of skylut_x_mu_s_orders.
SKYLUT_FN skylut_real skylut_mu_s_orders_from_x(skylut_real x, skylut_real mu_lo)
{
    skylut_real knee = skylut_orders_sun_knee(), k = skylut_orders_sun_knee_x();
    return x < k ? mu_lo + x / k * (knee - mu_lo)
                 : knee + (x - k) / (SKYLUT_R(1.0) - k) * (SKYLUT_R(1.0) - knee);
}

// Inverse: mu_s = skylut_mu_s_from_x(x_lo + x (x_hi - x_lo)).
SKYLUT_FN skylut_real skylut_mu_s_from_x_domain(skylut_real bottom_radius_m, skylut_real thickness_m,
                                                skylut_real altitude_m, skylut_real x,
                                                skylut_real x_lo, skylut_real x_hi)
{
    if (x_lo <= SKYLUT_R(0.0) && x_hi >= SKYLUT_R(1.0))
        return skylut_mu_s_from_x(bottom_radius_m, thickness_m, altitude_m, x);
    return skylut_mu_s_from_x(bottom_radius_m, thickness_m, altitude_m, x_lo + x * (x_hi - x_lo));
}
