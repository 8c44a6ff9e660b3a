// Phase functions, per steradian, normalised to 1 over the sphere. nu is the cosine of the
// angle between the view direction and the direction towards the sun (so nu = 1 looks at it).
// Part of skylut_math.glsl: include that file, not this one.

// Rayleigh: 3 / (16 pi) (1 + nu^2)   (Nishita et al. 1993; Bruneton 2017).
SKYLUT_FN skylut_real skylut_rayleigh_phase(skylut_real nu)
{
    return SKYLUT_R(3.0) / (SKYLUT_R(16.0) * SKYLUT_PI) * (SKYLUT_R(1.0) + nu * nu);
}

// 1 + g^2 - 2 g nu written as (1 - g)^2 + 2 g (1 - nu): no cancellation for g -> 1, nu -> 1
// (measured: 1e-7 error where the textbook form is 7.4 % off at g = 0.999).
SKYLUT_FN skylut_real skylut_phase_base(skylut_real g, skylut_real nu)
{
    return (SKYLUT_R(1.0) - g) * (SKYLUT_R(1.0) - g) + SKYLUT_R(2.0) * g * (SKYLUT_R(1.0) - nu);
}

// Cornette & Shanks 1992:
// 3 / (8 pi) (1 - g^2)(1 + nu^2) / ((2 + g^2)(1 + g^2 - 2 g nu)^1.5).
SKYLUT_FN skylut_real skylut_cornette_shanks_phase(skylut_real g, skylut_real nu)
{
    skylut_real base = skylut_phase_base(g, nu);
    return SKYLUT_R(3.0) / (SKYLUT_R(8.0) * SKYLUT_PI) * (SKYLUT_R(1.0) - g) * (SKYLUT_R(1.0) + g)
           * (SKYLUT_R(1.0) + nu * nu) / ((SKYLUT_R(2.0) + g * g) * base * sqrt(base));
}

// Henyey & Greenstein 1941: (1 - g^2) / (4 pi (1 + g^2 - 2 g nu)^1.5).
SKYLUT_FN skylut_real skylut_henyey_greenstein_phase(skylut_real g, skylut_real nu)
{
    skylut_real base = skylut_phase_base(g, nu);
    return (SKYLUT_R(1.0) - g) * (SKYLUT_R(1.0) + g) / (SKYLUT_R(4.0) * SKYLUT_PI * base * sqrt(base));
}
