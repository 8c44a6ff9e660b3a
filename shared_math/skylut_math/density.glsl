// Relative density of a scatterer at an altitude, dimensionless, 1 at the ground:
// exp(-h / H) (Nishita et al. 1993). A constant profile is the same formula with 1/H = 0, so the
// kernels need no branch per profile type.
// Part of skylut_math.glsl: include that file, not this one.
SKYLUT_FN skylut_real skylut_density(skylut_real inverse_scale_height_per_m, skylut_real altitude_m)
{
    return exp(-altitude_m * inverse_scale_height_per_m);
}
