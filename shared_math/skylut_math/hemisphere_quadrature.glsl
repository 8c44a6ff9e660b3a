// The quadrature of the irradiance functions (runtime skylut_sky_irradiance, the CPU sampler and
// the reference's sky_irradiance): E = integral over the hemisphere around the surface normal
// of L(w) cos(theta) dw, theta the angle from the normal, as the trapezoidal rule in the
// azimuth phi about the normal (spectrally accurate for a periodic integrand) times Fejer's
// first rule in theta on each piece of [0, pi/2] between the azimuth line's crossings of the
// camera's horizon, integrand L cos(theta) sin(theta) (Trefethen 2008, "Is Gauss quadrature
// better than Clenshaw-Curtis?", SIAM Review 50(1)). Fejer's nodes avoid both ends (the
// horizon of a horizontal surface is one) and cluster towards them, where the radiance near
// the horizon rises fastest. Part of skylut_math.glsl: include that file, not this one.

// Node k of n (k = 0 .. n - 1, whole numbers passed as reals: the common subset has no
// int-to-real conversion) of Fejer's first rule mapped to [0, 1] (a piece's theta is
// lo + (hi - lo) x_k):
// c_k = (1 + cos(theta_k)) / 2, theta_k = (2 k + 1) pi / (2 n) (Fejer 1933).
SKYLUT_FN skylut_real skylut_fejer_node(skylut_real k, skylut_real n)
{
    skylut_real theta = SKYLUT_PI * (SKYLUT_R(2.0) * k + SKYLUT_R(1.0)) / (SKYLUT_R(2.0) * n);
    return SKYLUT_R(0.5) + SKYLUT_R(0.5) * cos(theta);
}

// Its weight on [0, 1]: (1 / n) (1 - 2 sum_{j=1}^{floor(n/2)} cos(2 j theta_k) / (4 j^2 - 1))
// (Fejer 1933; half the weight on [-1, 1], Davis & Rabinowitz 1984, 2.5.5). The weights sum to
// 1 and integrate polynomials of degree n - 1 exactly.
SKYLUT_FN skylut_real skylut_fejer_weight(skylut_real k, skylut_real n)
{
    skylut_real theta = SKYLUT_PI * (SKYLUT_R(2.0) * k + SKYLUT_R(1.0)) / (SKYLUT_R(2.0) * n);
    skylut_real sum = SKYLUT_R(0.0);
    for (skylut_real j = SKYLUT_R(1.0); SKYLUT_R(2.0) * j <= n; j += SKYLUT_R(1.0))
        sum += cos(SKYLUT_R(2.0) * j * theta) / (SKYLUT_R(4.0) * j * j - SKYLUT_R(1.0));
    return (SKYLUT_R(1.0) - SKYLUT_R(2.0) * sum) / n;
}

// Azimuth of node j of m about the normal, radians: 2 pi j / m (the trapezoidal rule's nodes,
// weight 2 pi / m each); node 0 lies in the plane of the normal and the sun.
SKYLUT_FN skylut_real skylut_irradiance_azimuth(skylut_real j, skylut_real m)
{
    return SKYLUT_R(2.0) * SKYLUT_PI * j / m;
}

// Cosine of the angle between a node's direction w = c n + s (cos(phi) t1 + sin(phi) t2) and a
// unit vector a, from a's cosines with the frame (n, t1, t2): s = sqrt(1 - c^2).
SKYLUT_FN skylut_real skylut_frame_cosine(skylut_real c, skylut_real cos_phi, skylut_real sin_phi, skylut_real a_n,
                                          skylut_real a_t1, skylut_real a_t2)
{
    skylut_real s = sqrt(max(SKYLUT_R(1.0) - c * c, SKYLUT_R(0.0)));
    return clamp(c * a_n + s * (cos_phi * a_t1 + sin_phi * a_t2), SKYLUT_R(-1.0), SKYLUT_R(1.0));
}

// The default rule: 16 x 32 nodes (docs/glsl_api.md "Sky irradiance": its error against the
// reference's converged rule). Define either before including skylut.glsl to change it.
#ifndef SKYLUT_IRRADIANCE_ZENITH_NODES
#define SKYLUT_IRRADIANCE_ZENITH_NODES 16
#endif
#ifndef SKYLUT_IRRADIANCE_AZIMUTH_NODES
#define SKYLUT_IRRADIANCE_AZIMUTH_NODES 32
#endif

// Where an azimuth line of the rule, w(c) = c n + s (cos(phi) t1 + sin(phi) t2), crosses the
// horizon cone mu = mu_h of the camera (skylut_horizon_mu): a c + b s = mu_h with a = n . up,
// b = (cos(phi) t1 + sin(phi) t2) . up, s = sqrt(1 - c^2). The radiance jumps there (sky above,
// ground below), so the rule splits each line at its crossings and integrates each piece on
// its own: a rule across the jump converges as 1/n (measured: 1 % left at 128 x 256 nodes on a
// tilted surface), each piece spectrally. Squaring gives (a^2 + b^2) c^2 - 2 a mu_h c +
// mu_h^2 - b^2 = 0; a root counts when it lies in (0, 1) and solves the unsquared equation
// rather than its mirror a c - b s = mu_h (the smaller residual; both when b = 0). Returns root `which` (0: the larger c,
// 1: the smaller) or -1 when there is none.
SKYLUT_FN skylut_real skylut_horizon_crossing(skylut_real a, skylut_real b, skylut_real mu_h, int which)
{
    skylut_real q = a * a + b * b;
    skylut_real disc = q - mu_h * mu_h;
    if (q <= SKYLUT_R(0.0) || disc <= SKYLUT_R(0.0)) return SKYLUT_R(-1.0);
    skylut_real root = max(b, -b) * sqrt(disc);
    skylut_real found = SKYLUT_R(-1.0);
    int count = 0;
    for (int i = 0; i < 2; ++i) {
        skylut_real c = (a * mu_h + (i == 0 ? root : -root)) / q;
        skylut_real s = sqrt(max(SKYLUT_R(1.0) - c * c, SKYLUT_R(0.0)));
        skylut_real here = a * c + b * s - mu_h;    // the equation's residual
        skylut_real mirror = a * c - b * s - mu_h;  // the squared equation's other branch
        bool valid = c > SKYLUT_R(0.0) && c < SKYLUT_R(1.0) && max(here, -here) <= max(mirror, -mirror);
        if (valid) {
            if (count == which) found = c;
            count += 1;
        }
    }
    return found;
}
