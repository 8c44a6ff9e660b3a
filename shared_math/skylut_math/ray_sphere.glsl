// Ray-sphere geometry for a ray starting at altitude h above a sphere of radius R (the ground)
// in a direction whose cosine with the local zenith is mu. Lengths in metres.
// Float32 robustness: the textbook discriminant r^2 (mu^2 - 1) + R^2
// cancels catastrophically at r ~ 6.4e6 m, so every difference of squares is factored, the
// altitude h is carried as its own variable (a float r resolves altitude to ~0.5 m only), and
// each root is taken in the form that does not subtract nearly equal numbers.
// Part of skylut_math.glsl: include that file, not this one.

// Squared radius at distance t along the ray, minus R^2: r(t)^2 - R^2 = h (2R + h) + t (2 r mu + t).
SKYLUT_FN skylut_real skylut_radius_sq_minus_ground_sq(skylut_real bottom_radius_m, skylut_real altitude_m,
                                             skylut_real mu, skylut_real t_m)
{
    SKYLUT_PRECISE skylut_real r = bottom_radius_m + altitude_m;
    SKYLUT_PRECISE skylut_real v = altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m)
                                   + t_m * (SKYLUT_R(2.0) * r * mu + t_m);
    return v;
}

// Distance from the ray origin to the outer sphere of radius R + thickness, for an origin
// inside the shell (altitude <= thickness; above it the distance is clamped to the origin).
// Top: t^2 + 2 b t - (R_t^2 - r^2) = 0 with b = r mu; R_t^2 - r^2 = (H - h)(2R + H + h).
SKYLUT_FN skylut_real skylut_distance_to_top(skylut_real bottom_radius_m, skylut_real thickness_m,
                                   skylut_real altitude_m, skylut_real mu)
{
    SKYLUT_PRECISE skylut_real r = bottom_radius_m + altitude_m;
    SKYLUT_PRECISE skylut_real b = r * mu;
    SKYLUT_PRECISE skylut_real c = max(thickness_m - altitude_m, SKYLUT_R(0.0))
                                   * (SKYLUT_R(2.0) * bottom_radius_m + thickness_m + altitude_m);
    SKYLUT_PRECISE skylut_real root = sqrt(max(b * b + c, SKYLUT_R(0.0)));
    // Roots -b + root (b <= 0) or c / (b + root) (b > 0): the same value, no cancellation.
    return b <= SKYLUT_R(0.0) ? root - b : c / (root + b);
}

// Rounding error of the product p = a * b (rounded): a * b = p + e exactly (Dekker 1971,
// "A floating-point technique for extending the available precision", with Veltkamp's split of
// each factor into halves whose products are exact; no FMA, which GLSL 3.30 and ES 3.00 lack).
// Needs round-to-nearest without re-association: `precise` in GLSL 4.00+, and each step its own
// statement so that OpenCL C's default contraction (within one expression) cannot fuse them.
SKYLUT_FN skylut_real skylut_split_high(skylut_real a)
{
    SKYLUT_PRECISE skylut_real scaled = SKYLUT_SPLITTER * a;
    SKYLUT_PRECISE skylut_real excess = scaled - a;
    SKYLUT_PRECISE skylut_real high = scaled - excess;
    return high;
}

SKYLUT_FN skylut_real skylut_product_error(skylut_real a, skylut_real b, skylut_real p)
{
    SKYLUT_PRECISE skylut_real a_hi = skylut_split_high(a);
    SKYLUT_PRECISE skylut_real a_lo = a - a_hi;
    SKYLUT_PRECISE skylut_real b_hi = skylut_split_high(b);
    SKYLUT_PRECISE skylut_real b_lo = b - b_hi;
    SKYLUT_PRECISE skylut_real e = a_hi * b_hi - p;
    e = e + a_hi * b_lo;
    e = e + a_lo * b_hi;
    e = e + a_lo * b_lo;
    return e;
}

// Rounding error of the sum s = a + b (rounded): a + b = s + e exactly (Knuth's TwoSum, TAOCP
// vol. 2, 4.2.2; no ordering of |a| and |b| needed).
SKYLUT_FN skylut_real skylut_sum_error(skylut_real a, skylut_real b, skylut_real s)
{
    SKYLUT_PRECISE skylut_real b_virtual = s - a;
    SKYLUT_PRECISE skylut_real a_virtual = s - b_virtual;
    SKYLUT_PRECISE skylut_real b_round = b - b_virtual;
    SKYLUT_PRECISE skylut_real a_round = a - a_virtual;
    return a_round + b_round;
}

// Discriminant of the ground intersection: b^2 - (r^2 - R^2) with b = r mu and
// r^2 - R^2 = h (2R + h). The ray's line meets the ground sphere iff it is >= 0. Near the
// horizon float32 gets it only to 6u (b^2 + c) (u = 2^-24): enough to decide ground or sky
// (either answer is right inside that band, and both table halves meet at the horizon), not
// for the distance to the ground (skylut_ground_discriminant_compensated).
SKYLUT_FN skylut_real skylut_ground_discriminant(skylut_real bottom_radius_m, skylut_real altitude_m,
                                       skylut_real mu)
{
    SKYLUT_PRECISE skylut_real b = (bottom_radius_m + altitude_m) * mu;
    SKYLUT_PRECISE skylut_real d = b * b - altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m);
    return d;
}

// The same discriminant to a few units of the working precision down to the tangent, for the
// distance to the ground. With b = R mu + h mu and c = h (2R + h) = 2R h + h^2: at the horizon
// b^2 and c agree to the last bits (from 16 km: ~2e11 m^2 each, differing by ~4e5 m^2 a few
// millionths of a degree below the horizon), so each is carried as a rounded value plus its
// rounding error (error-free transformations above) and their difference taken exactly, as if
// r and the products had been evaluated in twice the precision. Plain float32 loses that
// difference to the terms' rounding (4.1e5 instead of 4.29e5 there: the ground point 15 m too
// far and the optical depth of that ray 5e-4 off).
SKYLUT_FN skylut_real skylut_ground_discriminant_compensated(skylut_real bottom_radius_m,
                                                    skylut_real altitude_m, skylut_real mu)
{
    // Away from the horizon (|D| >= (b^2 + c) / 16) the plain formula is accurate to 6u (b^2 + c)
    // <= 96u |D| (~6e-6 relative in float32): only rays within a few tenths of a degree of the
    // horizon take the compensated branch.
    SKYLUT_PRECISE skylut_real b_plain = (bottom_radius_m + altitude_m) * mu;
    SKYLUT_PRECISE skylut_real c_plain = altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m);
    SKYLUT_PRECISE skylut_real b_sq = b_plain * b_plain;
    SKYLUT_PRECISE skylut_real d = b_sq - c_plain;
    if (SKYLUT_R(16.0) * max(d, -d) < b_sq + c_plain) {
        // b = b_hi + b_lo.
        SKYLUT_PRECISE skylut_real p_ground = bottom_radius_m * mu;
        SKYLUT_PRECISE skylut_real p_height = altitude_m * mu;
        SKYLUT_PRECISE skylut_real b_hi = p_ground + p_height;
        SKYLUT_PRECISE skylut_real b_lo = skylut_product_error(bottom_radius_m, mu, p_ground)
                                          + skylut_product_error(altitude_m, mu, p_height)
                                          + skylut_sum_error(p_ground, p_height, b_hi);
        // b^2 = sq_hi + sq_lo (b_lo^2 is below the working precision of the result).
        SKYLUT_PRECISE skylut_real sq_hi = b_hi * b_hi;
        SKYLUT_PRECISE skylut_real sq_lo = skylut_product_error(b_hi, b_hi, sq_hi)
                                           + SKYLUT_R(2.0) * b_hi * b_lo;
        // c = h (2R + h) = c_hi + c_lo.
        SKYLUT_PRECISE skylut_real two_r = SKYLUT_R(2.0) * bottom_radius_m;
        SKYLUT_PRECISE skylut_real q_ground = two_r * altitude_m;
        SKYLUT_PRECISE skylut_real q_height = altitude_m * altitude_m;
        SKYLUT_PRECISE skylut_real c_hi = q_ground + q_height;
        SKYLUT_PRECISE skylut_real c_lo = skylut_product_error(two_r, altitude_m, q_ground)
                                          + skylut_product_error(altitude_m, altitude_m, q_height)
                                          + skylut_sum_error(q_ground, q_height, c_hi);
        // sq_hi - c_hi is exact where it matters (Sterbenz: within a factor 2 of each other).
        SKYLUT_PRECISE skylut_real d_hi = sq_hi - c_hi;
        d = d_hi + (sq_lo - c_lo);
    }
    return d;
}

// Whether the ray hits the ground. A ray exactly tangent to the ground (mu equal to the
// horizon cosine, discriminant 0) counts as a sky ray; so does a horizontal ray from h = 0.
SKYLUT_FN bool skylut_ray_hits_ground(skylut_real bottom_radius_m, skylut_real altitude_m, skylut_real mu)
{
    return mu < SKYLUT_R(0.0)
           && skylut_ground_discriminant(bottom_radius_m, altitude_m, mu) > SKYLUT_R(0.0);
}

// Distance to the ground. Precondition: skylut_ray_hits_ground(...) is true (so -b > 0).
// Near root of t^2 + 2 b t + c = 0, c = h (2R + h), written as c / (-b + sqrt(b^2 - c)).
// With SKYLUT_COMPENSATED_GROUND (the C++ and OpenCL preludes define it; GLSL on request) the
// discriminant is the compensated one, so that rays grazing the ground keep their end point
// to centimetres instead of metres; its cost is ~70 flops on every ground ray, and GPUs that
// evaluate both sides of a select pay it on every ray (lavapipe: docs/accuracy.md).
SKYLUT_FN skylut_real skylut_distance_to_ground(skylut_real bottom_radius_m, skylut_real altitude_m,
                                      skylut_real mu)
{
    SKYLUT_PRECISE skylut_real b = (bottom_radius_m + altitude_m) * mu;
    SKYLUT_PRECISE skylut_real c = altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m);
#ifdef SKYLUT_COMPENSATED_GROUND
    SKYLUT_PRECISE skylut_real d = skylut_ground_discriminant_compensated(bottom_radius_m, altitude_m, mu);
#else
    SKYLUT_PRECISE skylut_real d = skylut_ground_discriminant(bottom_radius_m, altitude_m, mu);
#endif
    SKYLUT_PRECISE skylut_real root = sqrt(max(d, SKYLUT_R(0.0)));
    return c / (root - b);
}

// Length of the ray inside the atmosphere: to the ground if `hits_ground` (decided once per ray
// by skylut_ray_hits_ground), else to the top.
SKYLUT_FN skylut_real skylut_distance_to_end(skylut_real bottom_radius_m, skylut_real thickness_m,
                                             skylut_real altitude_m, skylut_real mu, bool hits_ground)
{
    return hits_ground ? skylut_distance_to_ground(bottom_radius_m, altitude_m, mu)
                       : skylut_distance_to_top(bottom_radius_m, thickness_m, altitude_m, mu);
}

// Distance along the ray to its closest approach to the centre (perigee), where the ray is
// lowest and the density peaks: d/dt r(t)^2 = 2 r mu + 2 t = 0 gives t = -r mu (behind the
// origin, t <= 0, for a rising ray).
SKYLUT_FN skylut_real skylut_perigee_distance(skylut_real r_m, skylut_real mu)
{
    return -r_m * mu;
}

// Cosine of the view zenith angle of the geometric horizon (ray tangent to the ground), <= 0:
// -sqrt(r^2 - R^2) / r.
SKYLUT_FN skylut_real skylut_horizon_mu(skylut_real bottom_radius_m, skylut_real altitude_m)
{
    SKYLUT_PRECISE skylut_real c = altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m);
    return -sqrt(max(c, SKYLUT_R(0.0))) / (bottom_radius_m + altitude_m);
}

// Distance from the centre at distance t along the ray: r(t) = sqrt(r^2 + t (2 r mu + t)).
SKYLUT_FN skylut_real skylut_radius_along_ray(skylut_real bottom_radius_m, skylut_real altitude_m,
                                    skylut_real mu, skylut_real t_m)
{
    SKYLUT_PRECISE skylut_real r = bottom_radius_m + altitude_m;
    SKYLUT_PRECISE skylut_real r2 = r * r + t_m * (SKYLUT_R(2.0) * r * mu + t_m);
    return sqrt(max(r2, SKYLUT_R(0.0)));
}

// Altitude at distance t along the ray, computed as (r(t)^2 - R^2) / (r(t) + R) so that it
// keeps full relative precision near the ground instead of subtracting two radii.
SKYLUT_FN skylut_real skylut_altitude_along_ray(skylut_real bottom_radius_m, skylut_real altitude_m,
                                      skylut_real mu, skylut_real t_m)
{
    skylut_real num = skylut_radius_sq_minus_ground_sq(bottom_radius_m, altitude_m, mu, t_m);
    skylut_real r_t = skylut_radius_along_ray(bottom_radius_m, altitude_m, mu, t_m);
    return num / (r_t + bottom_radius_m);
}

// Cosine of the zenith angle, at distance t along the ray, of a fixed direction whose cosine
// with the ray is nu and with the zenith at the origin is mu_d (Bruneton 2017, eq. for mu_s):
// (r mu_d + t nu) / r(t). With mu_d = mu and nu = 1 it is the ray's own zenith cosine.
SKYLUT_FN skylut_real skylut_zenith_cosine_along_ray(skylut_real r_m, skylut_real mu_d, skylut_real nu,
                                           skylut_real t_m, skylut_real r_t_m)
{
    return clamp((r_m * mu_d + t_m * nu) / r_t_m, SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// The same at distance t along the ray (h, mu) itself: r = R + h, r(t) = skylut_radius_along_ray.
SKYLUT_FN skylut_real skylut_zenith_cosine_at_distance(skylut_real bottom_radius_m, skylut_real altitude_m,
                                                       skylut_real mu, skylut_real mu_d, skylut_real nu,
                                                       skylut_real t_m)
{
    return skylut_zenith_cosine_along_ray(bottom_radius_m + altitude_m, mu_d, nu, t_m,
                                          skylut_radius_along_ray(bottom_radius_m, altitude_m, mu, t_m));
}

// Distance from a camera above the top (altitude > thickness) to where its ray enters the
// atmosphere, or -1 if the ray misses (or grazes) the top sphere. Near root of
// t^2 + 2 b t + c = 0 with b = r mu, c = r^2 - R_t^2 = (h - H)(2R + h + H) > 0.
SKYLUT_FN skylut_real skylut_distance_to_top_from_outside(skylut_real bottom_radius_m,
                                                          skylut_real thickness_m,
                                                          skylut_real altitude_m, skylut_real mu)
{
    SKYLUT_PRECISE skylut_real b = (bottom_radius_m + altitude_m) * mu;
    SKYLUT_PRECISE skylut_real c = (altitude_m - thickness_m)
                                   * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m + thickness_m);
    SKYLUT_PRECISE skylut_real disc = b * b - c;
    return (b >= SKYLUT_R(0.0) || disc <= SKYLUT_R(0.0)) ? SKYLUT_R(-1.0) : c / (sqrt(disc) - b);
}

// The planet's shadow along a ray (point sun): the points X = X0 + t v with X.s < 0 and
// |X - (X.s) s|^2 < R^2, a half-cylinder behind the planet. With X0.s = r mu_s and v.s = nu,
// the cylinder condition is a t^2 + 2 b t + q0 < 0, a = 1 - nu^2, b = r mu - r mu_s nu,
// q0 = h (2R + h) - (r mu_s)^2 (roots by the stable quadratic formula), and the half-space
// t nu < -r mu_s. The shadowed part of the ray is one interval; this returns its start
// (`upper` false) or end (`upper` true), unclipped to the ray (+-1e30: unbounded); the
// interval is empty when end <= start.
SKYLUT_FN skylut_real skylut_shadow_bound(skylut_real bottom_radius_m, skylut_real altitude_m,
                                          skylut_real mu, skylut_real mu_s, skylut_real nu,
                                          bool upper)
{
    SKYLUT_PRECISE skylut_real r = bottom_radius_m + altitude_m;
    SKYLUT_PRECISE skylut_real r_mu_s = r * mu_s;
    SKYLUT_PRECISE skylut_real qa = (SKYLUT_R(1.0) - nu) * (SKYLUT_R(1.0) + nu);
    SKYLUT_PRECISE skylut_real qb = r * mu - r_mu_s * nu;
    SKYLUT_PRECISE skylut_real q0 = altitude_m * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m)
                                    - r_mu_s * r_mu_s;
    skylut_real lo = SKYLUT_R(1.0);
    skylut_real hi = SKYLUT_R(0.0);  // empty
    if (qa > SKYLUT_R(0.0)) {
        SKYLUT_PRECISE skylut_real disc = qb * qb - qa * q0;
        if (disc > SKYLUT_R(0.0)) {
            skylut_real root = sqrt(disc);
            skylut_real q = -(qb + (qb >= SKYLUT_R(0.0) ? root : -root));
            lo = min(q / qa, q0 / q);
            hi = max(q / qa, q0 / q);
        }
    } else if (q0 <= SKYLUT_R(0.0)) {  // ray parallel to the axis, inside the cylinder
        // (or on its surface: the tie of a camera on the ground looking along its horizon
        // away from a sun on it; counted as shadow, the limit h -> 0+ of the nearby rays,
        // which dip into the cylinder: tests/stress StressTablesEarth.GroundTangentCornerIsDark)
        lo = SKYLUT_R(-1e30);
        hi = SKYLUT_R(1e30);
    }
    if (nu > SKYLUT_R(0.0)) {
        hi = min(hi, -r_mu_s / nu);
    } else if (nu < SKYLUT_R(0.0)) {
        lo = max(lo, -r_mu_s / nu);
    } else if (r_mu_s >= SKYLUT_R(0.0)) {
        hi = lo - SKYLUT_R(1.0);  // the ray never goes behind the planet
    }
    return upper ? hi : lo;
}

// Where a sampler should start its scattering lookup along a view ray of length `length_m`
// (docs/lut_format.md, "A sampler, step by step"): single scattering is additive along the
// ray, S(camera -> end) = S(camera -> x) + T(camera, x) S(x -> end), and S(camera -> x) = 0
// when [camera, x] lies in the planet's shadow. So for a camera in the shadow this returns
// the shadow's exit distance x (the table is then looked up at x, where the sun is at the
// horizon and the table is smooth, instead of at the camera, where it interpolates between a
// lit and a black texel); `length_m` or more when the whole ray is in shadow (no single
// scattering); 0 for a lit camera.
SKYLUT_FN skylut_real skylut_scattering_start(skylut_real bottom_radius_m, skylut_real altitude_m,
                                              skylut_real mu, skylut_real mu_s, skylut_real nu,
                                              skylut_real length_m)
{
    skylut_real lo = skylut_shadow_bound(bottom_radius_m, altitude_m, mu, mu_s, nu, false);
    skylut_real hi = skylut_shadow_bound(bottom_radius_m, altitude_m, mu, mu_s, nu, true);
    bool camera_in_shadow = hi > lo && lo <= SKYLUT_R(0.0) && hi > SKYLUT_R(0.0);
    return camera_in_shadow ? min(hi, length_m) : SKYLUT_R(0.0);
}

// Distance along the ray (h, mu) to where it crosses the sphere at altitude a (the near root
// if `far` is false, else the far one), or -1 if the ray's line does not meet that sphere.
// Where the density has a kink (a tent's feet and peak) a quadrature cuts its interval here.
// t^2 + 2 b t + c = 0, b = r mu, c = r^2 - (R + a)^2 = (h - a)(2R + h + a); the roots are
// q and c / q with q = -(b + sign(b) sqrt(b^2 - c)) (the stable quadratic formula).
SKYLUT_FN skylut_real skylut_distance_to_altitude(skylut_real bottom_radius_m, skylut_real altitude_m,
                                                  skylut_real mu, skylut_real crossing_altitude_m, bool far)
{
    SKYLUT_PRECISE skylut_real b = (bottom_radius_m + altitude_m) * mu;
    SKYLUT_PRECISE skylut_real c = (altitude_m - crossing_altitude_m)
                                   * (SKYLUT_R(2.0) * bottom_radius_m + altitude_m + crossing_altitude_m);
    SKYLUT_PRECISE skylut_real disc = b * b - c;
    if (disc < SKYLUT_R(0.0)) return SKYLUT_R(-1.0);
    skylut_real root = sqrt(disc);
    skylut_real q = -(b + (b >= SKYLUT_R(0.0) ? root : -root));
    if (q == SKYLUT_R(0.0)) return SKYLUT_R(0.0);  // b = 0 and c = 0: the origin is on the sphere
    skylut_real t1 = q;
    skylut_real t2 = c / q;
    return far ? max(t1, t2) : min(t1, t2);
}
