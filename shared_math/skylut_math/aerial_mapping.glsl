// Aerial-perspective volume mapping (runtime_glsl/skylut_aerial.glsl, docs/glsl_api.md
// "Aerial-perspective volume"): the direction chart and the depth axis of the per-frame volume.
// Forward and inverse next to each other, tested in pairs (tests/test_aerial_vulkan.cpp).
// Lengths in metres. Part of skylut_math.glsl: include that file, not this one.

// View axis: x = (1 + sign(mu) sqrt(|mu|)) / 2 on the view zenith cosine mu at the camera, so
// rows crowd at the local horizontal (dmu/dx = 4 |mu|^(1/2)), where the density seen along a
// long segment changes fastest with the view direction (the quadratic latitude mapping of
// Hillaire 2020, written on mu instead of the elevation angle so it needs no asin).
SKYLUT_FN skylut_real skylut_aerial_x_mu(skylut_real mu)
{
    skylut_real m = clamp(mu, SKYLUT_R(-1.0), SKYLUT_R(1.0));
    skylut_real s = sqrt(m < SKYLUT_R(0.0) ? -m : m);
    return SKYLUT_R(0.5) * (SKYLUT_R(1.0) + (m < SKYLUT_R(0.0) ? -s : s));
}

// Inverse: mu = sign(2x - 1) (2x - 1)^2.
SKYLUT_FN skylut_real skylut_aerial_mu_from_x(skylut_real x)
{
    skylut_real y = SKYLUT_R(2.0) * clamp(x, SKYLUT_R(0.0), SKYLUT_R(1.0)) - SKYLUT_R(1.0);
    return y < SKYLUT_R(0.0) ? -y * y : y * y;
}

// Depth axis: slices at geometric depths t_k = near (far / near)^(k / (n - 1)), k = 0 .. n - 1,
// so every slice is the same fraction deeper than the one before it (the integrals a slice
// stores, divided by the depth, change on the scale of the depth itself). Unit coordinate
// s = ln(t / near) / ln(far / near), clamped to [0, 1].
SKYLUT_FN skylut_real skylut_aerial_depth_unit(skylut_real t_m, skylut_real near_m, skylut_real far_m)
{
    skylut_real t = max(t_m, near_m);
    return clamp(log(t / near_m) / log(far_m / near_m), SKYLUT_R(0.0), SKYLUT_R(1.0));
}

// Inverse: t = near (far / near)^s.
SKYLUT_FN skylut_real skylut_aerial_depth_from_unit(skylut_real s, skylut_real near_m, skylut_real far_m)
{
    return near_m * pow(far_m / near_m, s);
}
