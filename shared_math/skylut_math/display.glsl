// Display transforms of the product's pictures, written once for `skylut render` (C++) and
// `skylut view` (GLSL): the tone curve, the sRGB encoding and the Turbo colour map of error
// maps. Not physics: what turns radiance or a relative error into a pixel.
// Part of skylut_math.glsl: include that file, not this one.

// Tone curve of the PNG previews: 1 - exp(-x) for x > 0 (exposure x in units of the display's
// white), 0 otherwise; near-linear for small x, never above 1 (the curve of Scratchapixel,
// "Simulating the Colors of the Sky").
SKYLUT_FN skylut_real skylut_tone_curve(skylut_real x)
{
    return x > SKYLUT_R(0.0) ? SKYLUT_R(1.0) - exp(-x) : SKYLUT_R(0.0);
}

// sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to [0, 1].
SKYLUT_FN skylut_real skylut_srgb_encode(skylut_real linear)
{
    skylut_real l = clamp(linear, SKYLUT_R(0.0), SKYLUT_R(1.0));
    return l <= SKYLUT_R(0.0031308) ? SKYLUT_R(12.92) * l
                                    : SKYLUT_R(1.055) * pow(l, SKYLUT_R(1.0) / SKYLUT_R(2.4)) - SKYLUT_R(0.055);
}

// Turbo colour map (Mikhailov 2019, "Turbo, an improved rainbow colormap for visualization",
// Google AI blog), the polynomial fit per channel at t in [0, 1]; display-encoded, clamped.
SKYLUT_FN skylut_real skylut_turbo_red(skylut_real t)
{
    skylut_real s = clamp(t, SKYLUT_R(0.0), SKYLUT_R(1.0));
    return clamp(SKYLUT_R(0.13572138) + s * (SKYLUT_R(4.61539260) + s * (SKYLUT_R(-42.66032258)
                 + s * (SKYLUT_R(132.13108234) + s * (SKYLUT_R(-152.94239396) + s * SKYLUT_R(59.28637943))))),
                 SKYLUT_R(0.0), SKYLUT_R(1.0));
}

SKYLUT_FN skylut_real skylut_turbo_green(skylut_real t)
{
    skylut_real s = clamp(t, SKYLUT_R(0.0), SKYLUT_R(1.0));
    return clamp(SKYLUT_R(0.09140261) + s * (SKYLUT_R(2.19418839) + s * (SKYLUT_R(4.84296658)
                 + s * (SKYLUT_R(-14.18503333) + s * (SKYLUT_R(4.27729857) + s * SKYLUT_R(2.82956604))))),
                 SKYLUT_R(0.0), SKYLUT_R(1.0));
}

SKYLUT_FN skylut_real skylut_turbo_blue(skylut_real t)
{
    skylut_real s = clamp(t, SKYLUT_R(0.0), SKYLUT_R(1.0));
    return clamp(SKYLUT_R(0.10667330) + s * (SKYLUT_R(12.64194608) + s * (SKYLUT_R(-60.58204836)
                 + s * (SKYLUT_R(110.36276771) + s * (SKYLUT_R(-89.90310912) + s * SKYLUT_R(27.34824973))))),
                 SKYLUT_R(0.0), SKYLUT_R(1.0));
}
