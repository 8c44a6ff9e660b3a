// The quadrature of the irradiance functions (runtime skylut_sky_irradiance, the CPU sampler and
// the reference's sky_irradiance): E = integral over the hemisphere w . n >= 0 of
// L(w) (w . n) dw, in the camera's zenith frame: the zenith angle theta_z in pieces whose ends
// are where the radiance jumps (the camera's horizon, sky above and ground below) or where the
// rows of constant theta_z change shape (skylut_irradiance_cut), Fejer's first rule in theta_z on
// each piece (integrand sin(theta_z) times the row's integral), and on each row the trapezoidal
// rule over a whole circle or Fejer's rule over its arc where w . n >= 0
// (skylut_irradiance_half_width). Every piece's integrand is smooth inside it, so the rule
// converges spectrally for a normal facing up, down or sideways (Trefethen 2008, "Is Gauss
// quadrature better than Clenshaw-Curtis?", SIAM Review 50(1)) and as n^-5 for an oblique one
// (a (mu* - mu)^(3/2) branch where the rows' arcs end, at mu* = +-n_h); Fejer's nodes avoid the
// ends (where w . n or the jump is) and cluster towards them, where the radiance near the
// horizon rises fastest. Part of skylut_math.glsl: include that
// file, not this one.

// Node k of n (k = 0 .. n - 1, whole numbers passed as reals: the common subset has no
// int-to-real conversion) of Fejer's first rule mapped to [0, 1] (a piece's node is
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

// Boundary k (0 .. 4, ascending) of the rule's pieces in mu, the zenith cosine of a direction,
// for a surface whose normal has zenith cosine n_z (and horizontal part n_h = sqrt(1 - n_z^2))
// seen from a camera whose horizon cosine is mu_h: the hemisphere w . n >= 0 spans
// mu_min .. mu_max (-1 or -n_h, n_h or 1), and inside it the integrand is cut where the sky
// meets the ground (mu = mu_h: the radiance jumps) and where the row of constant mu stops being
// a whole circle or becomes one (mu = +-n_h: the row's arc of w . n >= 0 starts or ends). The
// three cuts are sorted by min and max and clamped into the span (a cut outside it gives an
// empty piece).
SKYLUT_FN skylut_real skylut_irradiance_cut(int k, skylut_real n_z, skylut_real mu_h)
{
    skylut_real n_h = sqrt(max(SKYLUT_R(1.0) - n_z * n_z, SKYLUT_R(0.0)));
    skylut_real lo = n_z > SKYLUT_R(0.0) ? -n_h : SKYLUT_R(-1.0);
    skylut_real hi = n_z < SKYLUT_R(0.0) ? n_h : SKYLUT_R(1.0);
    if (k == 0) return lo;
    if (k == 4) return hi;
    skylut_real a = mu_h;
    skylut_real b = -n_h;
    skylut_real c = n_h;
    skylut_real first = min(a, min(b, c));
    skylut_real last = max(a, max(b, c));
    skylut_real cut = k == 1 ? first : k == 3 ? last : a + b + c - first - last;
    return clamp(cut, lo, hi);
}

// Half-width in radians (0 .. pi) of the arc of a row of constant mu where w . n >= 0, centred
// on the normal's azimuth: w . n = s n_h cos(phi) + mu n_z with s = sqrt(1 - mu^2), so
// cos(phi) >= -mu n_z / (s n_h). pi: the whole circle; 0: none.
SKYLUT_FN skylut_real skylut_irradiance_half_width(skylut_real mu, skylut_real n_z)
{
    skylut_real n_h = sqrt(max(SKYLUT_R(1.0) - n_z * n_z, SKYLUT_R(0.0)));
    skylut_real s = sqrt(max(SKYLUT_R(1.0) - mu * mu, SKYLUT_R(0.0)));
    skylut_real bound = -mu * n_z;  // cos(phi) s n_h >= bound
    if (s * n_h <= SKYLUT_R(0.0)) return bound <= SKYLUT_R(0.0) ? SKYLUT_PI : SKYLUT_R(0.0);
    return acos(clamp(bound / (s * n_h), SKYLUT_R(-1.0), SKYLUT_R(1.0)));
}

// Azimuth of node j of m on a whole row, radians from the normal's azimuth: 2 pi j / m (the
// trapezoidal rule, weight 2 pi / m each).
SKYLUT_FN skylut_real skylut_irradiance_azimuth(skylut_real j, skylut_real m)
{
    return SKYLUT_R(2.0) * SKYLUT_PI * j / m;
}

// Position in a table of the ground's sky irradiance at `count` sun cosines evenly spaced from
// mu_s_lo to 1 (runtime_cpp::ground_sky_irradiance): entry i lies at position i, so an
// interpolating reader mixes entries floor(x) and floor(x) + 1 (the last pair at x = count - 1).
// -1 below mu_s_lo, where the table holds no light (count a whole number as a real).
SKYLUT_FN skylut_real skylut_ground_sky_position(skylut_real mu_s, skylut_real mu_s_lo, skylut_real count)
{
    if (mu_s < mu_s_lo) return SKYLUT_R(-1.0);
    return min((mu_s - mu_s_lo) / (SKYLUT_R(1.0) - mu_s_lo), SKYLUT_R(1.0)) * (count - SKYLUT_R(1.0));
}

// The default rule: 16 x 32 nodes (docs/glsl_api.md "Sky irradiance": its error against the
// reference's converged rule). Define either before including skylut.glsl to change it.
#ifndef SKYLUT_IRRADIANCE_ZENITH_NODES
#define SKYLUT_IRRADIANCE_ZENITH_NODES 16
#endif
#ifndef SKYLUT_IRRADIANCE_AZIMUTH_NODES
#define SKYLUT_IRRADIANCE_AZIMUTH_NODES 32
#endif

