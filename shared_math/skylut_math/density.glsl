// Relative density of a scatterer at an altitude, dimensionless, 1 at the ground:
// exp(-h / H) (Nishita et al. 1993). A constant profile is the same formula with 1/H = 0, so the
// kernels need no branch per profile type.
// Part of skylut_math.glsl: include that file, not this one.
SKYLUT_FN skylut_real skylut_density(skylut_real inverse_scale_height_per_m, skylut_real altitude_m)
{
    return exp(-altitude_m * inverse_scale_height_per_m);
}

// Tent factor, dimensionless: a linear rise and fall, 1 at the centre c and 0 beyond c +- w
// (Bruneton 2017's ozone layer: two linear layers meeting at 25 km), max(0, 1 - |h - c| / w).
// 1 / w = 0 makes it 1 everywhere, so one formula serves every profile type.
SKYLUT_FN skylut_real skylut_tent_density(skylut_real center_altitude_m, skylut_real inverse_half_width_per_m,
                                          skylut_real altitude_m)
{
    skylut_real distance_m = max(altitude_m - center_altitude_m, center_altitude_m - altitude_m);
    return clamp(SKYLUT_R(1.0) - distance_m * inverse_half_width_per_m, SKYLUT_R(0.0), SKYLUT_R(1.0));
}

// Any profile of the atmosphere format (exponential: 1/w = 0; constant: 1/H = 1/w = 0; tent:
// 1/H = 0): exp(-h / H) times the tent factor.
SKYLUT_FN skylut_real skylut_profile_density(skylut_real inverse_scale_height_per_m, skylut_real center_altitude_m,
                                             skylut_real inverse_half_width_per_m, skylut_real altitude_m)
{
    return skylut_density(inverse_scale_height_per_m, altitude_m)
           * skylut_tent_density(center_altitude_m, inverse_half_width_per_m, altitude_m);
}
